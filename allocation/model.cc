#include "allocation/model.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace coalesce::allocation {
namespace {

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string Quoted(const std::string& s) { return "\"" + s + "\""; }

}  // namespace

int ResourceSpace::KindIndex(const std::string& kind) const {
  for (int i = 0; i < static_cast<int>(kinds.size()); ++i) {
    if (kinds[i].name == kind) return i;
  }
  return -1;
}
int ResourceSpace::DimensionIndex(const std::string& name) const {
  for (int i = 0; i < static_cast<int>(dimensions.size()); ++i) {
    if (dimensions[i].name == name) return i;
  }
  return -1;
}
int Problem::RobotIndex(const std::string& id) const {
  for (int i = 0; i < static_cast<int>(robots.size()); ++i) {
    if (robots[i].id == id) return i;
  }
  return -1;
}
int Problem::TaskIndex(const std::string& id) const {
  for (int i = 0; i < static_cast<int>(tasks.size()); ++i) {
    if (tasks[i].id == id) return i;
  }
  return -1;
}

void FinishResourceSpace(ResourceSpace& space) {
  // The plain numeric form declares its dimensions directly.
  if (space.kinds.empty()) return;
  // Chen et al. order the key (rarest) resources first; ties by name keep the
  // order independent of the file's key order.
  std::stable_sort(space.kinds.begin(), space.kinds.end(),
                   [](const ResourceKind& a, const ResourceKind& b) {
                     if (a.rarity != b.rarity) return a.rarity < b.rarity;
                     return a.name < b.name;
                   });
  space.dimensions.clear();
  for (const ResourceKind& kind : space.kinds) {
    space.dimensions.push_back({kind.name, Combine::kSum, 0});
    for (const AttributeSpec& attr : kind.attributes) {
      space.dimensions.push_back({kind.name + "." + attr.name, attr.combine, attr.max});
    }
  }
}

void DeriveRobotResources(const ResourceSpace& space, Robot& robot) {
  robot.resources.assign(space.dimensions.size(), 0.0);
  std::vector<bool> seen(space.dimensions.size(), false);
  for (const Device& device : robot.devices) {
    const int count_dim = space.DimensionIndex(device.kind);
    // Devices of kinds the resource space does not declare are sensors only.
    if (count_dim < 0 || space.KindIndex(device.kind) < 0) continue;
    robot.resources[count_dim] += 1;
    const ResourceKind& kind = space.kinds[space.KindIndex(device.kind)];
    for (const AttributeSpec& attr : kind.attributes) {
      const int d = space.DimensionIndex(kind.name + "." + attr.name);
      // A device without the attribute contributes 0 (it does not provide it).
      const double v = device.Amount(attr.name);
      if (!seen[d]) {
        robot.resources[d] = v;
        seen[d] = true;
        continue;
      }
      switch (attr.combine) {
        case Combine::kSum: robot.resources[d] += v; break;
        case Combine::kMax: robot.resources[d] = std::max(robot.resources[d], v); break;
        case Combine::kMin: robot.resources[d] = std::min(robot.resources[d], v); break;
      }
    }
  }
}

double TotalValue(const Problem& problem, const Result& result) {
  double total = 0;
  for (const Assignment& a : result.assignments) {
    if (a.task >= 0 && a.task < static_cast<int>(problem.tasks.size())) {
      total += problem.tasks[a.task].value;
    }
  }
  return total;
}

