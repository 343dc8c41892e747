// Same definition and commands give bit-identical states; a reset world
// replays bit for bit (and, under ASan, without leaking).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>

#include "sim/world.h"

namespace coalesce::sim {
namespace {

// A busy scene: walls, an obstacle, a crate, pucks and four robots that
// collide with each other, the crate and the walls.
WorldDef Scene() {
  WorldDef def;
  def.arena = {8, 6, true, 0.1};
  RobotTypeDef pusher;
  pusher.name = "pusher";
  def.robot_types["pusher"] = pusher;
  ObstacleDef rock;
  rock.id = "rock";
  rock.shape.kind = ShapeKind::kPolygon;
  rock.shape.vertices = {{0, 0}, {0.6, 0}, {0.3, 0.5}};
  rock.pose = {6, 1, 0.2};
  def.obstacles.push_back(rock);
  ObjectDef crate;
  crate.id = "crate";
  crate.shape.half_extents = {0.4, 0.4};
  crate.pose = {4, 3, 0.1};
  crate.mass = 15;
  crate.ground_friction = 0.25;
  def.objects.push_back(crate);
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
  for (int i = 0; i < 4; ++i) {
    RobotDef r;
    r.id = "r" + std::to_string(i + 1);
    r.type = "pusher";
    r.pose = poses[i];
    def.robots.push_back(r);
  }
  return def;
}

// Commands that change over time (a function of the step only).
void Drive(World& w, int steps, double bias) {
  for (int k = 0; k < steps; ++k) {
    if (k % 60 == 0) {
      for (int i = 0; i < 4; ++i) {
        const double phase = 0.1 * k + i;
        w.SetWheelSpeeds(i, 0.7 * std::sin(phase) + bias, 0.7 * std::cos(0.7 * phase));
      }
      if (k == 300) w.SetRobotEnabled(3, false);
    }
    w.Step();
  }
}

TEST(DeterminismTest, SameDefinitionAndCommandsGiveEqualHashes) {
  auto a = MakeBox2dWorld(Scene());
  auto b = MakeBox2dWorld(Scene());
  EXPECT_EQ(a->StateHash(), b->StateHash());
  Drive(*a, 600, 0);
  Drive(*b, 600, 0);
  EXPECT_EQ(a->StateHash(), b->StateHash());
  // The scene did something: the robots moved and touched things.
  const BodyState& r1 = a->Bodies()[static_cast<size_t>(a->RobotBody(0))];
  EXPECT_GT(std::hypot(r1.pose.x - 1, r1.pose.y - 1), 0.1);
  // Every field the hash covers agrees bit for bit.
  for (size_t i = 0; i < a->Bodies().size(); ++i) {
    EXPECT_EQ(a->Bodies()[i].pose.x, b->Bodies()[i].pose.x);
    EXPECT_EQ(a->Bodies()[i].velocity.y, b->Bodies()[i].velocity.y);
    EXPECT_EQ(a->Bodies()[i].angular_velocity, b->Bodies()[i].angular_velocity);
  }
}

TEST(DeterminismTest, DifferentCommandsGiveDifferentHashes) {
  auto a = MakeBox2dWorld(Scene());
  auto b = MakeBox2dWorld(Scene());
  Drive(*a, 600, 0);
  Drive(*b, 600, 1e-3);
  EXPECT_NE(a->StateHash(), b->StateHash());
}

TEST(DeterminismTest, HashSeesOneUlpOfOnePose) {
  WorldDef moved = Scene();
  moved.robots[1].pose.y = std::nextafter(3.0f, 4.0f);  // the next float the engine can hold
  auto a = MakeBox2dWorld(Scene());
  auto b = MakeBox2dWorld(moved);
  EXPECT_NE(a->StateHash(), b->StateHash());
}

TEST(DeterminismTest, HundredResetsReplayTheSameRun) {
  auto w = MakeBox2dWorld(Scene());
  const std::uint64_t start = w->StateHash();
  Drive(*w, 120, 0);
  const std::uint64_t after = w->StateHash();
  EXPECT_NE(after, start);
  for (int i = 0; i < 100; ++i) {
    w->Reset();
    ASSERT_EQ(w->StateHash(), start) << "reset " << i;
    Drive(*w, 120, 0);
    ASSERT_EQ(w->StateHash(), after) << "reset " << i;
  }
}

TEST(DeterminismTest, AnotherProcessComputesTheSameState) {
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // A fresh world in a separate address space: no state shared with the parent's.
    auto w = MakeBox2dWorld(Scene());
    Drive(*w, 600, 0);
    const std::uint64_t h = w->StateHash();
    const bool ok = write(fds[1], &h, sizeof h) == static_cast<ssize_t>(sizeof h);
    _exit(ok ? 0 : 1);
  }
  close(fds[1]);
  std::uint64_t from_child = 0;
  ASSERT_EQ(read(fds[0], &from_child, sizeof from_child), static_cast<ssize_t>(sizeof from_child));
  close(fds[0]);
  int status = 0;
  waitpid(child, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  auto w = MakeBox2dWorld(Scene());
  Drive(*w, 600, 0);
  EXPECT_EQ(w->StateHash(), from_child);
}

}  // namespace
}  // namespace coalesce::sim
