// The allocation problem: one snapshot of a team and its tasks, as every
// coalition method sees it. Plain structs; the loader (behaviors/live) or the live
// task manager (behaviors/) fills them, ValidateProblem checks them, and the
// methods only read them. Nothing here knows about physics engines.
#ifndef COALESCE_ALLOCATION_MODEL_H_
#define COALESCE_ALLOCATION_MODEL_H_

#include <algorithm>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "allocation/device_attributes.h"
#include "allocation/tree.h"

namespace coalesce::allocation {

// How the values of one resource dimension combine over a coalition
// (Ren et al., eq. 3-4): capacities add, ranges take the best, tolerances the worst.
enum class Combine { kSum, kMax, kMin };

// One numeric attribute of a device kind (Chen et al.'s functional element
// (p_l)_k, eq. 1): `max` normalises robot values into [0, 1].
struct AttributeSpec {
  std::string name;
  double max = 1;
  Combine combine = Combine::kSum;
};

// A device kind in the resource space. Rarity 1 is the rarest, most expensive
// kind (Chen et al.'s key resource comes first).
struct ResourceKind {
  std::string name;
  int rarity = 1;
  std::vector<AttributeSpec> attributes;
};

// The resource space. Every robot and task is expressed in its dimensions:
// in the device form each kind K gives a count dimension "K" (combine sum) and
// one dimension "K.attr" per attribute; in the plain numeric form the
// dimensions are the declared resource names.
struct ResourceSpace {
  std::vector<ResourceKind> kinds;  // device form; sorted by rarity, then name
  struct Dimension {
    std::string name;
    Combine combine = Combine::kSum;
    double max = 0;                 // 0: no normalisation maximum declared
  };
  std::vector<Dimension> dimensions;  // both forms; filled by FinishResourceSpace

