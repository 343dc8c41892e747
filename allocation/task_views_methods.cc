// The per-method views of a task with roles (task_views.h, "Per-method
// views"; allocation/README.md, "One task, every method").
#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "allocation/requirements.h"
#include "allocation/task_views.h"

namespace coalesce::allocation {
namespace {

// How many robots of the problem carry a device of `kind`.
int Carriers(const Problem& problem, const std::string& kind) {
  int n = 0;
  for (const Robot& r : problem.robots) {
    for (const Device& d : r.devices) {
      if (d.kind == kind) {
        ++n;
        break;
      }
    }
  }
  return n;
}

// The kind of `need` or of its alternatives that most robots carry (ties:
// the first listed); only kinds the resource space declares, so the view
// stays a valid task; "" when none is declared.
std::string CommonestKind(const Problem& problem, const Need& need) {
  std::vector<std::string> kinds = need.alternatives;
  kinds.insert(kinds.begin(), need.kind);
  std::string best;
  int best_n = -1;
  for (const std::string& kind : kinds) {
    if (problem.space.KindIndex(kind) < 0) continue;
    const int n = Carriers(problem, kind);
    if (n > best_n) {
      best = kind;
      best_n = n;
    }
  }
  return best;
}

// `constraints` without the slots in `dropped`, and without any left with
// fewer than two slots.
std::vector<Constraint> WithoutSlots(const std::vector<Constraint>& constraints,
                                     const std::vector<std::string>& dropped) {
  std::vector<Constraint> out;
  for (Constraint c : constraints) {
    std::erase_if(c.slots, [&](const std::string& s) {
      return std::find(dropped.begin(), dropped.end(), s) != dropped.end();
    });
    if (c.slots.size() >= 2) out.push_back(std::move(c));
  }
  return out;
}

}  // namespace

Task DeviceView(const Problem& problem, const Task& task) {
  if (task.roles.empty()) return task;
  Task view = task;
  // A task that states no device needs (none, or only vectors such as a
  // summed bumper.force) is read through its roles' devices: Chen et al.'s
  // method counts devices, and the common check still judges the vectors.
  if (view.needs.empty()) RoleNeeds(view, &view.needs, &view.constraints);
  std::vector<Need> kept;
  std::vector<std::string> dropped;
  for (Need n : view.needs) {
    const bool alternatives = !n.alternatives.empty();
    const std::string kind = alternatives || problem.space.KindIndex(n.kind) < 0 ? CommonestKind(problem, n) : n.kind;
    if (kind.empty()) {
      dropped.push_back(n.slot);
      continue;
    }
    n.kind = kind;
    n.alternatives.clear();
    kept.push_back(std::move(n));
  }
  view.needs = std::move(kept);
  if (!dropped.empty()) view.constraints = WithoutSlots(view.constraints, dropped);
  return view;
}

bool HasRoleTasks(const Problem& problem) {
  for (const Task& t : problem.tasks) {
    if (!t.roles.empty()) return true;
  }
  return false;
}

Problem WithDeviceViews(const Problem& problem) {
  Problem view = problem;
  for (Task& t : view.tasks) t = DeviceView(problem, t);
  return view;
}

std::vector<double> RenRequirement(const Problem& problem, const Task& task) {
  const ResourceSpace& space = problem.space;
  std::vector<double> f = task.coalition_requires;
  f.resize(space.dimensions.size(), 0.0);
  std::map<std::string, double> counts;
  for (const Need& n : task.needs) counts[n.kind] += n.count;
  for (const auto& [kind, v] : counts) {
    const int d = space.DimensionIndex(kind);
    if (d >= 0) f[d] = std::max(f[d], v);
  }
  return f;
}

std::vector<IqExecutorView> IqExecutorViews(const Task& task) {
  std::vector<IqExecutorView> out;
  for (const Role& role : task.roles) {
    for (int i = 1; i <= role.count; ++i) {
      IqExecutorView v;
      v.role = role.name;
      v.instance = i;
      v.needs = role.needs;
      for (const InfoNeed& info : role.info) {
        if (info.what == "own_pose") {
          v.own_pose_sources = info.sources;
          v.own_pose_via_teammate = !info.via_teammate.empty();
        } else {
          v.perceived.push_back(info);
        }
      }
      out.push_back(std::move(v));
    }
  }
  return out;
}

std::string IqExecutorShortfall(const Robot& robot, const IqExecutorView& view) {
  std::vector<bool> used(robot.devices.size(), false);
  for (const Need& need : view.needs) {
    for (int c = 0; c < need.count; ++c) {
      bool found = false;
      for (size_t d = 0; d < robot.devices.size() && !found; ++d) {
        if (used[d] || !DeviceFillsNeed(robot.devices[d], need)) continue;
        used[d] = true;
        found = true;
      }
      if (!found) return "no " + need.kind + " meeting the role's minimum";
    }
  }
  for (const InfoNeed& info : view.perceived) {
    bool found = false;
    for (const Device& d : robot.devices) {
      found |= std::find(info.sources.begin(), info.sources.end(), d.kind) != info.sources.end();
    }
    if (!found) {
      std::string kinds;
      for (const std::string& k : info.sources) kinds += (kinds.empty() ? "" : "|") + k;
      return "cannot perceive " + info.what + " (" + kinds + ")";
    }
  }
  return "";
}

}  // namespace coalesce::allocation
