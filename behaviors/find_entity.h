// The find-entity information task (Zhang and Parker, IQ-ASyMTRe, the IMS
// auction phase, Fig. 3 and 8): search until a laser fiducial sensor sees the
// target robot, then stop facing it (keeping it in view). Each member first
// turns once on the spot (the fiducial sees 180 degrees ahead), then sweeps
// with obstacle avoidance (behaviors/local_planner.h):
//   - a lawn-mower sweep of the arena when the member has gps and the arena
//     size is given (numbers arena_width, arena_height [m]; the arena spans
//     [0, width] x [0, height]);
//   - otherwise a square spiral out from its start, in the frame of its gps
//     pose or, without gps, of its own odometry increments from the start.
// A waypoint the member makes no progress toward for 5 s (behind a wall,
// inside an obstacle) is skipped; after the last waypoint the sweep restarts.
//
// TaskSpec fields read:
//   target                      the robot id searched for (for messages);
//   numbers (declared with ranges in FindEntityParams()):
//   numbers["target_fiducial"]  the fiducial id its body carries (the world's
//                               RobotDef::fiducial_id, or robot index + 1). When
//                               absent (-1), any fiducial not carried by a member counts;
//   numbers["lane_spacing"]     m between sweep lanes [1.6 x fiducial range] or spiral
//                               rings [0.75 x fiducial range, <= 3];
//   numbers["speed"]            m/s cruise speed [0.4];
//   time_limit                  s; 0: none.
// Done once a member sees the target and faces it within 0.1 rad; the finder
// keeps turning toward it afterwards, the others stop. Failed at time_limit.
#ifndef COALESCE_BEHAVIORS_FIND_ENTITY_H_
#define COALESCE_BEHAVIORS_FIND_ENTITY_H_

#include <map>
#include <string>
#include <vector>

#include "behaviors/local_planner.h"
#include "behaviors/task_behavior.h"

namespace coalesce::behaviors {

// The numeric parameters of find_entity tasks (TaskSpec::numbers) with their
// defaults and ranges: the type's declaration (task_registry.cc), which the
// scenario loader checks and the behavior and its judge read (TaskNumber).
const std::vector<NumberParam>& FindEntityParams();

class FindEntityBehavior final : public TaskBehavior {
 public:
  void Start(double time, const TaskSpec& task, const std::vector<Member>& members) override;
  std::vector<WheelCommand> Step(double time, const std::vector<const sim::RobotReadings*>& readings,
                                 Channel& channel) override;
  BehaviorStatus Status() const override { return status_; }

  // The member that found the target, -1 while searching.
  int Finder() const { return finder_; }
  // The sweep waypoints of a member (its pose frame), for tests.
  const std::vector<sim::Vec2>& Waypoints(int member) const { return members_[member].waypoints; }

 private:
  struct MemberState {
    Member member;
    MotionLimits limits;
    bool gps = false;
    double fiducial_range = 4;
    bool has_pose = false;
    sim::Pose2 est;             // world frame with gps, else start-relative
    bool odom_started = false;
    sim::Pose2 last_odom;
    double odom_stamp = -1, gps_stamp = -1;
    double turned = 0;          // rad turned during the initial scan
    double scan_started = -1;   // s
    bool scanned = false;
    std::vector<sim::Vec2> waypoints;
    size_t next = 0;
    double best_distance = 1e18, progress_time = 0;
    double previous_direction = 0;
    double backing_until = -1;
    double turn_sign = 1;
    std::string phase;
  };

  void UpdatePose(MemberState& m, const sim::RobotReadings& r);
  void PlanSweep(MemberState& m);
  // The target's detection by member `m`, or nullptr; `bearing_body` gets
  // its bearing in the body frame.
  const sim::FiducialDetection* SeeTarget(const sim::RobotReadings& r, double* bearing_body) const;
  WheelCommand Search(double time, MemberState& m, const sim::RobotReadings& r);

  TaskSpec task_;
  double start_time_ = 0;
  int target_fiducial_ = -1;
  double lane_spacing_ = 0;   // 0: derive from the fiducial range
  double speed_ = 0.4;
  std::vector<MemberState> members_;
  std::map<int, int> member_fiducials_;  // fiducial id -> member index
  int finder_ = -1;
  double last_seen_ = -1e18;
  BehaviorStatus status_;
};

}  // namespace coalesce::behaviors

#endif  // COALESCE_BEHAVIORS_FIND_ENTITY_H_
