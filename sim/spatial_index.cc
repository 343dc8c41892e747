#include "sim/spatial_index.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace coalesce::sim {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// RayFan::bucket_first: 16 buckets per unit of pseudo-angle over [0, 4).
constexpr double kFanBucketsPerUnit = 16;
constexpr int kFanBuckets = 64;

// Ray against a box centred on the origin (body frame): the slab method.
double RayBoxLocal(Vec2 half, Vec2 o, Vec2 d, double max_t) {
  double t_lo = 0, t_hi = max_t;
  const double oo[2] = {o.x, o.y}, dd[2] = {d.x, d.y}, hh[2] = {half.x, half.y};
  for (int i = 0; i < 2; ++i) {
    if (dd[i] == 0) {
      if (oo[i] < -hh[i] || oo[i] > hh[i]) return -1;
      continue;
    }
    // One division per axis: this is the innermost test of every ray.
    const double inv = 1.0 / dd[i];
    double t1 = (-hh[i] - oo[i]) * inv;
    double t2 = (hh[i] - oo[i]) * inv;
    if (t1 > t2) std::swap(t1, t2);
    t_lo = std::max(t_lo, t1);
    t_hi = std::min(t_hi, t2);
    if (t_lo > t_hi) return -1;
  }
  return t_lo;
}

// Ray against a convex counter-clockwise polygon (body frame): Cyrus-Beck
// clipping of the parameter interval by each edge's half plane.
double RayPolygonLocal(const Vec2* v, int n, Vec2 o, Vec2 d, double max_t) {
  if (n < 3) return -1;
  double t_lo = 0, t_hi = max_t;
  for (int i = 0; i < n; ++i) {
    const Vec2 a = v[i], b = v[(i + 1) % n];
    const Vec2 normal{b.y - a.y, a.x - b.x};  // outward for CCW order
    const double num = Dot(normal, a - o);    // inside: t * den <= num
    const double den = Dot(normal, d);
    if (den == 0) {
      if (num < 0) return -1;
      continue;
    }
    const double t = num / den;
    if (den < 0) {
      t_lo = std::max(t_lo, t);
    } else {
      t_hi = std::min(t_hi, t);
    }
    if (t_lo > t_hi) return -1;
  }
  return t_lo;
}

double RayCircle(Vec2 centre, double r, Vec2 o, Vec2 d, double max_t) {
  const Vec2 m = o - centre;
  const double c = Dot(m, m) - r * r;
  if (c <= 0) return 0;  // origin inside
  const double b = Dot(m, d);
  if (b > 0) return -1;  // outside and pointing away
  const double disc = b * b - c;
  if (disc < 0) return -1;
  const double t = -b - std::sqrt(disc);
  return t <= max_t ? std::max(t, 0.0) : -1;
}

inline Vec2 ToLocal(Vec2 p, Vec2 pos, double c, double s) {
  const Vec2 q = p - pos;
  return {c * q.x + s * q.y, -s * q.x + c * q.y};
}
inline Vec2 RotateToLocal(Vec2 d, double c, double s) {
  return {c * d.x + s * d.y, -s * d.x + c * d.y};
}

// The bounding-circle rejection of TestList, for a ray origin + t dir with t
// in [0, limit]: false when the body cannot be hit.
inline bool MayHit(double x, double y, double bound, Vec2 origin, Vec2 dir, double limit) {
  const double mx = x - origin.x, my = y - origin.y;
  const double tc = mx * dir.x + my * dir.y;
  if (tc + bound < 0 || tc - bound > limit) return false;
  return mx * mx + my * my - tc * tc <= bound * bound;
}

// Whether a hit at `t` on body `id` comes before the best so far (none
// while best_body < 0): nearer, or as near on a lower index, so that every
// order of testing finds the same hit.
inline bool Precedes(double t, int id, int best_body, double best_t) {
  return best_body < 0 || t < best_t || (t == best_t && id < best_body);
}

// A monotonic stand-in for the angle of v (not zero) measured
// counterclockwise from the direction (-1, 0), in [0, 4): cheaper than
// atan2 and enough to order directions.
inline double PseudoAngle(double x, double y) {
  // The diamond angle of -v, which starts at (-1, 0) for v.
  const double px = -x, py = -y;
  if (py >= 0) return px >= 0 ? py / (px + py) : 1 - px / (-px + py);
  return px < 0 ? 2 - py / (-px - py) : 3 + px / (px - py);
}

// Distance from p to the box (0 inside).
double AabbDistance(const Aabb& b, Vec2 p) {
  const double dx = std::max({b.lo.x - p.x, 0.0, p.x - b.hi.x});
  const double dy = std::max({b.lo.y - p.y, 0.0, p.y - b.hi.y});
  return std::sqrt(dx * dx + dy * dy);
}

