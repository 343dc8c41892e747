#include "allocation/iq_asymtre.h"

#include "allocation/requirements.h"
#include "allocation/task_views.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <sstream>

namespace coalesce::allocation {

namespace {

std::string PathOf(const Tree& node, const std::string& fallback) {
  return node.path().empty() ? fallback : node.path();
}

double Number(const Tree& node, const std::string& path, double lo, double hi, bool lo_open,
              const std::string& range) {
  if (node.kind() != Tree::Kind::kNumber) throw InputError(path, "a number " + range, node.Describe());
  const double v = node.AsNumber();
  if (v < lo || v > hi || (lo_open && v == lo)) {
    throw InputError(path, "a number " + range, node.Describe());
  }
  return v;
}

// Tree::CheckKeys, with `base` for nodes built without a path (tests, the
// live loop).
void CheckKeysAt(const Tree& t, const std::string& base, const std::vector<std::string>& allowed) {
  for (const auto& [k, v] : t.AsMap()) {
    if (std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    throw InputError(PathOf(v, base + "." + k), "one of the keys {" + list + "}",
                     "unknown key '" + k + "'");
  }
}

constexpr double kInf = std::numeric_limits<double>::infinity();

// Whether some robot of the team alone fills the task's needs (MeetsTask's
// needs condition: a coalition of one), busy or not.
bool OneRobotMeetsNeeds(const Problem& problem, int t) {
  const Task& task = problem.tasks[t];
  if (task.needs.empty()) return true;
  Problem one;
  one.space = problem.space;
  Task needs_only;
  // The task's own robot (RequireMember) is the executor the paper's
  // schemas already name (params.robot), not a need one robot must carry.
  std::copy_if(task.needs.begin(), task.needs.end(), std::back_inserter(needs_only.needs),
               [](const Need& n) { return !IsMemberNeed(n); });
  needs_only.constraints = task.constraints;
  one.tasks = {needs_only};
  for (const Robot& r : problem.robots) {
    Robot free = r;
    free.busy = false;
    one.robots = {free};
    if (MeetsTask(one, 0, {0})) return true;
  }
  return false;
}

std::string Fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

}  // namespace

double IqAsymtreConfig::Gamma(const std::string& task_type) const {
  auto it = success.find(task_type);
  return it == success.end() ? success_default : it->second;
}

IqAsymtreConfig ParseIqAsymtreParams(const Tree& params) {
  IqAsymtreConfig c;
  if (params.is_null()) return c;
  const std::string base = params.path().empty() ? "allocation.params" : params.path();
  if (!params.is_map()) throw InputError(base, "a map", params.Describe());
  CheckKeysAt(params, base, {"k", "reliability", "gps_quality", "min_quality", "require_comm", "costs",
                    "find_entity_quality", "success", "quality", "ims", "auction", "max_states"});
  for (const auto& [key, node] : params.AsMap()) {
    const std::string path = PathOf(node, base + "." + key);
    if (key == "k") {
      if (node.kind() != Tree::Kind::kNumber) throw InputError(path, "a whole number >= 0", node.Describe());
      c.k = static_cast<int>(node.AsInt(0, 64));
    } else if (key == "reliability") {
      c.model.reliability = Number(node, path, 0, 1, true, "in (0, 1]");
    } else if (key == "gps_quality") {
      c.model.gps_quality = Number(node, path, 0, 1, true, "in (0, 1]");
    } else if (key == "min_quality") {
      c.model.min_quality = Number(node, path, 0, 1, false, "in [0, 1)");
      if (c.model.min_quality >= 1) throw InputError(path, "a number in [0, 1)", node.Describe());
    } else if (key == "require_comm") {
      c.model.require_comm = node.AsBool();
    } else if (key == "find_entity_quality") {
      c.find_entity_quality = Number(node, path, 0, 1, true, "in (0, 1]");
    } else if (key == "ims") {
      c.ims = node.AsBool();
    } else if (key == "max_states") {
      if (node.kind() != Tree::Kind::kNumber) throw InputError(path, "a whole number >= 1", node.Describe());
      c.max_states = node.AsInt(1, 1000000000);
    } else if (key == "costs") {
      if (!node.is_map()) throw InputError(path, "a map", node.Describe());
      CheckKeysAt(node, path, {"motor", "sensor", "perceptual", "reduction", "communication", "find_entity",
                      "find_entity_per_m"});
      for (const auto& [ck, cn] : node.AsMap()) {
        const double v = Number(cn, PathOf(cn, path + "." + ck), 0, 1e12, false, ">= 0");
        if (ck == "motor") c.costs.motor = v;
        if (ck == "sensor") c.costs.sensor = v;
        if (ck == "perceptual") c.costs.perceptual = v;
        if (ck == "reduction") c.costs.reduction = v;
        if (ck == "communication") c.costs.communication = v;
        if (ck == "find_entity") c.find_entity_cost = v;
        if (ck == "find_entity_per_m") c.find_entity_cost_per_m = v;
      }
    } else if (key == "success") {
      if (!node.is_map()) throw InputError(path, "a map of task type -> exponent", node.Describe());
      for (const auto& [type, gn] : node.AsMap()) {
        const double g = Number(gn, PathOf(gn, path + "." + type), 0, 100, false, "in [0, 100]");
        if (type == "default") {
          c.success_default = g;
        } else {
          c.success[type] = g;
        }
      }
    } else if (key == "quality") {
      if (!node.is_map()) throw InputError(path, "a map", node.Describe());
      CheckKeysAt(node, path, {"a", "b"});
      for (const auto& [qk, qn] : node.AsMap()) {
        const double v = Number(qn, PathOf(qn, path + "." + qk), 0, 100, true, "in (0, 100]");
        (qk == "a" ? c.quality_a : c.quality_b) = v;
      }
    } else if (key == "auction") {
      if (!node.is_map()) throw InputError(path, "a map", node.Describe());
      CheckKeysAt(node, path, {"bid_wait"});
      if (const Tree* w = node.Find("bid_wait")) {
        c.bid_wait = Number(*w, PathOf(*w, path + ".bid_wait"), 0, 1e9, false, ">= 0");
      }
    }
  }
  return c;
}

std::vector<ParamSpec> IqAsymtreParamSpecs() {
  return {
      {"k", "integer", "0", "k >= 0", "maximum coalition size (non-super-additive bound); 0: any size"},
      {"reliability", "number", "0.8", "(0, 1]", "CS reliability factor multiplying each communicated instance's quality (Fig. 2)"},
      {"gps_quality", "number", "1", "(0, 1]", "information quality of F_G from a gps PS (section IV-A: 1)"},
      {"min_quality", "number", "0", "[0, 1)", "a sighting is usable only with quality above this"},
      {"require_comm", "bool", "true", "true|false", "a CS needs a comm device on both robots, within range"},
      {"costs.motor", "number", "1", ">= 0", "cost of each motor schema"},
      {"costs.sensor", "number", "1", ">= 0", "cost of an environmental sensor, per PS/EPS reading it"},
      {"costs.perceptual", "number", "1", ">= 0", "cost of a perceptual schema"},
      {"costs.reduction", "number", "0.5", ">= 0", "cost of a reduction schema (Table I)"},
      {"costs.communication", "number", "1", ">= 0", "cost of a communication schema"},
      {"costs.find_entity", "number", "2", ">= 0", "cost of the find-entity IMS"},
      {"costs.find_entity_per_m", "number", "0.5", ">= 0", "find-entity cost per metre to its target"},
      {"find_entity_quality", "number", "0.75", "(0, 1]", "sighting quality assumed once find-entity succeeds"},
      {"success.<type>", "number", "navigate 0.5, localize 1, track 2", "[0, 100]", "gamma of F(Q, type) = Q^gamma"},
      {"success.default", "number", "1", "[0, 100]", "gamma for task types not listed"},
      {"quality.a", "number", "2", "(0, 100]", "pose sensor model: distance exponent (when a device has no quality_a)"},
      {"quality.b", "number", "2", "(0, 100]", "pose sensor model: bearing exponent (when a device has no quality_b)"},
      {"ims", "bool", "true", "true|false", "run the IMS auction for tasks without beneficial bids"},
      {"auction.bid_wait", "number", "1", ">= 0", "s the auctioneer waits for bids in each phase"},
      {"max_states", "integer", "200000", ">= 1", "search budget per executor (coalition, chain end) states"},
  };
}

IqTaskSpec ParseIqTask(const Problem& problem, int t, const IqAsymtreConfig& config) {
  const Task& task = problem.tasks[t];
  IqTaskSpec spec;
  spec.gamma = config.Gamma(task.type);
  const std::string base =
      task.params.path().empty() ? "tasks[" + std::to_string(t) + "].params" : task.params.path();
  std::vector<std::string> ms;
  // A navigate task of one robot is the paper's go_to_goal; one whose roles
  // count more (a leader and its followers) gets an executor per role
  // instance like any task with roles (IqExecutorViews).
  // A task that states device needs no single robot carries (Chen et al.'s
  // area exploration: two cameras) is read through its roles too: one
  // executor cannot form a coalition that meets them.
  int instances = 0;
  for (const Role& role : task.roles) instances += role.count;
  if (task.type == "navigate" && instances <= 1 && (task.roles.empty() || OneRobotMeetsNeeds(problem, t))) {
    ms = {"go_to_goal"};
  }
  if (task.type == "localize") ms = {"localize"};
  int robot = -1;
  if (!task.params.is_null()) {
    if (!task.params.is_map()) throw InputError(base, "a map", task.params.Describe());
    CheckKeysAt(task.params, base, {"robot", "goal", "motor_schemas"});
    if (const Tree* r = task.params.Find("robot")) {
      const std::string& id = r->AsString();
      robot = problem.RobotIndex(id);
      if (robot < 0) throw InputError(PathOf(*r, base + ".robot"), "a robot id", r->Describe());
    }
    if (const Tree* g = task.params.Find("goal")) {
      const std::string path = PathOf(*g, base + ".goal");
      if (!g->is_list() || g->AsList().size() != 2) throw InputError(path, "[x, y]", g->Describe());
      for (const Tree& x : g->AsList()) x.AsNumber();
    }
    if (const Tree* m = task.params.Find("motor_schemas")) {
      const std::string path = PathOf(*m, base + ".motor_schemas");
      if (!m->is_list() || m->AsList().empty()) {
        throw InputError(path, "a non-empty list of go_to_goal | localize", m->Describe());
      }
      ms.clear();
      for (const Tree& x : m->AsList()) {
        const std::string& name = x.AsString();
        if (name != "go_to_goal" && name != "localize") {
          throw InputError(PathOf(x, path), "go_to_goal | localize", x.Describe());
        }
        if (std::find(ms.begin(), ms.end(), name) == ms.end()) ms.push_back(name);
      }
    }
  }
  spec.motor_schemas = ms;
  if (robot >= 0) {
    spec.executors = {robot};
  } else {
    for (int r = 0; r < static_cast<int>(problem.robots.size()); ++r) spec.executors.push_back(r);
  }
  return spec;
}

IqPoseVisibility::IqPoseVisibility(const std::vector<Robot>& robots, double a, double b)
    : robots_(robots), a_(a), b_(b) {}

std::optional<Sighting> IqPoseVisibility::Sees(int observer, int device, int target) const {
  if (observer == target) return std::nullopt;
  const Robot& o = robots_.at(observer);
  const Robot& t = robots_.at(target);
  if (!o.pose || !t.pose || device < 0 || device >= static_cast<int>(o.devices.size())) {
    return std::nullopt;
  }
  const Device& d = o.devices[device];
  // As GeometricVisibility: a device sees when it has a field of view and a range.
  if (!d.attributes.contains("fov") || !d.attributes.contains("range")) return std::nullopt;
  const double fov = d.Attr("fov");
  const double range = d.Attr("range");
  if (fov <= 0 || range <= 0) return std::nullopt;
  const double dx = t.pose->x - o.pose->x;
  const double dy = t.pose->y - o.pose->y;
  const double dist = std::hypot(dx, dy);
  auto wrap = [](double a) {
    a = std::remainder(a, 2 * std::numbers::pi);
    return a <= -std::numbers::pi ? a + 2 * std::numbers::pi : a;
  };
  const double bearing = wrap(std::atan2(dy, dx) - o.pose->theta);
  const double half = fov * std::numbers::pi / 360.0;
  if (dist > range || std::abs(bearing) > half) return std::nullopt;
  Sighting s;
  s.range = dist;
  s.bearing = bearing;
  s.relative_heading = wrap(t.pose->theta - o.pose->theta);
  // The device's own quality model (fiducial, camera: the table's) wins; a
  // kind without one (laser, sonar) uses the method's exponents.
  const double qa = d.attributes.contains("quality_a") ? d.Attr("quality_a") : a_;
  const double qb = d.attributes.contains("quality_b") ? d.Attr("quality_b") : b_;
  s.quality = std::clamp((1 - std::pow(dist / range, qa)) * (1 - std::pow(std::abs(bearing) / half, qb)),
                         0.0, 1.0);
  return s;
}

namespace {

// The schemas of a role's own pose (Zhang and Parker's navigation library,
// section IV): F_G(self)@self from a PS on each listed source kind that
// provides global position (gps, odometry), or from a teammate X through
// F_G(self) <= F_G(X) + F_R(self, X) with X's fiducial, camera or laser EPS
// and a CS. The paper's own library has gps only and no laser EPS; the role
// library is used for tasks with roles only, so the papers' files see the
// paper's library.
SchemaLibrary RoleLibrary(const SchemaCosts& costs, const std::vector<std::string>& sources) {
  SchemaLibrary nav = SchemaLibrary::Navigation(costs);
  SchemaLibrary lib;
  const auto listed = [&](const std::string& kind) {
    return std::find(sources.begin(), sources.end(), kind) != sources.end();
  };
  for (const Schema& schema : nav.schemas) {
    if (schema.name == "PS:gps-localization" && !listed("gps")) continue;
    lib.schemas.push_back(schema);
  }
  if (listed("odometry")) {
    lib.schemas.push_back(Schema{"PS:odometry-localization", SchemaKind::kPerceptual, "odometry", {},
                              InformationInstance{"F_G", {"s"}, "s"}, "",
                              costs.sensor + costs.perceptual});
  }
  lib.schemas.push_back(Schema{"EPS:laser", SchemaKind::kPerceptual, "laser", {},
                            InformationInstance{"F_R", {"X", "s"}, "s"}, "X",
                            costs.sensor + costs.perceptual});
  return lib;
}

// Everything one allocation call derives once from the problem and params.
struct Context {
  const Problem& problem;
  IqAsymtreConfig config;
  std::shared_ptr<const Visibility> owned;
  const Visibility* visibility = nullptr;
  SchemaLibrary library;
  std::vector<IqTaskSpec> specs;
  std::vector<int> solution_of;                 // task -> index into solutions (-1: none)
  std::vector<PotentialSolutions> solutions;
  std::vector<std::string> unsupported;         // task -> reason when no solution space
  // Tasks with roles and no motor schemas: one executor per role instance
  // (task_views.h, IqExecutorViews), its own pose from the role library of
  // its sources (RoleLibrary).
  std::vector<std::vector<IqExecutorView>> executors;  // task -> views (empty: schema task)
  // Role tasks: one view per role (instance 1, whatever its count: a
  // watcher, a follower), for the executors a coalition grows by (GrowForNeeds).
  std::vector<std::vector<IqExecutorView>> role_views;
  struct RoleSchemas {
    SchemaLibrary library;
    PotentialSolutions solutions;
  };
  std::map<std::vector<std::string>, RoleSchemas> role_schemas;  // own-pose sources -> schemas
  // Task -> the reward its bids are held against (ReadReward).
  std::vector<double> reward;

