// The run as a library: one scenario, loaded once, run step by step.
//
//   LoadedScenario scenario = LoadRunScenario("scenarios/demo.yaml");
//   Run run(scenario, RunOptions{.seed = 7});
//   while (!run.Done()) run.Step();
//   RunResult result = run.Result();
//
// Everything that runs a scenario (the `coalesce run` command, `coalesce
// bench scenarios`, the sweep, the Python module, tests) drives this class,
// so the step loop exists once. Recording, snapshots, video, pacing and the
// progress bar are observers (RunObserver, in the manner of ARGoS's loop
// functions), attached before the first Step; a run without observers writes
// nothing. The run decides fault injection and robot driving in one place.
#ifndef COALESCE_BEHAVIORS_LIVE_RUN_H_
#define COALESCE_BEHAVIORS_LIVE_RUN_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "allocation/tree.h"
#include "behaviors/controller.h"
#include "behaviors/live/params.h"
#include "behaviors/live/problem_loader.h"
#include "behaviors/live/run_expectations.h"
#include "behaviors/live/scenario_file.h"
#include "behaviors/task_manager.h"
#include "sim/json_value.h"
#include "sim/motion.h"
#include "sim/sensors.h"
#include "sim/world.h"

namespace coalesce::live {

// Longest simulated duration a run accepts [s] (about 11.6 days): beyond it
// a typo (--duration 1e9) would run for days and write without bound.
constexpr double kMaxDuration = 1e6;

// A scenario file read once: the run settings and world (`scenario`) and,
// when it has tasks, its allocation problem and allocation criteria
// (`problem`), both from the same parsed document.
struct LoadedScenario {
  Scenario scenario;
  std::optional<ProblemFile> problem;

  // One record per task: what the methods read and how it is carried out.
  struct Task {
    const allocation::Task* need = nullptr;   // problem->problem.tasks[i]
    const behaviors::TaskSpec* spec = nullptr;  // scenario.tasks[i]
  };
  std::vector<Task> Tasks() const;
};

// Reads and checks a scenario file; bad input throws LoadError
// (file:line:col: key.path: expected X, got Y).
LoadedScenario LoadRunScenario(const std::string& path);

// A scenario built by a program rather than read from a file: `world` with
// the run settings' defaults (box2d, seed 1, 10 s, every robot idle, no
// tasks), named `name`. Change the fields of `scenario` (seed, duration,
// engine, controllers, script, faults) before the Run is built.
//
//   LoadedScenario s = ScenarioFromDef(def);
//   s.scenario.duration = 30;
//   Run run(s);
LoadedScenario ScenarioFromDef(sim::WorldDef world, const std::string& name = "program");

// Gives a scenario built in code its tasks: the allocation problem of its
// team (`problem.robots` in world order) and each task's execution
// parameters (`specs`, one per problem task, same order), solved by
// `method` (an allocation::Registry name) with `params`. Throws
// std::invalid_argument when the counts do not match.
void SetTasks(LoadedScenario& scenario, allocation::Problem problem,
              std::vector<behaviors::TaskSpec> specs, const std::string& method = kDefaultMethod,
              allocation::Tree params = {});

class Run;

// A program's own team: the robots it drives follow it each step in place of
// the task manager and their controllers (a task behavior under test with
// its members and its own channel). Not owned by the run; must outlive it.
class TeamDriver {
 public:
  virtual ~TeamDriver() = default;
  // Once per step at simulated time `time`, after the faults due and before
  // any robot is driven, with the readings of the previous step.
  virtual void Step(double time, const Run& run) = 0;
  // Whether it drives robot `robot` this step, and with what.
  virtual bool Drives(int robot) const = 0;
  virtual behaviors::WheelCommand Command(int robot) const = 0;
};

// What a run may change of its scenario. Unset fields keep the file's value.
struct RunOptions {
  std::optional<std::uint64_t> seed;
  std::optional<double> duration;  // s, (0, kMaxDuration]
  std::optional<std::string> engine;  // "box2d" | "mujoco" (sim::EngineNames())
  std::string method;              // an allocation::Registry name; "": the file's (default optimal)
  allocation::Tree params;         // a map merged over the file's allocation.params
  // Also solve every allocation round with `optimal` (summary.json
  // tasks[].round_optimal); the run's outcome is the same either way.
  bool reference_optimal = false;
  // The controller of robot `robot` (index into the world's robots) while it
  // serves no task, in place of the file's (wander, script, idle); returning
  // null keeps the file's. Called once per robot when the run is built. It is
  // how a program (the Python module) drives chosen robots with a controller
  // of its own for one run, without registering it by name
  // (behaviors/controller_registry.h) for every scenario to use.
  std::function<std::unique_ptr<behaviors::Controller>(const live::Scenario& scenario, int robot)>
      controller;
  // Robots this driver drives follow it, whatever a task or controller says.
  TeamDriver* team = nullptr;
};

// Wall-clock seconds per phase of the loop (summary.json `timing.phases`).
// Never part of a deterministic result.
struct PhaseTimes {
  double allocation = 0;  // allocation rounds (TaskManager::AllocationWallSeconds)
  double sensing = 0;     // SensorSystem::Update
  double physics = 0;     // World::Step and the step's contact query
  double behaviors = 0;   // fault injection, task behaviors, controllers (allocation taken out)
  double recording = 0;   // observers: trajectories, events, snapshots, video frames
  double other = 0;       // observers of kind kOther: pacing and the progress bar
};
sim::JsonValue PhaseJson(const PhaseTimes& phases);

// The outcome of a run, available at any time (complete once Done()).
struct RunResult {
  std::string scenario;  // the file
  std::string name;
  std::string engine;
  std::string method;    // "" when the scenario has no tasks
  std::uint64_t seed = 0;
  double simulated = 0;  // s
  std::int64_t steps = 0;
  std::vector<sim::BodyMotion> motions;            // robots and objects, World::Bodies() order
  std::vector<behaviors::TaskRecord> tasks;        // file tasks, then plan steps
  std::optional<behaviors::TaskCounts> counts;     // with tasks only
  std::vector<CriterionResult> criteria;           // the scenario's expect:
  bool passed = true;                              // every criterion passed
  double wall_seconds = 0;                         // of the step loop
  PhaseTimes phases;
};

// One entry of events.jsonl: {"t": time, "type": type, fields...}.
struct RunEvent {
  double time = 0;
  std::string type;
  sim::JsonValue fields;  // an object
};

// Hooks into a run. Observers are not owned; they must outlive the run's
// last call. Their time is charged to the phase `Kind` names.
class RunObserver {
 public:
  enum class Kind { kRecording, kOther };
  virtual ~RunObserver() = default;
  virtual Kind kind() const { return Kind::kRecording; }
  // After the world, sensors and tasks exist and the first state is sensed
  // (t = 0), before the events of t = 0.
  virtual void OnStart(const Run& /*run*/) {}
  // Every event, in the order of events.jsonl.
  virtual void OnEvent(const Run& /*run*/, const RunEvent& /*event*/) {}
  // After the first state (t = 0) and after every step, once its events are out.
  virtual void OnStep(const Run& /*run*/) {}
  // Once, when the last step has been taken (Run::Finish).
  virtual void OnFinish(const Run& /*run*/, const RunResult& /*result*/) {}
  // Criteria this observer judges (a reference comparison, reference.h):
  // part of every RunResult, after the scenario's own.
  virtual std::vector<CriterionResult> Criteria(const Run& /*run*/) const { return {}; }
};

class Run {
 public:
  // Builds the world (the scenario's engine), the sensors, the controllers
  // and, with tasks, the live loop. `scenario` must outlive the run. Throws
  // LoadError for a duration out of range, UsageError for a method the
  // registry does not know and std::invalid_argument for a fault (of a
  // scenario built in code) on a robot the world does not have.
  Run(const LoadedScenario& scenario, RunOptions options = {});
  ~Run();
  Run(const Run&) = delete;
  Run& operator=(const Run&) = delete;

