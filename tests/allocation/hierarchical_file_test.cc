// The Table I scenario files of Ren et al. through the problem loader: the
// loaded problems equal the C++ mirror (ren2021_table1.h) and the method on
// them reproduces section IV-A (see the files' comments for each number).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "allocation/hierarchical.h"
#include "allocation/method.h"
#include "allocation/task_views.h"
#include "behaviors/live/problem_loader.h"
#include "behaviors/live/run.h"
#include "tests/allocation/ren2021_table1.h"

namespace coalesce::allocation {
namespace {

std::vector<int> Indices(const Problem& p, const std::vector<std::string>& ids) {
  std::vector<int> out;
  for (const auto& id : ids) out.push_back(p.RobotIndex(id));
  return out;
}

void ExpectMirrors(const Problem& loaded, const Problem& mirror) {
  ASSERT_EQ(loaded.space.dimensions.size(), mirror.space.dimensions.size());
  for (size_t k = 0; k < mirror.space.dimensions.size(); ++k) {
    EXPECT_EQ(loaded.space.dimensions[k].name, mirror.space.dimensions[k].name);
    EXPECT_EQ(loaded.space.dimensions[k].combine, mirror.space.dimensions[k].combine);
  }
  ASSERT_EQ(loaded.robots.size(), mirror.robots.size());
  for (size_t r = 0; r < mirror.robots.size(); ++r) {
    EXPECT_EQ(loaded.robots[r].id, mirror.robots[r].id);
    EXPECT_EQ(loaded.robots[r].group, mirror.robots[r].group);
    EXPECT_EQ(loaded.robots[r].resources, mirror.robots[r].resources) << mirror.robots[r].id;
    EXPECT_EQ(loaded.robots[r].busy, mirror.robots[r].busy) << mirror.robots[r].id;
  }
  ASSERT_EQ(loaded.tasks.size(), mirror.tasks.size());
  for (size_t t = 0; t < mirror.tasks.size(); ++t) {
    EXPECT_EQ(loaded.tasks[t].coalition_requires, mirror.tasks[t].coalition_requires);
    EXPECT_EQ(loaded.tasks[t].robot_requires, mirror.tasks[t].robot_requires);
  }
}

TEST(Ren2021Files, T1FileMirrorsTableIAndReproducesSectionIVA) {
  const live::ProblemFile f = live::LoadProblemFile("scenarios/papers/ren2021_table1_t1.yaml");
  Problem mirror = TableIProblem();
  mirror.tasks = {TaskT1()};
  ExpectMirrors(f.problem, mirror);
  ASSERT_EQ(f.method, "hierarchical");
  const Result r = RunMethod(f.method, f.problem, f.params);
  EXPECT_EQ(r.stats.feasible, 60);  // section IV-A: 60 effective coalitions
  ASSERT_EQ(r.assignments.size(), 1u);
  EXPECT_EQ(r.assignments[0].robots, Indices(f.problem, {"R8", "R9", "R10"}));  // no. 26
  EXPECT_EQ(r.assignments[0].details.at("candidate_no"), 26);
  EXPECT_NEAR(r.assignments[0].score, 1.496297, 5e-7);  // section IV-A: 1.496297
}

TEST(Ren2021Files, T2FileMirrorsTableIAndReproducesSectionIVA) {
  const live::ProblemFile f = live::LoadProblemFile("scenarios/papers/ren2021_table1_t2.yaml");
  Problem mirror = TableIProblem();
  for (const char* id : {"R8", "R9", "R10"}) mirror.robots[mirror.RobotIndex(id)].busy = true;
  mirror.tasks = {TaskT2()};
  ExpectMirrors(f.problem, mirror);
  const Result r = RunMethod(f.method, f.problem, f.params);
  EXPECT_EQ(r.stats.feasible, 8);  // paper: seven (7 of our 8 inside [sigma1, sigma2])
  ASSERT_EQ(r.assignments.size(), 1u);
  EXPECT_EQ(r.assignments[0].robots, Indices(f.problem, {"R11", "R12", "R15"}));
  EXPECT_EQ(r.assignments[0].details.at("candidate_no"), 5);  // section IV-A: no. 5
  EXPECT_NEAR(r.assignments[0].score, 1.448571, 5e-7);        // paper 1.462313 (s7 range)
}

// Issue 9's scenarios under the method with its defaults (start poses, no
// reach: the live rounds also screen the robots shut in rooms).

const Assignment* Of(const Problem& p, const Result& r, const std::string& task) {
  for (const Assignment& a : r.assignments) {
    if (p.tasks[a.task].id == task) return &a;
  }
  return nullptr;
}

std::string Reasons(const Result& r) {
  std::string out;
  for (const Unassigned& u : r.unassigned) out += u.reason + "; ";
  return out;
}

// Vig and Adams' Table III hall: each crate's and post's nearest robots (the
// file's own coalitions), where the fixed spatial groups cut r3 from r4 and
// sent the later tasks' coalitions across the hall.
TEST(HierarchicalScenarios, TableIIIReading1TakesEachTasksNearestCoalition) {
  const live::LoadedScenario s = live::LoadRunScenario("scenarios/papers/vig_adams_table3_reading1_run.yaml");
  const Problem& p = s.problem->problem;
  const Result r = RunMethod("hierarchical", p, Tree());
  const std::vector<std::pair<std::string, std::vector<std::string>>> want = {
      {"box1", {"r1", "r2"}},   {"box2", {"r3", "r4"}},   {"box3", {"r5", "r6"}},
      {"box4", {"r7", "r8"}},   {"forage1", {"r15", "r16", "r17", "r18"}},
      {"sentry1", {"r9", "r10"}}, {"sentry2", {"r11", "r12"}}};
  for (const auto& [task, robots] : want) {
    const Assignment* a = Of(p, r, task);
    ASSERT_NE(a, nullptr) << task << ": " << Reasons(r);
    EXPECT_EQ(a->robots, Indices(p, robots)) << task;
  }
}

// The convoy's every three-robot coalition carries a fiducial more than the
// roles use (degree 2 > sigma2); the least over-supplied one leads from the
// nearest leader.
TEST(HierarchicalScenarios, ConvoyIsServedThoughEveryCoalitionOverSupplies) {
  const live::LoadedScenario s = live::LoadRunScenario("scenarios/convoy_find_entity.yaml");
  const Problem& p = s.problem->problem;
  const Result r = RunMethod("hierarchical", p, Tree());
  const Assignment* a = Of(p, r, "convoy");
  ASSERT_NE(a, nullptr) << Reasons(r);
  EXPECT_EQ(a->robots, Indices(p, {"F2", "F1", "L1"}));
  EXPECT_EQ(a->details.at("outside_window"), 1);
}

// Chen et al.'s t3 states one bumper; box_push's roles ask for two pushers.
TEST(HierarchicalScenarios, Chen2011T3GetsACoalitionThatCanPlayItsRoles) {
  const live::LoadedScenario s = live::LoadRunScenario("scenarios/papers/chen2011_section5_run.yaml");
  const Problem& p = s.problem->problem;
  const Result r = RunMethod("hierarchical", p, Tree());
  const Assignment* a = Of(p, r, "t3");
  ASSERT_NE(a, nullptr) << Reasons(r);
  EXPECT_TRUE(BindRoles(p, a->task, a->robots).ok);
}

}  // namespace
}  // namespace coalesce::allocation