bool AabbMeetsDisc(const Aabb& b, Vec2 centre, double r) {
  const double dx = std::max({b.lo.x - centre.x, 0.0, centre.x - b.hi.x});
  const double dy = std::max({b.lo.y - centre.y, 0.0, centre.y - b.hi.y});
  return dx * dx + dy * dy <= r * r;
}

}  // namespace

Aabb ShapeAabb(const Shape& shape, const Pose2& pose) {
  const Vec2 p{pose.x, pose.y};
  switch (shape.kind) {
    case ShapeKind::kCircle:
      return {{p.x - shape.radius, p.y - shape.radius}, {p.x + shape.radius, p.y + shape.radius}};
    case ShapeKind::kBox: {
      const double c = std::fabs(std::cos(pose.theta)), s = std::fabs(std::sin(pose.theta));
      const double ex = c * shape.half_extents.x + s * shape.half_extents.y;
      const double ey = s * shape.half_extents.x + c * shape.half_extents.y;
      return {{p.x - ex, p.y - ey}, {p.x + ex, p.y + ey}};
    }
    case ShapeKind::kPolygon: {
      if (shape.vertices.empty()) return {p, p};
      Aabb box{{kInf, kInf}, {-kInf, -kInf}};
      for (const Vec2& v : shape.vertices) {
        const Vec2 w = ToWorld(pose, v);
        box.lo.x = std::min(box.lo.x, w.x);
        box.lo.y = std::min(box.lo.y, w.y);
        box.hi.x = std::max(box.hi.x, w.x);
        box.hi.y = std::max(box.hi.y, w.y);
      }
      return box;
    }
  }
  return {p, p};
}

double RayCastShape(const Shape& shape, const Pose2& pose, Vec2 origin, Vec2 dir,
                    double max_range) {
  const Vec2 pos{pose.x, pose.y};
  if (shape.kind == ShapeKind::kCircle) return RayCircle(pos, shape.radius, origin, dir, max_range);
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  const Vec2 o = ToLocal(origin, pos, c, s), d = RotateToLocal(dir, c, s);
  if (shape.kind == ShapeKind::kBox) return RayBoxLocal(shape.half_extents, o, d, max_range);
  return RayPolygonLocal(shape.vertices.data(), static_cast<int>(shape.vertices.size()), o, d,
                         max_range);
}

SpatialIndex::SpatialIndex(double cell_size, bool brute_force)
    : requested_cell_(cell_size > 0 ? cell_size : 1.0), brute_force_(brute_force) {}

