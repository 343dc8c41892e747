// One task declaration, every method's view of it. A task's type declares its
// roles once (model.h's Role, filled from behaviors/task_registry.h); each
// coalition method reads the part its paper models, derived here in one
// place (allocation/README.md, "One task, every method"):
//  - Chen et al. and Vig and Adams: device needs with CSP slots and
//    locational constraints (DeriveNeedsFromRoles);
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
// (section IV-B) for a task with roles and no needs of its own: one slot per
// device of each role instance, named "<role><i>" (1-based) when the role
// needs one device and "<role><i>.<kind><j>" otherwise; a `same` constraint
// over one instance's slots and a `different` constraint over the first slot
// of every instance. A role that needs no device gets no slot (it is checked
// by BindRoles only). Does nothing to a task that states needs.
void DeriveNeedsFromRoles(Task& task);

// A coalition's members bound to a task's role instances.
struct RoleBinding {
  bool ok = false;
  std::string why;                         // when !ok: the role nobody can play, and why
  std::map<int, std::string> role_of;      // robot index -> role name
};

// Binds coalition `robots` to task `task`'s roles (the CSP over roles): every
// role instance gets a different member that carries the role's devices and,
// for each information need, a working device of one of its source kinds (or,
// when the need allows it, a teammate that carries one and sees this robot:
// problem.visibility, or poses within the device's range when the problem has
// no visibility). Members beyond the instances are bound as further instances
// of the first role they can play, and a member that can play none as a
// spare (role ""; methods such as Ren et al.'s may add members a paper's
// model values). A task without roles binds every member to "". Exact
// (backtracking over members in index order), deterministic.
RoleBinding BindRoles(const Problem& problem, int task, const std::vector<int>& robots);

}  // namespace coalesce::allocation

#endif  // COALESCE_ALLOCATION_TASK_VIEWS_H_
