#include "behaviors/live/scenario_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>
#include <string>

#include "allocation/method.h"
#include "behaviors/controller_registry.h"
#include "behaviors/live/monitor_keys.h"
#include "behaviors/live/reference.h"
#include "behaviors/live/run_expectations.h"
#include "behaviors/task_registry.h"
#include "sim/world_file.h"

namespace coalesce::live {

// The world keys are sim/'s (sim/world_file.h).
using sim::CheckWorld;
using sim::LoadWorld;
using sim::ReadRobots;
using sim::ReadRobotTypes;
using sim::ReadWorldKeys;
using sim::WorldFile;
using sim::WorldFileKeys;
using sim::WorldKeys;
namespace {

namespace fs = std::filesystem;

// Keys the allocation side reads (problem_loader); a run accepts them here
// and the problem loader checks them.
const std::vector<std::string>& AllocationKeys() {
  static const std::vector<std::string> keys = {"resource_space", "resources", "tasks",
                                                "allocation", "visibility"};
  return keys;
}

std::vector<std::string> DeclaredKinds(const Node& root) {
  std::vector<std::string> kinds;
  if (auto space = root.Find("resource_space")) {
    for (const auto& [k, v] : space->Entries()) kinds.push_back(k);
  }
  return kinds;
}

// The index of robot `id` in world.robots, or -1.
int RobotIndexOf(const sim::WorldDef& world, const std::string& id) {
  for (size_t r = 0; r < world.robots.size(); ++r) {
    if (world.robots[r].id == id) return static_cast<int>(r);
  }
  return -1;
}

// The behavior is a registered controller (behaviors/controller_registry.h);
// the other keys are its declared parameters, each within its range.
ControllerSpec ReadController(const Node& n, const ControllerSpec& base) {
  if (!n.IsMap()) n.Fail("a map");
  const behaviors::ControllerRegistry& registry = behaviors::ControllerRegistry::Global();
  ControllerSpec c = base;
  if (auto v = n.Find("behavior")) {
    c.behavior = v->OneOf(registry.Names());
    if (c.behavior != base.behavior) c.params.clear();  // the default's belong to its behavior
  }
  const behaviors::ControllerInfo& info = *registry.Find(c.behavior);
  std::vector<std::string> keys = {"behavior"};
  for (const behaviors::NumberParam& p : info.params) keys.push_back(p.name);
  n.CheckKeys(keys);
  for (const behaviors::NumberParam& p : info.params) {
    if (auto v = n.Find(p.name)) c.params[p.name] = v->NumberIn(p.min, p.max);
  }
  return c;
}

void ReadControllers(const Node& n, Scenario& s, std::vector<bool>& explicit_controller) {
  if (!n.IsMap()) n.Fail("a map of robot id (or 'default') to controller");
  ControllerSpec base;
  if (auto d = n.Find("default")) base = ReadController(*d, base);
  s.controllers.assign(s.world.robots.size(), base);
  for (const auto& [key, value] : n.Entries()) {
    if (key == "default") continue;
    const int r = RobotIndexOf(s.world, key);
    if (r < 0) {
      throw LoadError(value.mark(), value.path(), "a robot id or 'default'", "the key '" + key + "'");
    }
    s.controllers[r] = ReadController(value, base);
    explicit_controller[r] = true;
  }
}

void ReadScript(const Node& n, Scenario& s, const std::vector<bool>& explicit_controller) {
  for (const Node& item : n.Items()) {
    item.CheckKeys({"robot", "at", "left", "right"});
    if (!item.IsMap()) item.Fail("a map");
    ScriptCommand c;
    const Node robot = item.Get("robot");
    c.robot = RobotIndexOf(s.world, robot.String());
    if (c.robot < 0) robot.Fail("a robot id");
    c.at = item.Get("at").NonNegativeNumber();
    c.left = item.Get("left").Number();
    c.right = item.Get("right").Number();
    s.script.push_back(c);
    // A scripted robot follows its script unless its own controller entry
    // says otherwise; the `default` entry does not override a script.
    if (!explicit_controller[c.robot]) s.controllers[c.robot].behavior = "script";
  }
  std::stable_sort(s.script.begin(), s.script.end(), [](const ScriptCommand& a, const ScriptCommand& b) {
    return a.at != b.at ? a.at < b.at : a.robot < b.robot;
  });
}

// `device:` is a device name of the robot (its `name:`, or kind, kind_2, ...
// as the world loader names unnamed devices) or KIND#N, the N-th device of
// that kind on the robot (1-based).
std::string ResolveDevice(const Node& n, const sim::RobotDef& robot, const sim::RobotTypeDef& type) {
  const std::string text = n.String();
  std::string names;
  for (const sim::DeviceDef& d : type.devices) names += (names.empty() ? "" : ", ") + d.name;
  const std::string expected = "a device of robot " + robot.id + " (" +
                               (names.empty() ? "it has none" : names) + "; or KIND#N)";
  const size_t hash = text.find('#');
  if (hash == std::string::npos) {
    for (const sim::DeviceDef& d : type.devices) {
      if (d.name == text) return d.name;
    }
    n.Fail(expected);
  }
  const std::string kind = text.substr(0, hash), number = text.substr(hash + 1);
  int index = 0;
  if (number.empty() || number.size() > 6 ||
      !std::all_of(number.begin(), number.end(), [](char c) { return c >= '0' && c <= '9'; }) ||
      (index = std::stoi(number)) < 1) {
    n.Fail("KIND#N with N a whole number >= 1");
  }
  int seen = 0;
  for (const sim::DeviceDef& d : type.devices) {
    if (d.kind == kind && ++seen == index) return d.name;
  }
  n.Fail(expected);
}

void ReadFaults(const Node& n, Scenario& s) {
  if (!n.IsList()) n.Fail("a list of {at, robot, stop: true} or {at, robot, device, kill: true}");
  std::vector<std::string> seen;  // "robot/stop" and "robot/device": each fault once
  for (const Node& item : n.Items()) {
    if (!item.IsMap()) item.Fail("a map {at, robot, stop: true} or {at, robot, device, kill: true}");
    item.CheckKeys({"at", "robot", "stop", "device", "kill"});
    FaultSpec f;
    f.mark = item.mark();
    f.at = item.Get("at").NonNegativeNumber();
    if (f.at >= s.duration) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%g", s.duration);
      item.Get("at").Fail(std::string("a time before the end of the run (duration ") + buf + " s)");
    }
    const Node robot = item.Get("robot");
    const std::string id = robot.String();
    f.robot = RobotIndexOf(s.world, id);
    if (f.robot < 0) robot.Fail("a robot id of the scenario");
    const sim::RobotDef& robot_def = s.world.robots[f.robot];
    const auto stop = item.Find("stop");
    const auto kill = item.Find("kill");
    if (stop && kill) kill->Fail("either stop: true or device + kill: true, not both");
    if (!stop && !kill) item.Fail("a fault: stop: true, or device + kill: true", "neither");
    std::string key;
    if (stop) {
      if (!stop->Bool()) stop->Fail("true (a fault stops the drive; leave out what does not happen)");
      if (auto d = item.Find("device")) d->Fail("no device with stop: true (device goes with kill: true)");
      f.stop = true;
      key = id + "/stop";
    } else {
      if (!kill->Bool()) kill->Fail("true (a fault kills the device; leave out what does not happen)");
      const Node device = item.Get("device");
      f.device = ResolveDevice(device, robot_def, s.world.robot_types.at(robot_def.type));
      key = id + "/" + f.device;
    }
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
      item.Fail("each fault once", "a second " + (f.stop ? "stop of " + id : f.device + " kill on " + id));
    }
    seen.push_back(key);
    s.faults.push_back(f);
  }
  std::stable_sort(s.faults.begin(), s.faults.end(),
                   [](const FaultSpec& a, const FaultSpec& b) { return a.at < b.at; });
  s.has_faults = true;
}

