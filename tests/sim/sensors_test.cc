#include "sim/sensors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "sim/sensor_bench.h"
#include "sim/sensor_scene.h"
#include "sim/world_file.h"
#include "tests/sim/shapes.h"

namespace coalesce::sim {
namespace {

constexpr double kDeg = M_PI / 180;

using test::Box;
using test::Circle;
using test::Dev;

// A test scene: a 10 x 10 arena (walls on unless told), one robot type
// "bot" (a circle of radius 0.2 unless a shape is given) with `devices`,
// robots at `poses`. Bodies() comes from BodiesFromDef; tests append
// obstacles or objects to the definition before calling Bodies().
struct Scene {
  WorldDef def;
  explicit Scene(std::vector<DeviceDef> devices, std::vector<Pose2> poses, bool walls = true,
                 Shape shape = Circle(0.2)) {
    def.arena.walls = walls;
    RobotTypeDef type;
    type.name = "bot";
    type.shape = shape;
    type.devices = std::move(devices);
    def.robot_types["bot"] = type;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      RobotDef r;
      r.id = "r" + std::to_string(i);
      r.type = "bot";
      r.pose = poses[i];
      def.robots.push_back(r);
    }
  }
  void AddObstacle(Shape shape, Pose2 pose) {
    ObstacleDef o;
    o.id = "o" + std::to_string(def.obstacles.size());
    o.shape = shape;
    o.pose = pose;
    def.obstacles.push_back(o);
  }
  void AddObject(Shape shape, Pose2 pose, const std::string& color_name, int fiducial_id = -1) {
    ObjectDef o;
    o.id = "obj" + std::to_string(def.objects.size());
    o.shape = shape;
    o.pose = pose;
    o.color_name = color_name;
    o.fiducial_id = fiducial_id;
    def.objects.push_back(o);
  }
  std::vector<BodyState> Bodies() const { return BodiesFromDef(def); }
};

int RobotBodyIndex(const std::vector<BodyState>& bodies, int robot) {
  for (std::size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].kind == BodyKind::kRobot && bodies[i].index == robot) return static_cast<int>(i);
  return -1;
}

const DeviceReading& Reading(const SensorSystem& s, int robot, const std::string& name) {
  const DeviceReading* d = s.Readings(robot).Find(name);
  EXPECT_NE(d, nullptr) << name;
  return *d;
}

// The fiducial ids that robot 0's device `name` sees after one update.
std::vector<int> SeenIds(const Scene& scene, const std::vector<BodyState>& bodies,
                         const std::string& name = "fiducial") {
  SensorSystem s(scene.def, 1);
  s.Update(0, bodies, {});
  std::vector<int> ids;
  for (const FiducialDetection& d : Reading(s, 0, name).fiducial.detections)
    ids.push_back(d.fiducial_id);
  return ids;
}

const std::map<std::string, double> kNoiselessFiducial = {
    {"fov", 180}, {"range", 4}, {"noise_range", 0}, {"noise_bearing", 0}, {"noise_heading", 0}};

// ---------------------------------------------------------------- fiducial

TEST(Fiducial, ReportsRangeBearingHeadingAndQualityOfAVisibleRobot) {
  Scene scene({Dev("fiducial", kNoiselessFiducial)}, {{5, 5, 0}, {7, 6, 0.3}, {2, 5, 0}});
  SensorSystem s(scene.def, 1);
  s.Update(0, scene.Bodies(), {});
  const DeviceReading& r = Reading(s, 0, "fiducial");
  ASSERT_TRUE(r.valid);
  ASSERT_EQ(r.fiducial.detections.size(), 1u);  // robot 2 is behind (bearing 180 deg)
  const FiducialDetection& d = r.fiducial.detections[0];
  EXPECT_EQ(d.fiducial_id, 2);  // index + 1
  EXPECT_NEAR(d.range, std::sqrt(5.0), 1e-12);
  EXPECT_NEAR(d.bearing, std::atan2(1, 2), 1e-12);
  EXPECT_NEAR(d.heading, 0.3, 1e-12);
  EXPECT_NEAR(d.quality, FiducialQuality(std::sqrt(5.0), std::atan2(1, 2), 4, M_PI, 2, 2), 1e-12);
  EXPECT_NEAR(d.quality, (1 - 5.0 / 16) * (1 - std::pow(std::atan2(1, 2) / (M_PI / 2), 2)), 1e-12);
}

TEST(Fiducial, MountPoseDefinesTheSensorFrame) {
  // Mounted 0.1 m ahead and facing backwards on a robot heading north.
  Scene scene({Dev("fiducial", kNoiselessFiducial, "", {0.1, 0, M_PI})},
              {{5, 5, M_PI / 2}, {5, 3, 0}});
  SensorSystem s(scene.def, 1);
  s.Update(0, scene.Bodies(), {});
  const auto& dets = Reading(s, 0, "fiducial").fiducial.detections;
  ASSERT_EQ(dets.size(), 1u);
  EXPECT_NEAR(dets[0].range, 2.1, 1e-12);
  EXPECT_NEAR(dets[0].bearing, 0, 1e-12);
  EXPECT_NEAR(dets[0].heading, WrapAngle(0 - 1.5 * M_PI), 1e-12);
}

TEST(Fiducial, RobotBehindAnotherRobotIsNotSeen) {
  Scene scene({Dev("fiducial", kNoiselessFiducial)}, {{5, 5, 0}, {6, 5, 0}, {8, 5, 0}});
  EXPECT_EQ(SeenIds(scene, scene.Bodies()), std::vector<int>({2}));
}

TEST(Fiducial, RobotBehindAnObstacleIsNotSeen) {
  Scene scene({Dev("fiducial", kNoiselessFiducial)}, {{5, 5, 0}, {8, 5, 0}, {6, 7, 0}});
  scene.AddObstacle(Box(0.2, 1), {6.5, 5, 0});
  EXPECT_EQ(SeenIds(scene, scene.Bodies()), std::vector<int>({3}));
}

TEST(Fiducial, RobotBehindAWallIsNotSeen) {
  Scene scene({Dev("fiducial", kNoiselessFiducial)}, {{5, 5, 0}, {8, 5, 0}, {6, 7, 0}});
  std::vector<BodyState> bodies = scene.Bodies();
  // An interior wall across x = 6.5, listed first as a backend would.
  bodies.insert(bodies.begin(), MakeWallBody(4, {6.5, 5}, {0.05, 1.5}));
  EXPECT_EQ(SeenIds(scene, bodies), std::vector<int>({3}));
}

TEST(Fiducial, EdgeOfRange) {
  for (auto [distance, seen] : {std::pair{3.99, true}, std::pair{4.01, false}}) {
    Scene scene({Dev("fiducial", kNoiselessFiducial)}, {{1, 5, 0}, {1 + distance, 5, 0}});
    EXPECT_EQ(SeenIds(scene, scene.Bodies()).size(), seen ? 1u : 0u) << distance;
  }
}

TEST(Fiducial, EdgeOfFieldOfView) {
  auto attrs = kNoiselessFiducial;
  attrs["fov"] = 90;
  for (auto [deg, seen] : {std::pair{44.9, true}, std::pair{45.1, false}, std::pair{-44.9, true},
                           std::pair{-45.1, false}}) {
    const double a = deg * kDeg;
    Scene scene({Dev("fiducial", attrs)}, {{5, 5, 0}, {5 + 2 * std::cos(a), 5 + 2 * std::sin(a), 0}});
    EXPECT_EQ(SeenIds(scene, scene.Bodies()).size(), seen ? 1u : 0u) << deg;
  }
}

