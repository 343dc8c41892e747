#include "sim/world_file.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "allocation/device_attributes.h"

namespace coalesce::sim {
namespace {

using sim::Color;
using sim::Pose2;
using sim::Shape;
using sim::ShapeKind;
using sim::Vec2;

struct PaletteEntry {
  const char* name;
  Color color;
};
constexpr PaletteEntry kPalette[] = {
    {"red", {220, 40, 40}},     {"green", {40, 180, 60}},   {"blue", {40, 80, 220}},
    {"yellow", {240, 210, 40}}, {"orange", {240, 140, 30}}, {"purple", {140, 60, 180}},
    {"cyan", {40, 200, 220}},   {"magenta", {220, 50, 200}}, {"white", {245, 245, 245}},
    {"black", {20, 20, 20}},    {"gray", {128, 128, 128}},
};

std::string PaletteNames() {
  std::string out;
  for (const PaletteEntry& p : kPalette) out += (out.empty() ? "" : "|") + std::string(p.name);
  return out;
}

std::string Quote(const std::string& s) { return "\"" + s + "\""; }

// A key that only makes sense for another shape is an error at the key.
void RejectKeys(const Node& map, const std::string& shape, const std::vector<std::string>& keys,
                const std::string& allowed) {
  for (const std::string& k : keys) {
    if (auto n = map.Find(k)) {
      throw LoadError(n->mark(), n->path(), "the keys of shape " + shape + " (" + allowed + ")",
                      "the key '" + k + "'");
    }
  }
}

void ReadArena(const Node& n, sim::ArenaDef& a) {
  n.CheckKeys({"width", "height", "walls", "wall_thickness"});
  if (!n.IsMap()) n.Fail("a map");
  if (auto v = n.Find("width")) a.width = v->PositiveNumber();
  if (auto v = n.Find("height")) a.height = v->PositiveNumber();
  if (auto v = n.Find("walls")) a.walls = v->Bool();
  if (auto v = n.Find("wall_thickness")) a.wall_thickness = v->PositiveNumber();
}

void ReadPhysics(const Node& n, sim::PhysicsDef& p) {
  n.CheckKeys({"time_step", "velocity_iterations", "position_iterations", "gravity"});
  if (!n.IsMap()) n.Fail("a map");
  // The range of time_step is the validator's (one rule, one message).
  if (auto v = n.Find("time_step")) p.time_step = v->Number();
  if (auto v = n.Find("velocity_iterations")) p.velocity_iterations = static_cast<int>(v->Int(1, 1000));
  if (auto v = n.Find("position_iterations")) p.position_iterations = static_cast<int>(v->Int(1, 1000));
  if (auto v = n.Find("gravity")) p.gravity = v->PositiveNumber();
}

void ReadSensing(const Node& n, sim::SensingDef& sensing) {
  n.CheckKeys({"phase_groups"});
  if (!n.IsMap()) n.Fail("a map");
  if (auto v = n.Find("phase_groups")) sensing.phase_groups = static_cast<int>(v->Int(1, 1000));
}

std::string ReadId(const Node& map) {
  const Node id = map.Get("id");
  const std::string s = id.String();
  if (s.empty()) id.Fail("a non-empty id");
  return s;
}

void ReadObstacles(const Node& list, std::vector<sim::ObstacleDef>& out) {
  for (const Node& item : list.Items()) {
    if (!item.IsMap()) item.Fail("a map");
    item.CheckKeys({"id", "shape", "size", "radius", "vertices", "pose", "color"});
    sim::ObstacleDef o;
    o.id = ReadId(item);
    o.shape = ReadShape(item);
    o.pose = ReadPose(item.Get("pose"));
    if (auto c = item.Find("color")) o.color = ReadColor(*c, nullptr);
    out.push_back(std::move(o));
  }
}

void ReadObjects(const Node& list, std::vector<sim::ObjectDef>& out) {
  for (const Node& item : list.Items()) {
    if (!item.IsMap()) item.Fail("a map");
    item.CheckKeys({"id", "kind", "shape", "size", "radius", "vertices", "pose", "mass", "friction",
                    "color", "color_name", "fiducial"});
    sim::ObjectDef o;
    o.id = ReadId(item);
    if (auto k = item.Find("kind")) o.kind = k->OneOf({"box", "puck"});
    o.shape = ReadShape(item);
    o.pose = ReadPose(item.Get("pose"));
    if (auto m = item.Find("mass")) o.mass = m->PositiveNumber();
    if (auto f = item.Find("friction")) o.ground_friction = f->NonNegativeNumber();
    std::string palette_name;
    if (auto c = item.Find("color")) o.color = ReadColor(*c, &palette_name);
    if (auto cn = item.Find("color_name")) {
      o.color_name = cn->String();
      // A color named but not given takes the palette's value.
      if (!item.Find("color")) PaletteColor(o.color_name, &o.color);
    } else {
      o.color_name = palette_name;
    }
    if (auto f = item.Find("fiducial")) o.fiducial_id = static_cast<int>(f->Int(0, 1000000000));
    out.push_back(std::move(o));
  }
}

// A camera's `model:`; any other kind has no such key (its readings have
// one computation).
sim::CameraModel ReadCameraModel(const std::string& kind, const Node& value) {
  if (kind != "camera") {
    value.Fail("an attribute of " + kind + " (" + allocation::AttributeNames(kind) + ")",
               "\"model\" (a camera's key)");
  }
  return value.OneOf({"geometric", "rendered"}) == "rendered" ? sim::CameraModel::kRendered
                                                              : sim::CameraModel::kGeometric;
}

sim::DeviceDef ReadDevice(const Node& item, const std::vector<std::string>& declared_kinds) {
  if (!item.IsMap()) item.Fail("a map");
  sim::DeviceDef d;
  const Node kind = item.Get("kind");
  d.kind = kind.String();
  const auto& builtin = BuiltinDeviceKinds();
  if (std::find(builtin.begin(), builtin.end(), d.kind) == builtin.end() &&
      std::find(declared_kinds.begin(), declared_kinds.end(), d.kind) == declared_kinds.end()) {
    kind.Fail("a declared device kind", Quote(d.kind));
  }
  for (const auto& [key, value] : item.Entries()) {
    if (key == "kind") continue;
    if (key == "name") {
      d.name = value.String();
      if (d.name.empty()) value.Fail("a non-empty device name");
    } else if (key == "mount") {
      d.mount = ReadPose(value);
    } else if (key == "model") {
      d.model = ReadCameraModel(d.kind, value);
    } else {
      // Any other key is a numeric attribute (fov [deg], range [m], rate [Hz], ...);
      // ValidateWorldDef checks names and ranges against the table.
      d.attributes[key] = value.Number();
    }
  }
  // The one place defaults are resolved for worlds and scenarios: from here
  // on the device carries every attribute of its kind.
  allocation::ResolveDeviceDefaults(d.kind, d.attributes);
  return d;
}

std::vector<std::string> With(std::vector<std::string> keys, const std::vector<std::string>& extra) {
  keys.insert(keys.end(), extra.begin(), extra.end());
  return keys;
}

void ReadRobotType(const std::string& name, const Node& n, sim::RobotTypeDef& t,
                   const std::vector<std::string>& declared_kinds,
                   const std::vector<std::string>& extra_keys) {
  if (!n.IsMap()) n.Fail("a map");
  n.CheckKeys(With({"body", "color", "devices"}, extra_keys));
  t.name = name;
  if (auto body = n.Find("body")) {
    if (!body->IsMap()) body->Fail("a map");
    body->CheckKeys({"shape", "size", "radius", "vertices", "mass", "wheel_base", "max_wheel_speed",
                     "max_force", "friction"});
    if (body->Find("shape") || body->Find("size") || body->Find("radius") || body->Find("vertices")) {
      t.shape = ReadShape(*body);
    }
    if (auto v = body->Find("mass")) t.mass = v->PositiveNumber();
    if (auto v = body->Find("wheel_base")) t.wheel_base = v->PositiveNumber();
    if (auto v = body->Find("max_wheel_speed")) t.max_wheel_speed = v->PositiveNumber();
    if (auto v = body->Find("max_force")) t.max_force = v->PositiveNumber();
    if (auto v = body->Find("friction")) t.ground_friction = v->NonNegativeNumber();
  }
  if (auto c = n.Find("color")) t.color = ReadColor(*c, nullptr);
  if (auto devices = n.Find("devices")) {
    std::vector<Node> items = devices->Items();
    std::map<std::string, int> per_kind;  // for default names
    for (const Node& item : items) {
      sim::DeviceDef d = ReadDevice(item, declared_kinds);
      if (d.name.empty()) {
        const int k = ++per_kind[d.kind];
        d.name = k == 1 ? d.kind : d.kind + "_" + std::to_string(k);
      }
      for (size_t j = 0; j < t.devices.size(); ++j) {
        if (t.devices[j].name == d.name) {
          const Node at = item.Find("name") ? *item.Find("name") : item.Get("kind");
          at.Fail("a device name unique on its robot type",
                  Quote(d.name) + ", also devices[" + std::to_string(j) + "]");
        }
      }
      t.devices.push_back(std::move(d));
    }
  }
}

}  // namespace

const std::vector<std::string>& WorldKeys() {
  static const std::vector<std::string> keys = {"name",      "arena",   "physics",
                                                "sensing",   "obstacles", "objects"};
  return keys;
}

const std::vector<std::string>& WorldFileKeys() {
  static const std::vector<std::string> keys = {"name",    "arena",       "physics", "sensing",
                                                "obstacles", "objects", "robot_types", "robots"};
  return keys;
}

const std::vector<std::string>& BuiltinDeviceKinds() {
  static const std::vector<std::string> kinds = {"bumper", "camera",   "fiducial",  "laser", "sonar",
                                                 "gps",    "odometry", "arm", "container", "comm"};
  return kinds;
}

bool PaletteColor(const std::string& name, Color* color) {
  for (const PaletteEntry& p : kPalette) {
    if (name == p.name) {
      *color = p.color;
      return true;
    }
  }
  return false;
}

Color ReadColor(const Node& node, std::string* name) {
  const std::string want = "a color [r, g, b] of whole numbers 0-255 or one of " + PaletteNames();
  if (node.IsList()) {
    if (node.Size() != 3) node.Fail(want);
    std::vector<Node> items = node.Items();
    Color c;
    c.r = static_cast<std::uint8_t>(items[0].Int(0, 255));
    c.g = static_cast<std::uint8_t>(items[1].Int(0, 255));
    c.b = static_cast<std::uint8_t>(items[2].Int(0, 255));
    return c;
  }
  if (!node.IsScalar() || node.IsNull()) node.Fail(want);
  Color c;
  if (!PaletteColor(node.Scalar(), &c)) node.Fail(want);
  if (name) *name = node.Scalar();
  return c;
}

Pose2 ReadPose(const Node& node) {
  if (!node.IsList() || (node.Size() != 2 && node.Size() != 3)) {
    node.Fail("a pose [x, y] or [x, y, theta]");
  }
  const std::vector<double> v = node.Numbers(0);
  return Pose2{v[0], v[1], v.size() == 3 ? v[2] : 0.0};
}

Shape ReadShape(const Node& map) {
  Shape s;
  const std::string kind = map.Get("shape").OneOf({"box", "circle", "polygon"});
  if (kind == "box") {
    RejectKeys(map, kind, {"radius", "vertices"}, "size");
    const Node size = map.Get("size");
    if (!size.IsList() || size.Size() != 2) size.Fail("a size [width, height]");
    std::vector<Node> items = size.Items();
    s.kind = ShapeKind::kBox;
    s.half_extents = {items[0].PositiveNumber() / 2, items[1].PositiveNumber() / 2};
  } else if (kind == "circle") {
    RejectKeys(map, kind, {"size", "vertices"}, "radius");
    s.kind = ShapeKind::kCircle;
    s.radius = map.Get("radius").PositiveNumber();
  } else {
    RejectKeys(map, kind, {"size", "radius"}, "vertices");
    const Node list = map.Get("vertices");
    if (!list.IsList()) list.Fail("a list of vertices [x, y]");
    s.kind = ShapeKind::kPolygon;
    for (const Node& v : list.Items()) {
      const std::vector<double> xy = v.Numbers(2);
      s.vertices.push_back({xy[0], xy[1]});
    }
    // Clockwise lists are accepted and reversed; convexity is the validator's.
    double twice_area = 0;
    for (size_t i = 0; i < s.vertices.size(); ++i) {
      twice_area += sim::Cross(s.vertices[i], s.vertices[(i + 1) % s.vertices.size()]);
    }
    if (twice_area < 0) std::reverse(s.vertices.begin(), s.vertices.end());
  }
  return s;
}

void ReadWorldKeys(const Node& map, sim::WorldDef& def) {
  if (auto n = map.Find("name")) def.name = n->String();
  if (auto n = map.Find("arena")) ReadArena(*n, def.arena);
  if (auto n = map.Find("physics")) ReadPhysics(*n, def.physics);
  if (auto n = map.Find("sensing")) ReadSensing(*n, def.sensing);
  if (auto n = map.Find("obstacles")) ReadObstacles(*n, def.obstacles);
  if (auto n = map.Find("objects")) ReadObjects(*n, def.objects);
}

void ReadRobotTypes(const Node& robot_types, sim::WorldDef& def,
                    const std::vector<std::string>& declared_kinds,
                    const std::vector<std::string>& extra_type_keys) {
  if (!robot_types.IsMap()) robot_types.Fail("a map of robot type names to types");
  for (const auto& [name, node] : robot_types.Entries()) {
    sim::RobotTypeDef t;
    ReadRobotType(name, node, t, declared_kinds, extra_type_keys);
    def.robot_types[name] = std::move(t);
  }
}

void ReadRobots(const Node& robots, sim::WorldDef& def, const std::vector<std::string>& extra_robot_keys) {
  for (const Node& item : robots.Items()) {
    if (!item.IsMap()) item.Fail("a map");
    item.CheckKeys(With({"id", "type", "pose", "group", "fiducial"}, extra_robot_keys));
    sim::RobotDef r;
    r.id = ReadId(item);
    r.type = item.Get("type").String();
    r.pose = ReadPose(item.Get("pose"));
    if (auto g = item.Find("group")) r.group = g->Strings();
    if (auto f = item.Find("fiducial")) r.fiducial_id = static_cast<int>(f->Int(0, 1000000000));
    def.robots.push_back(std::move(r));
  }
}

void CheckWorld(const Document& doc, const sim::WorldDef& def) {
  const std::vector<sim::DefIssue> issues = sim::ValidateWorldDef(def);
  if (!issues.empty()) throw doc.ErrorAt(issues[0].path, issues[0].expected, issues[0].got);
}

void CheckWorld(const Document& world_doc, const Document& robots_doc, const sim::WorldDef& def) {
  const std::vector<sim::DefIssue> issues = sim::ValidateWorldDef(def);
  if (issues.empty()) return;
  const sim::DefIssue& i = issues[0];
  const bool robots = i.path.rfind("robots", 0) == 0 || i.path.rfind("robot_types", 0) == 0;
  throw (robots ? robots_doc : world_doc).ErrorAt(i.path, i.expected, i.got);
}

namespace {
WorldFile ReadWorldDocument(std::unique_ptr<Document> doc) {
  WorldFile out;
  const Node root = doc->Root();
  if (!root.IsMap()) root.Fail("a world map");
  root.CheckKeys(WorldFileKeys());
  ReadWorldKeys(root, out.def);
  if (auto n = root.Find("robot_types")) ReadRobotTypes(*n, out.def, {});
  if (auto n = root.Find("robots")) ReadRobots(*n, out.def);
  CheckWorld(*doc, out.def);
  out.doc = std::move(doc);
  return out;
}
}  // namespace

WorldFile LoadWorld(const std::string& path) { return ReadWorldDocument(Document::Load(path)); }

WorldFile ParseWorld(const std::string& text, const std::string& file) {
  return ReadWorldDocument(Document::Parse(text, file));
}

sim::WorldDef LoadWorldFile(const std::string& path) { return LoadWorld(path).def; }

}  // namespace coalesce::sim
