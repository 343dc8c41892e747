// Local obstacle avoidance shared by the task behaviors: a polar histogram of
// free path length built from every laser and sonar scan of one robot (a
// vector-field-histogram variant), the choice of the free sector nearest the
// goal direction, and the wheel commands that steer into it, slowing down
// near obstacles. Engine-neutral: reads sensor readings only.
//
// Frames: everything here is in the robot body frame (x forward, y left,
// angles CCW from +x in rad); points are metres from the body origin.
#ifndef COALESCE_BEHAVIORS_LOCAL_PLANNER_H_
#define COALESCE_BEHAVIORS_LOCAL_PLANNER_H_

#include <vector>

#include "behaviors/controller.h"
#include "sim/geometry.h"
#include "sim/sensor_readings.h"
#include "sim/world_def.h"

namespace coalesce::behaviors {

// The obstacle points one robot's range sensors report (beams that hit
// something), and the angular span the scans cover.
struct ObstacleScan {
  std::vector<sim::Vec2> points;  // body frame [m]
  bool any_sensor = false;        // at least one valid laser or sonar reading
  bool full_circle = false;       // the scans cover every direction
  double covered_min = 0;         // rad, body frame: covered span when !full_circle
  double covered_max = 0;
};

// Collects the hits of every valid laser and sonar reading of `readings`,
// mapped through each device's mount into the body frame.
ObstacleScan CollectObstacles(const sim::RobotReadings& readings);

// Limits of a robot's motion, taken from its type.
struct MotionLimits {
  double radius = 0.3;           // m, bounding circle of the body
  double wheel_base = 0.33;      // m
  double max_wheel_speed = 0.7;  // m/s
  double cruise_speed = 0.5;     // m/s, forward speed in the open
  double clearance = 0.15;       // m, kept between the body and obstacles
  double min_free = 0.45;        // m, free path a sector needs to be admissible
  double slow_distance = 0.8;    // m, free path below which the robot slows down
};
MotionLimits LimitsOf(const sim::RobotTypeDef* type, double cruise_speed);

// Distance [m] the body centre can travel along body-frame direction `psi`
// [rad] before its disc of radius `clearance_radius` meets an obstacle point;
// capped at `cap`.
double FreePath(const ObstacleScan& scan, double psi, double clearance_radius, double cap = 4.0);

// The sector a robot should steer into.
struct SteerChoice {
  bool turn_in_place = false;    // no admissible sector (or the goal lies outside the scans)
  double direction = 0;          // rad, body frame
  double free = 0;               // m, free path along `direction`
};

// Chooses, among 5-degree sectors that the scans cover and whose free path is
// at least `limits.min_free`, the one nearest `goal_bearing` [rad, body
// frame], with a small preference for `previous` (no dithering between two
// equally good sides). Only sectors inside [allowed_min, allowed_max] count
// (a follower keeping its localizer in view). When none is admissible the
// robot turns in place toward the freer side.
SteerChoice ChooseSector(const ObstacleScan& scan, double goal_bearing, const MotionLimits& limits,
                         double previous, double allowed_min = -M_PI, double allowed_max = M_PI);

// Wheel speeds that steer toward `choice`, with the forward speed limited by
// the free path and by `distance_to_goal` [m] (so the robot stops on it).
WheelCommand SteerCommand(const SteerChoice& choice, double distance_to_goal,
                          const MotionLimits& limits);

// Wheel speeds for a forward speed v [m/s] and turn rate w [rad/s], scaled
// down together so neither wheel exceeds the limit.
WheelCommand Wheels(double v, double w, const MotionLimits& limits);

// Composition helpers on planar poses.
sim::Pose2 Compose(const sim::Pose2& a, const sim::Pose2& b);   // a then b (b in a's frame)
sim::Pose2 Between(const sim::Pose2& a, const sim::Pose2& b);   // b in a's frame: a^-1 * b

}  // namespace coalesce::behaviors

#endif  // COALESCE_BEHAVIORS_LOCAL_PLANNER_H_