void SpatialIndex::Build(const std::vector<BodyState>& bodies) {
  const int n = static_cast<int>(bodies.size());
  entries_.assign(n, Entry{});
  boxes_.resize(n);
  poly_.clear();
  all_items_.resize(n);
  Aabb world{{kInf, kInf}, {-kInf, -kInf}};
  for (int i = 0; i < n; ++i) {
    const BodyState& b = bodies[i];
    Entry& e = entries_[i];
    double bound = 0;  // radius of a bounding circle about pos
    e.kind = b.shape.kind;
    e.pos = {b.pose.x, b.pose.y};
    e.c = std::cos(b.pose.theta);
    e.s = std::sin(b.pose.theta);
    switch (b.shape.kind) {
      case ShapeKind::kCircle:
        e.half = {b.shape.radius, 0};
        bound = b.shape.radius;
        break;
      case ShapeKind::kBox:
        e.half = b.shape.half_extents;
        bound = Norm(b.shape.half_extents);
        break;
      case ShapeKind::kPolygon:
        e.poly_begin = static_cast<int>(poly_.size());
        e.poly_count = static_cast<int>(b.shape.vertices.size());
        for (const Vec2& v : b.shape.vertices) {
          poly_.push_back(v);
          bound = std::max(bound, Norm(v));
        }
        break;
    }
    const Aabb& box = boxes_[i] = ShapeAabb(b.shape, b.pose);
    all_items_[i] = {e.pos.x, e.pos.y, bound * (1 + 1e-9) + 1e-12, i};
    e.large = bound > requested_cell_;
    world.lo.x = std::min(world.lo.x, box.lo.x);
    world.lo.y = std::min(world.lo.y, box.lo.y);
    world.hi.x = std::max(world.hi.x, box.hi.x);
    world.hi.y = std::max(world.hi.y, box.hi.y);
  }
  cell_start_.clear();
  cell_items_.clear();
  centre_start_.clear();
  centre_bodies_.clear();
  large_.clear();
  small_items_.clear();
  small_start_.clear();
  max_small_bound_ = 0;
  nx_ = ny_ = 0;
  // Bodies much larger than a cell would make a gather by centres scan a
  // wide square; they are few (walls, long obstacles) and listed apart.
  for (int i = 0; i < n; ++i) {
    if (entries_[i].large) {
      large_.push_back(i);
    } else {
      max_small_bound_ = std::max(max_small_bound_, all_items_[i].bound);
    }
  }
  if (brute_force_ || n == 0) return;

  grid_lo_ = world.lo;
  const double w = std::max(world.hi.x - world.lo.x, 1e-9);
  const double h = std::max(world.hi.y - world.lo.y, 1e-9);
  cell_ = requested_cell_;
  const double cap = 4.0 * n + 1024.0;
  const double cells = std::ceil(w / cell_) * std::ceil(h / cell_);
  if (cells > cap) cell_ *= std::sqrt(cells / cap) * 1.0001;
  nx_ = std::max(1, static_cast<int>(std::ceil(w / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(h / cell_)));

  auto cell_x = [&](double x) { return CellX(x); };
  auto cell_y = [&](double y) { return CellY(y); };
  // Two passes (count, then fill) give a compact cell -> bodies table with
  // bodies in ascending order within each cell.
  cell_start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
  for (const Aabb& box : boxes_) {
    const int ix0 = cell_x(box.lo.x), ix1 = cell_x(box.hi.x);
    const int iy0 = cell_y(box.lo.y), iy1 = cell_y(box.hi.y);
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix) ++cell_start_[static_cast<std::size_t>(iy) * nx_ + ix + 1];
  }
  for (std::size_t k = 1; k < cell_start_.size(); ++k) cell_start_[k] += cell_start_[k - 1];
  cell_items_.resize(cell_start_.back());
  std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (int i = 0; i < n; ++i) {
    const Aabb& box = boxes_[i];
    const int ix0 = cell_x(box.lo.x), ix1 = cell_x(box.hi.x);
    const int iy0 = cell_y(box.lo.y), iy1 = cell_y(box.hi.y);
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix)
        cell_items_[fill[static_cast<std::size_t>(iy) * nx_ + ix]++] = all_items_[i];
  }
  centre_start_.assign(cell_start_.size(), 0);
  for (const Entry& e : entries_)
    ++centre_start_[static_cast<std::size_t>(cell_y(e.pos.y)) * nx_ + cell_x(e.pos.x) + 1];
  for (std::size_t k = 1; k < centre_start_.size(); ++k) centre_start_[k] += centre_start_[k - 1];
  centre_bodies_.resize(n);
  fill.assign(centre_start_.begin(), centre_start_.end() - 1);
  for (int i = 0; i < n; ++i) {
    const Entry& e = entries_[i];
    centre_bodies_[fill[static_cast<std::size_t>(cell_y(e.pos.y)) * nx_ + cell_x(e.pos.x)]++] = i;
  }
  small_start_.assign(cell_start_.size(), 0);
  small_items_.clear();
  for (std::size_t k = 0; k + 1 < centre_start_.size(); ++k) {
    for (int j = centre_start_[k]; j < centre_start_[k + 1]; ++j)
      if (!entries_[centre_bodies_[j]].large) small_items_.push_back(all_items_[centre_bodies_[j]]);
    small_start_[k + 1] = static_cast<int>(small_items_.size());
  }
}

double SpatialIndex::CastExact(const Entry& e, Vec2 origin, Vec2 dir, double max_t) const {
  if (e.kind == ShapeKind::kCircle) return RayCircle(e.pos, e.half.x, origin, dir, max_t);
  const Vec2 o = ToLocal(origin, e.pos, e.c, e.s), d = RotateToLocal(dir, e.c, e.s);
  if (e.kind == ShapeKind::kBox) return RayBoxLocal(e.half, o, d, max_t);
  return RayPolygonLocal(poly_.data() + e.poly_begin, e.poly_count, o, d, max_t);
}

void SpatialIndex::TestList(const Item* items, int count, Vec2 origin, Vec2 dir, double max_t,
                            int ignore_a, int ignore_b, bool any_hit, int* best_body,
                            double* best_t) const {
  for (int k = 0; k < count; ++k) {
    const Item& item = items[k];
    if (item.id == ignore_a || item.id == ignore_b) continue;
    const double limit = *best_body >= 0 ? *best_t : max_t;
    // Cheap rejection by the bounding circle before the exact test.
    if (!MayHit(item.x, item.y, item.bound, origin, dir, limit)) continue;
    const double t = CastExact(entries_[item.id], origin, dir, limit);
    if (t < 0) continue;
    if (Precedes(t, item.id, *best_body, *best_t)) {
      *best_body = item.id;
      *best_t = t;
      if (any_hit) return;
    }
  }
}