  Context(const Problem& p, const IqAsymtreConfig& c, const Visibility* given) : problem(p), config(c) {
    if (given != nullptr) {
      visibility = given;
    } else if (p.visibility) {
      visibility = p.visibility.get();
    } else {
      owned = std::make_shared<IqPoseVisibility>(p.robots, c.quality_a, c.quality_b);
      visibility = owned.get();
    }
    library = SchemaLibrary::Navigation(c.costs);
    std::map<std::vector<std::string>, int> cache;
    for (int t = 0; t < static_cast<int>(p.tasks.size()); ++t) {
      specs.push_back(ParseIqTask(p, t, c));
      unsupported.push_back("");
      solution_of.push_back(-1);
      const std::vector<std::string>& ms = specs.back().motor_schemas;
      executors.push_back({});
      role_views.push_back({});
      if (ms.empty() && !p.tasks[t].roles.empty()) {
        executors.back() = IqExecutorViews(p.tasks[t]);
        for (Role role : p.tasks[t].roles) {
          Task one;
          role.count = 1;
          one.roles = {role};
          role_views.back().push_back(IqExecutorViews(one).front());
        }
        std::vector<IqExecutorView> all = executors.back();
        all.insert(all.end(), role_views.back().begin(), role_views.back().end());
        for (const IqExecutorView& v : all) {
          if (v.own_pose_sources.empty() || role_schemas.count(v.own_pose_sources)) continue;
          RoleSchemas rs{RoleLibrary(c.costs, v.own_pose_sources), {}};
          rs.solutions = ExtractPotentialSolutions(rs.library,
                                                   BuildSolutionSpace(rs.library, {"go_to_goal"}));
          role_schemas.emplace(v.own_pose_sources, std::move(rs));
        }
        continue;
      }
      if (ms.empty()) {
        unsupported.back() = "task type '" + p.tasks[t].type + "' names no motor schemas";
        continue;
      }
      auto it = cache.find(ms);
      if (it == cache.end()) {
        const SolutionSpace space = BuildSolutionSpace(library, ms);
        solutions.push_back(ExtractPotentialSolutions(library, space));
        it = cache.emplace(ms, static_cast<int>(solutions.size()) - 1).first;
      }
      solution_of.back() = it->second;
    }
    for (int t = 0; t < static_cast<int>(p.tasks.size()); ++t) reward.push_back(ReadReward(t));
  }

