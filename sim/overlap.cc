#include "sim/overlap.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace coalesce::sim {
namespace {

std::vector<Vec2> BodyVertices(const Shape& shape) {
  switch (shape.kind) {
    case ShapeKind::kBox: {
      const double hx = shape.half_extents.x, hy = shape.half_extents.y;
      return {{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}};
    }
    case ShapeKind::kPolygon:
      return shape.vertices;
    case ShapeKind::kCircle:
      break;
  }
  return {};
}

// The largest signed gap between two convex counter-clockwise polygons over
// the edge normals of `a`: > 0 means an axis separates them.
double MaxSeparation(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  double best = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < a.size(); ++i) {
    const Vec2 p = a[i], q = a[(i + 1) % a.size()];
    const Vec2 e = q - p;
    const double len = Norm(e);
    if (len <= 0) continue;
    const Vec2 n{e.y / len, -e.x / len};  // outward for counter-clockwise order
    double min_b = std::numeric_limits<double>::infinity();
    for (const Vec2& v : b) min_b = std::min(min_b, Dot(n, v - p));
    best = std::max(best, min_b);
  }
  return best;
}

// Distance from c to the segment p-q.
double SegmentDistance(Vec2 c, Vec2 p, Vec2 q) {
  const Vec2 e = q - p;
  const double ee = Dot(e, e);
  double t = ee > 0 ? Dot(c - p, e) / ee : 0;
  t = std::clamp(t, 0.0, 1.0);
  return Norm(c - (p + t * e));
}

// Signed distance from c to a convex counter-clockwise polygon: negative inside.
double SignedDistance(Vec2 c, const std::vector<Vec2>& poly) {
  bool inside = true;
  double dist = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vec2 p = poly[i], q = poly[(i + 1) % poly.size()];
    if (Cross(q - p, c - p) < 0) inside = false;
    dist = std::min(dist, SegmentDistance(c, p, q));
  }
  return inside ? -dist : dist;
}

// The integral of |p| over the triangle (origin, a, b), signed by the
// triangle's orientation. With the foot of the perpendicular from the origin
// to line ab at distance h and t the coordinate along the line, the polar
// integral of r^2 dr dtheta has the primitive (h t s + h^3 asinh(t/h)) / 6,
// s = sqrt(h^2 + t^2).
double TriangleFirstMoment(Vec2 a, Vec2 b) {
  const Vec2 e = b - a;
  const double len = Norm(e);
  const double cross = Cross(a, b);
  if (len <= 0 || cross == 0) return 0;
  const Vec2 u = (1.0 / len) * e;
  const double h = std::fabs(cross) / len;
  auto primitive = [h](double t) {
    const double s = std::sqrt(h * h + t * t);
    return (h * t * s + h * h * h * std::asinh(t / h)) / 6.0;
  };
  const double value = primitive(Dot(b, u)) - primitive(Dot(a, u));
  return cross > 0 ? value : -value;
}

}  // namespace

std::vector<Vec2> WorldVertices(const Shape& shape, const Pose2& pose) {
  std::vector<Vec2> out = BodyVertices(shape);
  for (Vec2& v : out) v = ToWorld(pose, v);
  return out;
}

double Penetration(const Shape& a, const Pose2& pose_a, const Shape& b, const Pose2& pose_b) {
  const bool circle_a = a.kind == ShapeKind::kCircle, circle_b = b.kind == ShapeKind::kCircle;
  if (circle_a && circle_b) {
    const double d = Norm(Vec2{pose_b.x - pose_a.x, pose_b.y - pose_a.y});
    return a.radius + b.radius - d;
  }
  if (circle_a || circle_b) {
    const Shape& circle = circle_a ? a : b;
    const Pose2& cp = circle_a ? pose_a : pose_b;
    const std::vector<Vec2> poly = circle_a ? WorldVertices(b, pose_b) : WorldVertices(a, pose_a);
    return circle.radius - SignedDistance(Vec2{cp.x, cp.y}, poly);
  }
  const std::vector<Vec2> va = WorldVertices(a, pose_a), vb = WorldVertices(b, pose_b);
  return -std::max(MaxSeparation(va, vb), MaxSeparation(vb, va));
}

