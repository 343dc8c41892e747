// A registry of named extension points (ARGoS registers every plugin kind
// this way): each entry has a name, one line of help, its numeric
// parameters with ranges (NumberParam) and whatever its kind needs to be
// built. Task types (task_registry.h) and controllers
// (controller_registry.h) use it; allocation methods have their own
// (allocation/method.h), as allocation must not depend on behaviors.
#ifndef COALESCE_BEHAVIORS_NAMED_REGISTRY_H_
#define COALESCE_BEHAVIORS_NAMED_REGISTRY_H_

#include <algorithm>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace coalesce::behaviors {

// A numeric parameter of a registered entry (a controller's, a task type's)
// with its range, checked at load (file:line:col). Fields after `name` have
// defaults, so a declaration names only what it sets (designated
// initializers read best: {.name = "speed", .default_value = 0.4, ...}).
struct NumberParam {
  std::string name;
  double default_value = 0;
  double min = -std::numeric_limits<double>::infinity();  // inclusive
  double max = std::numeric_limits<double>::infinity();   // inclusive
  std::string help{};
  std::string unit{};      // "m", "m/s", "s", ...; "" for a count or a ratio
  // False: no default; the key is absent unless the file gives it, and its
  // reader says what its absence means (sentry's heading: face the area).
  bool has_default = true;
};

// Throws std::invalid_argument when a default lies outside its range or a
// name is declared twice; `owner` names the entry in the message.
inline void CheckNumberParams(const std::string& owner, const std::vector<NumberParam>& params) {
  for (size_t i = 0; i < params.size(); ++i) {
    const NumberParam& p = params[i];
    if (p.has_default && !(p.default_value >= p.min && p.default_value <= p.max)) {
      throw std::invalid_argument(owner + ": the default of '" + p.name + "' lies outside its range");
    }
    for (size_t j = 0; j < i; ++j) {
      if (params[j].name == p.name) throw std::invalid_argument(owner + ": '" + p.name + "' twice");
    }
  }
}

// The declared parameter `name` of `params`, or null.
inline const NumberParam* FindNumberParam(const std::vector<NumberParam>& params,
                                          const std::string& name) {
  for (const NumberParam& p : params) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

// `Info` has at least `std::string name` and `std::string help`.
template <typename Info>
class NamedRegistry {
 public:
  // Throws std::invalid_argument when the name is empty or taken.
  void Register(Info info) {
    if (info.name.empty()) throw std::invalid_argument("a registry entry needs a name");
    if (Find(info.name) != nullptr) {
      throw std::invalid_argument("'" + info.name + "' is registered already");
    }
    entries_.push_back(std::make_unique<Info>(std::move(info)));
  }
  // Null for an unknown name. Pointers stay valid while the registry lives.
  const Info* Find(const std::string& name) const {
    for (const auto& e : entries_) {
      if (e->name == name) return e.get();
    }
    return nullptr;
  }
  // Sorted by name (for listings).
  std::vector<const Info*> List() const {
    std::vector<const Info*> out;
    for (const auto& e : entries_) out.push_back(e.get());
    std::sort(out.begin(), out.end(), [](const Info* a, const Info* b) { return a->name < b->name; });
    return out;
  }
  // In registration order, built-ins first (for "expected a|b|c" messages).
  std::vector<std::string> Names() const {
    std::vector<std::string> out;
    for (const auto& e : entries_) out.push_back(e->name);
    return out;
  }

 private:
  std::vector<std::unique_ptr<Info>> entries_;
};

}  // namespace coalesce::behaviors

#endif  // COALESCE_BEHAVIORS_NAMED_REGISTRY_H_
