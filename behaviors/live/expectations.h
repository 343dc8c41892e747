// Evaluation of allocation expectations (the `expect:` entries of a problem
// or scenario file) against one method's result. Shared by `coalesce
// allocate` and `coalesce run`.
#ifndef COALESCE_BEHAVIORS_LIVE_EXPECTATIONS_H_
#define COALESCE_BEHAVIORS_LIVE_EXPECTATIONS_H_

#include <string>

#include "allocation/model.h"
#include "allocation/tree.h"

namespace coalesce::live {

// What an expectation is measured on. For the explicit form `problem` is a
// naming shell (robot and task ids "0", "1", ...) and `total_value` is the DP
// optimum; otherwise total_value is TotalValue(problem, result).
struct MeasuredAllocation {
  const allocation::Problem* problem = nullptr;
  const allocation::Result* result = nullptr;
  double total_value = 0;
};

struct ExpectationOutcome {
  bool pass = false;
  std::string expected;  // "t1 robots [r1, r7, r8]"
  std::string measured;  // "t1 robots [r1, r7]"
};

// Evaluates every check an entry carries (task with robots / leader / score /
// size / slots / unassigned; stats; total_value); it passes when all do. An
// entry with `task` and no other task check asks that the task be assigned.
// Matchers: a number (equal within 1e-9 relative), {approx: x, tol: t}
// (|v - x| <= t, t default 1e-6) or {min: a, max: b} (either bound optional).
// The entry is assumed checked by the loader (names resolve, shapes hold).
ExpectationOutcome EvaluateExpectation(const allocation::Tree& check,
                                       const MeasuredAllocation& measured);

// Whether `value` meets `matcher` (number or map as above); `text` receives
// the matcher as written, for messages.
bool MatchNumber(const allocation::Tree& matcher, double value, std::string* text = nullptr);

}  // namespace coalesce::live

#endif  // COALESCE_BEHAVIORS_LIVE_EXPECTATIONS_H_
