#include "behaviors/wander.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace coalesce::behaviors {
namespace {

bool IsRange(const sim::DeviceReading& d) {
  return d.kind == sim::DeviceKind::kLaser || d.kind == sim::DeviceKind::kSonar;
}

}  // namespace

const WanderController::FrontRanges& WanderController::Front(const sim::RobotReadings& readings) {
  // What the scan depends on, per range device: its update count (negated
  // while invalid) and stamp; compared exactly, not hashed.
  bool same = front_of_ == &readings;
  std::size_t n = 0;
  for (const sim::DeviceReading& d : readings.devices) {
    if (!IsRange(d)) continue;
    const std::pair<std::int64_t, double> mark{d.valid ? d.updates : -1 - d.updates, d.stamp};
    if (n < front_marks_.size()) {
      same = same && front_marks_[n] == mark;
      front_marks_[n] = mark;
    } else {
      same = false;
      front_marks_.push_back(mark);
    }
    ++n;
  }
  if (same && n == front_marks_.size()) return front_;
  front_marks_.resize(n);
  front_of_ = &readings;
  FrontRanges& f = front_;
  f = FrontRanges{};
  for (const sim::DeviceReading& d : readings.devices) {
    if (!d.valid || !IsRange(d)) continue;
    f.any = true;
    for (size_t i = 0; i < d.scan.ranges.size() && i < d.scan.bearings.size(); ++i) {
      const double b = d.scan.bearings[i];
      if (std::abs(b) > M_PI / 2) continue;
      const double r = d.scan.ranges[i];
      // Obstacles straight ahead matter more than those to the side.
      const double effective = r / std::max(0.3, std::cos(b));
      f.nearest = std::min(f.nearest, effective);
      (b >= 0 ? f.left : f.right) = std::min(b >= 0 ? f.left : f.right, r);
    }
  }
  return f;
}

WanderController::WanderController(const WanderParams& params, sim::Rng rng)
    : params_(params), initial_rng_(rng), rng_(rng) {}

void WanderController::Reset() {
  front_of_ = nullptr;
  rng_ = initial_rng_;
  curvature_ = 0;
  next_curve_change_ = 0;
  backing_until_ = -1;
  turn_sign_ = 1;
}

WheelCommand WanderController::Update(double time, const sim::RobotReadings& readings) {
  if (const sim::DeviceReading* bumper = readings.FirstOf(sim::DeviceKind::kBumper);
      bumper != nullptr && bumper->valid && bumper->bumper.contact && time >= backing_until_) {
    // Back away from whatever was hit, turning toward the free side.
    if (bumper->bumper.front || !bumper->bumper.back) {
      backing_until_ = time + params_.back_off_time;
      turn_sign_ = bumper->bumper.left ? -1 : (bumper->bumper.right ? 1 : (rng_.Uniform() < 0.5 ? -1 : 1));
    }
  }
  if (time < backing_until_) {
    return {-0.5 * params_.speed - turn_sign_ * 0.5 * params_.turn_speed,
            -0.5 * params_.speed + turn_sign_ * 0.5 * params_.turn_speed};
  }
  const FrontRanges& front = Front(readings);
  if (front.any && front.nearest < params_.avoid_distance) {
    // Turn in place toward the side with more room; keep the choice while
    // still blocked so the robot does not dither.
    turn_sign_ = front.left >= front.right ? 1 : -1;
    return {-turn_sign_ * params_.turn_speed, turn_sign_ * params_.turn_speed};
  }
  if (time >= next_curve_change_) {
    curvature_ = rng_.Uniform(-0.3, 0.3) * params_.speed;
    // Exponential waiting times: changes of course with no fixed rhythm.
    next_curve_change_ = time - params_.curve_change * std::log(1.0 - rng_.Uniform() * 0.999);
  }
  return {params_.speed - curvature_, params_.speed + curvature_};
}

ScriptController::ScriptController(std::vector<Step> steps) : steps_(std::move(steps)) {}

WheelCommand ScriptController::Update(double time, const sim::RobotReadings&) {
  WheelCommand c;
  for (const Step& s : steps_) {
    if (s.at > time + 1e-12) break;
    c = s.command;
  }
  return c;
}

}  // namespace coalesce::behaviors
