#include "tools/cli/problem_loader.h"

#include <algorithm>
#include <cmath>

#include "allocation/method.h"
#include "allocation/visibility.h"
#include "tools/cli/scenario_loader.h"

namespace coalesce::cli {
namespace {

using allocation::Combine;
using allocation::Constraint;
using allocation::Device;
using allocation::Need;
using allocation::Problem;
using allocation::ResourceKind;
using allocation::Robot;
using allocation::Task;

// Keys of a scenario that belong to the simulator and the run: accepted and
// ignored by `coalesce allocate`.
const std::vector<std::string> kScenarioKeys = {
    "world", "engine", "seed", "duration", "run", "objects", "obstacles", "arena",
    "physics", "faults", "controllers", "render", "description", "script", "record",
    "fault_monitor", "jams"};
// Task keys that belong to the task's behavior in a scenario (ignored here).
const std::vector<std::string> kBehaviorTaskKeys = {"target", "distance", "area",   "radius",
                                                    "deadline", "goal",   "route",  "objects",
                                                    "direction", "posts", "count", "color",
                                                    "numbers"};

Combine ParseCombine(const Node& n) {
  const std::string s = n.OneOf({"sum", "max", "min"});
  if (s == "max") return Combine::kMax;
  if (s == "min") return Combine::kMin;
  return Combine::kSum;
}

allocation::Position ParsePose(const Node& n) {
  if (!n.IsList() || (n.Size() != 2 && n.Size() != 3)) {
    n.Fail("[x, y] or [x, y, theta] (m, m, rad)");
  }
  const std::vector<double> v = n.Numbers(0);
  return allocation::Position{v[0], v[1], v.size() == 3 ? v[2] : 0.0};
}

void CheckColor(const Node& n) {
  if (n.IsList()) {
    const size_t k = n.Size();
    if (k != 3 && k != 4) n.Fail("a color [r, g, b] with components in [0, 255]");
    for (const Node& c : n.Items()) c.NumberIn(0, 255);
    return;
  }
  if (n.IsScalar() && !n.IsNull()) {
    n.String();
    return;
  }
  n.Fail("a color [r, g, b] with components in [0, 255], or a color name");
}

// A device: kind, optional name and mount, every other key a numeric attribute.
Device ParseDevice(const Node& n) {
  if (!n.IsMap()) n.Fail("a device map {kind: K, attribute: number, ...}");
  Device d;
  d.kind = n.Get("kind").String();
  for (const auto& [key, value] : n.Entries()) {
    if (key == "kind") continue;
    if (key == "name") {
      d.name = value.String();
    } else if (key == "mount") {
      if (!value.IsList() || (value.Size() != 2 && value.Size() != 3)) {
        value.Fail("[x, y] or [x, y, theta] in the robot body frame");
      }
      value.Numbers(0);
    } else {
      d.attributes[key] = value.NonNegativeNumber();
      if (auto bad = allocation::CheckDeviceAttribute(d.kind, key, d.attributes[key]))
        value.Fail(bad->expected, bad->got);
    }
  }
  allocation::ResolveDeviceDefaults(d.kind, d.attributes);  // the world loader's table
  return d;
}

std::vector<Device> ParseDevices(const Node& n) {
  std::vector<Device> out;
  std::map<std::string, int> per_kind;
  for (const Node& item : n.Items()) {
    Device d = ParseDevice(item);
    const int k = ++per_kind[d.kind];
    // The simulator's default naming: kind, kind_2, ...
    if (d.name.empty()) d.name = k == 1 ? d.kind : d.kind + "_" + std::to_string(k);
    for (const Device& other : out) {
      if (other.name == d.name) item.Get("name").Fail("a device name unique on its robot");
    }
    out.push_back(d);
  }
  return out;
}

// A requirement map {dimension: number >= 0} as a vector over the space.
std::vector<double> ParseRequirementVector(const Node& n, const allocation::ResourceSpace& space) {
  std::vector<double> v(space.dimensions.size(), 0.0);
  std::string names;
  for (const auto& d : space.dimensions) names += (names.empty() ? "" : ", ") + d.name;
  for (const auto& [key, value] : n.Entries()) {
    const int d = space.DimensionIndex(key);
    if (d < 0) {
      throw LoadError(value.mark(), value.path(),
                      "a declared resource dimension (" + (names.empty() ? "none" : names) + ")",
                      "\"" + key + "\"");
    }
    v[d] = value.Number();
  }
  return v;
}

struct Loader {
  const Document& doc;
  ProblemFile& out;
  std::optional<Node> world_root;  // the world file's, when the team comes from it