void ValidateProblem(const Problem& problem) {
  const ResourceSpace& space = problem.space;
  const size_t dims = space.dimensions.size();
  const bool device_form = !space.kinds.empty();

  for (size_t i = 0; i < problem.robots.size(); ++i) {
    const Robot& r = problem.robots[i];
    const std::string at = "robots[" + std::to_string(i) + "]";
    if (r.id.empty()) throw InputError(at + ".id", "a non-empty id", "an empty string");
    for (size_t j = 0; j < i; ++j) {
      if (problem.robots[j].id == r.id) {
        throw InputError(at + ".id", "a unique robot id",
                         Quoted(r.id) + " (also robots[" + std::to_string(j) + "])");
      }
    }
    if (r.resources.size() != dims) {
      throw InputError(at + ".resources", "one value per resource dimension (" +
                       std::to_string(dims) + ")", std::to_string(r.resources.size()) + " values");
    }
    for (size_t d = 0; d < dims; ++d) {
      if (!std::isfinite(r.resources[d]) || r.resources[d] < 0) {
        throw InputError(at + ".resources." + space.dimensions[d].name, "a number >= 0",
                         "the number " + Num(r.resources[d]));
      }
    }
    for (size_t j = 0; j < r.devices.size(); ++j) {
      for (const auto& [key, v] : r.devices[j].attributes) {
        if (!std::isfinite(v) || v < 0) {
          throw InputError(at + ".devices[" + std::to_string(j) + "]." + key, "a number >= 0",
                           "the number " + Num(v));
        }
      }
    }
    // Ren et al.'s managers form layers: every robot sits at the same depth.
    const Robot& first = problem.robots[0];
    if (r.group.size() != first.group.size()) {
      throw InputError(at + ".group",
                       "a group path of depth " + std::to_string(first.group.size()) +
                           " like robots[0]",
                       "a path of depth " + std::to_string(r.group.size()));
    }
  }

  for (size_t i = 0; i < problem.tasks.size(); ++i) {
    const Task& t = problem.tasks[i];
    const std::string at = "tasks[" + std::to_string(i) + "]";
    if (t.id.empty()) throw InputError(at + ".id", "a non-empty id", "an empty string");
    for (size_t j = 0; j < i; ++j) {
      if (problem.tasks[j].id == t.id) {
        throw InputError(at + ".id", "a unique task id",
                         Quoted(t.id) + " (also tasks[" + std::to_string(j) + "])");
      }
    }
    if (!std::isfinite(t.value) || t.value < 0) {
      throw InputError(at + ".value", "a number >= 0", "the number " + Num(t.value));
    }
    if (t.max_size < 0) {
      throw InputError(at + ".max_size", "a whole number >= 0 (0: unbounded)",
                       "the number " + std::to_string(t.max_size));
    }
    const auto check_vector = [&](const std::vector<double>& v, const std::string& key) {
      if (!v.empty() && v.size() != dims) {
        throw InputError(at + "." + key, "one value per resource dimension (" +
                         std::to_string(dims) + ")", std::to_string(v.size()) + " values");
      }
      for (size_t d = 0; d < v.size(); ++d) {
        if (!std::isfinite(v[d]) || v[d] < 0) {
          throw InputError(at + "." + key + "." + space.dimensions[d].name, "a number >= 0",
                           "the number " + Num(v[d]));
        }
      }
    };
    check_vector(t.coalition_requires, "requires");
    check_vector(t.robot_requires, "robot_requires");

    std::vector<std::string> slots;
    for (size_t j = 0; j < t.needs.size(); ++j) {
      const Need& n = t.needs[j];
      const std::string nat = at + ".needs[" + std::to_string(j) + "]";
      for (size_t a = 0; a < n.alternatives.size(); ++a) {
        if (space.KindIndex(n.alternatives[a]) < 0) {
          throw InputError(nat + ".kind[" + std::to_string(a + 1) + "]",
                           "a device kind declared in resource_space", Quoted(n.alternatives[a]));
        }
      }
      if (!device_form || space.KindIndex(n.kind) < 0) {
        std::string kinds;
        for (const ResourceKind& k : space.kinds) kinds += (kinds.empty() ? "" : ", ") + k.name;
        throw InputError(nat + ".kind",
                         device_form ? "a device kind declared in resource_space (" + kinds + ")"
                                     : "a device kind declared in resource_space (none declared)",
                         Quoted(n.kind));
      }
      if (n.count < 1) {
        throw InputError(nat + ".count", "a whole number >= 1",
                         "the number " + std::to_string(n.count));
      }
      if (!n.slot.empty()) {
        if (n.count != 1) {
          throw InputError(nat + ".count", "1 (a need with a slot name is one device)",
                           "the number " + std::to_string(n.count));
        }
        if (std::find(slots.begin(), slots.end(), n.slot) != slots.end()) {
          throw InputError(nat + ".slot", "a slot name used once in the task", Quoted(n.slot));
        }
        slots.push_back(n.slot);
      }
      for (const auto& [key, v] : n.min) {
        if (!std::isfinite(v) || v < 0) {
          throw InputError(nat + ".min." + key, "a number >= 0", "the number " + Num(v));
        }
      }
      if (!std::isfinite(n.weight) || n.weight < 0) {
        throw InputError(nat + ".weight", "a number >= 0", "the number " + Num(n.weight));
      }
    }
    for (size_t c = 0; c < t.constraints.size(); ++c) {
      const Constraint& con = t.constraints[c];
      const std::string cat = at + ".constraints[" + std::to_string(c) + "]." +
                              (con.kind == Constraint::Kind::kSame ? "same" : "different");
      if (con.slots.size() < 2) {
        throw InputError(cat, "a list of at least 2 slot names",
                         "a list of " + std::to_string(con.slots.size()));
      }
      for (size_t k = 0; k < con.slots.size(); ++k) {
        if (std::find(slots.begin(), slots.end(), con.slots[k]) == slots.end()) {
          std::string list;
          for (const auto& s : slots) list += (list.empty() ? "" : ", ") + s;
          throw InputError(cat + "[" + std::to_string(k) + "]",
                           "a slot named in " + at + ".needs (" +
                               (list.empty() ? std::string("none") : list) + ")",
                           Quoted(con.slots[k]));
        }
      }
    }
  }
}

}  // namespace coalesce::allocation
