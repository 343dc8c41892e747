// The live loop's fault monitor: how a coalition notices that one of its
// members broke, from what the members themselves observe. It is never told
// which fault was injected; it sees the wheel commands the task manager gave
// and each robot's own sensor readings.
//
// Two symptoms:
// - A stalled drive. Over a sliding window of `stall_window` seconds in
//   which the robot was commanded to move on at least 80 % of the steps (a
//   dead drive's behavior keeps trying), the motion measured from the
//   robot's own pose source (odometry when it works, else gps; the means of
//   the first and of the last `average` seconds of samples, so gps noise
//   averages out) is compared with the commanded motion between the mean
//   times of those two ends (the integral of the commanded forward speed
//   (l + r) / 2 and yaw rate (r - l) / wheel_base). A robot that was told
//   to move at least kMinCommandedTranslation m (over a window with forward
//   motion commanded on at least 80 % of its steps: a drive's start-up lag
//   is most of a short drive) or kMinCommandedRotation rad and moved less
//   than kStallFraction of it (at least kMinTranslationThreshold m /
//   kMinRotationThreshold rad), and did not
//   clearly translate or turn otherwise, is suspect; so is none whose
//   bumper touches something on the side it drives toward that its drive
//   cannot shove (blocked: a wall, a crate, a robot; NoteBodies tells which
//   bodies are light enough to give way, a puck, and pressing on one of
//   those is no block: a forager that died carrying has its puck at its
//   bumper). A healthy robot pushing against something it cannot move looks
//   the same, so a suspect is probed: for `probe_time` seconds it is
//   commanded the opposite motion (back off at `probe_speed`; or, for a
//   stalled turn, back off at `probe_speed` while turning the other way at
//   half that wheel speed: a body that cannot turn is mostly wedged against
//   a corner). The probe's motion is measured like a window's (averaged
//   ends) against the probe's command between the mean times of those ends;
//   a robot whose motion, as fractions of that translation and of that turn
//   added together, reaches one half, and that moved more than gps noise
//   (kMinTranslationThreshold or kMinRotationThreshold), is healthy (it was
//   blocked, not broken); one that does not is stalled.
//
//   The bound: a dead drive whose behavior keeps commanding motion, not
//   pressed on anything it cannot shove, is found stalled within
//   stall_window + probe_time + one pose period of the fault (3.6 s with the
//   defaults and a 10 Hz gps). One pressed on a wall, crate or robot is
//   found when its behavior turns away or gives up (the watchdog probe).
// - A silent device. A device whose last reading is older than
//   `silent_periods` periods (1 / rate, rate from DeviceDef "rate" [10 Hz])
//   has stopped producing readings (a pure resource such as an arm or comm
//   reports its presence on every update). Once silent, it stays lost.
//
// Robots without a working pose source are not checked for stalls (their
// silent gps or odometry is itself a detected fault).
#ifndef COALESCE_BEHAVIORS_FAULT_MONITOR_H_
#define COALESCE_BEHAVIORS_FAULT_MONITOR_H_

#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "behaviors/controller.h"
#include "sim/sensor_readings.h"
#include "sim/world.h"
#include "sim/world_def.h"

namespace coalesce::behaviors {

// The thresholds are the scenario key `fault_monitor:` (scenarios/README.md,
// behaviors/live/monitor_keys.h); these defaults hold when it is left out.
struct FaultMonitorOptions {
  bool enabled = false;       // the live loop runs it when the scenario has `faults:`
  double stall_window = 2.0;  // s of commanded motion before a robot is suspect
  double average = 0.5;       // s of pose samples averaged at each end of a window
  double probe_time = 1.5;    // s
  double probe_speed = 0.2;   // m/s wheel speed of the probe
  double silent_periods = 5;  // device periods without a reading before it is lost
};

// A fault the monitor noticed on one robot.
struct FaultDetection {
  int robot = -1;
  // "stalled" | "silent_device" (faults), or "probe_started" | "probe_cleared"
  // (a suspect's drive probe began, or showed a healthy drive: no fault).
  std::string how;
  std::string device;  // the silent device's name ("" for a stall)
  std::string kind;    // the silent device's kind
  std::string detail;  // what was measured, in words
};

class FaultMonitor {
 public:
  // Minimum commanded motion over a window that counts as "told to move".
  static constexpr double kMinCommandedTranslation = 0.18;  // m
  static constexpr double kMinCommandedRotation = 0.4;      // rad
  // A suspect moved less than this fraction of what it was commanded...
  static constexpr double kStallFraction = 0.35;
  // ...and less than these absolute amounts (gps noise is ~5 cm).
  static constexpr double kMinTranslationThreshold = 0.12;  // m
  static constexpr double kMinRotationThreshold = 0.15;     // rad

