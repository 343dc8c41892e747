// The live loop's jam monitor: robots of different coalitions that stand
// each other off (two teams head on in a corridor, a robot pressed against a
// dead one) are noticed, reported and, where a rule can, resolved.
//
// Detection: a robot makes no progress when its net motion over the last
// `window` seconds stays under `progress` m. Two robots are jammed when both
// make no progress, their bodies are within `proximity` m of each other
// (centre distance less both radii: contact or close; against a dead robot
// within the local planner's standoff, its clearance plus the free path a
// sector needs, 0.6 m by default, where a blocked healthy robot stops), at least one of them
// was trying to move on most steps of the window (the live loop counts every
// robot a running task drives: a blocked local planner stops, so its command
// does not tell), and they are not of the same coalition
// (a behavior coordinates its own members). Jammed pairs that share a robot
// form one jam. A jam starts `window` seconds before it is detected.
//
// Cause: "dead_robot" when a jammed robot was found faulty, "idle_robot"
// when one is driven by no task, else "robots".
//
// The yield rule (cause "robots" between two or more coalitions): the
// robots of the jam are ordered with those whose coalition cannot yield
// first (it holds or pushes objects: one that can yield would otherwise wait
// on it for nothing), then by their task's priority (higher first), then by
// robot id; the first robot's coalition goes on, every other
// coalition in the jam yields if it can (a navigate coalition; one holding
// or pushing objects is reported, never made to back off). Each member of a yielding coalition backs off
// to `backoff` m from the jam place (directly away from it, with local
// avoidance; a member already farther waits where it is) and waits there
// until every member of the coalition that goes on is at least `clear` m
// from the jam place (it went through), its task ended, or `timeout`
// seconds passed. Then the yielders' behaviors drive them again.
//
// An idle robot in the way (cause "idle_robot": a robot no task drives,
// standing by its idle controller, with no script) steps aside: it drives
// `aside` m (or half that where a full step would leave it less than 10 cm
// from another robot) across the nearest driven robot's heading, to the side
// it already stands on unless only the other has room (inside the arena's
// walls), with local avoidance,
// and stands there again (resolution "stepped_aside" once every such robot is
// there, or after `timeout`). Meanwhile that driven robot, if it may yield,
// backs off 0.4 m and waits, so that it does not pin the idle one. A
// robot that moves by a controller or script of its own is left alone, so a
// scenario's walker or wanderer is never moved by the monitor.
//
// Against a dead robot (cause "dead_robot") nobody can go on: a healthy
// navigate member pressed against it backs straight away from the dead
// robot by `dead_backoff` m (resolution "backed_off" once there, or after
// `timeout`), so that its behavior, no longer pressed against the body,
// can steer round it. Its standstill meanwhile is no stall of its drive.
//
// Frames and units: world frame, metres, seconds. Reads positions, commands
// and readings only; no engine types.
#ifndef COALESCE_BEHAVIORS_JAM_MONITOR_H_
#define COALESCE_BEHAVIORS_JAM_MONITOR_H_

#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "behaviors/controller.h"
#include "behaviors/local_planner.h"
#include "sim/geometry.h"
#include "sim/sensor_readings.h"

