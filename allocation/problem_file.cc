#include "allocation/problem_file.h"

#include <map>
#include <memory>

#include "allocation/device_attributes.h"
#include "allocation/method.h"
#include "allocation/tree_reader.h"
#include "allocation/visibility.h"

namespace coalesce::allocation {
namespace {

using read::Fail;
using read::Find;
using read::Get;

// Keys of a scenario that belong to the simulator and the run: accepted and
// ignored by `coalesce allocate`.
const std::vector<std::string> kScenarioKeys = {
    "world",       "engine", "seed",    "duration",      "run",         "objects",
    "obstacles",   "arena",  "physics", "faults",        "controllers", "render",
    "description", "script", "record",  "fault_monitor", "jams"};
// Task keys that belong to the task's behavior in a scenario (ignored here).
const std::vector<std::string> kBehaviorTaskKeys = {
    "target",  "distance",  "area",  "radius", "deadline", "goal",   "route",
    "objects", "direction", "posts", "count",  "color",    "numbers", "after"};

std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

Combine ParseCombine(const Tree& n) {
  const std::string s = read::OneOf(n, {"sum", "max", "min"});
  if (s == "max") return Combine::kMax;
  if (s == "min") return Combine::kMin;
  return Combine::kSum;
}

Position ParsePose(const Tree& n) {
  if (!n.is_list() || (n.size() != 2 && n.size() != 3)) {
    Fail(n, "[x, y] or [x, y, theta] (m, m, rad)");
  }
  const std::vector<double> v = read::Numbers(n, 0);
  return Position{v[0], v[1], v.size() == 3 ? v[2] : 0.0};
}

// The simulator's colors, checked here so `coalesce allocate` rejects what
// `coalesce run` would.
void CheckColor(const Tree& n) {
  if (n.is_list()) {
    const size_t k = n.size();
    if (k != 3 && k != 4) Fail(n, "a color [r, g, b] with components in [0, 255]");
    for (const Tree& c : n.AsList()) read::NumberIn(c, 0, 255);
    return;
  }
  if (n.is_scalar()) return;  // a color name
  Fail(n, "a color [r, g, b] with components in [0, 255], or a color name");
}

// A device: kind, optional name and mount, every other key a numeric attribute.
Device ParseDevice(const Tree& n) {
  if (!n.is_map()) Fail(n, "a device map {kind: K, attribute: number, ...}");
  Device d;
  d.kind = read::String(Get(n, "kind"));
  for (const auto& [key, value] : read::Entries(n)) {
    if (key == "kind") continue;
    if (key == "name") {
      d.name = read::String(value);
    } else if (key == "mount") {
      if (!value.is_list() || (value.size() != 2 && value.size() != 3)) {
        Fail(value, "[x, y] or [x, y, theta] in the robot body frame");
      }
      read::Numbers(value, 0);
    } else if (key == "model") {
      // A camera's sensor model (geometric | rendered): the simulator's to
      // read and check (sim/world_file.cc); no resource of allocation's.
    } else {
      d.attributes[key] = read::NonNegativeNumber(value);
      if (auto bad = CheckDeviceAttribute(d.kind, key, d.attributes[key])) {
        Fail(value, bad->expected, bad->got);
      }
    }
  }
  ResolveDeviceDefaults(d.kind, d.attributes);  // the world loader's table
  return d;
}

std::vector<Device> ParseDevices(const Tree& n) {
  std::vector<Device> out;
  std::map<std::string, int> per_kind;
  for (const Tree& item : read::Items(n)) {
    Device d = ParseDevice(item);
    const int k = ++per_kind[d.kind];
    // The simulator's default naming: kind, kind_2, ...
    if (d.name.empty()) d.name = k == 1 ? d.kind : d.kind + "_" + std::to_string(k);
    for (const Device& other : out) {
      if (other.name == d.name) Fail(Get(item, "name"), "a device name unique on its robot");
    }
    out.push_back(d);
  }
  return out;
}

// A requirement map {dimension: number >= 0} as a vector over the space.
std::vector<double> ParseRequirementVector(const Tree& n, const ResourceSpace& space) {
  std::vector<double> v(space.dimensions.size(), 0.0);
  std::vector<std::string> dims;
  for (const auto& d : space.dimensions) dims.push_back(d.name);
  const std::string names = JoinNames(dims);
  for (const auto& [key, value] : read::Entries(n)) {
    const int d = space.DimensionIndex(key);
    if (d < 0) {
      Fail(value, "a declared resource dimension (" + (names.empty() ? "none" : names) + ")",
           "\"" + key + "\"");
    }
    v[d] = read::Number(value);
  }
  return v;
}

// A method name the registry knows.
std::string MethodName(const Tree& n) {
  const std::string name = read::String(n);
  if (Registry::Global().Find(name) == nullptr) {
    std::vector<std::string> names;
    for (const auto* m : Registry::Global().List()) names.push_back(m->name);
    Fail(n, "one of {" + JoinNames(names) + "}");
  }
  return name;
}

// A number, {approx: x, tol: t} or {min: a, max: b}.
void CheckMatcher(const Tree& n) {
  if (!n.is_map()) {
    read::Number(n);
    return;
  }
  read::CheckKeys(n, {"approx", "tol", "min", "max"});
  if (!Find(n, "approx") && !Find(n, "min") && !Find(n, "max")) {
    Fail(n, "a number, {approx: x, tol: t} or {min: a, max: b}");
  }
  if (Find(n, "tol") && !Find(n, "approx")) Get(n, "approx");
  for (const auto& [k, v] : read::Entries(n)) {
    if (k == "tol") {
      read::NonNegativeNumber(v);
    } else {
      read::Number(v);
    }
  }
}

// A section handed whole to a method or an evaluator: must be a map (or
// absent) and free of duplicate keys, as sim::Node::ToTree demanded.
Tree Section(const Tree& n, bool null_ok) {
  if (!n.is_map() && !(null_ok && n.is_null())) Fail(n, "a map");
  read::CheckPlainKeys(n);
  return n;
}

// One file's reading; each member reads one top-level section.
struct Reader {
  const WorldTree& world_tree;
  ProblemFile& out;

