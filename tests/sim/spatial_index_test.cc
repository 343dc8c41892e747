#include "sim/spatial_index.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim/rng.h"
#include "tests/sim/shapes.h"

namespace coalesce::sim {
namespace {

using test::Box;
using test::Circle;

Shape Polygon(std::vector<Vec2> v) {
  Shape s;
  s.kind = ShapeKind::kPolygon;
  s.vertices = std::move(v);
  return s;
}
Shape Hexagon(double r) {
  std::vector<Vec2> v;
  for (int k = 0; k < 6; ++k) v.push_back({r * std::cos(k * M_PI / 3), r * std::sin(k * M_PI / 3)});
  return Polygon(v);
}
BodyState Body(Shape shape, Pose2 pose, BodyKind kind = BodyKind::kObstacle) {
  BodyState b;
  b.kind = kind;
  b.shape = std::move(shape);
  b.pose = pose;
  return b;
}
Vec2 Dir(double angle) { return {std::cos(angle), std::sin(angle)}; }

TEST(RayCast, CircleHeadOnAndOffset) {
  EXPECT_NEAR(RayCastShape(Circle(1), {5, 0, 0}, {0, 0}, {1, 0}, 10), 4.0, 1e-12);
  // Offset by 0.6: enters at x = 5 - sqrt(1 - 0.36) = 4.2.
  EXPECT_NEAR(RayCastShape(Circle(1), {5, 0.6, 0}, {0, 0}, {1, 0}, 10), 4.2, 1e-12);
  EXPECT_LT(RayCastShape(Circle(1), {5, 1.01, 0}, {0, 0}, {1, 0}, 10), 0);   // passes by
  EXPECT_LT(RayCastShape(Circle(1), {5, 0, 0}, {0, 0}, {-1, 0}, 10), 0);    // behind
  EXPECT_LT(RayCastShape(Circle(1), {5, 0, 0}, {0, 0}, {1, 0}, 3.9), 0);    // out of range
  EXPECT_EQ(RayCastShape(Circle(1), {5, 0, 0}, {5.5, 0}, {1, 0}, 10), 0.0); // inside
}

TEST(RayCast, AxisAlignedAndRotatedBoxes) {
  EXPECT_NEAR(RayCastShape(Box(1, 0.5), {5, 0, 0}, {0, 0.25}, {1, 0}, 10), 4.0, 1e-12);
  // Rotated 45 degrees the corner points at the origin: sqrt(2) nearer.
  EXPECT_NEAR(RayCastShape(Box(1, 1), {5, 0, M_PI / 4}, {0, 0}, {1, 0}, 10), 5 - std::sqrt(2.0),
              1e-12);
  // Rotated 90 degrees a 2 x 0.5 box shows its short side: the face at 5 - 0.25.
  EXPECT_NEAR(RayCastShape(Box(1, 0.25), {5, 0, M_PI / 2}, {0, 0}, {1, 0}, 10), 4.75, 1e-12);
  // Turned, its long side spans y in [0.3 - 1, 0.3 + 1]: hit at y = 1.25, missed at 1.35.
  EXPECT_NEAR(RayCastShape(Box(1, 0.25), {5, 0.3, M_PI / 2}, {0, 1.25}, {1, 0}, 10), 4.75, 1e-12);
  EXPECT_LT(RayCastShape(Box(1, 0.25), {5, 0.3, M_PI / 2}, {0, 1.35}, {1, 0}, 10), 0);
  // A slanted ray onto a wall face at x = 10: 10 / cos(30 deg).
  EXPECT_NEAR(RayCastShape(Box(0.5, 100), {10.5, 0, 0}, {0, 0}, Dir(M_PI / 6), 100),
              10 / std::cos(M_PI / 6), 1e-12);
  EXPECT_EQ(RayCastShape(Box(1, 1), {0, 0, 0.3}, {0.2, 0.1}, {1, 0}, 10), 0.0);  // inside
}

TEST(RayCast, ConvexPolygons) {
  // Triangle (0,1), (-1,-1), (1,-1) turned 90 degrees at (0, 5): world
  // vertices (-1,5), (1,4), (1,6); the ray up the y axis enters the edge
  // (-1,5)-(1,4) at y = 4.5.
  const Shape tri = Polygon({{0, 1}, {-1, -1}, {1, -1}});
  EXPECT_NEAR(RayCastShape(tri, {0, 5, M_PI / 2}, {0, 0}, {0, 1}, 10), 4.5, 1e-12);
  // Unrotated, the base y = -1 is met at 4.
  EXPECT_NEAR(RayCastShape(tri, {0, 5, 0}, {0, 0}, {0, 1}, 10), 4.0, 1e-12);
  // A hexagon of circumradius 1: vertex first at 0 rad, flat face at 30 deg.
  EXPECT_NEAR(RayCastShape(Hexagon(1), {5, 0, 0}, {0, 0}, {1, 0}, 10), 4.0, 1e-12);
  EXPECT_NEAR(RayCastShape(Hexagon(1), {5, 0, M_PI / 6}, {0, 0}, {1, 0}, 10),
              5 - std::cos(M_PI / 6), 1e-12);
  EXPECT_LT(RayCastShape(Hexagon(1), {5, 1.5, 0}, {0, 0}, {1, 0}, 10), 0);
  EXPECT_EQ(RayCastShape(Hexagon(1), {5, 0, 0}, {5.2, 0.1}, {0, 1}, 10), 0.0);
}

TEST(SpatialIndex, FirstHitIgnoreAndOcclusion) {
  std::vector<BodyState> bodies = {
      Body(Circle(0.5), {3, 0, 0}),       // 0
      Body(Box(0.5, 0.5), {6, 0, 0}),     // 1
      Body(Circle(0.2), {0, 0, 0}),       // 2: the "self" at the origin
  };
  for (bool brute : {false, true}) {
    SpatialIndex index(1.0, brute);
    index.Build(bodies);
    RayHit h = index.FirstHit({0, 0}, {1, 0}, 10, 2);
    EXPECT_EQ(h.body, 0);
    EXPECT_NEAR(h.distance, 2.5, 1e-12);
    EXPECT_NEAR(h.point.x, 2.5, 1e-12);
    h = index.FirstHit({0, 0}, {1, 0}, 10, 2, 0);
    EXPECT_EQ(h.body, 1);
    EXPECT_NEAR(h.distance, 5.5, 1e-12);
    h = index.FirstHit({0, 0}, {1, 0}, 2.4, 2);
    EXPECT_EQ(h.body, -1);
    EXPECT_EQ(h.distance, 2.4);
    h = index.FirstHit({0, 0}, {0, 1}, 10, 2);
    EXPECT_EQ(h.body, -1);
    // Self not ignored: the origin is inside it.
    EXPECT_EQ(index.FirstHit({0, 0}, {1, 0}, 10).body, 2);

    EXPECT_TRUE(index.Occluded({0, 0}, {6, 0}, 2, 1));   // body 0 in between
    EXPECT_FALSE(index.Occluded({0, 0}, {3, 0}, 2, 0));  // only the target
    EXPECT_FALSE(index.Occluded({0, 0}, {2.5, 0}, 2));   // ends on body 0's surface
    EXPECT_FALSE(index.Occluded({0, 1}, {6, 1}, 2));     // passes above both
  }
}

// Random scenes of every shape kind: the grid must give exactly the brute
// force answers, including for rays that start outside the grid.
TEST(SpatialIndex, GridMatchesBruteForceOnRandomScenes) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    Rng rng = DeriveStream(seed, "spatial_index_test");
    std::vector<BodyState> bodies;
    const int n = 150;
    for (int i = 0; i < n; ++i) {
      const Pose2 pose{rng.Uniform(0, 30), rng.Uniform(0, 30), rng.Uniform(-M_PI, M_PI)};
      const double size = rng.Uniform(0.05, 0.8);
      switch (i % 4) {
        case 0: bodies.push_back(Body(Circle(size), pose)); break;
        case 1: bodies.push_back(Body(Box(size, 0.5 * size), pose)); break;
        case 2: bodies.push_back(Body(Hexagon(size), pose)); break;
        default:  // a long thin wall
          bodies.push_back(Body(Box(rng.Uniform(1, 6), 0.05), pose, BodyKind::kWall));
      }
    }
    for (double cell : {0.3, 1.0, 4.0}) {
      SpatialIndex grid(cell, false), brute(cell, true);
      grid.Build(bodies);
      brute.Build(bodies);
      ASSERT_GT(grid.CellsX() * grid.CellsY(), 1);
      int hits = 0;
      for (int k = 0; k < 400; ++k) {
        const Vec2 o{rng.Uniform(-5, 35), rng.Uniform(-5, 35)};
        // Axis-aligned directions exercise the zero-step branches.
        const double angle = k % 10 == 0 ? (k / 10 % 4) * M_PI / 2 : rng.Uniform(-M_PI, M_PI);
        const Vec2 d = Dir(angle);
        const double range = rng.Uniform(0.5, 40);
        const int ignore = static_cast<int>(rng.NextU64() % n);
        const RayHit a = grid.FirstHit(o, d, range, ignore);
        const RayHit b = brute.FirstHit(o, d, range, ignore);
        ASSERT_EQ(a.body, b.body) << "seed " << seed << " cell " << cell << " ray " << k;
        ASSERT_EQ(a.distance, b.distance);
        hits += a.body >= 0;
        // And both equal the plain per-shape reference.
        int ref_body = -1;
        double ref_t = range;
        for (int i = 0; i < n; ++i) {
          if (i == ignore) continue;
          const double t = RayCastShape(bodies[i].shape, bodies[i].pose, o, d, range);
          if (t >= 0 && (ref_body < 0 || t < ref_t)) {
            ref_body = i;
            ref_t = t;
          }
        }
        ASSERT_EQ(a.body, ref_body);
        ASSERT_NEAR(a.distance, ref_t, 1e-9);

        const Vec2 to{rng.Uniform(0, 30), rng.Uniform(0, 30)};
        ASSERT_EQ(grid.Occluded(o, to, ignore), brute.Occluded(o, to, ignore));

        std::vector<int> qa, qb;
        const Vec2 c{rng.Uniform(0, 30), rng.Uniform(0, 30)};
        const double r = rng.Uniform(0.1, 8);
        grid.QueryCircle(c, r, &qa);
        brute.QueryCircle(c, r, &qb);
        ASSERT_EQ(qa, qb);
      }
      EXPECT_GT(hits, 100);  // the scenes are not trivially empty
    }
  }
}