  // The least expected cost any coalition could have for task t: its
  // cheapest potential solution at quality 1 (the motor schemas and the
  // cheapest terminal fragment; per executor for a task with roles). Every
  // executable coalition costs at least this (quality <= 1).
  double LeastExpectedCost(int t) const {
    const auto cheapest = [](const SchemaLibrary& lib, const PotentialSolutions& sol) {
      double motor = 0, terminal = kInf;
      for (int ms : sol.motor_schemas) motor += lib.schemas[ms].cost;
      for (const SolutionFragment& f : sol.terminals) {
        double c = 0;
        for (const SchemaUse& u : f.uses) c += lib.schemas[u.schema].cost;
        terminal = std::min(terminal, c);
      }
      return motor + terminal;
    };
    if (solution_of[t] >= 0) return cheapest(library, solutions[solution_of[t]]);
    double least = 0;
    for (const IqExecutorView& v : executors[t]) {
      least += static_cast<double>(v.perceived.size()) * (config.costs.sensor + config.costs.perceptual);
      if (v.own_pose_sources.empty()) {
        least += config.costs.motor;
      } else {
        const RoleSchemas& rs = role_schemas.at(v.own_pose_sources);
        least += cheapest(rs.library, rs.solutions);
      }
    }
    return least;
  }

  // Section III-B: a robot bids only when a coalition's expected cost is at
  // most the task's reward, in the schemas' cost units. A value below the
  // least expected cost of every coalition (LeastExpectedCost) cannot be such
  // a reward: no configuration of any team would ever make the task worth
  // doing, which a file would say by not listing it. It is a value in
  // another method's units (Chen et al.'s and Ren et al.'s files state 1,
  // which their methods never compare with a cost; a task without a value
  // has 0), so the task is read as worth any executable coalition: the
  // reward is unbounded and the auction still takes the lowest expected
  // cost. The papers' own rewards (40 to 1000 against costs of 3 to 30)
  // are read as stated.
  double ReadReward(int t) const {
    const double value = problem.tasks[t].value;
    if (!unsupported[t].empty()) return value;
    return value < LeastExpectedCost(t) ? kInf : value;
  }

