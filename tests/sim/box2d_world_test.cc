// Physics of the Box2D backend measured against the model it claims:
// differential drive kinematics, the no-slip constraint, Coulomb ground
// friction of objects (one default robot cannot move the heavy crate, two
// can), contacts, walls and faults.
#include "sim/box2d_world.h"

#include <box2d/box2d.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "sim/world.h"

namespace coalesce::sim {
namespace {

// Box2D's own timers are the library's (symbol interposition): silent while
// profiling is off, measuring as stock Box2D does while it is on. Were the
// interposition lost, the first expectation would fail.
TEST(Box2dProfiling, Box2dTimersReadTheClockOnlyWhileProfiling) {
  ASSERT_FALSE(Box2dProfiling());
  const b2Timer off;
  std::this_thread::sleep_for(std::chrono::milliseconds(3));
  EXPECT_EQ(off.GetMilliseconds(), 0.0f);
  SetBox2dProfiling(true);
  const b2Timer on;
  std::this_thread::sleep_for(std::chrono::milliseconds(3));
  EXPECT_GE(on.GetMilliseconds(), 2.5f);
  // Reset while profiling was off: no duration from the epoch.
  EXPECT_EQ(off.GetMilliseconds(), 0.0f);
  SetBox2dProfiling(false);
  EXPECT_EQ(on.GetMilliseconds(), 0.0f);
}

// Heavy crate: 1 m x 1 m, 15 kg, mu 0.25: ground friction 0.25 * 15 * 9.81 =
// 36.8 N, above one default robot's 25 N traction and below two robots' 50 N.
constexpr double kHeavyMass = 15, kHeavyFriction = 0.25;
// Light box: 0.4 m x 0.4 m, 3 kg, mu 0.5: 14.7 N, below one robot's 25 N.
constexpr double kLightMass = 3, kLightFriction = 0.5;

WorldDef Arena(double width = 20, double height = 10) {
  WorldDef def;
  def.name = "test";
  def.arena.width = width;
  def.arena.height = height;
  RobotTypeDef pusher;  // the defaults: 9 kg, 0.45 x 0.38, b 0.33, 0.7 m/s, 25 N
  pusher.name = "pusher";
  def.robot_types["pusher"] = pusher;
  return def;
}

void AddRobot(WorldDef& def, const std::string& id, Pose2 pose) {
  RobotDef r;
  r.id = id;
  r.type = "pusher";
  r.pose = pose;
  def.robots.push_back(r);
}

void AddBox(WorldDef& def, const std::string& id, double size, Pose2 pose, double mass, double mu) {
  ObjectDef o;
  o.id = id;
  o.shape.kind = ShapeKind::kBox;
  o.shape.half_extents = {size / 2, size / 2};
  o.pose = pose;
  o.mass = mass;
  o.ground_friction = mu;
  def.objects.push_back(o);
}

void RunFor(World& w, double seconds) {
  const int n = static_cast<int>(std::lround(seconds / w.Def().physics.time_step));
  for (int i = 0; i < n; ++i) w.Step();
}

const BodyState& Robot(const World& w, int i) { return w.Bodies()[static_cast<size_t>(w.RobotBody(i))]; }
const BodyState& Object(const World& w, int i) { return w.Bodies()[static_cast<size_t>(w.ObjectBody(i))]; }

double ForwardSpeed(const BodyState& s) {
  return std::cos(s.pose.theta) * s.velocity.x + std::sin(s.pose.theta) * s.velocity.y;
}

TEST(Box2dWorldTest, BodiesAreListedWallsObstaclesObjectsRobots) {
  WorldDef def = Arena();
  ObstacleDef ob;
  ob.id = "rock";
  ob.shape.kind = ShapeKind::kCircle;
  ob.shape.radius = 0.3;
  ob.pose = {10, 8, 0};
  def.obstacles.push_back(ob);
  AddBox(def, "crate", 1, {6, 5, 0}, kHeavyMass, kHeavyFriction);
  AddRobot(def, "r1", {2, 2, 0});
  auto w = MakeBox2dWorld(def);
  const auto& b = w->Bodies();
  ASSERT_EQ(b.size(), 4u + 1 + 1 + 1);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(b[static_cast<size_t>(i)].kind, BodyKind::kWall);
  EXPECT_EQ(b[4].kind, BodyKind::kObstacle);
  EXPECT_EQ(b[4].id, "rock");
  EXPECT_EQ(w->ObjectBody(0), 5);
  EXPECT_EQ(b[5].id, "crate");
  EXPECT_EQ(w->RobotBody(0), 6);
  EXPECT_EQ(b[6].id, "r1");
  EXPECT_EQ(b[6].fiducial_id, 1);  // default: index + 1
  EXPECT_EQ(w->EngineName(), "box2d");
}

TEST(Box2dWorldTest, InvalidDefinitionThrows) {
  WorldDef def = Arena();
  AddRobot(def, "r1", {2, 2, 0});
  AddRobot(def, "r2", {2.1, 2, 0});
  EXPECT_THROW(MakeBox2dWorld(def), std::invalid_argument);
}

TEST(Box2dWorldTest, StraightLineReachesCommandedSpeed) {
  WorldDef def = Arena();
  AddRobot(def, "r1", {2, 5, 0.3});
  auto w = MakeBox2dWorld(def);
  w->SetWheelSpeeds(0, 0.5, 0.5);
  RunFor(*w, 2.0);
  const BodyState& s = Robot(*w, 0);
  EXPECT_NEAR(ForwardSpeed(s), 0.5, 0.01);
  EXPECT_NEAR(s.pose.theta, 0.3, 1e-4);
  // From rest at a <= 25 N / 9 kg, the ramp costs at most 0.5^2 / (2 a) m.
  const double travelled = std::hypot(s.pose.x - 2, s.pose.y - 5);
  EXPECT_GT(travelled, 1.0 - 0.05);
  EXPECT_LT(travelled, 1.0);
  // Commands are clamped to max_wheel_speed (0.7 m/s).
  w->SetWheelSpeeds(0, 3, 3);
  RunFor(*w, 2.0);
  EXPECT_NEAR(ForwardSpeed(Robot(*w, 0)), 0.7, 0.014);
}

TEST(Box2dWorldTest, SpinInPlaceTurnsAtWheelSpeedDifferenceOverWheelBase) {
  WorldDef def = Arena();
  AddRobot(def, "r1", {5, 5, 0});
  auto w = MakeBox2dWorld(def);
  w->SetWheelSpeeds(0, -0.4, 0.4);
  RunFor(*w, 2.0);
  const BodyState& s = Robot(*w, 0);
  const double expected = 0.8 / 0.33;
  EXPECT_NEAR(s.angular_velocity, expected, 0.02 * expected);
  EXPECT_LT(std::hypot(s.pose.x - 5, s.pose.y - 5), 1e-3);
}

TEST(Box2dWorldTest, TractionIsLimitedToHalfTheMaximumForcePerWheel) {
  WorldDef def = Arena();
  AddRobot(def, "r1", {2, 5, 0});
  AddRobot(def, "r2", {6, 5, 0});
  auto w = MakeBox2dWorld(def);
  w->SetWheelSpeeds(0, 0.7, 0.7);
  w->SetWheelSpeeds(1, -0.7, 0.7);
  RunFor(*w, 0.1);  // 6 steps, every one saturated
  // Straight: both wheels at 12.5 N, a = 25 N / 9 kg.
  EXPECT_NEAR(ForwardSpeed(Robot(*w, 0)), 0.1 * 25 / 9, 1e-4);
  // Spin: torque 2 * 12.5 N * b / 2 against I = m (0.45^2 + 0.38^2) / 12.
  const double inertia = 9 * (0.45 * 0.45 + 0.38 * 0.38) / 12;
  EXPECT_NEAR(Robot(*w, 1).angular_velocity, 0.1 * 25 * 0.33 / 2 / inertia, 1e-3);
}

// Sum of the sideways steps of a robot: each step's displacement projected on
// the left normal of the heading at the start of that step.
double LateralDrift(World& w, int robot, double seconds) {
  const int n = static_cast<int>(std::lround(seconds / w.Def().physics.time_step));
  double drift = 0;
  for (int i = 0; i < n; ++i) {
    const Pose2 before = Robot(w, robot).pose;
    w.Step();
    const Pose2 after = Robot(w, robot).pose;
    drift += std::fabs(-std::sin(before.theta) * (after.x - before.x) +
                       std::cos(before.theta) * (after.y - before.y));
  }
  return drift;
}

TEST(Box2dWorldTest, NoSlipWhileTurningAtFullSpeed) {
  WorldDef def = Arena();
  AddRobot(def, "r1", {10, 5, 0});
  auto w = MakeBox2dWorld(def);
  w->SetWheelSpeeds(0, 0.7, 0.35);
  EXPECT_LT(LateralDrift(*w, 0, 5.0), 1e-3);
  // The arc has the radius of the kinematics: b/2 (r + l)/(r - l), turning right.
  const BodyState& s = Robot(*w, 0);
  const double yaw_rate = (0.35 - 0.7) / 0.33;
  EXPECT_NEAR(s.angular_velocity, yaw_rate, 0.02 * std::fabs(yaw_rate));
  EXPECT_NEAR(ForwardSpeed(s), 0.525, 0.0105);
}

// r1 (robot 0) at (5, r1_y) facing north; a light box at (4.3, 5) and, west
// of it, r2 (robot 1) facing east, which drives the box into r1's flank.
WorldDef SideShoveScene(double r1_y) {
  WorldDef def = Arena();
  AddRobot(def, "r1", {5, r1_y, M_PI / 2});
  AddBox(def, "box", 0.4, {4.3, 5, 0}, kLightMass, kLightFriction);
  AddRobot(def, "r2", {3.6, 5, 0});
  return def;
}

TEST(Box2dWorldTest, NoSlipWhenAMovingBoxHitsTheSide) {
  // r2 pushes a light box east into the flank of r1, which faces north.
  const WorldDef def = SideShoveScene(5);
  auto w = MakeBox2dWorld(def);
  w->SetWheelSpeeds(1, 0.7, 0.7);
  const double drift = LateralDrift(*w, 0, 5.0);
  EXPECT_LT(drift, 1e-3);
  EXPECT_LT(std::fabs(Robot(*w, 0).pose.x - 5), 1e-3);
  // The box did reach r1 and press on it.
  EXPECT_GT(Object(*w, 0).pose.x, 4.5);

  // Disabled, r1 is a passive body and the same push slides it (mu 0.6, 53 N
  // of friction against 25 N: it must at least be shoved on impact).
  auto w2 = MakeBox2dWorld(def);
  w2->SetRobotEnabled(0, false);
  w2->SetWheelSpeeds(1, 0.7, 0.7);
  RunFor(*w2, 5.0);
  EXPECT_GT(std::fabs(Robot(*w2, 0).pose.x - 5), std::fabs(Robot(*w, 0).pose.x - 5));
}

TEST(Box2dWorldTest, NoSlipWhileDrivingAndPushedFromTheSideAfterAFault) {
  // r1 drives north at 0.3 m/s while r2 shoves a light box into its flank;
  // r1 first goes through a fault and back, so the no-slip joint it drives
  // with is the one re-attached on SetRobotEnabled(true).
  const WorldDef def = SideShoveScene(4);
  auto w = MakeBox2dWorld(def);
  w->SetRobotEnabled(0, false);
  RunFor(*w, 0.5);
  w->SetRobotEnabled(0, true);
  w->SetWheelSpeeds(0, 0.3, 0.3);
  w->SetWheelSpeeds(1, 0.7, 0.7);
  // The shove may turn r1 a little (the wheels allow yaw) and the box's
  // friction on its flank slows it (4.65 m measured against 4.9 m free), but
  // it never slides sideways.
  EXPECT_LT(LateralDrift(*w, 0, 3.0), 1e-3);
  EXPECT_GT(Robot(*w, 0).pose.y, 4.5);
  // The box did catch up with r1 while it passed.
  EXPECT_GT(Object(*w, 0).pose.x, 4.5);
}

TEST(Box2dWorldTest, OneRobotCannotMoveTheHeavyCrate) {
  WorldDef def = Arena();
  AddBox(def, "crate", 1, {4, 5, 0}, kHeavyMass, kHeavyFriction);
  AddRobot(def, "r1", {3.27, 5, 0});  // front face 5 mm from the crate
  auto w = MakeBox2dWorld(def);
  w->SetWheelSpeeds(0, 0.7, 0.7);
  RunFor(*w, 5.0);
  const double x_at_5s = Object(*w, 0).pose.x;
  RunFor(*w, 5.0);
  const BodyState& c = Object(*w, 0);
  // The impact may shove it by millimetres (4.3 mm measured); then it holds.
  EXPECT_LT(std::hypot(c.pose.x - 4, c.pose.y - 5), 0.02);
  EXPECT_EQ(c.pose.x, x_at_5s);
  // The robot is pressed against the crate, not driving.
  EXPECT_GT(Robot(*w, 0).pose.x, 3.27);
  EXPECT_LT(std::fabs(ForwardSpeed(Robot(*w, 0))), 0.01);
}

TEST(Box2dWorldTest, TwoRobotsSideBySideMoveTheHeavyCrate) {
  WorldDef def = Arena();
  AddBox(def, "crate", 1, {4, 5, 0}, kHeavyMass, kHeavyFriction);
  AddRobot(def, "r1", {3.27, 4.75, 0});
  AddRobot(def, "r2", {3.27, 5.25, 0});
  auto w = MakeBox2dWorld(def);
  w->SetWheelSpeeds(0, 0.5, 0.5);
  w->SetWheelSpeeds(1, 0.5, 0.5);
  RunFor(*w, 10.0);
  const BodyState& c = Object(*w, 0);
  EXPECT_GT(c.pose.x - 4, 0.5);
  EXPECT_LT(std::fabs(c.pose.y - 5), 0.1);
}

TEST(Box2dWorldTest, OneRobotMovesTheLightBox) {
  WorldDef def = Arena();
  AddBox(def, "box", 0.4, {3.7, 5, 0}, kLightMass, kLightFriction);
  AddRobot(def, "r1", {3.27, 5, 0});
  auto w = MakeBox2dWorld(def);
  w->SetWheelSpeeds(0, 0.5, 0.5);
  RunFor(*w, 10.0);
  EXPECT_GT(Object(*w, 0).pose.x - 3.7, 0.5);
}

TEST(Box2dWorldTest, ABoxStopsWhenNobodyPushes) {
  WorldDef def = Arena();
  AddBox(def, "box", 0.4, {3.7, 5, 0}, kLightMass, kLightFriction);
  AddRobot(def, "r1", {3.27, 5, 0});
  auto w = MakeBox2dWorld(def);
  w->SetWheelSpeeds(0, 0.6, 0.6);
  RunFor(*w, 3.0);
  w->SetWheelSpeeds(0, -0.3, -0.3);  // back off
  RunFor(*w, 1.0);
  const double x = Object(*w, 0).pose.x;
  RunFor(*w, 1.0);
  EXPECT_EQ(Object(*w, 0).velocity.x, 0.0);
  EXPECT_NEAR(Object(*w, 0).pose.x, x, 1e-6);
}

TEST(Box2dWorldTest, ContactsReportedWhenARobotTouchesABox) {
  WorldDef def = Arena();
  AddBox(def, "box", 1, {4, 5, 0}, kHeavyMass, kHeavyFriction);
  AddRobot(def, "r1", {3.0, 5, 0});
  auto w = MakeBox2dWorld(def);
  EXPECT_TRUE(w->Contacts().empty());
  w->SetWheelSpeeds(0, 0.3, 0.3);
  RunFor(*w, 2.0);
  const auto contacts = w->Contacts();
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(contacts[0].body_a, w->ObjectBody(0));
  EXPECT_EQ(contacts[0].body_b, w->RobotBody(0));
  // From the box (a) towards the robot (b): west. On the box's west face.
  EXPECT_NEAR(contacts[0].normal.x, -1, 1e-3);
  EXPECT_NEAR(contacts[0].normal.y, 0, 1e-3);
  EXPECT_NEAR(contacts[0].point.x, 3.5, 0.02);
  EXPECT_NEAR(contacts[0].point.y, 5, 0.05);
}

TEST(Box2dWorldTest, WallsStopARobot) {
  WorldDef def = Arena(10, 10);
  AddRobot(def, "r1", {8, 5, 0});
  auto w = MakeBox2dWorld(def);
  w->SetWheelSpeeds(0, 0.7, 0.7);
  RunFor(*w, 10.0);
  const BodyState& s = Robot(*w, 0);
  EXPECT_LT(s.pose.x + 0.225, 10 + 0.01);   // Box2D's skin and slop are under 1 cm
  EXPECT_GT(s.pose.x + 0.225, 10 - 0.015);
  EXPECT_LT(std::fabs(s.velocity.x), 0.01);
  bool touches_wall = false;
  for (const Contact& c : w->Contacts()) {
    touches_wall |= c.body_b == w->RobotBody(0) && w->Bodies()[static_cast<size_t>(c.body_a)].kind == BodyKind::kWall;
  }
  EXPECT_TRUE(touches_wall);
}

TEST(Box2dWorldTest, ARobotWithoutCommandStops) {
  WorldDef def = Arena();
  AddRobot(def, "r1", {2, 5, 0});
  auto w = MakeBox2dWorld(def);
  w->SetWheelSpeeds(0, 0.7, 0.7);
  RunFor(*w, 1.0);
  w->SetWheelSpeeds(0, 0, 0);
  RunFor(*w, 1.0);  // 25 N brakes 9 kg from 0.7 m/s in 0.25 s
  EXPECT_LT(std::hypot(Robot(*w, 0).velocity.x, Robot(*w, 0).velocity.y), 1e-4);
}

TEST(Box2dWorldTest, DisabledRobotStopsAndIgnoresCommands) {
  WorldDef def = Arena();
  AddRobot(def, "r1", {2, 5, 0});
  auto w = MakeBox2dWorld(def);
  auto* box2d = dynamic_cast<Box2dWorld*>(w.get());
  ASSERT_NE(box2d, nullptr);
  w->SetWheelSpeeds(0, 0.7, 0.7);
  RunFor(*w, 1.0);
  ASSERT_NEAR(ForwardSpeed(Robot(*w, 0)), 0.7, 0.014);
  w->SetRobotEnabled(0, false);
  EXPECT_FALSE(box2d->RobotEnabled(0));
  w->SetWheelSpeeds(0, 0.7, 0.7);  // ignored
  // Friction 0.6 g = 5.9 m/s^2 stops it within 0.12 s; it coasts 0.7^2 / (2 * 5.9) = 4 cm.
  const double x = Robot(*w, 0).pose.x;
  RunFor(*w, 1.0);
  EXPECT_LT(std::hypot(Robot(*w, 0).velocity.x, Robot(*w, 0).velocity.y), 1e-4);
  EXPECT_NEAR(Robot(*w, 0).pose.x - x, 0.7 * 0.7 / (2 * 0.6 * 9.81), 0.01);
  // Enabled again, it drives.
  w->SetRobotEnabled(0, true);
  w->SetWheelSpeeds(0, 0.5, 0.5);
  RunFor(*w, 1.0);
  EXPECT_NEAR(ForwardSpeed(Robot(*w, 0)), 0.5, 0.01);
}

TEST(Box2dWorldTest, ResetRestoresTheStart) {
  WorldDef def = Arena();
  AddBox(def, "box", 0.4, {3.7, 5, 0}, kLightMass, kLightFriction);
  AddRobot(def, "r1", {3.27, 5, 0});
  auto w = MakeBox2dWorld(def);
  const std::uint64_t start = w->StateHash();
  w->SetWheelSpeeds(0, 0.5, 0.5);
  w->SetRobotEnabled(0, false);
  RunFor(*w, 1.0);
  EXPECT_DOUBLE_EQ(w->Time(), 1.0);
  w->Reset();
  EXPECT_EQ(w->StepCount(), 0);
  EXPECT_EQ(w->Time(), 0.0);
  EXPECT_EQ(w->StateHash(), start);
  EXPECT_TRUE(dynamic_cast<Box2dWorld&>(*w).RobotEnabled(0));
  EXPECT_DOUBLE_EQ(Robot(*w, 0).pose.x, 3.27f);
}

}  // namespace
}  // namespace coalesce::sim
