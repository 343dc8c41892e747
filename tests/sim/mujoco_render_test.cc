// Pixel checks of MuJoCo's renderer (sim/mujoco_render.h): the perspective
// view puts bodies where the camera model says, onboard images show what is
// in front of the robot, and the blob camera from pixels agrees with the
// geometric camera (sim/sensors.h).
#include "sim/mujoco_render.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>

#include "sim/render.h"
#include "sim/sensors.h"
#include "sim/world.h"
#include "sim/world_factory.h"

namespace coalesce::sim {
namespace {

constexpr Color kRed{200, 30, 30};
constexpr Color kBlue{0, 114, 178};

bool Reddish(Color c) { return c.r > 2 * c.g + 20 && c.r > 2 * c.b + 20; }
bool Bluish(Color c) { return c.b > c.r + 40 && c.b > c.g + 20; }

// With COALESCE_TEST_IMAGES=DIR set, the images are written there to look at.
void Keep(const Image& image, const std::string& name) {
  if (const char* dir = std::getenv("COALESCE_TEST_IMAGES")) WritePng(std::string(dir) + "/" + name + ".png", image);
}

// A 6 x 6 arena, robot r1 at (1, 3) heading east with a camera at its front
// (0.2, 0), 60 deg wide, 160 px; one red 0.4 m box at `box`.
WorldDef Scene(Pose2 box, int resolution = 160) {
  WorldDef def;
  def.name = "mujoco_render_test";
  def.arena.width = 6;
  def.arena.height = 6;
  RobotTypeDef type;
  type.name = "scout";
  type.color = kBlue;
  DeviceDef camera;
  camera.kind = "camera";
  camera.name = "camera";
  camera.mount = {0.2, 0, 0};
  camera.attributes = {{"fov", 60}, {"range", 5}, {"resolution_x", resolution},
                       {"noise_range", 0}, {"noise_bearing", 0}};
  type.devices.push_back(camera);
  def.robot_types["scout"] = type;
  RobotDef robot;
  robot.id = "r1";
  robot.type = "scout";
  robot.pose = {1, 3, 0};
  def.robots.push_back(robot);
  ObjectDef crate;
  crate.id = "crate";
  crate.shape.kind = ShapeKind::kBox;
  crate.shape.half_extents = {0.2, 0.2};
  crate.pose = box;
  crate.color = kRed;
  crate.color_name = "red";
  def.objects.push_back(crate);
  ResolveDeviceDefaults(def);
  return def;
}

const DeviceDef& Camera(const WorldDef& def) { return def.robot_types.at("scout").devices[0]; }

// The reddest column's mean over the image's middle row.
double RedCentroidColumn(const Image& image) {
  double sum = 0;
  int n = 0;
  for (int x = 0; x < image.width; ++x) {
    if (Reddish(image.At(x, image.height / 2))) sum += x + 0.5, ++n;
  }
  return n > 0 ? sum / n : -1;
}

TEST(MujocoRenderTest, RedBoxAheadIsRedInTheMiddleOfTheOnboardImage) {
  const WorldDef def = Scene({3, 3, 0});
  auto world = MakeWorld("mujoco", def);
  const DeviceDef& cam = Camera(def);
  MujocoRenderer renderer(def, OnboardWidth(cam), OnboardHeight(cam));
  const Image image = renderer.RenderOnboard(world->Bodies(), 0, cam);
  Keep(image, "onboard_ahead");
  ASSERT_EQ(image.width, 160);
  ASSERT_EQ(image.height, 120);
  const int mid = image.height / 2;
  EXPECT_TRUE(Reddish(image.At(80, mid))) << "centre";
  EXPECT_FALSE(Reddish(image.At(5, mid))) << "left border";
  EXPECT_FALSE(Reddish(image.At(155, mid))) << "right border";
  // The box's faces span 1.6 .. 2.0 m ahead, 0.4 m wide: about 0.4 / 1.8
  // rad, a quarter of the 60 deg image.
  int red = 0;
  for (int x = 0; x < image.width; ++x) red += Reddish(image.At(x, mid));
  EXPECT_NEAR(red, 0.4 / 1.8 / (M_PI / 3) * 160, 8);
  EXPECT_NEAR(RedCentroidColumn(image), 80, 1.0);
  // The floor is below the horizon, nothing above the bodies' height.
  EXPECT_EQ(renderer.body_ids()[mid * image.width + 80], world->ObjectBody(0));
}

TEST(MujocoRenderTest, BoxToTheLeftAppearsAtTheColumnOfItsBearing) {
  const WorldDef def = Scene({3.5, 3.8, 0});
  auto world = MakeWorld("mujoco", def);
  const DeviceDef& cam = Camera(def);
  MujocoRenderer renderer(def, OnboardWidth(cam), OnboardHeight(cam));
  const Image image = renderer.RenderOnboard(world->Bodies(), 0, cam);
  // Bearing from the camera at (1.2, 3): left of the axis, so left of the
  // centre; column = w/2 - f tan(bearing) with f = (w/2) / tan(fov/2).
  const double bearing = std::atan2(0.8, 2.3);
  const double focal = 80 / std::tan(M_PI / 6);
  const double expected = 80 - focal * std::tan(bearing);
  EXPECT_NEAR(RedCentroidColumn(image), expected, 3.0);
  EXPECT_LT(RedCentroidColumn(image), 70);
}

TEST(MujocoRenderTest, TheObserverIsNotInItsOwnImage) {
  WorldDef def = Scene({3, 3, 0});
  // The camera 0.6 m behind the robot's centre, looking through its own body.
  def.robot_types.at("scout").devices[0].mount = {-0.6, 0, 0};
  auto world = MakeWorld("mujoco", def);
  const DeviceDef& cam = Camera(def);
  MujocoRenderer renderer(def, OnboardWidth(cam), OnboardHeight(cam));
  const Image image = renderer.RenderOnboard(world->Bodies(), 0, cam);
  int blue = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) blue += Bluish(image.At(x, y));
  }
  EXPECT_EQ(blue, 0);
  EXPECT_TRUE(Reddish(image.At(80, image.height / 2)));
}