Bounds WorldBounds(const Shape& shape, const Pose2& pose) {
  if (shape.kind == ShapeKind::kCircle) {
    return {{pose.x - shape.radius, pose.y - shape.radius},
            {pose.x + shape.radius, pose.y + shape.radius}};
  }
  const double inf = std::numeric_limits<double>::infinity();
  Bounds b{{inf, inf}, {-inf, -inf}};
  for (const Vec2& v : WorldVertices(shape, pose)) {
    b.lo = {std::min(b.lo.x, v.x), std::min(b.lo.y, v.y)};
    b.hi = {std::max(b.hi.x, v.x), std::max(b.hi.y, v.y)};
  }
  return b;
}

double ShapeArea(const Shape& shape) {
  if (shape.kind == ShapeKind::kCircle) return M_PI * shape.radius * shape.radius;
  const std::vector<Vec2> v = BodyVertices(shape);
  double twice = 0;
  for (size_t i = 0; i < v.size(); ++i) twice += Cross(v[i], v[(i + 1) % v.size()]);
  return 0.5 * twice;
}

std::vector<Vec2> InsetOutline(const Shape& shape, double distance, double min_edge) {
  const std::vector<Vec2> v = BodyVertices(shape);
  const size_t n = v.size();
  if (n < 3) return {};
  std::vector<Vec2> out(n);
  for (size_t j = 0; j < n; ++j) {
    // Vertex j joins edge j-1 (a -> v[j]) and edge j (v[j] -> b); the inset
    // vertex lies on both edges' lines shifted inward by `distance`.
    const Vec2 a = v[(j + n - 1) % n], p = v[j], b = v[(j + 1) % n];
    const Vec2 e0 = p - a, e1 = b - p;
    const double l0 = Norm(e0), l1 = Norm(e1);
    if (l0 <= 0 || l1 <= 0) return {};
    const Vec2 n0{-e0.y / l0, e0.x / l0}, n1{-e1.y / l1, e1.x / l1};  // inward (left)
    // Solve dot(n0, q) = dot(n0, p) + d, dot(n1, q) = dot(n1, p) + d.
    const double det = Cross(n0, n1);
    if (!(det > 1e-12)) return {};
    const double c0 = Dot(n0, p) + distance, c1 = Dot(n1, p) + distance;
    out[j] = {(c0 * n1.y - c1 * n0.y) / det, (n0.x * c1 - n1.x * c0) / det};
  }
  for (size_t i = 0; i < n; ++i) {
    const Vec2 a = out[i], b = out[(i + 1) % n], c = out[(i + 2) % n];
    if (Norm(b - a) < min_edge || !(Cross(b - a, c - b) > 0)) return {};
    // An edge whose direction flipped has collapsed through zero length.
    if (Dot(b - a, v[(i + 1) % n] - v[i]) <= 0) return {};
  }
  return out;
}

double MeanDistanceFrom(const Shape& shape, Vec2 centre) {
  if (shape.kind == ShapeKind::kCircle && centre.x == 0 && centre.y == 0) {
    return 2.0 * shape.radius / 3.0;
  }
  std::vector<Vec2> v = BodyVertices(shape);
  if (shape.kind == ShapeKind::kCircle) {
    // An off-centre circle: a fine inscribed polygon is within 1e-4 relative.
    const int n = 256;
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * M_PI * i / n;
      v.push_back({shape.radius * std::cos(a), shape.radius * std::sin(a)});
    }
  }
  double moment = 0, twice_area = 0;
  for (size_t i = 0; i < v.size(); ++i) {
    const Vec2 p = v[i] - centre, q = v[(i + 1) % v.size()] - centre;
    moment += TriangleFirstMoment(p, q);
    twice_area += Cross(p, q);
  }
  return twice_area > 0 ? moment / (0.5 * twice_area) : 0;
}

}  // namespace coalesce::sim