  // The reward as the trace states it.
  std::string RewardText(int t) const {
    if (reward[t] != kInf) return Fmt(reward[t]);
    return "unbounded (value " + Fmt(problem.tasks[t].value) + " below the least expected cost " +
           Fmt(LeastExpectedCost(t)) + ": another method's units)";
  }
};

// One role task's bid (section III-B, Algorithm 2, for several executors):
// the role instances in order, each taking the free robot whose own
// executable solution (its own-pose chain from InstantiateOnRobots, plus an
// EPS for every other information need, which the executor perceives
// itself: the box, pucks or intruder are not robots, so no visibility query
// applies) has the lowest expected cost; ties go to the robot that adds most
// to a summed requirement still unmet (below), then to the one nearest the
// task's place (the paper's costs are the schemas', blind to where robots
// stand, so a team of one type ties everywhere; the nearest serves sooner),
// then to the lower index. The
// coalition is the union of the executors and their chains; its cost is the
// sum, its quality the product, and it must pass the common check
// (requirements.h: the task's needs, vectors, max_size).
struct RoleBid {
  std::string why;                     // "" when the coalition was formed
  InstantiatedSolution solution;       // chain: the executors, in instance order
  std::map<std::string, int> slots;    // "<role><i>" -> executor
};

// What the paper's schemas cannot express: a requirement the members' values
// add up to (bumper.force 55 from pushers of 5, 15 and 25). Per summed
// dimension with a requirement, the part `robots` leave unmet.
std::vector<double> UnmetSums(const Problem& p, int t, const std::vector<int>& robots) {
  const std::vector<double>& req = p.tasks[t].coalition_requires;
  std::vector<double> unmet(req.size(), 0.0);
  const std::vector<double> have = CombineResources(p, robots);
  for (size_t d = 0; d < req.size() && d < p.space.dimensions.size(); ++d) {
    if (p.space.dimensions[d].combine != Combine::kSum || req[d] <= 0) continue;
    unmet[d] = std::max(0.0, req[d] - (d < have.size() ? have[d] : 0.0));
  }
  return unmet;
}

// Whether `need` is one DeriveNeedsFromRoles gave the task (slot
// "<role><i>.<what>"), which every executor of its role instance fills by
// its view, or the task's own robot (RequireMember: params.robot, which this
// method makes the executor), rather than one the file states.
bool DerivedFromRoles(const Task& task, const Need& need) {
  if (IsMemberNeed(need)) return true;
  for (const Role& role : task.roles) {
    for (int i = 1; i <= role.count; ++i) {
      if (need.slot.rfind(role.name + std::to_string(i) + ".", 0) == 0) return true;
    }
  }
  return false;
}

// Whether the task states requirements of its own: a device need not
// derived from its roles, or a requirement vector.
bool StatesOwnRequirements(const Task& task) {
  const auto any = [](const std::vector<double>& v) {
    return std::any_of(v.begin(), v.end(), [](double x) { return x > 0; });
  };
  const bool stated_need = std::any_of(task.needs.begin(), task.needs.end(),
                                       [&](const Need& n) { return !DerivedFromRoles(task, n); });
  return stated_need || any(task.coalition_requires) || any(task.robot_requires);
}

// How many of robot `r`'s devices fill `need` (eq. 8 per device).
int Fills(const Robot& r, const Need& need) {
  return static_cast<int>(std::count_if(r.devices.begin(), r.devices.end(),
                                        [&](const Device& d) { return DeviceFillsNeed(d, need); }));
}

// What the paper's schemas cannot express and a coalition of executors still
// lacks: the unmet part of each summed requirement (UnmetSums), and per
// device need the task states (Chen et al.'s two cameras, a container of 30)
// the devices its members do not carry, each need counted on its own (the
// exact filling is MeetsTask's).
struct Shortfall {
  std::vector<double> sums;
  std::vector<std::pair<const Need*, int>> needs;  // need, devices missing
};

Shortfall ShortfallOf(const Problem& p, int t, const std::vector<int>& robots) {
  Shortfall s{UnmetSums(p, t, robots), {}};
  const Task& task = p.tasks[t];
  for (const Need& n : task.needs) {
    if (DerivedFromRoles(task, n)) continue;
    int have = 0;
    for (int r : robots) have += Fills(p.robots[r], n);
    if (have < n.count) s.needs.push_back({&n, n.count - have});
  }
  return s;
}

// The share of the shortfall robot `e` would cover: of each unmet sum, and
// of each unmet stated need.
double Covers(const Robot& e, const Shortfall& unmet, const std::vector<double>& req) {
  double share = 0;
  for (size_t d = 0; d < unmet.sums.size() && d < e.resources.size(); ++d) {
    if (unmet.sums[d] > 0) share += std::min(unmet.sums[d], e.resources[d]) / req[d];
  }
  for (const auto& [need, missing] : unmet.needs) {
    share += std::min(missing, Fills(e, *need)) / static_cast<double>(need->count);
  }
  return share;
}

double DistanceToPlace(const Robot& r, const Task& t) {
  if (!r.pose || !t.place) return kInf;
  return std::hypot(r.pose->x - t.place->x, r.pose->y - t.place->y);
}

struct ExecutorChoice {
  double expected = kInf;  // kInf: no free robot can execute the view
  double covers = 0;
  double distance = kInf;  // to the task's place; kInf when either is unknown
  InstantiatedSolution solution;
  std::string shortfall;   // the first refusal
};

// `must_cover`: only robots that cover part of the shortfall (a coalition
// grown for it).
ExecutorChoice ChooseExecutor(const Context& ctx, int t, const IqExecutorView& v, const std::vector<bool>& used,
                              const Shortfall& unmet, long long& states, bool must_cover = false) {
  const Problem& p = ctx.problem;
  const IqAsymtreConfig& cfg = ctx.config;
  const double gamma = ctx.specs[t].gamma;
  const double perceive = static_cast<double>(v.perceived.size()) * (cfg.costs.sensor + cfg.costs.perceptual);
  ExecutorChoice best;
  for (int e = 0; e < static_cast<int>(p.robots.size()); ++e) {
    if (used[e] || !p.tasks[t].Reaches(e)) continue;
    const double covers = Covers(p.robots[e], unmet, p.tasks[t].coalition_requires);
    if (must_cover && covers <= 0) continue;
    const std::string why = IqExecutorShortfall(p.robots[e], v);
    if (!why.empty()) {
      if (best.shortfall.empty()) best.shortfall = p.robots[e].id + ": " + why;
      continue;
    }
    std::vector<InstantiatedSolution> options;
    if (v.own_pose_sources.empty()) {
      options.push_back({{e}, {e}, {}, cfg.costs.motor, 1});
    } else {
      const Context::RoleSchemas& rs = ctx.role_schemas.at(v.own_pose_sources);
      const int k = v.own_pose_via_teammate ? cfg.k : 1;
      const Instantiation inst = InstantiateOnRobots(rs.library, rs.solutions, p, *ctx.visibility, cfg.model, e,
                                                     used, gamma, {k, cfg.max_states, ctx.reward[t]});
      states += inst.states;
      options = inst.solutions;
      if (options.empty() && best.shortfall.empty()) best.shortfall = p.robots[e].id + ": no own pose";
    }
    const double distance = DistanceToPlace(p.robots[e], p.tasks[t]);
    for (InstantiatedSolution& o : options) {
      o.cost += perceive;
      const double ex = ExpectedCost(o.cost, o.quality, gamma);
      const bool tie = ex == best.expected;
      if (ex < best.expected || (tie && covers > best.covers) ||
          (tie && covers == best.covers && distance < best.distance)) {
        best = {ex, covers, distance, o, best.shortfall};
      }
    }
  }
  return best;
}

void AddExecutor(const IqExecutorView& v, const InstantiatedSolution& chosen, std::vector<bool>& used, RoleBid& bid) {
  for (int r : chosen.robots) used[r] = true;
  bid.slots[v.role + std::to_string(v.instance)] = chosen.chain.front();
  bid.solution.chain.push_back(chosen.chain.front());
  bid.solution.robots.insert(bid.solution.robots.end(), chosen.robots.begin(), chosen.robots.end());
  bid.solution.cost += chosen.cost;
  bid.solution.quality *= chosen.quality;
}

bool Unmet(const std::vector<double>& unmet) {
  return std::any_of(unmet.begin(), unmet.end(), [](double u) { return u > 0; });
}

// While a summed requirement is unmet, further instances of the first role
// with devices of its own (a push's pushers), each the free executor that
// covers most of what is missing at the lowest expected cost, up to the
// task's max_size: the role's count is the fewest robots that could meet it
// (behaviors/live/task_roles_check.cc), not the fewest these free ones can.
void GrowForSums(const Context& ctx, int t, std::vector<bool>& used, long long& states, RoleBid& bid) {
  const Problem& p = ctx.problem;
  const auto role = std::find_if(ctx.executors[t].begin(), ctx.executors[t].end(),
                                 [](const IqExecutorView& v) { return !v.needs.empty(); });
  if (role == ctx.executors[t].end()) return;
  IqExecutorView more = *role;
  for (const IqExecutorView& v : ctx.executors[t]) more.instance = std::max(more.instance, v.instance);
  const int max_size = p.tasks[t].max_size > 0 ? p.tasks[t].max_size : static_cast<int>(p.robots.size());
  for (Shortfall unmet = ShortfallOf(p, t, bid.solution.robots);
       Unmet(unmet.sums) && static_cast<int>(bid.solution.robots.size()) < max_size;
       unmet = ShortfallOf(p, t, bid.solution.robots)) {
    ++more.instance;
    const ExecutorChoice c = ChooseExecutor(ctx, t, more, used, unmet, states);
    if (c.expected == kInf || c.covers <= 0) return;
    AddExecutor(more, c.solution, used, bid);
  }
}

// The next instance of `role` in the bid (1 + the instances it has).
IqExecutorView NextInstance(const Context& ctx, int t, size_t role, const RoleBid& bid) {
  IqExecutorView v = ctx.role_views[t][role];
  while (bid.slots.count(v.role + std::to_string(v.instance))) ++v.instance;
  return v;
}

// While a device need the task states is unmet (Chen et al.'s area search
// asks for two cameras, its pushers carry one), one more executor: of
// whichever role (a box push's watcher, a navigate task's follower) has a
// free robot covering part of it at the lowest expected cost (ties: covers
// most, then nearest, then the first role), up to the task's max_size. The
// schemas say what an executor needs to run its motor schema; the stated
// needs say what the coalition must bring, which Zhang and Parker's tasks
// did not state.
void GrowForNeeds(const Context& ctx, int t, std::vector<bool>& used, long long& states, RoleBid& bid) {
  const Problem& p = ctx.problem;
  const int max_size = p.tasks[t].max_size > 0 ? p.tasks[t].max_size : static_cast<int>(p.robots.size());
  for (Shortfall unmet = ShortfallOf(p, t, bid.solution.robots);
       !unmet.needs.empty() && static_cast<int>(bid.solution.robots.size()) < max_size;
       unmet = ShortfallOf(p, t, bid.solution.robots)) {
    ExecutorChoice best;
    IqExecutorView best_view;
    for (size_t r = 0; r < ctx.role_views[t].size(); ++r) {
      const IqExecutorView v = NextInstance(ctx, t, r, bid);
      const ExecutorChoice c = ChooseExecutor(ctx, t, v, used, unmet, states, true);
      if (c.expected == kInf) continue;
      const bool tie = c.expected == best.expected;
      if (c.expected < best.expected || (tie && c.covers > best.covers) ||
          (tie && c.covers == best.covers && c.distance < best.distance)) {
        best = c;
        best_view = v;
      }
    }
    if (best.expected == kInf) return;
    AddExecutor(best_view, best.solution, used, bid);
  }
}

RoleBid BidForRoles(const Context& ctx, int t, const std::vector<bool>& taken, long long& states) {
  const Problem& p = ctx.problem;
  RoleBid bid;
  bid.solution.quality = 1;
  std::vector<bool> used = taken;
  for (const IqExecutorView& v : ctx.executors[t]) {
    const ExecutorChoice c = ChooseExecutor(ctx, t, v, used, ShortfallOf(p, t, bid.solution.robots), states);
    if (c.expected == kInf) {
      bid.why = "no free robot can execute role " + v.role + std::to_string(v.instance) +
                (c.shortfall.empty() ? "" : " (first refusal " + c.shortfall + ")");
      return bid;
    }
    AddExecutor(v, c.solution, used, bid);
  }
  GrowForSums(ctx, t, used, states, bid);
  GrowForNeeds(ctx, t, used, states, bid);
  std::sort(bid.solution.robots.begin(), bid.solution.robots.end());
  std::string why;
  if (!MeetsTask(p, t, bid.solution.robots, &why)) bid.why = "the role coalition fails the task: " + why;
  return bid;
}

CoalitionCounts Count(const Context& ctx, int k) {
  CoalitionCounts counts;
  const Problem& p = ctx.problem;
  const int n = static_cast<int>(p.robots.size());
  std::vector<bool> excluded(n);
  for (int r = 0; r < n; ++r) excluded[r] = p.robots[r].busy;
  InstantiationLimits limits{k, ctx.config.max_states};
  InstantiationModel feasibility = ctx.config.model;
  feasibility.ignore_configuration = true;
  // Coalitions are told apart by their robot sets: as 64-bit masks over the
  // team when it is small enough, else as sorted lists.
  std::vector<uint64_t> small[2];
  std::vector<std::vector<int>> large[2];
  for (int t = 0; t < static_cast<int>(p.tasks.size()); ++t) {
    if (ctx.solution_of[t] < 0) continue;
    const PotentialSolutions& sol = ctx.solutions[ctx.solution_of[t]];
    bool enabled = false;
    for (int e : ctx.specs[t].executors) {
      for (int which = 0; which < 2; ++which) {
        std::vector<int> robots;
        std::vector<uint64_t> masks;
        counts.complete &= CollectCoalitionMasks(ctx.library, sol, p, *ctx.visibility,
                                                 which == 0 ? feasibility : ctx.config.model, e,
                                                 excluded, limits, robots, masks);
        if (which == 1 && !masks.empty()) enabled = true;
        for (uint64_t mask : masks) {
          if (n <= 64) {
            uint64_t global = 0;
            for (uint64_t bits = mask; bits; bits &= bits - 1) {
              global |= uint64_t{1} << robots[__builtin_ctzll(bits)];
            }
            small[which].push_back(global);
          } else {
            std::vector<int> c;
            for (uint64_t bits = mask; bits; bits &= bits - 1) c.push_back(robots[__builtin_ctzll(bits)]);
            std::sort(c.begin(), c.end());
            large[which].push_back(std::move(c));
          }
        }
      }
    }
    if (enabled) ++counts.tasks_enabled;
  }
  long long total[2];
  for (int which = 0; which < 2; ++which) {
    std::sort(small[which].begin(), small[which].end());
    std::sort(large[which].begin(), large[which].end());
    total[which] =
        static_cast<long long>(std::unique(small[which].begin(), small[which].end()) - small[which].begin()) +
        static_cast<long long>(std::unique(large[which].begin(), large[which].end()) - large[which].begin());
  }
  counts.feasible = total[0];
  counts.executable = total[1];
  return counts;
}

// A hypothesis for the IMS phase: `observer` has found `target`, and sees it
// with the given quality through every device of the kinds that sense.
class FoundEntity : public Visibility {
 public:
  FoundEntity(const Visibility& base, int observer, int target, double quality)
      : base_(base), observer_(observer), target_(target), quality_(quality) {}
  std::optional<Sighting> Sees(int observer, int device, int target) const override {
    if (observer == observer_ && target == target_) {
      Sighting s;
      s.quality = quality_;
      return s;
    }
    return base_.Sees(observer, device, target);
  }