  void AddObserver(RunObserver* observer);

  // True once the scenario's duration is simulated.
  bool Done() const { return step_ >= steps_; }
  // One physics step with everything around it: faults due, allocation and
  // task behaviors, controllers, physics, sensing, events, observers. The
  // first call also senses the initial state. Throws RunError when the
  // world's state turns non-finite.
  void Step();
  // Steps to the end and calls Finish.
  RunResult RunToEnd();
  // Evaluates the criteria and tells the observers (once; later calls
  // return the same result).
  RunResult Finish();
  // The result so far (criteria evaluated on what happened up to now).
  RunResult Result() const;

  const LoadedScenario& Scenario() const { return scenario_; }
  const live::Scenario& Settings() const { return settings_; }  // the scenario with options applied
  const sim::World& World() const { return *world_; }
  const sim::SensorSystem& Sensors() const { return *sensors_; }
  const behaviors::TaskManager* Tasks() const { return tasks_.get(); }
  const std::string& Method() const { return method_; }
  double Time() const;
  double EndTime() const { return static_cast<double>(steps_) * settings_.world.physics.time_step; }
  std::int64_t StepIndex() const { return step_; }
  // The task manager's events of the last step as it reported them (the
  // observers' OnEvent has them as RunEvents, with the run's own); empty
  // without tasks.
  const std::vector<behaviors::TaskEvent>& StepTaskEvents() const { return step_task_events_; }
  double WallSeconds() const;

 private:
  void Start();
  void InjectFaults(double time);
  int FaultVictim(const FaultSpec& fault) const;
  void DriveRobots(double time);
  behaviors::WheelCommand CommandOf(int robot, double time);
  void Sense(double time);
  void EmitTaskEvents();
  void EmitContactAndDetectionEvents(double time);
  void Emit(double time, const std::string& type, sim::JsonValue fields);
  void Notify(void (*call)(RunObserver&, const Run&));
  void CheckFinite(double time) const;

  const LoadedScenario& scenario_;
  live::Scenario settings_;  // copy with seed and duration applied
  std::string method_;
  allocation::Tree params_;
  std::int64_t steps_ = 0;
  std::int64_t step_ = -1;  // -1: not started
  std::unique_ptr<sim::World> world_;
  std::unique_ptr<sim::SensorSystem> sensors_;
  std::unique_ptr<behaviors::TaskManager> tasks_;
  std::vector<std::unique_ptr<behaviors::Controller>> controllers_;
  std::vector<int> robot_body_, object_body_;
  std::vector<sim::Contact> contacts_;
  std::set<std::pair<int, int>> touching_;
  std::vector<std::set<int>> seen_;
  size_t next_fault_ = 0;
  sim::MotionTracker motions_;
  TeamDriver* team_ = nullptr;
  std::vector<behaviors::TaskEvent> step_task_events_;
  std::vector<RunObserver*> observers_;
  std::vector<std::unique_ptr<RunObserver>> own_observers_;  // the scenario's reference checks
  PhaseTimes phases_;
  std::int64_t wall_start_ns_ = 0;
  std::int64_t wall_end_ns_ = -1;
  std::optional<RunResult> finished_;
};

// A run that went wrong for a reason that is not the input's (exit code 3).
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace coalesce::live

#endif  // COALESCE_BEHAVIORS_LIVE_RUN_H_
