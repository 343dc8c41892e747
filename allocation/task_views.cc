#include "allocation/task_views.h"

#include <algorithm>
#include <functional>
#include <optional>

#include "allocation/requirements.h"

namespace coalesce::allocation {
namespace {

// The slot names of one role instance: its devices, then its information
// needs. A need derived through a teammate (a follower's own pose, from its
// fiducial sighting of a localized teammate) is a slot filled by a source
// device or a via device: which teammate supplies the rest is not fixed by
// the role, so the binding checks it (WhyCannotPlay).
std::vector<Need> InstanceNeeds(const Role& role, int instance) {
  const std::string prefix = role.name + std::to_string(instance) + ".";
  std::vector<Need> out;
  std::map<std::string, int> used;
  for (const Need& n : role.needs) {
    for (int c = 0; c < n.count; ++c) {
      Need one = n;
      one.count = 1;
      const int k = ++used[n.kind];
      one.slot = prefix + n.kind + (k > 1 ? std::to_string(k) : "");
      out.push_back(std::move(one));
    }
  }
  for (const InfoNeed& info : role.info) {
    if (info.sources.empty()) continue;
    Need one;
    one.kind = info.sources.front();
    one.alternatives.assign(info.sources.begin() + 1, info.sources.end());
    one.alternatives.insert(one.alternatives.end(), info.via_teammate.begin(), info.via_teammate.end());
    one.slot = prefix + info.what;
    out.push_back(std::move(one));
  }
  return out;
}

// Every kind the derived needs name joins the resource space (rarity after
// the declared ones, no attributes), so that a scenario need not declare the
// sensors its task types imply.
void DeclareKinds(const std::vector<Need>& needs, ResourceSpace& space) {
  for (const Need& n : needs) {
    std::vector<std::string> kinds = n.alternatives;
    kinds.insert(kinds.begin(), n.kind);
    for (const std::string& k : kinds) {
      if (space.KindIndex(k) >= 0) continue;
      int rarity = 1;
      for (const ResourceKind& r : space.kinds) rarity = std::max(rarity, r.rarity + 1);
      space.kinds.push_back({k, rarity, {}});
    }
  }
}

// Whether robot `r` carries, among distinct devices, one per device need of
// the role (eq. 8 per device).
bool CarriesDevices(const Robot& r, const Role& role) {
  std::vector<const Need*> slots;
  for (const Need& n : role.needs) {
    for (int c = 0; c < n.count; ++c) slots.push_back(&n);
  }
  std::vector<bool> used(r.devices.size(), false);
  std::function<bool(size_t)> fill = [&](size_t k) {
    if (k == slots.size()) return true;
    for (size_t d = 0; d < r.devices.size(); ++d) {
      if (used[d] || !DeviceFillsNeed(r.devices[d], *slots[k])) continue;
      used[d] = true;
      if (fill(k + 1)) return true;
      used[d] = false;
    }
    return false;
  };
  return fill(0);
}

std::string KindList(const std::vector<std::string>& kinds) {
  std::string out;
  for (size_t i = 0; i < kinds.size(); ++i) out += (i == 0 ? "" : i + 1 == kinds.size() ? " or " : ", ") + kinds[i];
  return out;
}

// Why role `role` (index k) found no member: too few can play it (the first
// who cannot, and why), or every able one is needed elsewhere (and a member
// that can play no role at all, and why not this one).
std::string WhyUnfilled(const Role& role, size_t k, const std::vector<std::vector<bool>>& can,
                        const std::vector<std::vector<std::string>>& why) {
  int able = 0;
  std::string first;
  for (size_t m = 0; m < can.size(); ++m) {
    able += can[m][k] ? 1 : 0;
    if (!can[m][k] && first.empty()) first = why[m][k];
  }
  if (able < role.count) {
    return std::to_string(able) + " of the coalition's " + std::to_string(can.size()) + " members can play " +
           role.name + " (" + std::to_string(role.count) + " needed)" + (first.empty() ? "" : ": " + first);
  }
  for (size_t m = 0; m < can.size(); ++m) {
    if (std::none_of(can[m].begin(), can[m].end(), [](bool c) { return c; })) {
      return "its members cannot fill every role with a different robot: " + why[m][k];
    }
  }
  return "its members cannot fill every role with a different robot";
}

// The members of coalition `robots` that have `info`, flagged in coalition
// order: those carrying a source, then, until no more are added, those whose
// via device sees a member that has it (Zhang and Parker, section IV-A:
// F_G(self) <= F_G(X) + F_R(self, X), applied link by link, so a line of
// followers localizes leader -> F3 -> F2 -> F1). Sightings are the problem's
// (the live round's sensors, or poses in an allocation-only file), taken
// after turning on the spot (Visibility::SeesAfterTurning): a follower whose
// fiducial sees no localized teammate turns until it does (navigate.cc), and
// never gets its first fix when none is in range and in sight, so a
// coalition that gives it none cannot carry the task out. Without visibility the binding asks for
// devices only: any member with a via device has it once another member has a source.
std::vector<bool> MembersWithInfo(const Problem& problem, const std::vector<int>& robots,
                                  const InfoNeed& info) {
  const size_t n = robots.size();
  std::vector<bool> has(n, false);
  int sources = 0;
  for (size_t m = 0; m < n; ++m) {
    has[m] = CarriesKind(problem.robots[robots[m]], info.sources);
    sources += has[m] ? 1 : 0;
  }
  if (info.via_teammate.empty() || sources == 0) return has;
  auto sees_one_that_has = [&](size_t m) {
    const Robot& r = problem.robots[robots[m]];
    for (size_t d = 0; d < r.devices.size(); ++d) {
      const auto& via = info.via_teammate;
      if (std::find(via.begin(), via.end(), r.devices[d].kind) == via.end()) continue;
      if (problem.visibility == nullptr) return true;
      for (size_t o = 0; o < n; ++o) {
        if (o != m && has[o] &&
            problem.visibility->SeesAfterTurning(robots[m], static_cast<int>(d), robots[o]))
          return true;
      }
    }
    return false;
  };
  for (bool grew = true; grew;) {
    grew = false;
    for (size_t m = 0; m < n; ++m) {
      if (has[m] || !sees_one_that_has(m)) continue;
      has[m] = true;
      grew = true;
    }
  }
  return has;
}

// Whether `observer`'s device of a kind in `via` sees `target` (after turning).
bool SeesVia(const Problem& problem, int observer, const std::vector<std::string>& via,
             int target) {
  const auto& devices = problem.robots[observer].devices;
  for (size_t d = 0; d < devices.size(); ++d) {
    if (std::find(via.begin(), via.end(), devices[d].kind) == via.end()) continue;
    if (problem.visibility->SeesAfterTurning(observer, static_cast<int>(d), target)) return true;
  }
  return false;
}

// The robots outside coalition `robots` through which member `member`'s
// chain for `info` could go on: those seen by the members it reaches by
// sightings (itself included), none of which has the information.
std::vector<int> Frontier(const Problem& problem, int member, const std::vector<int>& robots,
                          const InfoNeed& info) {
  std::vector<int> reached{member}, out;
  for (size_t i = 0; i < reached.size(); ++i) {
    for (int r : robots) {
      if (std::find(reached.begin(), reached.end(), r) == reached.end() &&
          SeesVia(problem, reached[i], info.via_teammate, r)) {
        reached.push_back(r);
      }
    }
  }
  for (int v = 0; v < static_cast<int>(problem.robots.size()); ++v) {
    if (std::find(robots.begin(), robots.end(), v) != robots.end()) continue;
    if (std::any_of(reached.begin(), reached.end(),
                    [&](int u) { return SeesVia(problem, u, info.via_teammate, v); })) {
      out.push_back(v);
    }
  }
  return out;
}

// MembersWithInfo per information need, for one coalition: BindRoles asks
// it of every member and role, and each answer walks the sightings.
using ChainMemo = std::map<const InfoNeed*, std::vector<bool>>;

// Whether coalition member `member` can derive `info` through the coalition
// (MembersWithInfo; computed once per need when `memo` is given).
bool TeammateHasIt(const Problem& problem, int member, const std::vector<int>& robots,
                   const InfoNeed& info, ChainMemo* memo) {
  const auto it = std::find(robots.begin(), robots.end(), member);
  if (it == robots.end()) return false;
  const size_t m = static_cast<size_t>(it - robots.begin());
  if (memo == nullptr) return MembersWithInfo(problem, robots, info)[m];
  auto [at, fresh] = memo->try_emplace(&info);
  if (fresh) at->second = MembersWithInfo(problem, robots, info);
  return at->second[m];
}

// WhyCannotPlay, with BindRoles' memo.
std::string WhyCannotPlayIn(const Problem& problem, int member, const std::vector<int>& robots,
                            const Role& role, ChainMemo* memo) {
  const Robot& r = problem.robots[member];
  if (!CarriesDevices(r, role)) return r.id + " lacks the devices";
  for (const InfoNeed& info : role.info) {
    if (CarriesKind(r, info.sources)) continue;
    const std::string lacks = r.id + " has no " + KindList(info.sources) + " for the " + info.what;
    if (info.via_teammate.empty()) return lacks;
    if (!CarriesKind(r, info.via_teammate)) return lacks + " (nor a " + KindList(info.via_teammate) + " to derive it through a teammate)";
    if (!TeammateHasIt(problem, member, robots, info, memo)) {
      if (problem.visibility == nullptr)
        return lacks + ", nor a teammate with one to derive it through";
      return lacks + ", and its " + KindList(info.via_teammate) +
             " sees no coalition member that has it, nor one that derives it so, in any direction";
    }
  }
  return "";
}

}  // namespace

bool CarriesKind(const Robot& r, const std::vector<std::string>& kinds) {
  for (const Device& d : r.devices) {
    if (std::find(kinds.begin(), kinds.end(), d.kind) != kinds.end()) return true;
  }
  return false;
}

bool StatesRequirements(const Task& task) {
  const auto any = [](const std::vector<double>& v) {
    return std::any_of(v.begin(), v.end(), [](double x) { return x > 0; });
  };
  return !task.needs.empty() || any(task.coalition_requires) || any(task.robot_requires);
}

std::string WhyCannotPlay(const Problem& problem, int member, const std::vector<int>& robots,
                          const Role& role) {
  return WhyCannotPlayIn(problem, member, robots, role, nullptr);
}

std::optional<std::vector<int>> ChainFrontier(const Problem& problem, int task,
                                              const std::vector<int>& robots) {
  const Task& t = problem.tasks[task];
  const int own = RequiredMember(problem, t);
  if (problem.visibility == nullptr || own < 0 ||
      std::find(robots.begin(), robots.end(), own) == robots.end()) {
    return std::nullopt;
  }
  const Robot& r = problem.robots[own];
  std::vector<int> frontier;
  for (const Role& role : t.roles) {
    if (!CarriesDevices(r, role)) continue;  // never this robot's role
    const InfoNeed* stuck = nullptr;
    for (const InfoNeed& info : role.info) {
      if (CarriesKind(r, info.sources)) continue;
      if (info.via_teammate.empty() || !CarriesKind(r, info.via_teammate)) {
        stuck = nullptr;  // no chain gives it this role
        break;
      }
      if (stuck == nullptr && !TeammateHasIt(problem, own, robots, info, nullptr)) stuck = &info;
    }
    if (stuck == nullptr) {
      if (WhyCannotPlay(problem, own, robots, role).empty())
        return std::nullopt;  // it can play this one
      continue;
    }
    for (int v : Frontier(problem, own, robots, *stuck)) {
      if (std::find(frontier.begin(), frontier.end(), v) == frontier.end()) frontier.push_back(v);
    }
  }
  std::sort(frontier.begin(), frontier.end());
  return frontier;
}

void RoleNeeds(const Task& task, std::vector<Need>* needs, std::vector<Constraint>* constraints) {
  std::vector<std::string> firsts;
  for (const Role& role : task.roles) {
    for (int i = 1; i <= role.count; ++i) {
      std::vector<Need> mine = InstanceNeeds(role, i);
      if (mine.empty()) continue;
      firsts.push_back(mine.front().slot);
      if (mine.size() > 1) {
        Constraint same{Constraint::Kind::kSame, {}};
        for (const Need& n : mine) same.slots.push_back(n.slot);
        constraints->push_back(std::move(same));
      }
      needs->insert(needs->end(), mine.begin(), mine.end());
    }
  }
  if (firsts.size() > 1) constraints->push_back({Constraint::Kind::kDifferent, firsts});
}

void DeriveNeedsFromRoles(Problem& problem, int task) {
  Task& t = problem.tasks[task];
  // The plain numeric form has no device kinds to need: its tasks say what
  // they require as vectors, and the binding alone checks the roles.
  const bool device_form = !problem.space.kinds.empty() || problem.space.dimensions.empty();
  if (StatesRequirements(t) || t.roles.empty() || !device_form) return;
  RoleNeeds(t, &t.needs, &t.constraints);
  DeclareNeededKinds(problem, t.needs);
}

void DeclareNeededKinds(Problem& problem, const std::vector<Need>& needs) {
  const size_t before = problem.space.kinds.size();
  DeclareKinds(needs, problem.space);
  if (problem.space.kinds.size() == before) return;
  // The new kinds' dimensions come after the declared ones (rarity after
  // every declared kind), so a stated requirement vector keeps its meaning
  // with zeros (no requirement) appended.
  FinishResourceSpace(problem.space);
  for (Robot& r : problem.robots) DeriveRobotResources(problem.space, r);
  const size_t dims = problem.space.dimensions.size();
  for (Task& other : problem.tasks) {
    if (!other.coalition_requires.empty()) other.coalition_requires.resize(dims, 0.0);
    if (!other.robot_requires.empty()) other.robot_requires.resize(dims, 0.0);
  }
}

void RequireMember(Problem& problem, int task, int robot) {
  Robot& r = problem.robots[robot];
  const std::string kind = kMemberKindPrefix + r.id;
  if (std::none_of(r.devices.begin(), r.devices.end(), [&](const Device& d) { return d.kind == kind; })) {
    r.devices.push_back({kind, kind, {}});
  }
  Need need;
  need.slot = kind;
  need.kind = kind;
  problem.tasks[task].needs.push_back(need);
  DeclareNeededKinds(problem, {need});
}

int RequiredMember(const Problem& problem, const Task& task) {
  for (const Need& n : task.needs) {
    if (IsMemberNeed(n)) return problem.RobotIndex(n.kind.substr(std::string(kMemberKindPrefix).size()));
  }
  return -1;
}

RoleBinding BindRoles(const Problem& problem, int task, const std::vector<int>& robots) {
  const Task& t = problem.tasks[task];
  RoleBinding b;
  if (t.roles.empty()) {
    for (int r : robots) b.role_of[r] = "";
    b.ok = true;
    return b;
  }
  // can[m][k]: member m can play role k. Then the instances are a bipartite
  // matching of role instances to members (Kuhn's augmenting paths, members
  // and instances in order, so the binding is deterministic).
  const size_t n = robots.size();
  std::vector<std::vector<bool>> can(n, std::vector<bool>(t.roles.size()));
  std::vector<std::vector<std::string>> why(n, std::vector<std::string>(t.roles.size()));
  ChainMemo memo;
  for (size_t m = 0; m < n; ++m) {
    for (size_t k = 0; k < t.roles.size(); ++k) {
      why[m][k] = WhyCannotPlayIn(problem, robots[m], robots, t.roles[k], &memo);
      can[m][k] = why[m][k].empty();
    }
  }
  std::vector<int> instance_role;
  for (size_t k = 0; k < t.roles.size(); ++k) instance_role.insert(instance_role.end(), t.roles[k].count, static_cast<int>(k));
  std::vector<int> member_of(instance_role.size(), -1), instance_of(n, -1);
  std::function<bool(size_t, std::vector<bool>&)> augment = [&](size_t i, std::vector<bool>& seen) {
    for (size_t m = 0; m < n; ++m) {
      if (seen[m] || !can[m][instance_role[i]]) continue;
      seen[m] = true;
      if (instance_of[m] < 0 || augment(instance_of[m], seen)) {
        instance_of[m] = static_cast<int>(i);
        member_of[i] = static_cast<int>(m);
        return true;
      }
    }
    return false;
  };
  for (size_t i = 0; i < instance_role.size(); ++i) {
    std::vector<bool> seen(n, false);
    if (augment(i, seen)) continue;
    b.why = WhyUnfilled(t.roles[instance_role[i]], instance_role[i], can, why);
    return b;
  }
  for (size_t m = 0; m < n; ++m) {
    std::string role;
    if (instance_of[m] >= 0) {
      role = t.roles[instance_role[instance_of[m]]].name;
    } else {
      for (size_t k = 0; k < t.roles.size() && role.empty(); ++k) {
        if (can[m][k]) role = t.roles[k].name;
      }
      if (role.empty()) role = kSpareRole;
    }
    b.role_of[robots[m]] = role;
  }
  // The task's own robot (F1 navigates) standing aside as a spare would
  // report the task done with it where it started.
  const int own = RequiredMember(problem, t);
  const auto own_at = std::find(robots.begin(), robots.end(), own);
  if (own_at != robots.end() && b.role_of[own] == kSpareRole) {
    b.why = problem.robots[own].id + ", the task's own robot, can play none of its roles";
    const size_t m = static_cast<size_t>(own_at - robots.begin());
    for (size_t k = 0; k < t.roles.size(); ++k)
      b.why += (k == 0 ? ": " : "; ") + t.roles[k].name + ": " + why[m][k];
    return b;
  }
  b.ok = true;
  return b;
}

}  // namespace coalesce::allocation
