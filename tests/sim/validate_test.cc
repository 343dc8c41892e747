// ValidateWorldDef and the exact overlap geometry under it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "sim/overlap.h"
#include "sim/world_def.h"

namespace coalesce::sim {
namespace {

Shape Box(double w, double h) {
  Shape s;
  s.kind = ShapeKind::kBox;
  s.half_extents = {w / 2, h / 2};
  return s;
}
Shape Circle(double r) {
  Shape s;
  s.kind = ShapeKind::kCircle;
  s.radius = r;
  return s;
}

TEST(OverlapTest, BoxesTouchingAreNotOverlapping) {
  EXPECT_NEAR(Penetration(Box(1, 1), {0, 0, 0}, Box(1, 1), {1, 0, 0}), 0, 1e-15);
  EXPECT_NEAR(Penetration(Box(1, 1), {0, 0, 0}, Box(1, 1), {0.9, 0, 0}), 0.1, 1e-12);
  EXPECT_NEAR(Penetration(Box(1, 1), {0, 0, 0}, Box(1, 1), {1.5, 0, 0}), -0.5, 1e-12);
}

TEST(OverlapTest, RotatedBoxCornerAgainstAFace) {
  // A unit square turned 45 degrees reaches sqrt(2)/2 from its centre.
  const double reach = std::sqrt(2.0) / 2;
  EXPECT_NEAR(Penetration(Box(1, 1), {0, 0, M_PI / 4}, Box(1, 1), {reach + 0.5 - 0.01, 0, 0}), 0.01, 1e-12);
  // Two turned squares whose bounding boxes overlap but whose outlines do not.
  EXPECT_LT(Penetration(Box(1, 1), {0, 0, M_PI / 4}, Box(1, 1), {1.3, 1.3, M_PI / 4}), 0);
}

TEST(OverlapTest, CircleAgainstBoxFaceCornerAndInside) {
  EXPECT_NEAR(Penetration(Circle(0.5), {1.4, 0, 0}, Box(2, 2), {0, 0, 0}), 0.1, 1e-12);
  // Near a corner the closest point is the corner, not the face's line.
  const double d = std::hypot(0.3, 0.3);
  EXPECT_NEAR(Penetration(Circle(0.5), {1.3, 1.3, 0}, Box(2, 2), {0, 0, 0}), 0.5 - d, 1e-12);
  EXPECT_NEAR(Penetration(Box(2, 2), {0, 0, 0}, Circle(0.1), {0, 0.8, 0}), 0.3, 1e-12);
  EXPECT_NEAR(Penetration(Circle(1), {0, 0, 0}, Circle(1), {2, 0, 0}), 0, 1e-15);
}

TEST(OverlapTest, PolygonUsesItsBodyFrame) {
  Shape tri;
  tri.kind = ShapeKind::kPolygon;
  tri.vertices = {{0, 0}, {1, 0}, {0, 1}};
  // At (5, 5) the triangle's hypotenuse is x + y = 11; a circle beyond it.
  EXPECT_LT(Penetration(tri, {5, 5, 0}, Circle(0.1), {5.6, 5.6, 0}), 0);
  EXPECT_GT(Penetration(tri, {5, 5, 0}, Circle(0.1), {5.3, 5.3, 0}), 0);
  // Turned half a turn it points the other way.
  EXPECT_LT(Penetration(tri, {5, 5, M_PI}, Circle(0.1), {5.3, 5.3, 0}), 0);
}

TEST(OverlapTest, MeanDistanceOfFootprints) {
  // Unit square about its centre: (sqrt(2) + asinh(1)) / 6 = 0.38260.
  EXPECT_NEAR(MeanDistanceFrom(Box(1, 1), {0, 0}), (std::sqrt(2.0) + std::asinh(1.0)) / 6, 1e-12);
  EXPECT_NEAR(MeanDistanceFrom(Circle(0.3), {0, 0}), 0.2, 1e-12);
  // About a corner of the unit square: (sqrt(2) + asinh(1)) / 3.
  EXPECT_NEAR(MeanDistanceFrom(Box(1, 1), {0.5, 0.5}), (std::sqrt(2.0) + std::asinh(1.0)) / 3, 1e-12);
}

TEST(OverlapTest, InsetOutlineMovesEveryEdgeInward) {
  const std::vector<Vec2> v = InsetOutline(Box(1, 0.5), 0.01, 0.005);
  ASSERT_EQ(v.size(), 4u);
  EXPECT_NEAR(v[0].x, -0.49, 1e-12);
  EXPECT_NEAR(v[0].y, -0.24, 1e-12);
  EXPECT_NEAR(v[2].x, 0.49, 1e-12);
  EXPECT_TRUE(InsetOutline(Box(0.02, 1), 0.01, 0.005).empty());
}

WorldDef Valid() {
  WorldDef def;
  RobotTypeDef t;
  t.name = "pusher";
  def.robot_types["pusher"] = t;
  RobotDef r;
  r.id = "r1";
  r.type = "pusher";
  r.pose = {2, 2, 0};
  def.robots.push_back(r);
  ObjectDef o;
  o.id = "crate";
  o.shape = Box(1, 1);
  o.pose = {5, 5, 0};
  def.objects.push_back(o);
  ObstacleDef ob;
  ob.id = "rock";
  ob.shape = Circle(0.3);
  ob.pose = {8, 8, 0};
  def.obstacles.push_back(ob);
  return def;
}

// The first issue, or an empty one.
DefIssue First(const WorldDef& def) {
  const auto issues = ValidateWorldDef(def);
  return issues.empty() ? DefIssue{} : issues[0];
}

TEST(ValidateTest, AValidWorldHasNoIssues) { EXPECT_TRUE(ValidateWorldDef(Valid()).empty()); }

TEST(ValidateTest, NonFiniteAndNonPositiveNumbers) {
  WorldDef def = Valid();
  def.robot_types["pusher"].mass = NAN;
  EXPECT_EQ(First(def).path, "robot_types.pusher.body.mass");
  EXPECT_EQ(First(def).expected, "a finite number");
  def = Valid();
  def.robot_types["pusher"].wheel_base = 0;
  EXPECT_EQ(First(def).path, "robot_types.pusher.body.wheel_base");
  def = Valid();
  def.robot_types["pusher"].max_wheel_speed = -1;
  EXPECT_EQ(First(def).path, "robot_types.pusher.body.max_wheel_speed");
  def = Valid();
  def.robot_types["pusher"].max_force = INFINITY;
  EXPECT_EQ(First(def).path, "robot_types.pusher.body.max_force");
  def = Valid();
  def.robot_types["pusher"].ground_friction = -0.1;
  EXPECT_EQ(First(def).path, "robot_types.pusher.body.friction");
  def = Valid();
  def.objects[0].mass = 0;
  EXPECT_EQ(First(def).path, "objects[0].mass");
  EXPECT_EQ(First(def).got, "the number 0");
  def = Valid();
  def.objects[0].shape.half_extents.y = -1;
  EXPECT_EQ(First(def).path, "objects[0].size");
  def = Valid();
  def.obstacles[0].shape.radius = NAN;
  EXPECT_EQ(First(def).path, "obstacles[0].radius");
  def = Valid();
  def.robots[0].pose.theta = INFINITY;
  EXPECT_EQ(First(def).path, "robots[0].pose");
}

TEST(ValidateTest, PhysicsAndArena) {
  WorldDef def = Valid();
  def.physics.time_step = 0.1;
  EXPECT_TRUE(ValidateWorldDef(def).empty());
  def.physics.time_step = 0.1000001;
  EXPECT_EQ(First(def).path, "physics.time_step");
  def.physics.time_step = 0;
  EXPECT_EQ(First(def).path, "physics.time_step");
  def = Valid();
  def.physics.velocity_iterations = 0;
  EXPECT_EQ(First(def).path, "physics.velocity_iterations");
  def = Valid();
  def.arena.height = 0;
  EXPECT_EQ(First(def).path, "arena.height");
}

TEST(ValidateTest, UnknownTypeAndDuplicateIds) {
  WorldDef def = Valid();
  def.robots[0].type = "flyer";
  EXPECT_EQ(First(def).path, "robots[0].type");
  EXPECT_EQ(First(def).got, "\"flyer\"");
  def = Valid();
  def.robots.push_back(def.robots[0]);
  def.robots[1].pose = {4, 2, 0};
  EXPECT_EQ(First(def).path, "robots[1].id");
  def = Valid();
  def.objects[0].id = "rock";
  EXPECT_EQ(First(def).path, "objects[0].id");
  EXPECT_EQ(First(def).got, "\"rock\", already obstacles[0].id");
}

TEST(ValidateTest, StartOverlapsWithTouchingAllowed) {
  WorldDef def = Valid();
  // Robot (0.45 long) nose to the crate's west face at x = 4.5: touching.
  def.robots[0].pose = {4.5 - 0.225, 5, 0};
  EXPECT_TRUE(ValidateWorldDef(def).empty());
  def.robots[0].pose.x += 1e-6;
  EXPECT_EQ(First(def).path, "robots[0].pose");
  EXPECT_EQ(First(def).expected, "a start pose clear of object crate");

  def = Valid();
  def.robots[0].pose = {8, 8 - 0.3 - 0.19 + 0.01, 0};  // 1 cm into the rock
  EXPECT_EQ(First(def).expected, "a start pose clear of obstacle rock");

  def = Valid();
  def.robots.push_back(def.robots[0]);
  def.robots[1].id = "r2";
  def.robots[1].pose = {2, 2.38, 0};  // side by side, touching
  EXPECT_TRUE(ValidateWorldDef(def).empty());
  def.robots[1].pose = {2, 2.37, 0};
  EXPECT_EQ(First(def).path, "robots[1].pose");
  EXPECT_EQ(First(def).expected, "a start pose clear of robot r1");

  def = Valid();
  def.robots[0].pose = {0.19, 5, M_PI / 2};  // turned: its 0.38 width spans x
  EXPECT_TRUE(ValidateWorldDef(def).empty());
  def.robots[0].pose.x = 0.18;
  EXPECT_EQ(First(def).expected, "a start pose clear of the arena walls");
  def.arena.walls = false;  // no walls: only the pose must be inside
  EXPECT_TRUE(ValidateWorldDef(def).empty());
  def.robots[0].pose.x = -0.01;
  EXPECT_EQ(First(def).path, "robots[0].pose");
}

TEST(ValidateTest, ObjectsAgainstObstaclesWallsAndEachOther) {
  WorldDef def = Valid();
  def.objects[0].pose = {8, 7.2, 0};  // crate top face at 7.7, rock bottom at 7.7: touching
  EXPECT_TRUE(ValidateWorldDef(def).empty());
  def.objects[0].pose.y = 7.3;
  EXPECT_EQ(First(def).expected, "a start pose clear of obstacle rock");
  def = Valid();
  def.objects[0].pose = {9.6, 5, 0};
  EXPECT_EQ(First(def).expected, "a start pose clear of the arena walls");
  def = Valid();
  def.objects.push_back(def.objects[0]);
  def.objects[1].id = "crate2";
  def.objects[1].pose = {5.5, 5.5, 0.3};
  EXPECT_EQ(First(def).path, "objects[1].pose");
}

// The pairwise reference the grid-bucketed checks must reproduce: for each
// body in order, the first earlier (or static) body it overlaps, in the
// order obstacles, objects, robots, and only bodies not themselves rejected.
std::vector<std::string> PairwiseOverlaps(const WorldDef& def) {
  std::vector<std::string> out;
  auto first_hit = [&](const Shape& s, const Pose2& p, auto&& bodies) {
    for (const auto& [id, shape, pose] : bodies) {
      if (Penetration(s, p, shape, pose) > 1e-9) return id;
    }
    return std::string();
  };
  using Body = std::tuple<std::string, Shape, Pose2>;
  std::vector<Body> statics, objects, robots;
  for (const ObstacleDef& o : def.obstacles) statics.emplace_back(o.id, o.shape, o.pose);
  for (const ObjectDef& o : def.objects) {
    std::string hit = first_hit(o.shape, o.pose, statics);
    if (hit.empty()) hit = first_hit(o.shape, o.pose, objects);
    if (hit.empty()) objects.emplace_back(o.id, o.shape, o.pose);
    out.push_back(o.id + ":" + hit);
  }
  for (const RobotDef& r : def.robots) {
    const Shape& s = def.robot_types.at(r.type).shape;
    std::string hit = first_hit(s, r.pose, statics);
    if (hit.empty()) hit = first_hit(s, r.pose, objects);
    if (hit.empty()) hit = first_hit(s, r.pose, robots);
    if (hit.empty()) robots.emplace_back(r.id, s, r.pose);
    out.push_back(r.id + ":" + hit);
  }
  return out;
}

TEST(ValidateTest, CrowdedWorldReportsTheSameOverlapsAsEveryPair) {
  // 600 robots, 150 objects and 40 obstacles (some 12 m long, more than the
  // overlap grid's cells per body) dropped at random in 20 x 20 m: many
  // overlap, several bodies at once, so the first one named must be the
  // lowest index, as a loop over every pair names it.
  WorldDef def = Valid();
  def.arena.width = def.arena.height = 20;
  def.arena.walls = false;
  def.robots.clear();
  def.objects.clear();
  def.obstacles.clear();
  std::uint64_t state = 12345;
  auto uniform = [&](double lo, double hi) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return lo + (hi - lo) * static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  for (int i = 0; i < 40; ++i) {
    ObstacleDef o;
    o.id = "ob" + std::to_string(i);
    o.shape = i % 8 == 0 ? Box(12, 0.2) : Circle(uniform(0.1, 0.6));
    o.pose = {uniform(1, 19), uniform(1, 19), uniform(-3, 3)};
    def.obstacles.push_back(o);
  }
  for (int i = 0; i < 150; ++i) {
    ObjectDef o;
    o.id = "obj" + std::to_string(i);
    o.shape = i % 2 ? Box(uniform(0.1, 1.5), uniform(0.1, 0.5)) : Circle(uniform(0.05, 0.3));
    o.pose = {uniform(0.5, 19.5), uniform(0.5, 19.5), uniform(-3, 3)};
    def.objects.push_back(o);
  }
  for (int i = 0; i < 600; ++i) {
    RobotDef r;
    r.id = "r" + std::to_string(i);
    r.type = "pusher";
    r.pose = {uniform(0.3, 19.7), uniform(0.3, 19.7), uniform(-3, 3)};
    def.robots.push_back(r);
  }
  std::vector<std::string> got;
  std::map<std::string, std::string> issue_of;  // "objects[i].pose" -> the body named
  for (const DefIssue& issue : ValidateWorldDef(def)) {
    const std::string prefix = "a start pose clear of ";
    ASSERT_EQ(issue.expected.rfind(prefix, 0), 0u) << issue.path << ": " << issue.expected;
    const std::string what = issue.expected.substr(prefix.size());
    issue_of[issue.path] = what.substr(what.find(' ') + 1);
  }
  for (size_t i = 0; i < def.objects.size(); ++i) {
    const auto it = issue_of.find("objects[" + std::to_string(i) + "].pose");
    got.push_back(def.objects[i].id + ":" + (it == issue_of.end() ? "" : it->second));
  }
  for (size_t i = 0; i < def.robots.size(); ++i) {
    const auto it = issue_of.find("robots[" + std::to_string(i) + "].pose");
    got.push_back(def.robots[i].id + ":" + (it == issue_of.end() ? "" : it->second));
  }
  const std::vector<std::string> want = PairwiseOverlaps(def);
  EXPECT_EQ(got, want);
  int overlapping = 0;
  for (const std::string& w : want) overlapping += w.back() != ':';
  EXPECT_GT(overlapping, 200);  // the scene does exercise the checks
}

TEST(ValidateTest, PolygonsMustBeConvexCounterClockwiseAndSimple) {
  WorldDef def = Valid();
  def.obstacles[0].shape.kind = ShapeKind::kPolygon;
  def.obstacles[0].shape.vertices = {{0, 0}, {1, 0}, {0, 1}};
  EXPECT_TRUE(ValidateWorldDef(def).empty());
  def.obstacles[0].shape.vertices = {{0, 0}, {0, 1}, {1, 0}};  // clockwise
  EXPECT_EQ(First(def).path, "obstacles[0].vertices");
  // A pentagram turns left at every corner but winds twice.
  std::vector<Vec2> star;
  for (int i = 0; i < 5; ++i) star.push_back({std::cos(4 * M_PI * i / 5), std::sin(4 * M_PI * i / 5)});
  def.obstacles[0].shape.vertices = star;
  EXPECT_EQ(First(def).got, "a self-intersecting outline");
  def.obstacles[0].shape.vertices = {{0, 0}, {1, 0}};
  EXPECT_EQ(First(def).got, "2 vertices");
}

TEST(ValidateTest, DeviceAttributesMustBeFinite) {
  WorldDef def = Valid();
  DeviceDef cam;
  cam.kind = "camera";
  cam.name = "camera";
  cam.attributes["fov"] = NAN;
  def.robot_types["pusher"].devices.push_back(cam);
  EXPECT_EQ(First(def).path, "robot_types.pusher.devices[0].fov");
}

}  // namespace
}  // namespace coalesce::sim