 private:
  const Visibility& base_;
  int observer_, target_;
  double quality_;
};

std::vector<int> Sorted(std::vector<int> v) {
  std::sort(v.begin(), v.end());
  return v;
}

}  // namespace

CoalitionCounts CountCoalitions(const Problem& problem, const Visibility& visibility,
                                const IqAsymtreConfig& config) {
  const Context ctx(problem, config, &visibility);
  return Count(ctx, config.k);
}

Result IqAsymtre::Allocate(const Problem& problem, const Tree& params) const {
  const Context ctx(problem, ParseIqAsymtreParams(params), nullptr);
  const IqAsymtreConfig& cfg = ctx.config;
  const Problem& p = problem;
  const int n_robots = static_cast<int>(p.robots.size());
  const int n_tasks = static_cast<int>(p.tasks.size());
  Result result;
  result.method = "iq-asymtre";

  // Table II figures for this snapshot.
  const CoalitionCounts counts = Count(ctx, cfg.k);
  result.stats.feasible = counts.feasible;
  result.stats.executable = counts.executable;
  result.stats.extra["tasks_enabled"] = counts.tasks_enabled;
  result.stats.extra["counts_complete"] = counts.complete ? 1 : 0;

  // A robot is taken once it is busy, wins a coalition, or carries an
  // information task: a robot wins one bid at a time (section III-B).
  std::vector<bool> taken(n_robots);
  for (int r = 0; r < n_robots; ++r) taken[r] = p.robots[r].busy;
  auto free_count = [&] {
    return static_cast<long long>(std::count(taken.begin(), taken.end(), false));
  };

  // Tasks in announcement order: higher priority first, then file order.
  std::vector<int> order;
  for (int t = 0; t < n_tasks; ++t) order.push_back(t);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return p.tasks[a].priority > p.tasks[b].priority; });

