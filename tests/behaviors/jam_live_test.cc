// Jams in the live loop, in physics: a healthy robot blocked behind a dead
// one in a corridor is reported as jammed against the dead robot and is not
// found faulty itself (issue 13: it was flagged as a fault).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "behaviors/task_manager.h"
#include "tests/behaviors/nav_harness.h"

namespace coalesce::behaviors {
namespace {

using testing::Block;
using testing::Live;

// A 10 m x 3 m arena whose middle is a corridor 1.0 m wide (y 1.0 .. 2.0,
// x 3 .. 7); robots a and b (gps) at the west end; one navigate task to the
// east end needing gps. a takes it, its drive dies in the corridor, b takes
// over and finds a in the way: no room to pass.
Live Corridor() {
  Live l;
  l.def.arena.width = 10;
  l.def.arena.height = 3;
  l.def.obstacles = {Block("south", {5.0, 0.5}, {2.0, 0.5}), Block("north", {5.0, 2.5}, {2.0, 0.5})};
  l.def.robot_types["gps_bot"] = testing::RoundRobot("gps_bot", true);
  l.def.robots = {testing::Robot("a", "gps_bot", {1.5, 1.5, 0}), testing::Robot("b", "gps_bot", {0.6, 2.4, 0})};
  testing::AddGpsNavigateTask(&l, {9.0, 1.5}, 30, true);
  return l;
}

// The healthy robot's local planner stops it ~0.4 m short of the dead one
// (its clearance plus the free path a sector needs), beyond the default
// jams.proximity (0.3 m): the jam monitor counts that standoff as close
// against a dead robot, so the jam is detected and the healthy robot's
// standstill is not taken for a stalled drive.
TEST(JamLiveTest, ARobotBlockedBehindADeadOneIsJammedNotFaulty) {
  Live l = Corridor();
  testing::LiveOptions options;
  options.fault_monitor = true;
  // a's drive dies once it is 1.5 m into the corridor: the instant is found
  // on a run without the fault (the same until then, the runs are
  // deterministic) and the second run injects its own fault then.
  double in_corridor = -1;
  {
    testing::LiveLoop probe(l, 3, options);
    probe.EachStep([&](const live::Run& run) {
      for (int r = 0; r < 2 && in_corridor < 0; ++r) {
        if (run.Tasks()->DrivingTask(r) >= 0 && probe.RobotPose(r).x > 4.5) in_corridor = run.Time();
      }
    });
    probe.Run(32);
  }
  ASSERT_GE(in_corridor, 0);
  testing::LiveLoop loop(l, 3, options);
  loop.Fault(testing::StopServing("go", in_corridor));
  loop.Run(32);
  ASSERT_EQ(loop.Injected().size(), 1u);
  const TaskManager& manager = loop.Manager();
  const int victim = loop.Injected()[0];
  const int healthy = 1 - victim;
  EXPECT_TRUE(manager.Failed(victim));
  EXPECT_FALSE(manager.Failed(healthy));
  EXPECT_EQ(manager.Counts().faults_detected, 1);
  // The healthy robot drove up to the dead one and was reported jammed
  // against it.
  bool jam = false;
  for (const JamRecord& j : manager.Jams()) {
    jam = jam || (j.cause == "dead_robot" && j.robots == std::vector<int>{0, 1});
  }
  EXPECT_TRUE(jam);
  EXPECT_LT(std::hypot(loop.RobotPose(healthy).x - loop.RobotPose(victim).x,
                       loop.RobotPose(healthy).y - loop.RobotPose(victim).y),
            2.5);
}

}  // namespace
}  // namespace coalesce::behaviors
