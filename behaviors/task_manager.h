// The task manager of the live loop: the papers' central server or
// auctioneer. Tasks are announced at their arrival times; at each allocation
// round it builds an allocation::Problem from the live world (poses, busy
// robots, and who sees whom through the sensors' fiducial and camera models,
// behaviors/live_visibility.h), calls the scenario's method, and hands every
// coalition to the behavior of its task's type, with a channel that carries
// messages within comm range (behaviors/comm_channel.h). Plan steps the
// method makes for tasks it cannot assign yet (IQ-ASyMTRe's find-entity) run
// as tasks of their own that the initiating task waits on
// (task_manager_plan.cc). Outcomes are judged from the world itself (a
// box's measured displacement, robots' distances to their goals), not from
// what the behaviors believe, by the judge each task's type registered
// (behaviors/task_registry.h, task_judge.h); the type's flags, not its
// name, say whether its target's motion is watched and whether its members
// yield in a jam. It sees the engine-neutral body states and the
// sensor readings only.
#ifndef COALESCE_BEHAVIORS_TASK_MANAGER_H_
#define COALESCE_BEHAVIORS_TASK_MANAGER_H_

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "allocation/model.h"
#include "allocation/tree.h"
#include "behaviors/comm_channel.h"
#include "behaviors/fault_monitor.h"
#include "behaviors/jam_monitor.h"
#include "behaviors/reach.h"
#include "behaviors/task_behavior.h"
#include "behaviors/task_registry.h"
#include "sim/sensors.h"
#include "sim/world.h"

namespace coalesce::behaviors {

// kWaiting: the task waits on a precondition of a partial-order plan (an
// information task such as find-entity, behaviors/task_manager_plan.cc) and
// is not offered to allocation rounds until it finished.
enum class TaskState { kPending, kAnnounced, kRunning, kSucceeded, kFailed, kWaiting };
const char* TaskStateName(TaskState state);

// A lifecycle event for events.jsonl: announced, allocated, started,
// succeeded, failed, re-announced; with the fault monitor on also
// fault_detected, drive_probe_started / drive_probe_cleared and
// task_repaired (`task` is empty for a fault on an idle robot).
struct TaskEvent {
  double time = 0;
  std::string type;                          // "task_announced", "task_allocated", ...
  std::string task;
  std::vector<std::string> robots;
  std::map<std::string, double> numbers;     // score, displacement, ...
  std::map<std::string, std::string> texts;  // method, reason, ...
};

// Cooperative localization in a navigate coalition: one member's filtered
// pose estimate (behaviors/localization_filter.h) held against its true pose
// at every step it localized through a teammate (summary.json
// tasks[].localization).
struct LocalizationError {
  std::string robot;
  int samples = 0;           // steps sampled
  double sum_squares = 0;    // m^2, of the position error
  double max_error = 0;      // m
  double final_trace = 0;    // m^2, sigma_x^2 + sigma_y^2 at the last sample
  double RmsError() const;   // m
};

// What happened to one task, for summary.json and expectations.
struct TaskRecord {
  std::string id;
  std::string type;
  TaskState state = TaskState::kPending;
  std::vector<std::string> coalition;
  std::string leader;                        // leader-follower coalitions: the leader's id
  std::map<std::string, std::string> slots;  // slot filled -> robot id
  double score = 0;
  std::string score_name;
  double announced_at = -1;
  double allocated_at = -1;
  double finished_at = -1;
  int rounds = 0;                            // allocation rounds it took part in
  std::string reason;                        // why it failed, or what was measured
  std::map<std::string, double> measured;    // displacement [m], rotation_deg, ...
  // Faults (behaviors/task_repair.cc): faults detected in its coalition while
  // it ran, and how often a new coalition took it over.
  int faults = 0;
  int repairs = 0;
  std::vector<std::string> failed_members;   // robots dropped as faulty
  std::string enables;                       // a plan step: the task it is a precondition of
  std::string waiting_on;                    // the precondition (TaskSpec::after) it last waited on
  int messages = 0;                          // posted on its coalition channels, every coalition it had
  std::vector<LocalizationError> localization;  // navigate: per filtered member, first sampled first
  // With TaskManagerOptions::reference_optimal, of the last round that
  // offered it: the method's and `optimal`'s total value on that round's
  // problem; -1 when not computed, and optimal_note says why.
  double round_value = -1;
  double round_optimal = -1;
  std::string optimal_note;
};

// A task's outcome as summary.json and expectations name it: its state, or
// "unassigned" for one still announced after allocation rounds left it
// unserved (its reason is then the last round's, from the method).
const char* TaskOutcome(const TaskRecord& record);

// The run's task and fault tally for summary.json and run criteria.
struct TaskCounts {
  int completed = 0;                 // tasks succeeded
  int failed = 0;                    // tasks failed
  int completed_despite_faults = 0;  // succeeded with a fault detected in the coalition
  int faults_injected = 0;           // faults the run injected (NoteInjectedFault)
  int faults_detected = 0;           // faults the monitor noticed
  int repairs = 0;                   // times a new coalition took over a task
  int unassigned = 0;                // tasks no round served (TaskOutcome "unassigned")
};

struct TaskManagerOptions {
  std::string method;
  allocation::Tree params;
  double reannounce_every = 5;  // s: a task nobody could take is announced again
  FaultMonitorOptions faults;   // off unless faults.enabled
  JamOptions jams;              // jam watch and yield rule (behaviors/jam_monitor.h)
  // Who hears a coalition's messages (behaviors/comm_channel.h): members
  // within comm device range of the sender, or every member.
  MessageReach messages = MessageReach::kCommRange;
  // Also solve every round's problem with `optimal` (at most
  // kReferenceMaxRobots free robots, its default node limit), to report the
  // method's distance from the optimum round by round. Never changes the run.
  bool reference_optimal = false;
  // Per robot (WorldDef order): it stands by its idle controller, with no
  // script, so the jam watch may move it aside when it is in a task's way.
  std::vector<bool> standing;
};
inline constexpr int kReferenceMaxRobots = 60;

class TaskManager {
 public:
  // `problem` is the scenario's allocation problem (robots in WorldDef order,
  // tasks in file order); `specs` holds each task's execution parameters in
  // the same order. Throws allocation::InputError for an unknown method.
  TaskManager(const sim::WorldDef& def, allocation::Problem problem, std::vector<TaskSpec> specs,
              TaskManagerOptions options);

