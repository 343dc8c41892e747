// The jam monitor on scripted positions: a standstill at close range between
// two coalitions is a jam from the start of the standstill, the yield rule
// picks by task priority then robot id, the yielders back off until the
// other coalition is through, and a robot pressed against a dead one is
// blocked (no stall of its own) and backs away from it.
#include "behaviors/jam_monitor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace coalesce::behaviors {
namespace {

constexpr double kStep = 0.1;  // s between observations

JamRobot At(const std::string& id, double x, double y, int task, double priority = 0) {
  JamRobot r;
  r.id = id;
  r.pose = {x, y, 0};
  r.radius = 0.2;
  r.task = task;
  r.priority = priority;
  r.trying = true;
  r.can_yield = true;
  return r;
}

// Observes `robots` unchanged from `from` for `seconds`; returns the jams
// detected and sets `*at` to the first detection time.
std::vector<JamRecord> Hold(JamMonitor& m, const std::vector<JamRobot>& robots, double from,
                            double seconds, double* at = nullptr) {
  std::vector<JamRecord> all;
  for (double t = from; t < from + seconds - 1e-9; t += kStep) {
    for (const JamRecord& j : m.Observe(t, robots)) {
      if (all.empty() && at != nullptr) *at = t;
      all.push_back(j);
    }
  }
  return all;
}

TEST(JamMonitorTest, HeadOnStandstillIsOneJamFromTheStartOfTheStandstill) {
  JamMonitor m(JamOptions{});
  // Bodies 0.1 m apart (centres 0.5 m), neither moving, both told to move.
  const std::vector<JamRobot> robots = {At("w1", 5.0, 3.0, 0), At("e1", 5.5, 3.0, 1)};
  double at = -1;
  const std::vector<JamRecord> jams = Hold(m, robots, 0.0, 6.0, &at);
  ASSERT_EQ(jams.size(), 1u);
  EXPECT_NEAR(at, 3.0, kStep + 1e-9);  // the window
  EXPECT_NEAR(jams[0].start, at - 3.0, 1e-9);
  EXPECT_EQ(jams[0].robots, (std::vector<int>{0, 1}));
  EXPECT_EQ(jams[0].cause, "robots");
  EXPECT_NEAR(jams[0].place.x, 5.25, 1e-9);
  EXPECT_NEAR(jams[0].place.y, 3.0, 1e-9);
}

// Robots are paired over a neighbour grid (10,000 robots are 50 million
// pairs a step): pairs at every angle and place, many across the grid's cell
// edges, are each found, as by trying every pair.
TEST(JamMonitorTest, EveryCloseDeadlockInACrowdIsFound) {
  JamMonitor m(JamOptions{});
  std::vector<JamRobot> robots;
  std::vector<std::vector<int>> expected;
  for (int p = 0; p < 60; ++p) {
    const double x = 1.713 * (p % 10) + 0.05 * p, y = 2.31 * (p / 10);
    const double angle = 0.37 * p;  // centres 0.5 m apart: bodies 0.1 m
    const int a = static_cast<int>(robots.size());
    robots.push_back(At("a" + std::to_string(p), x, y, 2 * p));
    robots.push_back(At("b" + std::to_string(p), x + 0.5 * std::cos(angle), y + 0.5 * std::sin(angle), 2 * p + 1));
    expected.push_back({a, a + 1});
  }
  std::vector<std::vector<int>> found;
  for (const JamRecord& j : Hold(m, robots, 0.0, 3.5)) found.push_back(j.robots);
  EXPECT_EQ(found, expected);
}

TEST(JamMonitorTest, YieldRuleGoesByYieldingThenTaskPriorityThenRobotId) {
  {
    // Equal priority: "e1" < "w1", so e1's coalition goes on and w1 yields.
    JamMonitor m(JamOptions{});
    const std::vector<JamRecord> jams = Hold(m, {At("w1", 5.0, 3.0, 0), At("e1", 5.5, 3.0, 1)}, 0, 4);
    ASSERT_EQ(jams.size(), 1u);
    EXPECT_EQ(jams[0].goes_on, 1);
    EXPECT_EQ(jams[0].yielding, (std::vector<int>{0}));
    EXPECT_TRUE(m.Yielding(0));
    EXPECT_FALSE(m.Yielding(1));
  }
  {
    // w1's task has the higher priority: e1 yields despite its id.
    JamMonitor m(JamOptions{});
    const std::vector<JamRecord> jams =
        Hold(m, {At("w1", 5.0, 3.0, 0, 2.0), At("e1", 5.5, 3.0, 1, 1.0)}, 0, 4);
    ASSERT_EQ(jams.size(), 1u);
    EXPECT_EQ(jams[0].goes_on, 0);
    EXPECT_TRUE(m.Yielding(1));
    EXPECT_FALSE(m.Yielding(0));
  }
  {
    // e1's coalition pushes a box (it cannot yield): it goes on whatever the
    // priorities, and w1's navigate coalition yields. By priority and id
    // alone w1 went on, e1 could not yield, and the jam stood unresolved (a
    // convoy follower against a crate's pushers, the 30-robot warehouse).
    JamMonitor m(JamOptions{});
    std::vector<JamRobot> robots = {At("w1", 5.0, 3.0, 0, 2.0), At("e1", 5.5, 3.0, 1, 1.0)};
    robots[1].can_yield = false;
    const std::vector<JamRecord> jams = Hold(m, robots, 0, 4);
    ASSERT_EQ(jams.size(), 1u);
    EXPECT_EQ(jams[0].goes_on, 1);
    EXPECT_EQ(jams[0].yielding, (std::vector<int>{0}));
    EXPECT_TRUE(m.Yielding(0));
    EXPECT_FALSE(m.Yielding(1));
    // w1's task ends (its convoy failed) while e1 still pushes: the yield
    // is over ("dissolved"), so an idle w1 still in the way can be a jam of
    // its own; open, it kept w1 out of every later jam.
    robots[0].task = -1;
    m.Observe(4.0, robots);
    EXPECT_EQ(m.Jams()[0].resolution, "dissolved");
    EXPECT_NEAR(m.Jams()[0].end, 4.0, 1e-9);
  }
}

TEST(JamMonitorTest, YieldLastsUntilTheOtherCoalitionIsThrough) {
  JamOptions o;
  JamMonitor m(o);
  std::vector<JamRobot> robots = {At("w1", 5.0, 3.0, 0, 2.0), At("e1", 5.5, 3.0, 1)};
  Hold(m, robots, 0, 4);
  ASSERT_TRUE(m.Yielding(1));
  // w1 drives on east past the place: the yield holds while it is nearer
  // than `clear` to the jam place (5.25, 3) and ends once it is beyond.
  double t = 4;
  for (; robots[0].pose.x < 5.25 + o.clear - 0.2; t += kStep) {
    robots[0].pose.x += 0.05;
    m.Observe(t, robots);
    ASSERT_TRUE(m.Yielding(1)) << "at x = " << robots[0].pose.x;
  }
  robots[0].pose.x += 0.5;
  m.Observe(t, robots);
  EXPECT_FALSE(m.Yielding(1));
  ASSERT_EQ(m.Jams().size(), 1u);
  EXPECT_EQ(m.Jams()[0].resolution, "yield");
  EXPECT_NEAR(m.Jams()[0].end, t, 1e-9);
}

TEST(JamMonitorTest, TheYieldingMemberBacksOffAwayFromTheJamPlace) {
  JamMonitor m(JamOptions{});
  std::vector<JamRobot> robots = {At("w1", 5.0, 3.0, 0), At("e1", 5.5, 3.0, 1)};
  robots[0].pose.theta = 0;  // w1 faces the jam place (east), must go west
  Hold(m, robots, 0, 4);
  ASSERT_TRUE(m.Yielding(0));
  sim::RobotReadings none;  // no range readings: nothing to avoid
  const WheelCommand c = m.YieldCommand(0, none, MotionLimits{});
  // The retreat point lies behind it: it turns (wheels opposite) or reverses,
  // never drives on toward the other robot.
  EXPECT_LT(c.left + c.right, 1e-9);
}

TEST(JamMonitorTest, NoJamWithinOneCoalitionOrWhenNobodyIsToldToMove) {
  {
    JamMonitor m(JamOptions{});
    EXPECT_TRUE(Hold(m, {At("a", 5.0, 3.0, 0), At("b", 5.5, 3.0, 0)}, 0, 6).empty());
  }
  {
    JamMonitor m(JamOptions{});
    std::vector<JamRobot> robots = {At("a", 5.0, 3.0, 0), At("b", 5.5, 3.0, 1)};
    for (JamRobot& r : robots) r.trying = false;  // both waiting on purpose
    EXPECT_TRUE(Hold(m, robots, 0, 6).empty());
  }
  {
    JamMonitor m(JamOptions{});  // 0.6 m apart: not close
    EXPECT_TRUE(Hold(m, {At("a", 5.0, 3.0, 0), At("b", 6.0, 3.0, 1)}, 0, 6).empty());
  }
}

TEST(JamMonitorTest, ARobotPressedAgainstADeadOneBacksAwayFromIt) {
  JamMonitor m(JamOptions{});
  std::vector<JamRobot> robots = {At("dead", 5.0, 3.0, -1), At("b", 5.45, 3.0, 1)};
  robots[0].failed = true;
  robots[0].trying = false;
  const std::vector<JamRecord> jams = Hold(m, robots, 0.0, 4.0);
  ASSERT_EQ(jams.size(), 1u);
  EXPECT_EQ(jams[0].cause, "dead_robot");
  EXPECT_EQ(jams[0].goes_on, -1);  // nobody goes on past a dead robot
  EXPECT_TRUE(m.BlockedByDead(1));
  EXPECT_FALSE(m.BlockedByDead(0));
  // b backs straight away from the dead robot (+x here) by dead_backoff.
  ASSERT_TRUE(m.Yielding(1));
  EXPECT_FALSE(m.Yielding(0));
  sim::RobotReadings none;
  const WheelCommand back = m.YieldCommand(1, none, MotionLimits{});
  EXPECT_GT(back.left + back.right, 0) << "b faces +x, away from the dead robot: forward";
  double t = 4;
  for (int k = 0; k < 40 && m.Jams()[0].end < 0; ++k, t += kStep) {
    robots[1].pose.x += 0.05;
    m.Observe(t, robots);
  }
  EXPECT_EQ(m.Jams()[0].resolution, "backed_off");
  EXPECT_NEAR(robots[1].pose.x, 5.45 + JamOptions{}.dead_backoff, 0.15 + 0.05);
  EXPECT_FALSE(m.BlockedByDead(1));
  EXPECT_FALSE(m.Yielding(1));
}

// An idle robot standing in a driven robot's way steps aside across that
// robot's heading, to the side with room, while the driven robot backs off
// and waits; the jam ends "stepped_aside" once it is there. In the 30-robot
// warehouse a convoy follower stood pressed against a spare follower from
// 20 s to the end of the run ("idle_robot", never resolved).
TEST(JamMonitorTest, AnIdleRobotInTheWayStepsAsideToTheSideWithRoom) {
  JamMonitor m(JamOptions{});
  std::vector<JamRobot> robots = {At("d", 5.0, 3.0, 0), At("idle", 5.45, 3.0, -1),
                                  At("spare", 5.45, 3.9, -1)};
  for (int r : {1, 2}) {
    robots[r].trying = false;
    robots[r].can_yield = false;
    robots[r].can_step_aside = true;
  }
  const std::vector<JamRecord> jams = Hold(m, robots, 0.0, 4.0);
  ASSERT_EQ(jams.size(), 1u);
  EXPECT_EQ(jams[0].cause, "idle_robot");
  EXPECT_EQ(jams[0].robots, (std::vector<int>{0, 1}));  // the spare is 0.5 m off: not in it
  EXPECT_EQ(jams[0].aside, (std::vector<int>{1}));
  ASSERT_TRUE(m.SteppingAside(1));
  EXPECT_FALSE(m.SteppingAside(2));
  EXPECT_TRUE(m.Yielding(0)) << "the blocked robot backs off while the idle one turns away";
  // Left of d's heading (+y) is the spare: the idle robot goes right, a full step.
  sim::RobotReadings none;
  const WheelCommand go = m.StepAsideCommand(1, none, MotionLimits{});
  EXPECT_GT(go.left - go.right, 0) << "it faces +x and its point lies to its right: turns right";
  double t = 4;
  for (int k = 0; k < 40 && m.Jams()[0].end < 0; ++k, t += kStep) {
    robots[1].pose.y -= 0.05;
    m.Observe(t, robots);
  }
  EXPECT_EQ(m.Jams()[0].resolution, "stepped_aside");
  EXPECT_NEAR(robots[1].pose.y, 3.0 - JamOptions{}.aside, 0.15 + 0.05);
  EXPECT_FALSE(m.SteppingAside(1));
  EXPECT_FALSE(m.Yielding(0));
}

// Beside a wall the idle robot steps to the side away from it, whichever
// side it stands on: a point beyond the wall is never reached (a scout
// beside the south wall was told to go there and stood 20 s in the way).
TEST(JamMonitorTest, AnIdleRobotNeverStepsAsideBeyondTheArenaWalls) {
  JamMonitor m(JamOptions{});
  m.SetArena(10, 10);
  // d drives west (heading pi) into the idle robot, which stands 0.6 m
  // from the south wall, on d's left: its own side is south, where neither
  // a full nor a half step leaves 10 cm to the wall.
  std::vector<JamRobot> robots = {At("d", 5.45, 0.65, 0), At("idle", 5.0, 0.6, -1)};
  robots[0].pose.theta = M_PI;
  robots[1].trying = false;
  robots[1].can_step_aside = true;
  Hold(m, robots, 0.0, 4.0);
  ASSERT_TRUE(m.SteppingAside(1));
  double t = 4;
  for (int k = 0; k < 40 && m.Jams()[0].end < 0; ++k, t += kStep) {
    robots[1].pose.y += 0.05;
    m.Observe(t, robots);
  }
  EXPECT_EQ(m.Jams()[0].resolution, "stepped_aside");
  EXPECT_NEAR(robots[1].pose.y, 0.6 + JamOptions{}.aside, 0.15 + 0.05);
}

// A robot that moves by a controller or script of its own (a scenario's
// walker) is never moved by the monitor: the jam is reported, nothing more.
TEST(JamMonitorTest, ARobotWithItsOwnControllerIsNeverMovedAside) {
  JamMonitor m(JamOptions{});
  std::vector<JamRobot> robots = {At("d", 5.0, 3.0, 0), At("walker", 5.45, 3.0, -1)};
  robots[1].trying = false;
  const std::vector<JamRecord> jams = Hold(m, robots, 0.0, 4.0);
  ASSERT_EQ(jams.size(), 1u);
  EXPECT_EQ(jams[0].cause, "idle_robot");
  EXPECT_TRUE(jams[0].aside.empty());
  EXPECT_FALSE(m.SteppingAside(1));
  EXPECT_FALSE(m.Yielding(0));
}

}  // namespace
}  // namespace coalesce::behaviors