TEST(Fiducial, LargeTargetSeenPastASmallOccluderButNotPastAWideOne) {
  // A 2 m wide crate carrying fiducial 7, its centre hidden by a thin post:
  // the silhouette rule counts it as seen; a wall wider than it hides it.
  Scene scene({Dev("fiducial", kNoiselessFiducial)}, {{1, 5, 0}});
  scene.AddObject(Box(0.3, 1.0), {4.5, 5, 0}, "", 7);
  scene.AddObstacle(Circle(0.1), {2.5, 5, 0});
  EXPECT_EQ(SeenIds(scene, scene.Bodies()), std::vector<int>({7}));
  Scene hidden = scene;
  hidden.AddObstacle(Box(0.05, 1.2), {3, 5, 0});
  EXPECT_TRUE(SeenIds(hidden, hidden.Bodies()).empty());
}

TEST(Fiducial, NoiseMatchesTheConfiguredModel) {
  Scene scene({Dev("fiducial", {{"fov", 180},
                                {"range", 4},
                                {"noise_range", 0.05},
                                {"noise_bearing", 0.02},
                                {"noise_heading", 0.03}})},
              {{5, 5, 0}, {7, 5, 0.5}});
  SensorSystem s(scene.def, 42);
  const std::vector<BodyState> bodies = scene.Bodies();
  const int n = 10000;
  double sr = 0, sr2 = 0, sb = 0, sb2 = 0, sh = 0, sh2 = 0;
  for (int k = 0; k < n; ++k) {
    s.Update(k * 0.1, bodies, {});
    const auto& dets = Reading(s, 0, "fiducial").fiducial.detections;
    ASSERT_EQ(dets.size(), 1u);
    const double er = dets[0].range - 2, eb = dets[0].bearing, eh = dets[0].heading - 0.5;
    sr += er; sr2 += er * er;
    sb += eb; sb2 += eb * eb;
    sh += eh; sh2 += eh * eh;
  }
  auto check = [&](double sum, double sum2, double sd, const char* what) {
    const double mean = sum / n, var = sum2 / n - mean * mean;
    EXPECT_NEAR(mean, 0, 4 * sd / std::sqrt(n)) << what;
    EXPECT_NEAR(std::sqrt(var), sd, 0.03 * sd) << what;
  };
  check(sr, sr2, 0.05, "range");
  check(sb, sb2, 0.02, "bearing");
  check(sh, sh2, 0.03, "heading");
}

// ----------------------------------------------------------------- quality

TEST(FiducialQualityModel, MonotoneBoundedAndExactAtTheEnds) {
  const double range = 4, fov = M_PI;
  EXPECT_DOUBLE_EQ(FiducialQuality(0, 0, range, fov, 2, 2), 1.0);
  EXPECT_DOUBLE_EQ(FiducialQuality(range, 0, range, fov, 2, 2), 0.0);
  EXPECT_DOUBLE_EQ(FiducialQuality(1, fov / 2, range, fov, 2, 2), 0.0);
  EXPECT_DOUBLE_EQ(FiducialQuality(2, 0, range, fov, 1, 1), 0.5);
  EXPECT_DOUBLE_EQ(FiducialQuality(2, fov / 4, range, fov, 2, 2), 0.75 * 0.75);
  for (double a : {0.5, 1.0, 2.0, 4.0}) {
    for (double b : {0.5, 1.0, 3.0}) {
      double prev_d = 2;
      for (double d = 0; d <= 5; d += 0.05) {
        const double q = FiducialQuality(d, 0.3, range, fov, a, b);
        EXPECT_GE(q, 0);
        EXPECT_LE(q, 1);
        EXPECT_LE(q, prev_d + 1e-15);  // falls with distance
        prev_d = q;
      }
      double prev_b = 2;
      for (double bearing = 0; bearing <= 2; bearing += 0.02) {
        const double q = FiducialQuality(1.5, -bearing, range, fov, a, b);
        EXPECT_GE(q, 0);
        EXPECT_LE(q, 1);
        EXPECT_LE(q, prev_b + 1e-15);  // falls off the axis, either side
        EXPECT_DOUBLE_EQ(q, FiducialQuality(1.5, bearing, range, fov, a, b));
        prev_b = q;
      }
    }
  }
}

// ------------------------------------------------------------------ camera

TEST(Camera, SeesColouredPuckWithSizeAndDistance) {
  Scene scene({Dev("camera", {{"fov", 60}, {"range", 6}, {"resolution_x", 320},
                              {"noise_range", 0}, {"noise_bearing", 0}})},
              {{5, 5, 0}, {9, 6, 0}, {6, 6.5, 0}});
  scene.AddObject(Circle(0.1), {7, 5, 0}, "red");          // seen
  scene.AddObject(Circle(0.1), {7, 4, 0}, "");             // no colour, no fiducial
  scene.AddObject(Circle(0.1), {5, 7, 0}, "blue");         // out of fov
  SensorSystem s(scene.def, 1);
  const std::vector<BodyState> bodies = scene.Bodies();
  s.Update(0, bodies, {});
  const auto& blobs = Reading(s, 0, "camera").camera.blobs;
  ASSERT_EQ(blobs.size(), 2u);
  EXPECT_EQ(blobs[0].color_name, "red");
  EXPECT_EQ(blobs[0].fiducial_id, -1);
  EXPECT_NEAR(blobs[0].bearing, 0, 1e-12);
  EXPECT_NEAR(blobs[0].distance, 2, 1e-12);
  EXPECT_NEAR(blobs[0].angular_width, 2 * std::asin(0.1 / 2), 1e-12);
  EXPECT_NEAR(blobs[0].width_px, 2 * std::asin(0.1 / 2) / (60 * kDeg) * 320, 1e-9);
  // Robot 1 (fiducial 2) at bearing 14 deg is seen; robot 2 at 56 deg is not.
  EXPECT_EQ(blobs[1].body, RobotBodyIndex(bodies, 1));
  EXPECT_EQ(blobs[1].fiducial_id, 2);
  EXPECT_NEAR(blobs[1].bearing, std::atan2(1, 4), 1e-12);
  EXPECT_NEAR(blobs[1].distance, std::hypot(4, 1), 1e-12);
}

TEST(Camera, SeesFiducialRobotsAndNotOccludedOnes) {
  Scene scene({Dev("camera", {{"fov", 60}, {"range", 6}, {"noise_range", 0}, {"noise_bearing", 0}})},
              {{5, 5, 0}, {7, 5.5, 0}, {9, 5, 0}});
  scene.AddObstacle(Box(0.2, 0.6), {8, 5, 0});  // hides robot 2
  scene.AddObject(Circle(0.1), {6.5, 4.5, 0}, "green");
  SensorSystem s(scene.def, 1);
  const std::vector<BodyState> bodies = scene.Bodies();
  s.Update(0, bodies, {});
  const auto& blobs = Reading(s, 0, "camera").camera.blobs;
  ASSERT_EQ(blobs.size(), 2u);
  EXPECT_EQ(blobs[0].color_name, "green");
  EXPECT_EQ(blobs[1].body, RobotBodyIndex(bodies, 1));
  EXPECT_EQ(blobs[1].fiducial_id, 2);
  EXPECT_EQ(blobs[1].color_name, "");
  EXPECT_NEAR(blobs[1].bearing, std::atan2(0.5, 2), 1e-12);
  EXPECT_NEAR(blobs[1].angular_width, 2 * std::asin(0.2 / std::hypot(2, 0.5)), 1e-12);
}

