// The navigate behavior in real physics: obstacle avoidance with gps, a
// follower localizing through its leader's pose and its own fiducial sensor
// (Zhang and Parker, section IV), lines of followers localizing through one
// another, a follower that cannot see its leader, and determinism.
#include "behaviors/navigate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "behaviors/grid_planner.h"
#include "tests/behaviors/nav_harness.h"

namespace coalesce::behaviors {
namespace {

using testing::Block;
using testing::Dist;
using testing::Robot;
using testing::RoundRobot;
using testing::RunTask;

sim::WorldDef Arena(double width, double height) {
  sim::WorldDef def;
  def.arena.width = width;
  def.arena.height = height;
  def.robot_types["leader"] = RoundRobot("leader", true);
  def.robot_types["follower"] = RoundRobot("follower", false);
  return def;
}

TEST(PoseFromFiducialTest, InvertsTheDetectionGeometryWithAMount) {
  const sim::Pose2 observer{2.0, -1.0, 0.7};
  const sim::Pose2 mount{0.15, 0.05, 0.3};
  const sim::Pose2 seen{4.5, 1.2, -2.0};
  const sim::Pose2 sensor = Compose(observer, mount);
  sim::FiducialDetection det;
  det.range = std::hypot(seen.x - sensor.x, seen.y - sensor.y);
  det.bearing = sim::WrapAngle(std::atan2(seen.y - sensor.y, seen.x - sensor.x) - sensor.theta);
  det.heading = sim::WrapAngle(seen.theta - sensor.theta);
  const sim::Pose2 p = PoseFromFiducial(seen, det, mount);
  EXPECT_NEAR(p.x, observer.x, 1e-12);
  EXPECT_NEAR(p.y, observer.y, 1e-12);
  EXPECT_NEAR(sim::WrapAngle(p.theta - observer.theta), 0.0, 1e-12);
}

TEST(NavigateTest, GpsRobotReachesAGoalBehindAnObstacleWithoutTouchingIt) {
  sim::WorldDef def = Arena(8, 6);
  def.obstacles.push_back(Block("wall", {4.0, 3.0}, {0.3, 1.0}));
  def.robots.push_back(Robot("r", "leader", {1.0, 3.0, 0.0}));
  TaskSpec task;
  task.type = "navigate";
  task.goal = sim::Vec2{7.0, 3.0};
  task.goal_radius = 0.3;
  task.time_limit = 40;
  NavigateBehavior nav;
  double min_gap = 1e9;
  const auto result = RunTask(def, 11, nav, task, {0}, 45, [&](const sim::World& w, const sim::SensorSystem&) {
    const sim::Pose2 p = w.Bodies()[w.RobotBody(0)].pose;
    // Gap between the robot's disc and the block (axis-aligned box).
    const double dx = std::max(0.0, std::abs(p.x - 4.0) - 0.3);
    const double dy = std::max(0.0, std::abs(p.y - 3.0) - 1.0);
    min_gap = std::min(min_gap, std::hypot(dx, dy) - 0.2);
  });
  ASSERT_EQ(result.status.state, BehaviorState::kDone) << result.status.reason;
  EXPECT_LT(Dist(result.final_poses[0], {7.0, 3.0}), 0.3);
  EXPECT_EQ(result.obstacle_contacts, 0);
  EXPECT_GT(min_gap, 0.05);
  // 6 m straight would take 12 s at 0.5 m/s; the detour costs a few more.
  EXPECT_LT(result.end_time, 30.0);
}

// The U of worlds/trap_u.yaml: open toward the robot, the goal behind it.
sim::WorldDef UTrap() {
  sim::WorldDef def = Arena(9, 6);
  def.obstacles.push_back(Block("u_bottom", {5.0, 3.0}, {0.1, 1.5}));
  def.obstacles.push_back(Block("u_south", {4.2, 1.6}, {0.9, 0.1}));
  def.obstacles.push_back(Block("u_north", {4.2, 4.4}, {0.9, 0.1}));
  return def;
}

TEST(NavigateTest, GpsRobotPlansAroundAUShapedTrapBetweenItAndTheGoal) {
  sim::WorldDef def = UTrap();
  def.robots.push_back(Robot("r", "leader", {1.0, 3.0, 0.0}));
  TaskSpec task;
  task.type = "navigate";
  task.goal = sim::Vec2{8.0, 3.0};
  task.goal_radius = 0.3;
  task.time_limit = 40;
  task.map = std::make_shared<const GridMap>(def);
  NavigateBehavior nav;
  double deepest = 0;  // m the robot got past the U's mouth (x = 3.3) inside it
  const auto result = RunTask(def, 5, nav, task, {0}, 45, [&](const sim::World& w, const sim::SensorSystem&) {
    const sim::Pose2 p = w.Bodies()[w.RobotBody(0)].pose;
    if (p.y > 1.7 && p.y < 4.3 && p.x < 4.9) deepest = std::max(deepest, p.x - 3.3);
  });
  ASSERT_EQ(result.status.state, BehaviorState::kDone) << result.status.reason;
  EXPECT_LT(Dist(result.final_poses[0], {8.0, 3.0}), 0.3);
  // Around an arm (~9 m at 0.5 m/s), not into the U and out again.
  EXPECT_LT(deepest, 0.3);
  EXPECT_LT(result.end_time, 30.0);
  EXPECT_GE(nav.Plans(0), 1);
}

TEST(NavigateTest, ReplansThroughTheOtherGapWhenARobotBlocksTheNearOne) {
  // A wall across the arena with two gaps: the near one (0.9 m, on the
  // straight way) has a robot standing in it that the map does not know;
  // the far one (1.2 m) is 2.6 m off the straight way.
  sim::WorldDef def = Arena(8, 6);
  def.obstacles.push_back(Block("south", {4.0, 1.0}, {0.1, 1.0}));        // y 0 .. 2.0
  def.obstacles.push_back(Block("middle", {4.0, 3.4}, {0.1, 0.5}));       // y 2.9 .. 3.9
  def.obstacles.push_back(Block("north", {4.0, 5.55}, {0.1, 0.45}));      // y 5.1 .. 6.0
  def.robots.push_back(Robot("r", "leader", {1.0, 1.0, 0.0}));
  def.robots.push_back(Robot("stone", "leader", {4.0, 2.45, 0.0}));       // idle, in the near gap
  // The straight way from (1, 1) to (7, 2.45) is hidden by the south wall:
  // the plan goes through the near gap, where the idle robot stands.
  TaskSpec task;
  task.type = "navigate";
  task.goal = sim::Vec2{7.0, 2.45};
  task.goal_radius = 0.3;
  task.time_limit = 50;
  task.map = std::make_shared<const GridMap>(def);
  NavigateBehavior nav;
  bool far_gap = false;
  const auto result = RunTask(def, 9, nav, task, {0}, 55, [&](const sim::World& w, const sim::SensorSystem&) {
    const sim::Pose2 p = w.Bodies()[w.RobotBody(0)].pose;
    if (std::abs(p.x - 4.0) < 0.15 && p.y > 3.9 && p.y < 5.1) far_gap = true;
  });
  ASSERT_EQ(result.status.state, BehaviorState::kDone) << result.status.reason;
  EXPECT_LT(Dist(result.final_poses[0], {7.0, 2.45}), 0.3);
  EXPECT_TRUE(far_gap);
  EXPECT_GE(nav.Plans(0), 2);  // the first plan, and one around the robot in the way
}

TEST(NavigateTest, LeaderAndFollowerWithoutGpsBothReachTheirGoals) {
  sim::WorldDef def = Arena(10, 6);
  def.robots.push_back(Robot("lead", "leader", {2.0, 2.0, 0.0}));
  def.robots.push_back(Robot("foll", "follower", {1.0, 3.2, 0.0}));
  TaskSpec task;
  task.type = "navigate";
  task.posts = {{8.0, 2.0}, {6.8, 3.2}};
  task.goal_radius = 0.3;
  task.time_limit = 40;
  NavigateBehavior nav;
  double worst_error = 0;
  int fixes_checked = 0, steps = 0, leader_in_view = 0;
  const auto result = RunTask(def, 3, nav, task, {0, 1}, 45, [&](const sim::World& w, const sim::SensorSystem& s) {
    ++steps;
    for (const sim::FiducialDetection& d : s.Readings(1).FirstOf(sim::DeviceKind::kFiducial)->fiducial.detections)
      if (d.fiducial_id == 1) ++leader_in_view;
    sim::Pose2 est;
    if (!nav.PoseEstimate(1, &est)) return;
    const sim::Pose2 truth = w.Bodies()[w.RobotBody(1)].pose;
    worst_error = std::max(worst_error, std::hypot(est.x - truth.x, est.y - truth.y));
    ++fixes_checked;
  });
  ASSERT_EQ(result.status.state, BehaviorState::kDone) << result.status.reason << " / " << result.status.phase;
  EXPECT_LT(Dist(result.final_poses[0], {8.0, 2.0}), 0.3);
  EXPECT_LT(Dist(result.final_poses[1], {6.8, 3.2}), 0.3);
  EXPECT_EQ(nav.Localizer(1), 0);
  EXPECT_GT(fixes_checked, 100);
  // The follower kept its leader in the fiducial's field of view throughout.
  EXPECT_GT(leader_in_view, 0.97 * steps) << leader_in_view << " of " << steps;
  // The follower's own estimate, from the leader's gps pose and its fiducial
  // detection (plus odometry between fixes), stays within a few centimetres.
  EXPECT_LT(worst_error, 0.2);
}

TEST(NavigateTest, TheFollowersFilterIsConsistentWithItsError) {
  // The filter's covariance must describe the follower's real error: the
  // squared position error, normalised by the covariance trace, averages
  // near 1 (well under the 9 of a 3-sigma miss) over the run, and the trace
  // stays far under the lost bound while the leader is in view.
  sim::WorldDef def = Arena(10, 6);
  def.robots.push_back(Robot("lead", "leader", {2.0, 2.0, 0.0}));
  def.robots.push_back(Robot("foll", "follower", {1.0, 3.2, 0.0}));
  TaskSpec task;
  task.type = "navigate";
  task.posts = {{8.0, 2.0}, {6.8, 3.2}};
  task.goal_radius = 0.3;
  task.time_limit = 40;
  NavigateBehavior nav;
  double normalised = 0, worst_trace = 0;
  int samples = 0;
  const auto result = RunTask(def, 3, nav, task, {0, 1}, 45, [&](const sim::World& w, const sim::SensorSystem&) {
    Matrix3 p;
    sim::Pose2 est;
    if (!nav.Filtered(1, &p) || !nav.PoseEstimate(1, &est)) return;
    EXPECT_FALSE(nav.Filtered(0));  // the leader has gps
    const sim::Pose2 truth = w.Bodies()[w.RobotBody(1)].pose;
    const double e2 = std::pow(est.x - truth.x, 2) + std::pow(est.y - truth.y, 2);
    normalised += e2 / (p(0, 0) + p(1, 1));
    worst_trace = std::max(worst_trace, p(0, 0) + p(1, 1));
    ++samples;
  });
  ASSERT_EQ(result.status.state, BehaviorState::kDone) << result.status.reason;
  ASSERT_GT(samples, 100);
  EXPECT_LT(normalised / samples, 3.0);
  EXPECT_GT(normalised / samples, 0.05);  // nor wildly pessimistic
  EXPECT_LT(worst_trace, 0.01);
}

TEST(NavigateTest, AFollowerIsLostWhenItsCovarianceGrowsPastTheBoundWithoutAFix) {
  // The occlusion run below with a bound the dead reckoning behind the
  // pillar passes within a few steps: the follower fails on its covariance
  // (seconds before lost_timeout could have applied) and names it; in view
  // of its leader it never does, whatever the bound, since each fix resets
  // what it gained.
  sim::WorldDef def = Arena(10, 6);
  sim::ObstacleDef pillar;
  pillar.id = "pillar";
  pillar.shape.kind = sim::ShapeKind::kCircle;
  pillar.shape.radius = 0.25;
  pillar.pose = {4.6, 2.6, 0};
  def.obstacles.push_back(pillar);
  def.robots.push_back(Robot("lead", "leader", {2.0, 2.0, 0.0}));
  def.robots.push_back(Robot("foll", "follower", {1.0, 3.2, 0.0}));
  TaskSpec task;
  task.type = "navigate";
  task.posts = {{8.0, 2.0}, {6.8, 3.2}};
  task.goal_radius = 0.3;
  task.time_limit = 40;
  task.numbers["lost_trace"] = 2e-4;
  NavigateBehavior nav;
  double last_seen = -1;
  const auto result = RunTask(def, 2, nav, task, {0, 1}, 45, [&](const sim::World& w, const sim::SensorSystem& s) {
    for (const sim::FiducialDetection& d : s.Readings(1).FirstOf(sim::DeviceKind::kFiducial)->fiducial.detections)
      if (d.fiducial_id == 1) last_seen = w.Time();
  });
  ASSERT_EQ(result.status.state, BehaviorState::kFailed);
  EXPECT_NE(result.status.reason.find("lost localizer: foll's position uncertainty grew"), std::string::npos)
      << result.status.reason;
  EXPECT_GT(last_seen, 0.0);
  EXPECT_LT(result.end_time - last_seen, 5.0);  // well inside the 10 s lost_timeout
}

TEST(NavigateTest, FollowerDeadReckonsThroughAnOcclusionAndReacquiresItsLeader) {
  sim::WorldDef def = Arena(10, 6);
  // A pillar between the two lanes: it hides the leader from the follower
  // for a stretch of the way.
  sim::ObstacleDef pillar;
  pillar.id = "pillar";
  pillar.shape.kind = sim::ShapeKind::kCircle;
  pillar.shape.radius = 0.25;
  pillar.pose = {4.6, 2.6, 0};
  def.obstacles.push_back(pillar);
  def.robots.push_back(Robot("lead", "leader", {2.0, 2.0, 0.0}));
  def.robots.push_back(Robot("foll", "follower", {1.0, 3.2, 0.0}));
  TaskSpec task;
  task.type = "navigate";
  task.posts = {{8.0, 2.0}, {6.8, 3.2}};
  task.goal_radius = 0.3;
  task.time_limit = 40;
  NavigateBehavior nav;
  int hidden_steps = 0;
  double worst_error = 0;
  const auto result = RunTask(def, 2, nav, task, {0, 1}, 45, [&](const sim::World& w, const sim::SensorSystem& s) {
    const sim::DeviceReading* fid = s.Readings(1).FirstOf(sim::DeviceKind::kFiducial);
    bool sees = false;
    for (const sim::FiducialDetection& d : fid->fiducial.detections) sees = sees || d.fiducial_id == 1;
    if (!sees) ++hidden_steps;
    sim::Pose2 est;
    if (nav.PoseEstimate(1, &est)) {
      const sim::Pose2 truth = w.Bodies()[w.RobotBody(1)].pose;
      worst_error = std::max(worst_error, std::hypot(est.x - truth.x, est.y - truth.y));
    }
  });
  ASSERT_EQ(result.status.state, BehaviorState::kDone) << result.status.reason << " / " << result.status.phase;
  // The pillar really hid the leader for a while (over half a second).
  EXPECT_GT(hidden_steps, 30);
  EXPECT_LT(Dist(result.final_poses[0], {8.0, 2.0}), 0.3);
  EXPECT_LT(Dist(result.final_poses[1], {6.8, 3.2}), 0.3);
  EXPECT_EQ(result.obstacle_contacts, 0);
  // Odometry carried the estimate across the gap.
  EXPECT_LT(worst_error, 0.25);
}

TEST(NavigateTest, GpsRobotCastAsFollowerKeepsItsGpsAndWithItDeadLocalizesThroughTheLeader) {
  sim::WorldDef def = Arena(10, 6);
  def.robots.push_back(Robot("lead", "leader", {2.0, 2.0, 0.0}));
  def.robots.push_back(Robot("other", "leader", {1.0, 3.2, 0.0}));  // has gps too
  TaskSpec task;
  task.type = "navigate";
  task.posts = {{8.0, 2.0}, {6.8, 3.2}};
  task.goal_radius = 0.3;
  task.time_limit = 40;
  {
    NavigateBehavior nav;
    int through_leader = 0;
    const auto result = RunTask(def, 3, nav, task, {0, 1}, 45,
                                [&](const sim::World&, const sim::SensorSystem&) {
                                  if (nav.Localizer(1) == 0) ++through_leader;
                                },
                                {"leader", "follower"});
    ASSERT_EQ(result.status.state, BehaviorState::kDone) << result.status.reason;
    EXPECT_LT(Dist(result.final_poses[1], {6.8, 3.2}), 0.3);
    // The follower role says where it drives, not how it localizes: its
    // gps reports, so it never localizes through the leader.
    EXPECT_EQ(through_leader, 0);
  }
  {
    NavigateBehavior nav;
    int through_leader = 0;
    const auto result = RunTask(def, 3, nav, task, {0, 1}, 45,
                                [&](const sim::World&, const sim::SensorSystem&) {
                                  if (nav.Localizer(1) == 0) ++through_leader;
                                },
                                {}, {testing::KillDevice(1, "gps")});
    ASSERT_EQ(result.status.state, BehaviorState::kDone) << result.status.reason;
    EXPECT_LT(Dist(result.final_poses[1], {6.8, 3.2}), 0.3);
    EXPECT_GT(through_leader, 100);
  }
}

class ChainTest : public ::testing::TestWithParam<int> {};

TEST_P(ChainTest, ALineOfFollowersLocalizingThroughOneAnotherReachesTheGoals) {
  const int followers = GetParam();
  sim::WorldDef def = Arena(20, 6);
  def.robots.push_back(Robot("lead", "leader", {8.0, 3.0, 0.0}));
  for (int k = 1; k <= followers; ++k)
    def.robots.push_back(Robot("f" + std::to_string(k), "follower", {8.0 - 1.2 * k, 3.0, 0.0}));
  std::vector<int> robots;
  for (int k = 0; k <= followers; ++k) robots.push_back(k);
  TaskSpec task;
  task.type = "navigate";
  task.goal = sim::Vec2{14.0, 3.0};
  task.goal_radius = 0.3;
  task.time_limit = 60;
  task.numbers["spacing"] = 1.2;
  NavigateBehavior nav;
  // How often the last follower localized through another follower (the
  // robots ahead of it hide the leader, Fig. 4).
  int through_follower = 0, samples = 0;
  double last_error = 0;  // worst estimate error of the last follower [m]
  double error_sum = 0;
  int error_samples = 0;
  const auto result = RunTask(def, 5, nav, task, robots, 60, [&](const sim::World& w, const sim::SensorSystem&) {
    // Compared on the step right after an update, when the estimate is for
    // (almost) the world's time: a 10 Hz estimate lags by up to 0.1 s otherwise.
    sim::Pose2 est;
    double stamp = 0;
    // The first fixes are single raw measurements compounded along the
    // chain; the filter has settled after 2 s.
    if (nav.PoseEstimate(followers, &est, &stamp) && w.Time() - stamp < 1.5 * def.physics.time_step &&
        w.Time() > 2.0) {
      const sim::Pose2 truth = w.Bodies()[w.RobotBody(followers)].pose;
      const double e = std::hypot(est.x - truth.x, est.y - truth.y);
      last_error = std::max(last_error, e);
      error_sum += e;
      ++error_samples;
    }
    const int loc = nav.Localizer(followers);
    if (loc < 0) return;
    ++samples;
    if (loc != 0) ++through_follower;
  });
  const double mean_error = error_sum / std::max(1, error_samples);
  std::printf("followers %d: last follower's estimate error mean %.3f m, worst %.3f m; done in %.1f s\n",
              followers, mean_error, last_error, result.end_time);
  ASSERT_EQ(result.status.state, BehaviorState::kDone) << result.status.reason << " / " << result.status.phase;
  for (int k = 0; k <= followers; ++k) {
    EXPECT_LT(Dist(result.final_poses[k], {14.0 - 1.2 * k, 3.0}), 0.3) << "member " << k;
  }
  // Errors add up along the chain (each link adds the fiducial's noise and
  // the localizer's heading error times the range) but stay bounded.
  EXPECT_GT(error_samples, 50);
  EXPECT_LT(mean_error, 0.03 + 0.02 * followers);
  EXPECT_LT(last_error, 0.1 + 0.06 * followers);
  if (followers >= 2) {
    EXPECT_GT(through_follower, samples / 2);
  }
  EXPECT_LT(result.end_time, 40.0);
}

INSTANTIATE_TEST_SUITE_P(Followers, ChainTest, ::testing::Values(1, 3, 5));

TEST(NavigateTest, FollowerWithItsLeaderBehindAWallFailsWithLostLocalizer) {
  sim::WorldDef def = Arena(10, 6);
  def.obstacles.push_back(Block("wall", {5.0, 3.0}, {0.1, 3.0}));
  def.robots.push_back(Robot("lead", "leader", {7.0, 3.0, 0.0}));
  def.robots.push_back(Robot("foll", "follower", {3.0, 3.0, 0.0}));
  TaskSpec task;
  task.type = "navigate";
  task.posts = {{8.5, 3.0}, {8.5, 4.5}};
  task.numbers["lost_timeout"] = 3;
  NavigateBehavior nav;
  const auto result = RunTask(def, 1, nav, task, {0, 1}, 10);
  ASSERT_EQ(result.status.state, BehaviorState::kFailed);
  EXPECT_NE(result.status.reason.find("lost localizer"), std::string::npos) << result.status.reason;
  EXPECT_NE(result.status.reason.find("foll"), std::string::npos);
  EXPECT_NEAR(result.end_time, 3.0, 0.1);
  // It never knew where it was, so it only turned on the spot.
  EXPECT_LT(Dist(result.final_poses[1], {3.0, 3.0}), 0.05);
}

TEST(NavigateTest, TimeLimitFailsWithTheCountOfArrivedMembers) {
  sim::WorldDef def = Arena(10, 6);
  def.robots.push_back(Robot("lead", "leader", {1.0, 3.0, 0.0}));
  TaskSpec task;
  task.type = "navigate";
  task.goal = sim::Vec2{9.0, 3.0};
  task.time_limit = 4;
  NavigateBehavior nav;
  const auto result = RunTask(def, 1, nav, task, {0}, 10);
  ASSERT_EQ(result.status.state, BehaviorState::kFailed);
  EXPECT_NE(result.status.reason.find("time limit"), std::string::npos) << result.status.reason;
  EXPECT_NE(result.status.reason.find("0 of 1"), std::string::npos) << result.status.reason;
  EXPECT_NEAR(result.end_time, 4.0, 0.05);
}

TEST(NavigateTest, SameSeedSameTrajectoryOtherSeedAnother) {
  sim::WorldDef def = Arena(10, 6);
  def.obstacles.push_back(Block("box", {5.0, 2.0}, {0.3, 0.3}));
  def.robots.push_back(Robot("lead", "leader", {2.0, 2.0, 0.0}));
  def.robots.push_back(Robot("foll", "follower", {1.0, 3.2, 0.0}));
  TaskSpec task;
  task.type = "navigate";
  task.posts = {{8.0, 2.0}, {6.8, 3.2}};
  task.time_limit = 40;
  NavigateBehavior a, b, c;
  const auto ra = RunTask(def, 9, a, task, {0, 1}, 40);
  const auto rb = RunTask(def, 9, b, task, {0, 1}, 40);
  const auto rc = RunTask(def, 10, c, task, {0, 1}, 40);
  ASSERT_EQ(ra.status.state, BehaviorState::kDone) << ra.status.reason;
  EXPECT_EQ(ra.hash, rb.hash);
  EXPECT_EQ(ra.end_time, rb.end_time);
  ASSERT_EQ(ra.trail.size(), rb.trail.size());
  for (size_t i = 0; i < ra.trail.size(); ++i) {
    EXPECT_EQ(ra.trail[i][1].x, rb.trail[i][1].x);
    EXPECT_EQ(ra.trail[i][1].y, rb.trail[i][1].y);
  }
  EXPECT_NE(ra.hash, rc.hash);
}

TEST(NavigateTest, FactoryMakesNavigateAndFindEntity) {
  EXPECT_NE(dynamic_cast<NavigateBehavior*>(MakeTaskBehavior("navigate").get()), nullptr);
  EXPECT_NE(MakeTaskBehavior("find_entity"), nullptr);
}

}  // namespace
}  // namespace coalesce::behaviors