void ReadRender(const Node& n, RenderSpec& r) {
  n.CheckKeys({"width", "height", "pixels_per_metre", "snapshot_every", "snapshots_at", "video", "video_fps",
               "video_preset", "video_crf", "fov", "fields", "sight_lines", "legend", "antialias", "ids",
               "font_size", "trails", "view", "camera", "onboard"});
  if (!n.IsMap()) n.Fail("a map");
  sim::ReadRenderView(n, &r.view, &r.camera);
  if (auto v = n.Find("width")) r.width = static_cast<int>(v->Int(16, 4096));
  if (auto v = n.Find("height")) r.height = static_cast<int>(v->Int(16, 4096));
  r.size_given = n.Find("width") || n.Find("height");
  if (auto v = n.Find("pixels_per_metre")) r.pixels_per_metre = v->NumberIn(1, 1000);
  if (auto v = n.Find("snapshot_every")) r.snapshot_every = v->NonNegativeNumber();
  if (auto v = n.Find("snapshots_at")) {
    for (const Node& t : v->Items()) r.snapshots_at.push_back(t.NonNegativeNumber());
  }
  if (auto v = n.Find("video")) r.video = v->Bool();
  if (auto v = n.Find("video_fps")) r.video_fps = v->NumberIn(1, 120);
  if (auto v = n.Find("video_preset")) {
    r.video_preset = v->OneOf({"ultrafast", "superfast", "veryfast", "faster", "fast", "medium", "slow",
                               "slower", "veryslow"});
  }
  if (auto v = n.Find("video_crf")) r.video_crf = static_cast<int>(v->Int(0, 51));
  if (auto v = n.Find("fov")) r.fov = v->Bool();
  if (auto v = n.Find("fields")) {
    r.fields.clear();
    for (const Node& k : v->Items()) r.fields.push_back(k.OneOf({"fiducial", "camera", "laser", "sonar"}));
  }
  if (auto v = n.Find("sight_lines")) r.sight_lines = v->Bool();
  if (auto v = n.Find("legend")) r.legend = v->Bool();
  if (auto v = n.Find("antialias")) r.antialias = v->Bool();
  if (auto v = n.Find("ids")) r.ids = v->Bool();
  if (auto v = n.Find("font_size")) r.font_size = static_cast<int>(v->Int(6, 72));
  if (auto v = n.Find("trails")) r.trails = v->NonNegativeNumber();
}