// The sensors cast a robot's rays against the bodies gathered around its
// sensor (GatherNear), one at a time or as a fan; the answers must be the
// grid's bit for bit, with and without the half plane ahead, for rays within
// the gathered radius and for those beyond it or behind the half plane
// (which fall back to the grid).
TEST(SpatialIndex, GatheredBodiesGiveTheGridsAnswers) {
  for (std::uint64_t seed = 1; seed <= 2; ++seed) {
    Rng rng = DeriveStream(seed, "spatial_index_near_test");
    std::vector<BodyState> bodies;
    const int n = 200;
    for (int i = 0; i < n; ++i) {
      const Pose2 pose{rng.Uniform(0, 30), rng.Uniform(0, 30), rng.Uniform(-M_PI, M_PI)};
      const double size = rng.Uniform(0.05, 0.5);
      switch (i % 4) {
        case 0: bodies.push_back(Body(Circle(size), pose)); break;
        case 1: bodies.push_back(Body(Box(size, 0.5 * size), pose)); break;
        case 2: bodies.push_back(Body(Hexagon(size), pose)); break;
        default:  // long walls are gathered by their bounding boxes
          bodies.push_back(Body(Box(rng.Uniform(1, 8), 0.05), pose, BodyKind::kWall));
      }
    }
    for (bool brute_force : {false, true}) {
      SpatialIndex index(2.0, brute_force);
      index.Build(bodies);
      NearBodies near;
      int hits = 0, occluded = 0, gathered = 0, fan_hits = 0;
      for (int k = 0; k < 300; ++k) {
        const Vec2 o{rng.Uniform(0, 30), rng.Uniform(0, 30)};
        const int self = static_cast<int>(rng.NextU64() % n);
        const double radius = rng.Uniform(1, 10);
        const Vec2 axis = Dir(rng.Uniform(-M_PI, M_PI));
        const bool half_plane = k % 2 == 0;
        const double slack = index.MaxSmallBound() + 1e-6;
        index.GatherNear(o, radius, self, &near, half_plane ? &axis : nullptr, slack);
        gathered += static_cast<int>(near.items.size());
        for (std::size_t j = 1; j < near.items.size(); ++j)
          ASSERT_LE(near.items[j - 1].near, near.items[j].near);
        for (int j = 0; j < 20; ++j) {
          // Mostly rays in the half plane ahead within the radius; some
          // longer or pointing backwards.
          const double angle = j < 16 ? rng.Uniform(-M_PI / 2, M_PI / 2) : rng.Uniform(-M_PI, M_PI);
          const Vec2 d{axis.x * std::cos(angle) - axis.y * std::sin(angle),
                       axis.x * std::sin(angle) + axis.y * std::cos(angle)};
          const double range = j % 5 == 4 ? radius * 1.5 : rng.Uniform(0.1, radius);
          const RayHit a = index.FirstHitNear(near, d, range);
          const RayHit b = index.FirstHit(o, d, range, self);
          ASSERT_EQ(a.body, b.body) << "seed " << seed << " ray " << k << "/" << j;
          ASSERT_EQ(a.distance, b.distance);
          hits += a.body >= 0;
          const int target = static_cast<int>(rng.NextU64() % n);
          const Vec2 to = j % 2 == 0 ? Vec2{bodies[target].pose.x, bodies[target].pose.y}
                                     : o + rng.Uniform(0, radius) * d;
          const bool oa = index.OccludedNear(near, to, target);
          ASSERT_EQ(oa, index.Occluded(o, to, self, target)) << "seed " << seed << " ray " << k;
          occluded += oa;
        }
        // A fan of rays like a laser's (evenly spaced over half a turn or a
        // full one) or a sonar's (random), all at once.
        const int count = 2 + static_cast<int>(rng.NextU64() % 23);
        std::vector<Vec2> local;
        for (int j = 0; j < count; ++j) {
          const double b = k % 3 == 0   ? -M_PI / 2 + j * M_PI / (count - 1)
                           : k % 3 == 1 ? WrapAngle(-M_PI + j * 2 * M_PI / count)
                                        : rng.Uniform(-M_PI, M_PI);
          local.push_back(Dir(b));
        }
        const double fan_range = k % 7 == 6 ? radius * 1.2 : rng.Uniform(0.1, radius);
        RayFan fan;
        index.FanFirstHits(near, axis, local, fan_range, &fan);
        ASSERT_EQ(fan.hits.size(), local.size());
        for (int j = 0; j < count; ++j) {
          const Vec2 d{axis.x * local[j].x - axis.y * local[j].y,
                       axis.y * local[j].x + axis.x * local[j].y};
          const RayHit b = index.FirstHit(o, d, fan_range, self);
          ASSERT_EQ(fan.hits[j].body, b.body) << "seed " << seed << " fan " << k << " ray " << j;
          ASSERT_EQ(fan.hits[j].distance, b.distance);
          fan_hits += b.body >= 0;
        }
      }
      // The scenes are not trivially empty.
      EXPECT_GT(hits, 1000);
      EXPECT_GT(occluded, 1000);
      EXPECT_GT(gathered, 3000);
      EXPECT_GT(fan_hits, 500);
    }
  }
}

