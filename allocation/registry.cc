#include <algorithm>
#include <stdexcept>

#include "allocation/method.h"

namespace coalesce::allocation {

Registry& Registry::Global() {
  static Registry* registry = [] {
    auto* r = new Registry();
    RegisterLeaderFollower(*r);
    RegisterVigAdams(*r);
    RegisterHierarchical(*r);
    RegisterIqAsymtre(*r);
    RegisterOptimal(*r);
    RegisterOptimalIlp(*r);
    return r;
  }();
  return *registry;
}

void Registry::Register(MethodInfo info) {
  if (info.name.empty() || !info.make) {
    throw std::invalid_argument("a method needs a name and a factory");
  }
  if (Find(info.name) != nullptr) {
    throw std::invalid_argument("method '" + info.name + "' is registered already");
  }
  methods_.push_back(std::make_unique<MethodInfo>(std::move(info)));
}

const MethodInfo* Registry::Find(const std::string& name) const {
  for (const auto& m : methods_) {
    if (m->name == name) return m.get();
  }
  return nullptr;
}

std::vector<const MethodInfo*> Registry::List() const {
  std::vector<const MethodInfo*> out;
  for (const auto& m : methods_) out.push_back(m.get());
  std::sort(out.begin(), out.end(),
            [](const MethodInfo* a, const MethodInfo* b) { return a->name < b->name; });
  return out;
}

namespace {

const MethodInfo& FindOrThrow(const std::string& name) {
  const MethodInfo* info = Registry::Global().Find(name);
  if (info == nullptr) {
    std::string names;
    for (const MethodInfo* m : Registry::Global().List()) {
      names += (names.empty() ? "" : ", ") + m->name;
    }
    throw InputError("allocation.method", "one of {" + names + "}", "\"" + name + "\"");
  }
  return *info;
}

}  // namespace

void CheckMethodParams(const std::string& name, const Problem& problem, const Tree& params) {
  const MethodInfo& info = FindOrThrow(name);
  if (info.check_params) info.check_params(problem, params);
}

Result RunMethod(const std::string& name, const Problem& problem, const Tree& params) {
  const MethodInfo* info = &FindOrThrow(name);
  ValidateProblem(problem);
  Result result = info->make()->Allocate(problem, params);
  result.method = name;
  // Every task the method did not assign is reported, with the method's reason
  // where it gave one; every robot in no coalition is idle.
  std::vector<bool> assigned_task(problem.tasks.size(), false);
  std::vector<bool> used_robot(problem.robots.size(), false);
  for (const Assignment& a : result.assignments) {
    if (a.task >= 0 && a.task < static_cast<int>(problem.tasks.size())) assigned_task[a.task] = true;
    for (int r : a.robots) {
      if (r >= 0 && r < static_cast<int>(problem.robots.size())) used_robot[r] = true;
    }
  }
  std::vector<Unassigned> unassigned;
  for (int t = 0; t < static_cast<int>(problem.tasks.size()); ++t) {
    if (assigned_task[t]) continue;
    Unassigned u{t, "no coalition formed"};
    for (const Unassigned& given : result.unassigned) {
      if (given.task == t) u.reason = given.reason;
    }
    unassigned.push_back(u);
  }
  result.unassigned = std::move(unassigned);
  result.idle.clear();
  for (int r = 0; r < static_cast<int>(problem.robots.size()); ++r) {
    if (!used_robot[r]) result.idle.push_back(r);
  }
  return result;
}

}  // namespace coalesce::allocation