// render.onboard: {robots: [id...], every: S}; each robot of the world's
// team and with a camera device.
void ReadOnboard(const Node& n, const sim::WorldDef& world, RenderSpec& r) {
  if (!n.IsMap()) n.Fail("a map {robots: [id...], every: S}");
  n.CheckKeys({"robots", "every"});
  for (const Node& id : n.Get("robots").Items()) {
    const std::string name = id.String();
    const auto robot = std::find_if(world.robots.begin(), world.robots.end(),
                                    [&](const sim::RobotDef& rd) { return rd.id == name; });
    if (robot == world.robots.end()) id.Fail("a robot id of the scenario");
    const auto type = world.robot_types.find(robot->type);
    const bool camera = type != world.robot_types.end() &&
                        std::any_of(type->second.devices.begin(), type->second.devices.end(),
                                    [](const sim::DeviceDef& d) { return d.kind == "camera"; });
    if (!camera) id.Fail("a robot with a camera device");
    r.onboard.push_back(name);
  }
  if (auto v = n.Find("every")) r.onboard_every = v->NumberIn(1e-3, 1e6);
}

sim::Vec2 ReadPoint(const Node& n) {
  const std::vector<double> v = n.Numbers(0);
  if (v.size() < 2 || v.size() > 3) n.Fail("a point [x, y]");
  return {v[0], v[1]};
}

// tasks[i].numbers: each key a parameter its type declares
// (behaviors/task_registry.h), within its range; then every default the
// file leaves out, so each is resolved once, here.
void ReadTaskNumbers(const std::optional<Node>& n, behaviors::TaskSpec& spec) {
  const behaviors::TaskTypeInfo* type = behaviors::TaskRegistry::Global().Find(spec.type);
  if (n) {
    std::vector<std::string> keys;
    if (type != nullptr) {
      for (const behaviors::NumberParam& p : type->params) keys.push_back(p.name);
    }
    if (keys.empty() && n->Size() > 0) {
      n->Fail(spec.type.empty() ? "no numbers (the task has no type)"
                                : "no numbers (task type " + spec.type + " declares none)");
    }
    n->CheckKeys(keys);
    for (const auto& [k, v] : n->Entries()) {
      const behaviors::NumberParam& p = *behaviors::FindNumberParam(type->params, k);
      spec.numbers[k] = v.NumberIn(p.min, p.max);
    }
  }
  if (type != nullptr) behaviors::ResolveTaskNumbers(type->params, &spec);
}

