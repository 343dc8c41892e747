// The explicit form of simultaneous coalition structure generation and
// assignment: a value v(C, t) for every coalition C (a bitmask over n agents)
// and every task t. Used to check `optimal` against the published solvers.
#ifndef COALESCE_ALLOCATION_EXPLICIT_FORM_H_
#define COALESCE_ALLOCATION_EXPLICIT_FORM_H_

#include <cstdint>
#include <vector>

namespace coalesce::allocation {

struct ExplicitProblem {
  int n_agents = 0;
  int n_tasks = 0;
  // values[C][t] for C in [0, 2^n_agents); row 0 is the empty coalition.
  std::vector<std::vector<double>> values;
  // false: agents may stay idle and a task may stay unassigned (adds 0).
  // true: every agent is in exactly one task's coalition, and a task whose
  // coalition is empty adds values[0][t].
  bool partition = false;
};

struct ExplicitSolution {
  double value = 0;
  std::vector<std::uint32_t> coalition;  // per task: the bitmask assigned (0: none)
  long long states = 0;                  // DP states or nodes visited
};

// The exact optimum. Throws std::invalid_argument on malformed input
// (wrong row counts, n_agents > 25).
ExplicitSolution SolveExplicit(const ExplicitProblem& problem);

}  // namespace coalesce::allocation

#endif  // COALESCE_ALLOCATION_EXPLICIT_FORM_H_