  int KindIndex(const std::string& kind) const;       // -1 when undeclared
  int DimensionIndex(const std::string& name) const;  // -1 when undeclared
};

struct Device {
  std::string kind;
  std::string name;                        // unique on its robot
  std::map<std::string, double> attributes;  // every attribute of the kind (device_attributes.h)
  // An attribute of the kind, which the loader resolved: missing is a bug, not 0.
  double Attr(const std::string& key) const { return RequireAttribute(attributes, kind, name, key); }
  // A resource amount the resource space names (lift, push, a declared
  // kind's own): a device that does not state one offers none.
  double Amount(const std::string& key) const {
    auto it = attributes.find(key);
    return it == attributes.end() ? 0.0 : it->second;
  }
};

struct Position {
  double x = 0;
  double y = 0;
  double theta = 0;  // rad
};

struct Robot {
  std::string id;
  std::string type;                 // robot class (Vig and Adams, section IV-D)
  std::vector<Device> devices;      // device form; working devices only
  std::vector<double> resources;    // one value per ResourceSpace dimension
  std::vector<std::string> group;   // manager path, top manager first (Ren et al.)
  bool busy = false;                // serving a task already: never allocated
  std::optional<Position> pose;     // world frame, metres
};

// A device requirement: `count` devices of `kind`, each with at least `min`
// of the named attributes (Chen et al. eq. 8). A need with a slot name is a
// CSP variable of Vig and Adams (count must then be 1).
struct Need {
  std::string slot;
  std::string kind;
  int count = 1;
  std::map<std::string, double> min;
  double weight = 1;                // Chen et al.'s lambda_{j,k}, eq. 11
  // Further kinds any one of which fills it as well (an information need
  // derived from a role: the box's pose from a fiducial, camera or laser).
  // A method whose paper counts devices by kind reads `kind` alone.
  std::vector<std::string> alternatives{};  // {}: aggregate initializers may leave it out
  bool Accepts(const std::string& device_kind) const {
    if (device_kind == kind) return true;
    for (const std::string& k : alternatives) {
      if (k == device_kind) return true;
    }
    return false;
  }
};

// A locational constraint over slots (Vig and Adams, section IV-B): the named
// slots must be filled by the same robot, or by pairwise different robots.
struct Constraint {
  enum class Kind { kSame, kDifferent };
  Kind kind = Kind::kDifferent;
  std::vector<std::string> slots;
};

// What a robot playing a role must know to act (Zhang and Parker's
// information requirements, section III-A) and the device kinds any one of
// which perceives it: the box's pose relative to the pusher from a fiducial,
// camera or laser; its own pose from gps or odometry. `via_teammate`: device
// kinds of the robot's own with which it may instead derive it through a
// teammate that has it: a follower whose fiducial sensor sees a localized
// teammate, whose pose it hears (F_G(self) <= F_G(X) + F_R(self, X), the
// chain navigate.cc runs); empty: from its own sources only.
struct InfoNeed {
  std::string what;                       // own_pose | target_pose | entity_pose
  std::vector<std::string> sources;       // device kinds; any one suffices
  std::vector<std::string> via_teammate;  // its device kinds that perceive a teammate having it
};

// One role of a task, as its type declares it (behaviors/task_registry.h)
// with the count resolved from the task's numbers: `count` robots, pairwise
// different and different from every other role's robots, each carrying the
// role's devices (`needs`, per robot: a need of count 2 is two such devices
// on that one robot; slot names unused) and information (`info`). A count of
// 0 declares a role that only members beyond the counted ones play (box
// push's watcher; navigate's followers unless the task asks for some).
struct Role {
  std::string name;                  // pusher, leader, follower, forager, guard, seeker
  int count = 1;
  std::vector<Need> needs;
  std::vector<InfoNeed> info;
};

struct Task {
  std::string id;
  std::string type;                 // navigate, box_push, forage, sentry, ... or "" (pure allocation)
  double value = 0;                 // value or reward, >= 0
  double priority = 0;              // higher first
  double arrival = 0;               // s, simulated time it is announced
  std::optional<Position> place;
  std::vector<Need> needs;
  std::vector<Constraint> constraints;
  std::vector<double> coalition_requires;       // coalition-level vector, per dimension (0: none)
  std::vector<double> robot_requires;  // every member must have at least this (Ren et al.)
  int max_size = 0;                 // 0: unbounded
  // The roles its type declares (empty: a task stated by needs only, as in
  // allocation-only files). Roles are what a coalition must be able to play
  // (BindRoles, task_views.h); the needs, CSP slots, requirement vector and
  // IQ-ASyMTRe schemas each method reads are derived from them there.
  std::vector<Role> roles{};
  Tree params;                      // method-specific task data (a map or null)
  // Robots (indices into Problem::robots, ascending) with no way to the
  // task's place on the static map (a closed room: the live loop's
  // behaviors::Regions): never members of its coalition, as busy robots are
  // never members of any. Empty in allocation-only files.
  std::vector<int> out_of_reach{};
  bool Reaches(int robot) const {
    return !std::binary_search(out_of_reach.begin(), out_of_reach.end(), robot);
  }
};

// What a robot's device perceives of another robot now.
struct Sighting {
  double range = 0;          // m
  double bearing = 0;        // rad, in the observer's sensor frame
  double relative_heading = 0;  // rad
  double quality = 0;        // information quality in [0, 1]
};

// The visibility query: whether device `device` (index into
// robots[observer].devices) of robot `observer` perceives robot `target` now,
// within range and field of view and unoccluded. The live loop answers it from
// the simulated sensors; allocation-only files answer it from poses (no
// occlusion) or from an explicit table.
class Visibility {
 public:
  virtual ~Visibility() = default;
  virtual std::optional<Sighting> Sees(int observer, int device, int target) const = 0;
  // Whether the device would see `target` once `observer` has turned on the
  // spot: Sees without its field of view (range and occlusion still hold).
  // A follower that sees no teammate turns until it does (navigate.cc), so
  // the role binding's sighting chains ask this. Default: Sees.
  virtual bool SeesAfterTurning(int observer, int device, int target) const {
    return Sees(observer, device, target).has_value();
  }
};

struct Problem {
  std::string name;
  ResourceSpace space;
  std::vector<Robot> robots;
  std::vector<Task> tasks;
  std::shared_ptr<const Visibility> visibility;  // may be null: methods that need it use poses
  double time = 0;                               // s, the instant of this snapshot

