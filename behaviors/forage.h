// Foraging and cleanup (Vig and Adams, section V): a loosely coupled,
// behavior-based task. Every member searches until its camera sees a puck of
// the task's colour, then gets behind it and pushes it to where it belongs,
// backs off, and searches on. Members do not synchronise; they share on the
// channel: "claim" {x, y} (the puck a member is after, so two do not chase
// the same one), "delivered" {x, y} (a puck put in place), "view" {x, y,
// theta, half fov, reach} (where a member's camera looked from), "search" {x, y} (the cell a
// member is heading for) and "puck" {x, y} (a puck it saw but left to others).
//
// The search: with the static map (TaskSpec::map), a frontier search over
// what the coalition has seen. Each member marks the grid cells inside its
// camera's field of view (85% of its range: blob noise and robots in the way
// at the rim), past no wall, from its own views and the ones it hears; it
// drives, along a shortest path over the map with local avoidance of robots
// and pucks, to the nearest reachable unseen cell, preferring cells 2 m or
// more away from the ones its teammates head for, so they fan out, and
// keeping out of the goal area (cleanup: the strip along the walls) and away
// from reported deliveries unless there is no other way; a puck
// someone reported and nobody claimed comes first. When every reachable
// cell has been seen and pucks are still missing (moved, or lost while
// pushed), the seen grid is cleared and the sweep starts again. Without a
// map (unit tests) it random-walks as before. A searcher stuck for 4 s
// reverses out for 1 s, then random-walks for 2 s.
//
// Getting to a puck: a member drives to the point behind it (or round its
// side) with local avoidance of robots and of the other pucks its camera
// sees (a straight drive shoved a teammate's puck across the room), straight
// in over the last 0.6 m; within 0.1 m of that point, or within 0.2 m with
// the point square to its heading (the last 0.2 m are driven along the
// heading only), it turns to the puck and pushes. While pushing it tracks
// only a blob on its front face (0.3 m): another puck near the goal is not
// taken for its own; while going to it and turning to it, not a blob at a
// teammate's claim or a reported delivery that its estimate is not near
// (it drew the estimate over to a delivered puck, delivered again). A puck
// out of sight for 8 s (1.5 s while pushed; not while turning to face it) is
// given up and reported ("puck") where it was last seen, so the search
// returns there first; one lost within 1.5 m (slid
// off the bumper's side) is looked for by turning once on the spot, toward
// the side it was last seen on. A member after a puck that neither moves
// 0.2 m nor turns 0.5 rad for 3 s (pushing: whose puck gets no 0.2 m nearer
// its place) is wedged, head on with a teammate or one in its lane: it backs
// off and leaves that puck for 3 s plus 2 s per place in the coalition, so
// two wedged members do not meet on it again, and reports it for the others.
//
// After a repair (TaskSpec::blocked and blocked_heading: where failed former
// members stand and face): the point in front of each is searched first,
// from 0.8 m ahead of it (a member that died carrying left its puck at its
// bumper, hidden from behind and beside it). A puck whose straight push
// would run into a dead robot (its body within 3 cm of the pusher's path) is
// slid along that robot's face first (Phase::kClear), away from the side
// the pusher is on unless a wall is within 1.2 m that way: the pusher stands
// beside the face, turns along it, and drives along it with its side
// rubbing the face (the bumper says when; without contact it steers for a
// line 2 cm into the face), so the puck sits a puck radius from the
// bumper's corner (where the estimate is put once the bumper has passed it
// and the camera, at its edge there, lost the puck); once the puck is free and
// the pusher's rear is 0.1 m past the face's end (its turn out swings that
// corner toward the face), it drives out 0.6 m from the face, then, with the
// map, along a grid path that keeps out of the puck and the dead robots to
// the point behind the puck, steered without stops (without a map: to 0.6 m
// beyond the puck), and approaches it as usual. A wedged slide is tried the
// other way next. A puck's estimate is the mean of its last four fixes, none
// from before a gap of 0.5 s in sight (the puck may have moved meanwhile).
//
//   forage   pushes pucks into the goal area: TaskSpec::goal (centre, world
//            frame [m], required) and goal_radius [m]; a puck counts as
//            delivered when its estimate is within half the goal radius of
//            the centre, so the puck itself lies well inside the area.
//            Pucks within that or near a reported delivery are left alone.
//            A member pushing a puck that is already inside the area by
//            0.25 m stops there when a reported delivery lies in the path
//            its body sweeps next, so it does not shove that puck back out,
//            and one backing off turns at once instead of reversing into a
//            reported delivery. (The random walk itself does not avoid them.)
//   cleanup  pushes pucks to the nearest wall of the arena, whose extent
//            comes from numbers "arena_width" and "arena_height" (m, arena
//            [0, w] x [0, h]; required); delivered when the puck's estimate
//            is within half of goal_radius of that wall (so the puck itself
//            is surely within goal_radius).
//
// Task fields read: count (pucks to deliver; done when the members believe
// that many were delivered), time_limit [s] (failed when reached), color
// (the pucks' camera color name; "" accepts any named blob), numbers
// (push_speed and speed declared with ranges in ForageParams()):
//   seed        random-walk stream seed [0], the run's (not a parameter);
//               each member's stream is DeriveStream(seed, task id + "/" + member id)
//   push_speed  m/s while pushing a puck [0.25]
//   speed       m/s cruising in the random walk [0.35]
// Every member needs a camera and gps or odometry; obstacle avoidance uses
// any laser or sonar it has (during the random walk only).
#ifndef COALESCE_BEHAVIORS_FORAGE_H_
#define COALESCE_BEHAVIORS_FORAGE_H_

