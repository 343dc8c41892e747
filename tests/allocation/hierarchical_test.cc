// Tests of Ren et al.'s hierarchical coalition method: each step on hand-made
// inputs, Algorithm 1 against a brute force on random trees, and the paper's
// section IV-A results on Table I.
#include "allocation/hierarchical.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "allocation/method.h"
#include "allocation/task_views.h"
#include "tests/allocation/ren2021_table1.h"
#include "tests/allocation/test_util.h"

namespace coalesce::allocation {
namespace {

using H = HierarchicalCoalition;

std::vector<bool> AllQualified(const Problem& p) { return std::vector<bool>(p.robots.size(), true); }

// ---------------------------------------------------------------- section II: vectors

TEST(HierarchicalVectors, CombineRulesSumMaxMin) {
  EXPECT_DOUBLE_EQ(H::CombineValue(Combine::kSum, 3, 4), 7);
  EXPECT_DOUBLE_EQ(H::CombineValue(Combine::kMax, 3, 4), 4);
  EXPECT_DOUBLE_EQ(H::CombineValue(Combine::kMin, 3, 4), 3);

  Problem p;
  p.space = Space({{"payload", Combine::kSum}, {"range", Combine::kMax}, {"speed", Combine::kMin}});
  p.robots = {MakeRobot("a", {}, {3, 5, 1.2}), MakeRobot("b", {}, {2, 8, 0.7}),
              MakeRobot("c", {}, {4, 6, 0.9})};
  const H::ResourceVector v = H::CoalitionVector(p, {0, 1, 2});
  EXPECT_EQ(v.members, 3);
  ASSERT_EQ(v.values.size(), 3u);
  EXPECT_DOUBLE_EQ(v.values[0], 9);    // 3 + 2 + 4
  EXPECT_DOUBLE_EQ(v.values[1], 8);    // max
  EXPECT_DOUBLE_EQ(v.values[2], 0.7);  // min
  // The empty set is the identity of F(a) + F(b) for every rule.
  const H::ResourceVector empty;
  const H::ResourceVector same = H::CombineVectors(p.space, empty, v);
  EXPECT_EQ(same.values, v.values);
  EXPECT_EQ(H::CoalitionVector(p, {}).members, 0);
}

TEST(HierarchicalVectors, DominatesIsEquationOne) {
  const H::ResourceVector have{{0.1 + 0.2, 5, 0}, 2};
  EXPECT_TRUE(H::Dominates(have, {0.3, 5, 0}));  // 0.30000000000000004 vs 0.3 and equality
  EXPECT_TRUE(H::Dominates(have, {0.3}));        // missing components need nothing
  EXPECT_FALSE(H::Dominates(have, {0.3, 5.001, 0}));
  EXPECT_FALSE(H::Dominates(have, {0, 0, 0.5}));
  EXPECT_FALSE(H::Dominates(H::ResourceVector{}, {0, 0, 0}));  // nobody meets nothing
}

// ---------------------------------------------------------------- section III-A

TEST(HierarchicalScreening, BusyRobotLevelAndMinTypeRequirements) {
  Problem p;
  p.space = Space({{"payload", Combine::kSum}, {"speed", Combine::kMin}});
  p.robots = {MakeRobot("ok", {"M"}, {3, 1.0}), MakeRobot("busy", {"M"}, {3, 1.0}, true),
              MakeRobot("weak", {"M"}, {1, 1.0}), MakeRobot("slow", {"M"}, {3, 0.5})};
  // Robot level: payload >= 2; coalition level: payload 5, speed 0.8. The
  // min-type coalition requirement also screens robot by robot.
  const Task t = MakeTask("t", {5, 0.8}, {2, 0});
  std::vector<bool> busy = {false, true, false, false};
  std::vector<TraceEntry> trace;
  const std::vector<bool> q = H::ScreenRobots(p, t, busy, 0, &trace);
  EXPECT_EQ(q, (std::vector<bool>{true, false, false, false}));
  ASSERT_EQ(trace.size(), 4u);
  EXPECT_EQ(trace[0].robots, std::vector<int>{1});
  EXPECT_NE(trace[0].why.find("busy"), std::string::npos);
  EXPECT_EQ(trace[1].robots, std::vector<int>{2});
  EXPECT_NE(trace[1].why.find("payload 1 < 2"), std::string::npos);
  EXPECT_EQ(trace[2].robots, std::vector<int>{3});
  EXPECT_NE(trace[2].why.find("speed 0.5 < 0.8"), std::string::npos);
  EXPECT_EQ(trace[3].verdict, "kept");
  EXPECT_EQ(trace[3].robots, std::vector<int>{0});
  for (const TraceEntry& e : trace) EXPECT_EQ(e.step, "screening");
}

// ---------------------------------------------------------------- section II: framework

TEST(HierarchicalFramework, ManagersInLayersFromGroupPaths) {
  Problem p;
  p.space = Space({{"x", Combine::kSum}});
  p.robots = {MakeRobot("r0", {"Top", "A", "A1"}, {1}), MakeRobot("r1", {"Top", "B", "B1"}, {1}),
              MakeRobot("r2", {"Top", "A", "A2"}, {1}), MakeRobot("r3", {"Top", "A", "A1"}, {1})};
  const H::ManagerTree tree = H::BuildManagerTree(p);
  EXPECT_EQ(tree.layers, 4);  // Top, A/B, A1/A2/B1, robots
  ASSERT_EQ(tree.managers.size(), 6u);
  EXPECT_EQ(tree.managers[0].name, "Top");
  EXPECT_EQ(tree.managers[0].layer, 1);
  // First appearance order: A, A1, B, B1, A2.
  EXPECT_EQ(tree.managers[1].name, "A");
  EXPECT_EQ(tree.managers[2].name, "A1");
  EXPECT_EQ(tree.managers[2].layer, 3);
  EXPECT_EQ(tree.managers[2].robots, (std::vector<int>{0, 3}));
  EXPECT_EQ(tree.managers[0].subordinates, (std::vector<int>{1, 3}));
  EXPECT_EQ(tree.managers[1].subordinates, (std::vector<int>{2, 5}));
  EXPECT_TRUE(tree.IsBottom(5));
  EXPECT_FALSE(tree.IsBottom(1));

  // Paths without a common first name get a virtual top manager.
  Problem q = p;
  q.robots[1].group[0] = "Other";
  const H::ManagerTree t2 = H::BuildManagerTree(q);
  EXPECT_EQ(t2.managers[0].name, "(top)");
  EXPECT_EQ(t2.layers, 5);
  // No paths: one manager over all robots.
  Problem flat = p;
  for (Robot& r : flat.robots) r.group.clear();
  const H::ManagerTree t3 = H::BuildManagerTree(flat);
  EXPECT_EQ(t3.managers.size(), 1u);
  EXPECT_EQ(t3.layers, 2);
  EXPECT_EQ(t3.managers[0].robots, (std::vector<int>{0, 1, 2, 3}));
  // Paths of different lengths are bad input, named by the robot.
  Problem bad = p;
  bad.robots[2].group.pop_back();
  try {
    H::BuildManagerTree(bad);
    FAIL() << "inconsistent depths accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "robots[2].group");
  }
}

TEST(HierarchicalFramework, ManagerVectorsBottomUpEquations3And4) {
  Problem p;
  p.space = Space({{"payload", Combine::kSum}, {"range", Combine::kMax}, {"speed", Combine::kMin}});
  p.robots = {MakeRobot("a", {"T", "L", "G1"}, {3, 5, 1.2}),
              MakeRobot("b", {"T", "L", "G1"}, {2, 8, 0.7}),
              MakeRobot("c", {"T", "L", "G2"}, {4, 6, 0.9}),
              MakeRobot("d", {"T", "R", "G3"}, {1, 9, 2.0}),
              MakeRobot("e", {"T", "R", "G3"}, {7, 1, 0.2})};
  H::ManagerTree tree = H::BuildManagerTree(p);
  std::vector<bool> q = {true, true, true, true, false};  // e is not qualified
  H::UpdateManagerVectors(p, q, tree);
  auto vec = [&](const std::string& name) {
    for (const auto& m : tree.managers) {
      if (m.name == name) return m.vector;
    }
    return H::ResourceVector{};
  };
  // Eq. 4: G1 = a + b, G3 = d only.
  EXPECT_EQ(vec("G1").values, (std::vector<double>{5, 8, 0.7}));
  EXPECT_EQ(vec("G2").values, (std::vector<double>{4, 6, 0.9}));
  EXPECT_EQ(vec("G3").values, (std::vector<double>{1, 9, 2.0}));
  EXPECT_EQ(vec("G3").members, 1);
  // Eq. 3: L = G1 + G2, R = G3, T = L + R.
  EXPECT_EQ(vec("L").values, (std::vector<double>{9, 8, 0.7}));
  EXPECT_EQ(vec("R").values, (std::vector<double>{1, 9, 2.0}));
  EXPECT_EQ(vec("T").values, (std::vector<double>{10, 9, 0.7}));
  EXPECT_EQ(vec("T").members, 4);
  EXPECT_EQ(tree.managers[0].qualified, (std::vector<int>{0, 1, 2, 3}));
}

// ---------------------------------------------------------------- Algorithm 1

TEST(HierarchicalAlgorithm1, PrunesSubtreeThatCannotMeetTheTask) {
  Problem p;
  p.space = Space({{"payload", Combine::kSum}, {"range", Combine::kMax}});
  p.robots = {MakeRobot("a", {"T", "G1"}, {3, 5}), MakeRobot("b", {"T", "G1"}, {4, 5}),
              MakeRobot("c", {"T", "G1"}, {1, 5}), MakeRobot("d", {"T", "G2"}, {9, 2}),
              MakeRobot("e", {"T", "G2"}, {9, 3})};
  const Task t = MakeTask("t", {5, 4}, {});  // G2 has payload but no range >= 4
  H::ManagerTree tree = H::BuildManagerTree(p);
  H::UpdateManagerVectors(p, AllQualified(p), tree);
  const H::SearchOutcome out = H::SearchCoalitions(p, t, tree, {}, 0);
  EXPECT_EQ(out.managers_pruned, 1);
  EXPECT_EQ(out.generated, 7);  // 2^3 - 1 in G1, nothing enumerated in G2
  std::vector<std::vector<int>> found;
  for (const auto& c : out.effective) found.push_back(c.robots);
  EXPECT_EQ(found, (std::vector<std::vector<int>>{{0, 1}, {0, 1, 2}, {1, 2}}));
  EXPECT_EQ(out.effective[2].number, 3);
  bool traced = false;
  for (const TraceEntry& e : out.trace) {
    if (e.verdict == "pruned" && e.why.find("G2") != std::string::npos) {
      traced = e.why.find("range 3 < 4") != std::string::npos;
    }
  }
  EXPECT_TRUE(traced);
  // Without pruning G2 is enumerated too, and adds nothing.
  H::SearchOptions all;
  all.prune = false;
  const H::SearchOutcome ref = H::SearchCoalitions(p, t, tree, all, 0);
  EXPECT_EQ(ref.generated, 10);
  EXPECT_EQ(ref.effective.size(), out.effective.size());
}

TEST(HierarchicalAlgorithm1, CombinesSubordinatesWhenNoneMeetsTheTask) {
  Problem p;
  p.space = Space({{"payload", Combine::kSum}});
  // Under L: G1 (4) and G2 (3), neither meets 6, together they do. Under R:
  // G3 (8) meets alone. L is searched first, so its combination happens.
  p.robots = {MakeRobot("a", {"T", "L", "G1"}, {4}), MakeRobot("b", {"T", "L", "G2"}, {3}),
              MakeRobot("c", {"T", "R", "G3"}, {6}), MakeRobot("d", {"T", "R", "G3"}, {2})};
  const Task t = MakeTask("t", {6}, {});
  H::ManagerTree tree = H::BuildManagerTree(p);
  H::UpdateManagerVectors(p, AllQualified(p), tree);
  const H::SearchOutcome out = H::SearchCoalitions(p, t, tree, {}, 0);
  std::vector<std::vector<int>> found;
  for (const auto& c : out.effective) found.push_back(c.robots);
  EXPECT_EQ(found, (std::vector<std::vector<int>>{{0, 1}, {2}, {2, 3}}));
  EXPECT_EQ(out.managers_combined, 2);  // L (lines 12-15) and G3 (lines 5-8)
  // With R first, Omega_rc is no longer empty when L is searched: no combination.
  Problem swapped = p;
  std::rotate(swapped.robots.begin(), swapped.robots.begin() + 2, swapped.robots.end());
  H::ManagerTree tree2 = H::BuildManagerTree(swapped);
  H::UpdateManagerVectors(swapped, AllQualified(swapped), tree2);
  const H::SearchOutcome out2 = H::SearchCoalitions(swapped, t, tree2, {}, 0);
  EXPECT_EQ(out2.effective.size(), 2u);
  EXPECT_EQ(out2.managers_combined, 1);
}

// Every subset of `pool`, by bitmask.
std::vector<std::vector<int>> Subsets(const std::vector<int>& pool) {
  std::vector<std::vector<int>> out;
  for (unsigned mask = 1; mask < (1u << pool.size()); ++mask) {
    std::vector<int> s;
    for (size_t i = 0; i < pool.size(); ++i) {
      if (mask & (1u << i)) s.push_back(pool[i]);
    }
    out.push_back(s);
  }
  return out;
}

TEST(HierarchicalAlgorithm1, MatchesBruteForceOnRandomTrees) {
  std::mt19937 rng(20180101);
  int with_within = 0, with_combination = 0, with_none = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Problem p;
    const Combine rules[3] = {Combine::kSum, Combine::kMax, Combine::kMin};
    const int dims = 1 + static_cast<int>(rng() % 3);
    std::vector<std::pair<std::string, Combine>> ds;
    for (int k = 0; k < dims; ++k) ds.push_back({"d" + std::to_string(k), rules[rng() % 3]});
    p.space = Space(ds);
    const int depth = 1 + static_cast<int>(rng() % 3);  // 1-3 manager names below the top
    const int n = 4 + static_cast<int>(rng() % 9);      // 4-12 robots
    for (int r = 0; r < n; ++r) {
      std::vector<std::string> g = {"T"};
      for (int d = 0; d < depth; ++d) g.push_back("m" + std::to_string(d) + "_" + std::to_string(rng() % 2));
      std::vector<double> f;
      for (int k = 0; k < dims; ++k) f.push_back(static_cast<double>(rng() % 6));
      p.robots.push_back(MakeRobot("r" + std::to_string(r), g, f, rng() % 7 == 0));
    }
    std::vector<double> need, robot_need;
    for (int k = 0; k < dims; ++k) {
      const bool sum = ds[k].second == Combine::kSum;
      need.push_back(static_cast<double>(rng() % (sum ? 14 : 6)));
      robot_need.push_back(static_cast<double>(rng() % 2));
    }
    const Task t = MakeTask("t", need, robot_need);
    std::vector<bool> busy;
    for (const Robot& r : p.robots) busy.push_back(r.busy);
    const std::vector<bool> q = H::ScreenRobots(p, t, busy, 0, nullptr);
    H::ManagerTree tree = H::BuildManagerTree(p);
    H::UpdateManagerVectors(p, q, tree);
    const H::SearchOutcome out = H::SearchCoalitions(p, t, tree, {}, 0);
    H::SearchOptions all;
    all.prune = false;
    const H::SearchOutcome ref = H::SearchCoalitions(p, t, tree, all, 0);

    auto effective = [&](const std::vector<int>& s) {
      for (int r : s) {
        if (!q[r]) return false;
      }
      return H::Dominates(H::CoalitionVector(p, s), t.coalition_requires);
    };
    std::set<std::vector<int>> got;
    for (const auto& c : out.effective) {
      EXPECT_TRUE(effective(c.robots)) << "trial " << trial;
      EXPECT_EQ(H::CoalitionVector(p, c.robots).values, c.vector);
      EXPECT_TRUE(got.insert(c.robots).second) << "duplicate in trial " << trial;
    }
    // Pruning never loses a coalition: the same Omega_rc, fewer combinations.
    ASSERT_EQ(ref.effective.size(), out.effective.size()) << "trial " << trial;
    for (size_t i = 0; i < out.effective.size(); ++i) {
      EXPECT_EQ(ref.effective[i].robots, out.effective[i].robots);
    }
    EXPECT_LE(out.generated, ref.generated);
    // Brute force: every effective subset within one group is found; an
    // effective subset anywhere means Omega_rc is not empty.
    std::set<std::vector<int>> within;
    for (size_t m = 0; m < tree.managers.size(); ++m) {
      if (!tree.IsBottom(static_cast<int>(m))) continue;
      for (const auto& s : Subsets(tree.managers[m].robots)) {
        if (effective(s)) within.insert(s);
      }
    }
    for (const auto& s : within) EXPECT_TRUE(got.count(s)) << "trial " << trial << " missed a coalition";
    std::vector<int> everyone(n);
    for (int r = 0; r < n; ++r) everyone[r] = r;
    bool any = false;
    for (const auto& s : Subsets(everyone)) any = any || effective(s);
    EXPECT_EQ(any, !out.effective.empty()) << "trial " << trial;
    if (!within.empty()) {
      ++with_within;
    } else if (any) {
      ++with_combination;
    } else {
      ++with_none;
    }
  }
  // The random instances exercise all three outcomes.
  EXPECT_GT(with_within, 30);
  EXPECT_GT(with_combination, 10);
  EXPECT_GT(with_none, 10);
}

TEST(HierarchicalAlgorithm1, CombinationLimitAndCoalitionSize) {
  Problem p;
  p.space = Space({{"x", Combine::kSum}});
  for (int r = 0; r < 6; ++r) p.robots.push_back(MakeRobot("r" + std::to_string(r), {"G"}, {1}));
  Task t = MakeTask("t", {2}, {});
  H::ManagerTree tree = H::BuildManagerTree(p);
  H::UpdateManagerVectors(p, AllQualified(p), tree);
  H::SearchOptions limited;
  limited.max_combinations = 10;
  const H::SearchOutcome a = H::SearchCoalitions(p, t, tree, limited, 0);
  EXPECT_EQ(a.generated, 10);
  EXPECT_EQ(a.truncated, 1);
  H::SearchOptions small;
  small.max_size = 2;
  const H::SearchOutcome b = H::SearchCoalitions(p, t, tree, small, 0);
  EXPECT_EQ(b.generated, 6 + 15);
  EXPECT_EQ(b.effective.size(), 15u);  // every pair meets 2
  for (const auto& c : b.effective) EXPECT_LE(c.robots.size(), 2u);
}

// ---------------------------------------------------------------- eq. 2 and eq. 5

TEST(HierarchicalMatchingDegree, Equation2ByHand) {
  // [2/(4+0) * (2-3)]^2 + [2/(20+0) * (10-14)]^2 = 0.25 + 0.16
  EXPECT_DOUBLE_EQ(H::MatchingDegree({2, 10}, {3, 14}, {4, 20}, {0, 0}), std::sqrt(0.41));
  // A dimension the task does not require is left out.
  EXPECT_DOUBLE_EQ(H::MatchingDegree({2, 0}, {3, 14}, {4, 20}, {0, 0}), 0.5);
  // Section IV-A, T1 and {R_{4,2,8}, R_{4,2,9}, R_{4,2,10}}, term by term:
  // s2 50 * 2/(90+30), s3 (2048*1536 - 1280*1024) * 2/(2048*1536 + 1024*768),
  // s4 90 * 2/(360+270), s5 10 * 2/(20+6).
  const double s2 = 50.0 / 60.0, s3 = 1835008.0 * 2 / 3932160.0, s4 = 180.0 / 630.0,
               s5 = 20.0 / 26.0;
  EXPECT_NEAR(std::sqrt(s2 * s2 + s3 * s3 + s4 * s4 + s5 * s5), 1.496297, 5e-7);
}

std::vector<H::CoalitionCandidate> WithDegrees(const std::vector<double>& d) {
  std::vector<H::CoalitionCandidate> c(d.size());
  for (size_t i = 0; i < d.size(); ++i) {
    c[i].robots = {static_cast<int>(i)};
    c[i].number = static_cast<int>(i) + 1;
    c[i].matching_degree = d[i];
  }
  return c;
}

TEST(HierarchicalOptimum, Equation5ArgmaxWithinSigmaWindow) {
  std::vector<TraceEntry> trace;
  // The largest degree within [0.5, 1.5]: 1.2, not 1.6 (above sigma2).
  EXPECT_EQ(H::SelectOptimalCoalition(WithDegrees({0.4, 0.9, 1.6, 1.2}), 0.5, 1.5, 0, 100, &trace), 3);
  ASSERT_EQ(trace.size(), 5u);
  EXPECT_EQ(trace[0].verdict, "dropped");
  EXPECT_EQ(trace[2].verdict, "dropped");
  EXPECT_EQ(trace[3].verdict, "kept");
  EXPECT_EQ(trace[4].verdict, "selected");
  EXPECT_EQ(trace[4].robots, std::vector<int>{3});
  for (const TraceEntry& e : trace) EXPECT_EQ(e.step, "eq. 5");
  // Both thresholds are inclusive; ties go to the first found.
  EXPECT_EQ(H::SelectOptimalCoalition(WithDegrees({0.5, 0.2}), 0.5, 1.5, 0, 0, nullptr), 0);
  EXPECT_EQ(H::SelectOptimalCoalition(WithDegrees({1.0, 1.5, 1.5}), 0.5, 1.5, 0, 0, nullptr), 1);
  // sigma1 excludes coalitions too close to the task's bare requirement.
  EXPECT_EQ(H::SelectOptimalCoalition(WithDegrees({0.1, 0.3}), 0.5, 1.5, 0, 0, nullptr), -1);
  // A narrow window moves the winner.
  EXPECT_EQ(H::SelectOptimalCoalition(WithDegrees({0.4, 0.9, 1.6, 1.2}), 0.3, 1.0, 0, 0, nullptr), 1);
}

TEST(HierarchicalParamsTest, DefaultsAndBadValues) {
  const HierarchicalParams d = HierarchicalParams::FromTree(Tree());
  EXPECT_DOUBLE_EQ(d.sigma1, 0);  // general default; section IV's 0.5 is in the paper's files
  EXPECT_DOUBLE_EQ(d.sigma2, 1.5);
  Tree bad = Tree::Map("allocation.params");
  bad.Set("sigma1", Tree::Number(0.8, "allocation.params.sigma1"));
  bad.Set("sigma2", Tree::Number(0.6, "allocation.params.sigma2"));
  try {
    HierarchicalParams::FromTree(bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "allocation.params.sigma2");
  }
  Tree unknown = Tree::Map("allocation.params");
  unknown.Set("sigma3", Tree::Number(1, "allocation.params.sigma3"));
  EXPECT_THROW(HierarchicalParams::FromTree(unknown), InputError);
  Tree limit = Tree::Map("allocation.params");
  limit.Set("max_combinations", Tree::Number(0, "allocation.params.max_combinations"));
  EXPECT_THROW(HierarchicalParams::FromTree(limit), InputError);

  const MethodInfo* info = Registry::Global().Find("hierarchical");
  ASSERT_NE(info, nullptr);
  std::vector<std::string> names;
  for (const ParamSpec& s : info->params) names.push_back(s.name);
  EXPECT_EQ(names, (std::vector<std::string>{"sigma1", "sigma2", "max_combinations",
                                             "trace_candidates", "group_size",
                                             "window_fallback"}));
  EXPECT_EQ(info->params[0].default_value, "0");
}

// ---------------------------------------------------------------- section IV-A, Table I

std::vector<int> Indices(const Problem& p, const std::vector<std::string>& ids) {
  std::vector<int> out;
  for (const auto& id : ids) out.push_back(p.RobotIndex(id));
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Ren2021Table1, T1SixtyEffectiveCoalitionsWinnerNo26) {
  Problem p = TableIProblem();
  p.tasks = {TaskT1()};
  const Result r = H().Allocate(p, HierarchicalParams{});
  EXPECT_EQ(r.stats.feasible, 60);   // section IV-A: "there are 60 effective robot coalitions"
  EXPECT_EQ(r.stats.generated, 60);  // 4 groups x (2^4 - 1) combinations, all effective
  EXPECT_EQ(r.stats.evaluated, 60);
  ASSERT_EQ(r.assignments.size(), 1u);
  const Assignment& a = r.assignments[0];
  EXPECT_EQ(a.robots, Indices(p, {"R8", "R9", "R10"}));  // section IV-A: {R4,2,8, R4,2,9, R4,2,10}
  EXPECT_EQ(a.details.at("candidate_no"), 26);            // section IV-A, Fig. 1: "no. 26"
  EXPECT_NEAR(a.score, 1.496297, 5e-7);                   // section IV-A: 1.496297
  EXPECT_EQ(a.score_name, "matching_degree");
  // Screening (F~_T1) drops R1, R7, R14, R18.
  int dropped = 0;
  for (const TraceEntry& e : r.trace) dropped += e.step == "screening" && e.verdict == "dropped";
  EXPECT_EQ(dropped, 4);
}

TEST(Ren2021Table1, T2WhileT1BusyWinnerNo5) {
  Problem p = TableIProblem();
  for (const char* id : {"R8", "R9", "R10"}) p.robots[p.RobotIndex(id)].busy = true;
  p.tasks = {TaskT2()};
  const Result r = H().Allocate(p, HierarchicalParams{});
  // Section IV-A prints "seven candidate robot coalitions"; Algorithm 1 on the
  // extracted Table I finds eight, seven of them inside [sigma1, sigma2]
  // (see scenarios/papers/ren2021_table1_t2.yaml).
  EXPECT_EQ(r.stats.feasible, 8);
  EXPECT_EQ(r.stats.generated, 30);  // Com over M2_1's 4 and M3_3's 4 qualified robots
  ASSERT_EQ(r.assignments.size(), 1u);
  const Assignment& a = r.assignments[0];
  EXPECT_EQ(a.details.at("in_window"), 7);
  EXPECT_EQ(a.details.at("candidate_no"), 5);  // section IV-A, Fig. 2: "no. 5 ... the winner"
  EXPECT_EQ(a.robots, Indices(p, {"R11", "R12", "R15"}));
  // Paper: 1.462313; the formulas on the extracted table give 1.448571 (the
  // difference is the arm-length range, next test).
  EXPECT_NEAR(a.score, 1.448571, 5e-7);
  // The stars of Fig. 2: groups 1 and 2 combined under M2_1 (lines 12-15).
  bool combined = false;
  for (const TraceEntry& e : r.trace) {
    combined = combined || (e.step == "Algorithm 1" && e.verdict == "combined" &&
                            e.why.find("M2_1") != std::string::npos &&
                            e.why.find("12-15") != std::string::npos);
  }
  EXPECT_TRUE(combined);
}

TEST(Ren2021Table1, T2S7Variant) {
  // With f_7^max + f_7^min = 120 instead of 150 (an arm of 30 cm in Table I,
  // here R17's), the printed 1.462313 of section IV-A comes out to all
  // digits and the winner stays no. 5.
  Problem p = TableIProblem();
  for (const char* id : {"R8", "R9", "R10"}) p.robots[p.RobotIndex(id)].busy = true;
  p.robots[p.RobotIndex("R17")].resources[6] = 30;
  p.tasks = {TaskT2()};
  const Result r = H().Allocate(p, HierarchicalParams{});
  ASSERT_EQ(r.assignments.size(), 1u);
  EXPECT_EQ(r.assignments[0].robots, Indices(p, {"R11", "R12", "R15"}));
  EXPECT_EQ(r.assignments[0].details.at("candidate_no"), 5);
  EXPECT_NEAR(r.assignments[0].score, 1.462313, 5e-7);  // section IV-A: 1.462313
}

TEST(Ren2021Table1, TasksInTurnMakeT1CoalitionBusy) {
  Problem p = TableIProblem();
  p.tasks = {TaskT2(), TaskT1()};
  p.tasks[0].arrival = 10;  // T2 arrives during T1's execution
  const Result r = RunMethod("hierarchical", p, Tree());
  ASSERT_EQ(r.assignments.size(), 2u);
  EXPECT_EQ(r.assignments[0].task, 1);  // T1 first
  EXPECT_EQ(r.assignments[0].robots, Indices(p, {"R8", "R9", "R10"}));
  EXPECT_EQ(r.assignments[1].task, 0);
  EXPECT_EQ(r.assignments[1].robots, Indices(p, {"R11", "R12", "R15"}));
  EXPECT_EQ(r.stats.feasible, 68);
  EXPECT_EQ(r.idle.size(), 14u);
  EXPECT_TRUE(r.unassigned.empty());
}

TEST(HierarchicalAllocate, UnassignedWhenNothingInWindow) {
  Problem p = TableIProblem();
  p.tasks = {TaskT1()};
  HierarchicalParams narrow;
  narrow.sigma1 = 1.6;
  narrow.sigma2 = 1.7;
  narrow.window_fallback = false;  // eq. 5 as printed
  const Result r = H().Allocate(p, narrow);
  EXPECT_TRUE(r.assignments.empty());
  ASSERT_EQ(r.unassigned.size(), 1u);
  EXPECT_NE(r.unassigned[0].reason.find("60 effective coalitions"), std::string::npos);
  // No robot can carry 100 kg even all together.
  p.tasks[0].coalition_requires[5] = 100;
  const Result none = H().Allocate(p, HierarchicalParams{});
  ASSERT_EQ(none.unassigned.size(), 1u);
  EXPECT_EQ(none.stats.generated, 0);
}

// Equal matching degrees (four identical pushers: every pair ties) go to the
// coalition nearest the task's place, not to the first in search order.
TEST(HierarchicalAllocate, EqualDegreesGoToTheCoalitionNearestThePlace) {
  Problem p;
  p.space = testing::PusherSpace();
  for (int i = 0; i < 4; ++i) {
    p.robots.push_back(testing::DeviceRobot(p.space, "r" + std::to_string(i + 1), {testing::Dev("bumper", {{"push", 10}})}));
    p.robots.back().pose = Position{i < 2 ? i * 1.0 : 6.0 + i, 0, 0};
  }
  Task t;
  t.id = "push";
  t.value = 10;
  t.needs = {{"", "bumper", 2, {}}};
  t.max_size = 2;  // eq. 5's argmax would take three pushers' surplus
  t.place = Position{8.5, 0, 0};
  p.tasks = {t};
  const Result r = RunMethod("hierarchical", p, Tree());
  ASSERT_EQ(r.assignments.size(), 1u);
  EXPECT_EQ(r.assignments[0].robots, (std::vector<int>{2, 3}));
}

// ---------------------------------------------------------------- the choices beyond the paper

// Eight pushers in a row, no groups: the spatial groups of six or fewer cut
// the row at its median (x = 0-3 | 4-7). A task placed at the cut must get
// the two robots beside it, {x3, x4}, which no fixed group holds together.
Problem PushersInARow(double place_x) {
  Problem p;
  p.space = testing::PusherSpace();
  for (int i = 0; i < 8; ++i) {
    p.robots.push_back(
        testing::DeviceRobot(p.space, "x" + std::to_string(i), {testing::Dev("bumper", {{"push", 10}})}));
    p.robots.back().pose = Position{static_cast<double>(i), 0, 0};
  }
  Task t;
  t.id = "push";
  t.value = 10;
  t.needs = {{"", "bumper", 2, {}}};
  t.max_size = 2;
  t.place = Position{place_x, 0, 0};
  p.tasks = {t};
  return p;
}

TEST(HierarchicalDefaultGroups, ATaskWithAPlaceGetsTheNearestCoalitionAcrossTheMedian) {
  const Problem p = PushersInARow(3.5);
  // The fixed groups split the pair.
  const auto fixed = H::SpatialGroups(p, 6);
  EXPECT_NE(fixed[3], fixed[4]);
  const Result r = RunMethod("hierarchical", p, Tree());
  ASSERT_EQ(r.assignments.size(), 1u);
  EXPECT_EQ(r.assignments[0].robots, (std::vector<int>{3, 4}));
}

TEST(HierarchicalDefaultGroups, TaskGroupsPutQualifiedSuppliersNearestFirst) {
  Problem p = PushersInARow(0);
  // x1 and x2 become cameras only (they supply none of F(T), bumper 2), x3 is busy.
  for (int i : {1, 2}) {
    p.robots[i] = testing::DeviceRobot(p.space, "c" + std::to_string(i), {testing::Dev("camera", {{"fov", 60}})});
    p.robots[i].pose = Position{static_cast<double>(i), 0, 0};
  }
  p.robots[6].pose.reset();  // no pose: after every robot with one
  std::vector<bool> qualified(8, true);
  qualified[3] = false;
  const auto paths = H::TaskGroups(p, p.tasks[0], qualified, 2);
  using Path = std::vector<std::string>;
  EXPECT_EQ(paths[0], Path{"g1"});
  EXPECT_EQ(paths[4], Path{"g1"});
  EXPECT_EQ(paths[5], Path{"g2"});
  EXPECT_EQ(paths[7], Path{"g2"});
  EXPECT_EQ(paths[6], Path{"g3"});  // a supplier without a pose
  EXPECT_EQ(paths[1], Path{"g3"});  // then the others, nearest first
  EXPECT_EQ(paths[2], Path{"g4"});
  EXPECT_EQ(paths[3], Path{"g4"});
  // Only the default structure is replaced: a team with groups keeps them.
  EXPECT_TRUE(H::UsesDefaultGroups(p, 6));
  p.robots[0].group = {"m"};
  EXPECT_FALSE(H::UsesDefaultGroups(p, 6));
}

TEST(HierarchicalOptimum, FallbackTakesTheDegreeNearestTheWindow) {
  // None inside [0.5, 1.5]: 1.7 is nearest (0.2 above), not 0.2 (0.3 below).
  EXPECT_EQ(H::SelectOptimalCoalition(WithDegrees({2.2, 1.7, 0.2}), 0.5, 1.5, 0, 0, nullptr), -1);
  EXPECT_EQ(H::SelectOptimalCoalition(WithDegrees({2.2, 1.7, 0.2}), 0.5, 1.5, 0, 0, nullptr, true), 1);
  EXPECT_EQ(H::SelectOptimalCoalition(WithDegrees({2.2, 0.4, 1.7}), 0.5, 1.5, 0, 0, nullptr, true), 1);
  // One inside wins over any nearer-looking outside one, wherever it comes.
  EXPECT_EQ(H::SelectOptimalCoalition(WithDegrees({1.6, 0.6}), 0.5, 1.5, 0, 0, nullptr, true), 1);
  std::vector<TraceEntry> trace;
  EXPECT_EQ(H::SelectOptimalCoalition(WithDegrees({2.0}), 0.5, 1.5, 0, 10, &trace, true), 0);
  ASSERT_EQ(trace.size(), 2u);
  EXPECT_EQ(trace[1].verdict, "selected");
  EXPECT_NE(trace[1].why.find("window_fallback"), std::string::npos);
}

// Device counts as dimensions: every robot with a bumper also has a camera,
// and one robot has neither (f_min = 0), so each pair of pushers has one
// camera too many: 2 / (1 + 0) * (1 - 2) = -2, degree 2 > sigma2. The
// convoy of scenarios/convoy_find_entity.yaml was refused the same way.
TEST(HierarchicalAllocate, EveryCapableCoalitionOverSuppliesTheWindowFallbackServesIt) {
  Problem p;
  p.space = testing::PusherSpace();
  for (const char* id : {"a", "b", "c"}) {
    p.robots.push_back(testing::DeviceRobot(
        p.space, id, {testing::Dev("bumper", {{"push", 10}}), testing::Dev("camera", {{"fov", 60}})}));
  }
  p.robots.push_back(testing::DeviceRobot(p.space, "bare", {}));
  Task t;
  t.id = "push";
  t.value = 10;
  t.needs = {{"", "bumper", 2, {}}, {"", "camera", 1, {}}};
  p.tasks = {t};
  const Result r = RunMethod("hierarchical", p, Tree());
  ASSERT_EQ(r.assignments.size(), 1u) << (r.unassigned.empty() ? "" : r.unassigned[0].reason);
  EXPECT_EQ(r.assignments[0].robots, (std::vector<int>{0, 1}));  // the least surplus, first found
  EXPECT_DOUBLE_EQ(r.assignments[0].score, 2.0);
  EXPECT_EQ(r.assignments[0].details.at("outside_window"), 1);
  // The paper's eq. 5: none within the window, the task stays unassigned.
  HierarchicalParams paper;
  paper.window_fallback = false;
  const Result strict = H().Allocate(p, paper);
  EXPECT_TRUE(strict.assignments.empty());
}

// A task whose stated needs ask for one bumper while its roles ask for two
// pushers, each with its own: the combinations with one bumper meet F(T) and
// the needs (degree 0, inside the window) but cannot play the roles; the
// coalition must be one that can (a, b and a camera).
TEST(HierarchicalAllocate, EffectiveCoalitionsCanPlayTheTasksRoles) {
  Problem p;
  p.space = testing::PusherSpace();
  for (const char* id : {"a", "b"}) p.robots.push_back(testing::DeviceRobot(p.space, id, {testing::Dev("bumper", {{"push", 10}})}));
  for (const char* id : {"c", "d", "e"}) p.robots.push_back(testing::DeviceRobot(p.space, id, {testing::Dev("camera", {{"fov", 60}})}));
  Task t;
  t.id = "push";
  t.value = 10;
  t.needs = {{"", "bumper", 1, {}}, {"", "camera", 1, {}}};
  t.roles = {Role{"pusher", 2, {{"", "bumper", 1, {}}}, {}}};
  p.tasks = {t};
  const Result r = RunMethod("hierarchical", p, Tree());
  ASSERT_EQ(r.assignments.size(), 1u) << (r.unassigned.empty() ? "" : r.unassigned[0].reason);
  EXPECT_EQ(r.assignments[0].robots, (std::vector<int>{0, 1, 2}));
  EXPECT_TRUE(BindRoles(p, 0, r.assignments[0].robots).ok);
  long long refused = -1;
  for (const TraceEntry& e : r.trace) {
    if (e.step == "Algorithm 1" && e.verdict == "summary") refused = std::stoll(e.why);
  }
  EXPECT_GT(refused, 0);  // {a, c}, {a, c, d}, ...: traced, never candidates
}

}  // namespace
}  // namespace coalesce::allocation