  void ResourceKinds(const Tree& rs) {
    for (const auto& [name, kind_node] : read::Entries(rs)) {
      read::CheckKeys(kind_node, {"rarity", "attributes"});
      ResourceKind kind;
      kind.name = name;
      if (auto r = Find(kind_node, "rarity"))
        kind.rarity = static_cast<int>(read::Int(*r, 1, 1000000));
      if (auto attrs = Find(kind_node, "attributes")) {
        for (const auto& [attr_name, a] : read::Entries(*attrs)) {
          read::CheckKeys(a, {"max", "combine"});
          AttributeSpec spec;
          spec.name = attr_name;
          if (auto m = Find(a, "max")) spec.max = read::PositiveNumber(*m);
          if (auto c = Find(a, "combine")) spec.combine = ParseCombine(*c);
          kind.attributes.push_back(spec);
        }
      }
      out.problem.space.kinds.push_back(kind);
    }
  }

  void PlainDimensions(const Tree& plain) {
    for (const auto& [name, dim] : read::Entries(plain)) {
      read::CheckKeys(dim, {"combine", "max"});
      ResourceSpace::Dimension d;
      d.name = name;
      if (auto c = Find(dim, "combine")) d.combine = ParseCombine(*c);
      if (auto m = Find(dim, "max")) d.max = read::NonNegativeNumber(*m);
      out.problem.space.dimensions.push_back(d);
    }
  }

  void Space(const Tree& root) {
    const Tree* rs = Find(root, "resource_space");
    const Tree* plain = Find(root, "resources");
    if (rs && plain) Fail(*plain, "either resource_space or resources, not both", "both");
    if (rs) {
      ResourceKinds(*rs);
    } else if (plain) {
      PlainDimensions(*plain);
    }
    FinishResourceSpace(out.problem.space);
  }

