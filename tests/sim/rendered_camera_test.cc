// RenderedCameras (sim/rendered_camera.h): a camera reading from the pixels
// of the onboard image, against the geometric camera on the same scene.
#include "sim/rendered_camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sim/render_view.h"
#include "sim/rng.h"
#include "sim/sensors.h"
#include "sim/world_factory.h"
#include "sim/world_file.h"

namespace coalesce::sim {
namespace {

// Robot r1 at (1, 3) heading north-east, camera 90 deg wide at its front;
// a red and a green puck ahead, a grey pillar (background, no blob) beside them.
WorldDef Scene() {
  WorldDef def;
  def.name = "rendered_camera_test";
  def.arena.width = 6;
  def.arena.height = 6;
  RobotTypeDef type;
  type.name = "scout";
  type.color = {0, 114, 178};
  DeviceDef camera;
  camera.kind = "camera";
  camera.name = "eye";
  camera.mount = {0.2, 0, 0};
  camera.attributes = {{"fov", 90}, {"range", 5}, {"resolution_x", 240},
                       {"noise_range", 0}, {"noise_bearing", 0}};
  type.devices.push_back(camera);
  def.robot_types["scout"] = type;
  def.robots.push_back({"r1", "scout", {1, 3, M_PI / 4}, {}, -1});
  const auto puck = [&def](const char* id, Pose2 pose, Color c, const char* name) {
    ObjectDef o;
    o.id = id;
    o.kind = "puck";
    o.shape.kind = ShapeKind::kCircle;
    o.shape.radius = 0.15;
    o.pose = pose;
    o.mass = 1;
    o.color = c;
    o.color_name = name;
    def.objects.push_back(o);
  };
  puck("red_puck", {3, 4.2, 0}, {213, 94, 0}, "red");
  puck("green_puck", {2.2, 5, 0}, {0, 158, 115}, "green");
  ObstacleDef pillar;
  pillar.id = "pillar";
  pillar.shape.kind = ShapeKind::kCircle;
  pillar.shape.radius = 0.2;
  pillar.pose = {3.2, 3.6, 0};  // in the field, right of the red puck
  def.obstacles.push_back(pillar);
  ResolveDeviceDefaults(def);
  return def;
}

TEST(RenderedCameraTest, SeesEachColouredPuckWhereTheGeometricCameraDoes) {
  const WorldDef def = Scene();
  auto world = MakeWorld("mujoco", def);
  SensorSystem sensors(def, 1);
  sensors.Update(0, world->Bodies(), {});
  const CameraReading& geometric = sensors.Readings(0).Find("eye")->camera;
  RenderedCameras cameras(def);
  const CameraReading rendered =
      cameras.Read(0, def.robot_types.at("scout").devices[0], world->Bodies());
  ASSERT_EQ(geometric.blobs.size(), 2u);
  ASSERT_EQ(rendered.blobs.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(rendered.blobs[i].body, geometric.blobs[i].body);
    EXPECT_EQ(rendered.blobs[i].color_name, geometric.blobs[i].color_name);
    EXPECT_NEAR(rendered.blobs[i].bearing, geometric.blobs[i].bearing, 0.02);
    EXPECT_NEAR(rendered.blobs[i].angular_width, geometric.blobs[i].angular_width, 0.03);
    // A sphere's visible surface is its radius nearer than its centre.
    EXPECT_NEAR(rendered.blobs[i].distance, geometric.blobs[i].distance - 0.15, 0.08);
  }
  // Red is the one to the right (negative bearing): the pucks are told apart by colour.
  const CameraBlob& red = rendered.blobs[0].color_name == "red" ? rendered.blobs[0] : rendered.blobs[1];
  const CameraBlob& green = rendered.blobs[0].color_name == "green" ? rendered.blobs[0] : rendered.blobs[1];
  EXPECT_LT(red.bearing, green.bearing);
  EXPECT_EQ(cameras.last_image().width, 240);
  EXPECT_EQ(cameras.last_image().height, 180);
}

// A world file as a user writes it: one robot with two cameras on the same
// mount, one `model: rendered`, one geometric (the default), a red box ahead
// to the left. `noise` is both cameras' noise_bearing and noise_range.
WorldDef TwoCameraWorld(double noise = 0) {
  const std::string n = std::to_string(noise);
  return ParseWorld(R"(
arena: {width: 6, height: 6}
objects:
  - {id: crate, kind: box, shape: box, size: [0.4, 0.4], pose: [3, 3.5, 0.3], mass: 2, color: red}
robot_types:
  scout:
    color: [0, 114, 178]
    devices:
      - {kind: camera, name: pixels, model: rendered, fov: 60, range: 5, resolution_x: 320,
         noise_bearing: )" + n + ", noise_range: " + n + R"(}
      - {kind: camera, name: geometry, fov: 60, range: 5, resolution_x: 320,
         noise_bearing: )" + n + ", noise_range: " + n + R"(}
robots:
  - {id: r1, type: scout, pose: [1, 3, 0]}
)", "two_cameras.yaml").def;
}

// The tolerances of worlds/README.md (Rendering, onboard images): bearing
// within 0.025 rad, width within 0.02 rad; distance to the visible face,
// nearer than the centre.
TEST(RenderedCameraDeviceTest, ARenderedCameraAgreesWithTheGeometricOneOnEitherEngine) {
  const WorldDef def = TwoCameraWorld();
  ASSERT_EQ(def.robot_types.at("scout").devices[0].model, CameraModel::kRendered);
  ASSERT_EQ(def.robot_types.at("scout").devices[1].model, CameraModel::kGeometric);
  for (const char* engine : {"box2d", "mujoco"}) {
    SCOPED_TRACE(engine);
    auto world = MakeWorld(engine, def);
    SensorSystem sensors(def, 1);
    sensors.Update(0, world->Bodies(), {});
    const CameraReading& rendered = sensors.Readings(0).Find("pixels")->camera;
    const CameraReading& geometric = sensors.Readings(0).Find("geometry")->camera;
    ASSERT_EQ(rendered.blobs.size(), 1u);
    ASSERT_EQ(geometric.blobs.size(), 1u);
    const CameraBlob& r = rendered.blobs[0];
    const CameraBlob& g = geometric.blobs[0];
    EXPECT_EQ(r.body, world->ObjectBody(0));
    EXPECT_EQ(r.color_name, "red");
    EXPECT_GT(r.bearing, 0.1);  // to the left
    EXPECT_NEAR(r.bearing, g.bearing, 0.025);
    EXPECT_NEAR(r.angular_width, g.angular_width, 0.02);
    // The face is at least 0.2 m nearer than the centre (a box turned 0.3 rad).
    EXPECT_LT(r.distance, g.distance - 0.15);
    EXPECT_NEAR(r.distance, g.distance, 0.3);
  }
}

// At the device's rate, like any device: 10 Hz over one second of 60 Hz
// ticks is 10 readings, stamped at the same instants as the geometric one's.
TEST(RenderedCameraDeviceTest, ARenderedCameraReadsAtItsRate) {
  const WorldDef def = TwoCameraWorld();
  auto world = MakeWorld("box2d", def);
  SensorSystem sensors(def, 1);
  for (int tick = 0; tick < 60; ++tick) sensors.Update(tick / 60.0, world->Bodies(), {});
  const DeviceReading& rendered = *sensors.Readings(0).Find("pixels");
  const DeviceReading& geometric = *sensors.Readings(0).Find("geometry");
  EXPECT_EQ(rendered.updates, 10);
  EXPECT_EQ(rendered.updates, geometric.updates);
  EXPECT_EQ(rendered.stamp, geometric.stamp);
}

// Noise as for the geometric model: per blob a bearing, then a distance draw
// from the device's own stream (robot id / device name).
TEST(RenderedCameraDeviceTest, ARenderedCameraGetsTheDevicesSeededNoise) {
  const WorldDef exact = TwoCameraWorld(0), noisy = TwoCameraWorld(0.02);
  auto world = MakeWorld("box2d", exact);
  SensorSystem clean(exact, 7), seeded(noisy, 7);
  clean.Update(0, world->Bodies(), {});
  seeded.Update(0, world->Bodies(), {});
  const CameraBlob& c = clean.Readings(0).Find("pixels")->camera.blobs.at(0);
  const CameraBlob& s = seeded.Readings(0).Find("pixels")->camera.blobs.at(0);
  Rng stream = DeriveStream(7, "r1/pixels");
  const double bearing = stream.Normal(c.bearing, 0.02);
  const double distance = stream.Normal(c.distance, 0.02);
  EXPECT_NE(s.bearing, c.bearing);
  EXPECT_DOUBLE_EQ(s.bearing, bearing);
  EXPECT_DOUBLE_EQ(s.distance, distance);
  EXPECT_EQ(s.angular_width, c.angular_width);  // the geometric model adds none to widths either
}

}  // namespace
}  // namespace coalesce::sim

