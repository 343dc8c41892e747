// The live loop judges sentry duty and foraging from the world, not from
// what the behaviors believe: a sentry's report is held against the
// intruder's real motion, delivered pucks are counted from their poses.
#include <gtest/gtest.h>

#include <memory>

#include "behaviors/task_manager.h"
#include "tests/behaviors/task_harness.h"

namespace coalesce::behaviors {
namespace {

sim::RobotTypeDef SentryType() {
  sim::RobotTypeDef t = harness::WatcherType();
  t.name = "sentry";
  t.devices = {harness::Device("laser", {{"fov", 180}, {"range", 8}, {"beams", 16}, {"rate", 10}}),
               harness::Device("gps", {{"rate", 10}})};
  return t;
}

sim::RobotTypeDef WalkerType() {
  sim::RobotTypeDef t = harness::WatcherType();
  t.name = "walker";
  t.devices = {};
  return t;
}

struct Live {
  sim::WorldDef def;
  allocation::Problem problem;
  std::vector<TaskSpec> specs;
};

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
  allocation::ResourceKind laser;
  laser.name = "laser";
  l.problem.space.kinds = {laser};
  allocation::FinishResourceSpace(l.problem.space);
  for (const sim::RobotDef& r : l.def.robots) {
    allocation::Robot robot;
    robot.id = r.id;
    robot.type = r.type;
    for (const sim::DeviceDef& d : l.def.robot_types.at(r.type).devices) {
      robot.devices.push_back({d.kind, d.name, d.attributes});
    }
    allocation::DeriveRobotResources(l.problem.space, robot);
    l.problem.robots.push_back(robot);
  }
  allocation::Task task;
  task.id = "watch";
  task.type = "sentry";
  task.value = 10;
  allocation::Need need;
  need.kind = "laser";
  need.slot = "post_a";
  task.needs = {need};
  need.slot = "post_b";
  task.needs.push_back(need);
  allocation::Constraint apart;
  apart.slots = {"post_a", "post_b"};
  task.constraints.push_back(apart);
  l.problem.tasks = {task};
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

// Steps the live loop; robot `walker` drives east at 0.4 m/s from `walk_at`.
TaskRecord RunSentry(Live& l, int walker, double walk_at) {
  std::unique_ptr<sim::World> world = sim::MakeBox2dWorld(l.def);
  sim::SensorSystem sensors(l.def, 3);
  TaskManagerOptions options;
  options.method = "optimal";
  TaskManager manager(l.def, l.problem, l.specs, options);
  std::vector<int> robot_body;
  for (int r = 0; r < 4; ++r) robot_body.push_back(world->RobotBody(r));
  sensors.Update(0, world->Bodies(), world->Contacts());
  for (int i = 0; i < 26 * 60; ++i) {
    manager.Step(world->Time(), world->Bodies(), robot_body, {}, sensors);
    for (int r = 0; r < 4; ++r) {
      WheelCommand c = manager.Drives(r) ? manager.Command(r) : WheelCommand{};
      if (r == walker && world->Time() >= walk_at) c = {0.4, 0.4};
      world->SetWheelSpeeds(r, c.left, c.right);
    }
    world->Step();
    sensors.Update(world->Time(), world->Bodies(), world->Contacts());
  }
  return manager.Records()[0];
}

TEST(TaskJudgeTest, SentryDetectionIsTimedFromTheIntrudersFirstMove) {
  Live l = SentryLive("intruder");
  const TaskRecord rec = RunSentry(l, 2, 10.0);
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
  const TaskRecord rec = RunSentry(l, 3, 8.0);
  EXPECT_EQ(rec.state, TaskState::kFailed);
  EXPECT_NE(rec.reason.find("no intruder"), std::string::npos) << rec.reason;
  EXPECT_FALSE(rec.measured.count("detection_time"));
}

TEST(TaskJudgeTest, AReportBeforeTheTargetMovedFails) {
  // The robot that walks into the area is not the task's target: the
  // sentries see motion, but the world says the intruder never moved.
  Live l = SentryLive("other");
  const TaskRecord rec = RunSentry(l, 2, 10.0);
  EXPECT_EQ(rec.state, TaskState::kFailed);
  EXPECT_NE(rec.reason.find("before other moved"), std::string::npos) << rec.reason;
  EXPECT_FALSE(rec.measured.count("detection_time"));
  EXPECT_GT(rec.measured.at("detection_error"), 1.0);
}

}  // namespace
}  // namespace coalesce::behaviors
