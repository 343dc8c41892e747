// Method parameters from the command line: `--param key=value`, shared by
// `coalesce allocate`, `coalesce run` and the run library so all take the
// same flags with the same checks (method_params.h reads the values).
#ifndef COALESCE_BEHAVIORS_LIVE_PARAMS_H_
#define COALESCE_BEHAVIORS_LIVE_PARAMS_H_

#include <stdexcept>
#include <string>

#include "allocation/tree.h"

namespace coalesce::live {

// A malformed --param or --method flag (exit code 2).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Sets `key=value` in the map `params` (null becomes a map); dotted keys
// nest (ftc.lambda=0.5). "3" is a number, "true"/"false" a bool, anything
// else a string. Throws UsageError without '='.
void SetParam(allocation::Tree& params, const std::string& assignment);

// The registered method `name`; UsageError naming --method when unknown.
void CheckMethodName(const std::string& name);
// `name` is registered and every leaf of `params` (a map or null) is one of
// its declared parameters of the right type within its range
// (method_params.h); UsageError "--param KEY: expected X, got Y" otherwise.
void CheckParams(const std::string& method, const allocation::Tree& params);

}  // namespace coalesce::live

#endif  // COALESCE_BEHAVIORS_LIVE_PARAMS_H_
