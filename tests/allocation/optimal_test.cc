#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "allocation/explicit_form.h"
#include "allocation/instances.h"
#include "allocation/method.h"
#include "allocation/requirements.h"
#include "tests/allocation/test_util.h"

namespace coalesce::allocation {
namespace {

// Brute force over every map agent -> task or idle (partition: agent -> task).
double BruteExplicit(const ExplicitProblem& p) {
  const int n = p.n_agents, m = p.n_tasks;
  const int choices = p.partition ? m : m + 1;
  if (choices == 0) return n == 0 ? 0 : -std::numeric_limits<double>::infinity();
  double best = -std::numeric_limits<double>::infinity();
  std::vector<int> who(n, 0);
  while (true) {
    std::vector<std::uint32_t> c(m, 0);
    for (int i = 0; i < n; ++i) {
      if (who[i] < m) c[who[i]] |= 1u << i;
    }
    double v = 0;
    for (int t = 0; t < m; ++t) {
      if (c[t] != 0 || p.partition) v += p.values[c[t]][t];
    }
    best = std::max(best, v);
    int i = 0;
    while (i < n && ++who[i] == choices) who[i++] = 0;
    if (i == n) break;
  }
  return best;
}

TEST(SolveExplicitTest, EqualsBruteForceWithNegativeValuesBothConventions) {
  int checked = 0;
  for (int n = 0; n <= 7; ++n) {
    for (int m = 1; m <= 3; ++m) {
      for (int partition = 0; partition < 2; ++partition) {
        for (int seed = 0; seed < 3; ++seed) {
          const ExplicitProblem p =
              RandomExplicitInstance(n, m, partition == 1, 100 * n + 10 * m + seed, -1, 1);
          const ExplicitSolution s = SolveExplicit(p);
          const double brute = BruteExplicit(p);
          ASSERT_NEAR(s.value, brute, 1e-12) << "n " << n << " m " << m << " partition " << partition;
          // The coalitions are disjoint, cover everyone under partition, and
          // add up to the reported value.
          std::uint32_t used = 0;
          double v = 0;
          for (int t = 0; t < m; ++t) {
            EXPECT_EQ(used & s.coalition[t], 0u);
            used |= s.coalition[t];
            if (s.coalition[t] != 0 || p.partition) v += p.values[s.coalition[t]][t];
          }
          if (p.partition) {
            EXPECT_EQ(used, (1u << n) - 1);
          }
          EXPECT_NEAR(v, s.value, 1e-12);
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(checked, 8 * 3 * 2 * 3);
}

TEST(SolveExplicitTest, SuperadditiveValuesAreNotPruned) {
  for (int seed = 0; seed < 3; ++seed) {
    const ExplicitProblem p = RandomExplicitInstance(6, 3, false, seed, 0, 1, true);
    EXPECT_NEAR(SolveExplicit(p).value, BruteExplicit(p), 1e-12);
  }
}

TEST(SolveExplicitTest, PartitionCountsTheEmptyCoalition) {
  // Two agents, two tasks. Task 1 left empty costs -5; so both agents split.
  ExplicitProblem p;
  p.n_agents = 2;
  p.n_tasks = 2;
  p.values = {{0, -5}, {1, 1}, {1, 1}, {10, 3}};
  p.partition = true;
  ExplicitSolution s = SolveExplicit(p);
  EXPECT_EQ(s.value, 5);  // {0,1} on task 0 gives 10 - 5; a split gives 2; {0,1} on 1 gives 3.
  EXPECT_EQ(s.coalition[0], 3u);
  EXPECT_EQ(s.coalition[1], 0u);
  p.partition = false;
  s = SolveExplicit(p);
  EXPECT_EQ(s.value, 10);
}

TEST(SolveExplicitTest, RejectsMalformedInput) {
  ExplicitProblem p;
  p.n_agents = 2;
  p.n_tasks = 1;
  p.values = {{0}, {1}, {2}};
  EXPECT_THROW(SolveExplicit(p), std::invalid_argument);
  p.values = {{0}, {1}, {2}, {3, 4}};
  EXPECT_THROW(SolveExplicit(p), std::invalid_argument);
  p.n_agents = 26;
  EXPECT_THROW(SolveExplicit(p), std::invalid_argument);
}

// Brute force on the resource form: every robot to one task or none; each
// non-empty coalition must MeetsTask. Returns the best value and, among the
// best, the fewest robots, and among those the least total distance from
// the members to their tasks' places (optimal's tie rule).
struct BruteBest {
  double value = 0;
  int robots = 0;
  double distance = 0;
};

double PlaceDistance(const Problem& p, int robot, int task) {
  const Robot& r = p.robots[robot];
  const Task& t = p.tasks[task];
  if (!r.pose || !t.place) return 0;
  return std::hypot(r.pose->x - t.place->x, r.pose->y - t.place->y);
}

bool BruteBetter(const BruteBest& a, const BruteBest& b) {
  if (a.value > b.value + 1e-9) return true;
  if (a.value < b.value - 1e-9) return false;
  if (a.robots != b.robots) return a.robots < b.robots;
  return a.distance < b.distance - 1e-9;
}

BruteBest BruteResourceWithDistance(const Problem& p) {
  const int n = static_cast<int>(p.robots.size()), m = static_cast<int>(p.tasks.size());
  BruteBest best;
  std::vector<int> who(n, 0);  // value m: no task
  while (true) {
    BruteBest here;
    bool ok = true;
    for (int t = 0; t < m && ok; ++t) {
      std::vector<int> c;
      for (int i = 0; i < n; ++i) {
        if (who[i] == t) {
          c.push_back(i);
          here.distance += PlaceDistance(p, i, t);
        }
      }
      if (c.empty()) continue;
      ok = MeetsTask(p, t, c);
      here.value += p.tasks[t].value;
      here.robots += static_cast<int>(c.size());
    }
    if (ok && BruteBetter(here, best)) best = here;
    int i = 0;
    while (i < n && ++who[i] == m + 1) who[i++] = 0;
    if (i == n) break;
  }
  return best;
}

std::pair<double, int> BruteResource(const Problem& p) {
  const BruteBest b = BruteResourceWithDistance(p);
  return {b.value, b.robots};
}

double MembersDistance(const Problem& p, const Result& r) {
  double d = 0;
  for (const Assignment& a : r.assignments) {
    for (int robot : a.robots) d += PlaceDistance(p, robot, a.task);
  }
  return d;
}

TEST(OptimalMethodTest, EqualsBruteForceOnSmallInstances) {
  int nontrivial = 0;
  for (int seed = 0; seed < 40; ++seed) {
    InstanceOptions o;
    o.robots = 6 + seed % 3;
    o.tasks = 3;
    o.device_form = seed % 2 == 0;
    const Problem p = RandomInstance(o, seed);
    const Result r = RunMethod("optimal", p, Tree());
    const auto [value, robots] = BruteResource(p);
    EXPECT_NEAR(TotalValue(p, r), value, 1e-9) << "seed " << seed;
    int used = 0;
    for (const Assignment& a : r.assignments) {
      used += static_cast<int>(a.robots.size());
      EXPECT_TRUE(MeetsTask(p, a.task, a.robots)) << "seed " << seed;
    }
    EXPECT_EQ(used, robots) << "seed " << seed << ": ties go to fewer robots";
    EXPECT_EQ(r.stats.extra.at("proven_optimal"), 1);
    if (value > 0) ++nontrivial;
  }
  EXPECT_GE(nontrivial, 28);  // the generator makes mostly satisfiable tasks
}

TEST(OptimalMethodTest, PicksTheHigherValueWhenRobotsConflict) {
  Problem p;
  p.space.dimensions = {{"lift", Combine::kSum, 0}};
  for (auto [id, lift] : std::vector<std::pair<std::string, double>>{{"a", 5}, {"b", 3}, {"c", 3}}) {
    Robot r;
    r.id = id;
    r.resources = {lift};
    p.robots.push_back(r);
  }
  const auto task = [](const std::string& id, double value, double lift) {
    Task t;
    t.id = id;
    t.value = value;
    t.coalition_requires = {lift};
    return t;
  };
  // Greedy by value would give t_big {a, b} and nothing else; the optimum
  // serves t_mid with {a} and t_small with {b, c}.
  p.tasks = {task("t_big", 60, 8), task("t_mid", 40, 5), task("t_small", 30, 6)};
  const Result r = RunMethod("optimal", p, Tree());
  EXPECT_EQ(TotalValue(p, r), 70);
  ASSERT_EQ(r.assignments.size(), 2u);
  EXPECT_EQ(r.assignments[0].task, 1);
  EXPECT_EQ(r.assignments[0].robots, (std::vector<int>{0}));
  EXPECT_EQ(r.assignments[1].task, 2);
  EXPECT_EQ(r.assignments[1].robots, (std::vector<int>{1, 2}));
  ASSERT_EQ(r.unassigned.size(), 1u);
  EXPECT_EQ(r.unassigned[0].task, 0);
  EXPECT_EQ(r.unassigned[0].reason,
            "its feasible coalitions need robots that serve more value elsewhere");
  // Deterministic.
  const Result again = RunMethod("optimal", p, Tree());
  EXPECT_EQ(again.assignments[1].robots, r.assignments[1].robots);
}

TEST(OptimalMethodTest, NodeLimitIsReportedAsNotProven) {
  InstanceOptions o;
  o.robots = 8;
  o.tasks = 3;
  const Problem p = RandomInstance(o, 3);
  Tree params = Tree::Map("allocation.params");
  params.Set("node_limit", Tree::Number(5, "allocation.params.node_limit"));
  const Result r = RunMethod("optimal", p, params);
  EXPECT_EQ(r.stats.extra.at("proven_optimal"), 0);
  EXPECT_EQ(r.stats.extra.at("node_limit_hit"), 1);
  ASSERT_FALSE(r.trace.empty());
  EXPECT_NE(r.trace.back().why.find("not proven optimal"), std::string::npos);
}

TEST(OptimalMethodTest, BadParametersNameTheirPath) {
  InstanceOptions o;
  const Problem p = RandomInstance(o, 1);
  Tree params = Tree::Map("allocation.params");
  params.Set("node_limit", Tree::Number(-1, "allocation.params.node_limit"));
  try {
    RunMethod("optimal", p, params);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "allocation.params.node_limit");
  }
  Tree unknown = Tree::Map("allocation.params");
  unknown.Set("nodes", Tree::Number(3, "allocation.params.nodes"));
  try {
    RunMethod("optimal", p, unknown);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "allocation.params.nodes");
  }
}

// Teams from a catalogue of robot types (robots of a type interchangeable
// up to where they stand): the class search must give the brute force's
// value, robot count and, among those, its least total distance.
TEST(OptimalMethodTest, EqualsBruteForceWithTheDistanceTieOnCatalogueTeams) {
  int with_ties = 0;
  for (int seed = 0; seed < 30; ++seed) {
    InstanceOptions o;
    o.robots = 6 + seed % 3;
    o.tasks = 3;
    o.robot_types = 2 + seed % 3;
    o.roles = seed % 2 == 1;
    const Problem p = RandomInstance(o, 500 + seed);
    const Result r = RunMethod("optimal", p, Tree());
    const BruteBest brute = BruteResourceWithDistance(p);
    ASSERT_EQ(r.stats.extra.at("proven_optimal"), 1) << "seed " << seed;
    EXPECT_NEAR(TotalValue(p, r), brute.value, 1e-9) << "seed " << seed;
    int used = 0;
    for (const Assignment& a : r.assignments) {
      used += static_cast<int>(a.robots.size());
      EXPECT_TRUE(MeetsTask(p, a.task, a.robots)) << "seed " << seed;
    }
    EXPECT_EQ(used, brute.robots) << "seed " << seed;
    EXPECT_NEAR(MembersDistance(p, r), brute.distance, 1e-6) << "seed " << seed;
    if (brute.robots > 0) ++with_ties;
  }
  EXPECT_GE(with_ties, 20);
}

// Two equal robots, two tasks that each take one: the nearest for each task
// in turn (task a takes the robot at x = 5) would leave task b 16 m to
// drive; the least total distance sends the robot at x = -10 to a instead.
TEST(OptimalMethodTest, EqualRobotsGoWhereTheTotalDistanceIsLeast) {
  Problem p;
  p.space.dimensions = {{"lift", Combine::kSum, 0}};
  for (auto [id, x] : std::vector<std::pair<std::string, double>>{{"east", 5}, {"west", -10}}) {
    Robot r;
    r.id = id;
    r.resources = {1};
    r.pose = Position{x, 0, 0};
    p.robots.push_back(r);
  }
  for (auto [id, x] : std::vector<std::pair<std::string, double>>{{"a", 0}, {"b", 6}}) {
    Task t;
    t.id = id;
    t.value = 10;
    t.coalition_requires = {1};
    t.place = Position{x, 0, 0};
    p.tasks.push_back(t);
  }
  const Result r = RunMethod("optimal", p, Tree());
  ASSERT_EQ(r.assignments.size(), 2u);
  EXPECT_EQ(r.assignments[0].task, 0);
  EXPECT_EQ(r.assignments[0].robots, (std::vector<int>{1}));  // west to a: 10 m
  EXPECT_EQ(r.assignments[1].robots, (std::vector<int>{0}));  // east to b: 1 m
  EXPECT_EQ(r.stats.extra.at("proven_optimal"), 1);
}

// Vig and Adams's 40-robot team (section V-A): 20 small robots of 5 units
// of force, 13 medium of 15, 7 large of 25, one task of 55. Robot by robot
// the minimal coalitions run to hundreds of thousands (11 of 20 small
// ones alone: 167,960); by classes of equal robots there are a few dozen,
// so a budget of 20,000 nodes proves the optimum: three robots, and of the
// three-robot coalitions the one nearest the task.
TEST(OptimalMethodTest, FortyRobotTeamOfThreeTypesIsProvenWithinASmallBudget) {
  Problem p;
  p.space.dimensions = {{"force", Combine::kSum, 0}};
  for (int i = 0; i < 40; ++i) {
    Robot r;
    r.id = "r" + std::to_string(i + 1);
    r.resources = {i < 20 ? 5.0 : i < 33 ? 15.0 : 25.0};
    r.pose = Position{15.0 - 0.37 * i, 0.5, 0};
    p.robots.push_back(r);
  }
  Task t;
  t.id = "push";
  t.value = 1;
  t.coalition_requires = {55};
  t.place = Position{15, 3, 0};  // at the small robots' end of the row
  p.tasks.push_back(t);
  Tree params = Tree::Map("allocation.params");
  params.Set("node_limit", Tree::Number(20000, "allocation.params.node_limit"));
  const Result r = RunMethod("optimal", p, params);
  ASSERT_EQ(r.stats.extra.at("proven_optimal"), 1);
  ASSERT_EQ(r.assignments.size(), 1u);
  // 5 + 25 + 25 = 55: the small robot r1 (at the task) and the two large
  // robots nearest it (r34, r35); 15 + 15 + 25 and 15 + 25 + 25 stand farther.
  EXPECT_EQ(r.assignments[0].robots, (std::vector<int>{0, 33, 34}));
  EXPECT_EQ(TotalValue(p, r), TotalValue(p, RunMethod("optimal-ilp", p, Tree())));
}

// A 30-robot team of five types and eight role-declared tasks (the size of
// scenarios/warehouse_30.yaml): within a budget of 300,000 nodes the branch
// and bound proves the optimum optimal-ilp proves, value and robot count.
// The binding asks for devices here (no visibility): with sightings, every
// robot that may be a link of a follower's chain is its own class and the
// relays widen the enumeration (optimal.cc, MinimalSizeBound), which this
// budget does not cover; SightingChainsAreSearchedForTheTasksOwnRobot below
// checks the chains.
TEST(OptimalMethodTest, ThirtyRobotCatalogueTeamAgreesWithTheIlpWithinABudget) {
  for (int seed = 0; seed < 3; ++seed) {
    InstanceOptions o;
    o.robots = 30;
    o.tasks = 8;
    o.robot_types = 5;
    o.roles = true;
    o.busy_fraction = 0;
    Problem p = RandomInstance(o, 3000 + seed);
    p.visibility = nullptr;
    Tree params = Tree::Map("allocation.params");
    params.Set("node_limit", Tree::Number(300000, "allocation.params.node_limit"));
    const Result r = RunMethod("optimal", p, params);
    const Result ilp = RunMethod("optimal-ilp", p, Tree());
    ASSERT_EQ(ilp.stats.extra.at("proven_optimal"), 1) << "seed " << seed;
    ASSERT_EQ(r.stats.extra.at("proven_optimal"), 1) << "seed " << seed;
    EXPECT_NEAR(TotalValue(p, r), TotalValue(p, ilp), 1e-9) << "seed " << seed;
    const auto robots = [](const Result& res) {
      int n = 0;
      for (const Assignment& a : res.assignments) n += static_cast<int>(a.robots.size());
      return n;
    };
    EXPECT_EQ(robots(r), robots(ilp)) << "seed " << seed;
    EXPECT_GT(TotalValue(p, r), 0) << "seed " << seed;
  }
}

// A budget that ends inside the search keeps the best assignment found
// (the first dive) and says, for every task left out, that it is not
// proven optimal: never a silent "optimal".
TEST(OptimalMethodTest, BudgetKeepsTheBestFoundAndSaysItIsNotProven) {
  InstanceOptions o;
  o.robots = 9;
  o.tasks = 5;
  const Problem p = RandomInstance(o, 11);
  const Result full = RunMethod("optimal", p, Tree());
  ASSERT_EQ(full.stats.extra.at("proven_optimal"), 1);
  ASSERT_GT(full.stats.extra.at("search_nodes"), 7);
  // Enumeration gets exactly what it used; the search its floor, one dive.
  Tree params = Tree::Map("allocation.params");
  params.Set("node_limit", Tree::Number(static_cast<double>(full.stats.generated + 1),
                                        "allocation.params.node_limit"));
  const Result r = RunMethod("optimal", p, params);
  EXPECT_EQ(r.stats.extra.at("proven_optimal"), 0);
  EXPECT_FALSE(r.assignments.empty());
  EXPECT_LE(TotalValue(p, r), TotalValue(p, full));
  for (const Assignment& a : r.assignments) EXPECT_TRUE(MeetsTask(p, a.task, a.robots));
  for (const Unassigned& u : r.unassigned) {
    bool served_in_full = false;
    for (const Assignment& a : full.assignments) served_in_full = served_in_full || a.task == u.task;
    if (!served_in_full) continue;
    EXPECT_NE(u.reason.find("not proven optimal"), std::string::npos) << u.reason;
  }
}

}  // namespace
}  // namespace coalesce::allocation