  void ResourceSpace(const Node& root) {
    auto rs = root.Find("resource_space");
    auto plain = root.Find("resources");
    if (rs && plain) plain->Fail("either resource_space or resources, not both", "both");
    if (rs) {
      for (const auto& [name, kind_node] : rs->Entries()) {
        kind_node.CheckKeys({"rarity", "attributes"});
        ResourceKind kind;
        kind.name = name;
        if (auto r = kind_node.Find("rarity")) kind.rarity = static_cast<int>(r->Int(1, 1000000));
        if (auto attrs = kind_node.Find("attributes")) {
          for (const auto& [attr_name, a] : attrs->Entries()) {
            a.CheckKeys({"max", "combine"});
            allocation::AttributeSpec spec;
            spec.name = attr_name;
            if (auto m = a.Find("max")) spec.max = m->PositiveNumber();
            if (auto c = a.Find("combine")) spec.combine = ParseCombine(*c);
            kind.attributes.push_back(spec);
          }
        }
        out.problem.space.kinds.push_back(kind);
      }
    } else if (plain) {
      for (const auto& [name, dim] : plain->Entries()) {
        dim.CheckKeys({"combine", "max"});
        allocation::ResourceSpace::Dimension d;
        d.name = name;
        if (auto c = dim.Find("combine")) d.combine = ParseCombine(*c);
        if (auto m = dim.Find("max")) d.max = m->NonNegativeNumber();
        out.problem.space.dimensions.push_back(d);
      }
    }
    allocation::FinishResourceSpace(out.problem.space);
  }

  void RobotTypes(const Node& root, std::map<std::string, std::vector<Device>>& types) {
    if (auto rt = root.Find("robot_types")) {
      for (const auto& [name, t] : rt->Entries()) {
        t.CheckKeys({"body", "color", "devices"});
        if (auto body = t.Find("body")) {
          if (!body->IsMap()) body->Fail("a map (the simulator's body description)");
        }
        if (auto color = t.Find("color")) CheckColor(*color);
        types[name] = {};
        if (auto devs = t.Find("devices")) types[name] = ParseDevices(*devs);
      }
    }
  }

  // A scenario's team is the world file's, as `coalesce run` builds it: the
  // world's robot types with the scenario's added or replacing them by name,
  // and the world's robots unless the scenario lists its own. Only the device
  // form reads them: the devices are what the resource space classifies.
  const Node* WorldFile(const Node& root) {
    auto w = root.Find("world");
    if (!w || !w->IsScalar() || out.problem.space.kinds.empty()) return nullptr;
    const std::string file = ResolveInclude(out.path, w->String());
    if (file.empty()) return nullptr;  // scenario_loader reports it with its mark
    if (out.world_doc == nullptr || out.world_doc->file() != file) out.world_doc = Document::Load(file);
    world_root = out.world_doc->Root();
    return world_root->IsMap() ? &*world_root : nullptr;
  }