  static void RobotTypes(const Tree& root, std::map<std::string, std::vector<Device>>& types) {
    const Tree* rt = Find(root, "robot_types");
    if (!rt) return;
    for (const auto& [name, t] : read::Entries(*rt)) {
      read::CheckKeys(t, {"body", "color", "devices"});
      if (auto body = Find(t, "body")) {
        if (!body->is_map()) Fail(*body, "a map (the simulator's body description)");
      }
      if (auto color = Find(t, "color")) CheckColor(*color);
      types[name] = {};
      if (auto devs = Find(t, "devices")) types[name] = ParseDevices(*devs);
    }
  }

  // A scenario's team is the world file's, as `coalesce run` builds it: the
  // world's robot types with the scenario's added or replacing them by name,
  // and the world's robots unless the scenario lists its own. Only the device
  // form reads them: the devices are what the resource space classifies.
  const Tree* World(const Tree& root) {
    const Tree* w = Find(root, "world");
    if (!w || !w->is_scalar() || out.problem.space.kinds.empty() || !world_tree) return nullptr;
    const Tree* world = world_tree(read::String(*w));
    return world != nullptr && world->is_map() ? world : nullptr;
  }

  // A robot's devices or resources, by the form the file declares.
  void Capabilities(const Tree& rn, Robot& r, bool plain) {
    const Tree* devs = Find(rn, "devices");
    const Tree* res = Find(rn, "resources");
    if (devs && Find(rn, "type")) Fail(*devs, "devices or a type, not both", "both");
    if (devs) r.devices = ParseDevices(*devs);
    if (res) {
      if (!plain) {
        Fail(*res, "devices (the file declares resource_space; resources belong to the plain form)",
             "resources");
      }
      r.resources = ParseRequirementVector(*res, out.problem.space);
      // Negative capacities are reported by ValidateProblem with this path.
    } else if (plain) {
      r.resources.assign(out.problem.space.dimensions.size(), 0.0);
      if (devs) Fail(*devs, "resources (the file declares the plain form)", "devices");
    } else {
      DeriveRobotResources(out.problem.space, r);
    }
  }

  Robot ReadRobot(const Tree& rn, const std::map<std::string, std::vector<Device>>& types,
                  bool plain) {
    read::CheckKeys(rn, {"id", "type", "devices", "resources", "pose", "group", "busy", "fiducial",
                         "fiducial_id", "color", "controller"});
    Robot r;
    r.id = read::String(Get(rn, "id"));
    if (auto type = Find(rn, "type")) {
      r.type = read::String(*type);
      auto it = types.find(r.type);
      if (it == types.end()) {
        std::vector<std::string> names;
        for (const auto& [k, v] : types) names.push_back(k);
        Fail(*type, "a type declared in robot_types (" +
                        (names.empty() ? "none" : JoinNames(names)) + ")");
      }
      r.devices = it->second;
    }
    Capabilities(rn, r, plain);
    if (auto pose = Find(rn, "pose")) r.pose = ParsePose(*pose);
    if (auto group = Find(rn, "group")) r.group = read::Strings(*group);
    if (auto busy = Find(rn, "busy")) r.busy = read::Bool(*busy);
    if (auto fid = Find(rn, "fiducial")) read::Int(*fid, 0, 1000000000);
    if (auto fid = Find(rn, "fiducial_id")) read::Int(*fid, -1, 1000000000);
    if (auto color = Find(rn, "color")) CheckColor(*color);
    if (auto ctl = Find(rn, "controller")) read::String(*ctl);
    return r;
  }

  void Robots(const Tree& root) {
    std::map<std::string, std::vector<Device>> types;
    const Tree* world = World(root);
    if (world) RobotTypes(*world, types);
    RobotTypes(root, types);
    const bool plain = out.problem.space.kinds.empty() && !out.problem.space.dimensions.empty();
    const Tree* robots = Find(root, "robots");
    if (!robots && world) robots = Find(*world, "robots");
    if (!robots) return;
    for (const Tree& rn : read::Items(*robots))
      out.problem.robots.push_back(ReadRobot(rn, types, plain));
  }