// `after: [id, ...]`: tasks listed before this one (so the order has no cycle).
std::vector<std::string> ReadPreconditions(const Node& list, const std::vector<behaviors::TaskSpec>& earlier) {
  if (!list.IsList()) list.Fail("a list of task ids [id, ...]");
  std::vector<std::string> ids;
  for (const Node& item : list.Items()) {
    const std::string id = item.String();
    if (std::none_of(earlier.begin(), earlier.end(), [&](const behaviors::TaskSpec& t) { return t.id == id; })) {
      item.Fail("the id of a task listed before this one");
    }
    ids.push_back(id);
  }
  return ids;
}

// The task keys that say how a task is carried out; the problem loader reads
// the rest (and checks the key set).
void ReadTaskSpecs(const Node& list, Scenario& s) {
  for (const Node& item : list.Items()) {
    behaviors::TaskSpec spec;
    spec.id = item.Get("id").String();
    // A physics task is carried out by its type's registered behavior.
    if (auto v = item.Find("type")) spec.type = v->OneOf(behaviors::TaskRegistry::Global().Names());
    if (auto v = item.Find("goal")) spec.goal = ReadPoint(*v);
    if (!spec.goal) {
      if (auto v = item.Find("place")) spec.goal = ReadPoint(*v);
    }
    if (auto v = item.Find("radius")) spec.goal_radius = v->PositiveNumber();
    if (auto v = item.Find("target")) {
      spec.target = v->String();
      const bool object = std::any_of(s.world.objects.begin(), s.world.objects.end(),
                                      [&](const sim::ObjectDef& o) { return o.id == spec.target; });
      const bool robot = RobotIndexOf(s.world, spec.target) >= 0;
      if (!object && !robot) v->Fail("an object or robot id of the world");
      for (const sim::ObjectDef& o : s.world.objects) {
        if (o.id != spec.target) continue;
        // What a pusher needs to recognise and square up to the box.
        if (!o.color_name.empty()) spec.color = o.color_name;
        if (o.fiducial_id >= 0) spec.numbers["fiducial"] = o.fiducial_id;
        if (!spec.goal) spec.goal = sim::Vec2{o.pose.x, o.pose.y};
      }
    }
    if (auto v = item.Find("distance")) spec.distance = v->PositiveNumber();
    if (auto v = item.Find("direction")) {
      const sim::Vec2 d = ReadPoint(*v);
      const double n = std::hypot(d.x, d.y);
      if (!(n > 0)) v->Fail("a non-zero direction [dx, dy]");
      spec.direction = {d.x / n, d.y / n};
    }
    // A box's extents along the push and along its face, whatever its heading.
    for (const sim::ObjectDef& o : s.world.objects) {
      if (o.id != spec.target || o.shape.kind != sim::ShapeKind::kBox) continue;
      const sim::Vec2 ux{std::cos(o.pose.theta), std::sin(o.pose.theta)}, uy{-ux.y, ux.x};
      const sim::Vec2 d = spec.direction, p{-d.y, d.x};
      const sim::Vec2 h = o.shape.half_extents;
      spec.numbers["box_length"] =
          2 * (std::abs(sim::Dot(d, ux)) * h.x + std::abs(sim::Dot(d, uy)) * h.y);
      spec.numbers["box_width"] =
          2 * (std::abs(sim::Dot(p, ux)) * h.x + std::abs(sim::Dot(p, uy)) * h.y);
    }
    if (auto v = item.Find("deadline")) spec.time_limit = v->PositiveNumber();
    if (auto v = item.Find("posts")) {
      for (const Node& p : v->Items()) spec.posts.push_back(ReadPoint(p));
    }
    if (auto v = item.Find("count")) spec.count = static_cast<int>(v->Int(1, 1000000));
    if (auto v = item.Find("color")) spec.color = v->String();
    ReadTaskNumbers(item.Find("numbers"), spec);
    if (auto v = item.Find("after")) spec.after = ReadPreconditions(*v, s.tasks);
    spec.numbers["arena_width"] = s.world.arena.width;
    spec.numbers["arena_height"] = s.world.arena.height;
    s.tasks.push_back(std::move(spec));
  }
}