  int RobotIndex(const std::string& id) const;  // -1 when absent
  int TaskIndex(const std::string& id) const;   // -1 when absent
};

// Fills `dimensions` from `kinds` (device form); keeps declared plain dimensions.
void FinishResourceSpace(ResourceSpace& space);
// Derives robot.resources from its devices: counts add, attributes combine by
// their rule over the robot's devices of that kind.
void DeriveRobotResources(const ResourceSpace& space, Robot& robot);

// One coalition assigned to one task. Robots and the task are indices into
// the problem; `score` is the measure the method's paper defines (utility,
// net value, matching degree, expected cost, quality), named by `score_name`.
struct Assignment {
  int task = -1;
  std::vector<int> robots;          // sorted ascending
  double score = 0;
  std::string score_name;
  int leader = -1;                  // robot index, where the method has leaders
  std::map<std::string, int> slots;  // slot name -> robot index, where slots were filled
  // Robot index -> the role it plays (BindRoles, task_views.h), for a task
  // with roles; RunMethod fills it for every method.
  std::map<int, std::string> roles{};
  std::map<std::string, double> details;  // further named figures (balance, ftc, cost, ...)
  // Where the method chains information through its members (IQ-ASyMTRe):
  // robot indices from the executor to the robot that terminates the chain
  // (the one with its own localization); empty otherwise.
  std::vector<int> chain;
};

struct Unassigned {
  int task = -1;
  std::string reason;
};

struct Stats {
  long long generated = 0;   // candidate coalitions formed
  long long evaluated = 0;   // candidates whose value or utility was computed
  long long feasible = 0;    // candidates meeting the task's resource requirements
  long long executable = 0;  // feasible and executable now (sensing, IQ-ASyMTRe)
  long long messages = 0;    // messages a distributed run would send
  long long message_bytes = 0;
  std::map<std::string, double> extra;
};

// Why a candidate was kept or dropped, in the order the method decided.
struct TraceEntry {
  std::string step;          // the paper's step: "A.2", "B.3.3", "stage 2", "Algorithm 1 line 7"
  int task = -1;
  std::vector<int> robots;
  std::string verdict;       // kept | dropped | selected | submitted | ...
  std::string why;
  double score = 0;
};

// One step of a partial-order plan a method made for a task it cannot assign
// yet (Zhang and Parker's information tasks, section III-C): `robots` carry
// out a task of type `type` (about robot `target`, -1: none), and task
// `enables` (index into the problem) waits on it as a precondition.
struct PlanStep {
  std::string id;                   // "find-entity:F3->L3"
  std::string type;                 // "find-entity"
  std::vector<int> robots;          // robot indices, sorted ascending
  int target = -1;
  int enables = -1;
  double score = 0;                 // the method's measure for the step (e.g. its bid cost)
  std::map<std::string, double> details;
};

struct Result {
  std::string method;
  std::vector<Assignment> assignments;  // in the order the method made them
  std::vector<PlanStep> plan;           // preconditions planned for unassigned tasks
  std::vector<Unassigned> unassigned;   // every task not in assignments, with a reason
  std::vector<int> idle;                // robots in no coalition (busy ones included)
  Stats stats;
  std::vector<TraceEntry> trace;
};

// The sum of the values of the tasks a result assigns: the common measure by
// which every method is compared with `optimal`.
double TotalValue(const Problem& problem, const Result& result);

// Checks a problem for bad input a method cannot be asked to handle: negative
// values, requirements on undeclared dimensions or kinds, duplicate ids,
// inconsistent group depths, constraints naming unknown slots. Throws
// InputError with the key path of the first problem found.
void ValidateProblem(const Problem& problem);

}  // namespace coalesce::allocation

#endif  // COALESCE_ALLOCATION_MODEL_H_
