// The global planner's grid over a static map: cells, shortest paths round
// walls, line of sight, and what is unreachable (Regions, ReachMap).
#include "behaviors/grid_planner.h"
#include "behaviors/reach.h"

#include <gtest/gtest.h>

#include <cmath>

namespace coalesce::behaviors {
namespace {

sim::ObstacleDef Wall(const std::string& id, sim::Vec2 centre, sim::Vec2 half) {
  sim::ObstacleDef o;
  o.id = id;
  o.shape.kind = sim::ShapeKind::kBox;
  o.shape.half_extents = half;
  o.pose = {centre.x, centre.y, 0};
  return o;
}

// 10 x 10 m; a wall along y = 5 from x = 0 to x = 7 (a 3 m gap on the east).
sim::WorldDef WalledArena() {
  sim::WorldDef def;
  def.arena.width = 10;
  def.arena.height = 10;
  def.obstacles.push_back(Wall("wall", {3.5, 5.0}, {3.5, 0.1}));
  return def;
}

double PathLength(const std::vector<sim::Vec2>& path) {
  double n = 0;
  for (std::size_t i = 1; i < path.size(); ++i) n += sim::Norm(path[i] - path[i - 1]);
  return n;
}

TEST(GridPlannerTest, WallCellsAreSolidAndInflatedCellsNotFree) {
  const GridMap map(WalledArena(), 0.2, 0.28);
  EXPECT_EQ(map.Width(), 50);
  EXPECT_EQ(map.Height(), 50);
  EXPECT_TRUE(map.Solid(map.CellOf({2.0, 5.0})));
  EXPECT_FALSE(map.Free(map.CellOf({2.0, 5.3})));  // 0.2 m from the wall's face
  EXPECT_TRUE(map.Free(map.CellOf({2.0, 5.5})));
  EXPECT_FALSE(map.Free(map.CellOf({0.1, 2.0})));  // against the arena wall
  EXPECT_TRUE(map.Free(map.CellOf({8.5, 5.0})));   // in the gap
}

TEST(GridPlannerTest, ThePathGoesRoundTheWallThroughTheGap) {
  const GridMap map(WalledArena());
  const DistanceField field(map, {1.0, 2.0});
  const int goal = map.CellOf({1.0, 8.0});
  ASSERT_TRUE(field.Reachable(goal));
  const std::vector<sim::Vec2> path = field.PathTo(goal);
  ASSERT_GE(path.size(), 2u);
  // Through the gap (x > 7 where it crosses y = 5), so far longer than the
  // straight 6 m; every point of it on a free cell.
  bool crossed_in_gap = false;
  for (std::size_t i = 1; i < path.size(); ++i) {
    EXPECT_TRUE(map.Free(map.CellOf(path[i])));
    if ((path[i - 1].y - 5) * (path[i].y - 5) <= 0) crossed_in_gap = path[i].x > 7.0;
  }
  EXPECT_TRUE(crossed_in_gap);
  EXPECT_GT(PathLength(path), 13.0);
  EXPECT_NEAR(field.Distance(goal), PathLength(path), 1e-9);
}

TEST(GridPlannerTest, LineOfSightStopsAtWallsAndLookaheadKeepsIt) {
  const GridMap map(WalledArena());
  EXPECT_FALSE(map.LineOfSight({2.0, 3.0}, {2.0, 7.0}));
  EXPECT_TRUE(map.LineOfSight({8.5, 3.0}, {8.5, 7.0}));
  const DistanceField field(map, {6.0, 4.0});
  const std::vector<sim::Vec2> path = field.PathTo(map.CellOf({6.0, 6.5}));
  const sim::Vec2 next = Lookahead(map, path, {6.0, 4.0}, 1.5);
  EXPECT_TRUE(map.LineOfSight({6.0, 4.0}, next));
  EXPECT_GT(next.x, 6.0);  // toward the gap's side, not through the wall
}

TEST(GridPlannerTest, AnEnclosedRoomIsUnreachable) {
  sim::WorldDef def = WalledArena();
  def.obstacles.push_back(Wall("east", {7.0, 7.5}, {0.1, 2.5}));  // closes the gap's room off
  def.obstacles.push_back(Wall("gap", {8.5, 5.0}, {1.5, 0.1}));
  const GridMap map(def);
  const DistanceField field(map, {1.0, 2.0});
  EXPECT_FALSE(field.Reachable(map.CellOf({1.0, 8.0})));
  EXPECT_TRUE(field.PathTo(map.CellOf({1.0, 8.0})).empty());
  EXPECT_TRUE(field.Reachable(map.CellOf({9.0, 2.0})));
}

// A robot type of the default body (0.45 x 0.38 m) and one robot at `at`.
sim::WorldDef WithRobot(sim::WorldDef def, sim::Vec2 at) {
  def.robot_types["bot"].name = "bot";
  sim::RobotDef r;
  r.id = "r1";
  r.type = "bot";
  r.pose = {at.x, at.y, 0};
  def.robots.push_back(r);
  return def;
}

// 10 x 10 m, a wall along y = 5 leaving a gap of `gap` m at the east wall.
sim::WorldDef GapArena(double gap) {
  sim::WorldDef def;
  def.arena.width = 10;
  def.arena.height = 10;
  def.arena.walls = true;
  const double len = 10 - gap;
  def.obstacles.push_back(Wall("wall", {0.5 * len, 5.0}, {0.5 * len, 0.05}));
  return def;
}

TEST(ReachTest, ARobotShutInARoomIsCutOffFromPlacesOutside) {
  const ReachMap closed(WithRobot(GapArena(0), {2, 2}));
  EXPECT_TRUE(closed.CutOff(0, {2, 2}, {2, 8}));
  EXPECT_FALSE(closed.CutOff(0, {2, 2}, {8, 3}));  // the same room
  const ReachMap open(WithRobot(GapArena(3), {2, 2}));
  EXPECT_FALSE(open.CutOff(0, {2, 2}, {2, 8}));
}

TEST(ReachTest, AGapNarrowerThanTheRobotClosesTheRoomAndAWiderOneOpensIt) {
  // The body is 0.38 m wide: it turns to pass lengthwise.
  EXPECT_TRUE(ReachMap(WithRobot(GapArena(0.3), {2, 2})).CutOff(0, {2, 2}, {2, 8}));
  EXPECT_FALSE(ReachMap(WithRobot(GapArena(0.7), {2, 2})).CutOff(0, {2, 2}, {2, 8}));
}

TEST(ReachTest, APlaceInsideAnObstacleOrAWorldWithoutObstaclesCutsNobodyOff) {
  sim::WorldDef def = WithRobot(GapArena(0), {2, 2});
  def.obstacles.push_back(Wall("block", {5, 8}, {1.5, 1.5}));
  EXPECT_FALSE(ReachMap(def).CutOff(0, {2, 2}, {5, 8}));  // no free cell near the block's middle
  sim::WorldDef bare = WithRobot(GapArena(0), {2, 2});
  bare.obstacles.clear();
  EXPECT_FALSE(ReachMap(bare).CutOff(0, {2, 2}, {2, 8}));
}

TEST(ReachTest, MarkOutOfReachListsTheFreeRobotsCutOffFromEachTasksPlace) {
  const ReachMap reach(WithRobot(WithRobot(GapArena(0), {2, 2}), {2, 8}));
  allocation::Problem p;
  p.robots.resize(2);
  p.robots[0].pose = allocation::Position{2, 2, 0};
  p.robots[1].pose = allocation::Position{2, 8, 0};
  p.tasks.resize(3);
  p.tasks[0].place = allocation::Position{8, 2, 0};  // south room
  p.tasks[1].place = allocation::Position{8, 8, 0};  // north room
  MarkOutOfReach(reach, p);
  EXPECT_EQ(p.tasks[0].out_of_reach, std::vector<int>{1});
  EXPECT_EQ(p.tasks[1].out_of_reach, std::vector<int>{0});
  EXPECT_TRUE(p.tasks[2].out_of_reach.empty());  // no place
  p.robots[1].busy = true;
  MarkOutOfReach(reach, p);
  EXPECT_TRUE(p.tasks[0].out_of_reach.empty());  // busy robots are no one's to exclude
}

}  // namespace
}  // namespace coalesce::behaviors
