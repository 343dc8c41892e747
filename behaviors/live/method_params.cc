#include "behaviors/live/method_params.h"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "sim/yaml_file.h"

namespace coalesce::live {

using sim::Document;
using sim::Node;
namespace {

using allocation::Tree;

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

bool ReadNumber(const std::string& s, double* v) {
  const std::string t = Trim(s);
  char* end = nullptr;
  *v = std::strtod(t.c_str(), &end);
  return !t.empty() && *end == '\0' && std::isfinite(*v);
}

// A numeric range as the ParamSpec texts write it; nullopt for any other
// shape (the method checks those itself).
struct Range {
  double lo = -INFINITY, hi = INFINITY;
  bool lo_open = false, hi_open = false;
  bool Contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
};

std::optional<Range> ParseRange(std::string text) {
  // "k >= 0 (0: only the tasks' max_size)": the parenthesis explains.
  if (const size_t paren = text.find(" ("); paren != std::string::npos) text = text.substr(0, paren);
  text = Trim(text);
  Range r;
  if (!text.empty() && (text[0] == '[' || text[0] == '(')) {
    const size_t comma = text.find(',');
    const char close = text.back();
    if (comma == std::string::npos || (close != ']' && close != ')')) return std::nullopt;
    if (!ReadNumber(text.substr(1, comma - 1), &r.lo) ||
        !ReadNumber(text.substr(comma + 1, text.size() - comma - 2), &r.hi)) {
      return std::nullopt;
    }
    r.lo_open = text[0] == '(';
    r.hi_open = close == ')';
    return r;
  }
  // ">= 1", "k >= 1", "d > 0".
  for (const std::string op : {">=", ">"}) {
    const size_t at = text.find(op);
    if (at == std::string::npos) continue;
    if (!ReadNumber(text.substr(at + op.size()), &r.lo)) return std::nullopt;
    r.lo_open = op == ">";
    return r;
  }
  return std::nullopt;
}

std::string FormatNumber(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

std::string MethodNames() {
  std::string names;
  for (const allocation::MethodInfo* m : allocation::Registry::Global().List()) {
    names += (names.empty() ? "" : ", ") + m->name;
  }
  return names;
}

std::optional<ParamProblem> CheckParam(const allocation::MethodInfo& method, const std::string& key,
                                       const Tree& value) {
  const allocation::ParamSpec* spec = nullptr;
  std::string names;
  for (const allocation::ParamSpec& p : method.params) {
    if (p.name == key) spec = &p;
    names += (names.empty() ? "" : ", ") + p.name;
  }
  if (spec == nullptr) {
    return ParamProblem{"a parameter of " + method.name + " (" + (names.empty() ? "none" : names) + ")",
                        "\"" + key + "\""};
  }
  const std::string got = value.Describe();
  if (spec->type == "bool") {
    if (value.kind() != Tree::Kind::kBool) return ParamProblem{"true or false", got};
    return std::nullopt;
  }
  if (spec->type == "enum" || spec->type == "string") {
    if (value.kind() != Tree::Kind::kString) return ParamProblem{"one of " + spec->range, got};
    if (spec->type == "enum") {
      std::stringstream ss(spec->range);
      for (std::string choice; std::getline(ss, choice, '|');) {
        if (Trim(choice) == value.AsString()) return std::nullopt;
      }
      return ParamProblem{"one of " + spec->range, got};
    }
    return std::nullopt;
  }
  // number | integer
  if (value.kind() != Tree::Kind::kNumber) return ParamProblem{"a " + spec->type + " " + spec->range, got};
  const double v = value.AsNumber();
  if (spec->type == "integer" && v != std::floor(v)) {
    return ParamProblem{"a whole number " + spec->range, got};
  }
  if (const std::optional<Range> range = ParseRange(spec->range); range && !range->Contains(v)) {
    return ParamProblem{"a " + spec->type + " in " + spec->range, FormatNumber(v)};
  }
  return std::nullopt;
}

Tree ParseParamScalar(const std::string& text, const std::string& path) {
  // Parsed by the scenario reader itself, so "1e-3", "yes" or "0x10" mean
  // on the command line what they mean in a file.
  std::unique_ptr<Document> doc = Document::Parse(text, path);
  Node root = doc->Root();
  if (!root.IsScalar()) root.Fail("a scalar (number, bool or string)");
  Tree t = root.ToTree();
  if (t.kind() == Tree::Kind::kNumber) return Tree::Number(t.AsNumber(), path);
  if (t.kind() == Tree::Kind::kBool) return Tree::Bool(t.AsBool(), path);
  return Tree::String(t.AsString(), path);
}

void SetParamPath(Tree& params, const std::string& key, Tree value) {
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
  if (!params.is_map()) params = Tree::Map("allocation.params");
  // Copies each nested map on the way down and writes the chain back up:
  // Tree hands out const views only.
  std::vector<Tree> chain = {params};
  std::string path = "allocation.params";
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    path += "." + parts[i];
    const Tree* child = chain.back().Find(parts[i]);
    chain.push_back(child != nullptr && child->is_map() ? *child : Tree::Map(path));
  }
  for (size_t i = parts.size(); i-- > 0;) {
    chain[i].Set(parts[i], std::move(value));
    value = std::move(chain[i]);
  }
  params = std::move(value);
}

}  // namespace coalesce::live
