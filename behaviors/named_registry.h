// A registry of named extension points (ARGoS registers every plugin kind
// this way): each entry has a name, one line of help and whatever its kind
// needs to be built. Task types (task_registry.h) and controllers
// (controller_registry.h) use it; allocation methods have their own
// (allocation/method.h), as allocation must not depend on behaviors.
#ifndef COALESCE_BEHAVIORS_NAMED_REGISTRY_H_
#define COALESCE_BEHAVIORS_NAMED_REGISTRY_H_

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace coalesce::behaviors {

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