// {task: T, measured: {name: {min: a, max: b}, ...}}: bounds on the values
// the live loop measured in the world when it judged task T.
void ReadMeasuredExpectation(const Node& item, Scenario& s) {
  item.CheckKeys({"task", "measured", "method"});
  const std::string id = item.Get("task").String();
  if (std::none_of(s.tasks.begin(), s.tasks.end(),
                   [&](const behaviors::TaskSpec& t) { return t.id == id; })) {
    item.Get("task").Fail("a task id of the scenario");
  }
  const Node measured = item.Get("measured");
  if (!measured.IsMap() || measured.Entries().empty()) {
    measured.Fail("a map of measured value to {min: X, max: Y}");
  }
  for (const auto& [name, b] : measured.Entries()) {
    b.CheckKeys({"min", "max"});
    if (!b.IsMap() || (!b.Find("min") && !b.Find("max"))) b.Fail("a map {min: X, max: Y}");
    if (auto v = b.Find("min")) v->Number();
    if (auto v = b.Find("max")) v->Number();
  }
  s.expect.push_back({item.ToTree(), item.mark()});
}

// {reference: {dir, pose_tolerance, time_tolerance}}: the folder must hold a
// readable run (behaviors/live/reference.h), checked now rather than at the end.
void ReadReferenceExpectation(const Node& item, const Node& ref, Scenario& s) {
  item.CheckKeys({"reference"});
  if (!ref.IsMap()) ref.Fail("a map {dir: FOLDER, pose_tolerance: M, time_tolerance: S}");
  ref.CheckKeys({"dir", "pose_tolerance", "time_tolerance"});
  if (auto v = ref.Find("pose_tolerance")) v->NonNegativeNumber();
  if (auto v = ref.Find("time_tolerance")) v->NonNegativeNumber();
  const Node dir = ref.Get("dir");
  try {
    LoadReferenceRun(ResolveReferenceDir(s.path, dir.String()));
  } catch (const std::runtime_error& e) {
    dir.Fail("a run's output folder (trajectories.csv, events.jsonl)",
             "\"" + dir.String() + "\" (" + e.what() + ")");
  }
  s.expect.push_back({item.ToTree(), item.mark()});
}

// A task the live loop adds from an IQ-ASyMTRe plan (find-entity:F3->L3,
// behaviors/task_manager_plan.cc), between two robots of the scenario.
bool IsPlanStepId(const std::string& id, const sim::WorldDef& world) {
  const std::string prefix = "find-entity:";
  const size_t arrow = id.find("->");
  if (id.rfind(prefix, 0) != 0 || arrow == std::string::npos) return false;
  const std::string a = id.substr(prefix.size(), arrow - prefix.size()), b = id.substr(arrow + 2);
  return RobotIndexOf(world, a) >= 0 && RobotIndexOf(world, b) >= 0;
}

// `method: M` on a run criterion: it holds for runs under method M only
// (`coalesce run --method M`, or the file's own), so that one file states
// what each method is expected to do with the same tasks.
void ReadMethodFilter(const Node& item) {
  auto m = item.Find("method");
  if (!m) return;
  std::vector<std::string> names;
  for (const allocation::MethodInfo* info : allocation::Registry::Global().List()) names.push_back(info->name);
  m->OneOf(names);
}

