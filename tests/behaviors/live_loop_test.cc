// The live loop's pieces for IQ-ASyMTRe: visibility from the sensors'
// models (occlusion by robots and obstacles, mounts, dead devices), coalition
// channels limited by comm range, and the IMS phase's find-entity plan
// steps run as tasks the initiating task waits on — all in real physics.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "allocation/method.h"
#include "behaviors/comm_channel.h"
#include "behaviors/live_visibility.h"
#include "behaviors/task_manager.h"
#include "sim/sensor_scene.h"
#include "tests/behaviors/nav_harness.h"

namespace coalesce::behaviors {
namespace {

using harness::Device;

// Leaders localize by gps; followers do not. Both carry the paper's laser
// fiducial (4 m, 180 degrees in front), odometry and a comm device.
sim::RobotTypeDef Type(const std::string& name, bool gps, double comm_range = 30) {
  sim::RobotTypeDef t;
  t.name = name;
  t.shape.kind = sim::ShapeKind::kBox;
  t.shape.half_extents = {0.225, 0.19};
  t.devices = {Device("fiducial", {{"fov", 180}, {"range", 4}, {"rate", 10}}),
               Device("odometry", {{"rate", 10}})};
  if (comm_range > 0) t.devices.push_back(Device("comm", {{"range", comm_range}}));
  if (gps) t.devices.push_back(Device("gps", {{"rate", 10}}));
  return t;
}

// A plain body in the way: a robot type with no devices at all.
sim::RobotTypeDef Crate() {
  sim::RobotTypeDef t;
  t.name = "crate";
  t.shape.kind = sim::ShapeKind::kBox;
  t.shape.half_extents = {0.225, 0.19};
  return t;
}

using testing::Live;

// The allocation view of `def`'s robots (devices in type order, as the
// loader makes them) and one navigate task per (follower, goal).
Live MakeLive(sim::WorldDef def, const std::vector<std::pair<std::string, sim::Vec2>>& tasks) {
  Live l;
  l.def = std::move(def);
  for (const char* kind : {"gps", "fiducial", "comm", "odometry"}) {
    allocation::ResourceKind k;
    k.name = kind;
    k.rarity = static_cast<int>(l.problem.space.kinds.size()) + 1;
    l.problem.space.kinds.push_back(k);
  }
  allocation::FinishResourceSpace(l.problem.space);
  l.problem.robots = testing::AllocationRobots(l.def, l.problem.space, true);
  for (const auto& [robot, goal] : tasks) {
    allocation::Task task;
    task.id = "nav_" + robot;
    task.type = "navigate";
    task.value = 40;
    task.params = allocation::Tree::Map();
    task.params.Set("robot", allocation::Tree::String(robot));
    l.problem.tasks.push_back(task);
    TaskSpec spec;
    spec.id = task.id;
    spec.type = "navigate";
    spec.goal = goal;
    spec.time_limit = 30;
    l.specs.push_back(spec);
  }
  return l;
}

sim::WorldDef Arena(double w, double h) {
  sim::WorldDef def;
  def.arena.width = w;
  def.arena.height = h;
  def.robot_types["leader"] = Type("leader", true);
  def.robot_types["follower"] = Type("follower", false);
  def.robot_types["crate"] = Crate();
  return def;
}

struct Outcome {
  std::vector<TaskEvent> events;
  std::vector<TaskRecord> records;
  std::vector<sim::Pose2> poses;
};

Outcome RunLive(const Live& l, double seconds, const allocation::Tree& params = {},
                double reannounce = 5) {
  testing::LiveOptions options;
  options.method = "iq-asymtre";
  options.params = params;
  options.reannounce_every = reannounce;
  testing::LiveLoop loop(l, 1, options);
  Outcome out;
  out.events = loop.Run(seconds);
  out.records = loop.Manager().Records();
  for (int r = 0; r < loop.Robots(); ++r) out.poses.push_back(loop.RobotPose(r));
  return out;
}

const TaskEvent* Find(const Outcome& o, const std::string& type, const std::string& task) {
  for (const TaskEvent& e : o.events) {
    if (e.type == type && e.task == task) return &e;
  }
  return nullptr;
}

allocation::Tree NoIms() {
  allocation::Tree p = allocation::Tree::Map();
  p.Set("ims", allocation::Tree::Bool(false));
  return p;
}

// F looks along +x at L 3 m ahead; a crate (a body without devices) stands
// between them unless `blocked` is false (then it stands aside).
Live OccludedLine(bool blocked) {
  sim::WorldDef def = Arena(10, 4);
  def.robots = {testing::Robot("F", "follower", {1, 2, 0}), testing::Robot("L", "leader", {4, 2, 0}),
                testing::Robot("C", "crate", {2.5, blocked ? 2.0 : 3.4, 0})};
  return MakeLive(def, {{"F", {8, 2}}});
}

// ------------------------------------------------------------ visibility

TEST(LiveVisibility, SeesThroughTheSensorModelWithOcclusionByRobotsAndObstacles) {
  Live open = OccludedLine(false);
  Live blocked = OccludedLine(true);
  for (Live* l : {&open, &blocked}) {
    const std::vector<sim::BodyState> bodies = sim::BodiesFromDef(l->def);
    const std::vector<int> robot_body = testing::RobotBodies(bodies);
    const LiveVisibility v(l->def, l->problem.robots, bodies, robot_body, nullptr);
    const std::optional<allocation::Sighting> s = v.Sees(0, 0, 1);  // F's fiducial, L
    if (l == &open) {
      ASSERT_TRUE(s.has_value());
      EXPECT_NEAR(s->range, 3.0, 1e-12);
      EXPECT_NEAR(s->bearing, 0.0, 1e-12);
      EXPECT_NEAR(s->quality, 1 - (3.0 / 4) * (3.0 / 4), 1e-12);  // sim::FiducialQuality
    } else {
      EXPECT_FALSE(s.has_value()) << "the crate hides L";
    }
    EXPECT_FALSE(v.Sees(0, 1, 1).has_value()) << "odometry sees nothing";
    EXPECT_FALSE(v.Sees(1, 0, 0).has_value()) << "L looks away from F";
  }
  // An obstacle hides as well as a robot does, and a wall as well.
  Live wall = OccludedLine(false);
  wall.def.obstacles.push_back(testing::Block("pillar", {2.5, 2.0}, {0.1, 0.3}));
  const std::vector<sim::BodyState> bodies = sim::BodiesFromDef(wall.def);
  const std::vector<int> robot_body = testing::RobotBodies(bodies);
  EXPECT_FALSE(LiveVisibility(wall.def, wall.problem.robots, bodies, robot_body, nullptr).Sees(0, 0, 1));
}

TEST(LiveVisibility, ADeadFiducialSeesNothing) {
  Live l = OccludedLine(false);
  const std::vector<sim::BodyState> bodies = sim::BodiesFromDef(l.def);
  const std::vector<int> robot_body = testing::RobotBodies(bodies);
  sim::SensorSystem sensors(l.def, 1);
  EXPECT_TRUE(LiveVisibility(l.def, l.problem.robots, bodies, robot_body, &sensors).Sees(0, 0, 1));
  sensors.SetDeviceEnabled(0, "fiducial", false);
  EXPECT_FALSE(LiveVisibility(l.def, l.problem.robots, bodies, robot_body, &sensors).Sees(0, 0, 1));
}

TEST(LiveRound, AnOccludedFollowerGetsNoLeader) {
  // From poses alone (no occlusion) IQ-ASyMTRe would pair F with L.
  Live blocked = OccludedLine(true);
  const allocation::Result from_poses = allocation::RunMethod("iq-asymtre", blocked.problem, NoIms());
  ASSERT_EQ(from_poses.assignments.size(), 1u);
  EXPECT_EQ(from_poses.assignments[0].robots, (std::vector<int>{0, 1}));
  // The live round asks the fiducial model: the crate hides L, so F has no
  // executable coalition and nobody moves.
  const Outcome o = RunLive(blocked, 1.0, NoIms());
  EXPECT_EQ(Find(o, "task_allocated", "nav_F"), nullptr);
  const TaskEvent* u = Find(o, "task_unassigned", "nav_F");
  ASSERT_NE(u, nullptr);
  EXPECT_EQ(u->texts.at("reason"), "no executable coalition");
  EXPECT_EQ(o.records[0].state, TaskState::kAnnounced);
  EXPECT_NEAR(o.poses[0].x, 1.0, 1e-6);
  // With the crate aside the same round pairs them, leader first.
  const Outcome seen = RunLive(OccludedLine(false), 1.0, NoIms());
  const TaskEvent* a = Find(seen, "task_allocated", "nav_F");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->robots, (std::vector<std::string>{"F", "L"}));
}

// ------------------------------------------------------------ channels

TEST(CommChannel, AMessageReachesOnlyMembersWithinBothCommRanges) {
  sim::WorldDef def = Arena(20, 4);
  def.robot_types["short"] = Type("short", false, 3);
  def.robot_types["deaf"] = Type("deaf", false, 0);
  def.robots = {testing::Robot("a", "follower", {1, 2, 0}),   // comm 30
                testing::Robot("b", "short", {3.5, 2, 0}),    // comm 3: a at 2.5 m
                testing::Robot("c", "follower", {6, 2, 0}),   // 5 m from a, 2.5 m from b
                testing::Robot("d", "deaf", {2, 2, 0}),       // no comm device
                testing::Robot("e", "follower", {18, 2, 0})}; // 17 m from a
  auto model = std::make_shared<CommModel>(def);
  const std::vector<sim::BodyState> bodies = sim::BodiesFromDef(def);
  const std::vector<int> robot_body = testing::RobotBodies(bodies);
  model->Update(bodies, robot_body, nullptr);
  CoalitionChannel channel({0, 1, 2, 3, 4}, model);
  channel.Post({0, 0.0, "pose", {1, 2, 3}});
  channel.Post({1, 0.1, "pose", {4}});
  channel.Post({3, 0.2, "pose", {5}});
  // a's message: b (2.5 <= min(30, 3)), c (5 <= 30), e (17 <= 30); not d.
  ASSERT_NE(channel.Latest(1, "pose", 0), nullptr);
  EXPECT_EQ(channel.Latest(1, "pose", 0)->values, (std::vector<double>{1, 2, 3}));
  EXPECT_NE(channel.Latest(2, "pose", 0), nullptr);
  EXPECT_NE(channel.Latest(4, "pose", 0), nullptr);
  EXPECT_EQ(channel.Latest(3, "pose", 0), nullptr);
  // b's 3 m comm reaches a (2.5 m) and c (2.5 m), not e.
  EXPECT_NE(channel.Latest(0, "pose", 1), nullptr);
  EXPECT_NE(channel.Latest(2, "pose", 1), nullptr);
  EXPECT_EQ(channel.Latest(4, "pose", 1), nullptr);
  // d is heard by nobody but keeps its own.
  EXPECT_EQ(channel.Latest(0, "pose", 3), nullptr);
  ASSERT_NE(channel.Latest(3, "pose", 3), nullptr);
  // The newest from anyone, and only new messages since a cursor.
  EXPECT_EQ(channel.Latest(2, "pose")->from, 1);
  std::size_t cursor = 0;
  EXPECT_EQ(channel.ReceivedSince(2, &cursor).size(), 2u);
  EXPECT_TRUE(channel.ReceivedSince(2, &cursor).empty());
  channel.Post({2, 0.3, "track", {0}});
  const std::vector<Message> fresh = channel.ReceivedSince(2, &cursor);
  ASSERT_EQ(fresh.size(), 1u);
  EXPECT_EQ(fresh[0].topic, "track");
  // Range is judged where the robots are when a message is posted.
  std::vector<sim::BodyState> moved = bodies;
  moved[robot_body[4]].pose.x = 40;
  model->Update(moved, robot_body, nullptr);
  channel.Post({0, 0.4, "pose", {6}});
  EXPECT_EQ(channel.Latest(4, "pose", 0)->values, (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(channel.Latest(2, "pose", 0)->values, (std::vector<double>{6}));
  // A dead comm device is no comm device.
  sim::SensorSystem sensors(def, 1);
  sensors.SetDeviceEnabled(2, "comm", false);
  model->Update(bodies, robot_body, &sensors);
  EXPECT_FALSE(model->Reaches(0, 2));
  EXPECT_TRUE(model->Reaches(0, 1));
  // Without a model every member hears everything.
  CoalitionChannel everyone({0, 3}, nullptr);
  everyone.Post({3, 0, "pose", {7}});
  EXPECT_NE(everyone.Latest(0, "pose", 3), nullptr);
}

TEST(CommChannel, AFollowerOutOfCommRangeCannotLocalizeThroughItsLeader) {
  // F sees L 2 m ahead, but their comm devices reach 1 m: no pose arrives,
  // the follower never localizes and the task fails on its lost timeout.
  sim::WorldDef def = Arena(10, 4);
  def.robot_types["leader"] = Type("leader", true, 1.0);
  def.robot_types["follower"] = Type("follower", false, 1.0);
  def.robots = {testing::Robot("F", "follower", {1, 2, 0}), testing::Robot("L", "leader", {3, 2, 0})};
  Live l = MakeLive(def, {{"F", {8, 2}}});
  l.specs[0].numbers["lost_timeout"] = 2;
  // The allocation does not ask for comm here, so the coalition forms.
  allocation::Tree params = allocation::Tree::Map();
  params.Set("require_comm", allocation::Tree::Bool(false));
  const Outcome o = RunLive(l, 4.0, params);
  ASSERT_NE(Find(o, "task_started", "nav_F"), nullptr);
  EXPECT_EQ(o.records[0].state, TaskState::kFailed);
  EXPECT_NE(o.records[0].reason.find("lost localizer"), std::string::npos) << o.records[0].reason;
}

// ------------------------------------------------------------ plans

TEST(LivePlan, FindEntityRunsAsATaskAndTheInitiatingTaskWaitsOnIt) {
  // Fig. 8's bottom pair: F faces away from L (2 m behind it), L faces away.
  sim::WorldDef def = Arena(10, 4);
  def.robots = {testing::Robot("F", "follower", {1.5, 2, M_PI}), testing::Robot("L", "leader", {3.5, 2, 0})};
  Live l = MakeLive(def, {{"F", {8, 2}}});
  const Outcome o = RunLive(l, 18.0, {}, 0.5);
  const std::string step = "find-entity:F->L";
  ASSERT_EQ(o.records.size(), 2u);
  EXPECT_EQ(o.records[1].id, step);
  EXPECT_EQ(o.records[1].type, "find_entity");
  EXPECT_EQ(o.records[1].enables, "nav_F");
  EXPECT_EQ(o.records[1].state, TaskState::kSucceeded) << o.records[1].reason;
  EXPECT_EQ(o.records[1].measured.at("target_in_view"), 1);
  EXPECT_EQ(o.records[1].coalition, (std::vector<std::string>{"F"}));
  // The lifecycle, in order: nav_F unassigned and waiting, the information
  // task announced, allocated, started and succeeded, nav_F announced again
  // and allocated to {F, L}.
  std::vector<std::string> seq;
  for (const TaskEvent& e : o.events) seq.push_back(e.type + " " + e.task);
  const std::vector<std::string> expected = {
      "task_announced nav_F",      "task_unassigned nav_F",     "task_waiting nav_F",
      "task_announced " + step,    "task_allocated " + step,    "task_started " + step,
      "task_succeeded " + step,    "task_reannounced nav_F",    "task_allocated nav_F",
      "task_started nav_F",        "task_succeeded nav_F"};
  EXPECT_EQ(seq, expected);
  // While it waited, nav_F was not offered again (a 0.5 s timer would
  // otherwise have re-announced it several times).
  EXPECT_EQ(o.records[0].rounds, 2);
  const TaskEvent* found = Find(o, "task_succeeded", step);
  const TaskEvent* allocated = Find(o, "task_allocated", "nav_F");
  ASSERT_NE(found, nullptr);
  ASSERT_NE(allocated, nullptr);
  EXPECT_GT(found->time, 1.0);  // F had to turn to find L
  EXPECT_LE(allocated->time - found->time, 0.05);
  EXPECT_EQ(allocated->robots, (std::vector<std::string>{"F", "L"}));
  EXPECT_EQ(o.records[0].state, TaskState::kSucceeded) << o.records[0].reason;
  // In the world: L at the goal, F in line 1.2 m behind it.
  EXPECT_NEAR(std::hypot(o.poses[1].x - 8, o.poses[1].y - 2), 0, 0.4);
  EXPECT_NEAR(std::hypot(o.poses[0].x - 6.8, o.poses[0].y - 2), 0, 0.5);
}

TEST(LivePlan, AFailedPreconditionReleasesItsTaskAndThePlanIsMadeAgain) {
  // The search inherits the navigate task's deadline: 0.8 s is too short to
  // turn and face L, so the first find-entity fails in the world, nav_F is
  // announced again at once and the next round plans a second search, which
  // starts where the first one stopped turning.
  sim::WorldDef def = Arena(10, 4);
  def.robots = {testing::Robot("F", "follower", {1.5, 2, M_PI}), testing::Robot("L", "leader", {3.5, 2, 0})};
  Live l = MakeLive(def, {{"F", {8, 2}}});
  l.specs[0].time_limit = 0.8;
  const Outcome o = RunLive(l, 1.5, {}, 5);
  ASSERT_GE(o.records.size(), 3u);
  EXPECT_EQ(o.records[1].id, "find-entity:F->L");
  EXPECT_EQ(o.records[1].state, TaskState::kFailed);
  EXPECT_EQ(o.records[2].id, "find-entity:F->L#2");
  const TaskEvent* again = Find(o, "task_reannounced", "nav_F");
  ASSERT_NE(again, nullptr);
  EXPECT_EQ(again->texts.at("reason"), "precondition find-entity:F->L failed");
  EXPECT_NEAR(again->time, 0.8, 0.02);
  const TaskEvent* second = Find(o, "task_started", "find-entity:F->L#2");
  ASSERT_NE(second, nullptr);
  EXPECT_NEAR(second->time, 0.8, 0.04);
  EXPECT_EQ(o.records[0].state, TaskState::kWaiting);
}

TEST(LivePlan, ATaskNobodyBidsForStillHasItsTimer) {
  // Without the IMS phase there is no plan: the occluded task is announced
  // again on its timer.
  const Outcome o = RunLive(OccludedLine(true), 2.2, NoIms(), 1.0);
  int reannounced = 0;
  for (const TaskEvent& e : o.events) reannounced += e.type == "task_reannounced";
  EXPECT_EQ(reannounced, 2);
  EXPECT_EQ(o.records.size(), 1u);
}

}  // namespace
}  // namespace coalesce::behaviors
