// The locational constraints of Vig and Adams (section IV-B, Fig. 1) as a
// constraint satisfaction problem: one variable per required sensor or
// actuator (a task's slot), its domain the coalition members' devices that
// can serve it, and binary constraints "same robot" / "different robot".
// Arc consistency (AC-3) is the cheap pre-check applied to every candidate
// coalition; because it can pass on an unsolvable problem (a false positive),
// the chosen coalition is solved in full by backtracking.
#ifndef COALESCE_ALLOCATION_CSP_H_
#define COALESCE_ALLOCATION_CSP_H_

#include <optional>
#include <string>
#include <vector>

#include "allocation/model.h"

namespace coalesce::allocation {

// One domain value: device `device` (index into robots[robot].devices) of
// robot `robot` (index into Problem::robots) fills the slot.
struct CspValue {
  int robot = -1;
  int device = -1;
  bool operator==(const CspValue& o) const { return robot == o.robot && device == o.device; }
};

// A CSP variable: one slot of a task. Named needs give one variable each;
// a need without a slot and with count c gives c anonymous variables
// ("kind#1", "kind#2", ...) that are constrained only by device distinctness.
struct CspVariable {
  std::string name;
  bool anonymous = false;
  int need = -1;                 // index into the task's needs
  std::vector<CspValue> domain;  // ascending robot, then device
};

// A binary locational constraint between variables a and b. A task's
// constraint over m slots becomes every pair of them.
struct CspArc {
  int a = -1;
  int b = -1;
  Constraint::Kind kind = Constraint::Kind::kDifferent;
};

// The CSP of one task over one coalition. Besides the arcs, any two
// variables must use different devices (one bumper cannot be Bumper_1 and
// Bumper_2 at once, Fig. 1).
struct LocationalCsp {
  std::vector<CspVariable> variables;
  std::vector<CspArc> arcs;
};

// Builds the CSP of `task` over the robots `coalition` (indices into
// problem.robots). A device serves a slot when its kind matches and every
// attribute named in the need's `min` is at least that minimum. Throws
// InputError (path "tasks[i].needs[j].count") for a named slot with count != 1
// and (path "tasks[i].constraints[j]") for a constraint naming an unknown slot.
LocationalCsp BuildLocationalCsp(const Problem& problem, int task,
                                 const std::vector<int>& coalition);
// The same in two steps, so that stage 1 builds the coalition-independent
// part once per task: the variables (empty domains) and arcs, then the
// domains for one coalition (replacing any previous ones).
LocationalCsp LocationalCspTemplate(const Problem& problem, int task);
void FillCspDomains(const Problem& problem, int task, const std::vector<int>& coalition,
                    LocationalCsp& csp);

// AC-3 over all arcs and the implicit device-distinctness arcs: removes every
// value without support. Returns false when a domain becomes empty (the
// coalition is infeasible for certain); true means "maybe feasible".
// `revisions` (may be null) accumulates the number of arc revisions made.
bool EnforceArcConsistency(LocationalCsp& csp, long long* revisions = nullptr);

// The full solve: backtracking with forward checking, smallest domain first,
// values in domain order (so the result is deterministic). Returns one value
// per variable, or nullopt when no assignment exists. `nodes` (may be null)
// accumulates the number of search nodes.
std::optional<std::vector<CspValue>> SolveLocationalCsp(const LocationalCsp& csp,
                                                        long long* nodes = nullptr);

}  // namespace coalesce::allocation

#endif  // COALESCE_ALLOCATION_CSP_H_
