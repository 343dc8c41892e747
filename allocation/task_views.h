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

// Per-method views
//
// What each coalition method reads of a task with roles (allocation/README.md,
// "One task, every method"). A task without roles is its own view: the
// papers' files are read exactly as before.

// The device form of a task (Chen et al.'s device needs and key resource,
// eq. 8; Ren et al.'s requirement vector is computed from it): the task's
// needs (as DeriveNeedsFromRoles gives them; derived the same way here when a
// task with roles states none) plus, for each role instance and each
// information need the instance must perceive itself (not via_teammate), one
// device slot "<role><i>.<what>" of one of its source kinds. Neither paper
// models alternative kinds, so the view takes the source kind that most
// robots of the problem carry (ties: the first listed). The instance's slots
// get a `same` constraint and the first slots of all instances one
// `different` constraint. Every coalition meeting the view meets the task.
Task DeviceView(const Problem& problem, const Task& task);

// Whether any task of `problem` has roles.
bool HasRoleTasks(const Problem& problem);

// `problem` with every task replaced by its DeviceView (a copy; indices unchanged).
Problem WithDeviceViews(const Problem& problem);

// Ren et al.'s requirement vector F(T) (eq. 1-2) in the problem's dimensions:
// the task's coalition `requires`, raised to the device counts its needs ask
// for (dimension "<kind>"). Attribute minimums stay with the needs check
// (MeetsTask on every candidate): as dimensions of F(T) they made Algorithm
// 1's manager pruning fail whole groups and fall back to combining their
// parents' robots (180 robots: 68 ms -> 1.02 s in `coalesce bench allocation`).
std::vector<double> RenRequirement(const Problem& problem, const Task& task);

// Zhang and Parker's view of one role instance: an executor whose motor
// schema requires the role's information (section III-A): its own global
// position F_G(self)@self from one of `own_pose_sources` on itself, or, when
// `own_pose_via_teammate`, through a teammate that perceives it
// (F_G(self) <= F_G(X) + F_R(self, X), the recursion of the solution space),
// and every other information need perceived by itself from one of its
// source kinds. The executor also carries the role's device needs.
struct IqExecutorView {
  std::string role;
  int instance = 1;                          // 1-based within the role
  std::vector<Need> needs;                   // per robot, as Role::needs
  std::vector<std::string> own_pose_sources;  // empty: the role needs no own pose
  bool own_pose_via_teammate = false;
  std::vector<InfoNeed> perceived;           // the other information needs
};

// One executor view per role instance, roles in order, instances 1..count.
std::vector<IqExecutorView> IqExecutorViews(const Task& task);

// Whether robot `robot` can be the executor of `view` by itself: it carries
// the view's device needs (DeviceFillsNeed, distinct devices) and a device of
// a source kind for every perceived need. "" when it can, else why not.
std::string IqExecutorShortfall(const Robot& robot, const IqExecutorView& view);

}  // namespace coalesce::allocation

#endif  // COALESCE_ALLOCATION_TASK_VIEWS_H_
