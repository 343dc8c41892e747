// Controllers turn one robot's sensor readings into wheel commands. They see
// only sim's sensor readings (sim/sensor_readings.h), never an engine type,
// so the same controller drives a robot on any backend.
#ifndef COALESCE_BEHAVIORS_CONTROLLER_H_
#define COALESCE_BEHAVIORS_CONTROLLER_H_

#include "sim/sensor_readings.h"

namespace coalesce::behaviors {

// Wheel surface speeds [m/s]; the world clamps them to the robot's maximum.
struct WheelCommand {
  double left = 0;
  double right = 0;
};

class Controller {
 public:
  virtual ~Controller() = default;
  // Called once per physics step at simulated time `time` [s] with the
  // robot's latest readings (devices update at their own rates).
  virtual WheelCommand Update(double time, const sim::RobotReadings& readings) = 0;
  // Back to the state at construction (the world was reset).
  virtual void Reset() = 0;
};

}  // namespace coalesce::behaviors

#endif  // COALESCE_BEHAVIORS_CONTROLLER_H_