namespace coalesce::behaviors {

// Scenario key `jams:` (scenarios/README.md); the defaults are the documented ones.
struct JamOptions {
  bool enabled = true;     // jams are watched for in every run with tasks
  double window = 3.0;     // s without progress before a jam
  double progress = 0.2;   // m of net motion over the window that is progress
  double proximity = 0.3;  // m between two bodies that counts as close
  double backoff = 2.0;    // m from the jam place a yielding member backs off to
  double clear = 1.8;      // m every robot going on must be from the jam place
  double dead_backoff = 0.6;  // m a member pressed against a dead robot backs away: more than a body length
  double timeout = 20;     // s a yield lasts at most
  double aside = 1.0;      // m an idle robot in the way steps aside: a body and its clearance each side
};

// One robot as the monitor sees it at a step.
struct JamRobot {
  std::string id;
  sim::Pose2 pose;          // world frame
  double radius = 0.3;      // m, bounding circle
  int task = -1;            // the running task driving it, -1 none
  double priority = 0;      // that task's priority
  bool failed = false;      // found faulty (a dead robot)
  bool trying = false;      // trying to move (the live loop: driven by a running task)
  bool can_yield = false;   // its behavior may be paused to back off (navigate)
  bool can_step_aside = false;  // idle, standing by its idle controller: may be moved aside
};

// A jam, for events.jsonl (type "jam") and summary.json's `jams` list.
struct JamRecord {
  int id = 0;                   // 1, 2, ... in detection order
  double start = 0;             // s: the standstill began (detection less window)
  double detected_at = 0;       // s
  double end = -1;              // s: resolved or dissolved; -1: lasted to the end
  sim::Vec2 place;              // the jammed robots' centroid
  std::vector<int> robots;      // robot indices, ascending
  std::string cause;            // "robots" | "dead_robot" | "idle_robot"
  int goes_on = -1;             // task index that goes on under the yield rule, -1 none
  std::vector<int> yielding;    // task indices that yield
  std::vector<int> aside;       // idle robots told to step aside
  std::string resolution;       // "yield" (the rule resolved it), "backed_off" (from a dead
                                // robot), "stepped_aside" (an idle robot made way),
                                // "dissolved", "" while open
};

class JamMonitor {
 public:
  explicit JamMonitor(JamOptions options) : options_(options) {}

  // The arena [0, width] x [0, height] (world frame, m): an idle robot never
  // steps aside beyond its walls. Unset, anywhere.
  void SetArena(double width, double height) { arena_ = sim::Vec2{width, height}; }

  // One step: `robots` has one entry per robot of the world, in world order.
  // Returns the jams detected at this step (also kept in Jams()).
  std::vector<JamRecord> Observe(double time, const std::vector<JamRobot>& robots);

  // Whether robot `robot` yields now, and the command that backs it off or
  // holds it (from its own range readings, for local avoidance).
  bool Yielding(int robot) const;
  WheelCommand YieldCommand(int robot, const sim::RobotReadings& readings,
                            const MotionLimits& limits) const;
  // Whether idle robot `robot` is stepping aside now, and the command that
  // takes it there (local avoidance from its own range readings).
  bool SteppingAside(int robot) const { return asides_.count(robot) > 0; }
  WheelCommand StepAsideCommand(int robot, const sim::RobotReadings& readings,
                                const MotionLimits& limits) const;
  // Whether robot `robot` is jammed against a dead robot now (blocked, so its
  // standstill says nothing about its drive).
  bool BlockedByDead(int robot) const;

  const std::vector<JamRecord>& Jams() const { return jams_; }

 private:
  struct Sample {
    double time = 0;
    sim::Vec2 position;
    bool trying = false;
  };
  struct Yield {
    int jam = -1;              // index into jams_
    double since = 0;          // s
    std::map<int, sim::Vec2> retreat;  // robot -> where it waits
  };

  bool Stuck(int robot) const;
  bool MostlyTrying(int robot) const;
  void UpdateOpenJams(double time, const std::vector<JamRobot>& robots);
  void StartYield(double time, int jam, const std::vector<JamRobot>& robots);
  void StartBackOff(double time, int jam, const std::vector<JamRobot>& robots);
  bool BackedOff(const JamRecord& jam, double time) const;
  void StartStepAside(double time, int jam, const std::vector<JamRobot>& robots);
  sim::Vec2 AsidePoint(int r, int blocked, const std::vector<JamRobot>& robots) const;
  bool SteppedAside(const JamRecord& jam, double time) const;

  JamOptions options_;
  std::vector<std::deque<Sample>> samples_;
  std::vector<JamRobot> now_;
  std::vector<JamRecord> jams_;
  std::vector<int> open_;               // indices into jams_ not yet ended
  std::map<int, Yield> yields_;         // yielding task -> its yield
  struct Aside {
    double since = 0;    // s
    sim::Vec2 point;     // where it stands again, world frame
  };
  std::map<int, Aside> asides_;         // idle robot stepping aside -> where to
  std::optional<sim::Vec2> arena_;      // m: width, height; none: no walls
};

}  // namespace coalesce::behaviors

#endif  // COALESCE_BEHAVIORS_JAM_MONITOR_H_
