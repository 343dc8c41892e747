#include "behaviors/live/task_roles_check.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <utility>

#include "allocation/requirements.h"
#include "allocation/task_views.h"
#include "behaviors/task_registry.h"
#include "behaviors/task_roles.h"

namespace coalesce::live {
namespace {

using allocation::Problem;
using allocation::Role;

// How many of the task's stated devices of `kinds` there are: the counts of
// its needs, and of its requires vector where a dimension is one of the
// kinds (device form: that dimension counts devices).
int StatedOf(const allocation::Task& t, const allocation::ResourceSpace& space,
             const std::vector<std::string>& kinds) {
  const auto named = [&](const std::string& k) { return std::find(kinds.begin(), kinds.end(), k) != kinds.end(); };
  int count = 0;
  for (const allocation::Need& n : t.needs) count += named(n.kind) ? n.count : 0;
  for (size_t d = 0; d < t.coalition_requires.size() && d < space.dimensions.size(); ++d) {
    if (named(space.dimensions[d].name) && space.KindIndex(space.dimensions[d].name) >= 0) {
      count += static_cast<int>(std::ceil(t.coalition_requires[d]));
    }
  }
  return count;
}

// The fewest robots of the team whose values of summed dimension `d` reach
// the task's requirement there (the largest first); 0 when none is asked.
int FewestForSum(const Problem& p, const allocation::Task& t, size_t d) {
  if (d >= t.coalition_requires.size() || t.coalition_requires[d] <= 0) return 0;
  std::vector<double> values;
  for (const allocation::Robot& r : p.robots) values.push_back(d < r.resources.size() ? r.resources[d] : 0);
  std::sort(values.rbegin(), values.rend());
  double sum = 0;
  for (size_t n = 0; n < values.size(); ++n) {
    if ((sum += values[n]) >= t.coalition_requires[d]) return static_cast<int>(n + 1);
  }
  return static_cast<int>(values.size());
}

// The robots role `role` needs by the task's stated requirements: as many as
// they ask for devices of the role's own kinds, or for the kinds one of its
// information needs reads from (each member reads from a device of its own:
// two laser slots of a push are two pushers), or as the fewest robots whose
// summed attribute (bumper.force) of one of its kinds meets the requirement;
// the largest of these. 0 when the requirements name none of them.
int StatedCount(const Problem& p, const allocation::Task& t, const Role& role) {
  const allocation::ResourceSpace& space = p.space;
  std::vector<std::string> own;
  for (const allocation::Need& n : role.needs) own.push_back(n.kind);
  int count = StatedOf(t, space, own);
  for (const allocation::InfoNeed& info : role.info) {
    if (info.what != "own_pose") count = std::max(count, StatedOf(t, space, info.sources));
  }
  for (size_t d = 0; d < space.dimensions.size(); ++d) {
    const std::string& name = space.dimensions[d].name;
    const size_t dot = name.find('.');
    const bool summed = space.dimensions[d].combine == allocation::Combine::kSum;
    if (summed && dot != std::string::npos && std::find(own.begin(), own.end(), name.substr(0, dot)) != own.end()) {
      count = std::max(count, FewestForSum(p, t, d));
    }
  }
  return count;
}

// The table's roles for task `t`. A task with requirements of its own and no
// role count in its numbers gets, per counted role, StatedCount robots, or
// one when its requirements name none of the role's kinds: the file's
// requirements, not the table's default, say how many.
std::vector<Role> RolesOf(const behaviors::TaskSpec& spec, const allocation::Task& t, const Problem& p) {
  const behaviors::TaskTypeInfo* type = behaviors::TaskRegistry::Global().Find(spec.type);
  if (type == nullptr || !type->roles) return {};
  std::vector<Role> roles = type->roles(spec);
  bool counted = false;
  for (const behaviors::NumberParam& p : behaviors::RoleCountParams(spec.type)) {
    counted |= spec.numbers.count(p.name) != 0;
  }
  if (!allocation::StatesRequirements(t) || counted) return roles;
  for (Role& r : roles) {
    if (r.count == 0) continue;  // an optional role stays optional
    const int stated = StatedCount(p, t, r);
    r.count = stated > 0 ? stated : 1;
  }
  return roles;
}

// Robot `r` and, for each need of `role` it may derive through a teammate,
// the first other robot of the team that has it (a source device): the
// coalition in which r could play the role if it can play it at all.
std::vector<int> Supplied(const Problem& p, int r, const Role& role) {
  std::vector<int> coalition{r};
  for (const allocation::InfoNeed& info : role.info) {
    for (int o = 0; o < static_cast<int>(p.robots.size()) && !info.via_teammate.empty(); ++o) {
      const auto& devices = p.robots[o].devices;
      const bool supplies = std::any_of(devices.begin(), devices.end(), [&](const allocation::Device& d) {
        return std::find(info.sources.begin(), info.sources.end(), d.kind) != info.sources.end();
      });
      if (o != r && supplies) {
        coalition.push_back(o);
        break;
      }
    }
  }
  return coalition;
}

bool CouldPlay(const Problem& p, int r, const Role& role) {
  return allocation::WhyCannotPlay(p, r, Supplied(p, r, role), role).empty();
}

std::string Where(const sim::Document* doc, const std::string& path) {
  if (doc == nullptr) return path;
  const sim::Mark m = doc->MarkOf(path);
  return m.file + ":" + std::to_string(m.line) + ":" + std::to_string(m.col) + ": " + path;
}

// The first role fewer robots can play than it needs: {expected, got}, or
// an empty expected.
std::pair<std::string, std::string> UnplayableRole(const Problem& p, int task) {
  for (const Role& role : p.tasks[task].roles) {
    int able = 0;
    std::string first_why;
    for (int r = 0; r < static_cast<int>(p.robots.size()); ++r) {
      std::vector<int> coalition = Supplied(p, r, role);
      const std::string why = allocation::WhyCannotPlay(p, r, coalition, role);
      able += why.empty() ? 1 : 0;
      if (!why.empty() && first_why.empty()) first_why = why;
    }
    if (able < role.count) {
      return {std::to_string(role.count) + " robots that can play " + role.name + " (task type " +
                  p.tasks[task].type + ", behaviors/task_roles.cc)",
              std::to_string(able) + " in the team" + (first_why.empty() ? "" : " (" + first_why + ")")};
    }
  }
  return {};
}

// Robot types that fill some of the task's stated needs but play none of its roles.
std::vector<std::string> MisfitTypes(const Problem& p, int task) {
  std::map<std::string, bool> fills, plays;
  for (int r = 0; r < static_cast<int>(p.robots.size()); ++r) {
    const allocation::Robot& robot = p.robots[r];
    for (const allocation::Device& d : robot.devices) {
      for (const allocation::Need& n : p.tasks[task].needs) fills[robot.type] |= allocation::DeviceFillsNeed(d, n);
    }
    for (size_t k = 0; k < p.tasks[task].roles.size(); ++k) plays[robot.type] |= CouldPlay(p, r, p.tasks[task].roles[k]);
  }
  std::vector<std::string> out;
  for (const auto& [type, f] : fills) {
    if (f && !plays[type]) out.push_back(type);
  }
  return out;
}

// Where a task's robots go first, for methods that weigh distance: the
// middle of a box's rear face (where its pushers stand; from the box's
// centre, robots beyond its front looked as near), the goal of a navigate or
// forage task, the middle of a sentry's posts; none for a search
// (find_entity: the target's place is not known) or a type that states none.
std::optional<allocation::Position> PlaceOf(const behaviors::TaskSpec& spec) {
  if (spec.type == "find_entity") return std::nullopt;
  if (spec.goal && spec.type == "box_push") {
    const auto length = spec.numbers.find("box_length");
    const double back = length == spec.numbers.end() ? 0.5 : 0.5 * length->second;
    const sim::Vec2 rear = *spec.goal - back * spec.direction;
    return allocation::Position{rear.x, rear.y, 0};
  }
  if (spec.goal) return allocation::Position{spec.goal->x, spec.goal->y, 0};
  if (spec.posts.empty()) return std::nullopt;
  sim::Vec2 mid;
  for (const sim::Vec2& p : spec.posts) mid = mid + (1.0 / spec.posts.size()) * p;
  return allocation::Position{mid.x, mid.y, 0};
}

// A task that names its own robot (params.robot: Zhang and Parker's "F1
// navigates", IQ-ASyMTRe's executor) has it as a member under every method
// (allocation/task_views.h RequireMember): without it a leader alone went to
// F1's goal and F1 stayed (zhang_parker_fig6_live under every method but
// IQ-ASyMTRe). Not in the plain numeric form, which has no device kinds.
void RequireOwnRobot(Problem& problem, int task, const sim::Document* doc, const std::string& at) {
  const allocation::Tree& params = problem.tasks[task].params;
  const allocation::Tree* robot = params.is_map() ? params.Find("robot") : nullptr;
  if (robot == nullptr) return;
  const int r = robot->is_scalar() ? problem.RobotIndex(robot->AsString()) : -1;
  if (r < 0) {
    const std::string path = at + ".params.robot";
    if (doc == nullptr) throw std::invalid_argument(path + ": expected a robot id, got " + robot->Describe());
    throw sim::LoadError(doc->MarkOf(path), path, "a robot id", robot->Describe());
  }
  if (!problem.space.kinds.empty() || problem.space.dimensions.empty()) allocation::RequireMember(problem, task, r);
}

}  // namespace

std::vector<std::string> AttachRoles(const std::vector<behaviors::TaskSpec>& specs, Problem& problem,
                                     const sim::Document* doc) {
  // Whether a robot could ever play a role is a question of devices: today's
  // sightings (an allocation-only file's `visibility`) are each round's
  // binding's to judge, since robots move. Restored on every way out.
  struct DevicesOnly {
    Problem& p;
    std::shared_ptr<const allocation::Visibility> saved = std::exchange(p.visibility, nullptr);
    ~DevicesOnly() { p.visibility = std::move(saved); }
  } devices_only{problem};
  std::vector<std::string> warnings;
  for (int i = 0; i < static_cast<int>(problem.tasks.size()); ++i) {
    allocation::Task& t = problem.tasks[i];
    const auto spec = std::find_if(specs.begin(), specs.end(),
                                   [&](const behaviors::TaskSpec& s) { return s.id == t.id; });
    if (spec == specs.end()) continue;
    if (!t.place) t.place = PlaceOf(*spec);
    const bool states_needs = allocation::StatesRequirements(t);
    t.roles = RolesOf(*spec, t, problem);
    if (t.roles.empty()) continue;
    allocation::DeriveNeedsFromRoles(problem, i);
    const std::string at = "tasks[" + std::to_string(i) + "]";
    RequireOwnRobot(problem, i, doc, at);
    if (const auto [expected, got] = UnplayableRole(problem, i); !expected.empty()) {
      if (doc == nullptr) throw std::invalid_argument(at + ".type: expected " + expected + ", got " + got);
      throw sim::LoadError(doc->MarkOf(at + ".type"), at + ".type", expected, got);
    }
    if (!states_needs) continue;
    for (const std::string& type : MisfitTypes(problem, i)) {
      warnings.push_back(Where(doc, at) + ": robot type " + type + " fills the task's needs but can play none of " +
                         spec->type + "'s roles (behaviors/task_roles.h); a coalition with it is refused");
    }
  }
  return warnings;
}

}  // namespace coalesce::live
