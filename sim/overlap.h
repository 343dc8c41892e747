// Exact overlap tests between convex shapes (circle, box, convex polygon) in
// the world frame, used to reject start configurations that overlap. Lengths
// are metres; frames as in sim/geometry.h.
#ifndef COALESCE_SIM_OVERLAP_H_
#define COALESCE_SIM_OVERLAP_H_

#include <vector>

#include "sim/geometry.h"

namespace coalesce::sim {

// The outline of a box or polygon in the world frame, counter-clockwise.
// Empty for a circle.
std::vector<Vec2> WorldVertices(const Shape& shape, const Pose2& pose);

// How deep two shapes interpenetrate [m]: > 0 when they overlap, <= 0 when
// they are apart or touching (then minus the gap along the best separating
// axis for polygons, minus the distance for pairs with a circle). Exact
// (separating-axis theorem for polygon pairs, closest point for circles).
double Penetration(const Shape& a, const Pose2& pose_a, const Shape& b, const Pose2& pose_b);

// Axis-aligned bounds of a shape in the world frame.
struct Bounds {
  Vec2 lo;
  Vec2 hi;
};
Bounds WorldBounds(const Shape& shape, const Pose2& pose);

// Area [m^2] of a shape (polygons: counter-clockwise vertices give a positive area).
double ShapeArea(const Shape& shape);

// Mean distance [m] of the shape's area from the point `centre` (body frame):
// the lever arm of uniform Coulomb friction torque about that point, so a
// footprint with friction force F has a maximum friction torque F times this.
double MeanDistanceFrom(const Shape& shape, Vec2 centre);

// Physics engines round polygons with a skin; Box2D 2.4.1 uses 1 cm. Boxes
// and polygons must stay valid when inset by it (ValidateWorldDef checks).
constexpr double kPolygonSkin = 0.01;         // m
constexpr double kMinInsetEdge = 0.005;       // m, Box2D welds closer vertices

// The outline of a box or polygon (body frame, counter-clockwise) moved
// inward by `distance` [m]: every edge is shifted along its inward normal.
// Engines that round polygons with a skin (Box2D's 1 cm polygon radius) build
// this so that the skin's outer edge is the defined outline. Returns an empty
// list when the inset outline is degenerate (not strictly convex, or an edge
// shorter than `min_edge`).
std::vector<Vec2> InsetOutline(const Shape& shape, double distance, double min_edge);

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_OVERLAP_H_
