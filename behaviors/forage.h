// Foraging and cleanup (Vig and Adams, section V): a loosely coupled,
// behavior-based task. Every member random-walks with sonar or laser
// obstacle avoidance until its camera sees a puck of the task's colour, then
// gets behind it and pushes it to where it belongs, backs off, and walks on.
// Members do not synchronise; they share two things on the channel: "claim"
// {x, y} (the puck a member is after, so two do not chase the same one) and
// "delivered" {x, y} (a puck put in place).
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
// (the pucks' camera color name; "" accepts any named blob), numbers:
//   seed        random-walk stream seed [0]; each member's stream is
//               DeriveStream(seed, task id + "/" + member id)
//   push_speed  m/s while pushing a puck [0.25]
//   speed       m/s cruising in the random walk [0.35]
// Every member needs a camera and gps or odometry; obstacle avoidance uses
// any laser or sonar it has (during the random walk only).
#ifndef COALESCE_BEHAVIORS_FORAGE_H_
#define COALESCE_BEHAVIORS_FORAGE_H_

#include <cstddef>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "behaviors/task_behavior.h"
#include "behaviors/task_motion.h"
#include "behaviors/wander.h"

namespace coalesce::behaviors {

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
  enum class Phase { kSearch, kApproach, kAlign, kPush, kBackOff, kIdle };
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
    int deliveries = 0;
    std::vector<sim::Vec2> delivered_at;
  };

  WheelCommand StepAgent(double time, Agent& a, const sim::RobotReadings& r, Channel& channel);
  // Where the puck at `p` belongs (the goal centre, or the nearest wall point).
  sim::Vec2 Destination(sim::Vec2 p) const;
  bool InPlace(sim::Vec2 p) const;
  // Whether `p` lies inside the goal area by a margin (forage only).
  bool InGoalArea(sim::Vec2 p) const;
  // Whether a reported delivery lies in the corridor its body sweeps next
  // (body frame: at most `sweep` m ahead of its front, within its width).
  bool DeliveredAhead(const Agent& a, const sim::Pose2& pose, double sweep) const;
  // The nearest visible puck of the task's colour not in place, not claimed
  // by another member; false when none. Updates `a.puck` when tracking.
  bool FindPuck(double time, Agent& a, const sim::RobotReadings& r, const sim::Pose2& pose,
                bool tracking);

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