  void Robots(const Node& root) {
    std::map<std::string, std::vector<Device>> types;
    const Node* world = WorldFile(root);
    if (world) RobotTypes(*world, types);
    RobotTypes(root, types);
    const bool plain = out.problem.space.kinds.empty() && !out.problem.space.dimensions.empty();
    std::optional<Node> robots = root.Find("robots");
    if (!robots && world) robots = world->Find("robots");
    if (!robots) return;
    for (const Node& rn : robots->Items()) {
      rn.CheckKeys({"id", "type", "devices", "resources", "pose", "group", "busy", "fiducial",
                    "fiducial_id", "color", "controller"});
      Robot r;
      r.id = rn.Get("id").String();
      if (auto type = rn.Find("type")) {
        r.type = type->String();
        auto it = types.find(r.type);
        if (it == types.end()) {
          std::string names;
          for (const auto& [k, v] : types) names += (names.empty() ? "" : ", ") + k;
          type->Fail("a type declared in robot_types (" + (names.empty() ? "none" : names) + ")");
        }
        r.devices = it->second;
      }
      auto devs = rn.Find("devices");
      auto res = rn.Find("resources");
      if (devs && rn.Find("type")) devs->Fail("devices or a type, not both", "both");
      if (devs) r.devices = ParseDevices(*devs);
      if (res) {
        if (!plain) {
          res->Fail("devices (the file declares resource_space; resources belong to the plain form)",
                    "resources");
        }
        r.resources = ParseRequirementVector(*res, out.problem.space);
        // Negative capacities are reported by ValidateProblem with this path.
      } else if (plain) {
        r.resources.assign(out.problem.space.dimensions.size(), 0.0);
        if (devs) devs->Fail("resources (the file declares the plain form)", "devices");
      } else {
        allocation::DeriveRobotResources(out.problem.space, r);
      }
      if (auto pose = rn.Find("pose")) r.pose = ParsePose(*pose);
      if (auto group = rn.Find("group")) r.group = group->Strings();
      if (auto busy = rn.Find("busy")) r.busy = busy->Bool();
      if (auto fid = rn.Find("fiducial")) fid->Int(0, 1000000000);
      if (auto fid = rn.Find("fiducial_id")) fid->Int(-1, 1000000000);
      if (auto color = rn.Find("color")) CheckColor(*color);
      if (auto ctl = rn.Find("controller")) ctl->String();
      out.problem.robots.push_back(r);
    }
  }

  void Tasks(const Node& root) {
    auto tasks = root.Find("tasks");
    if (!tasks) return;
    std::vector<std::string> keys = {"id", "type", "value", "priority", "arrives", "place",
                                     "max_size", "needs", "constraints", "requires",
                                     "robot_requires", "params"};
    keys.insert(keys.end(), kBehaviorTaskKeys.begin(), kBehaviorTaskKeys.end());
    for (const Node& tn : tasks->Items()) {
      tn.CheckKeys(keys);
      Task t;
      t.id = tn.Get("id").String();
      if (auto n = tn.Find("type")) t.type = n->String();
      if (auto n = tn.Find("value")) t.value = n->Number();  // sign: ValidateProblem
      if (auto n = tn.Find("priority")) t.priority = n->Number();
      if (auto n = tn.Find("arrives")) t.arrival = n->NonNegativeNumber();
      if (auto n = tn.Find("place")) t.place = ParsePose(*n);
      if (auto n = tn.Find("max_size")) t.max_size = static_cast<int>(n->Int(-1000000, 1000000));
      if (auto needs = tn.Find("needs")) {
        for (const Node& nn : needs->Items()) {
          nn.CheckKeys({"slot", "kind", "count", "min", "weight"});
          Need need;
          if (auto s = nn.Find("slot")) need.slot = s->String();
          need.kind = nn.Get("kind").String();
          if (auto c = nn.Find("count")) need.count = static_cast<int>(c->Int(0, 1000000));
          if (auto m = nn.Find("min")) {
            for (const auto& [key, v] : m->Entries()) need.min[key] = v.Number();
          }
          if (auto w = nn.Find("weight")) need.weight = w->NonNegativeNumber();
          t.needs.push_back(need);
        }
      }
      if (auto cons = tn.Find("constraints")) {
        for (const Node& cn : cons->Items()) {
          cn.CheckKeys({"same", "different"});
          auto same = cn.Find("same");
          auto diff = cn.Find("different");
          if ((same.has_value()) == (diff.has_value())) {
            cn.Fail("exactly one of {same: [slots]} or {different: [slots]}");
          }
          Constraint c;
          c.kind = same ? Constraint::Kind::kSame : Constraint::Kind::kDifferent;
          c.slots = (same ? *same : *diff).Strings();
          t.constraints.push_back(c);
        }
      }
      if (auto req = tn.Find("requires")) {
        t.coalition_requires = ParseRequirementVector(*req, out.problem.space);
      }
      if (auto req = tn.Find("robot_requires")) {
        t.robot_requires = ParseRequirementVector(*req, out.problem.space);
      }
      if (auto params = tn.Find("params")) {
        if (!params->IsMap() && !params->IsNull()) params->Fail("a map");
        t.params = params->ToTree();
      }
      out.problem.tasks.push_back(t);
    }
  }