TEST(Camera, ApparentWidthOfBoxesFarAndClose) {
  const std::map<std::string, double> attrs = {
      {"fov", 60}, {"range", 6}, {"noise_range", 0}, {"noise_bearing", 0}};
  // A 0.4 x 2 m crate face on: far, its near corners (d - 0.2, +-1) bound it;
  // at 0.5 m (inside its corners' bounding circle) the same corners do.
  for (double d : {4.0, 0.5}) {
    Scene scene({Dev("camera", attrs)}, {{2, 5, 0}});
    scene.AddObject(Box(0.2, 1.0), {2 + d, 5, 0}, "red");
    SensorSystem s(scene.def, 1);
    s.Update(0, scene.Bodies(), {});
    const auto& blobs = Reading(s, 0, "camera").camera.blobs;
    ASSERT_EQ(blobs.size(), 1u) << d;
    EXPECT_NEAR(blobs[0].angular_width, 2 * std::atan2(1.0, d - 0.2), 1e-12) << d;
  }
  // Turned 90 degrees the same crate shows its 0.4 m side: corners (d - 1, +-0.2).
  Scene scene({Dev("camera", attrs)}, {{2, 5, 0}});
  scene.AddObject(Box(0.2, 1.0), {6, 5, M_PI / 2}, "red");
  SensorSystem s(scene.def, 1);
  s.Update(0, scene.Bodies(), {});
  ASSERT_EQ(Reading(s, 0, "camera").camera.blobs.size(), 1u);
  EXPECT_NEAR(Reading(s, 0, "camera").camera.blobs[0].angular_width, 2 * std::atan2(0.2, 3.0), 1e-12);
}

TEST(Camera, EdgeOfRangeAndFieldOfView) {
  const std::map<std::string, double> attrs = {
      {"fov", 60}, {"range", 6}, {"noise_range", 0}, {"noise_bearing", 0}};
  struct Case {
    double distance, deg;
    bool seen;
  };
  for (const Case& c : {Case{5.99, 0, true}, Case{6.01, 0, false}, Case{3, 29.9, true},
                        Case{3, 30.1, false}, Case{3, -29.9, true}, Case{3, -30.1, false}}) {
    Scene scene({Dev("camera", attrs)}, {{2, 5, 0}});
    const double a = c.deg * kDeg;
    scene.AddObject(Circle(0.1), {2 + c.distance * std::cos(a), 5 + c.distance * std::sin(a), 0},
                    "red");
    SensorSystem s(scene.def, 1);
    s.Update(0, scene.Bodies(), {});
    EXPECT_EQ(Reading(s, 0, "camera").camera.blobs.size(), c.seen ? 1u : 0u)
        << c.distance << " m at " << c.deg << " deg";
  }
}

TEST(Camera, DistanceNoiseMatchesTheModel) {
  Scene scene({Dev("camera", {{"noise_range", 0.1}, {"noise_bearing", 0.01}})}, {{5, 5, 0}});
  scene.AddObject(Circle(0.1), {8, 5, 0}, "red");
  SensorSystem s(scene.def, 9);
  const std::vector<BodyState> bodies = scene.Bodies();
  const int n = 10000;
  double sum = 0, sum2 = 0, bsum = 0, bsum2 = 0;
  for (int k = 0; k < n; ++k) {
    s.Update(k * 0.1, bodies, {});
    const auto& blobs = Reading(s, 0, "camera").camera.blobs;
    ASSERT_EQ(blobs.size(), 1u);
    const double e = blobs[0].distance - 3;
    sum += e;
    sum2 += e * e;
    bsum += blobs[0].bearing;
    bsum2 += blobs[0].bearing * blobs[0].bearing;
  }
  EXPECT_NEAR(sum / n, 0, 4 * 0.1 / 100);
  EXPECT_NEAR(std::sqrt(sum2 / n - (sum / n) * (sum / n)), 0.1, 0.003);
  EXPECT_NEAR(bsum / n, 0, 4 * 0.01 / 100);
  EXPECT_NEAR(std::sqrt(bsum2 / n - (bsum / n) * (bsum / n)), 0.01, 0.0003);
}

// ------------------------------------------------------------------- laser

// Distance from p along direction a to the inner face of the 10 x 10 arena.
double ArenaDistance(Vec2 p, double a) {
  const double c = std::cos(a), s = std::sin(a);
  double t = 1e9;
  if (c > 1e-12) t = std::min(t, (10 - p.x) / c);
  if (c < -1e-12) t = std::min(t, -p.x / c);
  if (s > 1e-12) t = std::min(t, (10 - p.y) / s);
  if (s < -1e-12) t = std::min(t, -p.y / s);
  return t;
}

TEST(Laser, BeamsEqualAnalyticDistancesToWallsAndCircles) {
  Scene scene({Dev("laser", {{"fov", 180}, {"range", 20}, {"beams", 17}, {"noise_range", 0}})},
              {{4, 3, 0.2}, {7.5, 3 + 3.5 * std::tan(0.2), 0}});
  SensorSystem s(scene.def, 1);
  const std::vector<BodyState> bodies = scene.Bodies();
  s.Update(0, bodies, {});
  const RangeScan& scan = Reading(s, 0, "laser").scan;
  ASSERT_EQ(scan.ranges.size(), 17u);
  for (int i = 0; i < 17; ++i) {
    const double bearing = -M_PI / 2 + i * M_PI / 16;
    EXPECT_NEAR(scan.bearings[i], bearing, 1e-12);
    if (i == 8) {
      // The axis beam meets robot 1 (radius 0.2) straight on.
      EXPECT_EQ(scan.hit_body[i], RobotBodyIndex(bodies, 1));
      EXPECT_NEAR(scan.ranges[i], 3.5 / std::cos(0.2) - 0.2, 1e-9);
    } else {
      EXPECT_LT(scan.hit_body[i], 4) << "beam " << i << " should hit a wall";
      EXPECT_NEAR(scan.ranges[i], ArenaDistance({4, 3}, 0.2 + bearing), 1e-9) << "beam " << i;
    }
  }
}

TEST(Laser, MaxRangeWhenNothingIsHitAndSixteenBeamSpacing) {
  Scene scene({Dev("laser", {{"range", 3}, {"noise_range", 0.05}})}, {{5, 5, 0}}, false);
  SensorSystem s(scene.def, 1);
  s.Update(0, scene.Bodies(), {});
  const RangeScan& scan = Reading(s, 0, "laser").scan;
  ASSERT_EQ(scan.ranges.size(), 16u);  // default beams
  for (int i = 0; i < 16; ++i) {
    EXPECT_EQ(scan.ranges[i], 3.0);  // no noise on a miss
    EXPECT_EQ(scan.hit_body[i], -1);
    EXPECT_NEAR(scan.bearings[i], -M_PI / 2 + i * M_PI / 15, 1e-12);
  }
  EXPECT_EQ(scan.max_range, 3.0);
}

