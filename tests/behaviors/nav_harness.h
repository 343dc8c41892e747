// Runs one task behavior, or the live loop, in real physics (Box2D) with real
// sensors, for the behavior tests, through the run library's one step loop
// (live::Run).
#ifndef COALESCE_TESTS_BEHAVIORS_NAV_HARNESS_H_
#define COALESCE_TESTS_BEHAVIORS_NAV_HARNESS_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "allocation/model.h"
#include "behaviors/live/run.h"
#include "behaviors/task_behavior.h"
#include "behaviors/task_manager.h"
#include "tests/behaviors/task_harness.h"
#include "sim/sensors.h"
#include "sim/world.h"

namespace coalesce::behaviors::testing {

// The channel and definition builders are box-push's harness's.
using harness::AllChannel;
using harness::Device;
using harness::Robot;

// A round robot (radius 0.2 m); `gps` adds localization.
inline sim::RobotTypeDef RoundRobot(const std::string& name, bool gps) {
  sim::RobotTypeDef t;
  t.name = name;
  t.shape.kind = sim::ShapeKind::kCircle;
  t.shape.radius = 0.2;
  t.mass = 6;
  t.wheel_base = 0.3;
  t.max_wheel_speed = 0.7;
  t.max_force = 20;
  t.devices = {Device("laser", {{"fov", 180}, {"range", 4}, {"beams", 31}, {"rate", 10}}),
               Device("fiducial", {{"fov", 180}, {"range", 4}, {"rate", 10}}),
               Device("odometry", {{"rate", 10}}), Device("bumper")};
  if (gps) t.devices.push_back(Device("gps", {{"rate", 10}}));
  return t;
}

inline sim::ObstacleDef Block(const std::string& id, sim::Vec2 centre, sim::Vec2 half) {
  sim::ObstacleDef o;
  o.id = id;
  o.shape.kind = sim::ShapeKind::kBox;
  o.shape.half_extents = half;
  o.pose = {centre.x, centre.y, 0};
  return o;
}

// The coalition of robots `robots` (indices into def.robots), roles from gps.
inline std::vector<Member> MembersOf(const sim::WorldDef& def, const std::vector<int>& robots) {
  std::vector<Member> members;
  for (int r : robots) {
    Member m;
    m.robot = r;
    m.id = def.robots[r].id;
    m.type = &def.robot_types.at(def.robots[r].type);
    bool gps = false;
    for (const sim::DeviceDef& d : m.type->devices) gps = gps || d.kind == "gps";
    m.role = gps ? "leader" : "follower";
    m.fiducial_id = def.robots[r].fiducial_id >= 0 ? def.robots[r].fiducial_id : r + 1;
    members.push_back(m);
  }
  return members;
}

struct RunResult {
  BehaviorStatus status;
  double end_time = 0;                 // s, when the behavior stopped running (or max_time)
  std::vector<sim::Pose2> final_poses; // true poses of every robot, by robot index
  std::uint64_t hash = 0;              // world state hash at the end
  int obstacle_contacts = 0;           // steps with a member touching an obstacle or wall
  std::vector<std::vector<sim::Pose2>> trail;  // true member poses every 0.5 s
};

// A fault of the run's own (live::FaultSpec) that kills device `device` of
// robot `robot` at `at` [s]; at 0 the behavior never sees a reading of it.
inline live::FaultSpec KillDevice(int robot, const std::string& device, double at = 0) {
  live::FaultSpec f;
  f.at = at;
  f.robot = robot;
  f.device = device;
  return f;
}

// What RunTask measures after every physics step while the behavior runs:
// members touching obstacles or walls, the members' trail and the test's own
// `after_step`.
class NavRecorder final : public live::RunObserver {
 public:
  NavRecorder(const harness::BehaviorTeam& team, std::vector<int> robots, RunResult* result,
              std::function<void(const sim::World&, const sim::SensorSystem&)> after_step)
      : team_(team), robots_(std::move(robots)), result_(result), after_step_(std::move(after_step)) {}

  void OnStep(const live::Run& run) override {
    // Not the initial state, nor the step in which the behavior stopped:
    // that one is no part of the behavior's run.
    if (run.StepIndex() == 0 || !team_.Running()) return;
    const sim::World& world = run.World();
    const std::int64_t s = run.StepIndex() - 1;
    if (TouchesObstacle(world)) ++result_->obstacle_contacts;
    if (s % 30 == 0) {
      std::vector<sim::Pose2> poses;
      for (int r : robots_) poses.push_back(Pose(world, r));
      result_->trail.push_back(poses);
    }
    if (after_step_) after_step_(world, run.Sensors());
  }

