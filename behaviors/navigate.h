// The navigate task behavior with cooperative localization (Zhang and Parker,
// IQ-ASyMTRe, section IV and Fig. 4-5): every member drives to its goal with
// local obstacle avoidance (behaviors/local_planner.h). A member with gps
// knows its global pose; a member without gps but with a laser fiducial
// sensor computes its own global pose from a teammate it sees: the teammate's
// global pose arrives over the channel (topic "pose"), the relative pose
// comes from the fiducial detection of the teammate's body. The teammate may
// itself be localized that way, so a line of followers localizes leader ->
// follower 1 -> follower 2 -> ... A follower's estimate is an extended Kalman
// filter (behaviors/localization_filter.h): predicted from its odometry's
// increments, updated from each fiducial detection of its localizer combined
// with the localizer's broadcast pose and covariance. A gps member keeps its
// light blend of gps fixes and odometry and broadcasts that blend's
// steady-state covariance. Followers keep their localizer in the fiducial's field of view
// and within its range (turning toward it first, closing up on it); a
// localizer waits while a follower tracking it falls behind or reacquires it.
//
// TaskSpec fields read:
//   goal, goal_radius      all members go to `goal`, spaced in a line behind it
//                          (member 0 at the goal, member k at k * spacing back
//                          along the approach direction: toward where the
//                          leader started, the mean of its fixes within 0.3 m
//                          of its first); or
//   posts                  one goal per member, in member order (when it has at
//                          least as many entries as there are members);
//   time_limit             s; 0: none;
//   numbers (declared with ranges in NavigateParams(), `coalesce list tasks`):
//   numbers["lost_timeout"]  s a follower may go without its first fix [10]
//                            (and a tracker's report is heard this long);
//   numbers["lost_trace"]    m^2: a follower whose position covariance
//                            trace (sigma_x^2 + sigma_y^2) grew this much
//                            since its last fix is lost [0.0625: twice the
//                            RMS radial error dead reckoning added is then
//                            0.5 m, the slot tolerance of the line
//                            scenarios]. What a fix leaves (a long chain's
//                            inherited uncertainty) is not being lost: the
//                            follower still sees the robot it follows;
//   numbers["spacing"]       m between line slots [1.2];
//   numbers["speed"]         m/s cruise speed [0.5];
//   numbers["replan_after"]  s without getting 0.25 m nearer the goal along
//                            the plan before replanning around what the
//                            member's range sensors see [3];
//   map                      the static map: when the goal is hidden behind
//                            a wall or obstacle, members drive along the
//                            shortest grid path to it (behaviors/grid_planner.h),
//                            the local planner still avoiding robots and
//                            objects; nullptr: straight at the goal.
// Roles: a member with a gps device localizes by gps while that gps reports,
// whatever its role; one without gps, or whose gps is dead, localizes through
// a teammate. Member 0 takes the goal (the task manager puts the member bound
// to "leader" first). A member bound to "spare" (allocation::kSpareRole)
// stands still and counts as arrived. Any other role string is ignored. Member::fiducial_id
// names the fiducial its body carries (-1: robot index + 1, the world's default).
//
// Messages posted (Message::values):
//   "pose"   x, y, theta [m, rad, world], v [m/s], w [rad/s], depth (0 gps, k
//            k-th in a chain), fix_time [s], arrived (0/1), estimate_time [s],
//            then the estimate's covariance (xx, xy, xt, yy, yt, tt) [m^2,
//            m rad, rad^2]; a pose without those six counts as exact
//   "track"  localizer robot, range [m], bearing [rad, body frame], sensor range
//            [m], half field of view [rad], arrived (0/1)
#ifndef COALESCE_BEHAVIORS_NAVIGATE_H_
#define COALESCE_BEHAVIORS_NAVIGATE_H_

#include <deque>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "behaviors/grid_planner.h"
#include "behaviors/local_planner.h"
#include "behaviors/localization_filter.h"
#include "behaviors/task_behavior.h"

namespace coalesce::behaviors {

// PoseFromFiducial (a pose from one fiducial detection) lives with the
// filter, behaviors/localization_filter.h.

// The numeric parameters of navigate tasks (TaskSpec::numbers) with their
// defaults and ranges: the type's declaration (task_registry.cc), which the
// scenario loader checks and the behavior and its judge read (TaskNumber).
const std::vector<NumberParam>& NavigateParams();

class NavigateBehavior final : public TaskBehavior {
 public:
  void Start(double time, const TaskSpec& task, const std::vector<Member>& members) override;
  std::vector<WheelCommand> Step(double time, const std::vector<const sim::RobotReadings*>& readings,
                                 Channel& channel) override;
  BehaviorStatus Status() const override { return status_; }

  // The member's current pose estimate (world frame) and whether it has one;
  // `stamp` [s], if given, gets the simulated time the estimate is for (its
  // last odometry, gps or fiducial update). For tests and the recorder.
  bool PoseEstimate(int member, sim::Pose2* pose, double* stamp = nullptr) const;
  // Whether the member's estimate comes from the localization filter now (it
  // localizes through a teammate, not by gps) and, if so, its covariance
  // (x, y, theta). For the task manager's error statistics and tests.
  bool Filtered(int member, Matrix3* covariance = nullptr) const;
  // The member index a follower last localized through, -1 if none.
  int Localizer(int member) const;
  // How often the member planned its path to the goal over the static map
  // (the first plan counts); 0 when it never needed one.
  int Plans(int member) const;

