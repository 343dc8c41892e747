// Small pieces the task behaviors share: a member's own pose from its gps or
// odometry, where a sensed range and bearing lie in the world, and
// point-to-point wheel commands. Everything works from sensor readings and a
// member's type only (no ground truth, no engine type).
#ifndef COALESCE_BEHAVIORS_TASK_MOTION_H_
#define COALESCE_BEHAVIORS_TASK_MOTION_H_

#include <cstddef>
#include <optional>
#include <vector>

#include "behaviors/controller.h"
#include "behaviors/task_behavior.h"
#include "sim/geometry.h"
#include "sim/sensor_readings.h"
#include "sim/world_def.h"

namespace coalesce::behaviors {

// Whether the member's type carries a device of `kind`.
bool HasDevice(const sim::RobotTypeDef* type, sim::DeviceKind kind);

// The member's own pose [world frame] from its first valid gps, else its
// odometry; nullopt when it has neither (yet).
std::optional<sim::Pose2> OwnPose(const sim::RobotReadings& readings);

// The world point at `range` [m] and `bearing` [rad, sensor frame] from the
// sensor of `device` on a robot at `body_pose` [world frame] (the device's
// mount composed with the body pose).
sim::Vec2 SensedPoint(const sim::Pose2& body_pose, const sim::DeviceReading& device, double range,
                      double bearing);

// Distance [m] from a body's origin to its front edge along +x (half the
// length of a box, the radius of a circle).
double FrontReach(const sim::RobotTypeDef* type);
// Half the body's extent across its heading [m] (0.2 without a type).
double SideReach(const sim::RobotTypeDef* type);

// Wheel commands that turn in place toward world heading `heading` [rad],
// at most `speed` [m/s] per wheel.
WheelCommand TurnTo(const sim::Pose2& pose, double heading, double speed);

// Wheel commands that drive toward `target` [world frame] at up to `speed`
// [m/s]: turn in place while the target is more than 35 degrees off the
// heading, otherwise drive forward with proportional steering, slowing within
// half a metre, and within 0.2 m only moving along the heading (forward or
// back) onto the target's projection.
WheelCommand DriveTo(const sim::Pose2& pose, sim::Vec2 target, double speed, double wheel_base);

// The messages of `channel` for `robot` that arrived since `*cursor` (an
// index into its inbox, advanced past them): Channel::ReceivedSince.
std::vector<Message> NewMessages(const Channel& channel, int robot, std::size_t* cursor);

// A low-pass filter of a pose's position (first order, time constant `tau`
// [s]), for progress and stall estimates from noisy gps fixes.
class PositionFilter {
 public:
  explicit PositionFilter(double tau = 0.4) : tau_(tau) {}
  // Feeds a fix taken at `stamp` [s]; fixes with an old stamp are ignored.
  void Add(double stamp, sim::Vec2 p);
  bool valid() const { return valid_; }
  sim::Vec2 value() const { return value_; }

 private:
  double tau_;
  bool valid_ = false;
  double stamp_ = 0;
  sim::Vec2 value_;
};

}  // namespace coalesce::behaviors

#endif  // COALESCE_BEHAVIORS_TASK_MOTION_H_