// GatherNear orders its bodies by (near, id) with a counting sort: the
// order std::sort gives, ties included. Bodies on a lattice around the
// origin, ids shuffled, give many exactly equal lower bounds (the lattice's
// symmetry), bodies around the origin give negative ones, and a large
// obstacle is gathered by its bounding box.
TEST(SpatialIndex, GatheredBodiesAreInOrderOfNearThenIndex) {
  Rng rng = DeriveStream(11, "spatial_index_sort_test");
  std::vector<BodyState> bodies;
  for (int x = -6; x <= 6; ++x)
    for (int y = -6; y <= 6; ++y)
      if (x != 0 || y != 0) bodies.push_back(Body(Circle(0.25), {10.0 + x, 10.0 + y, 0}));
  bodies.push_back(Body(Circle(0.5), {10.2, 10.1, 0}));             // the origin inside it
  bodies.push_back(Body(Box(4, 0.1), {10, 3.2, 0.3}, BodyKind::kWall));  // gathered by its box
  for (std::size_t i = bodies.size() - 1; i > 0; --i)
    std::swap(bodies[i], bodies[rng.NextU64() % (i + 1)]);
  for (bool brute_force : {false, true}) {
    SpatialIndex index(2.0, brute_force);
    index.Build(bodies);
    NearBodies near;
    int ties = 0;
    for (double radius : {0.5, 2.0, 4.5, 7.0, 12.0}) {
      index.GatherNear({10, 10}, radius, -1, &near);
      std::vector<NearBodies::Item> expected = near.items;
      std::sort(expected.begin(), expected.end(), [](const auto& a, const auto& b) {
        return a.near != b.near ? a.near < b.near : a.id < b.id;
      });
      ASSERT_EQ(near.items.size(), expected.size());
      for (std::size_t j = 0; j < expected.size(); ++j) {
        ASSERT_EQ(near.items[j].id, expected[j].id) << "radius " << radius << " item " << j;
        ties += j > 0 && expected[j].near == expected[j - 1].near;
      }
    }
    EXPECT_GT(ties, 100);
    EXPECT_GT(near.items.size(), 150u);
  }
}