TEST(Laser, FullCircleBeamsDoNotOverlap) {
  Scene scene({Dev("laser", {{"fov", 360}, {"beams", 8}, {"noise_range", 0}})}, {{5, 5, 0}});
  SensorSystem s(scene.def, 1);
  s.Update(0, scene.Bodies(), {});
  const RangeScan& scan = Reading(s, 0, "laser").scan;
  for (int i = 0; i < 8; ++i) {
    EXPECT_NEAR(scan.bearings[i], WrapAngle(-M_PI + i * M_PI / 4), 1e-12);
    EXPECT_NEAR(scan.ranges[i], ArenaDistance({5, 5}, scan.bearings[i]), 1e-9);
  }
}

TEST(Laser, RangeNoiseMatchesTheModel) {
  Scene scene({Dev("laser", {{"fov", 180}, {"beams", 3}, {"range", 8}, {"noise_range", 0.02}})},
              {{5, 5, 0}});
  SensorSystem s(scene.def, 3);
  const std::vector<BodyState> bodies = scene.Bodies();
  const int n = 10000;
  double sum = 0, sum2 = 0;
  for (int k = 0; k < n; ++k) {
    s.Update(k * 0.1, bodies, {});
    const double e = Reading(s, 0, "laser").scan.ranges[1] - 5;  // axis beam onto the east wall
    sum += e;
    sum2 += e * e;
  }
  EXPECT_NEAR(sum / n, 0, 4 * 0.02 / 100);
  EXPECT_NEAR(std::sqrt(sum2 / n - (sum / n) * (sum / n)), 0.02, 0.0006);
}

TEST(Laser, DetectMotionFindsTheBeamsThatChanged) {
  Scene scene({Dev("laser", {{"fov", 180}, {"beams", 17}, {"noise_range", 0}})},
              {{2, 5, 0}, {6, 5, 0}});
  SensorSystem s(scene.def, 1);
  std::vector<BodyState> bodies = scene.Bodies();
  s.Update(0, bodies, {});
  const RangeScan before = Reading(s, 0, "laser").scan;
  EXPECT_TRUE(DetectMotion(before, before, 0.05).empty());
  bodies[RobotBodyIndex(bodies, 1)].pose.x = 4;  // the intruder comes 2 m closer
  s.Update(0.1, bodies, {});
  const RangeScan after = Reading(s, 0, "laser").scan;
  const std::vector<MotionBeam> moved = DetectMotion(before, after, 0.05);
  ASSERT_EQ(moved.size(), 1u);
  EXPECT_EQ(moved[0].beam, 8);
  EXPECT_NEAR(moved[0].bearing, 0, 1e-12);
  EXPECT_NEAR(moved[0].previous, 3.8, 1e-9);
  EXPECT_NEAR(moved[0].current, 1.8, 1e-9);
  EXPECT_TRUE(DetectMotion(before, after, 2.5).empty());
}

// ------------------------------------------------------------------- sonar

TEST(Sonar, RingOfNearestEchoes) {
  Scene scene({Dev("sonar", {{"count", 4}, {"fov", 30}, {"rays", 3}, {"noise_range", 0}})},
              {{5, 5, 0}, {5.5, 7, 0}});
  SensorSystem s(scene.def, 1);
  const std::vector<BodyState> bodies = scene.Bodies();
  s.Update(0, bodies, {});
  const RangeScan& scan = Reading(s, 0, "sonar").scan;
  ASSERT_EQ(scan.ranges.size(), 4u);
  EXPECT_NEAR(scan.ranges[0], 5, 1e-9);  // east wall, on the axis ray
  EXPECT_NEAR(scan.ranges[2], 5, 1e-9);  // west wall
  EXPECT_NEAR(scan.ranges[3], 5, 1e-9);  // south wall
  // North: robot 1 sits 0.5 m east of the axis; the ray at -10 deg (towards
  // east of north) meets it. Nearest echo = that ray's analytic entry.
  const double a = M_PI / 2 - 10 * kDeg;
  const Vec2 d{std::cos(a), std::sin(a)}, m{5 - 5.5, 5 - 7};
  const double b = Dot(m, d), c = Dot(m, m) - 0.04;
  EXPECT_NEAR(scan.ranges[1], -b - std::sqrt(b * b - c), 1e-9);
  EXPECT_EQ(scan.hit_body[1], RobotBodyIndex(bodies, 1));
  EXPECT_NEAR(scan.bearings[1], M_PI / 2, 1e-12);
}

// ------------------------------------------------------------ gps, odometry

TEST(Gps, NoiseMatchesTheModel) {
  Scene scene({Dev("gps", {{"noise_xy", 0.1}, {"noise_theta", 0.05}})}, {{3, 4, 1}});
  SensorSystem s(scene.def, 5);
  const std::vector<BodyState> bodies = scene.Bodies();
  const int n = 10000;
  double sx = 0, sx2 = 0, sy = 0, sy2 = 0, st = 0, st2 = 0;
  for (int k = 0; k < n; ++k) {
    s.Update(k * 0.1, bodies, {});
    const Pose2 p = Reading(s, 0, "gps").pose.pose;
    sx += p.x - 3; sx2 += (p.x - 3) * (p.x - 3);
    sy += p.y - 4; sy2 += (p.y - 4) * (p.y - 4);
    st += p.theta - 1; st2 += (p.theta - 1) * (p.theta - 1);
  }
  auto sd = [&](double s1, double s2) { return std::sqrt(s2 / n - (s1 / n) * (s1 / n)); };
  EXPECT_NEAR(sx / n, 0, 0.004);
  EXPECT_NEAR(sy / n, 0, 0.004);
  EXPECT_NEAR(st / n, 0, 0.002);
  EXPECT_NEAR(sd(sx, sx2), 0.1, 0.003);
  EXPECT_NEAR(sd(sy, sy2), 0.1, 0.003);
  EXPECT_NEAR(sd(st, st2), 0.05, 0.0015);
}

// Drives robot 0 on a circle (v = 0.5 m/s, w = 0.2 rad/s) for `seconds` at
// 60 Hz, with the true pose from the closed form, and returns the final
// odometry pose; `truth` gets the final true pose.
Pose2 DriveCircle(const Scene& scene, std::uint64_t seed, double seconds, Pose2* truth) {
  SensorSystem s(scene.def, seed);
  std::vector<BodyState> bodies = scene.Bodies();
  BodyState& b = bodies[RobotBodyIndex(bodies, 0)];
  const Pose2 start = b.pose;
  const double v = 0.5, w = 0.2;
  const int ticks = static_cast<int>(seconds * 60);
  for (int k = 0; k <= ticks; ++k) {
    const double t = k / 60.0;
    b.pose.theta = start.theta + w * t;
    b.pose.x = start.x + v / w * (std::sin(b.pose.theta) - std::sin(start.theta));
    b.pose.y = start.y - v / w * (std::cos(b.pose.theta) - std::cos(start.theta));
    b.velocity = {v * std::cos(b.pose.theta), v * std::sin(b.pose.theta)};
    b.angular_velocity = k == 0 ? 0 : w;
    s.Update(t, bodies, {});
  }
  *truth = b.pose;
  return Reading(s, 0, "odometry").pose.pose;
}

