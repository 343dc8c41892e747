#include "behaviors/live/params.h"

#include <utility>

#include "allocation/method.h"
#include "behaviors/live/method_params.h"

namespace coalesce::live {

void SetParam(allocation::Tree& params, const std::string& assignment) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw UsageError("--param: expected key=value, got \"" + assignment + "\"");
  }
  const std::string key = assignment.substr(0, eq);
  SetParamPath(params, key, ParseParamScalar(assignment.substr(eq + 1), "--param " + key));
}

void CheckMethodName(const std::string& name) {
  if (allocation::Registry::Global().Find(name) == nullptr) {
    throw UsageError("--method: expected one of {" + MethodNames() + "}, got \"" + name + "\"");
  }
}

namespace {

void CheckParamTree(const allocation::MethodInfo& method, const std::string& prefix,
                    const allocation::Tree& params) {
  for (const auto& [key, value] : params.AsMap()) {
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    if (value.is_map()) {
      CheckParamTree(method, path, value);
    } else if (auto bad = CheckParam(method, path, value)) {
      throw UsageError("--param " + path + ": expected " + bad->expected + ", got " + bad->got);
    }
  }
}

}  // namespace

void CheckParams(const std::string& method, const allocation::Tree& params) {
  CheckMethodName(method);
  if (params.is_map()) CheckParamTree(*allocation::Registry::Global().Find(method), "", params);
}

}  // namespace coalesce::live
