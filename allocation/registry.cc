#include <algorithm>
#include <stdexcept>

#include "allocation/method.h"
#include "allocation/task_views.h"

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

// Where a paper's model cannot express a task's roles, its coalition goes
// through the one role binding (task_views.h) before anyone executes it: a
// coalition that cannot play the roles is the method's infeasible answer,
// with the reason, and its robots are free again.
void BindEveryCoalition(const Problem& problem, Result& result) {
  std::vector<Assignment> kept;
  for (Assignment& a : result.assignments) {
    if (a.task < 0 || a.task >= static_cast<int>(problem.tasks.size())) {
      kept.push_back(std::move(a));
      continue;
    }
    RoleBinding b = BindRoles(problem, a.task, a.robots);
    if (!b.ok) {
      std::string members;
      for (int r : a.robots) members += (members.empty() ? "" : ", ") + problem.robots[r].id;
      result.unassigned.push_back(
          {a.task, "the method's coalition {" + members + "} cannot play the task's roles: " + b.why});
      result.trace.push_back({"role binding", a.task, a.robots, "dropped", b.why, a.score});
      continue;
    }
    a.roles = std::move(b.role_of);
    kept.push_back(std::move(a));
  }
  result.assignments = std::move(kept);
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
  BindEveryCoalition(problem, result);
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
