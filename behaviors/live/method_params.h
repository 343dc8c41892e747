// Method names and parameters given outside a scenario (`coalesce run
// --method M --param k=v`, an experiment file's method grid), checked against
// allocation::Registry and each method's ParamSpec before anything runs, so a
// typo is bad input (exit 2) and not a run that silently ignored it.
#ifndef COALESCE_BEHAVIORS_LIVE_METHOD_PARAMS_H_
#define COALESCE_BEHAVIORS_LIVE_METHOD_PARAMS_H_

#include <optional>
#include <string>

#include "allocation/method.h"
#include "allocation/tree.h"

namespace coalesce::live {

// "exhaustive-15, hierarchical, ...": the registered names, for messages.
std::string MethodNames();

// What is wrong with `value` as parameter `key` (dotted, "ftc.lambda") of
// `method`: nullopt when it is a declared parameter of the right type within
// its declared range. Ranges are read from ParamSpec::range ("[0, 1]",
// "(0, 1]", ">= 1", "k >= 0 (...)", "a|b"); a range text of another shape
// is left to the method itself, which checks again when it runs.
struct ParamProblem {
  std::string expected;
  std::string got;
};
std::optional<ParamProblem> CheckParam(const allocation::MethodInfo& method, const std::string& key,
                                       const allocation::Tree& value);

// A parameter value written on a command line, read as a YAML scalar
// ("3" a number, "true" a bool, anything else a string), as the same text
// would read in a scenario's allocation.params.
allocation::Tree ParseParamScalar(const std::string& text, const std::string& path);

// Sets params[key] for a dotted key, creating nested maps ("ftc.lambda"
// sets params.ftc.lambda); `params` becomes a map when it was null.
void SetParamPath(allocation::Tree& params, const std::string& key, allocation::Tree value);

}  // namespace coalesce::live

#endif  // COALESCE_BEHAVIORS_LIVE_METHOD_PARAMS_H_
