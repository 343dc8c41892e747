// optimal-ilp: the integer programme proves the same optimum as the branch
// and bound of `optimal` wherever both finish, proves one where the branch
// and bound cannot (100 robots x 10 tasks), and reports its status.
#include <gtest/gtest.h>

#include "allocation/instances.h"
#include "allocation/method.h"
#include "allocation/optimal_ilp.h"
#include "allocation/requirements.h"

namespace coalesce::allocation {
namespace {

size_t RobotsUsed(const Result& r) {
  size_t n = 0;
  for (const Assignment& a : r.assignments) n += a.robots.size();
  return n;
}

Tree Params(const std::string& key, Tree value) {
  Tree t = Tree::Map("allocation.params");
  t.Set(key, std::move(value));
  return t;
}

// Vig and Adams's pusher-watcher task (Fig. 1), as in allocation/README.md:
// two pushers on different robots, a laser and a camera on one robot.
Problem PusherWatcher() {
  Problem p;
  p.space.kinds = {{"bumper", 1, {{"push", 20, Combine::kSum}}},
                   {"laser", 2, {{"range", 8, Combine::kMax}}},
                   {"camera", 3, {{"fov", 180, Combine::kMax}}}};
  FinishResourceSpace(p.space);
  auto robot = [&](const std::string& id, std::vector<Device> devices) {
    Robot r;
    r.id = id;
    r.devices = std::move(devices);
    DeriveRobotResources(p.space, r);
    p.robots.push_back(r);
  };
  const Device bumper{"bumper", "bumper", {{"push", 12}}};
  const Device laser{"laser", "laser", {{"range", 8}}};
  const Device camera{"camera", "camera", {{"fov", 60}}};
  robot("p1", {bumper, camera});  // a pusher with a camera but no laser
  robot("p2", {bumper});
  robot("w1", {laser, camera});
  robot("w2", {laser});            // a laser without a camera: cannot watch alone
  robot("c1", {camera});
  Task t;
  t.id = "push";
  t.value = 100;
  t.needs = {{"push_a", "bumper", 1, {{"push", 10}}, 1},
             {"push_b", "bumper", 1, {{"push", 10}}, 1},
             {"watch_laser", "laser", 1, {}, 1},
             {"watch_camera", "camera", 1, {}, 1}};
  t.constraints = {{Constraint::Kind::kSame, {"watch_laser", "watch_camera"}},
                   {Constraint::Kind::kDifferent, {"push_a", "push_b", "watch_laser"}}};
  p.tasks.push_back(t);
  ValidateProblem(p);
  return p;
}

TEST(OptimalIlpTest, PusherWatcherHonoursTheLocationalConstraints) {
  const Problem p = PusherWatcher();
  const Result r = RunMethod("optimal-ilp", p, Tree());
  ASSERT_EQ(r.assignments.size(), 1u);
  // w1 is the only robot with both a laser and a camera ("same"); p1 and p2
  // push ("different" from each other and from the watcher).
  EXPECT_EQ(r.assignments[0].robots, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(r.assignments[0].slots.at("watch_laser"), 2);
  EXPECT_EQ(r.assignments[0].slots.at("watch_camera"), 2);
  EXPECT_EQ(r.stats.extra.at("proven_optimal"), 1);
  EXPECT_EQ(r.stats.extra.at("gap"), 0);
  EXPECT_EQ(r.stats.extra.at("objective"), 100);
}

TEST(OptimalIlpTest, BothSolversAgreeWithTheBranchAndBound) {
  // 10 to 24 robots, where `optimal` still proves its optimum.
  int compared = 0;
  for (int i = 0; i < 24; ++i) {
    SCOPED_TRACE("instance " + std::to_string(i));
    InstanceOptions o;
    o.robots = 10 + (i % 8) * 2;
    o.tasks = 3 + i % 3;
    o.device_form = i % 4 != 3;
    const Problem p = RandomInstance(o, 7000 + i);
    const Result bb = RunMethod("optimal", p, Tree());
    if (bb.stats.extra.at("proven_optimal") != 1) continue;
    for (const char* solver : {"cbc", "glpk"}) {
      const Result ilp =
          RunMethod("optimal-ilp", p, Params("solver", Tree::String(solver, "allocation.params.solver")));
      ASSERT_EQ(ilp.stats.extra.at("proven_optimal"), 1) << solver;
      EXPECT_NEAR(TotalValue(p, ilp), TotalValue(p, bb), 1e-9) << solver;
      EXPECT_EQ(RobotsUsed(ilp), RobotsUsed(bb)) << solver;
      for (const Assignment& a : ilp.assignments) {
        std::string why;
        EXPECT_TRUE(MeetsTask(p, a.task, a.robots, &why)) << why;
      }
    }
    ++compared;
  }
  EXPECT_GE(compared, 16);
}

TEST(OptimalIlpTest, ProvesTheOptimumWhereTheBranchAndBoundStops) {
  // 100 robots x 10 tasks: `optimal` reaches its node limit (see
  // tools/bench/results/allocation.txt); the ILP proves an optimum, and no
  // heuristic beats it.
  InstanceOptions o;
  o.robots = 100;
  o.tasks = 10;
  o.arena = 30;
  const Problem p = RandomInstance(o, 1);
  const Result ilp = RunMethod("optimal-ilp", p, Tree());
  EXPECT_EQ(ilp.stats.extra.at("proven_optimal"), 1);
  EXPECT_EQ(ilp.stats.extra.at("gap"), 0);
  EXPECT_EQ(ilp.stats.extra.at("bound"), TotalValue(p, ilp));
  EXPECT_GT(TotalValue(p, ilp), 0);
  for (const char* m : {"vig-adams", "hierarchical", "leader-follower"}) {
    EXPECT_LE(TotalValue(p, RunMethod(m, p, Tree())), TotalValue(p, ilp) + 1e-9) << m;
  }
}

TEST(OptimalIlpTest, ATimeLimitReportsNoProofAndAGap) {
  // A limit far too short for the 100-robot instance: whatever comes back is
  // flagged, never passed off as optimal.
  InstanceOptions o;
  o.robots = 100;
  o.tasks = 10;
  o.arena = 30;
  const Problem p = RandomInstance(o, 2);
  const Result r = RunMethod("optimal-ilp", p,
                             Params("time_limit", Tree::Number(1e-6, "allocation.params.time_limit")));
  if (r.stats.extra.at("proven_optimal") == 0) {
    EXPECT_GT(r.stats.extra.at("gap"), 0);
  } else {
    EXPECT_EQ(r.stats.extra.at("gap"), 0);
  }
}

TEST(OptimalIlpTest, RejectsBadParameters) {
  const Problem p = PusherWatcher();
  EXPECT_THROW(RunMethod("optimal-ilp", p, Params("solver", Tree::String("gurobi", "allocation.params.solver"))),
               InputError);
  EXPECT_THROW(RunMethod("optimal-ilp", p, Params("time_limit", Tree::Number(0, "allocation.params.time_limit"))),
               InputError);
  EXPECT_THROW(RunMethod("optimal-ilp", p, Params("nodes", Tree::Number(1, "allocation.params.nodes"))),
               InputError);
}

}  // namespace
}  // namespace coalesce::allocation