TEST(Odometry, NoiselessOdometryFollowsTheTruePath) {
  Scene scene({Dev("odometry", {{"noise_v", 0}, {"noise_w", 0}, {"rate", 60}})}, {{5, 5, 0.3}});
  Pose2 truth;
  const Pose2 odo = DriveCircle(scene, 1, 5, &truth);
  EXPECT_NEAR(odo.x, truth.x, 1e-9);
  EXPECT_NEAR(odo.y, truth.y, 1e-9);
  EXPECT_NEAR(odo.theta, WrapAngle(truth.theta), 1e-9);
}

TEST(Odometry, NoisyOdometryDriftsReproducibly) {
  Scene scene({Dev("odometry", {{"noise_v", 0.2}, {"noise_w", 0.2}})}, {{5, 5, 0}});
  Pose2 truth;
  const Pose2 a = DriveCircle(scene, 1, 10, &truth);
  const Pose2 again = DriveCircle(scene, 1, 10, &truth);
  const Pose2 other = DriveCircle(scene, 2, 10, &truth);
  EXPECT_GT(std::hypot(a.x - truth.x, a.y - truth.y), 1e-3);
  EXPECT_LT(std::hypot(a.x - truth.x, a.y - truth.y), 1.0);
  EXPECT_EQ(a.x, again.x);
  EXPECT_EQ(a.theta, again.theta);
  EXPECT_NE(a.x, other.x);
}

// ------------------------------------------------------------------ bumper

TEST(Bumper, ContactSideInTheBodyFrame) {
  // A box robot facing north: its front is +y, its left is -x (west).
  Scene scene({Dev("bumper")}, {{5, 5, M_PI / 2}, {2, 2, 0}}, true, Box(0.25, 0.2));
  SensorSystem s(scene.def, 1);
  const std::vector<BodyState> bodies = scene.Bodies();
  const int self = RobotBodyIndex(bodies, 0), other = RobotBodyIndex(bodies, 1);
  struct Case {
    Vec2 point;
    BumpSide side;
  };
  for (const Case& c : {Case{{5, 5.25}, BumpSide::kFront}, Case{{5.05, 4.75}, BumpSide::kBack},
                        Case{{4.8, 5.1}, BumpSide::kLeft}, Case{{5.2, 4.9}, BumpSide::kRight}}) {
    for (bool robot_is_a : {true, false}) {
      Contact contact;
      contact.body_a = robot_is_a ? self : other;
      contact.body_b = robot_is_a ? other : self;
      contact.point = c.point;
      s.Update(0, bodies, {contact});
      const BumperReading& b = Reading(s, 0, "bumper").bumper;
      EXPECT_TRUE(b.contact);
      ASSERT_EQ(b.contacts.size(), 1u);
      EXPECT_EQ(b.contacts[0].side, c.side) << BumpSideName(c.side);
      EXPECT_EQ(b.contacts[0].body, other);
      EXPECT_EQ(b.front, c.side == BumpSide::kFront);
      EXPECT_EQ(b.back, c.side == BumpSide::kBack);
      EXPECT_EQ(b.left, c.side == BumpSide::kLeft);
      EXPECT_EQ(b.right, c.side == BumpSide::kRight);
      // Robot 1 has a bumper too and sees the same contact.
      EXPECT_TRUE(Reading(s, 1, "bumper").bumper.contact);
    }
  }
  s.Update(0, bodies, {});
  EXPECT_FALSE(Reading(s, 0, "bumper").bumper.contact);
  EXPECT_TRUE(Reading(s, 0, "bumper").bumper.contacts.empty());
}

// --------------------------------------------------- rates and determinism

TEST(Scheduling, EachDeviceRunsAtItsOwnRate) {
  Scene scene({Dev("bumper"), Dev("laser", {{"rate", 10}}), Dev("camera", {{"rate", 5}}),
               Dev("gps", {{"rate", 7}}), Dev("fiducial", {{"rate", 60}})},
              {{5, 5, 0}});
  SensorSystem s(scene.def, 1);
  const std::vector<BodyState> bodies = scene.Bodies();
  std::vector<double> laser_stamps;
  for (int k = 0; k < 60; ++k) {
    double t = 0;
    for (int j = 0; j < k; ++j) t += 1.0 / 60;  // accumulated, as a stepping loop would
    s.Update(t, bodies, {});
    const DeviceReading& laser = Reading(s, 0, "laser");
    if (laser_stamps.empty() || laser.stamp != laser_stamps.back()) laser_stamps.push_back(laser.stamp);
  }
  EXPECT_EQ(Reading(s, 0, "bumper").updates, 60);
  EXPECT_EQ(Reading(s, 0, "laser").updates, 10);
  EXPECT_EQ(Reading(s, 0, "camera").updates, 5);
  EXPECT_EQ(Reading(s, 0, "gps").updates, 7);
  EXPECT_EQ(Reading(s, 0, "fiducial").updates, 60);
  ASSERT_EQ(laser_stamps.size(), 10u);
  for (int i = 0; i < 10; ++i) EXPECT_NEAR(laser_stamps[i], i * 0.1, 1e-9);
  EXPECT_EQ(s.DeviceUpdates(), 60 + 10 + 5 + 7 + 60);
}

TEST(Scheduling, ALateUpdateRunsOnceAndKeepsThePhase) {
  Scene scene({Dev("laser", {{"rate", 10}})}, {{5, 5, 0}});
  SensorSystem s(scene.def, 1);
  const std::vector<BodyState> bodies = scene.Bodies();
  s.Update(0, bodies, {});
  s.Update(0.35, bodies, {});  // 0.1, 0.2, 0.3 missed: one update
  s.Update(0.38, bodies, {});  // next due 0.4
  EXPECT_EQ(Reading(s, 0, "laser").updates, 2);
  s.Update(0.4, bodies, {});
  EXPECT_EQ(Reading(s, 0, "laser").updates, 3);
}

std::vector<double> NoisyFiducialRanges(std::uint64_t seed, const std::string& device) {
  Scene scene({Dev("fiducial", {{"noise_range", 0.05}}, "fid_a"),
               Dev("fiducial", {{"noise_range", 0.05}}, "fid_b")},
              {{5, 5, 0}, {7, 5, 0}});
  SensorSystem s(scene.def, seed);
  const std::vector<BodyState> bodies = scene.Bodies();
  std::vector<double> out;
  for (int k = 0; k < 20; ++k) {
    s.Update(k * 0.1, bodies, {});
    out.push_back(Reading(s, 0, device).fiducial.detections.at(0).range);
  }
  return out;
}

TEST(Determinism, SameSeedSameReadingsDifferentNamesDifferentStreams) {
  EXPECT_EQ(NoisyFiducialRanges(7, "fid_a"), NoisyFiducialRanges(7, "fid_a"));
  EXPECT_NE(NoisyFiducialRanges(7, "fid_a"), NoisyFiducialRanges(7, "fid_b"));
  EXPECT_NE(NoisyFiducialRanges(7, "fid_a"), NoisyFiducialRanges(8, "fid_a"));
}