  // `def` must outlive the monitor (robot types give wheel bases and device
  // rates).
  FaultMonitor(const sim::WorldDef& def, FaultMonitorOptions options);

  // Which bodies a robot's drive shoves aside (`bodies` is World::Bodies();
  // objects whose floor friction is under kShovedFraction of the robot
  // type's max_force): pressing on one does not make a robot blocked.
  // Without it every bumper contact blocks.
  void NoteBodies(const std::vector<sim::BodyState>& bodies);
  // Of its drive force: a body with less floor friction gives way (a 0.2 kg
  // puck needs 1 N of a 25 N drive; a 10 kg crate 49 N).
  static constexpr double kShovedFraction = 0.25;

  // One observation of robot `robot` at simulated time `time` [s]:
  // `commanded` is what its wheels were told over the step that just ended,
  // `driven` whether a task drives it (only driven robots are checked for
  // stalls; an undriven robot's history is dropped), `readings` its own
  // sensors now. Appends what it noticed to `out`; a robot is reported once
  // per symptom and device.
  void Observe(double time, int robot, const WheelCommand& commanded, bool driven,
               const sim::RobotReadings& readings, std::vector<FaultDetection>* out);

  // Whether robot `robot` is being probed now, and the probe's command.
  bool Probing(int robot) const;
  WheelCommand ProbeCommand(int robot) const;

  // Devices found silent on robot `robot` (names, in detection order).
  const std::vector<std::string>& LostDevices(int robot) const;
  // Whether robot `robot`'s drive was found stalled.
  bool Stalled(int robot) const;
  // The mean of the pose samples held for `robot` (position, and heading as
  // a mean direction); nullopt when none. Once it is found stalled these are
  // the probe's, over which it barely moved: where it stands, to about a
  // centimetre instead of one gps fix's 5 cm.
  std::optional<sim::Pose2> MeanPose(int robot) const;
  // Forgets the stall history of `robot` (a new behavior starts with it).
  void ResetMotion(int robot);
  // Probes robot `robot` now, whatever its history: it is commanded to back
  // off at probe_speed for probe_time (the coalition-level watchdog, when a
  // behavior gives up: was it a member's drive?). False when the robot has
  // no working pose source, is already found stalled, or is being probed.
  bool StartProbe(double time, int robot, const sim::RobotReadings& readings);

 private:
  struct Sample {
    double time = 0;
    sim::Pose2 pose;
  };
  struct CommandSample {
    double time = 0;
    double v = 0;  // m/s
    double w = 0;  // rad/s
  };
  struct RobotState {
    double wheel_base = 0.3;
    double max_force = 25;  // N, its drive's
    std::deque<Sample> poses;
    std::deque<CommandSample> commands;
    double last_stamp = -1;
    std::string source;  // device the samples came from
    bool probing = false;
    double probe_start = 0;
    WheelCommand probe;
    double probe_v = 0, probe_w = 0;  // |m/s|, |rad/s| the probe commands
    std::string suspicion;  // what the window measured
    bool stalled = false;
    std::vector<std::string> lost;  // silent devices, in detection order
  };

  // The measured net translation [m] and |rotation| [rad] of the samples in
  // [from, to], from averaged ends, and the mean times of the two ends
  // (t0, t1 may be null); false with too few samples.
  bool Measured(const RobotState& s, double from, double to, double* translation,
                double* rotation, double* t0, double* t1) const;
  void CheckDevices(double time, int robot, const sim::RobotReadings& readings,
                    std::vector<FaultDetection>* out);
  // Whether a bumper contact on the side it drives toward (forward or
  // back) is with something its drive cannot shove.
  bool Blocked(const RobotState& s, const sim::RobotReadings& readings, bool forward) const;
  // Ends a probe: stalled or cleared, from its motion since probe_start.
  void EndProbe(double time, int robot, std::vector<FaultDetection>* out);
  void CheckStall(double time, int robot, const WheelCommand& commanded,
                  const sim::RobotReadings& readings, std::vector<FaultDetection>* out);

  const sim::WorldDef* def_;
  FaultMonitorOptions options_;
  std::vector<RobotState> robots_;
  std::vector<double> body_drag_;  // N of floor friction per body; infinite: not shoved
};

}  // namespace coalesce::behaviors

#endif  // COALESCE_BEHAVIORS_FAULT_MONITOR_H_
