// ValidateWorldDef: physical nonsense is rejected before a backend is built.
// Every issue names the element by the key path the loader uses, so the
// loader can point at file:line:col.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include "sim/overlap.h"
#include "sim/sensor_readings.h"
#include "sim/world_def.h"

namespace coalesce::sim {
namespace {

// Bodies closer than this count as touching, not overlapping.
constexpr double kTouchTolerance = 1e-9;
// Box2D welds polygon vertices closer than half its linear slop (2.5 mm); a
// polygon with such vertices would silently change shape.
constexpr double kMinPolygonEdge = 0.005;
constexpr size_t kMaxPolygonVertices = 8;

// Box2D stores positions, angles and mass properties in single-precision
// floats and asserts (b2IsValid) on a non-finite one, so every number that
// reaches it is bounded well inside the float range, where it also keeps
// millimetre precision. The ranges are documented in worlds/README.md.
constexpr double kMaxLength = 1000;      // m: arena sides, sizes, |coordinates|
constexpr double kMinLength = 0.005;     // m: radii, wheel base; Box2D's linear slop
constexpr double kMaxAngle = 100;        // rad: |theta|, 16 turns
constexpr double kMinMass = 1e-3;        // kg; Box2D inverts masses
constexpr double kMaxMass = 1e5;         // kg
constexpr double kMaxFriction = 10;      // Coulomb coefficient
constexpr double kMaxForce = 1e5;        // N
constexpr double kMaxWheelSpeed = 100;   // m/s: under 2 m (Box2D's b2_maxTranslation) a step
constexpr double kMaxGravity = 100;      // m/s^2
constexpr double kMinTimeStep = 1e-4;    // s
constexpr double kMaxTimeStep = 0.1;     // s
constexpr double kMaxAttribute = 1e9;    // |a declared kind's attribute|; the table bounds the rest

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}
std::string Quote(const std::string& s) { return "\"" + s + "\""; }
std::string NumberGot(double v) { return "the number " + Num(v); }

// The bodies already accepted, bucketed by bounding box on a 1 m grid, so
// that a start-pose overlap check visits the few bodies near a new one
// instead of every earlier body (10,000 robots took 88% of a short run's
// time in the pairwise loop). Bodies spanning more than kMaxCells cells
// (long obstacles) sit in a list every query returns. Candidates come back
// ascending, so the first overlap reported is the one the pairwise loop
// reported: two shapes that interpenetrate have overlapping bounds.
class OverlapGrid {
 public:
  void Add(int id, const Bounds& b) {
    CellRange r;
    if (!Range(b, &r)) {
      big_.push_back(id);
      return;
    }
    for (std::int64_t y = r.y0; y <= r.y1; ++y)
      for (std::int64_t x = r.x0; x <= r.x1; ++x) cells_[Key(x, y)].push_back(id);
  }
  // The ids added whose bounds may meet `b`, ascending and without repeats.
  void Candidates(const Bounds& b, std::vector<int>* out) const {
    out->assign(big_.begin(), big_.end());
    CellRange r;
    if (!Range(b, &r)) {
      // A large query: every body added, still ascending.
      for (const auto& [key, ids] : cells_) out->insert(out->end(), ids.begin(), ids.end());
    } else {
      for (std::int64_t y = r.y0; y <= r.y1; ++y) {
        for (std::int64_t x = r.x0; x <= r.x1; ++x) {
          auto it = cells_.find(Key(x, y));
          if (it != cells_.end()) out->insert(out->end(), it->second.begin(), it->second.end());
        }
      }
    }
    std::sort(out->begin(), out->end());
    out->erase(std::unique(out->begin(), out->end()), out->end());
  }