  static Need ReadNeed(const Tree& nn) {
    read::CheckKeys(nn, {"slot", "kind", "count", "min", "weight"});
    Need need;
    if (auto s = Find(nn, "slot")) need.slot = read::String(*s);
    need.kind = read::String(Get(nn, "kind"));
    if (auto c = Find(nn, "count")) need.count = static_cast<int>(read::Int(*c, 0, 1000000));
    if (auto m = Find(nn, "min")) {
      for (const auto& [key, v] : read::Entries(*m)) need.min[key] = read::Number(v);
    }
    if (auto w = Find(nn, "weight")) need.weight = read::NonNegativeNumber(*w);
    return need;
  }

  static Constraint ReadConstraint(const Tree& cn) {
    read::CheckKeys(cn, {"same", "different"});
    const Tree* same = Find(cn, "same");
    const Tree* diff = Find(cn, "different");
    if ((same != nullptr) == (diff != nullptr)) {
      Fail(cn, "exactly one of {same: [slots]} or {different: [slots]}");
    }
    Constraint c;
    c.kind = same ? Constraint::Kind::kSame : Constraint::Kind::kDifferent;
    c.slots = read::Strings(same ? *same : *diff);
    return c;
  }

  // The allocation keys of a task (its behavior's keys are the run's).
  Task ReadTask(const Tree& tn, const std::vector<std::string>& keys) {
    read::CheckKeys(tn, keys);
    Task t;
    t.id = read::String(Get(tn, "id"));
    if (auto n = Find(tn, "type")) t.type = read::String(*n);
    if (auto n = Find(tn, "value")) t.value = read::Number(*n);  // sign: ValidateProblem
    if (auto n = Find(tn, "priority")) t.priority = read::Number(*n);
    if (auto n = Find(tn, "arrives")) t.arrival = read::NonNegativeNumber(*n);
    if (auto n = Find(tn, "place")) t.place = ParsePose(*n);
    if (auto n = Find(tn, "max_size"))
      t.max_size = static_cast<int>(read::Int(*n, -1000000, 1000000));
    if (auto needs = Find(tn, "needs")) {
      for (const Tree& nn : read::Items(*needs)) t.needs.push_back(ReadNeed(nn));
    }
    if (auto cons = Find(tn, "constraints")) {
      for (const Tree& cn : read::Items(*cons)) t.constraints.push_back(ReadConstraint(cn));
    }
    if (auto req = Find(tn, "requires")) {
      t.coalition_requires = ParseRequirementVector(*req, out.problem.space);
    }
    if (auto req = Find(tn, "robot_requires")) {
      t.robot_requires = ParseRequirementVector(*req, out.problem.space);
    }
    if (auto params = Find(tn, "params")) t.params = Section(*params, true);
    return t;
  }

  void Tasks(const Tree& root) {
    const Tree* tasks = Find(root, "tasks");
    if (!tasks) return;
    std::vector<std::string> keys = {"id",          "type",     "value",          "priority",
                                     "arrives",     "place",    "max_size",       "needs",
                                     "constraints", "requires", "robot_requires", "params"};
    keys.insert(keys.end(), kBehaviorTaskKeys.begin(), kBehaviorTaskKeys.end());
    for (const Tree& tn : read::Items(*tasks)) out.problem.tasks.push_back(ReadTask(tn, keys));
  }

  // The index of the robot whose id `n` names.
  int RobotRef(const Tree& n) const {
    const int i = out.problem.RobotIndex(read::String(n));
    if (i < 0) Fail(n, "the id of a robot in robots");
    return i;
  }

  TableVisibility::Entry ReadSighting(const Tree& vn) const {
    read::CheckKeys(
        vn, {"observer", "device", "target", "quality", "range", "bearing", "relative_heading"});
    TableVisibility::Entry e;
    const Tree& obs = Get(vn, "observer");
    e.observer = RobotRef(obs);
    e.target = RobotRef(Get(vn, "target"));
    const Tree& dev = Get(vn, "device");
    const std::string dname = read::String(dev);
    const auto& devices = out.problem.robots[e.observer].devices;
    for (size_t j = 0; j < devices.size() && e.device < 0; ++j) {
      if (devices[j].name == dname) e.device = static_cast<int>(j);
    }
    for (size_t j = 0; j < devices.size() && e.device < 0; ++j) {
      if (devices[j].kind == dname) e.device = static_cast<int>(j);
    }
    if (e.device < 0) Fail(dev, "the name or kind of a device of robot " + read::String(obs));
    e.sighting.quality = read::NumberIn(Get(vn, "quality"), 0, 1);
    if (auto n = Find(vn, "range")) e.sighting.range = read::NonNegativeNumber(*n);
    if (auto n = Find(vn, "bearing")) e.sighting.bearing = read::Number(*n);
    if (auto n = Find(vn, "relative_heading")) e.sighting.relative_heading = read::Number(*n);
    return e;
  }

