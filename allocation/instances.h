// Seeded random allocation problems, shared by the contract tests and
// `coalesce bench allocation`. The same options and seed give the same
// problem on every platform (own integer-based sampling, no std
// distributions).
#ifndef COALESCE_ALLOCATION_INSTANCES_H_
#define COALESCE_ALLOCATION_INSTANCES_H_

#include <cstdint>

#include "allocation/explicit_form.h"
#include "allocation/model.h"

namespace coalesce::allocation {

struct InstanceOptions {
  int robots = 8;
  int tasks = 3;
  bool device_form = true;   // false: the plain numeric form (no needs)
  int group_depth = 2;       // manager layers above the robots (Ren et al.); 0: none
  int group_min = 3;         // robots per bottom-layer group, drawn in [group_min, group_max]
  int group_max = 5;
  double busy_fraction = 0.1;
  double arena = 10;         // m, poses uniform in [0, arena]^2
  bool constraints = true;   // locational constraints over named slots
  bool vectors = true;       // coalition-level and robot-level requirement vectors
  // 0: every robot draws its own devices (practically every robot unique).
  // T > 0: T robot types draw their devices first and each robot is one of
  // them (a team built from a catalogue, the setting of Vig and Adams's class
  // reduction, section IV-D). Device form only.
  int robot_types = 0;
  // Tasks declared by roles, as the built-in task types declare them
  // (box_push, forage, sentry, find_entity, navigate; task_views.h), with the
  // device needs, CSP slots and constraints DeriveNeedsFromRoles gives them,
  // instead of random needs; robots also carry odometry and comm devices at
  // random. Every method reads such an instance (its own view of the roles).
  // Device form only; false draws exactly what it always did.
  bool roles = false;
};

// A validated problem with a GeometricVisibility from the generated poses.
Problem RandomInstance(const InstanceOptions& options, std::uint64_t seed);

// An explicit-form problem with values[C][t] uniform in [lo, hi) (rows for
// the empty coalition included). `superadditive` adds |C| * (hi - lo) to each
// non-empty row, so no coalition is dominated by a subset: the worst case for
// the non-partition DP's pruning.
ExplicitProblem RandomExplicitInstance(int n_agents, int n_tasks, bool partition,
                                       std::uint64_t seed, double lo = 0, double hi = 1,
                                       bool superadditive = false);

}  // namespace coalesce::allocation

#endif  // COALESCE_ALLOCATION_INSTANCES_H_
