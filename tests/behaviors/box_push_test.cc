// Box pushing in real physics: the arena's 15 kg crate (mu 0.25: 36.8 N of
// ground friction) needs both pushers' 25 N each; the 3 kg light box (14.7
// N) needs one. Outcomes are measured on the world's bodies.
#include "behaviors/box_push.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "tests/behaviors/task_harness.h"

namespace coalesce::behaviors {
namespace {

using harness::TaskRun;

constexpr double kDeg = M_PI / 180;

// A 10 x 10 m arena with the crate at (5, 5) and the light box at (5, 2);
// pushers start behind (west of) them.
sim::WorldDef PushArena(bool watcher) {
  sim::WorldDef def;
  def.robot_types["pusher"] = harness::PusherType();
  def.robot_types["watcher"] = harness::WatcherType();
  def.objects.push_back(harness::BoxObject("crate1", 1.0, {5, 5, 0}, 15, 0.25, "orange", 101));
  def.objects.push_back(harness::BoxObject("box2", 0.4, {5, 2, 0}, 3, 0.5, "yellow", -1));
  def.robots.push_back(harness::Robot("r1", "pusher", {2.0, 4.3, 0.2}));
  def.robots.push_back(harness::Robot("r2", "pusher", {2.0, 5.7, -0.2}));
  def.robots.push_back(harness::Robot("r3", "pusher", {2.0, 2.0, 0.0}));
  if (watcher) def.robots.push_back(harness::Robot("w1", "watcher", {5.6, 8.3, -1.2}));
  return def;
}

TaskSpec CrateTask() {
  TaskSpec t;
  t.id = "push_crate";
  t.type = "box_push";
  t.goal = sim::Vec2{5, 5};
  t.target = "crate1";
  t.distance = 1.0;
  t.direction = {1, 0};
  t.time_limit = 40;
  t.color = "orange";
  t.numbers = {{"fiducial", 101}, {"box_length", 1.0}, {"box_width", 1.0}, {"stall_time", 3}};
  return t;
}

TaskSpec LightBoxTask() {
  TaskSpec t;
  t.id = "push_box2";
  t.type = "box_push";
  t.goal = sim::Vec2{5, 2};
  t.target = "box2";
  t.distance = 1.0;
  t.direction = {1, 0};
  t.time_limit = 40;
  t.color = "yellow";
  t.numbers = {{"box_length", 0.4}, {"box_width", 0.4}};
  return t;
}

TEST(BoxPushTest, TwoPushersMoveTheHeavyCrateStraight) {
  TaskRun run(PushArena(false), 7);
  BoxPushBehavior push;
  const double end = run.Run(push, CrateTask(),
                             {run.MemberFor("r1", "push_a"), run.MemberFor("r2", "push_b")}, 40);
  const BehaviorStatus& s = push.Status();
  EXPECT_EQ(s.state, BehaviorState::kDone) << s.phase << ": " << s.reason;
  const sim::Pose2 crate = run.Object(0).pose;
  EXPECT_GE(crate.x - 5.0, 1.0) << s.reason;
  EXPECT_NEAR(crate.y, 5.0, 0.15);
  EXPECT_LT(std::abs(sim::WrapAngle(crate.theta)), 10 * kDeg);
  EXPECT_LT(end, 40.0);
  // The push started on the synchronizing message, after both were ready.
  EXPECT_EQ(run.Messages().Count("ready"), 2);
  EXPECT_EQ(run.Messages().Count("push"), 1);
  // Nothing else moved the light box.
  EXPECT_NEAR(run.Object(1).pose.x, 5.0, 1e-6);
}

// Slots go by where the pushers stand, not by their role names: a
// leader-follower coalition names only its leader ("leader", ""), and with
// slots in name order the unnamed follower (r2, north) took the south slot,
// the leader the north one, and the two met head-on behind the crate.
TEST(BoxPushTest, PushersTakeFaceSlotsByGeometryWhateverTheirRoleNames) {
  TaskRun run(PushArena(false), 7);
  BoxPushBehavior push;
  run.Run(push, CrateTask(), {run.MemberFor("r1", "leader"), run.MemberFor("r2", "")}, 40);
  const BehaviorStatus& s = push.Status();
  EXPECT_EQ(s.state, BehaviorState::kDone) << s.phase << ": " << s.reason;
  EXPECT_GE(run.Object(0).pose.x - 5.0, 1.0) << s.reason;
  EXPECT_NEAR(run.Object(0).pose.y, 5.0, 0.15);
}

// "Done" means the crate moved the distance: the pushers stop on the box's
// measured progress (its fiducial), not only on how far they drove, which
// runs 5-7 cm ahead of the box (the bumper's give, the crate's turn) and so
// ended pushes at 0.98-0.99 m on some seeds.
TEST(BoxPushTest, DoneOnlyWhenTheCrateMovedTheDistanceOnEverySeed) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    TaskRun run(PushArena(false), seed);
    BoxPushBehavior push;
    TaskSpec task = CrateTask();
    task.numbers["margin"] = 0.05;
    run.Run(push, task, {run.MemberFor("r1", "push_a"), run.MemberFor("r2", "push_b")}, 40);
    ASSERT_EQ(push.Status().state, BehaviorState::kDone) << "seed " << seed << ": " << push.Status().reason;
    const sim::Pose2 crate = run.Object(0).pose;
    EXPECT_GE(std::hypot(crate.x - 5.0, crate.y - 5.0), 1.0) << "seed " << seed << ": " << push.Status().reason;
  }
}

