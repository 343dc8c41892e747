// The on-demand sight queries against the sensors themselves: on random
// cluttered scenes DeviceSees must say "seen" for exactly the bodies the
// fiducial sensor and the camera detect, with their range, bearing and
// quality (noise off), so the live allocation never plans on a sighting the
// sensor would not deliver.
#include "sim/line_of_sight.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "sim/rng.h"
#include "sim/sensor_scene.h"
#include "sim/sensors.h"
#include "tests/sim/shapes.h"

namespace coalesce::sim {
namespace {

using test::Box;
using test::Circle;
using test::Dev;

// Robots of two types (a box with a forward-mounted fiducial and a camera,
// a circle with a fiducial) among box and circle obstacles and objects.
WorldDef RandomScene(std::uint64_t seed) {
  Rng rng = DeriveStream(seed, "scene");
  WorldDef def;
  def.arena.width = 10;
  def.arena.height = 10;
  RobotTypeDef boxy;
  boxy.name = "boxy";
  boxy.shape = Box(0.225, 0.19);
  boxy.devices = {Dev("fiducial", {{"fov", 180}, {"range", 4}, {"noise_range", 0}, {"noise_bearing", 0},
                                   {"noise_heading", 0}},
                      "fiducial", {0.2, 0, 0}),
                  Dev("camera", {{"fov", 60}, {"range", 6}, {"noise_range", 0}, {"noise_bearing", 0}},
                      "camera", {0.1, 0.05, 0.3})};
  RobotTypeDef round;
  round.name = "round";
  round.shape = Circle(0.2);
  round.devices = {Dev("fiducial", {{"fov", 240}, {"range", 3}, {"noise_range", 0}, {"noise_bearing", 0},
                                    {"noise_heading", 0}, {"quality_a", 3}},
                                    "fiducial")};
  def.robot_types["boxy"] = boxy;
  def.robot_types["round"] = round;
  for (int i = 0; i < 14; ++i) {
    RobotDef r;
    r.id = "r" + std::to_string(i);
    r.type = i % 2 == 0 ? "boxy" : "round";
    r.pose = {rng.Uniform(0.5, 9.5), rng.Uniform(0.5, 9.5), rng.Uniform(-M_PI, M_PI)};
    def.robots.push_back(r);
  }
  for (int i = 0; i < 8; ++i) {
    ObstacleDef o;
    o.id = "o" + std::to_string(i);
    o.shape = i % 2 == 0 ? Box(rng.Uniform(0.1, 0.6), rng.Uniform(0.1, 0.6)) : Circle(rng.Uniform(0.1, 0.4));
    o.pose = {rng.Uniform(0.5, 9.5), rng.Uniform(0.5, 9.5), rng.Uniform(-M_PI, M_PI)};
    def.obstacles.push_back(o);
  }
  ObjectDef puck;
  puck.id = "puck";
  puck.shape = Circle(0.1);
  puck.pose = {rng.Uniform(0.5, 9.5), rng.Uniform(0.5, 9.5), 0};
  puck.color_name = "red";
  def.objects.push_back(puck);
  return def;
}

TEST(LineOfSight, AgreesWithTheSensorsOnRandomScenes) {
  int seen_fiducial = 0, seen_camera = 0, hidden = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const WorldDef def = RandomScene(seed);
    const std::vector<BodyState> bodies = BodiesFromDef(def);
    SensorSystem sensors(def, seed);
    sensors.Update(0, bodies, {});
    SpatialIndex index;
    index.Build(bodies);
    for (int r = 0; r < static_cast<int>(def.robots.size()); ++r) {
      int observer = -1;
      for (int b = 0; b < static_cast<int>(bodies.size()); ++b) {
        if (bodies[b].kind == BodyKind::kRobot && bodies[b].index == r) observer = b;
      }
      const RobotTypeDef& type = def.robot_types.at(def.robots[r].type);
      const RobotReadings& readings = sensors.Readings(r);
      for (size_t d = 0; d < type.devices.size(); ++d) {
        const DeviceReading& reading = readings.devices[d];
        std::map<int, double> sensed_range;  // body -> range
        std::map<int, double> sensed_bearing, sensed_quality;
        if (reading.kind == DeviceKind::kFiducial) {
          for (const FiducialDetection& det : reading.fiducial.detections) {
            sensed_range[det.body] = det.range;
            sensed_bearing[det.body] = det.bearing;
            sensed_quality[det.body] = det.quality;
          }
        } else {
          for (const CameraBlob& blob : reading.camera.blobs) {
            sensed_range[blob.body] = blob.distance;
            sensed_bearing[blob.body] = blob.bearing;
          }
        }
        for (int b = 0; b < static_cast<int>(bodies.size()); ++b) {
          const std::optional<DeviceSight> s = DeviceSees(index, bodies, observer, type.devices[d], b);
          ASSERT_EQ(s.has_value(), sensed_range.count(b) == 1)
              << "seed " << seed << " robot " << r << " device " << d << " body " << bodies[b].id;
          if (!s) {
            hidden += bodies[b].kind == BodyKind::kRobot && b != observer;
            continue;
          }
          (reading.kind == DeviceKind::kFiducial ? seen_fiducial : seen_camera) += 1;
          EXPECT_NEAR(s->range, sensed_range[b], 1e-9);
          EXPECT_NEAR(s->bearing, sensed_bearing[b], 1e-9);
          if (reading.kind == DeviceKind::kFiducial) {
            EXPECT_NEAR(s->quality, sensed_quality[b], 1e-12);
          }
        }
      }
    }
  }
  // The scenes exercise both answers for both kinds.
  EXPECT_GT(seen_fiducial, 20);
  EXPECT_GT(seen_camera, 5);
  EXPECT_GT(hidden, 100);
}

TEST(LineOfSight, ARobotBetweenHidesTheOneBehindButNotAWiderOne) {
  WorldDef def;
  RobotTypeDef bot;
  bot.name = "bot";
  bot.shape = Box(0.225, 0.19);
  def.robot_types["bot"] = bot;
  for (double x : {1.0, 3.0, 5.0}) {
    RobotDef r;
    r.id = "r" + std::to_string(def.robots.size());
    r.type = "bot";
    r.pose = {x, 5, 0};
    def.robots.push_back(r);
  }
  std::vector<BodyState> bodies = BodiesFromDef(def);
  const int first = static_cast<int>(bodies.size()) - 3;
  SpatialIndex index;
  index.Build(bodies);
  const DeviceDef fiducial = Dev("fiducial", {{"fov", 180}, {"range", 5}}, "fiducial");
  // The middle robot hides the far one: same width, all three on one line.
  EXPECT_TRUE(DeviceSees(index, bodies, first, fiducial, first + 1).has_value());
  EXPECT_FALSE(DeviceSees(index, bodies, first, fiducial, first + 2).has_value());
  // Moved 0.4 m aside, the far robot's silhouette shows past it.
  bodies[first + 2].pose.y = 5.4;
  index.Build(bodies);
  const std::optional<DeviceSight> s = DeviceSees(index, bodies, first, fiducial, first + 2);
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(s->range, std::hypot(4.0, 0.4), 1e-12);
  EXPECT_NEAR(s->quality, FiducialQuality(s->range, std::atan2(0.4, 4.0), 5, M_PI, 2, 2), 1e-12);
  // Behind the observer (a 180 degree fiducial looks forward) nothing is seen.
  EXPECT_FALSE(DeviceSees(index, bodies, first + 1, fiducial, first).has_value());
}

}  // namespace
}  // namespace coalesce::sim
