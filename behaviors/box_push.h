// Cooperative box pushing (Vig and Adams, section V: "two robots form a
// coalition to push a large box through a straight distance of one metre",
// a tightly coupled task with synchronous message passing), optionally with
// a watcher that tracks the box (the pusher-watcher task of their Fig. 1,
// after Gerkey and Mataric).
//
// Members and roles:
// - Pushers: members with a bumper, unless their role is "watcher". Their
//   role names ("push_a", "leader", "") say nothing about where they go:
//   they are placed along the box's rear face by geometry, in the order of
//   their start positions across the push (the right-most pusher, looking
//   along TaskSpec::direction, takes the right-most slot), so no two cross
//   paths. Pushers that come along the face from one side have the slots
//   on their side on their way: one whose straight way runs through a slot
//   that the slot's own pusher, nearer to it, reaches first goes to a point
//   0.5 m behind its own staging point first and passes behind it.
//   Each needs gps or odometry for its own pose.
// - Watcher: the member with role "watcher", or a member without a bumper
//   that has a camera. It stands beside the box (with a pose source) or
//   approaches it by camera alone (without one), stays still, and posts its
//   camera estimate of the box's progress; pushers then believe it instead
//   of their own progress.
//
// Task fields read: goal (the box's expected centre, world frame [m];
// required), direction (unit, world frame), distance [m], time_limit [s],
// color (the box's camera color name), numbers:
//   fiducial      the box's fiducial id (-1: recognise it by color only)
//   box_length    m, extent along the push direction [1.0]
//   box_width     m, extent along the face [1.0]
//   push_speed    m/s, the common pushing speed [0.2]
//   standoff      m, gap between bumper and face while waiting [0.3]
//   stall_time    s, a pusher that advances less than 0.1 m in this long while
//                 pushing is stuck [3]
//   watch_distance m, the watcher's distance from the box [2.5]
//   approach_speed m/s, driving to the staging point [0.4]
//   depart        m, driven straight ahead before turning toward the staging
//                 point, so a pusher that starts in a row of robots (the
//                 40-robot line of the FTC experiment) leaves it without
//                 sweeping its neighbours [0: turn at once]
//   stagger       s, the start of a pusher's approach is delayed by this
//                 much per pusher queued ahead of it: one that starts within
//                 1 m of it, ahead along its way to its staging point (and so
//                 on down the queue), so pushers leaving a packed row one
//                 after another do not run into each other [0: all at once]
//   margin        m, pushed beyond `distance` so that the belief's error (gps
//                 noise, about 2 cm after filtering) still leaves the box at
//                 least `distance` from its start [0.05]
//   (the ones above are declared in BoxPushParams(), with their ranges)
//   moved_before  m, how far the box had already moved along the push when
//                 this coalition took over (set by the task manager after a
//                 repair, not a parameter); added to what its reasons report,
//                 so progress is told from the task's first start [0]
//
// Re-planned push (TaskSpec::blocked, after a repair): a failed former member
// standing behind the rear face (a pusher whose drive died mid-push) takes
// that part of the face; no robot can shove it away (its chassis friction,
// 53 N for the 9 kg pusher, is more than two drives' 50 N). The pushers use
// the widest free span of the face, beside it, with 5 cm clearance: side by
// side when they fit there, else in a column (one behind the other, the
// pusher nearest the face in front, the others pushing on its back), at the
// free span's point nearest the face's middle so that the push turns the box
// least; in a column the pusher at the face, which sees the box, says when it
// is done. In a re-planned push, a pusher whose staging point lies just behind
// it backs up straight to it instead of turning round next to the box and
// the dead robot.
//
// Phases of a pusher: approach (drive to its staging point behind its slot of
// the face, by a side waypoint when it starts in front of the box), align
// (turn perpendicular to the face: the laser's fit of the face when it has a
// laser, else the fiducial's relative heading, else the push direction,
// averaged over the last ten; a camera gives no face orientation, but its
// fixes of the box centre place the staging point, and a pusher is ready only
// once it has seen the box; it goes back to approach when both its gps fix
// and its filtered position are 12 cm off the staging point), wait (posts
// "ready"; the first pusher posts "push" once every pusher and the watcher
// are ready: the synchronizing message), push (common speed, heading held; progress counted from the
// first front bump), done or stalled. Messages: "ready" {slot}, "push"
// {time}, "box_progress" {metres} (watcher), "done" {metres}, "stall"
// {metres}.
#ifndef COALESCE_BEHAVIORS_BOX_PUSH_H_
#define COALESCE_BEHAVIORS_BOX_PUSH_H_

