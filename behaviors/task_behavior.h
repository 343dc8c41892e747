// Task behaviors: the controllers that carry out an allocated task with the
// coalition the allocation formed. A behavior drives all members of one
// coalition, sees each member's sensor readings and a message channel among
// them (the comm device), and never an engine type: the same behavior runs on
// any backend. The task manager (the live loop) starts one behavior per
// allocated task, steps it every physics step, and judges the outcome from
// the world itself; the behavior reports what it believes (done, stuck).
#ifndef COALESCE_BEHAVIORS_TASK_BEHAVIOR_H_
#define COALESCE_BEHAVIORS_TASK_BEHAVIOR_H_

#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "behaviors/controller.h"
#include "behaviors/named_registry.h"
#include "sim/geometry.h"
#include "sim/sensor_readings.h"
#include "sim/world_def.h"

namespace coalesce::behaviors {

class GridMap;  // behaviors/grid_planner.h

// What the scenario and the allocation say about one task.
struct TaskSpec {
  std::string id;
  std::string type;                 // a registered task type (task_registry.h): navigate, box_push, ...
  std::optional<sim::Vec2> goal;    // world frame [m]: navigate's goal, forage's goal area centre
  double goal_radius = 0.3;         // m: arrival tolerance / goal area radius
  std::string target;               // object id (box_push: the box; find_entity: a robot id)
  double distance = 1.0;            // m: box_push's required displacement
  sim::Vec2 direction{1, 0};        // box_push: world direction to push in (unit)
  double time_limit = 0;            // s from start; 0: none
  std::vector<sim::Vec2> posts;     // sentry: posts, one per member in order
  int count = 0;                    // forage/cleanup: pucks to deliver
  std::string color;                // camera color name: box_push's box, forage's pucks ("" any)
  // Further numeric parameters by name: the ones the type declares
  // (TaskTypeInfo::params, checked and given their defaults at load), and
  // facts the loader and the live loop add for every task: arena_width and
  // arena_height [m], seed (the run's), moved_before (m, box_push after a
  // repair). Read a declared one with TaskNumber.
  std::map<std::string, double> numbers;
  // Tasks (ids, listed before this one) that must have succeeded before this
  // one is announced; when one of them fails, this one fails unstarted
  // (the scenario's own partial order, TaskManager::PreconditionsMet).
  std::vector<std::string> after;
  // Where failed former members of this task stand (world frame [m], from
  // their own last pose readings), set by the task manager when a repaired
  // task restarts: the new coalition plans around them (box_push's push
  // points, sentry's posts). Empty on a first start.
  std::vector<sim::Vec2> blocked;
  // Their headings (world frame [rad], same order as `blocked`, from the
  // same pose readings): which face of a dead robot a puck lies against
  // (forage). Empty when unknown (set by hand in a test).
  std::vector<double> blocked_heading;
  // The static map (arena walls and obstacles) for global planning; set by
  // the task manager, shared read-only by every task; nullptr: none known.
  std::shared_ptr<const GridMap> map;
};

// One coalition member as the behavior sees it.
struct Member {
  int robot = -1;                   // index into WorldDef::robots
  std::string id;
  // The role it was bound to (behaviors/task_roles.h: "pusher", "watcher",
  // "leader", "follower", ...; "spare", allocation::kSpareRole, when it can
  // play none), or for a task without roles the slot it fills; may be empty.
  // A behavior reads it for what the member does, never as an order.
  std::string role;
  const sim::RobotTypeDef* type = nullptr;  // body limits and devices (read-only)
  int fiducial_id = -1;             // fiducial its body carries (RobotDef::fiducial_id); -1: robot + 1
};

// The coalition's messages. A message posted by a member is readable by every
// member within comm range of the sender at the step it was posted (the live
// loop decides range with the comm device model, behaviors/comm_channel.h;
// tests may connect all).
struct Message {
  int from = -1;                    // robot index
  double time = 0;                  // s
  std::string topic;                // "pose", "ready", "push", "done", ...
  std::vector<double> values;       // payload, e.g. x, y, theta
};

class Channel {
 public:
  virtual ~Channel() = default;
  virtual void Post(const Message& message) = 0;
  // The newest message on `topic` from robot `from` (-1: from anyone) that
  // `robot` received, or nullptr. The pointer stays valid while the channel
  // lives. Costs O(log messages), not a copy of the history.
  virtual const Message* Latest(int robot, const std::string& topic, int from = -1) const = 0;
  // The messages `robot` received after the first `*cursor` of its inbox
  // (start with 0: everything since the behavior started), oldest first;
  // `*cursor` is advanced past them, so each call returns only new ones.
  virtual std::vector<Message> ReceivedSince(int robot, std::size_t* cursor) const = 0;
};

enum class BehaviorState { kRunning, kDone, kFailed };

struct BehaviorStatus {
  BehaviorState state = BehaviorState::kRunning;
  std::string phase;                // what it is doing now: "approach", "align", "wait", "push", ...
  std::string reason;               // why it failed or what it believes it achieved
};

class TaskBehavior {
 public:
  virtual ~TaskBehavior() = default;
  // Called once when the coalition starts the task at simulated time `time`.
  virtual void Start(double time, const TaskSpec& task, const std::vector<Member>& members) = 0;
  // Called every physics step with each member's readings (same order as
  // `members` in Start). Returns one wheel command per member.
  virtual std::vector<WheelCommand> Step(double time,
                                         const std::vector<const sim::RobotReadings*>& readings,
                                         Channel& channel) = 0;
  virtual BehaviorStatus Status() const = 0;
};

// Task parameter `key` of `task`: its value in task.numbers, else the
// default `declared` (the type's TaskTypeInfo::params) gives it; the one
// place a default lives, whether or not a loader resolved it. Throws
// std::logic_error for a key `declared` lacks or gives no default (a
// programming error, not bad input).
double TaskNumber(const TaskSpec& task, const std::vector<NumberParam>& declared, const std::string& key);

// Fills in every default of `declared` that `task->numbers` lacks.
void ResolveTaskNumbers(const std::vector<NumberParam>& declared, TaskSpec* task);

// Makes the behavior for a task type, from the task registry
// (task_registry.h); nullptr for a type nobody registered.
std::unique_ptr<TaskBehavior> MakeTaskBehavior(const std::string& type);

}  // namespace coalesce::behaviors

#endif  // COALESCE_BEHAVIORS_TASK_BEHAVIOR_H_
