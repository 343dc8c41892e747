// The contract every registered method keeps, on seeded random instances:
// each coalition meets its task (MeetsTask), no robot serves two coalitions,
// busy robots are never used, no task is served twice, indices are valid,
// results are deterministic, and no method beats `optimal` or `optimal-ilp`,
// which agree with each other.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <set>

#include "allocation/instances.h"
#include "allocation/method.h"
#include "allocation/requirements.h"

namespace coalesce::allocation {
namespace {

constexpr int kInstances = 60;  // 40 with needs stated by hand, 20 declared by roles

std::vector<std::string> MethodNames() {
  std::vector<std::string> names;
  for (const MethodInfo* m : Registry::Global().List()) names.push_back(m->name);
  return names;
}

Problem Instance(int i) {
  InstanceOptions o;
  o.robots = 6 + i % 4;  // 6..9 robots: optimal stays exact and fast
  o.tasks = 2 + i % 3;
  o.device_form = i % 3 != 2;
  o.busy_fraction = 0.15;
  if (i >= 40) {
    // Tasks declared by roles (issue 9): every method reads them in its view.
    o.device_form = true;
    o.roles = true;
  }
  return RandomInstance(o, 5000 + i);
}

// A task whose meaning is the method's own (e.g. IQ-ASyMTRe motor schemas)
// carries no needs and no requirement vectors; only those skip MeetsTask.
bool HasRequirements(const Task& t) {
  if (!t.needs.empty()) return true;
  for (double v : t.coalition_requires) {
    if (v > 0) return true;
  }
  for (double v : t.robot_requires) {
    if (v > 0) return true;
  }
  return false;
}

size_t RobotsUsed(const Result& r) {
  size_t n = 0;
  for (const Assignment& a : r.assignments) n += a.robots.size();
  return n;
}

class MethodContractTest : public ::testing::TestWithParam<std::string> {};

TEST_P(MethodContractTest, KeepsTheContractOnRandomInstances) {
  const std::string method = GetParam();
  int assignments = 0;
  int refused = 0;
  std::string first_refusal;
  for (int i = 0; i < kInstances; ++i) {
    SCOPED_TRACE("instance " + std::to_string(i));
    const Problem p = Instance(i);
    const int n = static_cast<int>(p.robots.size());
    const int m = static_cast<int>(p.tasks.size());
    Result r;
    // A method may refuse a problem form it does not model (InputError, e.g.
    // a method of device needs on the plain form); anything else is a defect.
    try {
      r = RunMethod(method, p, Tree());
    } catch (const InputError& e) {
      if (refused++ == 0) first_refusal = e.what();
      continue;
    } catch (const std::exception& e) {
      FAIL() << "threw " << e.what();
    }
    std::set<int> robots_used, tasks_served;
    for (const Assignment& a : r.assignments) {
      ASSERT_GE(a.task, 0);
      ASSERT_LT(a.task, m);
      EXPECT_TRUE(tasks_served.insert(a.task).second) << "task served twice";
      EXPECT_FALSE(a.robots.empty());
      EXPECT_TRUE(std::is_sorted(a.robots.begin(), a.robots.end()));
      for (int x : a.robots) {
        ASSERT_GE(x, 0);
        ASSERT_LT(x, n);
        EXPECT_FALSE(p.robots[x].busy) << "busy robot " << p.robots[x].id << " used";
        EXPECT_TRUE(robots_used.insert(x).second) << "robot in two coalitions";
      }
      if (a.leader >= 0) {
        EXPECT_TRUE(std::binary_search(a.robots.begin(), a.robots.end(), a.leader));
      }
      for (const auto& [slot, x] : a.slots) {
        EXPECT_TRUE(std::binary_search(a.robots.begin(), a.robots.end(), x)) << slot;
      }
      if (HasRequirements(p.tasks[a.task])) {
        std::string why;
        EXPECT_TRUE(MeetsTask(p, a.task, a.robots, &why))
            << p.tasks[a.task].id << ": " << why;
      }
      ++assignments;
    }
    // RunMethod's bookkeeping: every task either served or explained.
    EXPECT_EQ(r.assignments.size() + r.unassigned.size(), static_cast<size_t>(m));
    EXPECT_EQ(robots_used.size() + r.idle.size(), static_cast<size_t>(n));

    const Result again = RunMethod(method, p, Tree());
    ASSERT_EQ(again.assignments.size(), r.assignments.size()) << "not deterministic";
    for (size_t k = 0; k < r.assignments.size(); ++k) {
      EXPECT_EQ(again.assignments[k].task, r.assignments[k].task);
      EXPECT_EQ(again.assignments[k].robots, r.assignments[k].robots);
      EXPECT_EQ(again.assignments[k].leader, r.assignments[k].leader);
      EXPECT_EQ(again.assignments[k].score, r.assignments[k].score);
    }

    const Result best = RunMethod("optimal", p, Tree());
    ASSERT_EQ(best.stats.extra.at("proven_optimal"), 1);
    EXPECT_LE(TotalValue(p, r), TotalValue(p, best) + 1e-9) << "beat the optimum";
    // The integer programme proves the same optimum: nothing beats it either,
    // and it equals the branch and bound in value and in robots used (both
    // break ties towards fewer robots).
    const Result ilp = RunMethod("optimal-ilp", p, Tree());
    ASSERT_EQ(ilp.stats.extra.at("proven_optimal"), 1);
    EXPECT_LE(TotalValue(p, r), TotalValue(p, ilp) + 1e-9) << "beat the ILP optimum";
    EXPECT_NEAR(TotalValue(p, ilp), TotalValue(p, best), 1e-9);
    EXPECT_EQ(RobotsUsed(ilp), RobotsUsed(best));
  }
  if (refused > 0) {
    std::cout << "[ NOTE     ] " << method << " refused " << refused << " of " << kInstances
              << " instances, first: " << first_refusal << "\n";
  }
  EXPECT_LE(refused, kInstances / 2) << "refused most instances; first: " << first_refusal;
  // The instances are not vacuous for the exact method itself.
  if (method == "optimal") {
    EXPECT_GE(assignments, kInstances);
  }
}

// A robot out of a task's reach (Task::out_of_reach: the live loop's static
// map gives it no way to the task's place) is never in that task's
// coalition: every robot a method chose is put out of its task's reach, and
// the method's next answer uses none of them there.
TEST_P(MethodContractTest, NeverSendsARobotWhereItCannotGo) {
  const std::string method = GetParam();
  int rechecked = 0;
  for (int i = 0; i < kInstances; ++i) {
    SCOPED_TRACE("instance " + std::to_string(i));
    Problem p = Instance(i);
    Result first;
    try {
      first = RunMethod(method, p, Tree());
    } catch (const InputError&) {
      continue;  // a form the method does not model (the test above)
    }
    for (const Assignment& a : first.assignments) p.tasks[a.task].out_of_reach = a.robots;  // sorted
    const Result next = RunMethod(method, p, Tree());
    for (const Assignment& a : next.assignments) {
      for (int x : a.robots) {
        EXPECT_TRUE(p.tasks[a.task].Reaches(x)) << p.tasks[a.task].id << ": " << p.robots[x].id;
      }
      ++rechecked;
    }
  }
  EXPECT_GT(rechecked, 0) << "no task could be served without its first coalition";
}

INSTANTIATE_TEST_SUITE_P(AllMethods, MethodContractTest, ::testing::ValuesIn(MethodNames()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string s = info.param;
                           for (char& c : s) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return s;
                         });

}  // namespace
}  // namespace coalesce::allocation
