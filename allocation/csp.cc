#include "allocation/csp.h"

#include <algorithm>
#include <deque>

namespace coalesce::allocation {
namespace {

bool DeviceServes(const Device& device, const Need& need) {
  if (!need.Accepts(device.kind)) return false;
  for (const auto& [attr, minimum] : need.min) {
    if (device.Amount(attr) < minimum) return false;
  }
  return true;
}

// Whether the pair of values (x for variable a, y for variable b) satisfies
// every constraint between a and b, including device distinctness.
bool Compatible(const std::vector<std::vector<const CspArc*>>& between, int a, const CspValue& x,
                int b, const CspValue& y, int n) {
  if (x == y) return false;
  for (const CspArc* arc : between[a * n + b]) {
    const bool same = x.robot == y.robot;
    if (arc->kind == Constraint::Kind::kSame && !same) return false;
    if (arc->kind == Constraint::Kind::kDifferent && same) return false;
  }
  return true;
}

// The arcs between each ordered pair of variables, for constant-time lookup.
std::vector<std::vector<const CspArc*>> ArcsBetween(const LocationalCsp& csp) {
  const int n = static_cast<int>(csp.variables.size());
  std::vector<std::vector<const CspArc*>> between(static_cast<size_t>(n) * n);
  for (const CspArc& arc : csp.arcs) {
    between[arc.a * n + arc.b].push_back(&arc);
    between[arc.b * n + arc.a].push_back(&arc);
  }
  return between;
}

}  // namespace

LocationalCsp LocationalCspTemplate(const Problem& problem, int task_index) {
  const Task& task = problem.tasks[task_index];
  const std::string task_path = "tasks[" + std::to_string(task_index) + "]";
  LocationalCsp csp;
  for (size_t j = 0; j < task.needs.size(); ++j) {
    const Need& need = task.needs[j];
    const int need_index = static_cast<int>(j);
    if (!need.slot.empty()) {
      if (need.count != 1) {
        throw InputError(task_path + ".needs[" + std::to_string(j) + "].count",
                         "1 for a named slot (a CSP variable is one device)",
                         std::to_string(need.count));
      }
      csp.variables.push_back({need.slot, false, need_index, {}});
    } else {
      for (int c = 0; c < need.count; ++c) {
        csp.variables.push_back({need.kind + "#" + std::to_string(c + 1), true, need_index, {}});
      }
    }
  }
  for (size_t j = 0; j < task.constraints.size(); ++j) {
    const Constraint& constraint = task.constraints[j];
    std::vector<int> vars;
    for (const std::string& slot : constraint.slots) {
      int found = -1;
      for (size_t v = 0; v < csp.variables.size(); ++v) {
        if (!csp.variables[v].anonymous && csp.variables[v].name == slot)
          found = static_cast<int>(v);
      }
      if (found < 0) {
        throw InputError(task_path + ".constraints[" + std::to_string(j) + "]",
                         "slots named in the task's needs", "unknown slot '" + slot + "'");
      }
      vars.push_back(found);
    }
    for (size_t x = 0; x < vars.size(); ++x) {
      for (size_t y = x + 1; y < vars.size(); ++y) {
        if (vars[x] != vars[y]) csp.arcs.push_back({vars[x], vars[y], constraint.kind});
      }
    }
  }
  return csp;
}

void FillCspDomains(const Problem& problem, int task_index, const std::vector<int>& coalition,
                    LocationalCsp& csp) {
  const Task& task = problem.tasks[task_index];
  std::vector<int> members = coalition;
  std::sort(members.begin(), members.end());
  for (CspVariable& var : csp.variables) {
    var.domain.clear();
    const Need& need = task.needs[var.need];
    for (int r : members) {
      const Robot& robot = problem.robots[r];
      for (size_t d = 0; d < robot.devices.size(); ++d) {
        if (DeviceServes(robot.devices[d], need)) var.domain.push_back({r, static_cast<int>(d)});
      }
    }
  }
}

LocationalCsp BuildLocationalCsp(const Problem& problem, int task_index,
                                 const std::vector<int>& coalition) {
  LocationalCsp csp = LocationalCspTemplate(problem, task_index);
  FillCspDomains(problem, task_index, coalition, csp);
  return csp;
}

bool EnforceArcConsistency(LocationalCsp& csp, long long* revisions) {
  const int n = static_cast<int>(csp.variables.size());
  const auto between = ArcsBetween(csp);
  // Every ordered pair is an arc: device distinctness links all variables.
  std::deque<std::pair<int, int>> queue;
  for (int a = 0; a < n; ++a) {
    if (csp.variables[a].domain.empty()) return false;
    for (int b = 0; b < n; ++b) {
      if (a != b) queue.emplace_back(a, b);
    }
  }
  while (!queue.empty()) {
    // Plain variables, not a structured binding: clang before 16 (the
    // libFuzzer build, tools/fuzz) cannot capture bindings in the lambda below.
    const int a = queue.front().first;
    const int b = queue.front().second;
    queue.pop_front();
    if (revisions != nullptr) ++*revisions;
    auto& domain = csp.variables[a].domain;
    const auto& other = csp.variables[b].domain;
    const size_t before = domain.size();
    domain.erase(std::remove_if(domain.begin(), domain.end(),
                                [&](const CspValue& x) {
                                  for (const CspValue& y : other) {
                                    if (Compatible(between, a, x, b, y, n)) return false;
                                  }
                                  return true;
                                }),
                 domain.end());
    if (domain.empty()) return false;
    if (domain.size() != before) {
      for (int c = 0; c < n; ++c) {
        if (c != a && c != b) queue.emplace_back(c, a);
      }
    }
  }
  return true;
}

namespace {

bool Backtrack(const LocationalCsp& csp, const std::vector<std::vector<const CspArc*>>& between,
               std::vector<std::vector<CspValue>>& domains, std::vector<int>& chosen,
               long long* nodes) {
  const int n = static_cast<int>(csp.variables.size());
  int var = -1;
  for (int v = 0; v < n; ++v) {
    if (chosen[v] >= 0) continue;
    if (var < 0 || domains[v].size() < domains[var].size()) var = v;
  }
  if (var < 0) return true;
  for (size_t i = 0; i < domains[var].size(); ++i) {
    if (nodes != nullptr) ++*nodes;
    const CspValue x = domains[var][i];
    // Forward checking: prune the unassigned neighbours' domains.
    std::vector<std::vector<CspValue>> saved = domains;
    bool wiped = false;
    for (int w = 0; w < n && !wiped; ++w) {
      if (w == var || chosen[w] >= 0) continue;
      auto& dw = domains[w];
      dw.erase(
          std::remove_if(dw.begin(), dw.end(),
                         [&](const CspValue& y) { return !Compatible(between, var, x, w, y, n); }),
          dw.end());
      wiped = dw.empty();
    }
    if (!wiped) {
      domains[var] = {x};
      chosen[var] = 0;
      if (Backtrack(csp, between, domains, chosen, nodes)) return true;
      chosen[var] = -1;
    }
    domains = std::move(saved);
  }
  return false;
}

}  // namespace

std::optional<std::vector<CspValue>> SolveLocationalCsp(const LocationalCsp& csp,
                                                        long long* nodes) {
  const int n = static_cast<int>(csp.variables.size());
  const auto between = ArcsBetween(csp);
  std::vector<std::vector<CspValue>> domains;
  for (const CspVariable& v : csp.variables) domains.push_back(v.domain);
  std::vector<int> chosen(n, -1);
  if (!Backtrack(csp, between, domains, chosen, nodes)) return std::nullopt;
  std::vector<CspValue> solution;
  for (int v = 0; v < n; ++v) solution.push_back(domains[v].front());
  return solution;
}

}  // namespace coalesce::allocation