 private:
  static const sim::Pose2& Pose(const sim::World& world, int robot) {
    return world.Bodies()[world.RobotBody(robot)].pose;
  }
  bool TouchesObstacle(const sim::World& world) const {
    for (const sim::Contact& c : world.Contacts()) {
      for (int r : robots_) {
        const int b = world.RobotBody(r);
        const int other = c.body_a == b ? c.body_b : (c.body_b == b ? c.body_a : -1);
        if (other < 0) continue;
        const sim::BodyKind k = world.Bodies()[other].kind;
        if (k == sim::BodyKind::kObstacle || k == sim::BodyKind::kWall) return true;
      }
    }
    return false;
  }

  const harness::BehaviorTeam& team_;
  std::vector<int> robots_;
  RunResult* result_;
  std::function<void(const sim::World&, const sim::SensorSystem&)> after_step_;
};

// Runs `behavior` with robots `robots` as its members until it stops or
// `max_time` [s] passes; `after_step` sees the world after every physics
// step, `roles` override the members' roles, `faults` are the run's own
// (KillDevice(r, "gps") kills a device before the start). The step in which
// the behavior stops is stepped with its last commands; `end_time` is that
// step's start, as when the loop stopped before it.
inline RunResult RunTask(const sim::WorldDef& def, std::uint64_t seed, TaskBehavior& behavior,
                         const TaskSpec& task, const std::vector<int>& robots, double max_time,
                         const std::function<void(const sim::World&, const sim::SensorSystem&)>&
                             after_step = nullptr,
                         const std::vector<std::string>& roles = {},
                         const std::vector<live::FaultSpec>& faults = {}) {
  live::LoadedScenario scenario = live::ScenarioFromDef(def, "run_task");
  scenario.scenario.seed = seed;
  scenario.scenario.duration = max_time;
  scenario.scenario.faults = faults;
  std::vector<Member> members = MembersOf(scenario.scenario.world, robots);
  for (size_t i = 0; i < roles.size() && i < members.size(); ++i) members[i].role = roles[i];
  AllChannel channel;
  harness::BehaviorTeam team(behavior, members, channel);
  live::RunOptions options;
  options.team = &team;
  live::Run run(scenario, std::move(options));
  RunResult result;
  NavRecorder recorder(team, robots, &result, after_step);
  run.AddObserver(&recorder);
  behavior.Start(0, task, members);
  while (!run.Done() && team.Running()) run.Step();
  result.status = behavior.Status();
  result.end_time = team.StoppedAt() >= 0 ? team.StoppedAt() : run.Time();
  const sim::World& world = run.World();
  for (size_t r = 0; r < def.robots.size(); ++r)
    result.final_poses.push_back(world.Bodies()[world.RobotBody(static_cast<int>(r))].pose);
  result.hash = world.StateHash();
  return result;
}

// The allocation side of `def`'s team: each robot's devices as resources of
// `space` (already finished), with its start pose when `with_poses`.
inline std::vector<allocation::Robot> AllocationRobots(const sim::WorldDef& def,
                                                      const allocation::ResourceSpace& space,
                                                      bool with_poses = false) {
  std::vector<allocation::Robot> out;
  for (const sim::RobotDef& r : def.robots) {
    allocation::Robot robot;
    robot.id = r.id;
    robot.type = r.type;
    for (const sim::DeviceDef& d : def.robot_types.at(r.type).devices) {
      robot.devices.push_back({d.kind, d.name, d.attributes});
    }
    allocation::DeriveRobotResources(space, robot);
    if (with_poses) robot.pose = allocation::Position{r.pose.x, r.pose.y, r.pose.theta};
    out.push_back(robot);
  }
  return out;
}

// A live-loop test's inputs: the world, the allocation problem and the
// tasks' execution parameters, as the scenario loader makes them.
struct Live {
  sim::WorldDef def;
  allocation::Problem problem;
  std::vector<TaskSpec> specs;
};

// One navigate task "go" (value 10, announced at 0.5 s) needing gps, to
// `goal`, for `l`'s team (already in l->def) over a gps-only resource space.
inline void AddGpsNavigateTask(Live* l, sim::Vec2 goal, double time_limit, bool with_poses = false) {
  allocation::ResourceKind gps;
  gps.name = "gps";
  l->problem.space.kinds = {gps};
  allocation::FinishResourceSpace(l->problem.space);
  l->problem.robots = AllocationRobots(l->def, l->problem.space, with_poses);
  allocation::Task task;
  task.id = "go";
  task.type = "navigate";
  task.value = 10;
  task.arrival = 0.5;
  allocation::Need need;
  need.kind = "gps";
  task.needs = {need};
  l->problem.tasks = {task};
  TaskSpec spec;
  spec.id = "go";
  spec.type = "navigate";
  spec.goal = goal;
  spec.goal_radius = 0.3;
  spec.time_limit = time_limit;
  l->specs = {spec};
}

// How a live-loop test runs its tasks (what the scenario keys allocation:,
// faults: and the run's seed say in a file).
struct LiveOptions {
  std::string method = "optimal";
  allocation::Tree params;
  double reannounce_every = 5;  // s
  bool fault_monitor = false;   // the coalition watches for faults
};

// The task manager's events as the run reports them, step by step, and the
// faults the run injected (robot indices).
class LiveLog final : public live::RunObserver {
 public:
  void OnStep(const live::Run& run) override {
    for (const TaskEvent& e : run.StepTaskEvents()) events.push_back(e);
  }
  void OnEvent(const live::Run& run, const live::RunEvent& e) override {
    if (e.type != "fault_injected") return;
    const std::string& id = e.fields.Find("robot")->string();
    const auto& robots = run.Settings().world.robots;
    for (int r = 0; r < static_cast<int>(robots.size()); ++r) {
      if (robots[r].id == id) injected.push_back(r);
    }
  }
  std::vector<TaskEvent> events;
  std::vector<int> injected;
};

// The live loop as the run command drives it, in real physics: `l` as a
// scenario built in code, run by live::Run (the task manager it builds from
// l.problem and l.specs drives the robots it serves; the others stand or
// follow a script), with the run's own faults.
class LiveLoop {
 public:
  // `seed` is the run's (sensors, behaviors' random walks).
  LiveLoop(const Live& l, std::uint64_t seed, const LiveOptions& options = {})
      : scenario_(live::ScenarioFromDef(l.def, "live_loop")) {
    live::SetTasks(scenario_, l.problem, l.specs, options.method, options.params);
    scenario_.scenario.seed = seed;
    scenario_.scenario.reannounce_every = options.reannounce_every;
    scenario_.scenario.has_faults = options.fault_monitor;
  }
  LiveLoop(const LiveLoop&) = delete;  // the run holds the scenario by reference
  LiveLoop& operator=(const LiveLoop&) = delete;

