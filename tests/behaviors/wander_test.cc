// The wander controller in a real world with real sensors: it keeps a robot
// moving, off the walls, and reproducible; the script controller replays.
#include "behaviors/wander.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "sim/sensors.h"
#include "sim/world.h"

namespace coalesce::behaviors {
namespace {

sim::WorldDef SmallArena() {
  sim::WorldDef def;
  def.arena.width = 4;
  def.arena.height = 4;
  sim::RobotTypeDef t;
  t.name = "bot";
  t.shape.kind = sim::ShapeKind::kCircle;
  t.shape.radius = 0.2;
  t.mass = 6;
  t.wheel_base = 0.3;
  t.max_wheel_speed = 0.7;
  t.max_force = 20;
  sim::DeviceDef laser;
  laser.kind = "laser";
  laser.name = "laser";
  laser.attributes = {{"fov", 180}, {"range", 3}, {"beams", 16}, {"rate", 10}};
  sim::DeviceDef bumper;
  bumper.kind = "bumper";
  bumper.name = "bumper";
  t.devices = {laser, bumper};
  def.robot_types["bot"] = t;
  sim::RobotDef r;
  r.id = "w";
  r.type = "bot";
  r.pose = {1.0, 2.0, 0.0};  // facing the east wall, 3 m away
  def.robots.push_back(r);
  return def;
}

struct Trace {
  double min_wall_clearance = 1e9;
  double distance = 0;
  sim::Pose2 last;
};

Trace Drive(const sim::WorldDef& def, Controller& controller, double seconds) {
  std::unique_ptr<sim::World> world = sim::MakeBox2dWorld(def);
  sim::SensorSystem sensors(def, 3);
  Trace trace;
  sim::Pose2 prev = def.robots[0].pose;
  sensors.Update(0, world->Bodies(), world->Contacts());
  const int steps = static_cast<int>(seconds / def.physics.time_step);
  for (int i = 0; i < steps; ++i) {
    const WheelCommand c = controller.Update(world->Time(), sensors.Readings(0));
    world->SetWheelSpeeds(0, c.left, c.right);
    world->Step();
    sensors.Update(world->Time(), world->Bodies(), world->Contacts());
    const sim::Pose2 p = world->Bodies()[world->RobotBody(0)].pose;
    trace.distance += std::hypot(p.x - prev.x, p.y - prev.y);
    const double clearance =
        std::min({p.x, p.y, def.arena.width - p.x, def.arena.height - p.y}) - 0.2;
    trace.min_wall_clearance = std::min(trace.min_wall_clearance, clearance);
    prev = p;
  }
  trace.last = prev;
  return trace;
}

TEST(WanderTest, KeepsMovingAndTurnsAwayFromWallsItSees) {
  const sim::WorldDef def = SmallArena();
  WanderController wander(WanderParams{}, sim::DeriveStream(1, "w/wander"));
  const Trace t = Drive(def, wander, 30);
  // 30 s at 0.4 m/s cruise: it spends most of the time moving.
  EXPECT_GT(t.distance, 5.0);
  // It turns away before touching: the laser sees walls 0.7 m ahead.
  EXPECT_GT(t.min_wall_clearance, 0.02);
}

TEST(WanderTest, SameStreamSameWalkAndResetReplays) {
  const sim::WorldDef def = SmallArena();
  WanderController a(WanderParams{}, sim::DeriveStream(1, "w/wander"));
  WanderController b(WanderParams{}, sim::DeriveStream(1, "w/wander"));
  WanderController c(WanderParams{}, sim::DeriveStream(2, "w/wander"));
  const Trace ta = Drive(def, a, 10), tb = Drive(def, b, 10), tc = Drive(def, c, 10);
  EXPECT_EQ(ta.last.x, tb.last.x);
  EXPECT_EQ(ta.last.y, tb.last.y);
  EXPECT_NE(ta.last.x, tc.last.x);
  a.Reset();
  const Trace again = Drive(def, a, 10);
  EXPECT_EQ(again.last.x, ta.last.x);
}

// The controller remembers its scan of the laser between laser updates
// (it runs every physics step, the laser at 10 Hz): fed the live readings
// it commands exactly what a twin fed a fresh copy of them at every step
// (a new object each time, so nothing remembered is reused) commands.
TEST(WanderTest, RememberedScanChangesNoCommand) {
  const sim::WorldDef def = SmallArena();
  std::unique_ptr<sim::World> world = sim::MakeBox2dWorld(def);
  sim::SensorSystem sensors(def, 3);
  WanderController live(WanderParams{}, sim::DeriveStream(1, "w/wander"));
  WanderController fresh(WanderParams{}, sim::DeriveStream(1, "w/wander"));
  std::vector<std::unique_ptr<sim::RobotReadings>> copies;
  sensors.Update(0, world->Bodies(), world->Contacts());
  int turning = 0;
  for (int i = 0; i < 1200; ++i) {
    copies.push_back(std::make_unique<sim::RobotReadings>(sensors.Readings(0)));
    const WheelCommand a = live.Update(world->Time(), sensors.Readings(0));
    const WheelCommand b = fresh.Update(world->Time(), *copies.back());
    ASSERT_EQ(a.left, b.left) << "step " << i;
    ASSERT_EQ(a.right, b.right) << "step " << i;
    turning += a.left == -a.right && a.left != 0;  // turning in place, away from a wall
    world->SetWheelSpeeds(0, a.left, a.right);
    world->Step();
    sensors.Update(world->Time(), world->Bodies(), world->Contacts());
  }
  // The walk met walls and turned away from them, so the scans mattered.
  EXPECT_GT(turning, 20);
}

TEST(ScriptTest, ReplaysCommandsAtTheirTimes) {
  ScriptController s({{0.0, {0.3, 0.3}}, {2.0, {0.0, 0.0}}, {3.0, {-0.1, 0.1}}});
  sim::RobotReadings none;
  EXPECT_EQ(s.Update(1.0, none).left, 0.3);
  EXPECT_EQ(s.Update(2.0, none).left, 0.0);
  EXPECT_EQ(s.Update(5.0, none).right, 0.1);
  const sim::WorldDef def = SmallArena();
  const Trace t = Drive(def, s, 2.5);
  // 2 s at 0.3 m/s, less the acceleration: about 0.6 m east, no drift north.
  EXPECT_NEAR(t.last.x, 1.6, 0.03);
  EXPECT_NEAR(t.last.y, 2.0, 1e-3);
}

}  // namespace
}  // namespace coalesce::behaviors
