#include "allocation/visibility.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace coalesce::allocation {
namespace {

double QualityExponent(const Device& dev, const std::string& key) {
  if (dev.attributes.contains(key)) return dev.Attr(key);
  return FindDeviceAttribute("fiducial", key)->default_value;
}

}  // namespace

GeometricVisibility::GeometricVisibility(const std::vector<Robot>& robots) : robots_(robots) {}

std::optional<Sighting> GeometricVisibility::Sees(int observer, int device, int target) const {
  return SeesWithin(observer, device, target, false);
}

bool GeometricVisibility::SeesAfterTurning(int observer, int device, int target) const {
  return SeesWithin(observer, device, target, true).has_value();
}

std::optional<Sighting> GeometricVisibility::SeesWithin(int observer, int device, int target,
                                                        bool turning) const {
  const int n = static_cast<int>(robots_.size());
  if (observer < 0 || observer >= n || target < 0 || target >= n || observer == target) {
    return std::nullopt;
  }
  const Robot& o = robots_[observer];
  const Robot& t = robots_[target];
  if (device < 0 || device >= static_cast<int>(o.devices.size())) return std::nullopt;
  if (!o.pose || !t.pose) return std::nullopt;
  const Device& dev = o.devices[device];
  // A device sees when it has a field of view and a range (its kind's, from
  // the table, or a declared kind's stated ones); a gps or an arm does not.
  if (!dev.attributes.contains("fov") || !dev.attributes.contains("range")) return std::nullopt;
  const double fov_deg = turning ? 360.0 : dev.Attr("fov");
  const double range = dev.Attr("range");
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
  // Kinds without a quality model of their own (a laser) use the table's
  // fiducial exponents.
  const double a = QualityExponent(dev, "quality_a");
  const double b = QualityExponent(dev, "quality_b");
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