  // Runs announcements and allocation rounds due at `time`, steps every
  // running behavior with its members' readings and judges finished tasks.
  // `bodies` is World::Bodies(); `robot_body[r]` is robot r's index in it.
  void Step(double time, const std::vector<sim::BodyState>& bodies,
            const std::vector<int>& robot_body, const std::vector<int>& object_body,
            const sim::RobotSensors& sensors);

  // Whether a task behavior drives robot `robot` now (or the jam watch moves
  // an idle robot out of a task's way), and its command.
  bool Drives(int robot) const { return driver_[robot] >= 0 || jams_.SteppingAside(robot); }
  WheelCommand Command(int robot) const { return commands_[robot]; }
  // The task (index) whose behavior drives robot `robot`, or -1.
  int DrivingTask(int robot) const { return driver_[robot]; }

  std::vector<TaskEvent> TakeEvents();
  // One record per task: the scenario's tasks in file order, then the tasks
  // a plan added (find-entity information tasks), in the order they arose.
  const std::vector<TaskRecord>& Records() const { return records_; }
  // The execution parameters of task `task` (an index into Records()).
  const TaskSpec& Spec(int task) const { return specs_.at(task); }

  // Cooperative localization now (task_manager_plan.cc): per running
  // navigate coalition, (robot, robot it localizes through) for every member
  // localizing through a teammate's fiducial sighting. Robot indices.
  std::vector<std::pair<int, int>> LocalizationLinks() const;

  // Wall-clock seconds spent in allocation rounds so far (building the
  // snapshot and running the method), for the run's timing section only;
  // never part of a result.
  double AllocationWallSeconds() const { return allocation_wall_seconds_; }
  // Faults (behaviors/task_repair.cc). The run reports each fault it
  // injects, at simulated time `time` [s] on robot `robot` (`what`: "stop" or
  // the killed device's name), for bookkeeping only: the delay in
  // fault_detected events and the counts. Detection never reads it; the
  // monitor notices faults from commands and readings alone.
  void NoteInjectedFault(double time, int robot, const std::string& what);
  // Whether robot `robot` was found faulty (it is never allocated again).
  bool Failed(int robot) const;
  TaskCounts Counts() const;
  // Jams detected so far (behaviors/task_jams.cc), in detection order.
  const std::vector<JamRecord>& Jams() const { return jams_.Jams(); }