namespace coalesce::sim {
namespace {

void ReadView(const std::string& yaml, RenderView* view, PerspectiveCamera* camera) {
  const auto doc = Document::Parse(yaml, "render.yaml");
  ReadRenderView(doc->Root().Get("render"), view, camera);
}

TEST(RenderViewKeysTest, OrbitAndPoseCamerasAreRead) {
  RenderView view = RenderView::kTopDown;
  PerspectiveCamera camera;
  ReadView("render: {view: perspective, camera: {azimuth: 45, elevation: -30, distance: 12, look_at: [1, 2, 0]}}",
           &view, &camera);
  EXPECT_EQ(view, RenderView::kPerspective);
  EXPECT_EQ(camera.azimuth, 45);
  EXPECT_EQ(camera.elevation, -30);
  EXPECT_EQ(camera.distance, 12);
  EXPECT_TRUE(camera.look_at_given);
  EXPECT_EQ(camera.look_at.y, 2);
  PerspectiveCamera pose;
  ReadView("render: {view: perspective, camera: {position: [3, -2, 4], look_at: [3, 3, 0]}}", &view, &pose);
  EXPECT_TRUE(pose.has_position);
  EXPECT_EQ(pose.position.z, 4);
}

TEST(RenderViewKeysTest, BadCamerasAreRefusedAtTheirKey) {
  RenderView view = RenderView::kTopDown;
  PerspectiveCamera camera;
  const char* bad[] = {
      "render: {camera: {azimuth: 10}}",                                   // no view: perspective
      "render: {view: sideways}",                                          // unknown view
      "render: {view: perspective, camera: {elevation: -95}}",             // out of range
      "render: {view: perspective, camera: {position: [1, 1, 1]}}",        // pose without look_at
      "render: {view: perspective, camera: {position: [1, 1, 1], look_at: [0, 0, 0], azimuth: 3}}",
      "render: {view: perspective, camera: {zoom: 2}}",                    // unknown key
  };
  for (const char* yaml : bad) {
    view = RenderView::kTopDown;
    EXPECT_THROW(ReadView(yaml, &view, &camera), LoadError) << yaml;
  }
}

}  // namespace
}  // namespace coalesce::sim