void ReadExpectations(const Node& n, Scenario& s) {
  for (const Node& item : n.Items()) {
    if (!item.IsMap()) item.Fail("a map");
    if (item.Find("faults") || item.Find("outcome") || item.Find("measured") || item.Find("object") ||
        item.Find("robot")) {
      ReadMethodFilter(item);  // a run criterion's; an allocation criterion's is the problem loader's
    }
    // Allocation criteria (task, method, stats, total_value) are the problem
    // loader's; run criteria name an object, a robot, or a task's outcome.
    if (auto f = item.Find("faults")) {
      // The run's task and fault tally (TaskCounts), each a {min, max} bound.
      item.CheckKeys({"faults", "method"});
      if (!f->IsMap() || f->Entries().empty()) f->Fail("a map of count name to {min: X, max: Y}");
      f->CheckKeys(FaultCountNames());
      for (const auto& [name, b] : f->Entries()) {
        b.CheckKeys({"min", "max"});
        if (!b.IsMap() || (!b.Find("min") && !b.Find("max"))) b.Fail("a map {min: X, max: Y}");
        if (auto v = b.Find("min")) v->Int(0, 1000000);
        if (auto v = b.Find("max")) v->Int(0, 1000000);
      }
      if (s.tasks.empty()) item.Fail("a scenario with tasks (the tally counts the live loop's tasks)", "none");
      s.expect.push_back({item.ToTree(), item.mark()});
      continue;
    }
    if (item.Find("outcome")) {
      item.CheckKeys({"task", "outcome", "reason", "method"});
      if (auto r = item.Find("reason")) r->String();
      const std::string id = item.Get("task").String();
      if (std::none_of(s.tasks.begin(), s.tasks.end(),
                       [&](const behaviors::TaskSpec& t) { return t.id == id; }) &&
          !IsPlanStepId(id, s.world)) {
        item.Get("task").Fail("a task id of the scenario or a plan step find-entity:ROBOT->ROBOT");
      }
      item.Get("outcome").OneOf({"succeeded", "failed", "unassigned"});
      s.expect.push_back({item.ToTree(), item.mark()});
      continue;
    }
    if (item.Find("measured")) {
      ReadMeasuredExpectation(item, s);
      continue;
    }
    if (auto ref = item.Find("reference")) {
      ReadReferenceExpectation(item, *ref, s);
      continue;
    }
    if (!item.Find("object") && !item.Find("robot")) continue;
    item.CheckKeys({"object", "robot", "displacement", "rotation_deg", "distance", "position",
                    "within", "method"});
    RunExpectation e;
    e.check = item.ToTree();
    e.mark = item.mark();
    if (auto o = item.Find("object")) {
      const std::string id = o->String();
      if (std::none_of(s.world.objects.begin(), s.world.objects.end(),
                       [&](const sim::ObjectDef& d) { return d.id == id; })) {
        o->Fail("an object id of the world");
      }
    }
    if (auto r = item.Find("robot")) {
      if (RobotIndexOf(s.world, r->String()) < 0) r->Fail("a robot id of the scenario");
    }
    for (const char* bound : {"displacement", "rotation_deg", "distance"}) {
      if (auto b = item.Find(bound)) {
        b->CheckKeys({"min", "max"});
        if (!b->IsMap() || (!b->Find("min") && !b->Find("max"))) b->Fail("a map {min: X, max: Y}");
        if (auto v = b->Find("min")) v->Number();
        if (auto v = b->Find("max")) v->Number();
      }
    }
    if (auto p = item.Find("position")) {
      p->Numbers(2);
      item.Get("within").PositiveNumber();
    }
    s.expect.push_back(std::move(e));
  }
}