 private:
  static constexpr double kCell = 1.0;           // m
  static constexpr std::int64_t kMaxCells = 64;  // per body, else in big_
  struct CellRange {
    std::int64_t x0, y0, x1, y1;
  };
  // Cell coordinates of the bounds widened by a margin (so rounding never
  // splits touching bounds); false when they span too many cells or lie
  // outside the range a key holds.
  static bool Range(const Bounds& b, CellRange* r) {
    constexpr double kMargin = 1e-6, kLimit = 1e6;
    const double lo_x = (b.lo.x - kMargin) / kCell, lo_y = (b.lo.y - kMargin) / kCell;
    const double hi_x = (b.hi.x + kMargin) / kCell, hi_y = (b.hi.y + kMargin) / kCell;
    if (!(lo_x > -kLimit && lo_y > -kLimit && hi_x < kLimit && hi_y < kLimit)) return false;
    *r = {static_cast<std::int64_t>(std::floor(lo_x)), static_cast<std::int64_t>(std::floor(lo_y)),
          static_cast<std::int64_t>(std::floor(hi_x)), static_cast<std::int64_t>(std::floor(hi_y))};
    return (r->x1 - r->x0 + 1) * (r->y1 - r->y0 + 1) <= kMaxCells;
  }
  static std::int64_t Key(std::int64_t x, std::int64_t y) { return x * (1 << 22) + y; }
  // Looked up by key only; Candidates sorts what it collects, so the map's
  // order never reaches a result.
  std::unordered_map<std::int64_t, std::vector<int>> cells_;
  std::vector<int> big_;
};

class Validator {
 public:
  explicit Validator(const WorldDef& def) : def_(def) {}

  std::vector<DefIssue> Run() {
    CheckPhysics();
    CheckArena();
    for (const auto& [name, type] : def_.robot_types) CheckRobotType(name, type);
    CheckIds();
    CheckObstacles();
    CheckObjects();
    CheckRobots();
    return std::move(issues_);
  }

 private:
  void Add(const std::string& path, const std::string& expected, const std::string& got) {
    issues_.push_back({path, expected, got});
  }

