#include "behaviors/grid_planner.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

namespace coalesce::behaviors {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double SegmentDistance(sim::Vec2 p, sim::Vec2 a, sim::Vec2 b) {
  const sim::Vec2 ab = b - a;
  const double len2 = sim::Dot(ab, ab);
  const double t = len2 > 0 ? std::clamp(sim::Dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return sim::Norm(p - (a + t * ab));
}

// Distance from `p` to a convex polygon (counter-clockwise, world frame); 0 inside.
double PolygonDistance(sim::Vec2 p, const std::vector<sim::Vec2>& v) {
  bool inside = v.size() >= 3;
  double best = kInf;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const sim::Vec2 a = v[i], b = v[(i + 1) % v.size()];
    if (sim::Cross(b - a, p - a) < 0) inside = false;
    best = std::min(best, SegmentDistance(p, a, b));
  }
  return inside ? 0.0 : best;
}

// Distance from `p` to an obstacle's shape [m]; 0 inside.
double ObstacleDistance(sim::Vec2 p, const sim::ObstacleDef& o) {
  const sim::Shape& s = o.shape;
  if (s.kind == sim::ShapeKind::kCircle) {
    return std::max(0.0, sim::Norm(p - sim::Vec2{o.pose.x, o.pose.y}) - s.radius);
  }
  std::vector<sim::Vec2> corners;
  if (s.kind == sim::ShapeKind::kBox) {
    const sim::Vec2 h = s.half_extents;
    for (sim::Vec2 c : {sim::Vec2{-h.x, -h.y}, sim::Vec2{h.x, -h.y}, sim::Vec2{h.x, h.y},
                        sim::Vec2{-h.x, h.y}}) {
      corners.push_back(sim::ToWorld(o.pose, c));
    }
  } else {
    for (sim::Vec2 c : s.vertices) corners.push_back(sim::ToWorld(o.pose, c));
  }
  return PolygonDistance(p, corners);
}

}  // namespace

GridMap::GridMap(const sim::WorldDef& def, double cell, double inflate) : cell_(cell) {
  nx_ = std::max(1, static_cast<int>(std::ceil(def.arena.width / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(def.arena.height / cell_)));
  free_.assign(Cells(), 1);
  solid_.assign(Cells(), 0);
  for (int i = 0; i < Cells(); ++i) {
    const sim::Vec2 c = Center(i);
    double wall = kInf;
    if (def.arena.walls) {
      wall = std::min({c.x, def.arena.width - c.x, c.y, def.arena.height - c.y});
    }
    double nearest = wall;
    for (const sim::ObstacleDef& o : def.obstacles) nearest = std::min(nearest, ObstacleDistance(c, o));
    // Solid when the obstacle reaches within half a cell of the centre: a
    // wall thinner than a cell still blocks every row it crosses.
    solid_[i] = nearest <= 0.5 * cell_ ? 1 : 0;
    free_[i] = nearest > inflate ? 1 : 0;
  }
}

int GridMap::CellOf(sim::Vec2 p) const {
  const int ix = std::clamp(static_cast<int>(std::floor(p.x / cell_)), 0, nx_ - 1);
  const int iy = std::clamp(static_cast<int>(std::floor(p.y / cell_)), 0, ny_ - 1);
  return iy * nx_ + ix;
}

sim::Vec2 GridMap::Center(int cell) const {
  return {(cell % nx_ + 0.5) * cell_, (cell / nx_ + 0.5) * cell_};
}

int GridMap::NearestFree(int cell, int radius) const {
  if (Free(cell)) return cell;
  const int cx = cell % nx_, cy = cell / nx_;
  int best = -1;
  double best_d = kInf;
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      const int x = cx + dx, y = cy + dy;
      if (x < 0 || y < 0 || x >= nx_ || y >= ny_ || !free_[y * nx_ + x]) continue;
      const double d = std::hypot(dx, dy);
      if (d < best_d) {
        best_d = d;
        best = y * nx_ + x;
      }
    }
  }
  return best;
}

