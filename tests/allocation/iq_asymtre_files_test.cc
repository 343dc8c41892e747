// The iq-asymtre paper scenarios through the problem loader: the files in
// scenarios/papers/ are the source of truth, and this checks what their
// `expect:` entries cannot (the partial-order plan, every row's counts) on
// the instances the loader builds (GeometricVisibility or TableVisibility).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "allocation/method.h"
#include "allocation/requirements.h"
#include "behaviors/live/problem_loader.h"
#include "behaviors/live/run.h"

namespace coalesce::allocation {
namespace {

live::ProblemFile Load(const std::string& name) {
  return live::LoadProblemFile(std::string(COALESCE_SOURCE_DIR) + "/scenarios/papers/" + name);
}
const Assignment* Find(const Result& r, const Problem& p, const std::string& task) {
  for (const Assignment& a : r.assignments) {
    if (p.tasks[a.task].id == task) return &a;
  }
  return nullptr;
}

TEST(IqAsymtreFiles, Fig6Table2) {
  const live::ProblemFile f = Load("zhang_parker_fig6_table2.yaml");
  const Result r = RunMethod(f.method, f.problem, f.params);
  EXPECT_EQ(r.stats.feasible, 3825);  // Table II, Fig. 6: 3824 in the paper (see the file)
  EXPECT_EQ(r.stats.executable, 12);  // Table II, Fig. 6: Exec. 12
  EXPECT_EQ(r.stats.extra.at("tasks_enabled"), 4);  // Foll. Enab. 4/4
  Tree k3 = Tree::Map();
  k3.Set("k", Tree::Number(3));
  const Result n = RunMethod(f.method, f.problem, k3);
  EXPECT_EQ(n.stats.feasible, 192);   // Table II, Fig. 6: Feas. n.s.a 192
  EXPECT_EQ(n.stats.executable, 12);  // Table II, Fig. 6: Exec. n.s.a 12
}

TEST(IqAsymtreFiles, Table2Rows) {
  // Table II: {row, Foll. Enab., Exec., Exec. n.s.a}.
  const int rows[10][4] = {{1, 4, 33, 17}, {2, 3, 13, 9}, {3, 2, 3, 3}, {4, 2, 5, 3}, {5, 2, 6, 5},
                           {6, 1, 3, 3},   {7, 2, 15, 9}, {8, 4, 4, 4}, {9, 4, 11, 9}, {10, 4, 12, 11}};
  for (const auto& row : rows) {
    const live::ProblemFile f = Load("zhang_parker_table2_conf" + std::to_string(row[0]) + ".yaml");
    const Result r = RunMethod(f.method, f.problem, f.params);
    EXPECT_EQ(r.stats.extra.at("tasks_enabled"), row[1]) << row[0];
    EXPECT_EQ(r.stats.executable, row[2]) << row[0];
    EXPECT_EQ(r.stats.feasible, 3825) << row[0];
    Tree k3 = Tree::Map();
    k3.Set("k", Tree::Number(3));
    const Result n = RunMethod(f.method, f.problem, k3);
    EXPECT_EQ(n.stats.executable, row[3]) << row[0];
    EXPECT_EQ(n.stats.feasible, 192) << row[0];
  }
}

TEST(IqAsymtreFiles, Fig5Line) {
  const live::ProblemFile f = Load("zhang_parker_fig5_line.yaml");
  const Result r = RunMethod(f.method, f.problem, f.params);
  for (int n = 1; n <= 9; ++n) {
    const Assignment* a = Find(r, f.problem, "nav_line" + std::to_string(n));
    ASSERT_NE(a, nullptr) << n;
    EXPECT_EQ(static_cast<int>(a->robots.size()), n + 1) << n;   // Fig. 4: grand coalition
    EXPECT_NEAR(a->score, std::pow(0.75, n), 1e-12) << n;        // Fig. 5: 0.75^N
  }
}

TEST(IqAsymtreFiles, Fig8PlansFindEntity) {
  const live::ProblemFile f = Load("zhang_parker_fig8.yaml");
  const Result r = RunMethod(f.method, f.problem, f.params);
  const Problem& p = f.problem;
  ASSERT_EQ(r.assignments.size(), 2u);  // Fig. 8(b)
  ASSERT_EQ(r.plan.size(), 1u);         // Fig. 8(c)
  EXPECT_EQ(r.plan[0].type, "find-entity");
  ASSERT_EQ(r.plan[0].robots.size(), 1u);
  EXPECT_EQ(p.robots[r.plan[0].robots[0]].id, "F3");
  EXPECT_EQ(p.robots[r.plan[0].target].id, "L3");
  EXPECT_EQ(p.tasks[r.plan[0].enables].id, "nav_F3");
}

// Other papers' physics files under iq-asymtre, as `coalesce run --method
// iq-asymtre` reads them (roles attached, the other method's params not
// passed): Chen et al.'s tasks state device needs beyond their roles' (two
// cameras for the area search, whose pushers carry one), and both files'
// values (1) are no rewards in the schemas' cost units. Every task gets a
// coalition that meets it.
TEST(IqAsymtreFiles, OtherPapersRunFilesGetEveryTaskACoalitionThatMeetsIt) {
  for (const char* name : {"chen2011_section5_run.yaml", "ren2021_table1_run.yaml"}) {
    SCOPED_TRACE(name);
    const live::LoadedScenario s =
        live::LoadRunScenario(std::string(COALESCE_SOURCE_DIR) + "/scenarios/papers/" + name);
    const Problem& p = s.problem->problem;
    const Result r = RunMethod("iq-asymtre", p, Tree());
    for (const auto& u : r.unassigned) ADD_FAILURE() << p.tasks[u.task].id << ": " << u.reason;
    ASSERT_EQ(r.assignments.size(), p.tasks.size());
    for (const Assignment& a : r.assignments) {
      std::string why;
      EXPECT_TRUE(MeetsTask(p, a.task, a.robots, &why)) << p.tasks[a.task].id << ": " << why;
    }
  }
}

}  // namespace
}  // namespace coalesce::allocation