// GatherNear with a half plane skips grid cells wholly behind it; the grid
// must gather exactly the bodies (and lower bounds, in order) that brute
// force does, for headings along, across and nearly along the grid rows and
// for origins on cell edges and outside the grid.
TEST(SpatialIndex, HalfPlaneGatherSkipsOnlyCellsWithNothingAhead) {
  Rng rng = DeriveStream(3, "spatial_index_half_plane_test");
  std::vector<BodyState> bodies;
  const int n = 300;
  for (int i = 0; i < n; ++i) {
    const Pose2 pose{rng.Uniform(0, 24), rng.Uniform(0, 24), rng.Uniform(-M_PI, M_PI)};
    const double size = rng.Uniform(0.05, 0.4);
    bodies.push_back(i % 2 == 0 ? Body(Circle(size), pose) : Body(Box(size, 0.5 * size), pose));
  }
  SpatialIndex grid(2.0, false), brute(2.0, true);
  grid.Build(bodies);
  brute.Build(bodies);
  const double headings[] = {0, M_PI / 2, M_PI, -M_PI / 2, 1e-4, M_PI / 2 + 1e-4, -M_PI / 2 - 2e-4,
                             M_PI / 2 - 1e-3, 0.3, -2.5};
  NearBodies a, b;
  int gathered = 0, compared = 0;
  for (int k = 0; k < 400; ++k) {
    Vec2 o{rng.Uniform(-3, 27), rng.Uniform(-3, 27)};
    if (k % 4 == 0) o.x = std::round(o.x / 2) * 2;  // on a cell edge (the grid starts near 0)
    const double theta = k < 40 ? headings[k % 10] : rng.Uniform(-M_PI, M_PI);
    const Vec2 axis = Dir(theta);
    const double radius = rng.Uniform(0.5, 9);
    const double slack = k % 3 == 0 ? 0.0 : grid.MaxSmallBound() + 1e-6;
    const int self = static_cast<int>(rng.NextU64() % n);
    grid.GatherNear(o, radius, self, &a, &axis, slack);
    brute.GatherNear(o, radius, self, &b, &axis, slack);
    ASSERT_EQ(a.items.size(), b.items.size()) << "case " << k;
    for (std::size_t j = 0; j < a.items.size(); ++j) {
      ASSERT_EQ(a.items[j].id, b.items[j].id) << "case " << k;
      ASSERT_EQ(a.items[j].near, b.items[j].near) << "case " << k;
    }
    gathered += static_cast<int>(a.items.size());
    ++compared;
  }
  EXPECT_EQ(compared, 400);
  EXPECT_GT(gathered, 400 * 5);  // the gathers are not trivially empty
}