  std::vector<std::string> reason(n_tasks);
  std::vector<bool> assigned(n_tasks, false), announced(n_tasks, false);
  for (int t = 0; t < n_tasks; ++t) {
    if (!ctx.unsupported[t].empty()) {
      reason[t] = ctx.unsupported[t];
      assigned[t] = true;  // never announced; reported unassigned below
    }
  }

  struct Bid {
    int task;
    int executor;
    InstantiatedSolution solution;
    double expected;
    std::map<std::string, int> roles;  // role tasks: "<role><i>" -> executor
  };
  std::vector<std::string> role_reason(n_tasks);
  bool truncated = false;
  int round = 0;
  // Algorithm 1, Easy Auction: announce the tasks whose preconditions hold;
  // robots (Algorithm 2) search executable coalitions and bid; the auctioneer
  // assigns; tasks that lost only to conflicts are announced again.
  for (bool progress = true; progress;) {
    progress = false;
    std::vector<int> announce;
    for (int t : order) {
      if (!assigned[t] && !announced[t]) announce.push_back(t);
    }
    if (announce.empty()) break;
    ++round;
    const double at = p.time + round * cfg.bid_wait;
    std::vector<Bid> bids;
    std::vector<double> lowest(n_tasks, kInf);
    std::vector<int> executable_count(n_tasks, 0);
    for (int t : announce) {
      result.stats.messages += free_count();
      if (!ctx.executors[t].empty()) {
        long long states = 0;
        RoleBid rb = BidForRoles(ctx, t, taken, states);
        result.stats.generated += states;
        if (!rb.why.empty()) {
          role_reason[t] = rb.why;
          result.trace.push_back({"Algorithm 2: Easy Auction bid", t, {}, "dropped", rb.why, 0});
          continue;
        }
        ++result.stats.evaluated;
        ++result.stats.executable;
        ++executable_count[t];
        const double expected = ExpectedCost(rb.solution.cost, rb.solution.quality, ctx.specs[t].gamma);
        lowest[t] = std::min(lowest[t], expected);
        const bool beneficial = expected <= ctx.reward[t];
        std::string roles;
        for (const auto& [slot, r] : rb.slots) roles += (roles.empty() ? "" : ", ") + slot + " " + p.robots[r].id;
        result.trace.push_back({"Algorithm 2: Easy Auction bid", t, rb.solution.robots,
                                beneficial ? "submitted" : "dropped",
                                "roles " + roles + ": quality " + Fmt(rb.solution.quality) +
                                    ", cost " + Fmt(rb.solution.cost) + ", expected cost " +
                                    Fmt(expected) + (beneficial ? " <= reward " : " > reward ") +
                                    ctx.RewardText(t),
                                expected});
        if (!beneficial) continue;
        ++result.stats.messages;
        bids.push_back({t, rb.solution.chain.front(), rb.solution, expected, rb.slots});
        continue;
      }
      const PotentialSolutions& sol = ctx.solutions[ctx.solution_of[t]];
      int traced = 0;
      for (int e : ctx.specs[t].executors) {
        if (taken[e] || !p.tasks[t].Reaches(e)) continue;
        const Instantiation inst =
            InstantiateOnRobots(ctx.library, sol, p, *ctx.visibility, cfg.model, e, taken,
                                ctx.specs[t].gamma, {cfg.k, cfg.max_states, ctx.reward[t]});
        truncated |= inst.truncated;
        result.stats.generated += inst.states;
        for (const InstantiatedSolution& s : inst.solutions) {
          // The schemas judge what the motor schema needs; a requirement the
          // task states itself (Ren et al.'s robot_requires) is the common
          // check's, as for a role coalition.
          std::string why;
          if (StatesOwnRequirements(p.tasks[t]) && !MeetsTask(p, t, s.robots, &why)) {
            if (role_reason[t].empty()) role_reason[t] = "no executable coalition meets the task: " + why;
            continue;
          }
          ++result.stats.evaluated;
          ++executable_count[t];
          const double expected = ExpectedCost(s.cost, s.quality, ctx.specs[t].gamma);
          lowest[t] = std::min(lowest[t], expected);
          const bool beneficial = expected <= ctx.reward[t];
          if (traced < 50) {
            ++traced;
            result.trace.push_back({"Algorithm 2: Easy Auction bid", t, s.robots,
                                    beneficial ? "submitted" : "dropped",
                                    "quality " + Fmt(s.quality) + ", cost " + Fmt(s.cost) +
                                        ", expected cost " + Fmt(expected) +
                                        (beneficial ? " <= reward " : " > reward ") +
                                        ctx.RewardText(t),
                                    expected});
          }
          if (!beneficial) continue;
          ++result.stats.messages;
          bids.push_back({t, e, s, expected, {}});
        }
      }
    }
    std::stable_sort(bids.begin(), bids.end(), [&](const Bid& a, const Bid& b) {
      const Task& ta = p.tasks[a.task];
      const Task& tb = p.tasks[b.task];
      if (ta.priority != tb.priority) return ta.priority > tb.priority;
      const double na = ctx.reward[a.task] - a.expected, nb = ctx.reward[b.task] - b.expected;
      if (na != nb) return na > nb;
      if (a.expected != b.expected) return a.expected < b.expected;
      if (a.solution.robots.size() != b.solution.robots.size()) {
        return a.solution.robots.size() < b.solution.robots.size();
      }
      if (a.task != b.task) return a.task < b.task;
      return a.solution.robots < b.solution.robots;
    });
    // Tasks are announced by priority (Algorithm 1's announcement order): a
    // task whose every bid lost to a conflict this round bids first in the
    // next, with the robots left, before any task of lower priority is
    // awarded (Chen et al.'s area exploration lost its cameras to the
    // search's coalition; the transport, of lower priority, would have taken
    // the two left in the same round).
    std::vector<bool> had_bid(n_tasks, false);
    bool held = false;
    for (size_t i = 0; i < bids.size(); ++i) {
      const Bid& b = bids[i];
      if (i > 0 && p.tasks[b.task].priority < p.tasks[bids[i - 1].task].priority) {
        for (size_t j = 0; j < i; ++j) held |= !assigned[bids[j].task];
      }
      had_bid[b.task] = true;
      if (assigned[b.task] || held) continue;
      bool free = true;
      for (int r : b.solution.robots) free &= !taken[r];
      if (!free) continue;
      for (int r : b.solution.robots) taken[r] = true;
      assigned[b.task] = true;
      progress = true;
      ++result.stats.messages;
      Assignment a;
      a.task = b.task;
      a.robots = b.solution.robots;
      a.score = b.solution.quality;
      a.score_name = "coalition_quality";
      if (b.roles.empty()) {
        a.leader = b.solution.chain.back();
        a.chain = b.solution.chain;
      } else {
        // Several executors: no single chain; each role instance's robot.
        a.leader = b.executor;
        a.slots = b.roles;
        a.details["executors"] = static_cast<double>(b.roles.size());
      }
      a.details["expected_cost"] = b.expected;
      a.details["cost"] = b.solution.cost;
      if (ctx.reward[b.task] != kInf) a.details["reward"] = ctx.reward[b.task];
      a.details["success_ratio"] = SuccessRatio(b.solution.quality, ctx.specs[b.task].gamma);
      a.details["executor"] = b.executor;
      a.details["awarded_at"] = at;
      std::string chain;
      for (int r : b.solution.chain) chain += (chain.empty() ? "" : " <- ") + p.robots[r].id;
      if (!b.roles.empty()) {
        chain.clear();
        for (const auto& [slot, r] : b.roles) chain += (chain.empty() ? "" : ", ") + slot + " " + p.robots[r].id;
      }
      result.trace.push_back({"Algorithm 1: Easy Auction award", b.task, a.robots, "selected",
                              (b.roles.empty() ? "chain " : "roles ") + chain + ", expected cost " + Fmt(b.expected) +
                                  ", quality " + Fmt(b.solution.quality),
                              b.expected});
      result.assignments.push_back(std::move(a));
    }
    for (int t : announce) {
      if (assigned[t] || had_bid[t]) continue;
      // No bid, or none beneficial: the task moves to the announced list.
      announced[t] = true;
      if (executable_count[t] == 0) {
        reason[t] = role_reason[t].empty() ? "no executable coalition" : role_reason[t];
      } else {
        reason[t] = "no beneficial bid: lowest expected cost " + Fmt(lowest[t]) + " > reward " +
                    ctx.RewardText(t);
      }
      result.trace.push_back({"Algorithm 1: to announced list", t, {}, "announced", reason[t], 0});
    }
    for (int t : announce) {
      if (!assigned[t] && had_bid[t] && !progress) {
        reason[t] = "every bid lost: its robots serve other coalitions";
        announced[t] = true;
      }
    }
  }