TEST(MujocoRenderTest, NothingBeyondTheRangeIsDrawn) {
  WorldDef def = Scene({3, 3, 0});
  def.robot_types.at("scout").devices[0].attributes["range"] = 1.0;  // the box is 1.6 m away
  auto world = MakeWorld("mujoco", def);
  const DeviceDef& cam = Camera(def);
  MujocoRenderer renderer(def, OnboardWidth(cam), OnboardHeight(cam));
  const Image image = renderer.RenderOnboard(world->Bodies(), 0, cam);
  EXPECT_EQ(RedCentroidColumn(image), -1);
}

// Both cameras on the same scenes: the same body, colour name and bearing.
TEST(MujocoRenderTest, BlobCameraFromPixelsAgreesWithTheGeometricCamera) {
  const Pose2 boxes[] = {{3, 3, 0}, {3.5, 3.8, 0}, {4, 2.2, 0.5}, {2.5, 3.4, 0}};
  for (const Pose2& box : boxes) {
    SCOPED_TRACE("box at " + std::to_string(box.x) + ", " + std::to_string(box.y));
    const WorldDef def = Scene(box, 320);
    auto world = MakeWorld("box2d", def);
    SensorSystem sensors(def, 1);
    sensors.Update(0, world->Bodies(), {});
    const CameraReading& geometric = sensors.Readings(0).Find("camera")->camera;
    const DeviceDef& cam = Camera(def);
    MujocoRenderer renderer(def, OnboardWidth(cam), OnboardHeight(cam));
    const Image image = renderer.RenderOnboard(world->Bodies(), 0, cam);
    Keep(image, "onboard_" + std::to_string(&box - boxes));
    const CameraReading rendered = BlobsFromImage(image, renderer, world->Bodies(), cam);
    ASSERT_EQ(geometric.blobs.size(), 1u);
    ASSERT_EQ(rendered.blobs.size(), 1u);
    const CameraBlob& g = geometric.blobs[0];
    const CameraBlob& r = rendered.blobs[0];
    EXPECT_EQ(r.body, g.body);
    EXPECT_EQ(r.color_name, "red");
    // The pixels give the middle of the silhouette, the geometric camera the
    // centre's bearing: they differ by up to 0.019 rad for the box 1.3 m
    // away and 0.4 m aside (about 2 px at 320 px / 60 deg).
    EXPECT_NEAR(r.bearing, g.bearing, 0.025);
    EXPECT_NEAR(r.angular_width, g.angular_width, 0.02);  // rad
    // Pixels measure the visible face, the geometric camera the centre.
    EXPECT_NEAR(r.distance, g.distance, 0.25);
    EXPECT_LT(r.distance, g.distance);
  }
}