TEST(BoxPushTest, OnePusherStallsOnTheCrateButMovesTheLightBox) {
  {
    TaskRun run(PushArena(false), 7);
    BoxPushBehavior push;
    TaskSpec task = CrateTask();
    run.Run(push, task, {run.MemberFor("r1", "push_a")}, 40);
    const BehaviorStatus& s = push.Status();
    EXPECT_EQ(s.state, BehaviorState::kFailed) << s.reason;
    EXPECT_EQ(s.phase, "stalled") << s.reason;
    EXPECT_EQ(run.Messages().Count("stall"), 1);
    // 25 N against 36.8 N: the crate did not budge.
    EXPECT_NEAR(run.Object(0).pose.x, 5.0, 0.02);
  }
  {
    TaskRun run(PushArena(false), 7);
    BoxPushBehavior push;
    run.Run(push, LightBoxTask(), {run.MemberFor("r3", "push_a")}, 40);
    const BehaviorStatus& s = push.Status();
    EXPECT_EQ(s.state, BehaviorState::kDone) << s.phase << ": " << s.reason;
    const sim::Pose2 box = run.Object(1).pose;
    EXPECT_GE(box.x - 5.0, 1.0) << s.reason;
    EXPECT_NEAR(box.y, 2.0, 0.15);
    EXPECT_LT(std::abs(sim::WrapAngle(box.theta)), 10 * kDeg);
  }
}

TEST(BoxPushTest, PusherWatcherCoalitionPushesOnTheWatchersEstimate) {
  TaskRun run(PushArena(true), 7);
  BoxPushBehavior push;
  const double end = run.Run(push, CrateTask(),
                             {run.MemberFor("r1", "push_a"), run.MemberFor("r2", "push_b"),
                              run.MemberFor("w1", "watcher")},
                             40);
  const BehaviorStatus& s = push.Status();
  EXPECT_EQ(s.state, BehaviorState::kDone) << s.phase << ": " << s.reason;
  EXPECT_NE(s.reason.find("watcher"), std::string::npos) << s.reason;
  // The watcher was ready before the push began and reported while it ran.
  EXPECT_EQ(run.Messages().Count("ready"), 3);
  EXPECT_GT(push.WatcherReports(), 20);
  const sim::Pose2 crate = run.Object(0).pose;
  EXPECT_GE(crate.x - 5.0, 1.0) << s.reason;
  EXPECT_LT(std::abs(sim::WrapAngle(crate.theta)), 10 * kDeg);
  // The watcher's estimate is the crate's real displacement within its
  // camera noise.
  EXPECT_NEAR(push.Belief(0), crate.x - 5.0, 0.1);
  EXPECT_LT(end, 40.0);
}

// A pusher with a laser squares up to a box turned by 8.6 degrees: it fits
// the rear face from its beams and pushes perpendicular to it.
TEST(BoxPushTest, LaserPusherAlignsPerpendicularToATurnedFace) {
  sim::WorldDef def = PushArena(false);
  def.robot_types["pusher"].devices.push_back(harness::Device(
      "laser", {{"fov", 180}, {"range", 4}, {"beams", 31}, {"rate", 10}}, {0.2, 0, 0}));
  const double turn = 0.15;
  def.objects[1].pose.theta = turn;
  TaskRun run(def, 7);
  BoxPushBehavior push;
  double heading_at_push = 1e9;
  run.Run(push, LightBoxTask(), {run.MemberFor("r3", "push_a")}, 40, [&] {
    if (heading_at_push > 1e8 && push.Status().phase == "push") heading_at_push = run.Robot(2).pose.theta;
  });
  const BehaviorStatus& s = push.Status();
  EXPECT_EQ(s.state, BehaviorState::kDone) << s.phase << ": " << s.reason;
  EXPECT_NEAR(heading_at_push, turn, 3 * kDeg);
  const sim::Pose2 box = run.Object(1).pose;
  EXPECT_GE(std::hypot(box.x - 5.0, box.y - 2.0), 1.0);
  EXPECT_LT(std::abs(sim::WrapAngle(box.theta - turn)), 10 * kDeg);
  // It went along its face normal, not along the requested +x.
  EXPECT_NEAR(std::atan2(box.y - 2.0, box.x - 5.0), turn, 5 * kDeg);
}

