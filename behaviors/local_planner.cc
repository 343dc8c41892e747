#include "behaviors/local_planner.h"

#include <algorithm>
#include <cmath>

namespace coalesce::behaviors {
namespace {

constexpr double kSector = 5.0 * M_PI / 180.0;

double Clamp(double x, double lo, double hi) { return std::max(lo, std::min(hi, x)); }

}  // namespace

ObstacleScan CollectObstacles(const sim::RobotReadings& readings) {
  ObstacleScan scan;
  bool first_span = true;
  for (const sim::DeviceReading& d : readings.devices) {
    if (!d.valid || (d.kind != sim::DeviceKind::kLaser && d.kind != sim::DeviceKind::kSonar))
      continue;
    scan.any_sensor = true;
    const sim::Pose2 mount = d.def->mount;  // SensorSystem sets def on every reading
    const bool sonar = d.kind == sim::DeviceKind::kSonar;
    const double fov_deg = d.def->Attr("fov");
    // A sonar's transducers ring the body; a laser covers its fov about its axis.
    if (sonar || fov_deg >= 359.0) {
      scan.full_circle = true;
    } else {
      const double half = 0.5 * fov_deg * M_PI / 180.0;
      const double lo = mount.theta - half, hi = mount.theta + half;
      scan.covered_min = first_span ? lo : std::min(scan.covered_min, lo);
      scan.covered_max = first_span ? hi : std::max(scan.covered_max, hi);
      first_span = false;
    }
    // A sonar reports the nearest echo anywhere in its cone, so it blocks the
    // whole cone: spread each echo over the cone's edges and axis.
    const double cone = sonar ? 0.5 * fov_deg * M_PI / 180.0 : 0.0;
    const size_t n = std::min(d.scan.ranges.size(), d.scan.bearings.size());
    for (size_t i = 0; i < n; ++i) {
      const double r = d.scan.ranges[i];
      if (r >= d.scan.max_range - 1e-9) continue;  // nothing hit
      for (double offset : {-cone, 0.0, cone}) {
        if (!sonar && offset != 0.0) continue;
        const double b = d.scan.bearings[i] + offset;
        scan.points.push_back(sim::ToWorld(mount, {r * std::cos(b), r * std::sin(b)}));
      }
    }
  }
  if (first_span && !scan.full_circle) {
    scan.covered_min = scan.covered_max = 0;
  }
  return scan;
}

MotionLimits LimitsOf(const sim::RobotTypeDef* type, double cruise_speed) {
  MotionLimits m;
  if (type != nullptr) {
    const sim::Shape& s = type->shape;
    switch (s.kind) {
      case sim::ShapeKind::kCircle: m.radius = s.radius; break;
      case sim::ShapeKind::kBox: m.radius = std::hypot(s.half_extents.x, s.half_extents.y); break;
      case sim::ShapeKind::kPolygon: {
        double r = 0;
        for (const sim::Vec2& v : s.vertices) r = std::max(r, sim::Norm(v));
        m.radius = r;
        break;
      }
    }
    m.wheel_base = type->wheel_base;
    m.max_wheel_speed = type->max_wheel_speed;
  }
  m.cruise_speed = std::min(cruise_speed, m.max_wheel_speed);
  return m;
}

double FreePath(const ObstacleScan& scan, double psi, double clearance_radius, double cap) {
  const sim::Vec2 u{std::cos(psi), std::sin(psi)};
  double best = cap;
  for (const sim::Vec2& p : scan.points) {
    const double along = sim::Dot(p, u);
    const double lateral = sim::Cross(u, p);
    // Points beside or behind the motion never block it, even when the body
    // is already closer to them than the clearance (it can always back away).
    if (std::abs(lateral) >= clearance_radius || along <= 0) continue;
    // The disc first touches the point this far along the ray.
    const double touch = along - std::sqrt(clearance_radius * clearance_radius - lateral * lateral);
    best = std::min(best, std::max(0.0, touch));
  }
  return best;
}

SteerChoice ChooseSector(const ObstacleScan& scan, double goal_bearing, const MotionLimits& limits,
                         double previous, double allowed_min, double allowed_max) {
  const double clearance = limits.radius + limits.clearance;
  auto covered = [&](double psi) {
    if (scan.full_circle || !scan.any_sensor) return true;
    return psi >= scan.covered_min - 1e-9 && psi <= scan.covered_max + 1e-9;
  };
  goal_bearing = sim::WrapAngle(goal_bearing);
  SteerChoice choice;
  // A goal outside what the scans see: turn in place toward it (turning on
  // the spot sweeps no new ground for a round-ish body), then look again.
  if (!covered(goal_bearing) && goal_bearing >= allowed_min && goal_bearing <= allowed_max) {
    choice.turn_in_place = true;
    choice.direction = goal_bearing;
    return choice;
  }
  const int sectors = static_cast<int>(std::round(2 * M_PI / kSector));
  double best_cost = 1e18;
  bool found = false;
  double left_room = 0, right_room = 0;
  for (int k = 0; k < sectors; ++k) {
    const double psi = sim::WrapAngle(-M_PI + (k + 0.5) * kSector);
    if (!covered(psi)) continue;
    const double free = FreePath(scan, psi, clearance);
    if (psi >= 0) left_room = std::max(left_room, free); else right_room = std::max(right_room, free);
    if (psi < allowed_min || psi > allowed_max || free < limits.min_free) continue;
    const double cost = std::abs(sim::WrapAngle(psi - goal_bearing)) +
                        0.15 * std::abs(sim::WrapAngle(psi - previous));
    if (cost < best_cost) {
      best_cost = cost;
      choice.direction = psi;
      choice.free = free;
      found = true;
    }
  }
  // The exact goal direction beats the nearest sector centre when it is free.
  if (found && std::abs(sim::WrapAngle(choice.direction - goal_bearing)) < kSector &&
      goal_bearing >= allowed_min && goal_bearing <= allowed_max) {
    const double free = FreePath(scan, goal_bearing, clearance);
    if (free >= limits.min_free) {
      choice.direction = goal_bearing;
      choice.free = free;
    }
  }
  if (!found) {
    choice.turn_in_place = true;
    const double side = previous != 0 ? previous : (left_room >= right_room ? 1.0 : -1.0);
    choice.direction = side >= 0 ? M_PI / 2 : -M_PI / 2;
  }
  return choice;
}

WheelCommand Wheels(double v, double w, const MotionLimits& limits) {
  double left = v - 0.5 * w * limits.wheel_base;
  double right = v + 0.5 * w * limits.wheel_base;
  const double peak = std::max(std::abs(left), std::abs(right));
  if (peak > limits.max_wheel_speed && peak > 0) {
    left *= limits.max_wheel_speed / peak;
    right *= limits.max_wheel_speed / peak;
  }
  return {left, right};
}

WheelCommand SteerCommand(const SteerChoice& choice, double distance_to_goal,
                          const MotionLimits& limits) {
  const double max_turn = 2.0 * limits.max_wheel_speed / limits.wheel_base;
  const double w = Clamp(2.5 * choice.direction, -0.6 * max_turn, 0.6 * max_turn);
  if (choice.turn_in_place || std::abs(choice.direction) > M_PI / 3) return Wheels(0, w, limits);
  const double c = std::cos(choice.direction);
  double v = limits.cruise_speed * c * c;
  // Slow down as the free path shrinks, down to a stop a little short of it.
  v *= Clamp((choice.free - 0.1) / limits.slow_distance, 0.0, 1.0);
  v = std::min(v, 0.8 * distance_to_goal + 0.03);
  return Wheels(v, w, limits);
}

sim::Pose2 Compose(const sim::Pose2& a, const sim::Pose2& b) {
  const sim::Vec2 p = sim::ToWorld(a, {b.x, b.y});
  return {p.x, p.y, sim::WrapAngle(a.theta + b.theta)};
}

sim::Pose2 Between(const sim::Pose2& a, const sim::Pose2& b) {
  const sim::Vec2 p = sim::ToBody(a, {b.x, b.y});
  return {p.x, p.y, sim::WrapAngle(b.theta - a.theta)};
}

}  // namespace coalesce::behaviors