  // A finite number > 0; returns whether it was.
  bool Positive(const std::string& path, double v) {
    if (!std::isfinite(v)) {
      Add(path, "a finite number", NumberGot(v));
      return false;
    }
    if (!(v > 0)) {
      Add(path, "a positive number", NumberGot(v));
      return false;
    }
    return true;
  }
  bool NonNegative(const std::string& path, double v) {
    if (!std::isfinite(v)) {
      Add(path, "a finite number", NumberGot(v));
      return false;
    }
    if (v < 0) {
      Add(path, "a number >= 0", NumberGot(v));
      return false;
    }
    return true;
  }
  // A finite number in [lo, hi] (in (lo, hi] when `lo_open`).
  bool InRange(const std::string& path, double v, double lo, double hi, bool lo_open = false) {
    if (!std::isfinite(v)) {
      Add(path, "a finite number", NumberGot(v));
      return false;
    }
    if (v < lo || v > hi || (lo_open && v == lo)) {
      Add(path, std::string("a number in ") + (lo_open ? "(" : "[") + Num(lo) + ", " + Num(hi) + "]",
          NumberGot(v));
      return false;
    }
    return true;
  }
  // A finite number > 0 and at most `hi`.
  bool Positive(const std::string& path, double v, double hi) {
    return Positive(path, v) && InRange(path, v, 0, hi, true);
  }
  bool NonNegative(const std::string& path, double v, double hi) {
    return NonNegative(path, v) && InRange(path, v, 0, hi);
  }
  // A whole number in [lo, hi].
  bool WholeInRange(const std::string& path, double v, int lo, int hi) {
    if (std::isfinite(v) && v == std::floor(v) && v >= lo && v <= hi) return true;
    Add(path, "a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
        NumberGot(v));
    return false;
  }
  bool FinitePose(const std::string& path, const Pose2& p) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta)) {
      Add(path, "a pose of finite numbers",
          "(" + Num(p.x) + ", " + Num(p.y) + ", " + Num(p.theta) + ")");
      return false;
    }
    if (std::fabs(p.x) > kMaxLength || std::fabs(p.y) > kMaxLength) {
      Add(path, "a pose with |x|, |y| <= " + Num(kMaxLength) + " m",
          "(" + Num(p.x) + ", " + Num(p.y) + ", " + Num(p.theta) + ")");
      return false;
    }
    if (std::fabs(p.theta) > kMaxAngle) {
      Add(path, "a pose with |theta| <= " + Num(kMaxAngle) + " rad",
          "(" + Num(p.x) + ", " + Num(p.y) + ", " + Num(p.theta) + ")");
      return false;
    }
    return true;
  }

  // `prefix` is the map holding the shape keys (size, radius, vertices).
  bool CheckShape(const std::string& prefix, const Shape& s) {
    switch (s.kind) {
      case ShapeKind::kCircle:
        return Positive(prefix + ".radius", s.radius) &&
               InRange(prefix + ".radius", s.radius, kMinLength, kMaxLength);
      case ShapeKind::kBox: {
        const std::string path = prefix + ".size";
        for (double h : {s.half_extents.x, s.half_extents.y}) {
          if (!std::isfinite(h) || !(h > 0)) {
            Add(path, "two finite positive sizes",
                "(" + Num(2 * s.half_extents.x) + ", " + Num(2 * s.half_extents.y) + ")");
            return false;
          }
          if (2 * h > kMaxLength) {
            Add(path, "two sizes of at most " + Num(kMaxLength) + " m",
                "(" + Num(2 * s.half_extents.x) + ", " + Num(2 * s.half_extents.y) + ")");
            return false;
          }
        }
        return CheckSkin(path, s);
      }
      case ShapeKind::kPolygon:
        return CheckPolygon(prefix + ".vertices", s.vertices) && CheckSkin(prefix + ".vertices", s);
    }
    return false;
  }

  bool CheckSkin(const std::string& path, const Shape& s) {
    if (!InsetOutline(s, kPolygonSkin, kMinInsetEdge).empty()) return true;
    Add(path, "a shape at least " + Num(2 * kPolygonSkin + kMinInsetEdge) +
                  " m across everywhere (physics rounds polygons with a " + Num(kPolygonSkin) + " m skin)",
        "a shape too thin");
    return false;
  }

  bool CheckPolygon(const std::string& path, const std::vector<Vec2>& v) {
    const size_t n = v.size();
    if (n < 3 || n > kMaxPolygonVertices) {
      Add(path, "3 to " + std::to_string(kMaxPolygonVertices) + " vertices", std::to_string(n) + " vertices");
      return false;
    }
    for (const Vec2& p : v) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
        Add(path, "finite vertices", "(" + Num(p.x) + ", " + Num(p.y) + ")");
        return false;
      }
      if (std::fabs(p.x) > kMaxLength || std::fabs(p.y) > kMaxLength) {
        Add(path, "vertices with |x|, |y| <= " + Num(kMaxLength) + " m",
            "(" + Num(p.x) + ", " + Num(p.y) + ")");
        return false;
      }
    }
    for (size_t i = 0; i < n; ++i) {
      const Vec2 a = v[i], b = v[(i + 1) % n], c = v[(i + 2) % n];
      if (Norm(b - a) < kMinPolygonEdge) {
        Add(path, "vertices at least " + Num(kMinPolygonEdge) + " m apart",
            "vertices " + std::to_string(i) + " and " + std::to_string((i + 1) % n) + " " +
                Num(Norm(b - a)) + " m apart");
        return false;
      }
      if (!(Cross(b - a, c - b) > 0)) {
        Add(path, "convex counter-clockwise vertices",
            "a reflex or straight corner at vertex " + std::to_string((i + 1) % n));
        return false;
      }
    }
    // Every corner turning left is not enough: a star winds around twice.
    double turning = 0;
    for (size_t i = 0; i < n; ++i) {
      const Vec2 e1 = v[(i + 1) % n] - v[i], e2 = v[(i + 2) % n] - v[(i + 1) % n];
      turning += std::atan2(Cross(e1, e2), Dot(e1, e2));
    }
    if (turning > 2 * M_PI + 1e-6) {
      Add(path, "convex counter-clockwise vertices", "a self-intersecting outline");
      return false;
    }
    return true;
  }

  void CheckPhysics() {
    const PhysicsDef& p = def_.physics;
    // The lower bound keeps a run's step count (duration / time_step) far
    // from overflowing and from rounding to zero steps.
    if (!std::isfinite(p.time_step) || !(p.time_step >= kMinTimeStep) ||
        p.time_step > kMaxTimeStep) {
      Add("physics.time_step", "a time step in [" + Num(kMinTimeStep) + ", " + Num(kMaxTimeStep) + "] s",
          NumberGot(p.time_step));
    }
    if (p.velocity_iterations < 1 || p.velocity_iterations > 1000) {
      Add("physics.velocity_iterations", "a whole number in [1, 1000]", NumberGot(p.velocity_iterations));
    }
    if (p.position_iterations < 1 || p.position_iterations > 1000) {
      Add("physics.position_iterations", "a whole number in [1, 1000]", NumberGot(p.position_iterations));
    }
    Positive("physics.gravity", p.gravity, kMaxGravity);
  }

  void CheckArena() {
    const ArenaDef& a = def_.arena;
    arena_ok_ = Positive("arena.width", a.width, kMaxLength);
    arena_ok_ = Positive("arena.height", a.height, kMaxLength) && arena_ok_;
    if (a.walls) {
      arena_ok_ = Positive("arena.wall_thickness", a.wall_thickness, kMaxLength) && arena_ok_;
    }
  }

  void CheckRobotType(const std::string& name, const RobotTypeDef& t) {
    const std::string body = "robot_types." + name + ".body";
    bool ok = CheckShape(body, t.shape);
    ok = Mass(body + ".mass", t.mass) && ok;
    ok = (Positive(body + ".wheel_base", t.wheel_base) &&
          InRange(body + ".wheel_base", t.wheel_base, kMinLength, kMaxLength)) && ok;
    ok = Positive(body + ".max_wheel_speed", t.max_wheel_speed, kMaxWheelSpeed) && ok;
    ok = Positive(body + ".max_force", t.max_force, kMaxForce) && ok;
    ok = NonNegative(body + ".friction", t.ground_friction, kMaxFriction) && ok;
    std::map<std::string, size_t> names;
    for (size_t j = 0; j < t.devices.size(); ++j) {
      const DeviceDef& d = t.devices[j];
      const std::string dp = "robot_types." + name + ".devices[" + std::to_string(j) + "]";
      if (d.kind.empty()) Add(dp + ".kind", "a device kind", "an empty string");
      if (!d.name.empty()) {
        auto [it, fresh] = names.emplace(d.name, j);
        if (!fresh) {
          Add(dp + ".name", "a device name unique on its robot type",
              Quote(d.name) + ", also devices[" + std::to_string(it->second) + "]");
        }
      }
      CheckDeviceAttributes(dp, d);
      FinitePose(dp + ".mount", d.mount);
    }
    type_ok_[name] = ok;
  }

  bool Mass(const std::string& path, double v) {
    return Positive(path, v) && InRange(path, v, kMinMass, kMaxMass);
  }

  // Every attribute against the table (allocation/device_attributes.h): a
  // bad one is rejected at load with its position instead of when the run
  // builds its sensors. A declared kind's own attributes are resource amounts,
  // which allocation adds and compares.
  void CheckDeviceAttributes(const std::string& dp, const DeviceDef& d) {
    for (const auto& [key, value] : d.attributes) {
      const std::string path = dp + "." + key;
      if (!std::isfinite(value)) {
        Add(path, "a finite number", NumberGot(value));
      } else if (auto bad = allocation::CheckDeviceAttribute(d.kind, key, value)) {
        Add(path, bad->expected, bad->got);
      } else if (!allocation::FindDeviceAttribute(d.kind, key) && std::fabs(value) > kMaxAttribute) {
        Add(path, "a number in [-" + Num(kMaxAttribute) + ", " + Num(kMaxAttribute) + "]",
            NumberGot(value));
      }
    }
  }

  // Ids name bodies for sensors, the renderer and expectations, so they are
  // unique across robots, objects and obstacles together.
  void CheckIds() {
    std::map<std::string, std::string> seen;  // id -> where first defined
    auto check = [&](const std::string& path, const std::string& id) {
      if (id.empty()) {
        Add(path, "a non-empty id", "an empty string");
        return;
      }
      auto [it, fresh] = seen.emplace(id, path);
      if (!fresh) Add(path, "an id not used before", Quote(id) + ", already " + it->second);
    };
    for (size_t i = 0; i < def_.obstacles.size(); ++i) {
      check("obstacles[" + std::to_string(i) + "].id", def_.obstacles[i].id);
    }
    for (size_t i = 0; i < def_.objects.size(); ++i) {
      check("objects[" + std::to_string(i) + "].id", def_.objects[i].id);
    }
    for (size_t i = 0; i < def_.robots.size(); ++i) {
      check("robots[" + std::to_string(i) + "].id", def_.robots[i].id);
    }
  }

  void CheckObstacles() {
    for (size_t i = 0; i < def_.obstacles.size(); ++i) {
      const ObstacleDef& o = def_.obstacles[i];
      const std::string p = "obstacles[" + std::to_string(i) + "]";
      bool ok = CheckShape(p, o.shape);
      ok = FinitePose(p + ".pose", o.pose) && ok;
      obstacle_ok_.push_back(ok);
      if (ok) obstacle_grid_.Add(static_cast<int>(i), WorldBounds(o.shape, o.pose));
    }
  }

  // Checks a movable body's start pose against the arena and the walls;
  // returns false when it is outside (then overlap tests are moot).
  bool CheckInArena(const std::string& path, const Shape& shape, const Pose2& pose) {
    if (!arena_ok_) return false;
    const ArenaDef& a = def_.arena;
    if (pose.x < 0 || pose.x > a.width || pose.y < 0 || pose.y > a.height) {
      Add(path, "a pose inside the arena [0, " + Num(a.width) + "] x [0, " + Num(a.height) + "]",
          "(" + Num(pose.x) + ", " + Num(pose.y) + ")");
      return false;
    }
    if (!a.walls) return true;
    // The walls fill the outside of the rectangle, so a shape overlaps a wall
    // exactly when its extent leaves the rectangle.
    const Bounds b = WorldBounds(shape, pose);
    const double past = std::max({-b.lo.x, -b.lo.y, b.hi.x - a.width, b.hi.y - a.height});
    if (past > kTouchTolerance) {
      Add(path, "a start pose clear of the arena walls", "an overlap of " + Num(past) + " m");
      return false;
    }
    return true;
  }

  void CheckObjects() {
    for (size_t i = 0; i < def_.objects.size(); ++i) {
      const ObjectDef& o = def_.objects[i];
      const std::string p = "objects[" + std::to_string(i) + "]";
      bool ok = CheckShape(p, o.shape);
      ok = Mass(p + ".mass", o.mass) && ok;
      ok = NonNegative(p + ".friction", o.ground_friction, kMaxFriction) && ok;
      if (o.kind.empty()) Add(p + ".kind", "an object kind", "an empty string");
      ok = FinitePose(p + ".pose", o.pose) && ok;
      ok = ok && CheckInArena(p + ".pose", o.shape, o.pose);
      if (ok) ok = ClearOfStatic(p + ".pose", o.shape, o.pose);
      if (ok) ok = ClearOfObjects(p + ".pose", o.shape, o.pose);
      object_ok_.push_back(ok);
      if (ok) object_grid_.Add(static_cast<int>(i), WorldBounds(o.shape, o.pose));
    }
  }

  bool ClearOfStatic(const std::string& path, const Shape& shape, const Pose2& pose) {
    obstacle_grid_.Candidates(WorldBounds(shape, pose), &candidates_);
    for (int j : candidates_) {
      const ObstacleDef& ob = def_.obstacles[j];
      const double depth = Penetration(shape, pose, ob.shape, ob.pose);
      if (depth > kTouchTolerance) {
        Add(path, "a start pose clear of obstacle " + ob.id, "an overlap of " + Num(depth) + " m");
        return false;
      }
    }
    return true;
  }

  // The accepted objects (all earlier ones while objects are checked).
  bool ClearOfObjects(const std::string& path, const Shape& shape, const Pose2& pose) {
    object_grid_.Candidates(WorldBounds(shape, pose), &candidates_);
    for (int j : candidates_) {
      const ObjectDef& o = def_.objects[j];
      const double depth = Penetration(shape, pose, o.shape, o.pose);
      if (depth > kTouchTolerance) {
        Add(path, "a start pose clear of object " + o.id, "an overlap of " + Num(depth) + " m");
        return false;
      }
    }
    return true;
  }

  // The accepted earlier robots.
  bool ClearOfRobots(const std::string& path, const Shape& shape, const Pose2& pose) {
    robot_grid_.Candidates(WorldBounds(shape, pose), &candidates_);
    for (int j : candidates_) {
      const RobotDef& other = def_.robots[j];
      const Shape& other_shape = def_.robot_types.at(other.type).shape;
      const double depth = Penetration(shape, pose, other_shape, other.pose);
      if (depth > kTouchTolerance) {
        Add(path, "a start pose clear of robot " + other.id, "an overlap of " + Num(depth) + " m");
        return false;
      }
    }
    return true;
  }

  void CheckRobots() {
    for (size_t i = 0; i < def_.robots.size(); ++i) {
      const RobotDef& r = def_.robots[i];
      const std::string p = "robots[" + std::to_string(i) + "]";
      bool ok = FinitePose(p + ".pose", r.pose);
      auto type = def_.robot_types.find(r.type);
      if (type == def_.robot_types.end()) {
        std::string known;
        for (const auto& [name, t] : def_.robot_types) known += (known.empty() ? "" : ", ") + name;
        Add(p + ".type", "a robot type defined in robot_types (" + (known.empty() ? "none" : known) + ")",
            Quote(r.type));
        continue;
      }
      const Shape& shape = type->second.shape;
      ok = ok && type_ok_[r.type];
      ok = ok && CheckInArena(p + ".pose", shape, r.pose);
      if (ok) ok = ClearOfStatic(p + ".pose", shape, r.pose);
      if (ok) ok = ClearOfObjects(p + ".pose", shape, r.pose);
      if (ok) ok = ClearOfRobots(p + ".pose", shape, r.pose);
      if (ok) robot_grid_.Add(static_cast<int>(i), WorldBounds(shape, r.pose));
    }
  }

  const WorldDef& def_;
  std::vector<DefIssue> issues_;
  bool arena_ok_ = false;
  std::map<std::string, bool> type_ok_;
  std::vector<bool> obstacle_ok_;
  std::vector<bool> object_ok_;
  // The accepted bodies, for the overlap checks; candidates_ is their scratch.
  OverlapGrid obstacle_grid_, object_grid_, robot_grid_;
  std::vector<int> candidates_;
};

}  // namespace

std::vector<DefIssue> ValidateWorldDef(const WorldDef& def) { return Validator(def).Run(); }

void ResolveDeviceDefaults(WorldDef& def) {
  for (auto& [name, type] : def.robot_types) {
    for (DeviceDef& d : type.devices) allocation::ResolveDeviceDefaults(d.kind, d.attributes);
  }
}

}  // namespace coalesce::sim