#include <cstddef>
#include <deque>
#include <string>
#include <utility>
#include <vector>

#include "behaviors/task_behavior.h"
#include "behaviors/task_motion.h"

namespace coalesce::behaviors {

// The numeric parameters of box_push tasks (TaskSpec::numbers) with their
// defaults and ranges: the type's declaration (task_registry.cc), which the
// scenario loader checks and the behavior and its judge read (TaskNumber).
const std::vector<NumberParam>& BoxPushParams();

class BoxPushBehavior final : public TaskBehavior {
 public:
  void Start(double time, const TaskSpec& task, const std::vector<Member>& members) override;
  std::vector<WheelCommand> Step(double time, const std::vector<const sim::RobotReadings*>& readings,
                                 Channel& channel) override;
  BehaviorStatus Status() const override { return status_; }

  // What member `i` believes the box moved [m] (its own progress, or the
  // watcher's estimate when it has one); for tests and the recorder.
  double Belief(std::size_t i) const { return agents_.at(i).belief; }
  // Number of "box_progress" messages the watcher posted.
  int WatcherReports() const { return watcher_reports_; }

 private:
  enum class Role { kIdle, kPusher, kWatcher };
  enum class Phase { kApproach, kAlign, kWait, kPush, kDone, kStalled, kIdle };
  // The newest reading of each kind SenseBox has used [s].
  struct SensedStamps {
    double laser = -1, fiducial = -1, camera = -1;
  };
  struct Agent {
    Member member;
    Role role = Role::kIdle;
    Phase phase = Phase::kIdle;
    int slot = -1;                 // pusher's place along the face
    std::size_t cursor = 0;        // channel messages read
    sim::Vec2 box;                 // its estimate of the box centre, world frame
    int box_fixes = 0;
    bool box_seen = false;
    bool box_frozen = false;       // estimate fixed once aligned
    double face_heading = 0;       // rad, world: push heading perpendicular to the face,
                                   // the direction of face_mean once a face was fitted
    sim::Vec2 face_mean;           // running mean of the fits' unit vectors (SenseBox)
    int face_fixes = 0;
    SensedStamps sensed;
    bool laser_fit = false;        // its last laser reading fitted the face
    bool started = false;          // first approach step taken
    bool detour = false;           // still going to the side waypoint
    bool lane_back = false;        // still going to the point behind its slot (PlanLaneBacks)
    bool departing = false;        // still driving straight out of its start row
    double go_at = -1;             // s: when its approach may begin (stagger), -1 not yet known
    bool start_posted = false;
    sim::Vec2 start_at;  // where it started, world frame
    // Every pusher's "start" {x, y, staging x, staging y}, by robot.
    std::vector<std::pair<int, std::vector<double>>> starts;
    sim::Vec2 depart_point;  // where that straight leg ends, world frame
    double phase_since = 0;
    bool ready_posted = false;
    PositionFilter filter;
    bool in_contact = false;
    double contact_s = 0;          // filtered position along the push axis at first bump
    std::deque<std::pair<double, double>> progress_log;  // (time, own progress)
    double own_progress = 0;
    // The box itself while pushing: its fiducial's recent world fixes, and
    // its progress from them against the estimate it was aligned on [m];
    // -1 while there are too few fixes (no fiducial sensor, or not seen).
    std::deque<sim::Vec2> box_track;
    double box_progress = -1;
    double last_fiducial_stamp = -1;
    double watcher_progress = -1;  // last "box_progress" received, -1 none
    double watcher_stamp = -1;
    double belief = 0;
    // Watcher: samples of the box position (its own frame, or world with a pose).
    std::deque<sim::Vec2> samples;
    sim::Vec2 baseline;
    bool has_baseline = false;
    double last_camera_stamp = -1;
    // What it has heard on the channel.
    std::vector<int> ready_from;   // robots that posted "ready"
    bool push_go = false;          // "push" received
    bool peer_done = false;        // "done" received
    bool peer_stalled = false;     // "stall" received
    bool push_posted = false;
  };