TEST(Determinism, ResetReplaysTheSameReadings) {
  Scene scene({Dev("laser"), Dev("gps")}, {{5, 5, 0}, {7, 5, 0}});
  SensorSystem s(scene.def, 3);
  const std::vector<BodyState> bodies = scene.Bodies();
  auto run = [&] {
    std::vector<double> v;
    for (int k = 0; k < 5; ++k) {
      s.Update(k * 0.1, bodies, {});
      for (double r : Reading(s, 0, "laser").scan.ranges) v.push_back(r);
      v.push_back(Reading(s, 0, "gps").pose.pose.x);
    }
    return v;
  };
  const std::vector<double> first = run();
  s.Reset();
  EXPECT_EQ(run(), first);
}

TEST(Determinism, GridAndBruteForceGiveTheSameReadings) {
  SensorBenchOptions options;
  options.robots = 60;
  options.seconds = 0.5;
  options.seed = 11;
  const SensorBenchResult grid = RunSensorBench(options);
  options.brute_force = true;
  const SensorBenchResult brute = RunSensorBench(options);
  EXPECT_EQ(grid.checksum, brute.checksum);
  EXPECT_EQ(grid.detections, brute.detections);
  EXPECT_GT(grid.detections, 100);
  EXPECT_EQ(grid.ticks, 30);
  // bumper every tick, three sensors at 10 Hz over 0.5 s.
  EXPECT_EQ(grid.device_updates, 60 * (30 + 3 * 5));
}

TEST(Bench, LayoutDoesNotOverlapAndCarriesTheFourSensors) {
  SensorBenchOptions options;
  options.robots = 200;
  options.seed = 4;
  const WorldDef def = MakeSensorBenchWorld(options);
  const std::vector<BodyState> bodies = BodiesFromDef(def);
  ASSERT_EQ(def.robots.size(), 200u);
  EXPECT_EQ(def.robot_types.at("bench").devices.size(), 4u);
  int inside = 0;
  for (std::size_t i = 4; i < bodies.size(); ++i) {  // skip the walls
    const Aabb box = ShapeAabb(bodies[i].shape, bodies[i].pose);
    inside += box.lo.x >= 0 && box.lo.y >= 0 && box.hi.x <= def.arena.width &&
              box.hi.y <= def.arena.height;
    for (std::size_t j = 4; j < i; ++j) {
      const Aabb other = ShapeAabb(bodies[j].shape, bodies[j].pose);
      const bool overlap = box.lo.x < other.hi.x && other.lo.x < box.hi.x &&
                           box.lo.y < other.hi.y && other.lo.y < box.hi.y;
      ASSERT_FALSE(overlap) << bodies[i].id << " and " << bodies[j].id;
    }
  }
  EXPECT_EQ(inside, static_cast<int>(bodies.size()) - 4);
  const SensorBenchComparison c = CompareSensorBench(SensorBenchOptions{.robots = 30, .seconds = 0.2});
  EXPECT_TRUE(c.same_readings);
  EXPECT_GT(c.grid.detections, 0);
}

TEST(Bench, DefaultRobotsCarryTheFullSensorSet) {
  // The bench's default set is what its figures and checksums are about.
  const WorldDef def = MakeSensorBenchWorld(SensorBenchOptions{.robots = 10});
  const RobotTypeDef& type = def.robot_types.at("bench");
  EXPECT_EQ(type.shape.kind, ShapeKind::kBox);
  ASSERT_EQ(type.devices.size(), 4u);
  EXPECT_EQ(type.devices[0].kind, "bumper");
  EXPECT_EQ(type.devices[1].kind, "fiducial");
  EXPECT_EQ(type.devices[2].kind, "camera");
  const DeviceDef& laser = type.devices[3];
  EXPECT_EQ(laser.kind, "laser");
  EXPECT_EQ(laser.Attr("beams"), 16);
  EXPECT_EQ(laser.Attr("range"), 8);
  EXPECT_EQ(laser.Attr("fov"), 180);
  EXPECT_EQ(laser.Attr("rate"), 10);
}

TEST(Bench, ArgosLikeRobotsAreFootBotDiscsWithOnlyAProximityRing) {
  const SensorBenchOptions options = ArgosLikeBenchOptions(40);
  const WorldDef def = MakeSensorBenchWorld(options);
  EXPECT_TRUE(ValidateWorldDef(def).empty());
  const RobotTypeDef& type = def.robot_types.at("bench");
  EXPECT_EQ(type.shape.kind, ShapeKind::kCircle);
  EXPECT_EQ(type.shape.radius, 0.085);
  EXPECT_EQ(type.wheel_base, 0.14);
  ASSERT_EQ(type.devices.size(), 1u);
  const DeviceDef& ring = type.devices[0];
  EXPECT_EQ(ring.kind, "laser");
  EXPECT_EQ(ring.Attr("beams"), 24);
  EXPECT_EQ(ring.Attr("range"), 0.1);
  EXPECT_EQ(ring.Attr("fov"), 360);

  SensorBenchOptions run = options;
  run.seconds = 0.5;
  const SensorBenchResult r = RunSensorBench(run);
  // No bumper running every tick: only the ring, at 10 Hz over 0.5 s.
  EXPECT_EQ(r.device_updates, 40 * 5);
  EXPECT_EQ(r.detections, 0);
}

// ------------------------------------------------------- phase staggering

// What a device read at its last update, noise included, as one comparable value.
std::vector<double> Flatten(const DeviceReading& d) {
  std::vector<double> v = {static_cast<double>(d.updates)};
  for (const FiducialDetection& f : d.fiducial.detections)
    v.insert(v.end(), {static_cast<double>(f.body), f.range, f.bearing, f.heading, f.quality});
  for (const CameraBlob& c : d.camera.blobs)
    v.insert(v.end(), {static_cast<double>(c.body), c.bearing, c.distance, c.angular_width});
  v.insert(v.end(), d.scan.ranges.begin(), d.scan.ranges.end());
  return v;
}

// Six robots in a row that see each other, three sensors at 10 Hz.
Scene StaggerScene() {
  std::vector<Pose2> poses;
  for (int i = 0; i < 6; ++i) poses.push_back({1.5 + 1.2 * i, 5 + 0.3 * (i % 2), 0.2 * i});
  return Scene({Dev("fiducial"), Dev("camera"), Dev("laser")}, poses);
}

TEST(PhaseStagger, EachTickRunsTheTenHertzDevicesOfASixthOfTheRobots) {
  const Scene scene = StaggerScene();
  const std::vector<BodyState> bodies = scene.Bodies();
  SensorSystem plain(scene.def, 3);
  SensorSystem staggered(scene.def, 3, SensorOptions{.phase_groups = 6});
  std::int64_t plain_before = 0, staggered_before = 0;
  for (int t = 0; t < 60; ++t) {
    const double time = t / 60.0;
    plain.Update(time, bodies, {});
    staggered.Update(time, bodies, {});
    const std::int64_t p = plain.DeviceUpdates() - plain_before;
    const std::int64_t s = staggered.DeviceUpdates() - staggered_before;
    plain_before = plain.DeviceUpdates();
    staggered_before = staggered.DeviceUpdates();
    // Unstaggered: all 18 devices on one tick in six; staggered: robot
    // t mod 6's three on every tick.
    EXPECT_EQ(p, t % 6 == 0 ? 18 : 0) << t;
    EXPECT_EQ(s, 3) << t;
    for (const DeviceReading& d : staggered.Readings(t % 6).devices)
      EXPECT_EQ(d.stamp, time) << t << " " << d.name;
  }
  // The same rate: ten updates per device in the second.
  EXPECT_EQ(plain.DeviceUpdates(), staggered.DeviceUpdates());
}