  // Algorithm 1, IMS Auction: robots reason about alternative ways to
  // retrieve the missing input information (Fig. 3) and submit information
  // task requests; the auctioneer auctions them (Easy Auction) and makes them
  // preconditions of the initiating task in the partial-order plan.
  int information_tasks = 0;
  if (cfg.ims) {
    struct Request {
      int task;
      int executor;
      int provider;
      int observer;
      int target;
      double info_cost;
      double enabled_cost;
      double enabled_quality;
      double enabled_expected;
      double total;
      double distance;
    };
    std::vector<Request> requests;
    const double at = p.time + (round + 1) * cfg.bid_wait;
    for (int t : order) {
      if (assigned[t] || !announced[t]) continue;
      // Role tasks: the executors perceive their task's entity themselves;
      // an information task (find-entity) is planned for one executor's
      // own-pose link only, which the Easy phase already searched.
      if (!ctx.executors[t].empty()) continue;
      result.stats.messages += free_count();
      const PotentialSolutions& sol = ctx.solutions[ctx.solution_of[t]];
      double motor = 0;
      for (int ms : sol.motor_schemas) motor += ctx.library.schemas[ms].cost;
      for (int e : ctx.specs[t].executors) {
        if (taken[e] || !p.tasks[t].Reaches(e)) continue;
        for (int provider = 0; provider < n_robots; ++provider) {
          if (provider == e || taken[provider]) continue;
          const std::vector<Label> terminal =
              InstantiateTerminal(ctx.library, sol, p, cfg.model, provider);
          if (terminal.empty()) continue;
          // Only a link that is missing now is worth an information task.
          if (!InstantiateStep(ctx.library, sol, p, *ctx.visibility, cfg.model, e, provider).empty()) {
            continue;
          }
          for (const auto& [observer, target] : {std::pair{e, provider}, std::pair{provider, e}}) {
            const FoundEntity found(*ctx.visibility, observer, target, cfg.find_entity_quality);
            const std::vector<Label> link =
                InstantiateStep(ctx.library, sol, p, found, cfg.model, e, provider);
            double best = kInf, best_cost = 0, best_quality = 0;
            for (const Label& l : link) {
              for (const Label& term : terminal) {
                const double cost = motor + l.cost + term.cost;
                const double q = l.quality * term.quality;
                const double ex = ExpectedCost(cost, q, ctx.specs[t].gamma);
                if (ex < best) {
                  best = ex;
                  best_cost = cost;
                  best_quality = q;
                }
              }
            }
            if (best == kInf) continue;
            double distance = 0;
            if (p.robots[observer].pose && p.robots[target].pose) {
              distance = std::hypot(p.robots[observer].pose->x - p.robots[target].pose->x,
                                    p.robots[observer].pose->y - p.robots[target].pose->y);
            }
            const double info_cost = cfg.find_entity_cost + cfg.find_entity_cost_per_m * distance;
            const double total = info_cost + best;
            const bool beneficial = total <= ctx.reward[t];
            result.trace.push_back(
                {"Algorithm 2: IMS Auction information task request", t, Sorted({observer, target}),
                 beneficial ? "submitted" : "dropped",
                 "find-entity by " + p.robots[observer].id + " for " + p.robots[target].id +
                     " (provider " + p.robots[provider].id + "): task cost " + Fmt(info_cost) +
                     " + enabled expected cost " + Fmt(best) +
                     (beneficial ? " <= reward " : " > reward ") + ctx.RewardText(t),
                 total});
            if (!beneficial) continue;
            ++result.stats.messages;
            requests.push_back({t, e, provider, observer, target, info_cost, best_cost,
                                best_quality, best, total, distance});
          }
        }
      }
    }
    // The information tasks are auctioned in an Easy Auction: every request
    // is a bid by its observer; per initiating task the cheapest with free
    // robots wins.
    std::stable_sort(requests.begin(), requests.end(), [&](const Request& a, const Request& b) {
      const Task& ta = p.tasks[a.task];
      const Task& tb = p.tasks[b.task];
      if (ta.priority != tb.priority) return ta.priority > tb.priority;
      if (a.total != b.total) return a.total < b.total;
      if (a.task != b.task) return a.task < b.task;
      if (a.observer != b.observer) return a.observer < b.observer;
      return a.target < b.target;
    });
    std::vector<bool> planned(n_tasks, false);
    std::vector<bool> searching(n_robots, false);
    for (const Request& r : requests) {
      if (planned[r.task] || taken[r.observer] || searching[r.observer]) continue;
      planned[r.task] = true;
      searching[r.observer] = true;
      ++information_tasks;
      result.stats.messages += free_count() + 1;  // announcement of the new task, the award
      PlanStep step;
      step.id = "find-entity:" + p.robots[r.observer].id + "->" + p.robots[r.target].id;
      step.type = "find-entity";
      step.robots = {r.observer};
      step.target = r.target;
      step.enables = r.task;
      step.score = r.info_cost;
      step.details["provider"] = r.provider;
      step.details["executor"] = r.executor;
      step.details["distance"] = r.distance;
      step.details["enabled_cost"] = r.enabled_cost;
      step.details["enabled_quality"] = r.enabled_quality;
      step.details["enabled_expected_cost"] = r.enabled_expected;
      step.details["total_cost"] = r.total;
      step.details["awarded_at"] = at + cfg.bid_wait;
      reason[r.task] = "no executable coalition now: waits on " + step.id +
                       " (a precondition in the partial-order plan)";
      result.trace.push_back({"Algorithm 1: Easy Auction award (information task)", r.task,
                              step.robots, "selected",
                              step.id + " enables " + p.tasks[r.task].id + "; expected cost " +
                                  Fmt(r.total),
                              r.total});
      result.plan.push_back(std::move(step));
    }
  }
  result.stats.extra["information_tasks"] = information_tasks;
  result.stats.extra["easy_rounds"] = round;
  result.stats.extra["search_truncated"] = truncated ? 1 : 0;

  for (int t = 0; t < n_tasks; ++t) {
    bool done = false;
    for (const Assignment& a : result.assignments) done |= a.task == t;
    if (!done) result.unassigned.push_back({t, reason[t].empty() ? "no coalition formed" : reason[t]});
  }
  for (int r = 0; r < n_robots; ++r) {
    bool used = false;
    for (const Assignment& a : result.assignments) {
      used |= std::find(a.robots.begin(), a.robots.end(), r) != a.robots.end();
    }
    if (!used) result.idle.push_back(r);
  }
  return result;
}

void RegisterIqAsymtre(Registry& registry) {
  registry.Register({"iq-asymtre",
                     "IQ-ASyMTRe (Zhang and Parker): executable coalitions from schemas and live "
                     "sensing, expected cost vs reward, Easy and IMS auctions with find-entity plans",
                     IqAsymtreParamSpecs(), [] { return std::make_unique<IqAsymtre>(); },
                     [](const Problem& problem, const Tree& params) {
                       const IqAsymtreConfig config = ParseIqAsymtreParams(params);
                       for (int t = 0; t < static_cast<int>(problem.tasks.size()); ++t) {
                         ParseIqTask(problem, t, config);
                       }
                     }});
}

}  // namespace coalesce::allocation
