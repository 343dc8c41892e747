#include "behaviors/task_motion.h"

#include <algorithm>
#include <cmath>

namespace coalesce::behaviors {

bool HasDevice(const sim::RobotTypeDef* type, sim::DeviceKind kind) {
  if (type == nullptr) return false;
  for (const sim::DeviceDef& d : type->devices) {
    if (sim::ParseDeviceKind(d.kind) == kind) return true;
  }
  return false;
}

std::optional<sim::Pose2> OwnPose(const sim::RobotReadings& readings) {
  for (sim::DeviceKind kind : {sim::DeviceKind::kGps, sim::DeviceKind::kOdometry}) {
    for (const sim::DeviceReading* d : readings.AllOf(kind)) {
      if (d->valid && d->enabled) return d->pose.pose;
    }
  }
  return std::nullopt;
}

sim::Vec2 SensedPoint(const sim::Pose2& body_pose, const sim::DeviceReading& device, double range,
                      double bearing) {
  sim::Pose2 mount;
  if (device.def != nullptr) mount = device.def->mount;
  const sim::Vec2 origin = sim::ToWorld(body_pose, {mount.x, mount.y});
  const double a = body_pose.theta + mount.theta + bearing;
  return {origin.x + range * std::cos(a), origin.y + range * std::sin(a)};
}

double FrontReach(const sim::RobotTypeDef* type) {
  if (type == nullptr) return 0.2;
  switch (type->shape.kind) {
    case sim::ShapeKind::kCircle:
      return type->shape.radius;
    case sim::ShapeKind::kBox:
      return type->shape.half_extents.x;
    case sim::ShapeKind::kPolygon: {
      double reach = 0;
      for (const sim::Vec2& v : type->shape.vertices) reach = std::max(reach, v.x);
      return reach;
    }
  }
  return 0.2;
}

double SideReach(const sim::RobotTypeDef* type) {
  if (type == nullptr) return 0.2;
  switch (type->shape.kind) {
    case sim::ShapeKind::kCircle:
      return type->shape.radius;
    case sim::ShapeKind::kBox:
      return type->shape.half_extents.y;
    case sim::ShapeKind::kPolygon: {
      double reach = 0;
      for (const sim::Vec2& v : type->shape.vertices) reach = std::max(reach, std::abs(v.y));
      return reach;
    }
  }
  return 0.2;
}

WheelCommand TurnTo(const sim::Pose2& pose, double heading, double speed) {
  const double error = sim::WrapAngle(heading - pose.theta);
  // Proportional in the last 20 degrees so the turn settles without chatter.
  const double w = std::clamp(error / 0.35, -1.0, 1.0) * speed;
  return {-w, w};
}

WheelCommand DriveTo(const sim::Pose2& pose, sim::Vec2 target, double speed, double wheel_base) {
  const sim::Vec2 d = target - sim::Vec2{pose.x, pose.y};
  const double dist = sim::Norm(d);
  const double error = sim::WrapAngle(std::atan2(d.y, d.x) - pose.theta);
  if (dist < 0.2) {
    // Close in along the heading only: at this range the bearing of a noisy
    // fix swings wildly, and turning on it would make the robot dither.
    const double along = dist * std::cos(error);
    const double v = std::clamp(1.5 * along, -0.15, 0.15);
    return {v, v};
  }
  if (std::abs(error) > 0.6) return TurnTo(pose, std::atan2(d.y, d.x), 0.5 * speed);
  const double v = speed * std::clamp(dist / 0.5, 0.15, 1.0) * std::cos(error);
  // Yaw rate that would remove the error in about half a second.
  const double w = std::clamp(2.0 * error, -1.5, 1.5);
  return {v - 0.5 * w * wheel_base, v + 0.5 * w * wheel_base};
}

std::vector<Message> NewMessages(const Channel& channel, int robot, std::size_t* cursor) {
  return channel.ReceivedSince(robot, cursor);
}

void PositionFilter::Add(double stamp, sim::Vec2 p) {
  if (!valid_) {
    valid_ = true;
    stamp_ = stamp;
    value_ = p;
    return;
  }
  if (stamp <= stamp_) return;
  const double alpha = 1.0 - std::exp(-(stamp - stamp_) / tau_);
  stamp_ = stamp;
  value_ = value_ + alpha * (p - value_);
}

}  // namespace coalesce::behaviors
