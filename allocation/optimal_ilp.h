// Method `optimal-ilp`: the exact optimum of `optimal` (the sum of the values
// of the served tasks over disjoint coalitions, feasibility as MeetsTask
// decides it) as one 0-1 integer programme, solved by CBC (default) or GLPK.
//
// `optimal`'s branch and bound enumerates every inclusion-minimal coalition
// first, which stops being possible at a few dozen robots (the number of
// minimal coalitions grows as C(n, k)). The direct formulation here never
// enumerates coalitions: a binary y_t per task (served), x_{r,t} per robot
// and task (member) and z_{t,s,r,j} per slot s of task t and device j of
// robot r that fills it (eq. 8 of Chen et al. decides which devices may), so
// the model grows with robots x tasks x slots. See BuildIlpModel for the rows.
//
// Objective: max sum_t value_t y_t - eps sum x_{r,t}, eps = 1e-3 * (smallest
// positive task value) / (robots + 1): among optima of the value, the fewest
// robots, as `optimal`'s tie rule (totals within 1e-3 of the smallest task
// value of each other count as ties). Each coalition the solver returns is
// checked again with MeetsTask; one that fails (rounding at the solver's
// feasibility tolerance) is dropped and the result is not proven optimal.
#ifndef COALESCE_ALLOCATION_OPTIMAL_ILP_H_
#define COALESCE_ALLOCATION_OPTIMAL_ILP_H_

#include <string>
#include <vector>

#include "allocation/method.h"
#include "allocation/model.h"
#include "allocation/tree.h"

namespace coalesce::allocation {

enum class IlpSolver { kCbc, kGlpk };

struct OptimalIlpOptions {
  IlpSolver solver = IlpSolver::kCbc;
  int max_coalition_size = 0;  // 0: only the tasks' max_size (as `optimal`)
  double time_limit = 60;      // s of solver time; past it the result is not proven optimal

  // Reads allocation.params; bad values throw InputError with their path.
  static OptimalIlpOptions FromParams(const Tree& params);
};

std::vector<ParamSpec> OptimalIlpParamSpecs();

// A 0-1 programme in column form, the solver-neutral model both backends load.
struct IlpModel {
  std::vector<double> objective;     // per column, maximised
  std::vector<std::string> names;    // per column, for traces and tests
  // Rows: lo <= sum_k coef[k] * x[col[k]] <= hi.
  struct Row {
    std::vector<int> col;
    std::vector<double> coef;
    double lo, hi;
  };
  std::vector<Row> rows;
};

// What a solver run gives back.
struct IlpSolution {
  bool proven_optimal = false;  // the solver proved optimality (gap 0)
  bool feasible = false;        // `values` hold an integer solution
  double objective = 0;         // of `values`
  double bound = 0;             // best bound the solver proved (= objective when proven)
  long long nodes = 0;          // branch-and-bound nodes (CBC; GLPK: -1, not reported)
  std::string status;           // the solver's words
  std::vector<double> values;   // per column
};

// Runs one solver on a model (deterministic: one thread, no randomisation).
IlpSolution SolveIlp(const IlpModel& model, IlpSolver solver, double time_limit);

// Result: assignments with score = task value ("value"), slots filled from
// z; stats.extra: "proven_optimal" (1/0), "objective" (total value),
// "bound" (the solver's proven upper bound on the total value), "gap"
// (bound - objective), "columns", "rows", "nodes".
class OptimalIlp : public Method {
 public:
  Result Allocate(const Problem& problem, const Tree& params) const override;
  Result Allocate(const Problem& problem, const OptimalIlpOptions& options) const;
};

}  // namespace coalesce::allocation

#endif  // COALESCE_ALLOCATION_OPTIMAL_ILP_H_
