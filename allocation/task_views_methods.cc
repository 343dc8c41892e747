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

// The slot names DeriveNeedsFromRoles gives one role instance's devices:
// "<role><i>" for a role of one device, "<role><i>.<kind><j>" otherwise.
std::vector<Need> InstanceDeviceSlots(const Role& role, int instance) {
  int devices = 0;
  for (const Need& n : role.needs) devices += std::max(0, n.count);
  const std::string base = role.name + std::to_string(instance);
  std::vector<Need> out;
  std::map<std::string, int> per_kind;
  for (const Need& n : role.needs) {
    for (int c = 0; c < n.count; ++c) {
      Need slot = n;
      slot.count = 1;
      slot.slot = devices == 1 ? base
                               : base + "." + n.kind + std::to_string(++per_kind[n.kind]);
      out.push_back(slot);
    }
  }
  return out;
}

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

// The source kind of `info` that most robots carry (ties: the first listed);
// only kinds the resource space declares, so the view stays a valid task.
std::string CommonestSource(const Problem& problem, const InfoNeed& info) {
  std::string best;
  int best_n = -1;
  for (const std::string& kind : info.sources) {
    if (problem.space.KindIndex(kind) < 0) continue;
    const int n = Carriers(problem, kind);
    if (n > best_n) {
      best = kind;
      best_n = n;
    }
  }
  return best;
}

bool HasSlot(const Task& task, const std::string& slot) {
  for (const Need& n : task.needs) {
    if (n.slot == slot) return true;
  }
  return false;
}

}  // namespace

Task DeviceView(const Problem& problem, const Task& task) {
  if (task.roles.empty()) return task;
  Task view = task;
  const bool derive = task.needs.empty();
  std::vector<std::string> first_slots;
  for (const Role& role : task.roles) {
    for (int i = 1; i <= role.count; ++i) {
      std::vector<std::string> instance;
      for (const Need& slot : InstanceDeviceSlots(role, i)) {
        if (derive) view.needs.push_back(slot);
        if (HasSlot(view, slot.slot)) instance.push_back(slot.slot);
      }
      for (const InfoNeed& info : role.info) {
        if (info.via_teammate) continue;
        const std::string kind = CommonestSource(problem, info);
        if (kind.empty()) continue;
        Need need;
        need.kind = kind;
        need.slot = role.name + std::to_string(i) + "." + info.what;
        view.needs.push_back(need);
        instance.push_back(need.slot);
      }
      if (instance.size() >= 2) {
        view.constraints.push_back({Constraint::Kind::kSame, instance});
      }
      if (!instance.empty()) first_slots.push_back(instance.front());
    }
  }
  if (first_slots.size() >= 2) {
    view.constraints.push_back({Constraint::Kind::kDifferent, first_slots});
  }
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
          v.own_pose_via_teammate = info.via_teammate;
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