  void Visibility(const Tree& root) {
    const Tree* vis = Find(root, "visibility");
    if (!vis) {
      out.problem.visibility = std::make_shared<GeometricVisibility>(out.problem.robots);
      return;
    }
    std::vector<TableVisibility::Entry> entries;
    for (const Tree& vn : read::Items(*vis)) entries.push_back(ReadSighting(vn));
    out.problem.visibility = std::make_shared<TableVisibility>(std::move(entries));
  }

  void Allocation(const Tree& root) {
    if (const Tree* alloc = Find(root, "allocation")) {
      read::CheckKeys(*alloc, {"method", "params", "reannounce", "messages"});
      if (auto m = Find(*alloc, "method")) out.method = MethodName(*m);
      if (auto r = Find(*alloc, "reannounce"))
        read::PositiveNumber(*r);  // the live loop's timer [s]
      if (auto r = Find(*alloc, "messages")) read::OneOf(*r, {"comm", "everyone"});  // its channels
      if (auto p = Find(*alloc, "params")) out.params = Section(*p, true);
    }
    // A bad method parameter is bad input of the file, found at load with
    // the message `coalesce allocate` gives, not when a run's first round
    // calls the method. Its InputError has a path only.
    if (!out.method.empty()) CheckMethodParams(out.method, out.problem, out.params);
  }

  // An expectation's reference to a task, robot or slot holder: an index in
  // the explicit form, an id otherwise.
  void TaskRef(const Tree& n) const {
    if (out.is_explicit) {
      read::Int(n, 0, out.explicit_problem.n_tasks - 1);
    } else if (out.problem.TaskIndex(read::String(n)) < 0) {
      Fail(n, "the id of a task in tasks");
    }
  }
  void MemberRef(const Tree& n) const {
    if (out.is_explicit) {
      read::Int(n, 0, out.explicit_problem.n_agents - 1);
    } else {
      RobotRef(n);
    }
  }

  // Names and shapes; what the names refer to is checked here too, so a typo
  // in a task id is bad input, not a failed expectation.
  void CheckExpectation(const Tree& en) const {
    const Tree* task = Find(en, "task");
    if (task) TaskRef(*task);
    for (const char* key : {"robots", "leader", "score", "unassigned", "size", "slots"}) {
      if (auto n = Find(en, key); n && !task) Fail(*n, "a `task` beside it", "no task");
    }
    if (auto n = Find(en, "robots")) {
      for (const Tree& r : read::Items(*n)) MemberRef(r);
    }
    if (auto n = Find(en, "leader")) MemberRef(*n);
    if (auto n = Find(en, "unassigned")) read::Bool(*n);
    if (auto n = Find(en, "score")) CheckMatcher(*n);
    if (auto n = Find(en, "size")) CheckMatcher(*n);
    if (auto n = Find(en, "total_value")) CheckMatcher(*n);
    if (auto n = Find(en, "stats")) {
      for (const auto& [k, v] : read::Entries(*n)) CheckMatcher(v);
    }
    if (auto n = Find(en, "slots")) {
      for (const auto& [k, v] : read::Entries(*n)) MemberRef(v);
    }
  }

  // Run criteria (an object's or robot's motion, a task's outcome in the
  // world) belong to `coalesce run`.
  static bool IsRunCriterion(const Tree& en) {
    for (const char* key : {"object", "robot", "outcome", "measured", "faults", "reference"}) {
      if (Find(en, key)) return true;
    }
    return false;
  }