TEST(SpatialIndex, SparseWorldCapsTheCellCount) {
  std::vector<BodyState> bodies = {Body(Circle(0.1), {0, 0, 0}), Body(Circle(0.1), {1000, 1000, 0})};
  SpatialIndex index(0.1);
  index.Build(bodies);
  EXPECT_LE(index.CellsX() * index.CellsY(), 4 * 2 + 1024 + 64);
  EXPECT_EQ(index.FirstHit({0, 5}, {0, -1}, 10).body, 0);
  EXPECT_EQ(index.FirstHit({500, 500}, Dir(M_PI / 4), 1000).body, 1);
}

TEST(SpatialIndex, ShapeAabbOfRotatedShapes) {
  const Aabb a = ShapeAabb(Box(1, 0.5), {2, 3, M_PI / 2});
  EXPECT_NEAR(a.lo.x, 1.5, 1e-12);
  EXPECT_NEAR(a.hi.x, 2.5, 1e-12);
  EXPECT_NEAR(a.lo.y, 2.0, 1e-12);
  EXPECT_NEAR(a.hi.y, 4.0, 1e-12);
  const Aabb h = ShapeAabb(Hexagon(1), {0, 0, 0});
  EXPECT_NEAR(h.hi.y, std::sin(M_PI / 3), 1e-12);
  EXPECT_NEAR(h.lo.x, -1, 1e-12);
}

}  // namespace
}  // namespace coalesce::sim
