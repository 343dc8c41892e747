#include "allocation/visibility.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace coalesce::allocation {

GeometricVisibility::GeometricVisibility(const std::vector<Robot>& robots) : robots_(robots) {}

std::optional<Sighting> GeometricVisibility::Sees(int observer, int device, int target) const {
  const int n = static_cast<int>(robots_.size());
  if (observer < 0 || observer >= n || target < 0 || target >= n || observer == target) {
    return std::nullopt;
  }
  const Robot& o = robots_[observer];
  const Robot& t = robots_[target];
  if (device < 0 || device >= static_cast<int>(o.devices.size())) return std::nullopt;
  if (!o.pose || !t.pose) return std::nullopt;
  const Device& dev = o.devices[device];
  const double fov_deg = dev.Attr("fov", 0);
  const double range = dev.Attr("range", 0);
  if (fov_deg <= 0 || range <= 0) return std::nullopt;
  const double dx = t.pose->x - o.pose->x;
  const double dy = t.pose->y - o.pose->y;
  const double d = std::hypot(dx, dy);
  if (d > range) return std::nullopt;
  const double pi = std::numbers::pi;
  double bearing = std::atan2(dy, dx) - o.pose->theta;
  bearing = std::remainder(bearing, 2 * pi);
  const double half_fov = std::min(fov_deg, 360.0) * pi / 360.0;
  if (std::fabs(bearing) > half_fov) return std::nullopt;
  const double a = dev.Attr("quality_a", 2);
  const double b = dev.Attr("quality_b", 2);
  double q = (1 - std::pow(d / range, a)) * (1 - std::pow(std::fabs(bearing) / half_fov, b));
  q = std::clamp(q, 0.0, 1.0);
  Sighting s;
  s.range = d;
  s.bearing = bearing;
  s.relative_heading = std::remainder(t.pose->theta - o.pose->theta, 2 * pi);
  s.quality = q;
  return s;
}

std::optional<Sighting> TableVisibility::Sees(int observer, int device, int target) const {
  for (const Entry& e : entries_) {
    if (e.observer == observer && e.device == device && e.target == target) return e.sighting;
  }
  return std::nullopt;
}

}  // namespace coalesce::allocation