TEST(BoxPushTest, FailsAtTheTimeLimitAndOnMissingInputs) {
  TaskRun run(PushArena(false), 7);
  BoxPushBehavior push;
  TaskSpec task = CrateTask();
  task.time_limit = 5;  // not even enough to reach the crate
  const double end =
      run.Run(push, task, {run.MemberFor("r1", "push_a"), run.MemberFor("r2", "push_b")}, 20);
  EXPECT_EQ(push.Status().state, BehaviorState::kFailed);
  EXPECT_EQ(push.Status().phase, "timeout");
  EXPECT_NEAR(end, 5.0, 0.05);
  EXPECT_NEAR(run.Object(0).pose.x, 5.0, 1e-9);

  BoxPushBehavior no_goal;
  task.goal.reset();
  no_goal.Start(0, task, {run.MemberFor("r1", "push_a")});
  EXPECT_EQ(no_goal.Status().state, BehaviorState::kFailed);
  TaskRun watched(PushArena(true), 7);
  BoxPushBehavior no_pusher;
  no_pusher.Start(0, CrateTask(), {watched.MemberFor("w1", "watcher")});
  EXPECT_NE(no_pusher.Status().reason.find("bumper"), std::string::npos);
  EXPECT_EQ(no_pusher.Status().state, BehaviorState::kFailed);
}

TEST(BoxPushTest, MakeTaskBehaviorKnowsTheseTypes) {
  for (const char* type : {"box_push", "forage", "cleanup", "sentry"}) {
    EXPECT_NE(MakeTaskBehavior(type), nullptr) << type;
  }
  EXPECT_EQ(MakeTaskBehavior("juggle"), nullptr);
}

// The 40-robot line of the FTC experiment in small: three pushers side by
// side 0.45 m apart (7 cm between them), all heading for places to their east along a wide box.
// They leave the row straight ahead (depart) and one after another (stagger:
// the one nearest its way goes first), so none touches another.
TEST(BoxPushTest, PushersLeavingAPackedRowQueueUpAndNeverTouch) {
  sim::WorldDef def;
  def.robot_types["pusher"] = harness::PusherType();
  sim::ObjectDef wide = harness::BoxObject("wide", 1.0, {5, 4, 0}, 20, 0.25, "orange", 101);
  wide.shape.half_extents = {1.5, 0.3};
  def.objects.push_back(wide);
  def.robots.push_back(harness::Robot("w", "pusher", {1.0, 1.0, M_PI / 2}));
  def.robots.push_back(harness::Robot("m", "pusher", {1.45, 1.0, M_PI / 2}));
  def.robots.push_back(harness::Robot("e", "pusher", {1.9, 1.0, M_PI / 2}));
  TaskRun run(def, 3);
  TaskSpec t;
  t.id = "push_wide";
  t.type = "box_push";
  t.goal = sim::Vec2{5, 4};
  t.distance = 1.0;
  t.direction = {0, 1};
  t.time_limit = 60;
  t.numbers = {{"fiducial", 101}, {"box_length", 0.6}, {"box_width", 3.0},
               {"depart", 0.6},   {"stagger", 2.0},    {"margin", 0.15}};
  BoxPushBehavior push;
  std::vector<double> left_row(3, -1);  // s: when each first moved 0.1 m
  int robot_contacts = 0;
  run.Run(
      push, t,
      {run.MemberFor("e", "push_a"), run.MemberFor("m", "push_b"), run.MemberFor("w", "push_c")},
      60, [&] {
        for (int r = 0; r < 3; ++r) {
          const sim::Pose2 p = run.Robot(r).pose;
          const double start_x = 1.0 + 0.45 * r;
          if (left_row[r] < 0 && std::hypot(p.x - start_x, p.y - 1.0) > 0.1)
            left_row[r] = run.World().Time();
        }
        const auto& bodies = run.World().Bodies();
        for (const sim::Contact& c : run.World().Contacts()) {
          robot_contacts += bodies[c.body_a].kind == sim::BodyKind::kRobot &&
                            bodies[c.body_b].kind == sim::BodyKind::kRobot;
        }
      });
  const BehaviorStatus& s = push.Status();
  ASSERT_EQ(s.state, BehaviorState::kDone) << s.phase << ": " << s.reason;
  EXPECT_EQ(run.Messages().Count("start"), 3);
  // East first, then the middle one, then the west one, two seconds apart.
  EXPECT_GT(left_row[1] - left_row[2], 1.8);
  EXPECT_GT(left_row[0] - left_row[1], 1.8);
  EXPECT_LT(left_row[0] - left_row[2], 4.5);
  EXPECT_EQ(robot_contacts, 0);
  EXPECT_GE(run.Object(0).pose.y - 4.0, 1.0);
  EXPECT_LT(std::abs(sim::WrapAngle(run.Object(0).pose.theta)), 10 * kDeg);
}