TEST(PhaseStagger, ReadingsEqualTheUnstaggeredOnesAtTheInstantsBothProduce) {
  // Bodies at rest: a device's k-th reading sees the same scene whenever it
  // is taken and draws the same noise from its own stream, so staggering
  // changes only when it is taken. Robot 0's phase is zero: its readings
  // come at the same instants as without staggering.
  const Scene scene = StaggerScene();
  const std::vector<BodyState> bodies = scene.Bodies();
  SensorSystem plain(scene.def, 5);
  SensorSystem staggered(scene.def, 5, SensorOptions{.phase_groups = 6});
  std::map<std::pair<int, std::string>, std::vector<std::vector<double>>> plain_k, staggered_k;
  for (int t = 0; t < 30; ++t) {
    const double time = t / 60.0;
    plain.Update(time, bodies, {});
    staggered.Update(time, bodies, {});
    for (int r = 0; r < 6; ++r) {
      for (const DeviceReading& d : plain.Readings(r).devices)
        if (d.valid && d.stamp == time) plain_k[{r, d.name}].push_back(Flatten(d));
      for (const DeviceReading& d : staggered.Readings(r).devices)
        if (d.valid && d.stamp == time) staggered_k[{r, d.name}].push_back(Flatten(d));
    }
    for (const DeviceReading& d : staggered.Readings(0).devices) {
      const DeviceReading& p = Reading(plain, 0, d.name);
      EXPECT_EQ(d.stamp, p.stamp);
      EXPECT_EQ(Flatten(d), Flatten(p)) << t << " " << d.name;
    }
  }
  ASSERT_EQ(plain_k.size(), 18u);
  for (const auto& [key, readings] : plain_k) {
    EXPECT_EQ(readings.size(), 5u);
    const auto& other = staggered_k[key];
    // Robot r's fifth reading comes at 0.4 s + r / 60, within the 30 ticks.
    ASSERT_EQ(other.size(), 5u) << key.first;
    for (std::size_t k = 0; k < other.size(); ++k) EXPECT_EQ(other[k], readings[k]);
  }
  const DeviceReading& fid = Reading(plain, 2, "fiducial");
  EXPECT_FALSE(fid.fiducial.detections.empty());  // the scene does show something
}

TEST(PhaseStagger, OneGroupIsTheDefault) {
  EXPECT_EQ(SensorOptions{}.phase_groups, 1);
  const Scene scene = StaggerScene();
  std::vector<BodyState> bodies = scene.Bodies();
  SensorSystem a(scene.def, 9);
  SensorSystem b(scene.def, 9, SensorOptions{.phase_groups = 1});
  for (int t = 0; t < 20; ++t) {
    for (BodyState& body : bodies)
      if (body.kind == BodyKind::kRobot) body.pose.x += 0.01;
    a.Update(t / 60.0, bodies, {});
    b.Update(t / 60.0, bodies, {});
    for (int r = 0; r < 6; ++r)
      for (std::size_t i = 0; i < a.Readings(r).devices.size(); ++i)
        EXPECT_EQ(Flatten(a.Readings(r).devices[i]), Flatten(b.Readings(r).devices[i]));
  }
}

// Device updates run by each of `ticks` 60 Hz Updates of `sensors` on `bodies`.
std::vector<std::int64_t> UpdatesPerTick(SensorSystem& sensors, const std::vector<BodyState>& bodies,
                                         int ticks) {
  std::vector<std::int64_t> out;
  for (int t = 0; t < ticks; ++t) {
    const std::int64_t before = sensors.DeviceUpdates();
    sensors.Update(t / 60.0, bodies, {});
    out.push_back(sensors.DeviceUpdates() - before);
  }
  return out;
}