  // Before Run: robot `robot` replays `script`; a fault is injected.
  void Script(int robot, const std::vector<ScriptController::Step>& script) {
    harness::AddScript(scenario_.scenario, robot, script);
  }
  void Fault(const live::FaultSpec& fault) { scenario_.scenario.faults.push_back(fault); }

  // Before Run: `call` sees the run after every physics step.
  void EachStep(std::function<void(const live::Run&)> call) {
    each_step_ = std::make_unique<harness::EachStep>(std::move(call));
  }

  // Runs `seconds`; returns the events the task manager emitted. Once.
  const std::vector<TaskEvent>& Run(double seconds) {
    scenario_.scenario.duration = seconds;
    run_ = std::make_unique<live::Run>(scenario_);
    run_->AddObserver(&log_);
    if (each_step_) run_->AddObserver(each_step_.get());
    while (!run_->Done()) run_->Step();
    return log_.events;
  }

  const TaskManager& Manager() const { return *run_->Tasks(); }
  const sim::World& World() const { return run_->World(); }
  const sim::Pose2& RobotPose(int robot) const { return World().Bodies()[World().RobotBody(robot)].pose; }
  int Robots() const { return static_cast<int>(scenario_.scenario.world.robots.size()); }
  // The robots the run's faults hit, in order.
  const std::vector<int>& Injected() const { return log_.injected; }

 private:
  live::LoadedScenario scenario_;
  LiveLog log_;
  std::unique_ptr<harness::EachStep> each_step_;
  std::unique_ptr<live::Run> run_;  // last: destroyed before what it points to
};

// A fault that stops the drive of whichever robot serves task `task` at
// `at` [s] (the run's own fault, live::FaultSpec::task).
inline live::FaultSpec StopServing(const std::string& task, double at) {
  live::FaultSpec f;
  f.at = at;
  f.task = task;
  f.stop = true;
  return f;
}

// The body index of every robot in `bodies` (sim::BodiesFromDef order).
inline std::vector<int> RobotBodies(const std::vector<sim::BodyState>& bodies) {
  std::vector<int> robot_body;
  for (int b = 0; b < static_cast<int>(bodies.size()); ++b) {
    if (bodies[b].kind == sim::BodyKind::kRobot) robot_body.push_back(b);
  }
  return robot_body;
}

inline double Dist(const sim::Pose2& p, sim::Vec2 q) { return std::hypot(p.x - q.x, p.y - q.y); }

}  // namespace coalesce::behaviors::testing

#endif  // COALESCE_TESTS_BEHAVIORS_NAV_HARNESS_H_
