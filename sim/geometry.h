// Plain 2-D geometry shared by the world backends, sensors and the renderer.
// Frames: the world frame has x to the east, y to the north, angles in radians
// counter-clockwise from +x. Lengths are metres.
#ifndef COALESCE_SIM_GEOMETRY_H_
#define COALESCE_SIM_GEOMETRY_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace coalesce::sim {

struct Vec2 {
  double x = 0;
  double y = 0;
};

inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
inline double Dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double Cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double Norm(Vec2 a) { return std::sqrt(Dot(a, a)); }

// A planar pose: position of the body origin in the world frame and heading.
struct Pose2 {
  double x = 0;
  double y = 0;
  double theta = 0;
};

// Maps a point from the body frame of `pose` to the world frame.
inline Vec2 ToWorld(const Pose2& pose, Vec2 p) {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  return {pose.x + c * p.x - s * p.y, pose.y + s * p.x + c * p.y};
}
// Maps a world point into the body frame of `pose`.
inline Vec2 ToBody(const Pose2& pose, Vec2 p) {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  const double dx = p.x - pose.x, dy = p.y - pose.y;
  return {c * dx + s * dy, -s * dx + c * dy};
}
// Wraps an angle to (-pi, pi].
inline double WrapAngle(double a) {
  a = std::remainder(a, 2.0 * M_PI);
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

enum class ShapeKind { kCircle, kBox, kPolygon };

// A convex shape in its body frame, centred on the body origin.
struct Shape {
  ShapeKind kind = ShapeKind::kBox;
  double radius = 0;            // kCircle
  Vec2 half_extents;            // kBox: half width along x, half height along y
  std::vector<Vec2> vertices;   // kPolygon: counter-clockwise, convex
};

// Half the extent of `shape`'s bounding box along its body x and y axes [m].
inline Vec2 HalfExtents(const Shape& shape) {
  switch (shape.kind) {
    case ShapeKind::kCircle:
      return {shape.radius, shape.radius};
    case ShapeKind::kBox:
      return shape.half_extents;
    case ShapeKind::kPolygon:
      break;
  }
  Vec2 h;
  for (const Vec2& v : shape.vertices) {
    h.x = std::max(h.x, std::fabs(v.x));
    h.y = std::max(h.y, std::fabs(v.y));
  }
  return h;
}

struct Color {
  std::uint8_t r = 128;
  std::uint8_t g = 128;
  std::uint8_t b = 128;
};

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_GEOMETRY_H_
