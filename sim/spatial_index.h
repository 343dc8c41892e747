// Analytic ray casts against the world's bodies and a uniform grid that culls
// them, so that sensing costs grow with what a sensor can reach rather than
// with the number of bodies. Engine-neutral: it reads only BodyState (shape
// and pose), never a physics engine's own ray cast.
//
// Frames and units: world frame, metres; ray directions are unit vectors and
// ray parameters are distances along them.
#ifndef COALESCE_SIM_SPATIAL_INDEX_H_
#define COALESCE_SIM_SPATIAL_INDEX_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "sim/geometry.h"
#include "sim/world.h"

namespace coalesce::sim {

// Axis-aligned bounding box in the world frame.
struct Aabb {
  Vec2 lo;
  Vec2 hi;
};

// The world-frame bounding box of `shape` placed at `pose`.
Aabb ShapeAabb(const Shape& shape, const Pose2& pose);

// The distance along the ray origin + t * dir (|dir| = 1) at which it enters
// `shape` placed at `pose`, for t in [0, max_range]; a negative value when it
// does not. An origin inside the shape gives 0. Boxes and convex polygons use
// a slab / Cyrus-Beck clip in the body frame; circles the quadratic.
double RayCastShape(const Shape& shape, const Pose2& pose, Vec2 origin, Vec2 dir,
                    double max_range);

// Result of a ray cast: `body` indexes the body vector given to Build(), -1
// when nothing was hit within range (then distance == max_range).
struct RayHit {
  int body = -1;
  double distance = 0;  // m along the ray
  Vec2 point;           // world frame; origin + distance * dir
};

// The bodies that rays of length up to `radius` from one origin may meet
// (every other body is farther than `radius` from it), each with a lower
// bound `near` on its distance from the origin, in increasing order of it
// (ties by index). Gathered once by SpatialIndex::GatherNear for the many
// rays a sensor casts from one point; owned by the caller and reused, so a
// sensing tick allocates nothing once the buffer has grown.
struct NearBodies {
  struct Item {
    double near = 0;      // m, at most the distance from origin to any point of the body
    double x = 0, y = 0;  // centre
    double bound = 0;     // bounding radius about the centre, widened as in the grid
    int id = 0;
  };
  Vec2 origin;
  double radius = -1;     // m; < 0: nothing gathered
  int ignore = -1;        // body left out (the sensing robot)
  // With a half plane (slack finite), bodies wholly more than `slack` behind
  // the line through origin normal to the unit `axis` are left out too, and
  // only rays that stay within `slack` behind it use the gathered bodies.
  Vec2 axis;
  double slack = std::numeric_limits<double>::infinity();
  std::vector<Item> items;
  // Scratch of the sort, kept to allocate nothing once grown.
  std::vector<Item> scratch;
  std::vector<int> bin_start;
};

// Scratch for SpatialIndex::FanFirstHits, owned by the caller and reused.
struct RayFan {
  std::vector<std::pair<double, int>> order;  // (pseudo-angle, ray), ascending
  std::vector<double> keys;                   // the pseudo-angles of `order`, then +inf
  std::vector<int> rays;                      // the rays of `order`
  std::vector<Vec2> sorted_local;             // local_dirs of `rays`, in that order
  std::vector<RayHit> hits;                   // by ray
  std::vector<Vec2> dirs;                     // by ray, world frame
  // The ray directions `order`, `keys` and `rays` were sorted for: a
  // device casts the same fan every tick, so the sort is done once.
  std::vector<Vec2> sorted_dirs;
  // bucket_first[b]: the first index into `keys` with key >= b / 16, for
  // b in [0, 64): where a search for a pseudo-angle in [b / 16, (b + 1) / 16)
  // starts.
  std::vector<int> bucket_first;
};

// A snapshot of the bodies' shapes and poses with a uniform grid over their
// bounding boxes. Rebuild it whenever the poses change (once per sensing
// tick). Queries are const and allocate nothing except QueryCircle's output.
class SpatialIndex {
 public:
  // cell_size [m]: grid pitch; about the range of a short sensor or a few
  // robot diameters works well. brute_force: skip the grid and test every
  // body (the reference the grid is checked and benchmarked against).
  explicit SpatialIndex(double cell_size = 2.0, bool brute_force = false);