void SpatialIndex::Cast(Vec2 origin, Vec2 dir, double max_t, int ignore_a, int ignore_b,
                        bool any_hit, int* best_body, double* best_t) const {
  *best_body = -1;
  *best_t = max_t;
  if (entries_.empty() || !(max_t >= 0)) return;
  if (brute_force_) {
    TestList(all_items_.data(), static_cast<int>(all_items_.size()), origin, dir, max_t, ignore_a,
             ignore_b, any_hit, best_body, best_t);
    return;
  }
  // Clip the ray to the grid rectangle, then walk the cells it crosses in
  // order (Amanatides and Woo); a hit inside the current cell ends the walk,
  // since every body reaching a later cell's part of the ray is farther.
  const Vec2 hi{grid_lo_.x + nx_ * cell_, grid_lo_.y + ny_ * cell_};
  const double inv_x = dir.x != 0 ? 1.0 / dir.x : 0.0, inv_y = dir.y != 0 ? 1.0 / dir.y : 0.0;
  double t0 = 0, t1 = max_t;
  const double oo[2] = {origin.x, origin.y}, dd[2] = {dir.x, dir.y}, inv[2] = {inv_x, inv_y};
  const double lo_b[2] = {grid_lo_.x, grid_lo_.y}, hi_b[2] = {hi.x, hi.y};
  for (int i = 0; i < 2; ++i) {
    if (dd[i] == 0) {
      if (oo[i] < lo_b[i] || oo[i] > hi_b[i]) return;
      continue;
    }
    double a = (lo_b[i] - oo[i]) * inv[i], b = (hi_b[i] - oo[i]) * inv[i];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  if (t0 > t1) return;
  const Vec2 p = origin + t0 * dir;
  int ix = CellX(p.x);
  int iy = CellY(p.y);
  const int step_x = dir.x > 0 ? 1 : (dir.x < 0 ? -1 : 0);
  const int step_y = dir.y > 0 ? 1 : (dir.y < 0 ? -1 : 0);
  double t_max_x = kInf, t_max_y = kInf, t_delta_x = kInf, t_delta_y = kInf;
  if (step_x != 0) {
    const double edge = grid_lo_.x + (ix + (step_x > 0 ? 1 : 0)) * cell_;
    t_max_x = (edge - origin.x) * inv_x;
    t_delta_x = cell_ * std::fabs(inv_x);
  }
  if (step_y != 0) {
    const double edge = grid_lo_.y + (iy + (step_y > 0 ? 1 : 0)) * cell_;
    t_max_y = (edge - origin.y) * inv_y;
    t_delta_y = cell_ * std::fabs(inv_y);
  }
  for (;;) {
    const std::size_t k = static_cast<std::size_t>(iy) * nx_ + ix;
    TestList(cell_items_.data() + cell_start_[k], cell_start_[k + 1] - cell_start_[k], origin,
             dir, max_t, ignore_a, ignore_b, any_hit, best_body, best_t);
    if (any_hit && *best_body >= 0) return;
    const double t_exit = std::min(t_max_x, t_max_y);
    // Strictly less: a tie on the cell boundary may belong to a lower index
    // listed only in the next cell.
    if (*best_body >= 0 && *best_t < t_exit) return;
    if (t_exit > t1) return;
    if (t_max_x < t_max_y) {
      ix += step_x;
      t_max_x += t_delta_x;
    } else {
      iy += step_y;
      t_max_y += t_delta_y;
    }
    if (ix < 0 || ix >= nx_ || iy < 0 || iy >= ny_) return;
  }
}

RayHit SpatialIndex::FirstHit(Vec2 origin, Vec2 dir, double max_range, int ignore_a,
                              int ignore_b) const {
  RayHit hit;
  Cast(origin, dir, max_range, ignore_a, ignore_b, false, &hit.body, &hit.distance);
  hit.point = origin + hit.distance * dir;
  return hit;
}

bool SpatialIndex::Occluded(Vec2 from, Vec2 to, int ignore_a, int ignore_b) const {
  const Vec2 delta = to - from;
  const double dist = Norm(delta);
  const double max_t = dist - 1e-9;
  if (max_t <= 0) return false;
  int body;
  double t;
  Cast(from, (1.0 / dist) * delta, max_t, ignore_a, ignore_b, true, &body, &t);
  return body >= 0;
}

void SpatialIndex::GatherNear(Vec2 origin, double radius, int ignore, NearBodies* out,
                             const Vec2* axis, double slack) const {
  out->origin = origin;
  out->radius = radius;
  out->ignore = ignore;
  out->axis = axis != nullptr ? *axis : Vec2{};
  out->slack = axis != nullptr ? slack : kInf;
  out->items.clear();
  if (entries_.empty() || !(radius >= 0)) return;
  // A lower bound on the distance of any point of the body: its bounding
  // circle's for small bodies, its bounding box's for large ones (a long wall
  // has a huge circle); 1e-9 m less so rounding never makes it exceed the
  // distance an exact test finds.
  auto consider = [&](const Item& it, bool large) {
    const int id = it.id;
    if (id == ignore) return;
    const double mx = it.x - origin.x, my = it.y - origin.y;
    double near;
    if (large) {
      near = AabbDistance(boxes_[id], origin) - 1e-9;
    } else {
      // A point of the body that a ray reaches lies within bound of the
      // centre; 1e-9 m spare for rounding.
      if (axis != nullptr && axis->x * mx + axis->y * my < -(it.bound + slack + 1e-9)) return;
      const double reach = radius + it.bound;
      const double d2 = mx * mx + my * my;
      if (d2 > reach * reach * (1 + 1e-12)) return;
      near = std::sqrt(d2) - it.bound;
    }
    if (near <= radius) out->items.push_back({near, it.x, it.y, it.bound, id});
  };
  if (brute_force_) {
    for (int i = 0; i < static_cast<int>(entries_.size()); ++i)
      consider(all_items_[i], entries_[i].large);
  } else {
    for (int id : large_) consider(all_items_[id], true);
    // A small body within reach has its centre within radius + its bound,
    // hence in a centre cell of this square (floor and clamp are monotonic).
    const double reach = radius + max_small_bound_;
    const int ix0 = CellX(origin.x - reach), ix1 = CellX(origin.x + reach);
    const int iy0 = CellY(origin.y - reach), iy1 = CellY(origin.y + reach);
    // With a half plane, a centre is kept only when Dot(axis, c) >= limit,
    // limit below the bound every item is tested against; cells of a row
    // wholly behind that line hold none and are not read. The test is linear
    // in x along a row, so the cells kept are one run; one spare cell at the
    // end of it and 1e-6 m on the limit cover the rounding of cell
    // assignment and of this arithmetic, so no item the test would keep is
    // skipped (the items gathered are the same, in the same order).
    const double limit =
        axis != nullptr ? Dot(*axis, origin) - (max_small_bound_ + slack + 1e-6) : 0;
    for (int iy = iy0; iy <= iy1; ++iy) {
      const std::size_t row = static_cast<std::size_t>(iy) * nx_;
      int ia = ix0, ib = ix1;
      if (axis != nullptr && std::isfinite(limit)) {
        const double y_lo = grid_lo_.y + iy * cell_;
        const double y_ext = axis->y > 0 ? y_lo + cell_ : y_lo;  // the row's best y
        const double rest = limit - axis->y * y_ext;  // needed of axis->x * x
        if (std::fabs(axis->x) >= 1e-3) {
          const double x = rest / axis->x;  // the line's crossing of the row
          const double k = std::clamp((x - grid_lo_.x) / cell_, ix0 - 2.0, ix1 + 2.0);
          // floor(k), k being in int range.
          const int fk = static_cast<int>(k) - (k < static_cast<int>(k) ? 1 : 0);
          if (axis->x > 0) {
            ia = std::max(ix0, fk - 1);
          } else {
            ib = std::min(ix1, fk + 1);
          }
        } else {
          // Nearly parallel to the rows: the whole row or none of it.
          const double x_ext = axis->x > 0 ? grid_lo_.x + (ix1 + 1) * cell_
                                           : grid_lo_.x + ix0 * cell_;
          if (axis->x * x_ext < rest - 1e-6) continue;
        }
      }
      if (ia > ib) continue;
      for (int j = small_start_[row + ia]; j < small_start_[row + ib + 1]; ++j)
        consider(small_items_[j], false);
    }
  }
  // The exact tests that follow (a laser's fan, lines of sight) read the
  // entries of these bodies, scattered over the index: asked for all at
  // once, their cache misses overlap each other and the sort, instead of
  // stalling one test after another (at 10,000 robots most are misses).
  for (const NearBodies::Item& it : out->items)
    __builtin_prefetch(&entries_[static_cast<std::size_t>(it.id)]);
  SortByNear(out);
}

void SpatialIndex::SortByNear(NearBodies* near) {
  // std::sort's order, (near, id) ascending, in linear time: a counting sort
  // into about one bin per item over [0, radius], then an insertion sort
  // that only has to order the few items inside each bin. The bin is a
  // monotonic function of near (clamp, scale, truncate), so bins never
  // interleave and equal nears share a bin.
  std::vector<NearBodies::Item>& items = near->items;
  const int n = static_cast<int>(items.size());
  auto before = [](const NearBodies::Item& a, const NearBodies::Item& b) {
    return a.near != b.near ? a.near < b.near : a.id < b.id;
  };
  if (n > 16 && near->radius > 0) {
    const int bins = std::min(n, 1024);
    const double per_metre = bins / near->radius;
    std::vector<int>& start = near->bin_start;
    start.assign(static_cast<std::size_t>(bins) + 1, 0);
    auto bin = [&](double v) {
      return std::min(static_cast<int>(std::max(v, 0.0) * per_metre), bins - 1);
    };
    for (const NearBodies::Item& it : items) ++start[static_cast<std::size_t>(bin(it.near)) + 1];
    for (int b = 0; b < bins; ++b)
      start[static_cast<std::size_t>(b) + 1] += start[static_cast<std::size_t>(b)];
    std::vector<NearBodies::Item>& sorted = near->scratch;
    sorted.resize(items.size());
    for (const NearBodies::Item& it : items)
      sorted[static_cast<std::size_t>(start[static_cast<std::size_t>(bin(it.near))]++)] = it;
    items.swap(sorted);
  }
  for (int i = 1; i < n; ++i) {
    const NearBodies::Item it = items[static_cast<std::size_t>(i)];
    int j = i;
    for (; j > 0 && before(it, items[static_cast<std::size_t>(j) - 1]); --j)
      items[static_cast<std::size_t>(j)] = items[static_cast<std::size_t>(j) - 1];
    items[static_cast<std::size_t>(j)] = it;
  }
}

RayHit SpatialIndex::FirstHitNear(const NearBodies& near, Vec2 dir, double max_range,
                                  int ignore_b) const {
  if (!(max_range >= 0 && max_range <= near.radius) ||
      max_range * std::min(0.0, Dot(near.axis, dir)) < -near.slack)
    return FirstHit(near.origin, dir, max_range, near.ignore, ignore_b);
  const Vec2 origin = near.origin;
  RayHit hit;
  hit.distance = max_range;
  for (const NearBodies::Item& it : near.items) {
    // Sorted by near: nothing later can be hit before the best so far.
    if (it.near > hit.distance) break;
    if (it.id != ignore_b) TestNear(it, origin, dir, &hit);
  }
  hit.point = origin + hit.distance * dir;
  return hit;
}

bool SpatialIndex::TestNear(const NearBodies::Item& it, Vec2 origin, Vec2 dir, RayHit* hit) const {
  if (it.near > hit->distance) return false;
  if (!MayHit(it.x, it.y, it.bound, origin, dir, hit->distance)) return false;
  const double t = CastExact(entries_[it.id], origin, dir, hit->distance);
  if (t < 0 || !Precedes(t, it.id, hit->body, hit->distance)) return false;
  hit->body = it.id;
  hit->distance = t;
  return true;
}

void SpatialIndex::FanFirstHits(const NearBodies& near, Vec2 heading,
                                const std::vector<Vec2>& local_dirs, double max_range,
                                RayFan* fan) const {
  const int count = static_cast<int>(local_dirs.size());
  const Vec2 origin = near.origin;
  // The expression a caller turning one direction uses, so the rays are the
  // same bits as FirstHitNear's.
  auto world_dir = [&](int k) {
    const Vec2 l = local_dirs[static_cast<std::size_t>(k)];
    return Vec2{heading.x * l.x - heading.y * l.y, heading.y * l.x + heading.x * l.y};
  };
  std::vector<RayHit>& hits = fan->hits;
  hits.assign(static_cast<std::size_t>(count), RayHit{});
  // Turned once per fan, not per body tested.
  std::vector<Vec2>& dirs = fan->dirs;
  dirs.clear();
  for (int k = 0; k < count; ++k) dirs.push_back(world_dir(k));
  bool fits = count > 1 && max_range >= 0 && max_range <= near.radius;
  for (int k = 0; fits && k < count; ++k)
    fits = !(max_range * std::min(0.0, Dot(near.axis, dirs[static_cast<std::size_t>(k)])) <
             -near.slack);
  if (!fits) {
    for (int k = 0; k < count; ++k)
      hits[static_cast<std::size_t>(k)] =
          FirstHitNear(near, dirs[static_cast<std::size_t>(k)], max_range);
    return;
  }
  std::vector<double>& keys = fan->keys;
  std::vector<int>& rays = fan->rays;
  // Compared bit for bit, so a cached order is the one sorting would give.
  if (fan->sorted_dirs.size() != local_dirs.size() ||
      std::memcmp(fan->sorted_dirs.data(), local_dirs.data(), local_dirs.size() * sizeof(Vec2)) !=
          0) {
    std::vector<std::pair<double, int>>& order = fan->order;
    order.clear();
    for (int k = 0; k < count; ++k) {
      const Vec2 l = local_dirs[static_cast<std::size_t>(k)];
      order.emplace_back(PseudoAngle(l.x, l.y), k);
    }
    std::sort(order.begin(), order.end());
    keys.clear();
    rays.clear();
    fan->sorted_local.clear();
    for (const auto& [key, ray] : order) {
      keys.push_back(key);
      rays.push_back(ray);
      fan->sorted_local.push_back(local_dirs[static_cast<std::size_t>(ray)]);
    }
    fan->sorted_dirs = local_dirs;
    fan->bucket_first.assign(kFanBuckets, 0);
    for (int b = 0; b < kFanBuckets; ++b)
      fan->bucket_first[static_cast<std::size_t>(b)] = static_cast<int>(
          std::lower_bound(keys.begin(), keys.end(), b / kFanBucketsPerUnit) - keys.begin());
    // A sentinel above every pseudo-angle ends the bucket scans.
    keys.push_back(kInf);
  }
  const std::vector<int>& bucket_first = fan->bucket_first;
  // The bucket of a pseudo-angle x in [0, 4): x * 16 is exact (a power of
  // two), so the bucket's start b / 16 <= x and every key before
  // bucket_first[b] is < x; a short scan from there gives std::lower_bound's
  // answer exactly.
  // Truncation is the floor here, x being >= 0.
  auto bucket = [&](double x) {
    const int f = static_cast<int>(x * kFanBucketsPerUnit);
    return bucket_first[static_cast<std::size_t>(std::min(f, kFanBuckets - 1))];
  };
  for (RayHit& h : hits) h.distance = max_range;
  double worst = max_range;  // the largest best distance over the rays
  auto test = [&](const NearBodies::Item& it, int k, bool* changed) {
    RayHit& h = hits[static_cast<std::size_t>(k)];
    const double before = h.distance;
    // Only a ray that held the largest distance can lower it.
    if (TestNear(it, origin, dirs[static_cast<std::size_t>(k)], &h) && before == worst)
      *changed = true;
  };
  // The first sorted ray with key >= lo.
  auto first_from = [&](double lo) -> int {
    // A bucket mostly holds at most one ray: its step is taken without a
    // branch, the loop is for denser fans.
    int j = bucket(lo);
    j += keys[static_cast<std::size_t>(j)] < lo ? 1 : 0;
    while (keys[static_cast<std::size_t>(j)] < lo) ++j;
    return j;
  };
  const std::vector<Vec2>& sorted_local = fan->sorted_local;
  for (const NearBodies::Item& it : near.items) {
    // Sorted by near: a body no nearer than every ray's best hit changes nothing.
    if (it.near > worst) break;
    const double mx = it.x - origin.x, my = it.y - origin.y;
    // The centre in the sensor frame.
    const double lx = heading.x * mx + heading.y * my, ly = heading.x * my - heading.y * mx;
    const double d2 = lx * lx + ly * ly, b2 = it.bound * it.bound;
    bool changed = false;
    if (d2 <= b2 * (1 + 1e-9)) {
      // The origin is inside (or on) the bounding circle: any ray may meet it.
      for (int k = 0; k < count; ++k) test(it, k, &changed);
    } else {
      // With the origin outside the circle, a ray meets it only within the
      // cone of its tangents (half-angle under 90 degrees): ahead of the
      // origin (lx, ly dotted with the ray > 0) and passing within the bound
      // of the centre. Widened by 1e-6 of b^2, far beyond the rounding of
      // this frame against MayHit's world frame, so no ray MayHit accepts is
      // left out. Going round the sorted rays from the centre's direction,
      // the angle from it grows until the opposite direction, so each side's
      // rays in the cone are a run that starts at the centre.
      const double limit = b2 * (1 + 1e-6);
      auto in_cone = [&](int j) {
        const Vec2 l = sorted_local[static_cast<std::size_t>(j)];
        const double along = l.x * lx + l.y * ly, across = l.x * ly - l.y * lx;
        return along > 0 && across * across <= limit;
      };
      const int j0 = first_from(PseudoAngle(lx, ly));
      int walked = 0;
      for (int j = j0 == count ? 0 : j0; walked < count && in_cone(j); j = j + 1 == count ? 0 : j + 1) {
        test(it, rays[static_cast<std::size_t>(j)], &changed);
        ++walked;
      }
      for (int j = j0 == 0 ? count - 1 : j0 - 1; walked < count && in_cone(j);
           j = j == 0 ? count - 1 : j - 1) {
        test(it, rays[static_cast<std::size_t>(j)], &changed);
        ++walked;
      }
    }
    if (changed) {
      worst = 0;
      for (const RayHit& h : hits) worst = std::max(worst, h.distance);
    }
  }
  for (int k = 0; k < count; ++k) {
    RayHit& h = hits[static_cast<std::size_t>(k)];
    h.point = origin + h.distance * dirs[static_cast<std::size_t>(k)];
  }
}

bool SpatialIndex::OccludedNear(const NearBodies& near, Vec2 to, int ignore_b) const {
  const Vec2 delta = to - near.origin;
  const double dist = Norm(delta);
  const double max_t = dist - 1e-9;
  if (max_t <= 0) return false;
  if (!(max_t <= near.radius) || Dot(near.axis, delta) < -near.slack)
    return Occluded(near.origin, to, near.ignore, ignore_b);
  const Vec2 dir = (1.0 / dist) * delta;
  for (const NearBodies::Item& it : near.items) {
    if (it.near > max_t) break;
    if (it.id == ignore_b) continue;
    if (!MayHit(it.x, it.y, it.bound, near.origin, dir, max_t)) continue;
    if (CastExact(entries_[it.id], near.origin, dir, max_t) >= 0) return true;
  }
  return false;
}

void SpatialIndex::QueryCircle(Vec2 centre, double radius, std::vector<int>* out) const {
  out->clear();
  if (entries_.empty()) return;
  if (brute_force_) {
    for (int i = 0; i < static_cast<int>(entries_.size()); ++i)
      if (AabbMeetsDisc(boxes_[i], centre, radius)) out->push_back(i);
    return;
  }
  const int ix0 = CellX(centre.x - radius), ix1 = CellX(centre.x + radius);
  const int iy0 = CellY(centre.y - radius), iy1 = CellY(centre.y + radius);
  for (int iy = iy0; iy <= iy1; ++iy)
    for (int ix = ix0; ix <= ix1; ++ix) {
      const std::size_t k = static_cast<std::size_t>(iy) * nx_ + ix;
      for (int j = cell_start_[k]; j < cell_start_[k + 1]; ++j) {
        const int id = cell_items_[j].id;
        if (AabbMeetsDisc(boxes_[id], centre, radius)) out->push_back(id);
      }
    }
  std::sort(out->begin(), out->end());
  out->erase(std::unique(out->begin(), out->end()), out->end());
}

void SpatialIndex::QueryCentres(Vec2 centre, double radius, std::vector<int>* out) const {
  CentresIn(centre, radius, nullptr, out);
}

void SpatialIndex::QueryCentresAhead(Vec2 centre, double radius, Vec2 forward,
                                     std::vector<int>* out) const {
  CentresIn(centre, radius, &forward, out);
}

void SpatialIndex::CentresIn(Vec2 centre, double radius, const Vec2* forward,
                             std::vector<int>* out) const {
  out->clear();
  if (entries_.empty()) return;
  const double r2 = radius * radius;
  auto inside = [&](int id) {
    const Vec2 d = entries_[id].pos - centre;
    return Dot(d, d) <= r2 && (forward == nullptr || Dot(*forward, d) >= 0);
  };
  if (brute_force_) {
    for (int i = 0; i < static_cast<int>(entries_.size()); ++i)
      if (inside(i)) out->push_back(i);
    return;
  }
  // Cell rectangles are widened by a hair so that rounding in floor() never
  // skips a cell whose centre lies on its edge.
  const double eps = 1e-9 * (1 + cell_);
  const int ix0 = CellX(centre.x - radius), ix1 = CellX(centre.x + radius);
  const int iy0 = CellY(centre.y - radius), iy1 = CellY(centre.y + radius);
  for (int iy = iy0; iy <= iy1; ++iy) {
    const double y0 = grid_lo_.y + iy * cell_ - eps, y1 = y0 + cell_ + 2 * eps;
    for (int ix = ix0; ix <= ix1; ++ix) {
      const double x0 = grid_lo_.x + ix * cell_ - eps, x1 = x0 + cell_ + 2 * eps;
      // Skip cells that miss the disc or lie wholly behind the half plane.
      // Border cells may hold centres clamped in from the rectangle's edge,
      // so they are always scanned.
      const bool border = ix == 0 || iy == 0 || ix == nx_ - 1 || iy == ny_ - 1;
      if (!border) {
        const double dx = std::max({x0 - centre.x, 0.0, centre.x - x1});
        const double dy = std::max({y0 - centre.y, 0.0, centre.y - y1});
        if (dx * dx + dy * dy > r2) continue;
        if (forward != nullptr) {
          const double ahead = std::max(forward->x * (x0 - centre.x), forward->x * (x1 - centre.x)) +
                               std::max(forward->y * (y0 - centre.y), forward->y * (y1 - centre.y));
          if (ahead < 0) continue;
        }
      }
      const std::size_t k = static_cast<std::size_t>(iy) * nx_ + ix;
      for (int j = centre_start_[k]; j < centre_start_[k + 1]; ++j)
        if (inside(centre_bodies_[j])) out->push_back(centre_bodies_[j]);
    }
  }
  std::sort(out->begin(), out->end());
}

}  // namespace coalesce::sim
