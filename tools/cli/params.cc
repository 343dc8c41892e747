#include "tools/cli/params.h"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <utility>
#include <vector>

#include "allocation/method.h"

namespace coalesce::cli {
namespace {

using allocation::Tree;

// "3" -> number, "true"/"false" -> bool, anything else a string.
Tree ParseParamValue(const std::string& s, const std::string& path) {
  if (s == "true") return Tree::Bool(true, path);
  if (s == "false") return Tree::Bool(false, path);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (!s.empty() && *end == '\0' && std::isfinite(v)) return Tree::Number(v, path);
  return Tree::String(s, path);
}

}  // namespace

void SetParam(Tree& params, const std::string& assignment) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw UsageError("--param: expected key=value, got \"" + assignment + "\"");
  }
  const std::string key = assignment.substr(0, eq);
  const std::string path = "--param " + key;
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
  if (!params.is_map()) params = Tree::Map("allocation.params");
  // Walk down, copying each nested map so it can be replaced.
  std::vector<Tree> chain = {params};
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    const Tree* child = chain.back().is_map() ? chain.back().Find(parts[i]) : nullptr;
    chain.push_back(child != nullptr && child->is_map() ? *child : Tree::Map(path));
  }
  Tree value = ParseParamValue(assignment.substr(eq + 1), path);
  for (size_t i = parts.size(); i-- > 0;) {
    Tree& parent = chain[i];
    if (!parent.is_map()) parent = Tree::Map(path);
    parent.Set(parts[i], std::move(value));
    value = std::move(parent);
  }
  params = std::move(value);
}

void CheckMethodName(const std::string& name) {
  if (allocation::Registry::Global().Find(name) == nullptr) {
    throw UsageError("--method: no method '" + name + "' (see coalesce allocate --list-methods)");
  }
}

}  // namespace coalesce::cli
