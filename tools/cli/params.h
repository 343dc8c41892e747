// Method parameters from the command line: `--param key=value`, shared by
// `coalesce allocate` and `coalesce run` so both take the same flags.
#ifndef COALESCE_TOOLS_CLI_PARAMS_H_
#define COALESCE_TOOLS_CLI_PARAMS_H_

#include <stdexcept>
#include <string>

#include "allocation/tree.h"

namespace coalesce::cli {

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

}  // namespace coalesce::cli

#endif  // COALESCE_TOOLS_CLI_PARAMS_H_
