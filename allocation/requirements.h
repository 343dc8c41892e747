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
//  (e) no member is busy;
//  and the coalition is not empty.
// On failure `why` (when given) says which condition failed first; on success
// `slots` (when given) receives one filling: slot name -> robot index, for the
// needs that have a slot name.
bool MeetsTask(const Problem& problem, int task, const std::vector<int>& robots,
               std::string* why = nullptr, std::map<std::string, int>* slots = nullptr);

// Whether a device satisfies a need's kind and `min` attributes (eq. 8).
bool DeviceFillsNeed(const Device& device, const Need& need);

}  // namespace coalesce::allocation

#endif  // COALESCE_ALLOCATION_REQUIREMENTS_H_
