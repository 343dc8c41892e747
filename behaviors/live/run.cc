#include "behaviors/live/run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "allocation/device_attributes.h"
#include "allocation/method.h"
#include "behaviors/controller_registry.h"
#include "behaviors/live/params.h"
#include "behaviors/live/reference.h"
#include "behaviors/live/task_roles_check.h"
#include "sim/rng.h"
#include "sim/world_factory.h"

namespace coalesce::live {
namespace {

std::int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// steady_clock: a vDSO read, no system call (unlike this thread's CPU clock).
// Each Lap charges the time since the previous one to a phase.
class PhaseTimer {
 public:
  PhaseTimer() : last_(NowNs()) {}
  void Lap(double& phase) {
    const std::int64_t now = NowNs();
    phase += static_cast<double>(now - last_) * 1e-9;
    last_ = now;
  }

 private:
  std::int64_t last_;
};

// The robot's controller, from the controller registry (the loader checked
// the name and parameters).
std::unique_ptr<behaviors::Controller> MakeController(const Scenario& s, int robot) {
  const ControllerSpec& spec = s.controllers[robot];
  const behaviors::ControllerInfo& info = *behaviors::ControllerRegistry::Global().Find(spec.behavior);
  behaviors::ControllerContext context;
  context.robot = robot;
  context.robot_id = s.world.robots[robot].id;
  context.seed = s.seed;
  context.params = behaviors::ControllerParams(info, spec.params);
  for (const ScriptCommand& c : s.script) {
    if (c.robot == robot) context.script.push_back({c.at, {c.left, c.right}});
  }
  context.type = &s.world.robot_types.at(s.world.robots[robot].type);
  return info.make(context);
}

// Per robot: it stands by the built-in idle controller with no script (and
// the caller installs no controllers of its own), so nothing but the jam
// watch would ever move it.
std::vector<bool> StandingIdle(const Scenario& s, bool own_controllers) {
  std::vector<bool> standing(s.world.robots.size(), !own_controllers);
  for (std::size_t r = 0; r < standing.size(); ++r) {
    if (s.controllers[r].behavior != "idle") standing[r] = false;
  }
  for (const ScriptCommand& c : s.script) standing[c.robot] = false;
  return standing;
}

// Pairs of bodies in contact, a stable set to diff between steps.
std::set<std::pair<int, int>> ContactPairs(const std::vector<sim::Contact>& contacts) {
  std::set<std::pair<int, int>> pairs;
  for (const sim::Contact& c : contacts) {
    pairs.insert({std::min(c.body_a, c.body_b), std::max(c.body_a, c.body_b)});
  }
  return pairs;
}

// The bodies a robot's fiducial sensors report now.
std::set<int> FiducialSightings(const sim::RobotReadings& readings) {
  std::set<int> seen;
  for (const sim::DeviceReading& d : readings.devices) {
    if (d.kind != sim::DeviceKind::kFiducial || !d.valid) continue;
    for (const sim::FiducialDetection& det : d.fiducial.detections) seen.insert(det.body);
  }
  return seen;
}

// The number of fixed steps that cover `duration` (the last step may end
// past it by less than one step). Rejects durations that make no step or
// more than kMaxDuration allows, at the key that set them.
std::int64_t StepCount(const Scenario& s, bool from_flag) {
  const double dt = s.world.physics.time_step;
  // A scenario built in code has no document to point into.
  const Mark mark = from_flag ? Mark{"--duration", 0, 0}
                    : s.doc  ? s.doc->MarkOf("duration")
                             : Mark{s.path, 0, 0};
  const std::string key = from_flag ? "--duration" : "duration";
  if (!(s.duration > 0) || s.duration > kMaxDuration) {
    throw LoadError(mark, key, "a duration in (0, " + std::to_string(static_cast<long long>(kMaxDuration)) + "] s",
                    std::to_string(s.duration));
  }
  const double steps = std::ceil(s.duration / dt - 1e-9);
  if (steps < 1) throw LoadError(mark, key, "at least one time step (" + std::to_string(dt) + " s)",
                                 std::to_string(s.duration));
  return static_cast<std::int64_t>(steps);
}

// The file's allocation.params with `overrides` (a map) set over them.
allocation::Tree MergeParams(allocation::Tree base, const allocation::Tree& overrides) {
  if (!overrides.is_map()) return base;
  if (!base.is_map()) base = allocation::Tree::Map("allocation.params");
  for (const auto& [key, value] : overrides.AsMap()) {
    const allocation::Tree* old = base.Find(key);
    base.Set(key, value.is_map() && old != nullptr ? MergeParams(*old, value) : value);
  }
  return base;
}

// A program's faults are not checked by the loader: a robot out of range
// would index past the world's robots mid-run.
void CheckFaults(const Scenario& s) {
  for (const FaultSpec& f : s.faults) {
    if (!f.task.empty()) continue;
    if (f.robot < 0 || f.robot >= static_cast<int>(s.world.robots.size())) {
      throw std::invalid_argument("a fault for robot " + std::to_string(f.robot) + " of " +
                                  std::to_string(s.world.robots.size()));
    }
  }
}

}  // namespace

sim::JsonValue PhaseJson(const PhaseTimes& p) {
  return sim::JsonValue::Object({{"allocation", p.allocation},
                                 {"sensing", p.sensing},
                                 {"physics", p.physics},
                                 {"behaviors", p.behaviors},
                                 {"recording", p.recording},
                                 {"other", p.other}});
}

std::vector<LoadedScenario::Task> LoadedScenario::Tasks() const {
  std::vector<Task> out;
  for (size_t i = 0; i < scenario.tasks.size(); ++i) {
    Task t;
    t.spec = &scenario.tasks[i];
    if (problem && i < problem->problem.tasks.size()) t.need = &problem->problem.tasks[i];
    out.push_back(t);
  }
  return out;
}

LoadedScenario LoadRunScenario(const std::string& path) {
  LoadedScenario out;
  out.scenario = LoadScenario(path);
  // The allocation part (tasks, method, allocation criteria) is checked as
  // strictly as `coalesce allocate` checks it, before anything runs, from
  // the same parsed document.
  if (out.scenario.doc->Root().Find("tasks")) out.problem = ReadProblemDocument(out.scenario.doc, out.scenario.world_doc);
  if (out.problem && !out.problem->problem.tasks.empty() &&
      out.problem->problem.robots.size() != out.scenario.world.robots.size()) {
    throw LoadError(out.problem->doc->MarkOf("tasks"), "robots",
                    "the team listed under robots: in the scenario itself",
                    "tasks for a team defined elsewhere");
  }
  if (out.problem) {
    out.scenario.warnings =
        AttachRoles(out.scenario.tasks, out.problem->problem, out.scenario.doc.get());
  }
  return out;
}

LoadedScenario ScenarioFromDef(sim::WorldDef world, const std::string& name) {
  LoadedScenario out;
  out.scenario.path = name;
  out.scenario.name = name;
  // Idle: a robot nobody drives stands still.
  out.scenario.controllers.resize(world.robots.size());
  out.scenario.world = std::move(world);
  // What the world loader does for a file: every device gets each attribute
  // of its kind it does not state (allocation/device_attributes.h).
  sim::ResolveDeviceDefaults(out.scenario.world);
  return out;
}

void SetTasks(LoadedScenario& scenario, allocation::Problem problem,
              std::vector<behaviors::TaskSpec> specs, const std::string& method,
              allocation::Tree params) {
  if (problem.robots.size() != scenario.scenario.world.robots.size()) {
    throw std::invalid_argument("SetTasks: the problem's team is not the world's (" +
                                std::to_string(problem.robots.size()) + " robots, the world has " +
                                std::to_string(scenario.scenario.world.robots.size()) + ")");
  }
  if (specs.size() != problem.tasks.size()) {
    throw std::invalid_argument("SetTasks: one TaskSpec per problem task (" +
                                std::to_string(specs.size()) + " for " +
                                std::to_string(problem.tasks.size()) + ")");
  }
  // As the problem loader does: the same device table as the world's.
  for (allocation::Robot& robot : problem.robots) {
    for (allocation::Device& d : robot.devices) allocation::ResolveDeviceDefaults(d.kind, d.attributes);
  }
  scenario.scenario.warnings = AttachRoles(specs, problem, nullptr);
  ProblemFile file;
  file.path = scenario.scenario.path;
  file.problem = std::move(problem);
  file.method = method;
  file.params = std::move(params);
  scenario.problem = std::move(file);
  scenario.scenario.tasks = std::move(specs);
}

Run::Run(const LoadedScenario& scenario, RunOptions options)
    : scenario_(scenario), settings_(scenario.scenario), team_(options.team) {
  if (options.seed) settings_.seed = *options.seed;
  if (options.duration) settings_.duration = *options.duration;
  if (options.engine) settings_.engine = *options.engine;
  steps_ = StepCount(settings_, options.duration.has_value());
  CheckFaults(settings_);
  // A file's faults are sorted at load; a program's may come in any order.
  std::stable_sort(settings_.faults.begin(), settings_.faults.end(),
                   [](const FaultSpec& a, const FaultSpec& b) { return a.at < b.at; });
  const ProblemFile* problem = scenario_.problem ? &*scenario_.problem : nullptr;
  if (!options.method.empty()) CheckMethodName(options.method);
  if (problem != nullptr && !problem->problem.tasks.empty()) {
    method_ = !options.method.empty() ? options.method
              : !problem->method.empty() ? problem->method
                                         : kDefaultMethod;
    // The file's params belong to the file's method; another method starts
    // from its own defaults.
    const bool file_method = method_ == (problem->method.empty() ? kDefaultMethod : problem->method);
    // What a caller sets is checked against the method's declared
    // parameters; the file's own were checked at load.
    CheckParams(method_, options.params);
    params_ = MergeParams(file_method ? problem->params : allocation::Tree(), options.params);
  }
  world_ = sim::MakeWorld(settings_.engine, settings_.world);
  sensors_ = std::make_unique<sim::SensorSystem>(settings_.world, settings_.seed);
  if (!method_.empty()) {
    std::vector<behaviors::TaskSpec> specs;
    for (behaviors::TaskSpec spec : settings_.tasks) {
      // A behavior's random walk follows the run's seed.
      spec.numbers["seed"] = static_cast<double>(settings_.seed % (1ULL << 52));
      specs.push_back(std::move(spec));
    }
    behaviors::TaskManagerOptions topts;
    topts.method = method_;
    topts.params = params_;
    topts.reannounce_every = settings_.reannounce_every;
    topts.reference_optimal = options.reference_optimal;
    topts.faults = settings_.fault_monitor;  // thresholds: scenario key fault_monitor
    topts.faults.enabled = settings_.has_faults;  // faults: the coalition watches for them
    topts.jams = settings_.jams;
    topts.messages = settings_.messages_everyone ? behaviors::MessageReach::kEveryone
                                                 : behaviors::MessageReach::kCommRange;
    topts.standing = StandingIdle(settings_, options.controller != nullptr);
    tasks_ = std::make_unique<behaviors::TaskManager>(settings_.world, problem->problem,
                                                      std::move(specs), topts);
  }
  const int robots = static_cast<int>(settings_.world.robots.size());
  for (int r = 0; r < robots; ++r) robot_body_.push_back(world_->RobotBody(r));
  for (int o = 0; o < static_cast<int>(settings_.world.objects.size()); ++o) {
    object_body_.push_back(world_->ObjectBody(o));
  }
  for (int r = 0; r < robots; ++r) {
    std::unique_ptr<behaviors::Controller> own =
        options.controller ? options.controller(settings_, r) : nullptr;
    controllers_.push_back(own ? std::move(own) : MakeController(settings_, r));
  }
  seen_.resize(robots);
  // An expect: entry naming a reference run is judged as the run goes.
  for (const RunExpectation& e : settings_.expect) {
    if (e.check.Find("reference") == nullptr) continue;
    own_observers_.push_back(ReferenceCheckOf(settings_.path, e.check, e.mark));
    AddObserver(own_observers_.back().get());
  }
}

Run::~Run() = default;

void Run::AddObserver(RunObserver* observer) { observers_.push_back(observer); }

double Run::Time() const { return world_->Time(); }

double Run::WallSeconds() const {
  if (step_ < 0) return 0;
  return static_cast<double>((wall_end_ns_ >= 0 ? wall_end_ns_ : NowNs()) - wall_start_ns_) * 1e-9;
}

void Run::Notify(void (*call)(RunObserver&, const Run&)) {
  for (RunObserver* o : observers_) {
    const std::int64_t start = NowNs();
    call(*o, *this);
    const double seconds = static_cast<double>(NowNs() - start) * 1e-9;
    (o->kind() == RunObserver::Kind::kOther ? phases_.other : phases_.recording) += seconds;
  }
}

void Run::Emit(double time, const std::string& type, sim::JsonValue fields) {
  const RunEvent event{time, type, std::move(fields)};
  for (RunObserver* o : observers_) o->OnEvent(*this, event);
}

// The initial state: contacts and sensing at t = 0, its events, the first
// OnStep (the first trajectory row and snapshot).
void Run::Start() {
  step_ = 0;
  wall_start_ns_ = NowNs();
  PhaseTimer lap;
  contacts_ = world_->Contacts();
  lap.Lap(phases_.physics);
  sensors_->Update(world_->Time(), world_->Bodies(), contacts_);
  lap.Lap(phases_.sensing);
  motions_.Track(world_->Bodies());
  Notify([](RunObserver& o, const Run& r) { o.OnStart(r); });
  EmitContactAndDetectionEvents(world_->Time());
  Notify([](RunObserver& o, const Run& r) { o.OnStep(r); });
}

// The robot a fault hits: its own, or the first one its task drives now
// (-1: nobody serves that task).
int Run::FaultVictim(const FaultSpec& f) const {
  if (f.task.empty()) return f.robot;
  int task = -1;
  for (int i = 0; i < static_cast<int>(settings_.tasks.size()); ++i) {
    if (settings_.tasks[i].id == f.task) task = i;
  }
  if (task < 0 || !tasks_) return -1;
  for (int r = 0; r < static_cast<int>(robot_body_.size()); ++r) {
    if (tasks_->DrivingTask(r) == task) return r;
  }
  return -1;
}

// Faults: each is injected at its instant, physically (the drive, the
// device); the task manager is told only for its bookkeeping.
void Run::InjectFaults(double t) {
  for (; next_fault_ < settings_.faults.size() && settings_.faults[next_fault_].at <= t + 1e-9;
       ++next_fault_) {
    const FaultSpec& f = settings_.faults[next_fault_];
    const int robot = FaultVictim(f);
    if (robot < 0) continue;
    sim::JsonValue fields = sim::JsonValue::Object(
        {{"robot", settings_.world.robots[robot].id}, {"fault", f.stop ? "stop" : "kill"}});
    if (f.stop) {
      world_->SetRobotEnabled(robot, false);
    } else {
      sensors_->SetDeviceEnabled(robot, f.device, false);
      fields.Set("device", f.device);
    }
    Emit(t, "fault_injected", std::move(fields));
    if (tasks_) tasks_->NoteInjectedFault(t, robot, f.stop ? "stop" : f.device);
  }
}

// A robot the program's team driver drives follows it; one serving a task
// its task behavior; the others their own controller.
void Run::DriveRobots(double t) {
  if (tasks_) tasks_->Step(t, world_->Bodies(), robot_body_, object_body_, *sensors_);
  if (team_) team_->Step(t, *this);
  for (int r = 0; r < static_cast<int>(controllers_.size()); ++r) {
    const behaviors::WheelCommand c = CommandOf(r, t);
    world_->SetWheelSpeeds(r, c.left, c.right);
  }
}

behaviors::WheelCommand Run::CommandOf(int r, double t) {
  if (team_ && team_->Drives(r)) return team_->Command(r);
  if (tasks_ && tasks_->Drives(r)) return tasks_->Command(r);
  return controllers_[r]->Update(t, sensors_->Readings(r));
}

void Run::EmitTaskEvents() {
  if (!tasks_) return;
  step_task_events_ = tasks_->TakeEvents();
  for (const behaviors::TaskEvent& e : step_task_events_) {
    sim::JsonValue fields = sim::JsonValue::Object();
    if (!e.task.empty()) fields.Set("task", e.task);  // a fault on an idle robot has none
    if (!e.robots.empty()) {
      sim::JsonValue robots = sim::JsonValue::Array();
      for (const std::string& r : e.robots) robots.Push(r);
      fields.Set("robots", std::move(robots));
    }
    for (const auto& [k, v] : e.numbers) fields.Set(k, v);
    for (const auto& [k, v] : e.texts) fields.Set(k, v);
    Emit(e.time, e.type, std::move(fields));
  }
}

void Run::EmitContactAndDetectionEvents(double t) {
  const std::vector<sim::BodyState>& bodies = world_->Bodies();
  const std::set<std::pair<int, int>> now = ContactPairs(contacts_);
  auto pair_fields = [&](const std::pair<int, int>& p) {
    return sim::JsonValue::Object({{"a", bodies[p.first].id}, {"b", bodies[p.second].id}});
  };
  for (const auto& p : now) {
    if (!touching_.count(p)) Emit(t, "contact_began", pair_fields(p));
  }
  for (const auto& p : touching_) {
    if (!now.count(p)) Emit(t, "contact_ended", pair_fields(p));
  }
  touching_ = now;
  for (int r = 0; r < static_cast<int>(seen_.size()); ++r) {
    const std::set<int> now_seen = FiducialSightings(sensors_->Readings(r));
    auto fields = [&](int b) {
      return sim::JsonValue::Object({{"robot", settings_.world.robots[r].id}, {"sees", bodies[b].id}});
    };
    for (int b : now_seen) {
      if (!seen_[r].count(b)) Emit(t, "detection_began", fields(b));
    }
    for (int b : seen_[r]) {
      if (!now_seen.count(b)) Emit(t, "detection_ended", fields(b));
    }
    seen_[r] = now_seen;
  }
}

// A NaN or infinite pose or velocity would poison every later step and
// every measurement silently: stop the run and name the body and instant.
void Run::CheckFinite(double t) const {
  for (const sim::BodyState& b : world_->Bodies()) {
    const bool finite = std::isfinite(b.pose.x) && std::isfinite(b.pose.y) &&
                        std::isfinite(b.pose.theta) && std::isfinite(b.velocity.x) &&
                        std::isfinite(b.velocity.y) && std::isfinite(b.angular_velocity);
    if (!finite) {
      throw RunError("the state of body '" + b.id + "' became non-finite at t = " +
                     std::to_string(t) + " s (a mass, force or speed beyond what the engine resolves?)");
    }
  }
}

void Run::Step() {
  if (step_ < 0) Start();
  if (Done()) return;
  PhaseTimer lap;
  const double t = world_->Time();
  InjectFaults(t);
  DriveRobots(t);
  lap.Lap(phases_.behaviors);
  world_->Step();
  const double now = world_->Time();
  contacts_ = world_->Contacts();
  lap.Lap(phases_.physics);
  CheckFinite(now);
  sensors_->Update(now, world_->Bodies(), contacts_);
  lap.Lap(phases_.sensing);
  ++step_;
  // The step's task events first, then contacts and detections: the order
  // events.jsonl has always had.
  EmitTaskEvents();
  motions_.Track(world_->Bodies());
  EmitContactAndDetectionEvents(now);
  lap.Lap(phases_.recording);
  Notify([](RunObserver& o, const Run& r) { o.OnStep(r); });
  if (Done()) wall_end_ns_ = NowNs();
}

RunResult Run::RunToEnd() {
  while (!Done()) Step();
  return Finish();
}

RunResult Run::Result() const {
  RunResult r;
  r.scenario = settings_.path;
  r.name = settings_.name;
  r.engine = world_->EngineName();
  r.method = method_;
  r.seed = settings_.seed;
  r.simulated = world_->Time();
  r.steps = world_->StepCount();
  r.motions = motions_.motions();
  if (tasks_) {
    r.tasks = tasks_->Records();
    r.counts = tasks_->Counts();
  }
  r.criteria = EvaluateRunExpectations(settings_, r.motions, r.tasks, r.counts ? &*r.counts : nullptr, method_);
  if (tasks_) {
    // The paper's expected coalitions, checked on the ones the live loop formed.
    for (CriterionResult& c : EvaluateLiveAllocation(*scenario_.problem, method_, r.tasks)) {
      r.criteria.push_back(c);
    }
  }
  for (const RunObserver* o : observers_) {
    for (CriterionResult& c : o->Criteria(*this)) r.criteria.push_back(std::move(c));
  }
  for (const CriterionResult& c : r.criteria) r.passed = r.passed && c.passed;
  r.wall_seconds = WallSeconds();
  r.phases = phases_;
  // Allocation rounds run inside TaskManager::Step, timed there.
  if (tasks_) {
    r.phases.allocation = tasks_->AllocationWallSeconds();
    r.phases.behaviors -= r.phases.allocation;
  }
  return r;
}

RunResult Run::Finish() {
  if (finished_) return *finished_;
  if (step_ < 0) Start();
  finished_ = Result();
  for (RunObserver* o : observers_) o->OnFinish(*this, *finished_);
  return *finished_;
}

}  // namespace coalesce::live