  void Visibility(const Node& root) {
    auto vis = root.Find("visibility");
    if (!vis) {
      out.problem.visibility = std::make_shared<allocation::GeometricVisibility>(out.problem.robots);
      return;
    }
    std::vector<allocation::TableVisibility::Entry> entries;
    for (const Node& vn : vis->Items()) {
      vn.CheckKeys({"observer", "device", "target", "quality", "range", "bearing",
                    "relative_heading"});
      allocation::TableVisibility::Entry e;
      const Node obs = vn.Get("observer");
      e.observer = out.problem.RobotIndex(obs.String());
      if (e.observer < 0) obs.Fail("the id of a robot in robots");
      const Node tgt = vn.Get("target");
      e.target = out.problem.RobotIndex(tgt.String());
      if (e.target < 0) tgt.Fail("the id of a robot in robots");
      const Node dev = vn.Get("device");
      const std::string dname = dev.String();
      const auto& devices = out.problem.robots[e.observer].devices;
      for (size_t j = 0; j < devices.size() && e.device < 0; ++j) {
        if (devices[j].name == dname) e.device = static_cast<int>(j);
      }
      for (size_t j = 0; j < devices.size() && e.device < 0; ++j) {
        if (devices[j].kind == dname) e.device = static_cast<int>(j);
      }
      if (e.device < 0) dev.Fail("the name or kind of a device of robot " + obs.String());
      e.sighting.quality = vn.Get("quality").NumberIn(0, 1);
      if (auto n = vn.Find("range")) e.sighting.range = n->NonNegativeNumber();
      if (auto n = vn.Find("bearing")) e.sighting.bearing = n->Number();
      if (auto n = vn.Find("relative_heading")) e.sighting.relative_heading = n->Number();
      entries.push_back(e);
    }
    out.problem.visibility = std::make_shared<allocation::TableVisibility>(std::move(entries));
  }

  static std::string MethodName(const Node& n) {
    const std::string name = n.String();
    if (allocation::Registry::Global().Find(name) == nullptr) {
      std::string names;
      for (const auto* m : allocation::Registry::Global().List()) {
        names += (names.empty() ? "" : ", ") + m->name;
      }
      n.Fail("one of {" + names + "}");
    }
    return name;
  }

  void Allocation(const Node& root) {
    if (auto alloc = root.Find("allocation")) {
      alloc->CheckKeys({"method", "params", "reannounce", "messages"});
      if (auto m = alloc->Find("method")) out.method = MethodName(*m);
      if (auto r = alloc->Find("reannounce")) r->PositiveNumber();  // the live loop's timer [s]
      if (auto r = alloc->Find("messages")) r->OneOf({"comm", "everyone"});  // the live loop's channels
      if (auto p = alloc->Find("params")) {
        if (!p->IsMap() && !p->IsNull()) p->Fail("a map");
        out.params = p->ToTree();
      }
    }
    if (!out.method.empty()) CheckParams(out.method, out.params);
  }