 private:
  struct PoseMessage {
    bool ok = false;
    double time = 0;        // s, when posted
    sim::Pose2 pose;
    double v = 0, w = 0;
    int depth = 0;
    double fix_time = 0;
    bool arrived = false;
    double estimate_time = 0;
    Matrix3 covariance = Matrix3::Zero();
  };
  struct Tracker {
    double time = -1e18;
    double range = 0, bearing = 0, range_limit = 4, half_fov = M_PI / 2;
    bool arrived = false;
  };
  struct MemberState {
    Member member;
    int fiducial_id = -1;
    MotionLimits limits;
    bool gps = false;          // has a gps device and is not cast as a follower
    bool leader_now = false;   // gps reporting this step
    bool spare = false;        // Member::role kSpareRole: stands still, counts as arrived
    // Pose estimate (world frame), valid once has_pose.
    bool has_pose = false;
    sim::Pose2 est;
    double estimate_time = 0;
    sim::Vec2 gps_fix;  // the last gps fix itself (est blends it in)
    // Without gps: the filter holds the estimate (est mirrors its pose).
    LocalizationFilter filter;
    Matrix3 gps_covariance = Matrix3::Zero();  // what a gps member broadcasts
    double fix_trace = 0;  // m^2, the filter's position trace after its last fix
    double fix_time = -1e18;   // s, last gps or fiducial fix
    int depth = 0;
    bool odom_started = false;
    sim::Pose2 last_odom;
    double odom_stamp = -1, gps_stamp = -1, fid_stamp = -1;
    double v = 0, w = 0;
    bool updated = false, fid_pending = false, posted = false;
    // Localization through a teammate.
    int localizer = -1;        // member index
    PoseMessage localizer_pose;
    // The localizer's path (world frame), a point every kTrailStep metres it
    // travelled, oldest first; followed when it is out of sight.
    std::deque<sim::Vec2> trail;
    double reacquire_best = 0, reacquire_progress_time = 0;  // m, s
    double range_limit = 4, half_fov = M_PI / 2;
    // Goal and motion.
    bool goal_set = false;
    sim::Vec2 goal;
    bool arrived = false;
    double previous_direction = 0;
    double backing_until = -1;
    double turn_sign = 1;
    std::map<int, Tracker> trackers;  // by robot index
    std::size_t inbox_cursor = 0;     // Channel::ReceivedSince position
    std::string phase;
    // Global plan to the goal: a distance field rooted at the goal (so the
    // path from wherever the member is reads straight off it), and the
    // progress along it that decides when to replan.
    std::shared_ptr<const DistanceField> plan;
    double plan_best = 0, plan_progress_time = 0;  // m along the plan, s
    int plans = 0;
  };
  enum class FixResult { kFixed, kNone, kDefer };

  void UpdateOdometry(MemberState& m, const sim::RobotReadings& r);
  void UpdateGps(MemberState& m, const sim::RobotReadings& r);
  FixResult TryFiducialFix(double time, int i, const sim::RobotReadings& r, Channel& channel,
                           bool final_pass);
  void PostPose(double time, MemberState& m, Channel& channel);
  void FilterFix(MemberState& m, const sim::FiducialDetection& detection, const sim::Pose2& mount,
                 const PoseMessage& seen_pose, double stamp);
  std::string LostReason(double time, const MemberState& m) const;
  void ReadTracks(double time, MemberState& m, Channel& channel);
  // Sets the members' goals: the posts, or the line's slots (refined from
  // the anchor's fixes near its start, LineOrigin).
  void AssignGoals();
  // Feeds the line anchor's newest position to the mean of its start
  // (kLineOriginRadius) into `origin`; false when the anchor has no new
  // position or has left its start.
  bool LineOrigin(sim::Vec2* origin);
  bool MustWait(double time, const MemberState& m) const;
  WheelCommand Command(double time, MemberState& m, const sim::RobotReadings& r);
  PoseMessage LatestPose(const Channel& channel, int robot, int from) const;
  sim::Vec2 PlannedTarget(double time, MemberState& m, const ObstacleScan& scan);
  void Replan(double time, MemberState& m, const ObstacleScan* scan);

  TaskSpec task_;
  double start_time_ = 0;
  double lost_timeout_ = 10;
  double lost_trace_ = 0.0625;
  double spacing_ = 1.2;
  double speed_ = 0.5;
  double replan_after_ = 3;
  std::vector<MemberState> members_;
  // The line's direction: the mean of the anchor's positions near its start.
  int line_anchor_ = -1;  // member index, -1 not chosen yet
  bool line_fixed_ = false;
  double line_stamp_ = -1;  // s, of the anchor's last position used
  sim::Vec2 line_first_, line_sum_;
  int line_samples_ = 0;
  std::map<int, int> member_of_fiducial_;  // fiducial id -> member index
  std::map<int, int> member_of_robot_;     // robot index -> member index
  BehaviorStatus status_;
};

}  // namespace coalesce::behaviors

#endif  // COALESCE_BEHAVIORS_NAVIGATE_H_