Scenario ReadScenario(std::unique_ptr<Document> doc) {
  Scenario s;
  s.path = doc->file();
  const Node root = doc->Root();
  if (!root.IsMap()) root.Fail("a scenario map");
  root.CheckKeys(ScenarioKeys());
  s.name = fs::path(s.path).stem().string();
  if (auto n = root.Find("name")) s.name = n->String();
  const std::vector<std::string> kinds = DeclaredKinds(root);

  if (auto w = root.Find("world")) {
    if (w->IsMap()) {
      w->CheckKeys(WorldFileKeys());
      ReadWorldKeys(*w, s.world);
      if (auto t = w->Find("robot_types")) ReadRobotTypes(*t, s.world, kinds);
      if (auto r = w->Find("robots")) ReadRobots(*r, s.world);
    } else {
      const std::string file = ResolveInclude(s.path, w->String());
      if (file.empty()) w->Fail("the path of a world file", "\"" + w->String() + "\" (not found)");
      WorldFile world = LoadWorld(file);
      s.world = std::move(world.def);
      s.world_doc = std::move(world.doc);
    }
  }
  ReadWorldKeys(root, s.world);
  // A scenario's robot types add to (or replace by name) the world file's;
  // its robots replace the world file's team, so one arena serves many teams.
  const auto types = root.Find("robot_types");
  const auto robots = root.Find("robots");
  if (types) ReadRobotTypes(*types, s.world, kinds);
  if (robots) {
    s.world.robots.clear();
    // resources (the plain form's vectors) and busy are allocation keys,
    // read by problem_loader.
    ReadRobots(*robots, s.world, {"resources", "busy"});
  }
  if (s.world.robots.empty() && s.world.objects.empty()) {
    root.Fail("a world with robots or objects (keys world, robots)", "an empty world");
  }
  if (s.world_doc == nullptr) {
    CheckWorld(*doc, s.world);
  } else if (types || robots) {
    CheckWorld(*s.world_doc, *doc, s.world);
  } else {
    CheckWorld(*s.world_doc, s.world);
  }

  if (auto e = root.Find("engine")) s.engine = e->OneOf({"box2d", "mujoco"});
  if (auto n = root.Find("seed")) s.seed = static_cast<std::uint64_t>(n->Int(0, (1LL << 53)));
  if (auto n = root.Find("duration")) s.duration = n->PositiveNumber();
  s.controllers.assign(s.world.robots.size(), ControllerSpec{});
  std::vector<bool> explicit_controller(s.world.robots.size(), false);
  if (auto c = root.Find("controllers")) ReadControllers(*c, s, explicit_controller);
  if (auto c = root.Find("script")) ReadScript(*c, s, explicit_controller);
  if (auto r = root.Find("render")) {
    ReadRender(*r, s.render);
    if (auto o = r->Find("onboard")) ReadOnboard(*o, s.world, s.render);
    // Snapshots are rendered at steps: an interval under one step asks for
    // more snapshots than there are steps (and 1e-300 s for an endless list).
    const auto every = r->Find("snapshot_every");
    if (every && s.render.snapshot_every > 0 &&
        s.render.snapshot_every < s.world.physics.time_step) {
      std::ostringstream step;
      step << s.world.physics.time_step;
      every->Fail("0 (the first and last instant only) or an interval of at least the time step (" +
                  step.str() + " s)");
    }
  }
  if (auto r = root.Find("record")) {
    r->CheckKeys({"trajectory_rate"});
    if (auto v = r->Find("trajectory_rate")) s.trajectory_rate = v->PositiveNumber();
  }
  if (auto t = root.Find("tasks")) ReadTaskSpecs(*t, s);
  if (auto a = root.Find("allocation")) {
    if (auto r = a->Find("reannounce")) s.reannounce_every = r->PositiveNumber();
    if (auto m = a->Find("messages")) s.messages_everyone = m->OneOf({"comm", "everyone"}) == "everyone";
  }
  if (auto f = root.Find("faults")) ReadFaults(*f, s);
  ReadMonitorKeys(root, &s.fault_monitor, &s.jams);  // fault_monitor, jams
  if (auto e = root.Find("expect")) ReadExpectations(*e, s);
  s.doc = std::move(doc);
  return s;
}

}  // namespace

const std::vector<std::string>& ScenarioKeys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k = {"name",       "description", "world",  "engine", "seed",
                                  "duration",   "robot_types", "robots", "controllers",
                                  "script",     "render",      "record", "expect",
                                  "faults",     "fault_monitor", "jams"};
    for (const std::string& w : WorldKeys()) k.push_back(w);
    for (const std::string& a : AllocationKeys()) k.push_back(a);
    std::vector<std::string> unique;
    for (const std::string& key : k) {
      if (std::find(unique.begin(), unique.end(), key) == unique.end()) unique.push_back(key);
    }
    return unique;
  }();
  return keys;
}

std::string ResolveInclude(const std::string& from_file, const std::string& name) {
  const fs::path p(name);
  if (p.is_absolute()) return fs::exists(p) ? name : "";
  fs::path dir = fs::absolute(fs::path(from_file)).parent_path();
  while (true) {
    const fs::path candidate = dir / p;
    if (fs::exists(candidate)) return candidate.lexically_normal().string();
    if (dir == dir.root_path() || dir.empty()) return "";
    dir = dir.parent_path();
  }
}

Scenario LoadScenario(const std::string& path) { return ReadScenario(Document::Load(path)); }
Scenario ParseScenario(const std::string& text, const std::string& file) {
  return ReadScenario(Document::Parse(text, file));
}

}  // namespace coalesce::live
