#include "sim/line_of_sight.h"

#include <algorithm>
#include <cmath>

#include "sim/sensor_readings.h"

namespace coalesce::sim {

bool SilhouetteExtremes(Vec2 origin, const BodyState& target, Vec2* left, Vec2* right,
                        double* angular_width, const Vec2* heading) {
  const Vec2 centre{target.pose.x, target.pose.y};
  const Vec2 delta = centre - origin;
  const double d = Norm(delta);
  if (angular_width != nullptr) *angular_width = 2 * M_PI;
  if (d < 1e-12) return false;
  const Vec2 u = (1.0 / d) * delta, n{-u.y, u.x};
  if (target.shape.kind == ShapeKind::kCircle) {
    const double r = target.shape.radius;
    if (d <= r) return false;  // the sensor is inside the target
    const double alpha = std::asin(r / d);
    const double l = std::sqrt(d * d - r * r);
    const double ca = std::cos(alpha), sa = std::sin(alpha);
    *left = origin + l * (ca * u + sa * n);
    *right = origin + l * (ca * u - (sa * n));
    if (angular_width != nullptr) *angular_width = 2 * alpha;
    return true;
  }
  // A box's corners live on the stack: this runs for many candidates.
  Vec2 box[4];
  const Vec2* corners = target.shape.vertices.data();
  std::size_t count = target.shape.vertices.size();
  if (target.shape.kind == ShapeKind::kBox) {
    const Vec2 h = target.shape.half_extents;
    box[0] = {h.x, h.y};
    box[1] = {-h.x, h.y};
    box[2] = {-h.x, -h.y};
    box[3] = {h.x, -h.y};
    corners = box;
    count = 4;
  }
  if (count == 0) return false;
  // Every corner lies ahead of the origin when it is outside the corners'
  // bounding circle, and then the cross product orders them by angle; only
  // the two extremes need an atan2.
  double bound2 = 0;
  for (std::size_t k = 0; k < count; ++k) bound2 = std::max(bound2, Dot(corners[k], corners[k]));
  // ToWorld's arithmetic with the heading's cosine and sine taken once, not
  // per corner: the same bits.
  const double c = heading != nullptr ? heading->x : std::cos(target.pose.theta);
  const double s = heading != nullptr ? heading->y : std::sin(target.pose.theta);
  auto to_world = [&](Vec2 p) {
    return Vec2{target.pose.x + c * p.x - s * p.y, target.pose.y + s * p.x + c * p.y};
  };
  Vec2 lv = to_world(corners[0]) - origin, rv = lv;
  if (d * d > bound2) {
    for (std::size_t k = 1; k < count; ++k) {
      const Vec2 v = to_world(corners[k]) - origin;
      if (Cross(lv, v) > 0) lv = v;
      if (Cross(rv, v) < 0) rv = v;
    }
    *left = origin + lv;
    *right = origin + rv;
    if (angular_width != nullptr)
      *angular_width =
          std::atan2(Cross(u, lv), Dot(u, lv)) - std::atan2(Cross(u, rv), Dot(u, rv));
    return true;
  }
  // Close up some corners may lie beside or behind the origin: order them by
  // their angle from the centre direction instead.
  double lo = std::atan2(Cross(u, lv), Dot(u, lv)), hi = lo;
  for (std::size_t k = 1; k < count; ++k) {
    const Vec2 v = to_world(corners[k]) - origin;
    const double ang = std::atan2(Cross(u, v), Dot(u, v));
    if (ang > hi) { hi = ang; lv = v; }
    if (ang < lo) { lo = ang; rv = v; }
  }
  *left = origin + lv;
  *right = origin + rv;
  if (angular_width != nullptr) *angular_width = std::min(hi - lo, 2 * M_PI);
  return true;
}

bool InLineOfSight(const SpatialIndex& index, Vec2 origin, int self, const BodyState& target,
                   int target_index) {
  return SightRule(origin, target, nullptr,
                   [&](Vec2 to) { return index.Occluded(origin, to, self, target_index); });
}

std::optional<DeviceSight> DeviceSees(const SpatialIndex& index,
                                      const std::vector<BodyState>& bodies, int observer,
                                      const DeviceDef& device, int target) {
  const int n = static_cast<int>(bodies.size());
  if (observer < 0 || observer >= n || target < 0 || target >= n || observer == target) {
    return std::nullopt;
  }
  const DeviceKind kind = ParseDeviceKind(device.kind);
  if (kind != DeviceKind::kFiducial && kind != DeviceKind::kCamera) return std::nullopt;
  const BodyState& t = bodies[target];
  const bool readable = kind == DeviceKind::kFiducial
                            ? t.fiducial_id >= 0
                            : t.fiducial_id >= 0 || t.kind == BodyKind::kObject;
  if (!readable) return std::nullopt;
  const double fov = std::min(device.Attr("fov"), 360.0) * M_PI / 180.0;
  const double range = device.Attr("range");
  const BodyState& o = bodies[observer];
  const Vec2 mount = ToWorld(o.pose, {device.mount.x, device.mount.y});
  const double theta = o.pose.theta + device.mount.theta;
  const Vec2 axis{std::cos(theta), std::sin(theta)};
  const Vec2 delta = Vec2{t.pose.x, t.pose.y} - mount;
  const double d = Norm(delta);
  if (d > range) return std::nullopt;
  const double bearing = std::atan2(Cross(axis, delta), Dot(axis, delta));
  if (std::fabs(bearing) > 0.5 * fov) return std::nullopt;
  if (!InLineOfSight(index, mount, observer, t, target)) return std::nullopt;
  DeviceSight s;
  s.range = d;
  s.bearing = bearing;
  s.relative_heading = WrapAngle(t.pose.theta - theta);
  s.quality =
      FiducialQuality(d, bearing, range, fov, device.Attr("quality_a"), device.Attr("quality_b"));
  return s;
}

}  // namespace coalesce::sim
