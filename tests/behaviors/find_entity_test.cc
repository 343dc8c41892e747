// The find-entity information task in real physics: a searcher sweeps until
// its fiducial sensor sees a robot that was out of view at the start, then
// faces it; without the target in reach it fails at the time limit.
#include "behaviors/find_entity.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/behaviors/nav_harness.h"

namespace coalesce::behaviors {
namespace {

using testing::Block;
using testing::Robot;
using testing::RoundRobot;
using testing::RunTask;

sim::WorldDef SearchArena() {
  sim::WorldDef def;
  def.arena.width = 10;
  def.arena.height = 10;
  def.robot_types["follower"] = RoundRobot("follower", false);
  def.robot_types["leader"] = RoundRobot("leader", true);
  sim::RobotTypeDef target = RoundRobot("target", false);
  target.devices.clear();
  def.robot_types["target"] = target;
  return def;
}

// The fiducial detections of robot `robot` that carry fiducial `id`.
int Sightings(const sim::SensorSystem& sensors, int robot, int id, double* bearing) {
  int n = 0;
  const sim::DeviceReading* fid = sensors.Readings(robot).FirstOf(sim::DeviceKind::kFiducial);
  if (fid == nullptr) return 0;
  for (const sim::FiducialDetection& d : fid->fiducial.detections) {
    if (d.fiducial_id != id) continue;
    ++n;
    *bearing = d.bearing;
  }
  return n;
}

TEST(FindEntityTest, FollowerWithoutGpsSpiralsUntilItSeesTheRobotAndFacesIt) {
  sim::WorldDef def = SearchArena();
  def.obstacles.push_back(Block("crate", {6.5, 6.0}, {0.4, 0.4}));
  def.robots.push_back(Robot("seeker", "follower", {5.0, 5.0, 0.0}));
  def.robots.push_back(Robot("leader", "target", {1.2, 8.8, 0.0}));  // 5.4 m away: out of range
  TaskSpec task;
  task.type = "find_entity";
  task.target = "leader";
  task.numbers["target_fiducial"] = 2;  // robot index 1 + 1
  task.numbers["lane_spacing"] = 2.0;
  task.time_limit = 60;
  FindEntityBehavior find;
  bool seen_at_start = false, checked_start = false;
  double bearing = 0;
  int sightings = 0;
  const auto result = RunTask(def, 4, find, task, {0}, 65, [&](const sim::World&, const sim::SensorSystem& s) {
    if (!checked_start) {
      seen_at_start = Sightings(s, 0, 2, &bearing) > 0;
      checked_start = true;
    }
  });
  EXPECT_FALSE(seen_at_start);
  ASSERT_EQ(result.status.state, BehaviorState::kDone) << result.status.reason << " / " << result.status.phase;
  EXPECT_EQ(find.Finder(), 0);
  EXPECT_NE(result.status.reason.find("leader"), std::string::npos) << result.status.reason;
  EXPECT_LT(result.end_time, 60.0);
  EXPECT_EQ(result.obstacle_contacts, 0);
  // At the end the seeker faces the target: the true bearing is small.
  const sim::Pose2 s = result.final_poses[0], t = result.final_poses[1];
  const double true_bearing = sim::WrapAngle(std::atan2(t.y - s.y, t.x - s.x) - s.theta);
  EXPECT_LT(std::abs(true_bearing), 0.2);
  EXPECT_LT(std::hypot(t.x - s.x, t.y - s.y), 4.0);
  (void)sightings;
}

TEST(FindEntityTest, GpsSearcherSweepsTheArenaInLanes) {
  sim::WorldDef def = SearchArena();
  def.robots.push_back(Robot("seeker", "leader", {1.0, 1.0, M_PI / 2}));
  def.robots.push_back(Robot("other", "target", {8.8, 8.8, 0.0}));
  TaskSpec task;
  task.type = "find_entity";
  task.target = "other";
  task.numbers["target_fiducial"] = 2;
  task.numbers["arena_width"] = 10;
  task.numbers["arena_height"] = 10;
  task.numbers["lane_spacing"] = 5;
  task.time_limit = 60;
  FindEntityBehavior find;
  const auto result = RunTask(def, 4, find, task, {0}, 65);
  ASSERT_EQ(result.status.state, BehaviorState::kDone) << result.status.reason << " / " << result.status.phase;
  // Lanes along x at y = 2.5 and 7.5: the first toward the far (east) end.
  const std::vector<sim::Vec2>& w = find.Waypoints(0);
  ASSERT_EQ(w.size(), 3u);
  EXPECT_NEAR(w[0].y, 2.5, 1e-9);
  EXPECT_NEAR(w[1].y, 7.5, 1e-9);
  EXPECT_GT(w[0].x, 9.0);
  EXPECT_LT(result.end_time, 50.0);
  const sim::Pose2 s = result.final_poses[0], t = result.final_poses[1];
  EXPECT_LT(std::abs(sim::WrapAngle(std::atan2(t.y - s.y, t.x - s.x) - s.theta)), 0.2);
}

TEST(FindEntityTest, FailsAtTheTimeLimitWhenTheTargetIsWalledOff) {
  sim::WorldDef def = SearchArena();
  // The target sits in a closed pen of four walls.
  def.obstacles.push_back(Block("n", {8.5, 9.5}, {1.2, 0.1}));
  def.obstacles.push_back(Block("s", {8.5, 7.5}, {1.2, 0.1}));
  def.obstacles.push_back(Block("w", {7.4, 8.5}, {0.1, 0.9}));
  def.obstacles.push_back(Block("e", {9.6, 8.5}, {0.1, 0.9}));
  def.robots.push_back(Robot("seeker", "follower", {2.0, 2.0, 0.0}));
  def.robots.push_back(Robot("hidden", "target", {8.5, 8.5, 0.0}));
  TaskSpec task;
  task.type = "find_entity";
  task.target = "hidden";
  task.numbers["target_fiducial"] = 2;
  task.time_limit = 12;
  FindEntityBehavior find;
  const auto result = RunTask(def, 4, find, task, {0}, 20);
  ASSERT_EQ(result.status.state, BehaviorState::kFailed);
  EXPECT_NE(result.status.reason.find("time limit"), std::string::npos) << result.status.reason;
  EXPECT_NE(result.status.reason.find("hidden"), std::string::npos);
  EXPECT_NEAR(result.end_time, 12.0, 0.05);
}

}  // namespace
}  // namespace coalesce::behaviors