  // Copies shapes and poses of `bodies` (indices are kept). The grid spans
  // the union of their bounding boxes; its cell count is capped near
  // 4 * bodies + 1024 by coarsening the pitch in sparse worlds.
  void Build(const std::vector<BodyState>& bodies);

  // The nearest body hit by origin + t * dir, t in [0, max_range], skipping
  // the bodies `ignore_a` and `ignore_b` (-1: none). Ties go to the lower
  // body index, so grid and brute force agree exactly.
  RayHit FirstHit(Vec2 origin, Vec2 dir, double max_range, int ignore_a = -1,
                  int ignore_b = -1) const;

  // True when some body other than `ignore_a` and `ignore_b` meets the open
  // segment from `from` to `to` (hits closer than 1e-9 m to `to` do not
  // count, so a point on another body's surface is not occluded by it).
  bool Occluded(Vec2 from, Vec2 to, int ignore_a = -1, int ignore_b = -1) const;

  // Indices, ascending, of the bodies whose bounding box meets the disc of
  // `radius` around `centre` (a superset of the bodies that reach into it).
  void QueryCircle(Vec2 centre, double radius, std::vector<int>* out) const;

  // Indices, ascending, of the bodies whose centre (pose position) lies in
  // the closed disc of `radius` around `centre`: exact, not a superset. The
  // sensors' candidate query; each body sits in one cell of a centre grid,
  // so no duplicates arise.
  void QueryCentres(Vec2 centre, double radius, std::vector<int>* out) const;
  // The same restricted to centres p with Dot(forward, p - centre) >= 0 (the
  // closed half plane ahead of a sensor with axis `forward`); grid cells
  // wholly behind are skipped, which halves the work of a narrow sensor.
  void QueryCentresAhead(Vec2 centre, double radius, Vec2 forward, std::vector<int>* out) const;

  // Fills `out` with the bodies that a ray of length at most `radius` from
  // `origin` may meet, skipping `ignore` (-1: none); with `axis` (unit),
  // only those that reach within `slack` [m] behind the half plane ahead.
  void GatherNear(Vec2 origin, double radius, int ignore, NearBodies* out,
                  const Vec2* axis = nullptr, double slack = 0) const;
  // FirstHit and Occluded from near.origin, ignoring near.ignore and
  // `ignore_b`, tested against the gathered bodies only: the same answers bit
  // for bit, since every body a ray within near.radius can meet is gathered
  // and the order of the tests does not change the nearest hit (ties go to
  // the lower index). A ray longer than near.radius falls back to the grid.
  RayHit FirstHitNear(const NearBodies& near, Vec2 dir, double max_range, int ignore_b = -1) const;
  bool OccludedNear(const NearBodies& near, Vec2 to, int ignore_b = -1) const;
  // FirstHitNear for many rays from near.origin at once (a laser's beams, a
  // sonar's rays): ray k has the direction local_dirs[k] (unit, sensor
  // frame) turned by `heading` (cos, sin of the sensor's heading), and
  // fan->hits[k] is FirstHitNear(near, that direction, max_range) bit for
  // bit. Each gathered body is tested only against the rays within its
  // angular extent (the cone of its bounding circle, widened for rounding),
  // not against every ray: the rays are walked outwards from the body's
  // direction, found on a pseudo-angle, while they stay in the cone.
  void FanFirstHits(const NearBodies& near, Vec2 heading, const std::vector<Vec2>& local_dirs,
                    double max_range, RayFan* fan) const;
  // Largest bounding radius among the bodies found through the centre grid
  // by GatherNear; bodies with a larger one (walls, long obstacles) are
  // tested on their bounding boxes instead.
  double MaxSmallBound() const { return max_small_bound_; }

  int BodyCount() const { return static_cast<int>(entries_.size()); }
  // {std::cos, std::sin} of body `id`'s heading at Build (for the sensors,
  // which would compute the same values again).
  Vec2 HeadingOf(int id) const {
    const Entry& e = entries_[static_cast<std::size_t>(id)];
    return {e.c, e.s};
  }
  bool brute_force() const { return brute_force_; }
  // Grid geometry (for tests and the benchmark's report).
  int CellsX() const { return nx_; }
  int CellsY() const { return ny_; }
  double CellSize() const { return cell_; }

