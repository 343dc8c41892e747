// The common, method-independent feasibility check: every method's coalitions
// are judged by MeetsTask, and `optimal` searches over exactly the coalitions
// it accepts. A checker, not a solver: it decides one (task, coalition) pair.
#ifndef COALESCE_ALLOCATION_REQUIREMENTS_H_
#define COALESCE_ALLOCATION_REQUIREMENTS_H_

#include <map>
#include <string>
#include <vector>

#include "allocation/model.h"

namespace coalesce::allocation {

// Combines the members' resource vectors per dimension by the dimension's
// rule (Ren et al., eq. 3-4): sum, max or min over the members. An empty
// coalition gives all zeros. `robots` are indices into problem.robots.
std::vector<double> CombineResources(const Problem& problem, const std::vector<int>& robots);

// Whether coalition `robots` (indices, any order, no duplicates) can serve
// task `task`:
//  (a) the needs: a need of count n is n device slots; one device fills at
//      most one slot; a device fills a slot when its kind matches and every
//      `min` attribute is met (Chen et al., eq. 8); the locational constraints
//      hold: `same` slots are filled by one robot, `different` slots by
//      pairwise different robots (Vig and Adams, section IV-B); decided by an
//      exact backtracking search;
//  (b) the coalition-level vector: CombineResources >= coalition_requires in
//      every dimension with a requirement > 0;
//  (c) every member meets robot_requires;
//  (d) the coalition has at most max_size members (when max_size > 0);
//  (e) no member is busy or out of the task's reach (Task::out_of_reach);
//  and the coalition is not empty.
// On failure `why` (when given) says which condition failed first; on success
// `slots` (when given) receives one filling: slot name -> robot index, for the
// needs that have a slot name.
bool MeetsTask(const Problem& problem, int task, const std::vector<int>& robots,
               std::string* why = nullptr, std::map<std::string, int>* slots = nullptr);

// Whether a device satisfies a need's kind and `min` attributes (eq. 8).
bool DeviceFillsNeed(const Device& device, const Need& need);

// MeetsTask's yes/no answer for many coalitions of one task, without its
// per-call allocations: which device of which robot fills which need is
// decided once (DeviceFillsNeed), and the slot search runs on reused arrays.
// Methods that test hundreds of thousands of coalitions (Ren et al.'s Com,
// the set-packing enumeration of optimal-ilp) use it; every answer equals
// MeetsTask(problem, task, robots) (tests/allocation/requirements_test.cc
// compares them on random coalitions). Holds references to `problem`.
class TaskChecker {
 public:
  TaskChecker(const Problem& problem, int task);
  // Same conditions, same comparisons, as MeetsTask (robots: valid indices
  // in any order). `combined`, when given, must be CombineResources(problem,
  // robots) (a caller that builds it incrementally in the same order passes
  // it to save the recomputation).
  bool Meets(const std::vector<int>& robots, const std::vector<double>* combined = nullptr) const;

 private:
  struct SlotSpec {
    int need = 0;
    bool named = false;
  };
  bool MeetsNeeds(const std::vector<int>& robots) const;
  bool Fill(size_t k) const;
  bool Consistent() const;

  const Problem& problem_;
  const Task& task_;
  int n_needs_ = 0;
  std::vector<SlotSpec> slots_;                 // per need, `count` copies, adjacent
  std::vector<std::vector<int>> constraint_slots_;  // slot indices per constraint
  std::vector<bool> constraint_same_;
  std::vector<int> fill_begin_;  // per (robot, need): range into fill_devices_
  std::vector<int> fill_devices_;
  // Search state, reused between calls.
  mutable std::vector<std::vector<std::pair<int, int>>> candidates_;  // per need
  mutable std::vector<int> order_, filler_, device_;
  mutable std::vector<std::pair<int, int>> used_;  // device per slot, (-1, -1): open
  mutable std::vector<int> sorted_;
  mutable std::vector<double> have_;
};

}  // namespace coalesce::allocation

#endif  // COALESCE_ALLOCATION_REQUIREMENTS_H_
