// Wander and avoid: cruise, curve at random, turn away from anything the
// laser or sonar sees nearer than the avoidance distance, and back off when
// the bumper touches something. It keeps a demo moving; task behaviors come
// with the live allocation loop.
#ifndef COALESCE_BEHAVIORS_WANDER_H_
#define COALESCE_BEHAVIORS_WANDER_H_

#include <cstdint>
#include <utility>
#include <vector>

#include "behaviors/controller.h"
#include "sim/rng.h"

namespace coalesce::behaviors {

struct WanderParams {
  double speed = 0.4;           // m/s, cruise speed of both wheels
  double avoid_distance = 0.7;  // m, range below which the robot turns away
  double turn_speed = 0.3;      // m/s, wheel speed used to turn in place
  double curve_change = 2.0;    // s, mean time between random changes of curvature
  double back_off_time = 0.8;   // s, reversing after a bump
};

class WanderController final : public Controller {
 public:
  // `rng` is the robot's own stream, so robots wander independently and the
  // same seed gives the same walk.
  WanderController(const WanderParams& params, sim::Rng rng);
  WheelCommand Update(double time, const sim::RobotReadings& readings) override;
  void Reset() override;

 private:
  // The nearest reading in the front half of every laser and sonar, split by
  // side: where to turn is decided by the side with more room.
  struct FrontRanges {
    bool any = false;
    double nearest = 1e9;
    double left = 1e9;
    double right = 1e9;
  };
  // ScanFront of `readings`, remembered while the range devices' readings
  // are the ones it was computed from (same readings object, same update
  // count, stamp and validity of each laser and sonar): the controller runs
  // every physics step, the scans change at their own, lower rate.
  const FrontRanges& Front(const sim::RobotReadings& readings);

  WanderParams params_;
  const sim::RobotReadings* front_of_ = nullptr;
  std::vector<std::pair<std::int64_t, double>> front_marks_;
  FrontRanges front_;
  sim::Rng initial_rng_;
  sim::Rng rng_;
  double curvature_ = 0;        // wheel speed difference while cruising, m/s
  double next_curve_change_ = 0;
  double backing_until_ = -1;
  double turn_sign_ = 1;
};

// Replays a fixed list of (time, left, right) commands.
class ScriptController final : public Controller {
 public:
  struct Step {
    double at = 0;  // s
    WheelCommand command;
  };
  explicit ScriptController(std::vector<Step> steps);  // sorted by time
  WheelCommand Update(double time, const sim::RobotReadings& readings) override;
  void Reset() override {}

 private:
  std::vector<Step> steps_;
};

}  // namespace coalesce::behaviors

#endif  // COALESCE_BEHAVIORS_WANDER_H_