TEST(MujocoRenderTest, BlobCameraSeesNothingInAnEmptyField) {
  const WorldDef def = Scene({1, 5, 0});  // behind the robot's left, outside the 60 deg
  auto world = MakeWorld("box2d", def);
  const DeviceDef& cam = Camera(def);
  MujocoRenderer renderer(def, OnboardWidth(cam), OnboardHeight(cam));
  const Image image = renderer.RenderOnboard(world->Bodies(), 0, cam);
  EXPECT_TRUE(BlobsFromImage(image, renderer, world->Bodies(), cam).blobs.empty());
}

// The perspective view: a body's top lands where the camera model projects
// it, and the same states draw the same pixels from either engine.
TEST(MujocoRenderTest, PerspectiveViewDrawsTheBoxWhereTheCameraProjectsIt) {
  const WorldDef def = Scene({4.5, 1.5, 0});
  auto world = MakeWorld("mujoco", def);
  MujocoRenderer renderer(def, 640, 480);
  PerspectiveCamera camera;  // the defaults: from the south, 50 deg above
  const Image image = renderer.RenderPerspective(world->Bodies(), camera);
  Keep(image, "perspective_default");
  const CameraFrame frame = PerspectiveFrame(def.arena, camera, 640.0 / 480.0);
  const Point3 box = ProjectToImage(frame, camera.fovy, 640, 480, {4.5, 1.5, 0.2});
  const Point3 robot = ProjectToImage(frame, camera.fovy, 640, 480, {0.9, 3, 0.2});
  const Point3 floor = ProjectToImage(frame, camera.fovy, 640, 480, {3, 5, 0});
  // The box is in the lower right (near the camera, east), the robot left.
  EXPECT_GT(box.x, 360);
  EXPECT_GT(box.y, 260);
  EXPECT_LT(robot.x, 250);
  EXPECT_TRUE(Reddish(image.At(static_cast<int>(box.x), static_cast<int>(box.y))));
  EXPECT_TRUE(Bluish(image.At(static_cast<int>(robot.x), static_cast<int>(robot.y))));
  const Color f = image.At(static_cast<int>(floor.x), static_cast<int>(floor.y));
  EXPECT_TRUE(f.r > 150 && f.g > 150 && f.b > 150) << int(f.r) << "," << int(f.g) << "," << int(f.b);
  // Above the far wall: background, not the floor.
  const Point3 sky = ProjectToImage(frame, camera.fovy, 640, 480, {3, 9, 1.5});
  if (sky.y >= 0) {
    EXPECT_FALSE(Reddish(image.At(static_cast<int>(sky.x), static_cast<int>(sky.y))));
  }

  auto box2d = MakeWorld("box2d", def);
  const Image again = renderer.RenderPerspective(box2d->Bodies(), camera);
  EXPECT_EQ(again.rgb, image.rgb);
}

TEST(MujocoRenderTest, PerspectiveViewFollowsTheBodies) {
  const WorldDef def = Scene({4.5, 1.5, 0});
  auto world = MakeWorld("mujoco", def);
  std::vector<BodyState> bodies = world->Bodies();
  bodies[world->ObjectBody(0)].pose = {1.5, 4.5, 0};  // moved to the far left
  MujocoRenderer renderer(def, 320, 240, 0);
  PerspectiveCamera camera;
  camera.azimuth = 90;
  camera.elevation = -60;
  const Image image = renderer.RenderPerspective(bodies, camera);
  const CameraFrame frame = PerspectiveFrame(def.arena, camera, 320.0 / 240.0);
  const Point3 moved = ProjectToImage(frame, camera.fovy, 320, 240, {1.5, 4.5, 0.2});
  const Point3 start = ProjectToImage(frame, camera.fovy, 320, 240, {4.5, 1.5, 0.2});
  EXPECT_TRUE(Reddish(image.At(static_cast<int>(moved.x), static_cast<int>(moved.y))));
  EXPECT_FALSE(Reddish(image.At(static_cast<int>(start.x), static_cast<int>(start.y))));
}

TEST(MujocoRenderTest, APoseCameraLooksFromItsPosition) {
  const WorldDef def = Scene({3, 3, 0});
  auto world = MakeWorld("mujoco", def);
  MujocoRenderer renderer(def, 320, 240, 0);
  PerspectiveCamera camera;
  camera.has_position = true;
  camera.position = {3, 0.5, 2};
  camera.look_at = {3, 3, 0.1};
  camera.look_at_given = true;
  const Image image = renderer.RenderPerspective(world->Bodies(), camera);
  Keep(image, "perspective_pose");
  // Looking at the box: it is in the image's centre.
  EXPECT_TRUE(Reddish(image.At(160, 120)));
  const CameraFrame frame = PerspectiveFrame(def.arena, camera, 320.0 / 240.0);
  const Point3 centre = ProjectToImage(frame, camera.fovy, 320, 240, {3, 3, 0.1});
  EXPECT_NEAR(centre.x, 160, 1e-9);
  EXPECT_NEAR(centre.y, 120, 1e-9);
}