  WheelCommand StepPusher(double time, Agent& a, const sim::RobotReadings& r, Channel& channel);
  WheelCommand StepWatcher(double time, Agent& a, const sim::RobotReadings& r, Channel& channel);
  void ReadMessages(double time, Agent& a, const Channel& channel);
  // Refines the agent's box estimate and face heading from its fiducial,
  // camera and laser, each reading once; returns whether a new reading
  // showed the box this step.
  bool SenseBox(Agent& a, const sim::RobotReadings& r, const sim::Pose2& pose);
  sim::Vec2 StagingPoint(const Agent& a) const { return StagingPointFor(a, a.slot); }
  // Where slot `slot` stands by `a`'s estimate of the box.
  sim::Vec2 StagingPointFor(const Agent& a, int slot) const;
  // Whether `a`'s straight way from `p` to its staging point runs through
  // the staging point of slot `slot` (it comes along the face from one side).
  bool PassesSlot(const Agent& a, sim::Vec2 p, int slot) const;
  // Sets lane_back for each pusher whose way runs through a slot that its own
  // pusher (at[j], by agent index) reaches first.
  void PlanLaneBacks(const std::vector<sim::Vec2>& at);
  // Updates a.box_progress from a fresh fiducial fix of the box.
  void TrackBox(Agent& a, const sim::RobotReadings& r, const sim::Pose2& pose) const;
  // Gives each pusher its slot along the face from its first pose reading;
  // false while some pusher has none.
  bool AssignSlotsByGeometry(const std::vector<const sim::RobotReadings*>& readings);
  bool MatchesBox(int fiducial_id, const std::string& color_name) const;
  // Chooses the span of the rear face the pushers use and whether they
  // stand in a column, from the failed members' positions (TaskSpec::blocked).
  void PlanAroundBlocked(const std::vector<sim::Vec2>& blocked);
  // How many pushers are queued ahead of `robot` (stagger), from the
  // "start" messages `a` heard.
  int QueueDepth(const Agent& a, int robot, int limit) const;

  TaskSpec task_;
  double start_ = 0;
  sim::Vec2 dir_{1, 0};
  sim::Vec2 perp_{0, 1};
  double half_length_ = 0.5, half_width_ = 0.5;
  int fiducial_ = -1;
  double approach_speed_ = 0.4, depart_ = 0, stagger_ = 0;
  double push_speed_ = 0.2, standoff_ = 0.3, stall_time_ = 3, watch_distance_ = 2.5, margin_ = 0.05;
  int pushers_ = 0;
  double moved_before_ = 0;
  // The part of the rear face the pushers use [m, across the push, from the
  // box centre, positive to the left]: the whole face unless re-planned.
  double lane_lo_ = -0.5, lane_hi_ = 0.5;
  bool column_ = false;          // pushers one behind another at the lane's centre
  double column_step_ = 0;       // m, from one column place to the next
  bool slots_assigned_ = false;
  bool has_watcher_ = false;
  int watcher_robot_ = -1;
  std::vector<Agent> agents_;
  int watcher_reports_ = 0;
  BehaviorStatus status_;
};

}  // namespace coalesce::behaviors

#endif  // COALESCE_BEHAVIORS_BOX_PUSH_H_