 private:
  struct Running {
    int task = -1;
    std::unique_ptr<TaskBehavior> behavior;
    std::vector<Member> members;
    std::unique_ptr<CoalitionChannel> channel;  // the coalition's messages
    sim::Pose2 target_start;  // the pushed object's pose at the start
    int target_body = -1;         // the target's body index (an object or a robot), -1 none
    double target_moved_at = -1;  // s: when the target (a sentry's intruder) was first seen moving
  };

  void AllocationRound(double time, const std::vector<sim::BodyState>& bodies,
                       const std::vector<int>& robot_body, const std::vector<int>& object_body);
  void Judge(double time, Running& run, const BehaviorStatus& status,
             const std::vector<sim::BodyState>& bodies, const std::vector<int>& robot_body,
             const std::vector<int>& object_body);
  void Emit(double time, const std::string& type, int task, const std::vector<int>& robots = {},
            std::map<std::string, double> numbers = {}, std::map<std::string, std::string> texts = {});
  int ObjectIndex(const std::string& id) const;
  // The coalition member for robot `robot` (an index into def_.robots) in
  // role `role`; its type points into def_.
  Member MemberFor(int robot, const std::string& role) const;

  // Faults (behaviors/task_repair.cc): observe every robot, drop faulty
  // members and repair their tasks by a new allocation round.
  void MonitorFaults(double time, const std::vector<sim::BodyState>& bodies,
                     const std::vector<int>& robot_body, const std::vector<int>& object_body,
                     const sim::RobotSensors& sensors);
  void RepairTask(double time, int task, const std::vector<int>& faulty, const std::string& cause,
                  const std::vector<sim::BodyState>& bodies, const std::vector<int>& robot_body,
                  const std::vector<int>& object_body);
  // Failed robots are busy, lost devices are gone from the snapshot.
  void ApplyFaults(allocation::Problem& snapshot) const;
  // The spec a coalition starts `run.task` with: as given at the first start
  // (which it remembers, with the target's pose in run.target_start); after a
  // repair the remaining time and distance, the box where it stands now,
  // posts kept by the members that stay, and run.target_start from the first
  // start so progress is measured from there.
  TaskSpec StartSpec(double time, Running& run, const std::vector<sim::BodyState>& bodies,
                     const std::vector<int>& object_body);
  // Robots under a drive probe follow the probe, not their behavior.
  void ApplyProbes();
  // The coalition-level watchdog: when a behavior gives up (status failed)
  // with the monitor on, every member's drive is probed once before the
  // task is judged; true while the probes run (the task is not judged yet).
  // A member found stalled is repaired like any fault (MonitorFaults).
  bool DiagnoseFailure(double time, const Running& run, const sim::RobotSensors& sensors);
  // task_jams.cc: the jam watch over every robot, after the behaviors
  // stepped: events, yields (a yielding member's command replaced), and no
  // stall suspicion for a robot jammed against a dead one.
  void WatchJams(double time, const std::vector<sim::BodyState>& bodies,
                 const std::vector<int>& robot_body, const sim::RobotSensors& sensors);
  void EmitJam(const JamRecord& jam, const std::string& type);
  // task_manager_plan.cc: a navigate coalition's filtered estimates against
  // the true poses, into its record's `localization` and its measured
  // localization_rms_error, localization_max_error and
  // localization_final_trace (the worst member's).
  void SampleLocalization(const Running& run, const std::vector<sim::BodyState>& bodies,
                          const std::vector<int>& robot_body);
  // task_manager_plan.cc: the live pieces IQ-ASyMTRe needs.
  // The round's visibility query, from the sensors' models and the world now.
  // `snapshot` is the round's problem (its robots' devices after faults).
  std::shared_ptr<const allocation::Visibility> LiveVisibilityNow(
      const allocation::Problem& snapshot, const std::vector<sim::BodyState>& bodies,
      const std::vector<int>& robot_body) const;
  // A coalition's channel under options_.messages.
  std::unique_ptr<CoalitionChannel> MakeChannel(const std::vector<Member>& members) const;
  // TaskManagerOptions::reference_optimal: the round's and the optimum's
  // total value on `snapshot`, into the offered tasks' records.
  void ReferenceOptimal(const allocation::Problem& snapshot, const allocation::Result& result,
                        const std::vector<int>& offered);
  // The coalition's robots in the order its behavior gets them: along the
  // information chain from the robot that terminates it (the leader) back to
  // the executor, where the method reports one; else as allocated; then by
  // the task's roles (RoleOrder). `task` indexes problem_ (a.task the round's
  // snapshot); `to_goal`: a robot's distance to the task's goal now, or null.
  std::vector<int> MemberOrder(int task, const allocation::Assignment& a,
                               const std::function<double(int)>& to_goal) const;
  std::vector<int> RoleOrder(int task, const allocation::Assignment& a, std::vector<int> order,
                             const std::function<double(int)>& to_goal) const;
  // Section III-C and Fig. 8: every plan step of the round's result whose
  // initiating task is still unassigned becomes a task of its own (announced,
  // allocated to the step's robots, started), and the initiating task waits
  // on it (task_waiting).
  void StartPlanSteps(double time, const allocation::Result& result, const std::vector<int>& offered);
  // A plan step finished: its initiating task is announced again (Easy
  // Auction) and a round runs for it at the next Step.
  void PlanStepFinished(double time, int step_task, bool success);
  // The scenario's own partial order (TaskSpec::after): true when every task
  // `task` names has succeeded; else it waits, or fails when one failed.
  bool PreconditionsMet(double time, int task);