TEST(SensingKey, PhaseGroupsIsReadWithItsDefaultAndCheckedWithItsPosition) {
  const std::string head = "arena: {width: 10, height: 10}\n";
  EXPECT_EQ(ParseWorld(head, "plain.yaml").def.sensing.phase_groups, 1);
  EXPECT_EQ(ParseWorld(head + "sensing: {phase_groups: 6}\n", "six.yaml").def.sensing.phase_groups,
            6);
  auto error = [&](const std::string& sensing) {
    try {
      ParseWorld(head + sensing, "bad.yaml");
    } catch (const LoadError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("sensing: {phase_groups: 0}\n").rfind("bad.yaml:2:25: sensing.phase_groups: expected", 0),
            0u)
      << error("sensing: {phase_groups: 0}\n");
  EXPECT_NE(error("sensing: {phase_groups: 2.5}\n").find("sensing.phase_groups"), std::string::npos);
  EXPECT_NE(error("sensing: {phases: 6}\n").find("bad.yaml:2:11: sensing"), std::string::npos)
      << error("sensing: {phases: 6}\n");
  EXPECT_NE(error("sensing: 6\n").find("bad.yaml:2:10: sensing"), std::string::npos)
      << error("sensing: 6\n");
}

TEST(SensingKey, TheWorldsPhaseGroupsSpreadTheWorkAndOneKeepsEveryReading) {
  const Scene scene = StaggerScene();
  const std::vector<BodyState> bodies = scene.Bodies();
  WorldDef def = scene.def;
  ASSERT_EQ(def.sensing.phase_groups, 1);
  // The default: the readings of explicit options with one group, tick by tick.
  SensorSystem from_world(def, 4);
  SensorSystem explicit_one(def, 4, SensorOptions{.phase_groups = 1});
  for (int t = 0; t < 13; ++t) {
    from_world.Update(t / 60.0, bodies, {});
    explicit_one.Update(t / 60.0, bodies, {});
    for (int r = 0; r < 6; ++r)
      for (std::size_t i = 0; i < from_world.Readings(r).devices.size(); ++i)
        EXPECT_EQ(Flatten(from_world.Readings(r).devices[i]),
                  Flatten(explicit_one.Readings(r).devices[i]));
  }
  SensorSystem one(def, 4);
  EXPECT_EQ(UpdatesPerTick(one, bodies, 12),
            (std::vector<std::int64_t>{18, 0, 0, 0, 0, 0, 18, 0, 0, 0, 0, 0}));
  // Six groups from the world: three devices (one robot's) on every tick,
  // the same eighteen per tenth of a second.
  def.sensing.phase_groups = 6;
  SensorSystem six(def, 4);
  EXPECT_EQ(UpdatesPerTick(six, bodies, 12), std::vector<std::int64_t>(12, 3));
  def.sensing.phase_groups = 0;
  EXPECT_THROW(SensorSystem(def, 4), std::invalid_argument);
}

// ------------------------------------------------- faults, comm, interface

TEST(Faults, DisabledDeviceGoesSilentAndComesBack) {
  Scene scene({Dev("fiducial", kNoiselessFiducial), Dev("laser")}, {{5, 5, 0}, {7, 5, 0}});
  SensorSystem s(scene.def, 1);
  const std::vector<BodyState> bodies = scene.Bodies();
  s.Update(0, bodies, {});
  ASSERT_TRUE(Reading(s, 0, "fiducial").valid);
  ASSERT_EQ(Reading(s, 0, "fiducial").fiducial.detections.size(), 1u);
  s.SetDeviceEnabled(0, "fiducial", false);
  EXPECT_FALSE(s.DeviceEnabled(0, "fiducial"));
  EXPECT_FALSE(Reading(s, 0, "fiducial").valid);
  EXPECT_TRUE(Reading(s, 0, "fiducial").fiducial.detections.empty());
  for (int k = 1; k <= 5; ++k) s.Update(k * 0.1, bodies, {});
  EXPECT_FALSE(Reading(s, 0, "fiducial").valid);
  EXPECT_EQ(Reading(s, 0, "fiducial").updates, 1);
  EXPECT_EQ(Reading(s, 0, "laser").updates, 6);  // the other device keeps going
  s.SetDeviceEnabled(0, "fiducial", true);
  s.Update(0.55, bodies, {});
  EXPECT_TRUE(Reading(s, 0, "fiducial").valid);
  EXPECT_EQ(Reading(s, 0, "fiducial").fiducial.detections.size(), 1u);
  EXPECT_THROW(s.SetDeviceEnabled(0, "no_such_device", false), std::out_of_range);
  EXPECT_THROW(s.SetDeviceEnabled(5, "laser", false), std::out_of_range);
}

TEST(Comm, RangeCheckUsesTheSmallerRangeAndLivePoses) {
  RobotTypeDef near_type, far_type, mute_type;
  near_type.name = "near";
  near_type.devices = {Dev("comm", {{"range", 3}})};
  far_type.name = "far";
  far_type.devices = {Dev("comm", {{"range", 5}})};
  mute_type.name = "mute";
  WorldDef def;
  def.robot_types = {{"near", near_type}, {"far", far_type}, {"mute", mute_type}};
  for (auto [id, type, x] : {std::tuple{"a", "near", 1.0}, std::tuple{"b", "far", 5.0},
                             std::tuple{"c", "far", 9.0}, std::tuple{"d", "mute", 9.5}}) {
    RobotDef r;
    r.id = id;
    r.type = type;
    r.pose = {x, 5, 0};
    def.robots.push_back(r);
  }
  SensorSystem s(def, 1);
  EXPECT_FALSE(s.InCommRange(0, 1));  // 4 m > min(3, 5)
  EXPECT_TRUE(s.InCommRange(1, 2));   // 4 m <= 5
  EXPECT_FALSE(s.InCommRange(2, 3));  // d has no comm
  std::vector<BodyState> bodies = BodiesFromDef(def);
  bodies[RobotBodyIndex(bodies, 0)].pose.x = 2.5;
  s.Update(0, bodies, {});
  EXPECT_TRUE(s.InCommRange(0, 1));  // 2.5 m now
  EXPECT_TRUE(Reading(s, 0, "comm").valid);
  s.SetDeviceEnabled(1, "comm", false);
  EXPECT_FALSE(s.InCommRange(0, 1));
}

TEST(Interface, ReadingsListDevicesByNameAndKind) {
  Scene scene({Dev("laser"), Dev("camera"), Dev("laser"), Dev("arm", {{"lift", 5}}),
               Dev("localization")},
              {{5, 5, 0}});
  SensorSystem s(scene.def, 1);
  const RobotSensors& view = s;
  ASSERT_EQ(view.RobotCount(), 1);
  const RobotReadings& r = view.Readings(0);
  EXPECT_EQ(r.robot_id, "r0");
  ASSERT_EQ(r.devices.size(), 5u);
  EXPECT_EQ(r.devices[0].name, "laser");
  EXPECT_EQ(r.devices[2].name, "laser_2");
  EXPECT_EQ(r.AllOf(DeviceKind::kLaser).size(), 2u);
  EXPECT_EQ(r.FirstOf(DeviceKind::kCamera)->name, "camera");
  EXPECT_EQ(r.FirstOf(DeviceKind::kGps)->name, "localization");
  EXPECT_EQ(r.Find("arm")->def->Attr("lift"), 5);
  EXPECT_EQ(r.Find("sonar"), nullptr);
  EXPECT_FALSE(r.Find("laser")->valid);  // nothing before the first update
  s.Update(0, scene.Bodies(), {});
  EXPECT_TRUE(r.Find("laser")->valid);
  EXPECT_TRUE(r.Find("arm")->valid);
  EXPECT_THROW(view.Readings(1), std::out_of_range);
}

TEST(Interface, BadAttributesNameTheirKeyPath) {
  auto message = [](DeviceDef d) {
    Scene scene({Dev("bumper"), d}, {{5, 5, 0}});
    try {
      SensorSystem s(scene.def, 1);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(Dev("laser", {{"beams", 0}})),
            "robot_types.bot.devices[1].beams: expected an integer >= 1, got 0");
  EXPECT_EQ(message(Dev("camera", {{"fov", 400}})),
            "robot_types.bot.devices[1].fov: expected degrees in (0, 360], got 400");
  EXPECT_EQ(message(Dev("fiducial", {{"noise_range", -1}})),
            "robot_types.bot.devices[1].noise_range: expected a finite number >= 0, got -1");
  EXPECT_EQ(message(Dev("gps", {{"rate", 0}})),
            "robot_types.bot.devices[1].rate: expected a finite number > 0, got 0");
  EXPECT_EQ(message(Dev("laser", {}, "bumper")),
            "robot_types.bot.devices[1].name: expected a name unique on the robot, got bumper");
}

// The body-to-robot map is kept between Updates only while it still holds:
// given the bodies in another order, each robot reads its own body.
TEST(Interface, ABodyListInAnotherOrderIsMappedAgain) {
  Scene scene({Dev("gps", {{"noise_xy", 0}, {"noise_theta", 0}})}, {{2, 2, 0}, {7, 6, 1}});
  SensorSystem s(scene.def, 1);
  std::vector<BodyState> bodies = scene.Bodies();
  s.Update(0, bodies, {});
  EXPECT_EQ(Reading(s, 0, "gps").pose.pose.x, 2);
  EXPECT_EQ(Reading(s, 1, "gps").pose.pose.x, 7);
  const int a = RobotBodyIndex(bodies, 0), b = RobotBodyIndex(bodies, 1);
  std::swap(bodies[a], bodies[b]);
  bodies[b].pose.x = 3;  // robot 0, now at the other index
  s.Update(0.1, bodies, {});
  EXPECT_EQ(Reading(s, 0, "gps").pose.pose.x, 3);
  EXPECT_EQ(Reading(s, 1, "gps").pose.pose.x, 7);
  // A list that lost a robot's body (the robots come last) is mapped again
  // and rejected.
  ASSERT_EQ(bodies.back().kind, BodyKind::kRobot);
  bodies.pop_back();
  EXPECT_THROW(s.Update(0.2, bodies, {}), std::invalid_argument);
}

TEST(Interface, UpdateRejectsABodyListWithoutTheRobots) {
  Scene scene({Dev("laser")}, {{5, 5, 0}});
  SensorSystem s(scene.def, 1);
  std::vector<BodyState> bodies = scene.Bodies();
  bodies.pop_back();
  EXPECT_THROW(s.Update(0, bodies, {}), std::invalid_argument);
}

}  // namespace
}  // namespace coalesce::sim
