// Sentry duty (Vig and Adams, section V): members go to fixed posts and
// watch an area for motion with their laser range finders; the coalition
// shares one area but each member watches on its own ("in between a
// tightly-coupled and a loosely-coupled task").
//
// Each member: go to its post (TaskSpec::posts[i] for member i; a member
// without a post keeps its start position), turn to the watch heading, stand
// still for a moment, then compare each new laser scan with the previous one
// (sim::DetectMotion). Comparing only scans taken while standing still keeps
// its own motion out. Changes near a teammate (from the teammates' "pose"
// messages, posted every half second) are the coalition itself and ignored.
// A change anywhere else is an intruder: the member posts "intruder" {x, y,
// time} with the mean of the changed beams' nearer endpoints (where the
// moving thing is) and the task is done.
//
// The watched area (the paper's "monitor a particular area for motion"):
// TaskSpec::goal (the scenario's `place`) with radius goal_radius [m]. With
// one, only changes inside that circle count, so robots busy with other tasks
// elsewhere in the arena are not intruders; without one, any change that is
// not a teammate counts.
//
// Watch heading, in order of preference: numbers "heading" (rad, world), the
// watched area's centre, the point (numbers "centre_x", "centre_y"), the arena centre (numbers
// "arena_width"/2, "arena_height"/2), the posts' centroid (two or more
// posts), else the member's heading on arrival.
// Further numbers: motion_threshold (m, range change that counts [0.2]),
// settle (s, standing still before the first reference scan [0.5]),
// detect_within (m, the judge's tolerance [1]); declared with ranges in
// SentryParams().
// time_limit (s): failed when reached ("no intruder"). Every member needs a
// laser and gps or odometry.
//
// After a repair (TaskSpec::blocked: where failed former members stand): a
// post within 0.6 m of one (the robot whose laser died still stands on it)
// moves 0.6 m from that robot, across the watch direction on the side the
// member comes from, turned toward the watched area in steps of 11.25
// degrees as far as the member's straight drive there still passes the
// robot's centre 0.5 m off, and changes within
// 0.7 m of one are the coalition's, like a teammate's.
#ifndef COALESCE_BEHAVIORS_SENTRY_H_
#define COALESCE_BEHAVIORS_SENTRY_H_

#include <cstddef>
#include <optional>
#include <vector>

#include "behaviors/task_behavior.h"
#include "behaviors/task_motion.h"

namespace coalesce::behaviors {

// The numeric parameters of sentry tasks (TaskSpec::numbers) with their
// defaults and ranges: the type's declaration (task_registry.cc), which the
// scenario loader checks and the behavior and its judge read (TaskNumber).
const std::vector<NumberParam>& SentryParams();

class SentryBehavior final : public TaskBehavior {
 public:
  void Start(double time, const TaskSpec& task, const std::vector<Member>& members) override;
  std::vector<WheelCommand> Step(double time, const std::vector<const sim::RobotReadings*>& readings,
                                 Channel& channel) override;
  BehaviorStatus Status() const override { return status_; }

  // The intruder's estimated position [world frame, m] and the time [s] it
  // was detected; nullopt before a detection.
  std::optional<sim::Vec2> Estimate() const { return estimate_; }
  double DetectionTime() const { return detection_time_; }
  // Number of members standing watch now.
  int Watching() const;

 private:
  enum class Phase { kGo, kFace, kSettle, kWatch, kIdle };
  struct Teammate {
    int robot = -1;
    sim::Vec2 at;
  };
  struct Agent {
    Member member;
    Phase phase = Phase::kGo;
    double phase_since = 0;
    bool has_post = false;
    sim::Vec2 post;
    bool post_cleared = false;     // ClearOfBlocked applied (needs its first pose)
    double heading = 0;
    bool heading_set = false;
    std::size_t cursor = 0;
    PositionFilter filter{0.3};
    double last_pose_post = -1;
    sim::RangeScan previous;       // last scan taken while still
    double previous_stamp = -1;
    std::vector<Teammate> mates;   // latest "pose" of each teammate
  };

  WheelCommand StepAgent(double time, Agent& a, const sim::RobotReadings& r, Channel& channel);
  // The post moved clear of any failed former member standing near it, for
  // a member coming from `from`.
  sim::Vec2 ClearOfBlocked(sim::Vec2 post, sim::Vec2 from) const;

  TaskSpec task_;
  double start_ = 0;
  double threshold_ = 0.2, settle_ = 0.5;
  std::optional<double> heading_;
  std::optional<sim::Vec2> centre_;
  std::optional<sim::Vec2> area_;  // watched area centre, world frame [m]
  double area_radius_ = 0;         // m
  std::vector<Agent> agents_;
  std::optional<sim::Vec2> estimate_;
  double detection_time_ = -1;
  BehaviorStatus status_;
};

}  // namespace coalesce::behaviors

#endif  // COALESCE_BEHAVIORS_SENTRY_H_
