// The live loop's task manager in real physics: tasks are announced at their
// arrival, allocated from the live state, carried out by their behaviors and
// judged from the world; tasks nobody can take are announced again.
#include "behaviors/task_manager.h"

#include <gtest/gtest.h>

#include <memory>

#include "tests/behaviors/nav_harness.h"

namespace coalesce::behaviors {
namespace {

using testing::RoundRobot;

using testing::Live;

// Two round robots with gps in an empty 6 x 6 arena; one task of `type`
// needing one gps robot, arriving at `arrives`.
Live MakeLive(const std::string& type, double arrives, const std::string& need_kind = "gps") {
  Live l;
  l.def.arena.width = 6;
  l.def.arena.height = 6;
  l.def.robot_types["bot"] = RoundRobot("bot", true);
  l.def.robots = {testing::Robot("a", "bot", {1, 1, 0}), testing::Robot("b", "bot", {1, 5, 0})};
  allocation::ResourceKind gps;
  gps.name = "gps";
  l.problem.space.kinds = {gps};
  allocation::FinishResourceSpace(l.problem.space);
  l.problem.robots = testing::AllocationRobots(l.def, l.problem.space);
  allocation::Task task;
  task.id = "go";
  task.type = type;
  task.value = 10;
  task.arrival = arrives;
  allocation::Need need;
  need.kind = need_kind;
  task.needs = {need};
  l.problem.tasks = {task};
  TaskSpec spec;
  spec.id = "go";
  spec.type = type;
  spec.goal = sim::Vec2{4, 1};
  spec.goal_radius = 0.3;
  spec.time_limit = 30;
  l.specs = {spec};
  return l;
}

struct Outcome {
  std::vector<TaskEvent> events;
  std::vector<TaskRecord> records;
  sim::Pose2 a;
};

Outcome RunLive(Live& l, double seconds, double reannounce = 5) {
  testing::LiveOptions options;
  options.reannounce_every = reannounce;
  testing::LiveLoop loop(l, 1, options);
  Outcome out;
  out.events = loop.Run(seconds);
  out.records = loop.Manager().Records();
  out.a = loop.RobotPose(0);
  return out;
}

std::vector<std::string> Types(const Outcome& o) {
  std::vector<std::string> t;
  for (const TaskEvent& e : o.events) t.push_back(e.type);
  return t;
}

TEST(TaskManagerTest, AnnouncesAtArrivalAllocatesFromLivePosesAndJudgesInTheWorld) {
  Live l = MakeLive("navigate", 2.0);
  const Outcome o = RunLive(l, 20);
  ASSERT_GE(o.events.size(), 4u);
  EXPECT_EQ(Types(o)[0], "task_announced");
  EXPECT_NEAR(o.events[0].time, 2.0, 0.02);
  EXPECT_EQ(Types(o)[1], "task_allocated");
  EXPECT_EQ(Types(o)[2], "task_started");
  EXPECT_EQ(Types(o)[3], "task_succeeded");
  ASSERT_EQ(o.records.size(), 1u);
  EXPECT_EQ(o.records[0].state, TaskState::kSucceeded);
  ASSERT_EQ(o.records[0].coalition.size(), 1u);
  // Whichever robot the method chose, the world shows it at the goal.
  EXPECT_LE(o.records[0].measured.at("farthest_from_goal"), 0.3);
  EXPECT_GT(o.records[0].finished_at, o.records[0].allocated_at);
}

TEST(TaskManagerTest, ATaskNobodyCanTakeIsAnnouncedAgainOnItsTimer) {
  Live l = MakeLive("navigate", 0.0, "gps");
  l.problem.space.kinds.push_back({"arm", 2, {}});
  allocation::FinishResourceSpace(l.problem.space);
  for (allocation::Robot& r : l.problem.robots) allocation::DeriveRobotResources(l.problem.space, r);
  l.problem.tasks[0].needs[0].kind = "arm";  // nobody has an arm
  const Outcome o = RunLive(l, 3.5, 1.0);
  int reannounced = 0;
  for (const TaskEvent& e : o.events) reannounced += e.type == "task_reannounced";
  EXPECT_EQ(reannounced, 3);  // at 1, 2 and 3 s
  EXPECT_EQ(o.records[0].state, TaskState::kAnnounced);
  EXPECT_EQ(o.records[0].rounds, 4);
  // Nobody was driven.
  EXPECT_NEAR(o.a.x, 1.0, 1e-3);
}

TEST(TaskManagerTest, ATaskTypeWithoutABehaviorFailsWithTheReason) {
  Live l = MakeLive("dance", 0.5);
  const Outcome o = RunLive(l, 1.0);
  EXPECT_EQ(o.records[0].state, TaskState::kFailed);
  EXPECT_NE(o.records[0].reason.find("no behavior carries out tasks of type 'dance'"),
            std::string::npos);
}

// Two tasks, the second after the first (TaskSpec::after): `first_type`
// decides how the first ends ("dance" has no behavior, so it fails at once).
Live MakeOrdered(const std::string& first_type) {
  Live l = MakeLive(first_type, 0.5);
  l.problem.tasks.push_back(l.problem.tasks[0]);
  l.problem.tasks[1].id = "then";
  l.problem.tasks[1].type = "navigate";
  l.specs.push_back(l.specs[0]);
  l.specs[1].id = "then";
  l.specs[1].type = "navigate";
  l.specs[1].goal = sim::Vec2{4, 5};
  l.specs[1].after = {"go"};
  return l;
}

TEST(TaskManagerTest, ATaskAfterAnotherWaitsForItsSuccessAndFailsWithItsFailure) {
  Live l = MakeOrdered("navigate");
  Outcome o = RunLive(l, 25);
  ASSERT_EQ(o.records.size(), 2u);
  EXPECT_EQ(o.records[0].state, TaskState::kSucceeded);
  EXPECT_EQ(o.records[1].state, TaskState::kSucceeded);
  // Announced only when "go" succeeded, though it arrived with it.
  EXPECT_EQ(o.records[1].waiting_on, "go");
  EXPECT_GE(o.records[1].announced_at, o.records[0].finished_at);
  EXPECT_GT(o.records[1].announced_at, 1.0);

  Live bad = MakeOrdered("dance");
  o = RunLive(bad, 3);
  EXPECT_EQ(o.records[0].state, TaskState::kFailed);
  EXPECT_EQ(o.records[1].state, TaskState::kFailed);
  EXPECT_EQ(o.records[1].reason, "precondition go failed");
  EXPECT_TRUE(o.records[1].coalition.empty());
}

TEST(TaskManagerTest, UnknownMethodIsBadInput) {
  Live l = MakeLive("navigate", 0);
  TaskManagerOptions options;
  options.method = "no-such-method";
  EXPECT_THROW(TaskManager(l.def, l.problem, l.specs, options), allocation::InputError);
}

}  // namespace
}  // namespace coalesce::behaviors
