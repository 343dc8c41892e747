// Foraging and cleanup in real physics: foragers random-walk, see red pucks
// with the camera and push them where they belong; a green puck is not
// theirs. Outcomes are measured on the pucks' real positions.
#include "behaviors/forage.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>

#include "behaviors/grid_planner.h"
#include "tests/behaviors/task_harness.h"

namespace coalesce::behaviors {
namespace {

using harness::TaskRun;

using harness::ForagerType;

// A 6 x 6 m arena: three red pucks, one green, two foragers.
sim::WorldDef ForageArena() {
  sim::WorldDef def;
  def.arena.width = 6;
  def.arena.height = 6;
  def.robot_types["forager"] = ForagerType();
  def.objects.push_back(harness::Puck("red1", {2.5, 3.5}, "red"));
  def.objects.push_back(harness::Puck("red2", {4.0, 2.0}, "red"));
  def.objects.push_back(harness::Puck("red3", {4.5, 4.5}, "red"));
  def.objects.push_back(harness::Puck("green1", {5.2, 3.8}, "green"));
  def.robots.push_back(harness::Robot("f1", "forager", {1.0, 1.0, 0.8}));
  def.robots.push_back(harness::Robot("f2", "forager", {5.0, 1.0, 2.0}));
  return def;
}

TaskSpec ForageTask() {
  TaskSpec t;
  t.id = "forage1";
  t.type = "forage";
  t.goal = sim::Vec2{1.0, 5.0};
  t.goal_radius = 0.6;
  t.count = 2;
  t.color = "red";
  t.time_limit = 60;
  return t;
}

int RedPucksIn(const TaskRun& run, sim::Vec2 centre, double radius) {
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    const sim::Pose2 p = run.Object(i).pose;
    n += std::hypot(p.x - centre.x, p.y - centre.y) < radius ? 1 : 0;
  }
  return n;
}

TEST(ForageTest, DeliversTwoRedPucksIntoTheGoalArea) {
  TaskRun run(ForageArena(), 5);
  ForageBehavior forage(false);
  const TaskSpec task = ForageTask();
  const double end = run.Run(forage, task, {run.MemberFor("f1", ""), run.MemberFor("f2", "")}, 60);
  const BehaviorStatus& s = forage.Status();
  EXPECT_EQ(s.state, BehaviorState::kDone) << s.phase << ": " << s.reason;
  EXPECT_LT(end, 60.0);
  EXPECT_GE(RedPucksIn(run, *task.goal, task.goal_radius), 2);
  EXPECT_EQ(run.Messages().Count("delivered"), forage.Delivered());
  // The green puck is not the task's colour: nobody went for it or took it
  // to the goal.
  const sim::Pose2 green = run.Object(3).pose;
  EXPECT_GT(std::hypot(green.x - 1.0, green.y - 5.0), task.goal_radius);
  for (const Message& m : run.Messages().All()) {
    if (m.topic != "claim") continue;
    EXPECT_GT(std::hypot(m.values[0] - 5.2, m.values[1] - 3.8), 0.3) << "claimed the green puck";
  }
}

// Two rooms joined by a 3 m gap at the east end of a wall along y = 5: the
// foragers start in the south room, the two red pucks and the goal lie in
// the north-west corner of the north room, 9 m of path away.
sim::WorldDef TwoRoomArena() {
  sim::WorldDef def;
  def.arena.width = 10;
  def.arena.height = 10;
  def.robot_types["forager"] = ForagerType();
  sim::ObstacleDef wall;
  wall.id = "wall";
  wall.shape.kind = sim::ShapeKind::kBox;
  wall.shape.half_extents = {3.5, 0.1};
  wall.pose = {3.5, 5.0, 0};
  def.obstacles.push_back(wall);
  def.objects.push_back(harness::Puck("red1", {2.0, 7.5}, "red"));
  def.objects.push_back(harness::Puck("red2", {3.5, 8.5}, "red"));
  def.robots.push_back(harness::Robot("f1", "forager", {1.0, 1.0, M_PI}));
  def.robots.push_back(harness::Robot("f2", "forager", {2.0, 1.0, M_PI}));
  return def;
}

// With the static map the coalition searches what it has not seen (the
// south room, then through the gap into the north one) and delivers both
// pucks; a random walk, which the test also runs as the control, has to
// find the gap by chance and misses the time limit on these seeds.
TEST(ForageTest, SearchFindsPucksInTheOtherRoomAndDeliversThem) {
  for (std::uint64_t seed : {1, 2, 3}) {
    const sim::WorldDef def = TwoRoomArena();
    TaskSpec task = ForageTask();
    task.goal = sim::Vec2{1.2, 8.8};
    task.goal_radius = 0.7;
    task.count = 2;
    task.time_limit = 90;
    task.numbers["seed"] = static_cast<double>(seed);
    task.map = std::make_shared<const GridMap>(def);
    TaskRun run(def, seed);
    ForageBehavior forage(false);
    const double end = run.Run(forage, task, {run.MemberFor("f1", ""), run.MemberFor("f2", "")}, 90);
    std::printf("seed %d: searched and delivered by t = %.1f s\n", static_cast<int>(seed), end);
    EXPECT_EQ(forage.Status().state, BehaviorState::kDone) << "seed " << seed << ": " << forage.Status().reason;
    int in = 0;
    for (int i = 0; i < 2; ++i) {
      const sim::Pose2 p = run.Object(i).pose;
      in += std::hypot(p.x - 1.2, p.y - 8.8) < task.goal_radius ? 1 : 0;
    }
    EXPECT_EQ(in, 2) << "seed " << seed;
    EXPECT_GT(run.Messages().Count("view"), 0);

    // The control: the same task without the map random-walks.
    task.map = nullptr;
    TaskRun control(def, seed);
    ForageBehavior walk(false);
    control.Run(walk, task, {control.MemberFor("f1", ""), control.MemberFor("f2", "")}, 91);
    EXPECT_EQ(walk.Status().state, BehaviorState::kFailed) << "seed " << seed << ": " << walk.Status().reason;
  }
}

TEST(ForageTest, SameSeedSameTrajectory) {
  // The sensors' seed and the random walk's seed both shape the run.
  auto trace = [](std::uint64_t sensor_seed, double walk_seed) {
    TaskRun run(ForageArena(), sensor_seed);
    ForageBehavior forage(false);
    TaskSpec task = ForageTask();
    task.numbers["seed"] = walk_seed;
    std::vector<std::uint64_t> hashes;
    run.Run(forage, task, {run.MemberFor("f1", ""), run.MemberFor("f2", "")}, 40,
            [&] { hashes.push_back(run.World().StateHash()); });
    return hashes;
  };
  const std::vector<std::uint64_t> a = trace(5, 1);
  EXPECT_EQ(a, trace(5, 1));
  EXPECT_NE(a, trace(6, 1));
  EXPECT_NE(a, trace(5, 2));
}

// Cleanup (Vig and Adams' real-robot variant): pucks go to the nearest wall.
TEST(CleanupTest, PushesTwoPucksToTheirNearestWalls) {
  sim::WorldDef def;
  def.arena.width = 6;
  def.arena.height = 6;
  def.robot_types["forager"] = ForagerType();
  def.objects.push_back(harness::Puck("red1", {1.3, 3.0}, "red"));   // west wall nearest
  def.objects.push_back(harness::Puck("red2", {3.2, 4.7}, "red"));   // north wall nearest
  def.robots.push_back(harness::Robot("f1", "forager", {3.0, 2.0, 2.4}));
  def.robots.push_back(harness::Robot("f2", "forager", {4.5, 3.0, 1.8}));
  TaskRun run(def, 5);
  TaskSpec task;
  task.id = "cleanup1";
  task.type = "cleanup";
  task.goal_radius = 0.3;
  task.count = 2;
  task.color = "red";
  task.time_limit = 60;
  task.numbers = {{"arena_width", 6}, {"arena_height", 6}};
  std::unique_ptr<TaskBehavior> cleanup = MakeTaskBehavior("cleanup");
  ASSERT_NE(cleanup, nullptr);
  const double end = run.Run(*cleanup, task, {run.MemberFor("f1", ""), run.MemberFor("f2", "")}, 60);
  const BehaviorStatus& s = cleanup->Status();
  EXPECT_EQ(s.state, BehaviorState::kDone) << s.phase << ": " << s.reason;
  EXPECT_LT(end, 60.0);
  const sim::Pose2 a = run.Object(0).pose, b = run.Object(1).pose;
  EXPECT_LT(a.x, 0.35) << a.x << ", " << a.y;          // at the west wall
  EXPECT_GT(b.y, 6.0 - 0.35) << b.x << ", " << b.y;    // at the north wall
}

TEST(CleanupTest, WithoutTheArenaExtentItFailsAtStart) {
  TaskSpec task;
  task.type = "cleanup";
  task.count = 1;
  ForageBehavior cleanup(true);
  cleanup.Start(0, task, {});
  EXPECT_EQ(cleanup.Status().state, BehaviorState::kFailed);
  EXPECT_NE(cleanup.Status().reason.find("arena_width"), std::string::npos);
}

// The point behind the puck (the far side from the goal, 0.475 m back for
// this body) lies 0.15 m beside the forager, square to its heading. Closing
// in, DriveTo moves along the heading only, so that point is never reached
// within 0.1 m: the forager used to stand there until it counted itself
// wedged, backed off and left the puck alone for seconds. Beside the point
// is behind enough: it turns to the puck and pushes at once.
TEST(ForageTest, PushesAtOnceWhenThePointBehindThePuckLiesBesideIt) {
  sim::WorldDef def;
  def.arena.width = 6;
  def.arena.height = 6;
  def.robot_types["forager"] = ForagerType();
  const sim::Vec2 puck{1.45, 2.0};
  const sim::Vec2 u{0.947, -0.32};  // puck to goal: behind = puck - 0.475 u = (1.0, 2.15)
  def.objects.push_back(harness::Puck("red1", puck, "red"));
  def.robots.push_back(harness::Robot("f1", "forager", {1.0, 2.0, 0.0}));
  TaskSpec task = ForageTask();
  task.goal = puck + 3.0 * u;
  task.count = 1;
  TaskRun run(def, 5);
  ForageBehavior forage(false);
  run.Run(forage, task, {run.MemberFor("f1", "")}, 3.0);
  const sim::Pose2 moved = run.Object(0).pose;
  // Pushed 0.15 m or more toward the goal within 3 s (it used to stand still).
  EXPECT_GT(sim::Dot(sim::Vec2{moved.x, moved.y} - puck, u), 0.15) << moved.x << ", " << moved.y;
}

// A forager that died carrying (d1, standing still, not a member) left its
// puck against its bumper, on the way to the goal straight ahead of it; the
// point behind the puck is inside d1. Told where d1 stands (TaskSpec::blocked
// and blocked_heading, as the task manager passes them after a repair), the
// spare slides the puck along d1's face with its bumper's corner, goes round
// it and pushes it into the goal area. Without that knowledge it tries to get
// behind the puck and never moves it toward the goal (the control).
sim::WorldDef DeadForagerArena() {
  sim::WorldDef def;
  def.arena.width = 6;
  def.arena.height = 6;
  def.robot_types["forager"] = ForagerType();
  def.objects.push_back(harness::Puck("red1", {3.0, 3.28}, "red"));
  def.robots.push_back(harness::Robot("d1", "forager", {3.0, 3.0, M_PI / 2}));
  def.robots.push_back(harness::Robot("f2", "forager", {4.6, 3.7, M_PI}));
  return def;
}

TaskSpec DeadForagerTask(bool told) {
  TaskSpec t;
  t.id = "gather";
  t.type = "forage";
  t.goal = sim::Vec2{3.0, 5.0};
  t.goal_radius = 0.6;
  t.count = 1;
  t.color = "red";
  t.time_limit = 40;
  if (told) {
    t.blocked = {{3.0, 3.0}};
    t.blocked_heading = {M_PI / 2};
  }
  return t;
}

TEST(ForageTest, SlidesAPuckOffADeadForagersFaceAndDeliversIt) {
  for (bool told : {true, false}) {
    TaskRun run(DeadForagerArena(), 5);
    ForageBehavior forage(false);
    const TaskSpec task = DeadForagerTask(told);
    run.Run(forage, task, {run.MemberFor("f2", "")}, 40);
    const sim::Pose2 puck = run.Object(0).pose;
    const double gap = std::hypot(puck.x - 3.0, puck.y - 5.0);
    if (told) {
      EXPECT_EQ(forage.Status().state, BehaviorState::kDone) << forage.Status().reason;
      EXPECT_LT(gap, task.goal_radius);
    } else {
      EXPECT_NE(forage.Status().state, BehaviorState::kDone) << "the control delivered too";
      EXPECT_GT(gap, task.goal_radius);
    }
  }
}

}  // namespace
}  // namespace coalesce::behaviors