#include <cstddef>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "behaviors/task_behavior.h"
#include "behaviors/local_planner.h"
#include "behaviors/task_motion.h"
#include "behaviors/wander.h"

namespace coalesce::behaviors {

// The numeric parameters of forage and cleanup tasks (TaskSpec::numbers) with
// their defaults and ranges: the types' declaration (task_registry.cc), which
// the scenario loader checks and the behavior and its judge read (TaskNumber).
const std::vector<NumberParam>& ForageParams();

class ForageBehavior final : public TaskBehavior {
 public:
  // `cleanup`: push to the nearest wall instead of the goal area.
  explicit ForageBehavior(bool cleanup) : cleanup_(cleanup) {}
  void Start(double time, const TaskSpec& task, const std::vector<Member>& members) override;
  std::vector<WheelCommand> Step(double time, const std::vector<const sim::RobotReadings*>& readings,
                                 Channel& channel) override;
  BehaviorStatus Status() const override { return status_; }

  // Deliveries the best-informed member believes were made ("delivered" posts heard).
  int Delivered() const { return delivered_; }

 private:
  enum class Phase { kSearch, kApproach, kAlign, kPush, kBackOff, kIdle, kClear };
  // A face of a failed former member (TaskSpec::blocked) that a puck lies
  // against: outward normal `n`, the face's line along `t` (the way the
  // puck is slid), `face` = Dot(q, n) on the face, `end` = Dot(q, t) of the
  // face's far end.
  struct PinFace {
    sim::Vec2 n, t;
    double face = 0, end = 0;
    sim::Vec2 centre;     // the dead robot's
    double end_base = 0;  // m from its centre to the face's ends
  };
  struct Claim {
    int robot = -1;
    sim::Vec2 at;
    double time = 0;
  };
  struct Agent {
    Member member;
    Phase phase = Phase::kSearch;
    double phase_since = 0;
    std::unique_ptr<WanderController> wander;
    std::size_t cursor = 0;
    sim::Vec2 puck;               // the target puck's estimate, world frame
    int puck_fixes = 0;
    sim::Vec2 puck_local;         // its last camera fix in the body frame
    double puck_seen = -1;        // s, last time the camera saw it
    bool detour = false;
    double last_claim = -1;
    double turn_sign = 1;
    // What it heard: the others' latest claims, and every delivery.
    std::vector<Claim> claims;
    // The search: cells seen (by it or a teammate it heard), the others'
    // search goals ("search", robot in Claim::robot), pucks reported.
    std::vector<char> seen;
    std::vector<Claim> goals;
    std::vector<Claim> reported;
    int goal_cell = -1;
    bool goal_is_report = false;  // heading for a reported puck, not an unseen cell
    bool goal_is_hint = false;    // ...for the puck of a failed former member
    Claim hint;                   // that one (robot -1 - its index in TaskSpec::blocked)
    std::vector<sim::Vec2> path;
    double last_plan = -1e9, last_view = -1e9, last_view_post = -1e9, last_report = -1e9;
    sim::Vec2 progress_at;
    double progress_since = 0;
    double steer = 0;           // last local-planner direction [rad, body]
    double wander_until = -1;   // s: random walk out of a spot it is stuck in
    double look_until = -1;     // s: turning on the spot for a puck lost close by...
    double look_sign = 1;       // ...this way (+: left)
    // Wedged while after a puck: where and when it last moved or turned,
    // and the puck it then leaves alone for a while.
    sim::Pose2 moved_at;
    double moved_since = 0;
    double moved_gap = 0;       // m, the pushed puck's distance to its place then
    Phase moved_phase = Phase::kSearch;
    sim::Vec2 ignore_at;
    double ignore_until = -1;
    // Sliding a puck off a dead robot's face (Phase::kClear): the face, the
    // stage (0 to the start point, 1 turning, 2 sliding, 4 out from the face, 5 round the puck) and whether to try
    // the other way along the face (after a wedged attempt).
    PinFace pin;
    int clear_stage = 0;
    double clear_left = -1e9;  // s, when it last left the slide
    sim::Vec2 clear_out, clear_round;  // stages 4 and 5: out from the face to, round the puck to
    bool clear_flip = false;
    int index = 0;              // its place in the coalition (symmetry breaking)
    // Its first camera: mount (body frame), half field of view [rad], and
    // the range the search counts as seen [m].
    sim::Pose2 cam_mount;
    double cam_half_fov = 0.5, cam_reach = 0;
    int deliveries = 0;
    std::vector<sim::Vec2> delivered_at;
  };