TEST(MujocoRenderTest, SameInputSamePixels) {
  const WorldDef def = Scene({3.5, 3.8, 0});
  auto world = MakeWorld("mujoco", def);
  MujocoRenderer a(def, 320, 240), b(def, 320, 240);
  PerspectiveCamera camera;
  EXPECT_EQ(a.RenderPerspective(world->Bodies(), camera).rgb,
            b.RenderPerspective(world->Bodies(), camera).rgb);
}

// The perspective view through the 2-D renderer (Renderer, view
// kPerspective): the overlay's marks at the pixels the camera projects
// their world points to, the legend in a panel of its own.
struct PerspectiveScene {
  WorldDef def = Scene({4.5, 1.5, 0});
  std::unique_ptr<World> world = MakeWorld("box2d", def);
  RenderOptions options;
  PerspectiveScene() {
    options.view = RenderView::kPerspective;
    options.legend = true;
  }
  // Where world point p lands in the image (the scene fills the part left
  // of the legend panel).
  Point3 Project(const Renderer& r, Point3 p) const {
    const int pw = r.options().width - r.options().legend_width;
    const CameraFrame frame = PerspectiveFrame(def.arena, r.options().camera, double(pw) / r.options().height);
    return ProjectToImage(frame, r.options().camera.fovy, pw, r.options().height, p);
  }
};

bool Greenish(Color c) { return c.g > c.r + 60 && c.g > c.b + 20; }
bool Vermillion(Color c) { return c.r > c.g + 60 && c.r > c.b + 100; }

// Whether any pixel within `r` of (x, y) passes `test`.
template <typename Test>
bool AnyNear(const Image& image, double x, double y, int r, Test test) {
  for (int j = static_cast<int>(y) - r; j <= static_cast<int>(y) + r; ++j) {
    for (int i = static_cast<int>(x) - r; i <= static_cast<int>(x) + r; ++i) {
      if (i >= 0 && j >= 0 && i < image.width && j < image.height && test(image.At(i, j))) return true;
    }
  }
  return false;
}

TEST(MujocoRenderTest, PerspectiveMarksASucceededTaskAtItsProjectedPixel) {
  PerspectiveScene s;
  Renderer renderer(s.options);
  RenderOverlay overlay;
  TaskMark task;
  task.label = "goal1 succeeded";
  task.place = {3, 4.5};
  task.has_place = true;
  task.outcome = TaskOutcome::kSucceeded;
  overlay.tasks.push_back(task);
  const Image image = renderer.Render(s.def, s.world->Bodies(), overlay);
  Keep(image, "perspective_marks");
  const Point3 at = s.Project(renderer, {3, 4.5, 0});
  EXPECT_TRUE(AnyNear(image, at.x, at.y, 4, Greenish));
  const Image plain = renderer.Render(s.def, s.world->Bodies());
  EXPECT_FALSE(AnyNear(plain, at.x, at.y, 4, Greenish));
  // Its label is placed off the projected bodies and inside the scene.
  bool found = false;
  for (const PixelBox& b : renderer.label_boxes()) {
    found |= b.x0 >= 0 && b.y0 >= 0 && b.x1 <= image.width - s.options.legend_width && b.y1 <= image.height &&
             std::abs((b.x0 + b.x1) / 2.0 - at.x) < 200 && std::abs((b.y0 + b.y1) / 2.0 - at.y) < 60;
  }
  EXPECT_TRUE(found);
}

