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
// best, the fewest robots.
std::pair<double, int> BruteResource(const Problem& p) {
  const int n = static_cast<int>(p.robots.size()), m = static_cast<int>(p.tasks.size());
  std::pair<double, int> best{0, 0};
  std::vector<int> who(n, 0);  // value m: no task
  std::vector<int> all(n, 0);
  while (true) {
    double v = 0;
    int robots = 0;
    bool ok = true;
    for (int t = 0; t < m && ok; ++t) {
      std::vector<int> c;
      for (int i = 0; i < n; ++i) {
        if (who[i] == t) c.push_back(i);
      }
      if (c.empty()) continue;
      ok = MeetsTask(p, t, c);
      v += p.tasks[t].value;
      robots += static_cast<int>(c.size());
    }
    if (ok && (v > best.first + 1e-9 || (std::fabs(v - best.first) <= 1e-9 && robots < best.second))) {
      best = {v, robots};
    }
    int i = 0;
    while (i < n && ++who[i] == m + 1) who[i++] = 0;
    if (i == n) break;
  }
  return best;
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

}  // namespace
}  // namespace coalesce::allocation