 private:
  // clamp(floor(v), 0, n - 1) for a finite v, without std::floor's library
  // call (x86-64 before SSE4.1 has no rounding instruction): v is clamped
  // to [-1, n] first, which changes nothing after the outer clamp and keeps
  // the conversion in range; truncation, corrected below zero, is the floor.
  static int FloorClamp(double v, int n) {
    v = std::clamp(v, -1.0, static_cast<double>(n));
    const int i = static_cast<int>(v);
    return std::clamp(i - (v < i ? 1 : 0), 0, n - 1);
  }
  // The grid cell column / row holding coordinate x / y, clamped to the grid.
  int CellX(double x) const { return FloorClamp((x - grid_lo_.x) / cell_, nx_); }
  int CellY(double y) const { return FloorClamp((y - grid_lo_.y) / cell_, ny_); }
  // A body prepared for ray tests: pose trig and body-frame geometry cached.
  // Exactly one cache line, aligned: the exact tests of a sensing tick visit
  // entries in no order, and at 10,000 robots each visit was a miss on one
  // or two lines (the bounding box, read only by gathers, is in boxes_).
  struct alignas(64) Entry {
    Vec2 pos;
    double c = 1, s = 0;     // cos and sin of the heading
    Vec2 half;               // box half extents; a circle's radius in half.x
    ShapeKind kind = ShapeKind::kBox;
    int poly_begin = 0;      // into poly_
    int poly_count = 0;
    bool large = false;      // bound > the grid pitch: in large_, not gathered by centre
  };
  static_assert(sizeof(Entry) == 64);

  // What a cell lists per body: the bounding circle beside the index, so the
  // common early rejection reads one contiguous array.
  struct Item {
    double x = 0, y = 0;  // centre
    double bound = 0;     // bounding radius, widened so rounding never rejects a hit
    int id = 0;
  };
  // Exact entry distance in [0, max_t] or -1, for one prepared body.
  double CastExact(const Entry& e, Vec2 origin, Vec2 dir, double max_t) const;
  // Tests the bodies of one cell (or all of them) and keeps the best hit.
  void TestList(const Item* items, int count, Vec2 origin, Vec2 dir, double max_t, int ignore_a,
                int ignore_b, bool any_hit, int* best_body, double* best_t) const;
  // Shared by QueryCentres and QueryCentresAhead; forward == nullptr: no half plane.
  void CentresIn(Vec2 centre, double radius, const Vec2* forward, std::vector<int>* out) const;
  // Orders near->items by (near, id), as GatherNear promises.
  static void SortByNear(NearBodies* near);
  // Tests gathered body `it` on the ray origin + t dir for t in
  // [0, hit->distance] and takes *hit when its hit comes first (nearer, ties
  // to the lower index); true when it did. Shared by FirstHitNear and
  // FanFirstHits.
  bool TestNear(const NearBodies::Item& it, Vec2 origin, Vec2 dir, RayHit* hit) const;
  // Shared by FirstHit and Occluded: any_hit stops at the first hit found.
  void Cast(Vec2 origin, Vec2 dir, double max_t, int ignore_a, int ignore_b, bool any_hit,
            int* best_body, double* best_t) const;

  double requested_cell_;
  bool brute_force_;
  double cell_ = 1;
  Vec2 grid_lo_;
  int nx_ = 0, ny_ = 0;
  std::vector<Entry> entries_;
  std::vector<Aabb> boxes_;         // by body, world frame
  std::vector<Vec2> poly_;          // body-frame polygon vertices, all bodies
  std::vector<Item> all_items_;     // every body, for the brute-force path
  std::vector<int> cell_start_;     // CSR: the bodies of cell k are
  std::vector<Item> cell_items_;    //   cell_items_[cell_start_[k] .. cell_start_[k+1])
  std::vector<int> centre_start_;   // CSR of the centre grid (same cells)
  std::vector<int> centre_bodies_;
  std::vector<int> large_;          // bodies with Entry::large, ascending
  std::vector<Item> small_items_;   // the others by centre cell (CSR with centre_start_'s
  std::vector<int> small_start_;    //   layout), read contiguously by GatherNear
  double max_small_bound_ = 0;
};

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_SPATIAL_INDEX_H_