// Two pushers that come along the face from one side (both north-west of
// the crate, in a row at the same offset across the push) have the north
// slot on the south pusher's way. Driving straight, the far one (a, slot 0,
// south) shoved b off the north slot and the two wedged against the crate's
// corner for the rest of the run (the 30-robot warehouse, optimal-ilp's
// coalition); going first to a point behind its slot, a passes behind b.
TEST(BoxPushTest, PushersComingAlongTheFacePassBehindTheSlotsOnTheirWay) {
  sim::WorldDef def;
  def.robot_types["pusher"] = harness::PusherType();
  def.objects.push_back(harness::BoxObject("crate1", 1.0, {5, 5, 0}, 15, 0.25, "orange", 101));
  def.robots.push_back(harness::Robot("a", "pusher", {1.7, 7.0, 0.0}));
  def.robots.push_back(harness::Robot("b", "pusher", {2.9, 7.0, 0.0}));
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    TaskRun run(def, seed);
    BoxPushBehavior push;
    run.Run(push, CrateTask(), {run.MemberFor("a", "push_a"), run.MemberFor("b", "push_b")}, 40);
    const BehaviorStatus& s = push.Status();
    EXPECT_EQ(s.state, BehaviorState::kDone) << "seed " << seed << ": " << s.phase << ": " << s.reason;
    EXPECT_GE(run.Object(0).pose.x - 5.0, 1.0) << "seed " << seed;
  }
}

// A re-planned push (TaskSpec::blocked, after a repair): r3 stands where the
// south pusher would, against the crate's rear face, and cannot be shoved
// (it holds still on its 25 N drive; a dead one holds with 53 N of chassis
// friction). The pushers take the free north span of the face in a column,
// r2 at the crate and r1 on its back, and move the crate the whole metre
// without turning it; r3 stays where it is. Planned as a first start, r1
// took the slot behind r3 and the crate did not move.
TEST(BoxPushTest, RePlannedPushUsesTheFreeSpanOfTheFaceInAColumn) {
  sim::WorldDef def;
  def.robot_types["pusher"] = harness::PusherType();
  def.objects.push_back(harness::BoxObject("crate1", 1.0, {5, 5, 0}, 15, 0.25, "orange", 101));
  def.robots.push_back(harness::Robot("r1", "pusher", {2.0, 4.6, 0.0}));
  def.robots.push_back(harness::Robot("r2", "pusher", {3.0, 5.2, 0.0}));
  def.robots.push_back(harness::Robot("r3", "pusher", {4.265, 4.75, 0.0}));
  TaskRun run(def, 7);
  BoxPushBehavior push;
  TaskSpec task = CrateTask();
  task.blocked = {{4.265, 4.75}};
  task.numbers["moved_before"] = 0.3;
  run.Run(push, task, {run.MemberFor("r1", "push_a"), run.MemberFor("r2", "push_b")}, 40);
  const BehaviorStatus& s = push.Status();
  ASSERT_EQ(s.state, BehaviorState::kDone) << s.phase << ": " << s.reason;
  EXPECT_GE(run.Object(0).pose.x - 5.0, 1.0) << s.reason;
  EXPECT_LT(std::abs(sim::WrapAngle(run.Object(0).pose.theta)), 10 * kDeg);
  // In a column: r1 right behind r2, both north of the dead robot's span.
  EXPECT_LT(run.Robot(0).pose.x, run.Robot(1).pose.x - 0.4);
  EXPECT_NEAR(run.Robot(0).pose.y, run.Robot(1).pose.y, 0.1);
  EXPECT_GT(run.Robot(1).pose.y, 4.75 + 0.38);
  EXPECT_LT(std::hypot(run.Robot(2).pose.x - 4.265, run.Robot(2).pose.y - 4.75), 0.05);
  // Progress is told from the task's first start: 0.3 m before, 1 m now.
  EXPECT_NE(s.reason.find("the box moved 1.3"), std::string::npos) << s.reason;
}

TEST(BoxPushTest, SameSeedSameTrajectory) {
  auto trace = [](std::uint64_t seed) {
    TaskRun run(PushArena(false), seed);
    BoxPushBehavior push;
    std::vector<std::uint64_t> hashes;
    run.Run(push, CrateTask(), {run.MemberFor("r1", "push_a"), run.MemberFor("r2", "push_b")}, 15,
            [&] { hashes.push_back(run.World().StateHash()); });
    return hashes;
  };
  const std::vector<std::uint64_t> a = trace(7), b = trace(7), c = trace(8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

}  // namespace
}  // namespace coalesce::behaviors
