// The live loop judges sentry duty and foraging from the world, not from
// what the behaviors believe: a sentry's report is held against the
// intruder's real motion, delivered pucks are counted from their poses.
#include <gtest/gtest.h>

#include <memory>

#include "behaviors/task_manager.h"
#include "tests/behaviors/nav_harness.h"

namespace coalesce::behaviors {
namespace {

using harness::SentryType;

sim::RobotTypeDef WalkerType() {
  sim::RobotTypeDef t = harness::WatcherType();
  t.name = "walker";
  t.devices = {};
  return t;
}

using testing::Live;

// The allocation problem of `def`'s robots (their devices of `kind` are the
// one resource) and one task `id` of `type` needing `slots` such devices on
// different robots.
allocation::Problem OneTaskProblem(const sim::WorldDef& def, const std::string& kind,
                                   const std::string& id, const std::string& type, int slots) {
  allocation::Problem problem;
  allocation::ResourceKind resource;
  resource.name = kind;
  problem.space.kinds = {resource};
  allocation::FinishResourceSpace(problem.space);
  problem.robots = testing::AllocationRobots(def, problem.space);
  allocation::Task task;
  task.id = id;
  task.type = type;
  task.value = 10;
  allocation::Constraint apart;
  for (int i = 0; i < slots; ++i) {
    allocation::Need need;
    need.kind = kind;
    need.slot = "slot" + std::to_string(i);
    task.needs.push_back(need);
    apart.slots.push_back(need.slot);
  }
  if (slots > 1) task.constraints.push_back(apart);
  problem.tasks = {task};
  return problem;
}

// Steps the live loop for `seconds`; robot `walker` (if >= 0) drives east at
// 0.4 m/s from `walk_at`. Returns the task's record.
TaskRecord RunLive(Live& l, double seconds, int walker = -1, double walk_at = 0) {
  testing::LiveLoop loop(l, 3);
  if (walker >= 0) loop.Script(walker, {{0.0, {0, 0}}, {walk_at, {0.4, 0.4}}});
  loop.Run(seconds);
  return loop.Manager().Records()[0];
}

// An 8 x 8 m arena: two sentries, an intruder (starting just west of the
// watched area, radius 1.2 m around (4, 6)) and a second walker; one sentry
// task for two laser robots.
Live SentryLive(const std::string& target) {
  Live l;
  l.def.arena.width = 8;
  l.def.arena.height = 8;
  l.def.robot_types["sentry"] = SentryType();
  l.def.robot_types["walker"] = WalkerType();
  l.def.robots = {harness::Robot("s1", "sentry", {2.5, 2.5, 1.57}),
                  harness::Robot("s2", "sentry", {5.5, 2.5, 1.57}),
                  harness::Robot("intruder", "walker", {2.2, 6.0, 0.0}),
                  harness::Robot("other", "walker", {0.6, 4.6, 0.0})};
  l.problem = OneTaskProblem(l.def, "laser", "watch", "sentry", 2);
  TaskSpec spec;
  spec.id = "watch";
  spec.type = "sentry";
  spec.goal = sim::Vec2{4, 6};
  spec.goal_radius = 1.2;
  spec.posts = {{2.5, 3.5}, {5.5, 3.5}};
  spec.target = target;
  spec.time_limit = 25;
  l.specs = {spec};
  return l;
}

TEST(TaskJudgeTest, SentryDetectionIsTimedFromTheIntrudersFirstMove) {
  Live l = SentryLive("intruder");
  const TaskRecord rec = RunLive(l, 26, 2, 10.0);
  ASSERT_EQ(rec.state, TaskState::kSucceeded) << rec.reason;
  ASSERT_TRUE(rec.measured.count("detection_time"));
  // It started moving on the first step after 10 s and was reported soon after.
  EXPECT_NEAR(rec.measured.at("intruder_moved_at"), 10.0, 0.05);
  EXPECT_GT(rec.measured.at("detection_time"), 0.0);
  EXPECT_LT(rec.measured.at("detection_time"), 2.0);
  EXPECT_NEAR(rec.measured.at("detected_at") - rec.measured.at("intruder_moved_at"),
              rec.measured.at("detection_time"), 1e-9);
  EXPECT_LT(rec.measured.at("detection_error"), 0.6);
}

TEST(TaskJudgeTest, MotionOutsideTheWatchedAreaIsNoIntruder) {
  // Another robot drives east just in front of the posts, in both lasers'
  // view but outside the watched area (radius 1.2 m around (4, 6)): not
  // reported.
  Live l = SentryLive("intruder");
  const TaskRecord rec = RunLive(l, 26, 3, 8.0);
  EXPECT_EQ(rec.state, TaskState::kFailed);
  EXPECT_NE(rec.reason.find("no intruder"), std::string::npos) << rec.reason;
  EXPECT_FALSE(rec.measured.count("detection_time"));
}

TEST(TaskJudgeTest, AReportBeforeTheTargetMovedFails) {
  // The robot that walks into the area is not the task's target: the
  // sentries see motion, but the world says the intruder never moved.
  Live l = SentryLive("other");
  const TaskRecord rec = RunLive(l, 26, 2, 10.0);
  EXPECT_EQ(rec.state, TaskState::kFailed);
  EXPECT_NE(rec.reason.find("before other moved"), std::string::npos) << rec.reason;
  EXPECT_FALSE(rec.measured.count("detection_time"));
  EXPECT_GT(rec.measured.at("detection_error"), 1.0);
}

TEST(TaskJudgeTest, CleanupCountsThePucksPutAtAWallNotThoseAlreadyThere) {
  // Two red pucks to push to their nearest walls; a third red one lies at
  // the east wall from the start and is no delivery.
  Live l;
  l.def.arena.width = 6;
  l.def.arena.height = 6;
  l.def.robot_types["forager"] = harness::ForagerType();
  l.def.objects.push_back(harness::Puck("red1", {1.3, 3.0}, "red"));
  l.def.objects.push_back(harness::Puck("red2", {3.2, 4.7}, "red"));
  l.def.objects.push_back(harness::Puck("red3", {5.92, 1.0}, "red"));
  l.def.robots.push_back(harness::Robot("f1", "forager", {3.0, 2.0, 2.4}));
  l.def.robots.push_back(harness::Robot("f2", "forager", {4.5, 3.0, 1.8}));
  l.problem = OneTaskProblem(l.def, "camera", "clean", "cleanup", 2);
  TaskSpec spec;
  spec.id = "clean";
  spec.type = "cleanup";
  spec.goal_radius = 0.3;
  spec.count = 2;
  spec.color = "red";
  spec.time_limit = 60;
  spec.numbers = {{"arena_width", 6}, {"arena_height", 6}};
  l.specs = {spec};
  const TaskRecord rec = RunLive(l, 61);
  ASSERT_EQ(rec.state, TaskState::kSucceeded) << rec.reason;
  EXPECT_EQ(rec.measured.at("delivered"), 2);
  EXPECT_EQ(rec.measured.at("delivered_believed"), 2);
  EXPECT_GT(rec.measured.at("elapsed"), 1.0);
  EXPECT_LT(rec.measured.at("elapsed"), 60.0);
}

}  // namespace
}  // namespace coalesce::behaviors