  // Whether a member after a puck has neither moved nor turned for a while
  // (two pushers head on, a teammate in its lane); updates the anchor.
  bool Wedged(double time, Agent& a, const sim::Pose2& pose) const;
  WheelCommand StepAgent(double time, Agent& a, const sim::RobotReadings& r, Channel& channel);
  void ReadMessages(Agent& a, const Channel& channel);
  // The search phase: frontier search over the map (see the file comment).
  WheelCommand Search(double time, Agent& a, const sim::RobotReadings& r, const sim::Pose2& pose,
                      Channel& channel);
  // Marks the cells a camera at world pose `cam` sees (half field of view
  // [rad], reach [m]) as seen.
  void MarkView(Agent& a, const sim::Pose2& cam, double half_fov, double reach) const;
  // Cells a search path keeps out of: the goal area (or, for cleanup, the
  // strip along the walls) and round every delivery it heard of, so a
  // searching member does not shove delivered pucks back out.
  std::vector<char> AvoidCells(const Agent& a) const;
  // Picks the search goal and path from `pose`; -1 when nothing is left.
  int PlanSearch(double time, Agent& a, const sim::Pose2& pose) const;
  // The range sensors' obstacles plus the pucks its camera sees, less its
  // own puck at body-frame `own` (nullptr: none).
  ObstacleScan ScanWithPucks(const sim::RobotReadings& r, const sim::Vec2* own) const;
  // Drives to `target` round robots and other pucks (approach, detour).
  // `round_own`: its own puck is an obstacle too (going round it).
  WheelCommand DriveAround(Agent& a, const sim::RobotReadings& r, const sim::Pose2& pose,
                           sim::Vec2 target, bool round_own = false);
  // Steers along a.path (lookahead on the map, local avoidance on its scans).
  WheelCommand FollowPath(Agent& a, const sim::RobotReadings& r, const sim::Pose2& pose);
  // Posts a puck it sees but does not go for, for a searching teammate.
  void ReportPucks(double time, Agent& a, const sim::RobotReadings& r, const sim::Pose2& pose,
                   Channel& channel);
  // Where the puck at `p` belongs (the goal centre, or the nearest wall point).
  sim::Vec2 Destination(sim::Vec2 p) const;
  bool InPlace(sim::Vec2 p) const;
  // Whether `p` lies inside the goal area by a margin (forage only).
  bool InGoalArea(sim::Vec2 p) const;
  // Whether a reported delivery lies in the corridor its body sweeps next
  // (body frame: at most `sweep` m ahead of its front, within its width).
  bool DeliveredAhead(const Agent& a, const sim::Pose2& pose, double sweep) const;
  // Whether the blob at `p` is another puck than the one `a` tracks: at a
  // teammate's claim or a reported delivery that its estimate is not near.
  bool TakenElsewhere(double time, const Agent& a, sim::Vec2 p) const;
  // The nearest visible puck of the task's colour not in place, not claimed
  // by another member; false when none. Updates `a.puck` when tracking
  // (approaching or turning to it: not from a blob TakenElsewhere).
  bool FindPuck(double time, Agent& a, const sim::RobotReadings& r, const sim::Pose2& pose,
                bool tracking);

  // The face of a failed former member that the straight push of the puck
  // at `puck` would run into (its body within `margin` of the path behind
  // the puck), or nullopt when the push is free.
  // Whether a pusher centred at `q` would be within `margin` of a failed
  // former member's body.
  // Where a puck slid along a dead robot's face rides (Phase::kClear, body
  // frame): at the bumper's corner on the face's side, a puck radius in.
  sim::Vec2 SlideCorner(const Agent& a) const;
  // The heading of the failed former member of a hint (Claim::robot < 0), as a unit vector.
  sim::Vec2 HintAhead(const Claim& hint) const;
  bool NearBlocked(const Agent& a, sim::Vec2 q, double margin) const;
  // Free map from `from` along unit `dir` [m], up to kClearRoom (that much without a map).
  double Room(sim::Vec2 from, sim::Vec2 dir) const;
  std::optional<PinFace> PinnedBy(const Agent& a, sim::Vec2 puck, double margin) const;
  // Phase::kClear after the slide (with a map): along a path round the
  // puck's far side, clear of it and of the dead robots, to the point
  // behind it for its push; then Phase::kApproach.
  WheelCommand RoundPuck(double time, Agent& a, const sim::Pose2& pose);
  // Phase::kClear: slides the puck along the dead robot's face with the
  // bumper's lower corner, rubbing along the face, until it can be pushed.
  WheelCommand ClearPuck(double time, Agent& a, const sim::RobotReadings& r, const sim::Pose2& pose);

  bool cleanup_;
  TaskSpec task_;
  double start_ = 0;
  double push_speed_ = 0.25, speed_ = 0.35;
  double arena_w_ = 0, arena_h_ = 0;

  std::vector<Agent> agents_;
  int delivered_ = 0;                    // the most any member heard of
  BehaviorStatus status_;
};

}  // namespace coalesce::behaviors

#endif  // COALESCE_BEHAVIORS_FORAGE_H_
