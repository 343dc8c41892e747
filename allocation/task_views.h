// One task declaration, every method's view of it. A task's type declares its
// roles once (model.h's Role, filled from behaviors/task_registry.h); each
// coalition method reads the part its paper models, derived here in one
// place (allocation/README.md, "One task, every method"):
//  - Chen et al. and Vig and Adams: device needs with CSP slots and
//    locational constraints (DeriveNeedsFromRoles), which every method's
//    feasibility check (requirements.h) reads as well;
//  - every method's answer: whether its coalition can play the roles
//    (BindRoles), the check a paper's model cannot express for itself.
#ifndef COALESCE_ALLOCATION_TASK_VIEWS_H_
#define COALESCE_ALLOCATION_TASK_VIEWS_H_

#include <map>
#include <string>
#include <vector>

#include "allocation/model.h"

namespace coalesce::allocation {

// The device needs of Chen et al. (eq. 8) and the CSP slots of Vig and Adams
// (section IV-B) for a task with roles and no needs of its own. Each role
// instance gets one slot per device it needs, named "<role><i>.<kind>"
// (1-based; a second device of a kind "<kind>2"), and one per information
// need it must perceive itself, named "<role><i>.<what>", filled by a device
// of any of the need's source kinds (Need::alternatives). A `same` constraint
// binds one instance's slots to one robot, a `different` constraint the
// instances' first slots to different robots. A need a teammate may supply
// (InfoNeed::via_teammate) gets no slot: BindRoles checks it. Source kinds the
// resource space does not declare join it (after the declared ones in rarity,
// no attributes) and the robots' resource vectors are derived again. Does
// nothing to a task that states requirements of its own (needs, requires or
// robot_requires: a paper's file says what its model needs), nor in the
// plain numeric form.
void DeriveNeedsFromRoles(Problem& problem, int task);

// Whether a task states needs, or a requirement vector with a value > 0.
bool StatesRequirements(const Task& task);

// A coalition's members bound to a task's role instances.
struct RoleBinding {
  bool ok = false;
  std::string why;                         // when !ok: the role nobody can play, and why
  std::map<int, std::string> role_of;      // robot index -> role name
};

// Binds coalition `robots` to task `task`'s roles (the CSP over roles): every
// role instance gets a different member that carries the role's devices and,
// for each information need, a device of one of its source kinds, or, where
// the need allows it, a teammate in the coalition that carries one (whether
// it sees this robot now is IQ-ASyMTRe's executability, not a role's). Members
// beyond the instances play the first role they can, or none (role "": a
// member a method such as Ren et al.'s adds for its own measure). A task
// without roles binds every member to "". Exact (a bipartite matching of
// instances to members, in index order), deterministic. On failure `why`
// names the role and the first member that cannot play it, and why not.
RoleBinding BindRoles(const Problem& problem, int task, const std::vector<int>& robots);

// Why robot `member` of coalition `robots` cannot play `role`: "" when it
// can (the per-member test BindRoles matches with).
std::string WhyCannotPlay(const Problem& problem, int member, const std::vector<int>& robots,
                          const Role& role);

}  // namespace coalesce::allocation

#endif  // COALESCE_ALLOCATION_TASK_VIEWS_H_