  const sim::WorldDef& def_;
  allocation::Problem problem_;
  std::vector<TaskSpec> specs_;
  // Per task (specs_ order): its registered type, null for a type nobody
  // registered (it fails at allocation: no behavior).
  std::vector<const TaskTypeInfo*> types_;
  TaskManagerOptions options_;
  std::vector<TaskRecord> records_;
  std::vector<Running> running_;
  std::vector<int> driver_;                 // per robot: task index driving it, -1 none
  std::vector<WheelCommand> commands_;
  std::vector<TaskEvent> events_;
  double next_round_ = -1;                  // time of the next re-announcement round
  double allocation_wall_seconds_ = 0;      // see AllocationWallSeconds()
  double reference_wall_seconds_ = 0;       // ReferenceOptimal's share, not the method's
  // Faults.
  struct Origin {
    double time = 0;           // s, the task's first start
    sim::Pose2 target_start;   // the target's pose then
  };
  struct Injected {
    double time = 0;
    int robot = -1;
    std::string what;
  };
  std::unique_ptr<FaultMonitor> monitor_;   // null unless options_.faults.enabled
  std::vector<bool> failed_;                // per robot
  // Per failed robot, where its own pose device last put it (world frame);
  // what the coalition knows of where a dead member stands.
  std::map<int, sim::Pose2> failed_at_;
  std::map<int, Origin> origins_;           // by task index
  std::map<int, std::map<int, sim::Vec2>> previous_posts_;  // task -> robot -> post
  std::vector<Injected> injected_;
  std::map<int, double> diagnosing_;        // task -> when its members' probes began
  int faults_detected_ = 0;
  const sim::RobotSensors* sensors_ = nullptr;  // the last Step's, for rounds and judging
  std::shared_ptr<const GridMap> map_;      // the static map every TaskSpec shares
  std::unique_ptr<const ReachMap> reach_;   // who has a way to a task's place
  std::shared_ptr<CommModel> comm_;         // who hears whom, updated before behaviors step
  std::vector<int> enables_;                // per task: the task it is a precondition of, -1
  std::vector<int> waits_on_;               // per task: the plan step task it waits on, -1
  bool plan_round_due_ = false;             // a precondition finished: run a round now
  JamMonitor jams_{JamOptions{}};           // set from options_.jams at construction
  std::set<int> jam_end_reported_;          // jam ids whose jam_ended event went out
};

}  // namespace coalesce::behaviors

#endif  // COALESCE_BEHAVIORS_TASK_MANAGER_H_