  FileExpectation ReadExpectation(const Tree& en) const {
    read::CheckKeys(en, {"method", "params", "task", "robots", "leader", "score", "unassigned",
                         "stats", "total_value", "size", "slots"});
    FileExpectation e;
    e.source = en.source();
    if (auto m = Find(en, "method")) e.method = MethodName(*m);
    if (auto p = Find(en, "params")) e.params = Section(*p, false);
    e.check = Section(en, false);
    if (e.method.empty() && out.method.empty()) {
      Fail(en, "a method (the entry's or allocation.method)", "neither");
    }
    if (!e.params.is_null()) {
      CheckMethodParams(e.method.empty() ? out.method : e.method, out.problem, e.params);
    }
    CheckExpectation(en);
    return e;
  }

  void Expectations(const Tree& root) {
    const Tree* expect = Find(root, "expect");
    if (!expect) return;
    for (const Tree& en : read::Items(*expect)) {
      if (!en.is_map()) Fail(en, "a map");
      if (IsRunCriterion(en)) continue;
      out.expectations.push_back(ReadExpectation(en));
    }
  }

  // The coalition values: one row per coalition bitmask, one cell per task.
  void ExplicitValues(const Tree& root) {
    auto& ep = out.explicit_problem;
    const Tree& values = Get(root, "values");
    const size_t rows = size_t{1} << ep.n_agents;
    if (!values.is_list() || values.size() != rows) {
      Fail(values, "a list of 2^" + std::to_string(ep.n_agents) + " = " + std::to_string(rows) +
                       " rows (one per coalition bitmask)");
    }
    ep.values.resize(rows);
    for (size_t c = 0; c < rows; ++c) {
      const Tree& row = values.AsList()[c];
      if (!row.is_list() || row.size() != static_cast<size_t>(ep.n_tasks)) {
        Fail(row, "a list of " + std::to_string(ep.n_tasks) + " numbers (one per task)");
      }
      ep.values[c].resize(ep.n_tasks);
      for (int t = 0; t < ep.n_tasks; ++t) ep.values[c][t] = read::Number(row.AsList()[t]);
    }
  }

  void Explicit(const Tree& root) {
    read::CheckKeys(root,
                    {"name", "n_agents", "n_tasks", "values", "partition", "allocation", "expect"});
    out.is_explicit = true;
    auto& ep = out.explicit_problem;
    if (auto n = Find(root, "name")) out.problem.name = read::String(*n);
    ep.n_agents = static_cast<int>(read::Int(Get(root, "n_agents"), 0, 25));
    ep.n_tasks = static_cast<int>(read::Int(Get(root, "n_tasks"), 0, 1000000));
    if (auto n = Find(root, "partition")) ep.partition = read::Bool(*n);
    ExplicitValues(root);
    Allocation(root);
    if (!out.method.empty() && out.method != "optimal") {
      Fail(Get(Get(root, "allocation"), "method"),
           "optimal (the only method of the explicit form)");
    }
    if (out.method.empty()) out.method = "optimal";
    Expectations(root);
    for (const auto& e : out.expectations) {
      if (!e.method.empty() && e.method != "optimal") {
        throw InputError("expect", "method optimal (the explicit form)", e.method).At(e.source);
      }
    }
  }

  void Read(const Tree& root) {
    if (!root.is_map()) Fail(root, "a map (a problem file)");
    if (Find(root, "n_agents") || Find(root, "values")) {
      Explicit(root);
      return;
    }
    std::vector<std::string> keys = {"name",        "resource_space", "resources",
                                     "robot_types", "robots",         "tasks",
                                     "visibility",  "allocation",     "expect"};
    keys.insert(keys.end(), kScenarioKeys.begin(), kScenarioKeys.end());
    read::CheckKeys(root, keys);
    if (auto n = Find(root, "name")) out.problem.name = read::String(*n);
    Space(root);
    Robots(root);
    Tasks(root);
    ValidateProblem(out.problem);  // its InputError has a path only
    Visibility(root);
    Allocation(root);
    Expectations(root);
  }
};

}  // namespace

ProblemFile ReadProblemFile(const Tree& root, const WorldTree& world) {
  ProblemFile out;
  Reader{world, out}.Read(root);
  return out;
}

}  // namespace coalesce::allocation
