// The MuJoCo backend measured against the model it shares with Box2D
// (worlds/README.md): differential drive kinematics, faults, pushing,
// contacts, determinism, and MuJoCo's error and warning handlers.
#include "sim/mujoco_world.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "sim/world.h"
#include "sim/world_factory.h"

namespace coalesce::sim {
namespace {

// Heavy crate: 1 m x 1 m, 15 kg, mu 0.25: 36.8 N of ground friction, above one
// robot's 25 N and below two robots' 50 N. Light box: 0.4 m, 3 kg, mu 0.5: 14.7 N.
constexpr double kHeavyMass = 15, kHeavyFriction = 0.25;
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

std::unique_ptr<World> Make(const WorldDef& def) { return MakeWorld("mujoco", def); }

void RunFor(World& w, double seconds) {
  const int n = static_cast<int>(std::lround(seconds / w.Def().physics.time_step));
  for (int i = 0; i < n; ++i) w.Step();
}

const BodyState& Robot(const World& w, int i) {
  return w.Bodies()[static_cast<size_t>(w.RobotBody(i))];
}
const BodyState& Object(const World& w, int i) {
  return w.Bodies()[static_cast<size_t>(w.ObjectBody(i))];
}

double ForwardSpeed(const BodyState& s) {
  return std::cos(s.pose.theta) * s.velocity.x + std::sin(s.pose.theta) * s.velocity.y;
}

TEST(MujocoWorldTest, BodiesAreListedWallsObstaclesObjectsRobots) {
  WorldDef def = Arena();
  ObstacleDef rock;
  rock.id = "rock";
  rock.shape.kind = ShapeKind::kPolygon;
  rock.shape.vertices = {{0, 0}, {0.6, 0}, {0.3, 0.5}};
  rock.pose = {10, 8, 0.2};
  def.obstacles.push_back(rock);
  AddBox(def, "crate", 1, {6, 5, 0}, kHeavyMass, kHeavyFriction);
  AddRobot(def, "r1", {2, 2, 0.5});
  auto w = Make(def);
  const auto& b = w->Bodies();
  ASSERT_EQ(b.size(), 7u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(b[static_cast<size_t>(i)].kind, BodyKind::kWall);
  EXPECT_EQ(b[4].id, "rock");
  EXPECT_EQ(w->ObjectBody(0), 5);
  EXPECT_EQ(w->RobotBody(0), 6);
  EXPECT_EQ(b[6].fiducial_id, 1);
  EXPECT_DOUBLE_EQ(b[6].pose.theta, 0.5);
  EXPECT_EQ(w->EngineName(), "mujoco");
}

TEST(MujocoWorldTest, FactoryKnowsBothEnginesAndRejectsOthers) {
  EXPECT_EQ(EngineNames(), (std::vector<std::string>{"box2d", "mujoco"}));
  WorldDef def = Arena();
  AddRobot(def, "r1", {2, 2, 0});
  EXPECT_EQ(MakeWorld("box2d", def)->EngineName(), "box2d");
  EXPECT_EQ(MakeWorld("mujoco", def)->EngineName(), "mujoco");
  EXPECT_THROW(MakeWorld("MuJoCo", def), std::invalid_argument);
  EXPECT_THROW(MakeWorld("", def), std::invalid_argument);
}

TEST(MujocoWorldTest, InvalidDefinitionThrows) {
  WorldDef def = Arena();
  AddRobot(def, "r1", {2, 2, 0});
  AddRobot(def, "r2", {2.1, 2, 0});
  EXPECT_THROW(Make(def), std::invalid_argument);
}

TEST(MujocoWorldTest, DrivenForwardAtHalfAMetreASecondForTwoSecondsMovesAMetre) {
  WorldDef def = Arena();
  AddRobot(def, "r1", {2, 5, 0.3});
  auto w = Make(def);
  w->SetWheelSpeeds(0, 0.5, 0.5);
  RunFor(*w, 2.0);
  const BodyState& s = Robot(*w, 0);
  EXPECT_NEAR(ForwardSpeed(s), 0.5, 0.01);
  EXPECT_NEAR(s.pose.theta, 0.3, 1e-4);
  // From rest at a <= 25 N / 9 kg the ramp costs at most 0.5^2 / (2 a) = 4.5 cm.
  const double travelled = std::hypot(s.pose.x - 2, s.pose.y - 5);
  EXPECT_GT(travelled, 1.0 - 0.05);
  EXPECT_LT(travelled, 1.0);
  w->SetWheelSpeeds(0, 3, 3);  // clamped to max_wheel_speed
  RunFor(*w, 2.0);
  EXPECT_NEAR(ForwardSpeed(Robot(*w, 0)), 0.7, 0.014);
}

TEST(MujocoWorldTest, TurnInPlaceChangesHeadingWithoutTranslation) {
  WorldDef def = Arena();
  AddRobot(def, "r1", {5, 5, 0});
  auto w = Make(def);
  w->SetWheelSpeeds(0, -0.4, 0.4);
  RunFor(*w, 1.0);
  const BodyState& s = Robot(*w, 0);
  const double rate = 0.8 / 0.33;
  EXPECT_NEAR(s.angular_velocity, rate, 0.02 * rate);
  EXPECT_GT(std::fabs(WrapAngle(s.pose.theta)), 1.5);
  EXPECT_LT(std::hypot(s.pose.x - 5, s.pose.y - 5), 1e-3);
}

TEST(MujocoWorldTest, TractionIsLimitedToHalfTheMaximumForcePerWheel) {
  WorldDef def = Arena();
  AddRobot(def, "r1", {2, 5, 0});
  AddRobot(def, "r2", {6, 5, 0});
  auto w = Make(def);
  w->SetWheelSpeeds(0, 0.7, 0.7);
  w->SetWheelSpeeds(1, -0.7, 0.7);
  RunFor(*w, 0.1);  // saturated throughout
  EXPECT_NEAR(ForwardSpeed(Robot(*w, 0)), 0.1 * 25 / 9, 1e-3);
  const double inertia = 9 * (0.45 * 0.45 + 0.38 * 0.38) / 12;
  EXPECT_NEAR(Robot(*w, 1).angular_velocity, 0.1 * 25 * 0.33 / 2 / inertia, 1e-2);
}

// The largest sideways speed [m/s] of a robot's axle after any step. (Box2D's
// test sums each step's sideways displacement from the heading at its start;
// with substeps the path bends within a step as a true arc does, so that sum
// measures the chord of the arc here, not slip.)
double MaxLateralSpeed(World& w, int robot, double seconds) {
  const int n = static_cast<int>(std::lround(seconds / w.Def().physics.time_step));
  double worst = 0;
  for (int i = 0; i < n; ++i) {
    w.Step();
    const BodyState& s = Robot(w, robot);
    worst = std::max(worst, std::fabs(-std::sin(s.pose.theta) * s.velocity.x +
                                      std::cos(s.pose.theta) * s.velocity.y));
  }
  return worst;
}

TEST(MujocoWorldTest, NoSlipWhileTurningAtFullSpeed) {
  WorldDef def = Arena();
  AddRobot(def, "r1", {10, 5, 0});
  auto w = Make(def);
  w->SetWheelSpeeds(0, 0.7, 0.35);
  // After a step the velocity lags the heading by one substep's turn, v w dt
  // (4.6 mm/s at 120 Hz), which the servo removes in the next substep; the
  // position moved along the heading.
  const double substep = def.physics.time_step / dynamic_cast<MujocoWorld&>(*w).Substeps();
  EXPECT_LT(MaxLateralSpeed(*w, 0, 5.0), 1.1 * 0.525 * (0.35 / 0.33) * substep);
  // Yaw rate and speed of the kinematics: (r - l) / b and (r + l) / 2.
  const BodyState& s = Robot(*w, 0);
  const double yaw_rate = (0.35 - 0.7) / 0.33;
  EXPECT_NEAR(s.angular_velocity, yaw_rate, 0.02 * std::fabs(yaw_rate));
  EXPECT_NEAR(ForwardSpeed(s), 0.525, 0.0105);
}

TEST(MujocoWorldTest, DisabledDriveStopsAndIgnoresCommands) {
  WorldDef def = Arena();
  AddRobot(def, "r1", {2, 5, 0});
  auto w = Make(def);
  w->SetWheelSpeeds(0, 0.7, 0.7);
  RunFor(*w, 1.0);
  ASSERT_NEAR(ForwardSpeed(Robot(*w, 0)), 0.7, 0.014);
  w->SetRobotEnabled(0, false);
  EXPECT_FALSE(dynamic_cast<MujocoWorld&>(*w).RobotEnabled(0));
  w->SetWheelSpeeds(0, 0.7, 0.7);  // ignored
  // Ground friction 0.6 g stops it within 0.12 s after coasting 4 cm.
  const double x = Robot(*w, 0).pose.x;
  RunFor(*w, 1.0);
  EXPECT_LT(std::hypot(Robot(*w, 0).velocity.x, Robot(*w, 0).velocity.y), 1e-3);
  EXPECT_NEAR(Robot(*w, 0).pose.x - x, 0.7 * 0.7 / (2 * 0.6 * 9.81), 0.01);
  w->SetRobotEnabled(0, true);
  w->SetWheelSpeeds(0, 0.5, 0.5);
  RunFor(*w, 1.0);
  EXPECT_NEAR(ForwardSpeed(Robot(*w, 0)), 0.5, 0.01);
}

TEST(MujocoWorldTest, ARobotWithoutCommandStops) {
  WorldDef def = Arena();
  AddRobot(def, "r1", {2, 5, 0});
  auto w = Make(def);
  w->SetWheelSpeeds(0, 0.7, 0.7);
  RunFor(*w, 1.0);
  w->SetWheelSpeeds(0, 0, 0);
  RunFor(*w, 1.0);
  EXPECT_LT(std::hypot(Robot(*w, 0).velocity.x, Robot(*w, 0).velocity.y), 1e-4);
}

TEST(MujocoWorldTest, OneRobotPushesTheLightBox) {
  WorldDef def = Arena();
  AddBox(def, "box", 0.4, {3.7, 5, 0}, kLightMass, kLightFriction);
  AddRobot(def, "r1", {3.27, 5, 0});
  auto w = Make(def);
  w->SetWheelSpeeds(0, 0.5, 0.5);
  RunFor(*w, 10.0);
  EXPECT_GT(Object(*w, 0).pose.x - 3.7, 0.5);
  // Nobody pushes: it stops.
  w->SetWheelSpeeds(0, -0.3, -0.3);
  RunFor(*w, 1.0);
  const double x = Object(*w, 0).pose.x;
  RunFor(*w, 1.0);
  EXPECT_NEAR(Object(*w, 0).pose.x, x, 1e-4);
}

TEST(MujocoWorldTest, OneRobotCannotMoveTheHeavyCrate) {
  WorldDef def = Arena();
  AddBox(def, "crate", 1, {4, 5, 0}, kHeavyMass, kHeavyFriction);
  AddRobot(def, "r1", {3.27, 5, 0});
  auto w = Make(def);
  w->SetWheelSpeeds(0, 0.7, 0.7);
  RunFor(*w, 10.0);
  EXPECT_LT(std::hypot(Object(*w, 0).pose.x - 4, Object(*w, 0).pose.y - 5), 0.02);
}

// Ground friction is isotropic: two robots (50 N) move the crate (36.8 N)
// along a diagonal as along an axis; per-axis friction limits would need
// 36.8 N * sqrt(2) = 52 N on the diagonal.
TEST(MujocoWorldTest, TwoRobotsMoveTheHeavyCrateAlongAnAxisAndADiagonal) {
  for (double heading : {0.0, M_PI / 4}) {
    WorldDef def = Arena(20, 20);
    const Pose2 crate{8, 8, heading};
    AddBox(def, "crate", 1, crate, kHeavyMass, kHeavyFriction);
    for (double side : {-0.25, 0.25}) {
      const Vec2 p = ToWorld(crate, {-0.73, side});
      AddRobot(def, "r" + std::to_string(def.robots.size()), {p.x, p.y, heading});
    }
    auto w = Make(def);
    w->SetWheelSpeeds(0, 0.5, 0.5);
    w->SetWheelSpeeds(1, 0.5, 0.5);
    RunFor(*w, 10.0);
    const Vec2 moved = ToBody(crate, {Object(*w, 0).pose.x, Object(*w, 0).pose.y});
    EXPECT_GT(moved.x, 0.5) << "heading " << heading;
    EXPECT_LT(std::fabs(moved.y), 0.1) << "heading " << heading;
  }
}

TEST(MujocoWorldTest, ContactsReportedWhenARobotTouchesABox) {
  WorldDef def = Arena();
  AddBox(def, "box", 1, {4, 5, 0}, kHeavyMass, kHeavyFriction);
  AddRobot(def, "r1", {3.0, 5, 0});
  auto w = Make(def);
  EXPECT_TRUE(w->Contacts().empty());
  w->SetWheelSpeeds(0, 0.3, 0.3);
  RunFor(*w, 2.0);
  const auto contacts = w->Contacts();
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(contacts[0].body_a, w->ObjectBody(0));
  EXPECT_EQ(contacts[0].body_b, w->RobotBody(0));
  EXPECT_NEAR(contacts[0].normal.x, -1, 1e-3);
  EXPECT_NEAR(contacts[0].normal.y, 0, 1e-3);
  EXPECT_NEAR(contacts[0].point.x, 3.5, 0.02);
  EXPECT_NEAR(contacts[0].point.y, 5, 0.05);
}

TEST(MujocoWorldTest, WallsStopARobot) {
  WorldDef def = Arena(10, 10);
  AddRobot(def, "r1", {8, 5, 0});
  auto w = Make(def);
  w->SetWheelSpeeds(0, 0.7, 0.7);
  RunFor(*w, 10.0);
  const BodyState& s = Robot(*w, 0);
  EXPECT_LT(s.pose.x + 0.225, 10 + 0.01);
  EXPECT_GT(s.pose.x + 0.225, 10 - 0.01);
  bool touches_wall = false;
  for (const Contact& c : w->Contacts()) {
    touches_wall |= c.body_b == w->RobotBody(0) &&
                    w->Bodies()[static_cast<size_t>(c.body_a)].kind == BodyKind::kWall;
  }
  EXPECT_TRUE(touches_wall);
}

// ---------------------------------------------------------------- determinism

// Four robots colliding with each other, a crate, pucks, a wedge and walls;
// one stops mid-run.
WorldDef Scene() {
  WorldDef def = Arena(8, 6);
  ObstacleDef rock;
  rock.id = "rock";
  rock.shape.kind = ShapeKind::kPolygon;
  rock.shape.vertices = {{0, 0}, {0.6, 0}, {0.3, 0.5}};
  rock.pose = {6, 1, 0.2};
  def.obstacles.push_back(rock);
  AddBox(def, "crate", 0.8, {4, 3, 0.1}, kHeavyMass, kHeavyFriction);
  for (int i = 0; i < 3; ++i) {
    ObjectDef puck;
    puck.id = "puck" + std::to_string(i);
    puck.kind = "puck";
    puck.shape.kind = ShapeKind::kCircle;
    puck.shape.radius = 0.05;
    puck.pose = {2.0 + 0.5 * i, 4.5, 0};
    puck.mass = 0.2;
    def.objects.push_back(puck);
  }
  const Pose2 poses[] = {{1, 1, 0.5}, {1, 3, 0}, {7, 3, M_PI}, {4, 5, -M_PI / 2}};
  for (int i = 0; i < 4; ++i) AddRobot(def, "r" + std::to_string(i + 1), poses[i]);
  return def;
}

void Drive(World& w, int steps) {
  for (int k = 0; k < steps; ++k) {
    if (k % 60 == 0) {
      for (int i = 0; i < 4; ++i) {
        const double phase = 0.1 * k + i;
        w.SetWheelSpeeds(i, 0.7 * std::sin(phase), 0.7 * std::cos(0.7 * phase));
      }
      if (k == 300) w.SetRobotEnabled(3, false);
    }
    w.Step();
  }
}

TEST(MujocoDeterminismTest, SameDefinitionAndCommandsGiveEqualHashes) {
  auto a = Make(Scene());
  auto b = Make(Scene());
  EXPECT_EQ(a->StateHash(), b->StateHash());
  Drive(*a, 600);
  Drive(*b, 600);
  EXPECT_EQ(a->StateHash(), b->StateHash());
  const BodyState& r1 = Robot(*a, 0);
  EXPECT_GT(std::hypot(r1.pose.x - 1, r1.pose.y - 1), 0.1);
  bool touched = false;
  auto c = Make(Scene());
  for (int k = 0; k < 600 && !touched; ++k) {
    Drive(*c, 1);
    touched = !c->Contacts().empty();
  }
  EXPECT_TRUE(touched);
}

TEST(MujocoDeterminismTest, ResetReplaysTheSameRun) {
  auto w = Make(Scene());
  const std::uint64_t start = w->StateHash();
  Drive(*w, 600);
  const std::uint64_t after = w->StateHash();
  EXPECT_NE(after, start);
  for (int i = 0; i < 3; ++i) {
    w->Reset();
    ASSERT_EQ(w->StateHash(), start);
    EXPECT_TRUE(dynamic_cast<MujocoWorld&>(*w).RobotEnabled(3));
    Drive(*w, 600);
    ASSERT_EQ(w->StateHash(), after);
  }
}

// A fresh process (this test binary run again) computes the same hash.
TEST(MujocoDeterminismTest, AnotherProcessComputesTheSameState) {
  if (const char* fd = std::getenv("COALESCE_MUJOCO_HASH_FD")) {
    auto w = Make(Scene());
    Drive(*w, 600);
    const std::uint64_t h = w->StateHash();
    ASSERT_EQ(write(std::atoi(fd), &h, sizeof h), static_cast<ssize_t>(sizeof h));
    return;
  }
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    close(fds[0]);
    setenv("COALESCE_MUJOCO_HASH_FD", std::to_string(fds[1]).c_str(), 1);
    execl("/proc/self/exe", "mujoco_child",
          "--gtest_filter=MujocoDeterminismTest.AnotherProcessComputesTheSameState", nullptr);
    _exit(127);
  }
  close(fds[1]);
  std::uint64_t from_child = 0;
  ASSERT_EQ(read(fds[0], &from_child, sizeof from_child), static_cast<ssize_t>(sizeof from_child));
  close(fds[0]);
  int status = 0;
  waitpid(child, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  auto w = Make(Scene());
  Drive(*w, 600);
  EXPECT_EQ(w->StateHash(), from_child);
}

// A capacity too small for the contacts is grown and the step redone: the
// run is the same as one that had room from the start.
TEST(MujocoDeterminismTest, GrowingTheContactCapacityChangesNothing) {
  WorldDef def = Scene();
  auto roomy = std::make_unique<MujocoWorld>(def);  // room enough from the start
  MujocoWorld tight(def);
  const_cast<mjModel*>(tight.Model())->nconmax = 1;
  const_cast<mjModel*>(tight.Model())->njmax = 16;
  tight.Reset();
  Drive(*roomy, 600);
  Drive(tight, 600);
  EXPECT_GT(tight.CapacityGrowths(), 0);
  EXPECT_EQ(roomy->CapacityGrowths(), 0);
  EXPECT_EQ(tight.StateHash(), roomy->StateHash());
}

// ---------------------------------------------------------------- errors

TEST(MujocoErrorsTest, MujocoErrorThrowsInsteadOfExiting) {
  InstallMujocoHandlers();
  const std::filesystem::path log = std::filesystem::current_path() / "MUJOCO_LOG.TXT";
  const bool had_log = std::filesystem::exists(log);
  EXPECT_THROW(mju_error("raised by the test"), MujocoError);
  // From inside MuJoCo's C code: its stack overflows.
  WorldDef def = Scene();
  MujocoWorld w(def);
  mjData* d = const_cast<mjData*>(w.Data());
  EXPECT_THROW(mj_stackAlloc(d, d->nstack + 1), MujocoError);
  EXPECT_EQ(std::filesystem::exists(log), had_log);
}

TEST(MujocoErrorsTest, BadModelTextThrowsWithMujocosMessage) {
  try {
    mj_deleteModel(
        LoadMujocoXml("<mujoco><worldbody><geom type=\"sphere\"/></worldbody></mujoco>"));
    FAIL() << "expected a throw";
  } catch (const MujocoError& e) {
    EXPECT_NE(std::string(e.what()).find("size"), std::string::npos) << e.what();
  }
}

TEST(MujocoErrorsTest, NonFiniteStateSurfaces) {
  WorldDef def = Arena();
  AddRobot(def, "r1", {2, 5, 0});
  MujocoWorld w(def);
  RunFor(w, 0.1);
  const_cast<mjData*>(w.Data())->qvel[0] = std::nan("");
  EXPECT_THROW(w.Step(), MujocoError);
  ClearMujocoWarnings();
}

TEST(MujocoErrorsTest, WarningsAreRecorded) {
  InstallMujocoHandlers();
  ClearMujocoWarnings();
  mju_warning("recorded by the test");
  const std::vector<std::string> w = MujocoWarnings();
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("recorded by the test"), std::string::npos);
  ClearMujocoWarnings();
}

}  // namespace
}  // namespace coalesce::sim
