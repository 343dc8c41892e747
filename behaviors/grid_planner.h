// A global planner over the static map: an occupancy grid built from the
// world definition's arena and obstacles (never its movable objects or
// robots, which the local planner avoids), shortest paths over its free
// cells, and the grid line of sight a camera has past walls. Behaviors use it
// to search an arena (forage: the nearest cell nobody has seen yet) and to
// plan drives that a purely local planner would get trapped on.
//
// Frames and units: world frame, metres. The grid covers the arena
// [0, width] x [0, height] in square cells of side `cell`; cell (ix, iy)
// spans [ix * cell, (ix + 1) * cell) x [iy * cell, (iy + 1) * cell).
#ifndef COALESCE_BEHAVIORS_GRID_PLANNER_H_
#define COALESCE_BEHAVIORS_GRID_PLANNER_H_

#include <vector>

#include "sim/geometry.h"
#include "sim/world_def.h"

namespace coalesce::behaviors {

class GridMap {
 public:
  // `cell` [m] the grid's resolution; `inflate` [m] the clearance a robot's
  // centre keeps from walls and obstacles (about its body's half width, so a
  // free cell is one the robot's centre can occupy).
  GridMap(const sim::WorldDef& def, double cell = 0.2, double inflate = 0.28);

  int Width() const { return nx_; }
  int Height() const { return ny_; }
  int Cells() const { return nx_ * ny_; }
  double CellSize() const { return cell_; }
  // The cell containing `p`, clamped into the grid.
  int CellOf(sim::Vec2 p) const;
  sim::Vec2 Center(int cell) const;
  // Free: a robot's centre fits there (inflated obstacles clear of it).
  bool Free(int cell) const { return free_[cell] != 0; }
  // Solid: a wall or obstacle reaches within half a cell of its centre (not
  // inflated otherwise).
  bool Solid(int cell) const { return solid_[cell] != 0; }
  // The free cell nearest `cell` within `radius` cells (itself when free);
  // -1 when none.
  int NearestFree(int cell, int radius = 4) const;
  // Whether the straight segment a-b crosses no solid cell (what a camera or
  // range sensor sees past the static map).
  bool LineOfSight(sim::Vec2 a, sim::Vec2 b) const;

 private:
  double cell_;
  int nx_ = 0, ny_ = 0;
  std::vector<char> free_, solid_;
};

// Shortest path lengths [m] from one start cell to every free cell (Dijkstra,
// 8-connected, no corner cutting past solid or inflated cells), with the tree
// to read paths back from.
class DistanceField {
 public:
  // `start` is moved to the nearest free cell when it is not free (a robot
  // pressed against a wall). `avoid` (one flag per cell, or nullptr): cells
  // to keep out of unless there is no other way, each entered at a cost of
  // `avoid_cost` m on top of its length (a goal area full of delivered
  // pucks; a start inside such a zone can still leave it).
  DistanceField(const GridMap& map, sim::Vec2 start, const std::vector<char>* avoid = nullptr,
                double avoid_cost = 2.0);
  // m; infinity when unreachable.
  double Distance(int cell) const { return dist_[cell]; }
  bool Reachable(int cell) const;
  // The path from the start to `cell`, as cell centres, start first; empty
  // when unreachable.
  std::vector<sim::Vec2> PathTo(int cell) const;

 private:
  const GridMap& map_;
  std::vector<double> dist_;
  std::vector<int> parent_;
};

// The connected parts of the map's free cells (the steps DistanceField takes):
// two places in different regions have no way between them on the static
// map, for a robot whose clearance is the map's `inflate` (a room whose walls
// have no gap it fits through).
class Regions {
 public:
  explicit Regions(const GridMap& map);
  // The region of the free cell nearest `p` (GridMap::NearestFree); -1 when
  // none is near (inside an obstacle).
  int Of(sim::Vec2 p) const;

 private:
  const GridMap& map_;
  std::vector<int> label_;  // per cell; -1: not free
};

// Where to drive next along `path` (from PathTo): the farthest point of it
// within `lookahead` m of `from` that `from` still sees in a straight line,
// so the robot cuts the grid's staircase corners but not a wall's corner.
sim::Vec2 Lookahead(const GridMap& map, const std::vector<sim::Vec2>& path, sim::Vec2 from,
                    double lookahead);

}  // namespace coalesce::behaviors

#endif  // COALESCE_BEHAVIORS_GRID_PLANNER_H_
