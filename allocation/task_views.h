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
#include <optional>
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
// instances' first slots to different robots. A need it may derive through a
// teammate (InfoNeed::via_teammate) is a slot filled by a source device or a
// via device; BindRoles checks that a teammate has it. Source kinds the
// resource space does not declare join it (after the declared ones in rarity,
// no attributes) and the robots' resource vectors are derived again. Does
// nothing to a task that states requirements of its own (needs, requires or
// robot_requires: a paper's file says what its model needs), nor in the
// plain numeric form.
void DeriveNeedsFromRoles(Problem& problem, int task);

// Declares every kind `needs` name that the problem's resource space lacks
// (rarity after the declared ones, no attributes) and derives the robots'
// resource vectors again; a stated requirement vector gets zeros appended.
void DeclareNeededKinds(Problem& problem, const std::vector<Need>& needs);

// A task that is one robot's own (Zhang and Parker's per-robot tasks: F1
// localizes, F1 navigates; IQ-ASyMTRe makes that robot the executor) needs
// the robot among its members under every method: the task gets a need of
// kind "member:<id>" and the robot alone a marker device of that kind (no
// device of the world; it is never lost to a fault). Every method that
// counts devices by kind then picks the robot, and the common check
// (requirements.h) refuses a coalition without it.
inline constexpr const char* kMemberKindPrefix = "member:";
void RequireMember(Problem& problem, int task, int robot);

// Whether `need` is such a member need.
inline bool IsMemberNeed(const Need& need) { return need.kind.rfind(kMemberKindPrefix, 0) == 0; }

// The robot RequireMember made a member of `task`, or -1.
int RequiredMember(const Problem& problem, const Task& task);

// The needs and constraints DeriveNeedsFromRoles gives `task`, appended to
// `needs` and `constraints` (kinds as the roles name them, declared or not).
void RoleNeeds(const Task& task, std::vector<Need>* needs, std::vector<Constraint>* constraints);

// Whether robot `r` carries a device of one of `kinds`.
bool CarriesKind(const Robot& r, const std::vector<std::string>& kinds);

// Whether a task states needs, or a requirement vector with a value > 0.
bool StatesRequirements(const Task& task);

// The role of a coalition member that can play none of its task's roles.
inline constexpr const char* kSpareRole = "spare";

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
// beyond the instances play the first role they can, or none (role
// kSpareRole: a member a method such as Ren et al.'s adds for its own
// measure; the behavior leaves it standing). A task
// without roles binds every member to "". Exact (a bipartite matching of
// instances to members, in index order), deterministic. On failure `why`
// names the role and the first member that cannot play it, and why not.
RoleBinding BindRoles(const Problem& problem, int task, const std::vector<int>& robots);

// Why robot `member` of coalition `robots` cannot play `role`: "" when it
// can (the per-member test BindRoles matches with). An information need
// derived through a teammate (InfoNeed::via_teammate) asks for the member's
// own via device and another member with a source.
std::string WhyCannotPlay(const Problem& problem, int member, const std::vector<int>& robots,
                          const Role& role);

// For an exact method's cuts (optimal-ilp): when the task's own robot
// (RequiredMember) is in coalition `robots` and the only thing that keeps it
// from playing a role is a sighting chain it lacks (MembersWithInfo: no
// member it reaches by sightings has the information), the robots outside
// the coalition that those members see. Every coalition in which it plays a
// role holds one of them: its chain must leave the members it reaches. An
// empty list: no coalition lets it play a role. nullopt: the coalition
// fails (or passes) the binding for another reason, or the problem says
// nothing of sightings.
std::optional<std::vector<int>> ChainFrontier(const Problem& problem, int task,
                                              const std::vector<int>& robots);

// Per-method views
//
// What each coalition method reads of a task with roles (allocation/README.md,
// "One task, every method"). A task without roles is its own view: the
// papers' files are read exactly as before.

// The device form of a task for the methods whose papers count devices by
// kind (Chen et al.'s device needs and key resource, eq. 8; Ren et al.'s
// requirement vector is computed from it): the task's needs, or those
// RoleNeeds gives a task with roles that states no device needs (none, or
// only vectors: a summed bumper.force, which the common check still
// judges), with every need that
// admits alternative kinds (an information need: the box's pose from a
// fiducial, camera or laser) fixed to the declared kind most robots of the
// problem carry (ties: the first listed); a need no declared kind can fill
// is dropped with its slot's constraints (the role binding still checks
// it). A task without alternatives, and so every paper's file, is its own
// view. Every coalition meeting the view fills the task's needs.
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
