// Section V of Chen, Yan, Chen, Sun through the problem loader: the scenario
// file scenarios/papers/chen2011_section5.yaml, loaded as `coalesce allocate`
// loads it, gives the published allocation by both methods, every coalition
// meets its task by the common checker, and every `expect:` entry passes.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "allocation/method.h"
#include "allocation/requirements.h"
#include "behaviors/live/problem_loader.h"
#include "tools/cli/app.h"

namespace coalesce::allocation {
namespace {

constexpr const char* kFile = "scenarios/papers/chen2011_section5.yaml";

std::vector<std::string> Names(const Problem& p, const std::vector<int>& robots) {
  std::vector<std::string> out;
  for (int r : robots) out.push_back(p.robots[r].id);
  return out;
}

struct Expected {
  const char* task;
  std::vector<std::string> robots;
  const char* leader;
  double utility;  // eq. 9-11 on the file's values (the paper's in the comment)
};

void CheckPublished(const Problem& p, const Result& r, const std::vector<Expected>& expected) {
  ASSERT_EQ(r.assignments.size(), expected.size());
  for (const Expected& e : expected) {
    SCOPED_TRACE(e.task);
    const int t = p.TaskIndex(e.task);
    const Assignment* a = nullptr;
    for (const Assignment& x : r.assignments) {
      if (x.task == t) a = &x;
    }
    ASSERT_NE(a, nullptr);
    EXPECT_EQ(Names(p, a->robots), e.robots);
    EXPECT_EQ(p.robots[a->leader].id, e.leader);
    EXPECT_NEAR(a->score, e.utility, 5e-5);
    std::string why;
    EXPECT_TRUE(MeetsTask(p, t, a->robots, &why)) << why;
  }
}

// Section V, "The simulation results are summarized as follows": t1 -> SC_8
// (u 1.48), t2 -> SC_5 (u 0.7), t3 -> SC_2 (u 2.44).
const std::vector<Expected> kPublished = {{"t1", {"r1", "r7", "r8"}, "r8", 1.47854},
                                          {"t2", {"r5", "r9"}, "r5", 0.69152},
                                          {"t3", {"r2", "r3", "r4", "r6"}, "r2", 2.44070}};

TEST(Section5Loader, LeaderFollowerGivesThePublishedAllocation) {
  const live::ProblemFile file = live::LoadProblemFile(kFile);
  ASSERT_EQ(file.method, "leader-follower");
  ASSERT_EQ(file.problem.robots.size(), 10u);
  CheckPublished(file.problem, RunMethod(file.method, file.problem, file.params), kPublished);
}

TEST(Section5Loader, Exhaustive15GivesTheSameAllocation) {
  // Section V: "these results are the same as the results of the
  // leader-follower coalition method".
  const live::ProblemFile file = live::LoadProblemFile(kFile);
  CheckPublished(file.problem, RunMethod("exhaustive-15", file.problem, file.params), kPublished);
}

TEST(Section5Loader, EveryExpectationPassesThroughTheCommandLine) {
  std::ostringstream out, err;
  cli::Io io{out, err};
  EXPECT_EQ(cli::AllocateCommand({kFile}, io), cli::kExitOk) << out.str() << err.str();
  EXPECT_NE(out.str().find("all 16 expectation(s) passed"), std::string::npos) << out.str();
}

// Ren et al.'s T1 is a requirement vector only (the plain numeric form):
// leader-follower and exhaustive-15 refused it ("task has no device needs,
// so no key resource (A.1)"); read through its dimensions, both serve it
// with a coalition that meets it.
TEST(Ren2021Loader, VectorOnlyTaskIsServedByChenEtAl) {
  const live::ProblemFile file = live::LoadProblemFile("scenarios/papers/ren2021_table1_t1.yaml");
  for (const char* method : {"leader-follower", "exhaustive-15"}) {
    SCOPED_TRACE(method);
    const Result r = RunMethod(method, file.problem, Tree());
    ASSERT_EQ(r.assignments.size(), 1u) << (r.unassigned.empty() ? "" : r.unassigned[0].reason);
    std::string why;
    EXPECT_TRUE(MeetsTask(file.problem, r.assignments[0].task, r.assignments[0].robots, &why)) << why;
  }
}

}  // namespace
}  // namespace coalesce::allocation