  // A bad method parameter is bad input of the file, found at load with the
  // message `coalesce allocate` gives, not when a run's first round calls
  // the method.
  void CheckParams(const std::string& method, const allocation::Tree& params) {
    try {
      allocation::CheckMethodParams(method, out.problem, params);
    } catch (const allocation::InputError& e) {
      throw doc.ErrorAt(e.path(), e.expected(), e.got());
    }
  }

  void Expectations(const Node& root) {
    auto expect = root.Find("expect");
    if (!expect) return;
    for (const Node& en : expect->Items()) {
      if (!en.IsMap()) en.Fail("a map");
      // Run criteria (an object's or robot's motion, a task's outcome in the
      // world) belong to `coalesce run`.
      if (en.Find("object") || en.Find("robot") || en.Find("outcome") || en.Find("measured") ||
          en.Find("faults") || en.Find("reference")) {
        continue;
      }
      en.CheckKeys({"method", "params", "task", "robots", "leader", "score", "unassigned",
                    "stats", "total_value", "size", "slots"});
      AllocationExpectation e;
      e.mark = en.mark();
      if (auto m = en.Find("method")) e.method = MethodName(*m);
      if (auto p = en.Find("params")) {
        if (!p->IsMap()) p->Fail("a map");
        e.params = p->ToTree();
      }
      e.check = en.ToTree();
      if (e.method.empty() && out.method.empty()) {
        en.Fail("a method (the entry's or allocation.method)", "neither");
      }
      if (!e.params.is_null()) CheckParams(e.method.empty() ? out.method : e.method, e.params);
      CheckExpectation(en);
      out.expectations.push_back(std::move(e));
    }
  }

  // Names and shapes; what the names refer to is checked here too, so a typo
  // in a task id is bad input, not a failed expectation.
  void CheckExpectation(const Node& en) {
    const bool is_explicit = out.is_explicit;
    auto task = en.Find("task");
    if (task) {
      if (is_explicit) {
        task->Int(0, out.explicit_problem.n_tasks - 1);
      } else if (out.problem.TaskIndex(task->String()) < 0) {
        task->Fail("the id of a task in tasks");
      }
    }
    const auto robot_ref = [&](const Node& n) {
      if (is_explicit) {
        n.Int(0, out.explicit_problem.n_agents - 1);
      } else if (out.problem.RobotIndex(n.String()) < 0) {
        n.Fail("the id of a robot in robots");
      }
    };
    for (const char* key : {"robots", "leader", "score", "unassigned", "size", "slots"}) {
      if (auto n = en.Find(key); n && !task) n->Fail("a `task` beside it", "no task");
    }
    if (auto n = en.Find("robots")) {
      for (const Node& r : n->Items()) robot_ref(r);
    }
    if (auto n = en.Find("leader")) robot_ref(*n);
    if (auto n = en.Find("unassigned")) n->Bool();
    if (auto n = en.Find("score")) CheckMatcher(*n);
    if (auto n = en.Find("size")) CheckMatcher(*n);
    if (auto n = en.Find("total_value")) CheckMatcher(*n);
    if (auto n = en.Find("stats")) {
      for (const auto& [k, v] : n->Entries()) CheckMatcher(v);
    }
    if (auto n = en.Find("slots")) {
      for (const auto& [k, v] : n->Entries()) robot_ref(v);
    }
  }

  static void CheckMatcher(const Node& n) {
    if (n.IsMap()) {
      n.CheckKeys({"approx", "tol", "min", "max"});
      if (!n.Find("approx") && !n.Find("min") && !n.Find("max")) {
        n.Fail("a number, {approx: x, tol: t} or {min: a, max: b}");
      }
      if (n.Find("tol") && !n.Find("approx")) n.Get("approx");
      for (const auto& [k, v] : n.Entries()) {
        if (k == "tol") v.NonNegativeNumber(); else v.Number();
      }
      return;
    }
    n.Number();
  }