TEST(MujocoRenderTest, PerspectiveLegendPanelHoldsTheTypeSwatchAndCoversNoBody) {
  PerspectiveScene s;
  Renderer renderer(s.options);
  const Image image = renderer.Render(s.def, s.world->Bodies());
  const PixelBox panel = renderer.LegendPanel();
  ASSERT_EQ(panel.x0, 640 - s.options.legend_width);
  // Every body's projected centre lies left of the panel.
  for (const BodyState& b : s.world->Bodies()) {
    EXPECT_LT(s.Project(renderer, {b.pose.x, b.pose.y, 0.1}).x, panel.x0) << b.id;
  }
  // The robot type's swatch (blue) is in the panel, the box's red is not.
  int blue = 0, red = 0;
  for (int y = panel.y0; y < panel.y1; ++y) {
    for (int x = panel.x0; x < panel.x1; ++x) blue += Bluish(image.At(x, y)), red += Reddish(image.At(x, y));
  }
  EXPECT_GT(blue, 50);
  EXPECT_EQ(red, 0);
  // Below the legend the panel is bare background: the scene stops at its
  // edge (drawn into the part left of it).
  int scene = 0;
  for (int y = panel.y1 / 2; y < panel.y1; ++y) {
    for (int x = panel.x0; x < panel.x1; ++x) {
      const Color c = image.At(x, y);
      const Color bg = s.options.background;
      scene += c.r != bg.r || c.g != bg.g || c.b != bg.b;
    }
  }
  EXPECT_EQ(scene, 0);
  // A field the view does not draw is not in its legend, even when asked.
  RenderOverlay overlay;
  overlay.legend = {{LegendSymbol::kRobot, {0, 114, 178, 255}, "scout"},
                    {LegendSymbol::kField, FieldColor(FieldKind::kCamera), "camera"}};
  const Image asked = renderer.Render(s.def, s.world->Bodies(), overlay);
  int orange = 0;
  for (int y = panel.y0; y < panel.y1; ++y) {
    for (int x = panel.x0; x < panel.x1; ++x) {
      const Color c = asked.At(x, y);
      orange += c.r > c.b + 80 && c.g > c.b + 40;
    }
  }
  EXPECT_EQ(orange, 0);
}

TEST(MujocoRenderTest, PerspectiveFailedRobotIsGreyWithTheFailureCross) {
  PerspectiveScene s;
  Renderer renderer(s.options);
  RenderOverlay overlay;
  overlay.failed_robots = {0};
  const Point3 roof = s.Project(renderer, {1, 3, MujocoRenderer::BodyHeight()});
  const Image failed = renderer.Render(s.def, s.world->Bodies(), overlay);
  Keep(failed, "perspective_failed");
  EXPECT_TRUE(Vermillion(failed.At(static_cast<int>(roof.x), static_cast<int>(roof.y))));
  EXPECT_FALSE(AnyNear(failed, roof.x, roof.y, 6, Bluish));
  const Image fine = renderer.Render(s.def, s.world->Bodies());
  EXPECT_TRUE(Bluish(fine.At(static_cast<int>(roof.x), static_cast<int>(roof.y))));
  EXPECT_FALSE(AnyNear(fine, roof.x, roof.y, 6, Vermillion));
}

TEST(MujocoRenderTest, PerspectiveGoalAreaTintsTheFloorAndAWatchedCircleIsDashed) {
  PerspectiveScene s;
  Renderer renderer(s.options);
  RenderOverlay overlay;
  TaskMark goal;
  goal.place = {3, 4.5};
  goal.has_place = true;
  goal.area = TaskArea::kGoal;
  goal.radius = 0.8;
  goal.color = {0, 114, 178, 255};
  TaskMark watch = goal;
  watch.place = {4.5, 4};
  watch.area = TaskArea::kWatch;
  watch.radius = 0.6;
  overlay.tasks = {goal, watch};
  const Image image = renderer.Render(s.def, s.world->Bodies(), overlay);
  Keep(image, "perspective_areas");
  const Image plain = renderer.Render(s.def, s.world->Bodies());
  // Inside the goal disc, off its centre's mark: the floor tinted blue.
  const Point3 inside = s.Project(renderer, {3.4, 4.5, 0});
  const Color tinted = image.At(static_cast<int>(inside.x), static_cast<int>(inside.y));
  const Color floor = plain.At(static_cast<int>(inside.x), static_cast<int>(inside.y));
  EXPECT_GT(tinted.b - tinted.r, floor.b - floor.r + 20) << int(tinted.r) << "," << int(tinted.b);
  // The rim is drawn; the watched circle's inside keeps the floor.
  const Point3 rim = s.Project(renderer, {3.8, 4.5, 0});
  EXPECT_TRUE(AnyNear(image, rim.x, rim.y, 2, Bluish));
  const Point3 watched = s.Project(renderer, {4.5, 4, 0});
  EXPECT_EQ(image.At(static_cast<int>(watched.x), static_cast<int>(watched.y)).r,
            plain.At(static_cast<int>(watched.x), static_cast<int>(watched.y)).r);
}

}  // namespace
}  // namespace coalesce::sim