bool GridMap::LineOfSight(sim::Vec2 a, sim::Vec2 b) const {
  // Samples at half a cell: a solid cell is at least a cell wide, so none is
  // stepped over.
  const double len = sim::Norm(b - a);
  const int steps = std::max(1, static_cast<int>(std::ceil(len / (0.5 * cell_))));
  for (int k = 1; k < steps; ++k) {
    if (solid_[CellOf(a + (static_cast<double>(k) / steps) * (b - a))]) return false;
  }
  return true;
}

namespace {

// Calls `step(n, diagonal)` for every free cell n one 8-connected step from
// cell `c`; a diagonal step only between two free cells (no corner cutting).
// DistanceField and Regions share it, so what one can reach the other joins.
template <typename Step>
void ForEachStep(const GridMap& map, int c, Step step) {
  const int nx = map.Width(), ny = map.Height();
  const int cx = c % nx, cy = c / nx;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      if (dx == 0 && dy == 0) continue;
      const int x = cx + dx, y = cy + dy;
      if (x < 0 || y < 0 || x >= nx || y >= ny) continue;
      const int n = y * nx + x;
      if (!map.Free(n)) continue;
      if (dx != 0 && dy != 0 && (!map.Free(cy * nx + x) || !map.Free(y * nx + cx))) continue;
      step(n, dx != 0 && dy != 0);
    }
  }
}

}  // namespace

DistanceField::DistanceField(const GridMap& map, sim::Vec2 start, const std::vector<char>* avoid,
                             double avoid_cost)
    : map_(map) {
  dist_.assign(map.Cells(), kInf);
  parent_.assign(map.Cells(), -1);
  const int s = map.NearestFree(map.CellOf(start));
  if (s < 0) return;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  dist_[s] = 0;
  open.push({0, s});
  const double h = map.CellSize();
  while (!open.empty()) {
    const auto [d, c] = open.top();
    open.pop();
    if (d > dist_[c]) continue;
    ForEachStep(map, c, [&](int n, bool diagonal) {
      const double penalty = avoid != nullptr && (*avoid)[n] ? avoid_cost : 0.0;
      const double nd = d + h * (diagonal ? M_SQRT2 : 1.0) + penalty;
      if (nd < dist_[n]) {
        dist_[n] = nd;
        parent_[n] = c;
        open.push({nd, n});
      }
    });
  }
}

Regions::Regions(const GridMap& map) : map_(map), label_(map.Cells(), -1) {
  int next = 0;
  std::vector<int> stack;
  for (int seed = 0; seed < map.Cells(); ++seed) {
    if (!map.Free(seed) || label_[seed] >= 0) continue;
    label_[seed] = next;
    stack.push_back(seed);
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      ForEachStep(map, c, [&](int n, bool) {
        if (label_[n] >= 0) return;
        label_[n] = next;
        stack.push_back(n);
      });
    }
    ++next;
  }
}

int Regions::Of(sim::Vec2 p) const {
  const int c = map_.NearestFree(map_.CellOf(p));
  return c < 0 ? -1 : label_[c];
}

bool DistanceField::Reachable(int cell) const { return dist_[cell] < kInf; }

std::vector<sim::Vec2> DistanceField::PathTo(int cell) const {
  std::vector<sim::Vec2> path;
  if (!Reachable(cell)) return path;
  for (int c = cell; c >= 0; c = parent_[c]) path.push_back(map_.Center(c));
  std::reverse(path.begin(), path.end());
  return path;
}

sim::Vec2 Lookahead(const GridMap& map, const std::vector<sim::Vec2>& path, sim::Vec2 from,
                    double lookahead) {
  if (path.empty()) return from;
  sim::Vec2 best = path.front();
  for (const sim::Vec2& p : path) {
    if (sim::Norm(p - from) > lookahead) break;
    if (map.LineOfSight(from, p)) best = p;
  }
  // Nothing in sight within reach (start cell behind a corner): the next cell.
  if (sim::Norm(best - from) < 0.5 * map.CellSize() && path.size() > 1) best = path[1];
  return best;
}

}  // namespace coalesce::behaviors