  void Explicit(const Node& root) {
    root.CheckKeys({"name", "n_agents", "n_tasks", "values", "partition", "allocation", "expect"});
    out.is_explicit = true;
    auto& ep = out.explicit_problem;
    if (auto n = root.Find("name")) out.problem.name = n->String();
    ep.n_agents = static_cast<int>(root.Get("n_agents").Int(0, 25));
    ep.n_tasks = static_cast<int>(root.Get("n_tasks").Int(0, 1000000));
    if (auto n = root.Find("partition")) ep.partition = n->Bool();
    const Node values = root.Get("values");
    const size_t rows = size_t{1} << ep.n_agents;
    if (!values.IsList() || values.Size() != rows) {
      values.Fail("a list of 2^" + std::to_string(ep.n_agents) + " = " + std::to_string(rows) +
                  " rows (one per coalition bitmask)");
    }
    ep.values.resize(rows);
    // Rows and cells through Items(): a document holds at most 100,000 nodes
    // (sim/yaml_file.cc), so their key paths cost little.
    const std::vector<Node> row_nodes = values.Items();
    for (size_t c = 0; c < rows; ++c) {
      const Node& row = row_nodes[c];
      if (!row.IsList() || row.Size() != static_cast<size_t>(ep.n_tasks)) {
        row.Fail("a list of " + std::to_string(ep.n_tasks) + " numbers (one per task)");
      }
      ep.values[c].resize(ep.n_tasks);
      const std::vector<Node> cells = row.Items();
      for (int t = 0; t < ep.n_tasks; ++t) ep.values[c][t] = cells[t].Number();
    }
    Allocation(root);
    if (!out.method.empty() && out.method != "optimal") {
      root.Get("allocation").Get("method").Fail("optimal (the only method of the explicit form)");
    }
    if (out.method.empty()) out.method = "optimal";
    Expectations(root);
    for (const auto& e : out.expectations) {
      if (!e.method.empty() && e.method != "optimal") {
        throw LoadError(e.mark, "expect", "method optimal (the explicit form)", e.method);
      }
    }
  }

  void Load() {
    const Node root = doc.Root();
    if (!root.IsMap()) root.Fail("a map (a problem file)");
    if (root.Find("n_agents") || root.Find("values")) {
      Explicit(root);
      return;
    }
    std::vector<std::string> keys = {"name", "resource_space", "resources", "robot_types",
                                     "robots", "tasks", "visibility", "allocation", "expect"};
    keys.insert(keys.end(), kScenarioKeys.begin(), kScenarioKeys.end());
    root.CheckKeys(keys);
    if (auto n = root.Find("name")) out.problem.name = n->String();
    ResourceSpace(root);
    Robots(root);
    Tasks(root);
    try {
      allocation::ValidateProblem(out.problem);
    } catch (const allocation::InputError& e) {
      throw doc.ErrorAt(e.path(), e.expected(), e.got());
    }
    Visibility(root);
    Allocation(root);
    Expectations(root);
  }
};

}  // namespace

ProblemFile LoadProblemFile(const std::string& path) {
  ProblemFile out;
  out.path = path;
  out.doc = Document::Load(path);
  Loader{*out.doc, out, {}}.Load();
  return out;
}

ProblemFile ParseProblemText(const std::string& text, const std::string& file) {
  ProblemFile out;
  out.path = file;
  out.doc = Document::Parse(text, file);
  Loader{*out.doc, out, {}}.Load();
  return out;
}

ProblemFile ReadProblemDocument(std::shared_ptr<const Document> doc,
                                std::shared_ptr<const Document> world_doc) {
  ProblemFile out;
  out.path = doc->file();
  out.doc = std::move(doc);
  out.world_doc = std::move(world_doc);
  Loader{*out.doc, out, {}}.Load();
  return out;
}

}  // namespace coalesce::cli
