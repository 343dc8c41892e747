#include "tools/cli/scenario_loader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "tools/cli/world_loader.h"

namespace coalesce::cli {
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

ControllerSpec ReadController(const Node& n, const ControllerSpec& base) {
  n.CheckKeys({"behavior", "speed", "avoid_distance", "turn_speed"});
  if (!n.IsMap()) n.Fail("a map");
  ControllerSpec c = base;
  if (auto v = n.Find("behavior")) c.behavior = v->OneOf({"idle", "wander", "script"});
  if (auto v = n.Find("speed")) c.speed = v->PositiveNumber();
  if (auto v = n.Find("avoid_distance")) c.avoid_distance = v->PositiveNumber();
  if (auto v = n.Find("turn_speed")) c.turn_speed = v->PositiveNumber();
  return c;
}

void ReadControllers(const Node& n, Scenario& s, std::vector<bool>& explicit_controller) {
  if (!n.IsMap()) n.Fail("a map of robot id (or 'default') to controller");
  ControllerSpec base;
  if (auto d = n.Find("default")) base = ReadController(*d, base);
  s.controllers.assign(s.world.robots.size(), base);
  for (const auto& [key, value] : n.Entries()) {
    if (key == "default") continue;
    auto it = std::find_if(s.world.robots.begin(), s.world.robots.end(),
                           [&](const sim::RobotDef& r) { return r.id == key; });
    if (it == s.world.robots.end()) {
      throw LoadError(value.mark(), value.path(), "a robot id or 'default'", "the key '" + key + "'");
    }
    s.controllers[it - s.world.robots.begin()] = ReadController(value, base);
    explicit_controller[it - s.world.robots.begin()] = true;
  }
}

void ReadScript(const Node& n, Scenario& s, const std::vector<bool>& explicit_controller) {
  for (const Node& item : n.Items()) {
    item.CheckKeys({"robot", "at", "left", "right"});
    if (!item.IsMap()) item.Fail("a map");
    ScriptCommand c;
    const Node robot = item.Get("robot");
    const std::string id = robot.String();
    auto it = std::find_if(s.world.robots.begin(), s.world.robots.end(),
                           [&](const sim::RobotDef& r) { return r.id == id; });
    if (it == s.world.robots.end()) robot.Fail("a robot id");
    c.robot = static_cast<int>(it - s.world.robots.begin());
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

void ReadRender(const Node& n, RenderSpec& r) {
  n.CheckKeys({"width", "height", "snapshot_every", "snapshots_at", "video", "video_fps", "fov",
               "sight_lines"});
  if (!n.IsMap()) n.Fail("a map");
  if (auto v = n.Find("width")) r.width = static_cast<int>(v->Int(16, 4096));
  if (auto v = n.Find("height")) r.height = static_cast<int>(v->Int(16, 4096));
  if (auto v = n.Find("snapshot_every")) r.snapshot_every = v->NonNegativeNumber();
  if (auto v = n.Find("snapshots_at")) {
    for (const Node& t : v->Items()) r.snapshots_at.push_back(t.NonNegativeNumber());
  }
  if (auto v = n.Find("video")) r.video = v->Bool();
  if (auto v = n.Find("video_fps")) r.video_fps = v->NumberIn(1, 120);
  if (auto v = n.Find("fov")) r.fov = v->Bool();
  if (auto v = n.Find("sight_lines")) r.sight_lines = v->Bool();
}

sim::Vec2 ReadPoint(const Node& n) {
  const std::vector<double> v = n.Numbers(0);
  if (v.size() < 2 || v.size() > 3) n.Fail("a point [x, y]");
  return {v[0], v[1]};
}

// The task keys that say how a task is carried out; the problem loader reads
// the rest (and checks the key set).
void ReadTaskSpecs(const Node& list, Scenario& s) {
  for (const Node& item : list.Items()) {
    behaviors::TaskSpec spec;
    spec.id = item.Get("id").String();
    if (auto v = item.Find("type")) spec.type = v->String();
    if (auto v = item.Find("goal")) spec.goal = ReadPoint(*v);
    if (!spec.goal) {
      if (auto v = item.Find("place")) spec.goal = ReadPoint(*v);
    }
    if (auto v = item.Find("radius")) spec.goal_radius = v->PositiveNumber();
    if (auto v = item.Find("target")) {
      spec.target = v->String();
      const bool object = std::any_of(s.world.objects.begin(), s.world.objects.end(),
                                      [&](const sim::ObjectDef& o) { return o.id == spec.target; });
      const bool robot = std::any_of(s.world.robots.begin(), s.world.robots.end(),
                                     [&](const sim::RobotDef& r) { return r.id == spec.target; });
      if (!object && !robot) v->Fail("an object or robot id of the world");
      for (const sim::ObjectDef& o : s.world.objects) {
        if (o.id != spec.target) continue;
        // What a pusher needs to recognise and square up to the box.
        if (!o.color_name.empty()) spec.color = o.color_name;
        if (o.fiducial_id >= 0) spec.numbers["fiducial"] = o.fiducial_id;
        if (o.shape.kind == sim::ShapeKind::kBox) {
          spec.numbers["box_length"] = 2 * o.shape.half_extents.x;
          spec.numbers["box_width"] = 2 * o.shape.half_extents.y;
        }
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
    if (auto v = item.Find("deadline")) spec.time_limit = v->PositiveNumber();
    if (auto v = item.Find("posts")) {
      for (const Node& p : v->Items()) spec.posts.push_back(ReadPoint(p));
    }
    if (auto v = item.Find("count")) spec.count = static_cast<int>(v->Int(1, 1000000));
    if (auto v = item.Find("color")) spec.color = v->String();
    if (auto v = item.Find("numbers")) {
      for (const auto& [k, n] : v->Entries()) spec.numbers[k] = n.Number();
    }
    spec.numbers["arena_width"] = s.world.arena.width;
    spec.numbers["arena_height"] = s.world.arena.height;
    s.tasks.push_back(std::move(spec));
  }
}

// A task the live loop adds from an IQ-ASyMTRe plan (find-entity:F3->L3,
// behaviors/task_manager_plan.cc), between two robots of the scenario.
bool IsPlanStepId(const std::string& id, const sim::WorldDef& world) {
  const std::string prefix = "find-entity:";
  const size_t arrow = id.find("->");
  if (id.rfind(prefix, 0) != 0 || arrow == std::string::npos) return false;
  const std::string a = id.substr(prefix.size(), arrow - prefix.size()), b = id.substr(arrow + 2);
  auto known = [&](const std::string& r) {
    return std::any_of(world.robots.begin(), world.robots.end(),
                       [&](const sim::RobotDef& d) { return d.id == r; });
  };
  return known(a) && known(b);
}

void ReadExpectations(const Node& n, Scenario& s) {
  for (const Node& item : n.Items()) {
    if (!item.IsMap()) item.Fail("a map");
    // Allocation criteria (task, method, stats, total_value) are the problem
    // loader's; run criteria name an object, a robot, or a task's outcome.
    if (item.Find("outcome")) {
      item.CheckKeys({"task", "outcome", "coalition", "score"});
      const std::string id = item.Get("task").String();
      if (std::none_of(s.tasks.begin(), s.tasks.end(),
                       [&](const behaviors::TaskSpec& t) { return t.id == id; }) &&
          !IsPlanStepId(id, s.world)) {
        item.Get("task").Fail("a task id of the scenario or a plan step find-entity:ROBOT->ROBOT");
      }
      item.Get("outcome").OneOf({"succeeded", "failed"});
      if (auto sc = item.Find("score")) {
        sc->CheckKeys({"approx", "tol"});
        sc->Get("approx").Number();
        if (auto t = sc->Find("tol")) t->Number();
      }
      if (auto c = item.Find("coalition")) {
        for (const Node& r : c->Items()) {
          const std::string rid = r.String();
          if (std::none_of(s.world.robots.begin(), s.world.robots.end(),
                           [&](const sim::RobotDef& d) { return d.id == rid; })) {
            r.Fail("a robot id of the scenario");
          }
        }
      }
      s.expect.push_back({item.ToTree(), item.mark()});
      continue;
    }
    if (!item.Find("object") && !item.Find("robot")) continue;
    item.CheckKeys({"object", "robot", "displacement", "rotation_deg", "distance", "position",
                    "within"});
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
      const std::string id = r->String();
      if (std::none_of(s.world.robots.begin(), s.world.robots.end(),
                       [&](const sim::RobotDef& d) { return d.id == id; })) {
        r->Fail("a robot id of the scenario");
      }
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
    ReadRobots(*robots, s.world);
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

  if (auto e = root.Find("engine")) s.engine = e->OneOf({"box2d"});
  if (auto n = root.Find("seed")) s.seed = static_cast<std::uint64_t>(n->Int(0, (1LL << 53)));
  if (auto n = root.Find("duration")) s.duration = n->PositiveNumber();
  s.controllers.assign(s.world.robots.size(), ControllerSpec{});
  std::vector<bool> explicit_controller(s.world.robots.size(), false);
  if (auto c = root.Find("controllers")) ReadControllers(*c, s, explicit_controller);
  if (auto c = root.Find("script")) ReadScript(*c, s, explicit_controller);
  if (auto r = root.Find("render")) ReadRender(*r, s.render);
  if (auto r = root.Find("record")) {
    r->CheckKeys({"trajectory_rate"});
    if (auto v = r->Find("trajectory_rate")) s.trajectory_rate = v->PositiveNumber();
  }
  if (auto t = root.Find("tasks")) ReadTaskSpecs(*t, s);
  if (auto a = root.Find("allocation")) {
    if (auto r = a->Find("reannounce")) s.reannounce_every = r->PositiveNumber();
    if (auto m = a->Find("messages")) s.messages_everyone = m->OneOf({"comm", "everyone"}) == "everyone";
  }
  if (auto e = root.Find("expect")) ReadExpectations(*e, s);
  s.doc = std::move(doc);
  return s;
}

}  // namespace

const std::vector<std::string>& ScenarioKeys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k = {"name",       "description", "world",  "engine", "seed",
                                  "duration",   "robot_types", "robots", "controllers",
                                  "script",     "render",      "record", "expect"};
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

}  // namespace coalesce::cli
