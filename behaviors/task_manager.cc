#include "behaviors/task_manager.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "allocation/method.h"
#include "allocation/task_views.h"
#include "behaviors/grid_planner.h"
#include "behaviors/task_registry.h"

namespace coalesce::behaviors {
namespace {

// The body index of `id` (an object or a robot of `def`), or -1.
int TargetBody(const sim::WorldDef& def, const std::string& id, const std::vector<int>& robot_body,
               const std::vector<int>& object_body) {
  if (id.empty()) return -1;
  for (size_t i = 0; i < def.objects.size(); ++i) {
    if (def.objects[i].id == id) return object_body[i];
  }
  for (size_t i = 0; i < def.robots.size(); ++i) {
    if (def.robots[i].id == id) return robot_body[i];
  }
  return -1;
}

// Records when a task's target (a sentry task's intruder, a robot or an
// object) first moves while the task runs: faster than 5 cm/s.
// `body` is the target's body index (-1: none), resolved once at the start.
void ObserveTaskTarget(double time, int body, const std::vector<sim::BodyState>& bodies,
                       double* moved_at) {
  if (*moved_at >= 0 || body < 0) return;
  if (sim::Norm(bodies[body].velocity) > 0.05) *moved_at = time;
}

// A task that is one robot's own (its member need, RequireMember, from
// params.robot in live/task_roles_check.cc: Zhang and Parker's "F1
// navigates") is where that robot is now, for the
// methods that weigh distance and for reach: its helpers go to it first (a
// leader must come within its follower's fiducial range). Its goal as the
// place sent the leader nearest the goal, which the follower 5.6 m behind
// could not see (scenarios/fault_line_leader.yaml under vig-adams).
void PlaceAtOwnRobot(allocation::Problem& snapshot, allocation::Task& task) {
  const int r = allocation::RequiredMember(snapshot, task);
  if (r >= 0 && snapshot.robots[r].pose) task.place = snapshot.robots[r].pose;
}

}  // namespace

const char* TaskOutcome(const TaskRecord& record) {
  return record.state == TaskState::kAnnounced && record.rounds > 0 ? "unassigned"
                                                                    : TaskStateName(record.state);
}

const char* TaskStateName(TaskState state) {
  switch (state) {
    case TaskState::kPending: return "pending";
    case TaskState::kAnnounced: return "announced";
    case TaskState::kRunning: return "running";
    case TaskState::kSucceeded: return "succeeded";
    case TaskState::kFailed: return "failed";
    case TaskState::kWaiting: return "waiting";
  }
  return "?";
}

TaskManager::TaskManager(const sim::WorldDef& def, allocation::Problem problem,
                         std::vector<TaskSpec> specs, TaskManagerOptions options)
    : def_(def), problem_(std::move(problem)), specs_(std::move(specs)), options_(std::move(options)),
      driver_(def.robots.size(), -1), commands_(def.robots.size()),
      comm_(std::make_shared<CommModel>(def)) {
  if (allocation::Registry::Global().Find(options_.method) == nullptr) {
    throw allocation::InputError("allocation.method", "a registered method",
                                 "\"" + options_.method + "\"");
  }
  // One static map for every task's global planning (built once: the walls
  // and obstacles never move).
  map_ = std::make_shared<const GridMap>(def_);
  reach_ = std::make_unique<const ReachMap>(def_);
  for (TaskSpec& spec : specs_) {
    spec.map = map_;
    // Each task's type, looked up once: its judge, parameters and flags.
    types_.push_back(TaskRegistry::Global().Find(spec.type));
    if (types_.back() != nullptr) ResolveTaskNumbers(types_.back()->params, &spec);
  }
  jams_ = JamMonitor(options_.jams);
  jams_.SetArena(def.arena.width, def.arena.height);
  for (const allocation::Task& t : problem_.tasks) {
    TaskRecord r;
    r.id = t.id;
    r.type = t.type;
    records_.push_back(r);
    enables_.push_back(-1);
    waits_on_.push_back(-1);
  }
}

Member TaskManager::MemberFor(int robot, const std::string& role) const {
  Member m;
  m.robot = robot;
  m.id = def_.robots[robot].id;
  m.role = role;
  m.type = &def_.robot_types.at(def_.robots[robot].type);
  m.fiducial_id = def_.robots[robot].fiducial_id;
  return m;
}

int TaskManager::ObjectIndex(const std::string& id) const {
  for (int i = 0; i < static_cast<int>(def_.objects.size()); ++i) {
    if (def_.objects[i].id == id) return i;
  }
  return -1;
}

void TaskManager::Emit(double time, const std::string& type, int task, const std::vector<int>& robots,
                       std::map<std::string, double> numbers,
                       std::map<std::string, std::string> texts) {
  TaskEvent e;
  e.time = time;
  e.type = type;
  e.task = problem_.tasks[task].id;
  for (int r : robots) e.robots.push_back(def_.robots[r].id);
  e.numbers = std::move(numbers);
  e.texts = std::move(texts);
  events_.push_back(std::move(e));
}

std::vector<TaskEvent> TaskManager::TakeEvents() {
  std::vector<TaskEvent> out;
  out.swap(events_);
  return out;
}

void TaskManager::AllocationRound(double time, const std::vector<sim::BodyState>& bodies,
                                  const std::vector<int>& robot_body,
                                  const std::vector<int>& object_body) {
  // The snapshot: live poses, robots serving a task are busy, and only the
  // announced tasks are on offer (the others are either done or not here yet).
  allocation::Problem snapshot = problem_;
  snapshot.time = time;
  for (size_t r = 0; r < snapshot.robots.size(); ++r) {
    const sim::Pose2& p = bodies[robot_body[r]].pose;
    snapshot.robots[r].pose = allocation::Position{p.x, p.y, p.theta};
    snapshot.robots[r].busy = snapshot.robots[r].busy || driver_[r] >= 0;
  }
  ApplyFaults(snapshot);  // faults: failed robots are busy, lost devices gone
  // Who sees whom comes from the sensor models in the world as it is now.
  snapshot.visibility = LiveVisibilityNow(snapshot, bodies, robot_body);
  std::vector<int> offered;
  snapshot.tasks.clear();
  for (size_t t = 0; t < problem_.tasks.size(); ++t) {
    if (records_[t].state != TaskState::kAnnounced) continue;
    offered.push_back(static_cast<int>(t));
    snapshot.tasks.push_back(problem_.tasks[t]);
    PlaceAtOwnRobot(snapshot, snapshot.tasks.back());
  }
  if (offered.empty()) return;
  MarkOutOfReach(*reach_, snapshot);
  const allocation::Result result = allocation::RunMethod(options_.method, snapshot, options_.params);
  for (int t : offered) ++records_[t].rounds;
  if (options_.reference_optimal) ReferenceOptimal(snapshot, result, offered);
  for (const allocation::Assignment& a : result.assignments) {
    const int task = offered[a.task];
    TaskRecord& rec = records_[task];
    std::vector<std::string> ids;
    for (int r : a.robots) ids.push_back(def_.robots[r].id);
    rec.coalition = ids;
    rec.leader = a.leader >= 0 ? def_.robots[a.leader].id : "";
    rec.slots.clear();
    for (const auto& [slot, robot] : a.slots) rec.slots[slot] = def_.robots[robot].id;
    rec.score = a.score;
    rec.score_name = a.score_name;
    rec.allocated_at = time;
    Emit(time, "task_allocated", task, a.robots, {{"score", a.score}},
         {{"method", options_.method}, {"score_name", a.score_name}});

    Running run;
    run.task = task;
    run.behavior = MakeTaskBehavior(problem_.tasks[task].type);
    if (!run.behavior) {
      rec.state = TaskState::kFailed;
      rec.finished_at = time;
      rec.reason = "no behavior carries out tasks of type '" + problem_.tasks[task].type + "'";
      Emit(time, "task_failed", task, a.robots, {}, {{"reason", rec.reason}});
      continue;
    }
    // Roles are the ones the coalition was bound to (allocation's
    // BindRoles, the same for every method); for a task of no declared
    // roles, the slots the method filled, and "leader" for the leader of a
    // leader-follower coalition.
    std::map<int, std::string> role;
    for (const auto& [slot, robot] : a.slots) role[robot] = slot;
    if (a.leader >= 0 && !role.count(a.leader)) role[a.leader] = "leader";
    for (const auto& [robot, bound] : a.roles) {
      if (!bound.empty()) role[robot] = bound;
    }
    std::function<double(int)> to_goal;
    // In a line only: with one post per member, a member's index is its post.
    if (const std::optional<sim::Vec2>& goal = specs_[task].goal; goal && specs_[task].posts.empty()) {
      to_goal = [&, g = *goal](int r) {
        const sim::Pose2& p = bodies[robot_body[r]].pose;
        return std::hypot(p.x - g.x, p.y - g.y);
      };
    }
    for (int r : MemberOrder(task, a, to_goal)) {
      run.members.push_back(MemberFor(r, role.count(r) ? role[r] : ""));
      driver_[r] = task;
    }
    run.channel = MakeChannel(run.members);
    const int object = ObjectIndex(specs_[task].target);
    if (object >= 0) run.target_start = bodies[object_body[object]].pose;
    run.target_body = TargetBody(def_, specs_[task].target, robot_body, object_body);
    // Faults: a repaired task restarts from where it stands (task_repair.cc).
    run.behavior->Start(time, StartSpec(time, run, bodies, object_body), run.members);
    rec.state = TaskState::kRunning;
    Emit(time, "task_started", task, a.robots);
    running_.push_back(std::move(run));
  }
  for (const allocation::Unassigned& u : result.unassigned) {
    Emit(time, "task_unassigned", offered[u.task], {}, {}, {{"reason", u.reason}});
    // The last round's word on a task nobody serves, for its outcome.
    TaskRecord& rec = records_[offered[u.task]];
    if (rec.state == TaskState::kAnnounced) rec.reason = options_.method + ": " + u.reason;
  }
  // Preconditions the method planned (IQ-ASyMTRe's find-entity) start now.
  StartPlanSteps(time, result, offered);
}

void TaskManager::ReferenceOptimal(const allocation::Problem& snapshot, const allocation::Result& result,
                                   const std::vector<int>& offered) {
  const auto start = std::chrono::steady_clock::now();
  const double value = allocation::TotalValue(snapshot, result);
  double optimal = -1;
  std::string note;
  const long long free_robots = std::count_if(snapshot.robots.begin(), snapshot.robots.end(),
                                              [](const allocation::Robot& r) { return !r.busy; });
  // The exact search grows as C(free robots, k): past a few dozen it is no
  // reference within a bounded time, as for the start optimum.
  if (free_robots > kReferenceMaxRobots) {
    note = std::to_string(free_robots) + " free robots, over " + std::to_string(kReferenceMaxRobots);
  } else {
    try {
      const allocation::Result best = options_.method == "optimal"
                                          ? result
                                          : allocation::RunMethod("optimal", snapshot, allocation::Tree());
      // Past its node limit the search's best is a proven optimum only when
      // it serves every task offered (the bound: their summed value).
      const auto hit = best.stats.extra.find("node_limit_hit");
      double all = 0;
      for (const allocation::Task& t : snapshot.tasks) all += t.value;
      const double found = allocation::TotalValue(snapshot, best);
      if (hit != best.stats.extra.end() && hit->second != 0 && found < all - 1e-9) {
        note = "optimal: node limit reached, not proven";
      } else {
        optimal = found;
      }
    } catch (const std::exception& e) {
      note = std::string("optimal: ") + e.what();
    }
  }
  for (int t : offered) {
    records_[t].round_value = value;
    records_[t].round_optimal = optimal;
    records_[t].optimal_note = note;
  }
  reference_wall_seconds_ +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void TaskManager::Judge(double time, Running& run, const BehaviorStatus& status,
                        const std::vector<sim::BodyState>& bodies,
                        const std::vector<int>& robot_body, const std::vector<int>& object_body) {
  TaskRecord& rec = records_[run.task];
  // What the world says, where the task's type can say it (its registered
  // judge, task_judge.h); without one the behavior's word stands.
  Verdict verdict{status.state == BehaviorState::kDone, status.reason, rec.measured};
  const TaskTypeInfo* type = types_[run.task];
  if (type != nullptr && type->judge) {
    const JudgeInput world{.time = time,
                           .started_at = rec.allocated_at,
                           .spec = specs_[run.task],
                           .members = run.members,
                           .behavior = *run.behavior,
                           .def = def_,
                           .bodies = bodies,
                           .robot_body = robot_body,
                           .object_body = object_body,
                           .target_object = ObjectIndex(specs_[run.task].target),
                           .target_body = run.target_body,
                           .target_start = run.target_start,
                           .target_moved_at = run.target_moved_at,
                           .robots = problem_.robots,
                           .sensors = sensors_};
    type->judge(world, &verdict);
  }
  rec.measured = std::move(verdict.measured);
  const bool success = verdict.success;
  const std::string& why = verdict.reason;
  rec.state = success ? TaskState::kSucceeded : TaskState::kFailed;
  rec.finished_at = time;
  rec.reason = why;
  std::vector<int> robots;
  for (const Member& m : run.members) {
    robots.push_back(m.robot);
    driver_[m.robot] = -1;
    commands_[m.robot] = {};
  }
  Emit(time, success ? "task_succeeded" : "task_failed", run.task, robots, rec.measured,
       {{"reason", why}});
  if (enables_[run.task] >= 0) PlanStepFinished(time, run.task, success);
}

void TaskManager::Step(double time, const std::vector<sim::BodyState>& bodies,
                       const std::vector<int>& robot_body, const std::vector<int>& object_body,
                       const sim::RobotSensors& sensors) {
  MonitorFaults(time, bodies, robot_body, object_body, sensors);  // faults: detect and repair
  sensors_ = &sensors;
  bool round = false;
  for (size_t t = 0; t < problem_.tasks.size(); ++t) {
    if (records_[t].state == TaskState::kPending && problem_.tasks[t].arrival <= time + 1e-9 &&
        PreconditionsMet(time, static_cast<int>(t))) {
      records_[t].state = TaskState::kAnnounced;
      records_[t].announced_at = time;
      Emit(time, "task_announced", static_cast<int>(t), {}, {{"priority", problem_.tasks[t].priority}});
      round = true;
    }
  }
  // A plan step finished: its initiating task was announced again.
  if (plan_round_due_) {
    plan_round_due_ = false;
    round = true;
  }
  // Timers: a task nobody could take is announced again.
  if (!round && next_round_ >= 0 && time + 1e-9 >= next_round_) {
    for (size_t t = 0; t < problem_.tasks.size(); ++t) {
      if (records_[t].state == TaskState::kAnnounced) {
        Emit(time, "task_reannounced", static_cast<int>(t));
        round = true;
      }
    }
    next_round_ = -1;
  }
  if (round) {
    // Timed for the run's timing section only; nothing depends on it.
    const auto round_start = std::chrono::steady_clock::now();
    const double reference_before = reference_wall_seconds_;
    AllocationRound(time, bodies, robot_body, object_body);
    allocation_wall_seconds_ +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - round_start).count() -
        (reference_wall_seconds_ - reference_before);
    const bool waiting = std::any_of(records_.begin(), records_.end(), [](const TaskRecord& r) {
      return r.state == TaskState::kAnnounced;
    });
    next_round_ = waiting ? time + options_.reannounce_every : -1;
  }
  // Who hears whom: positions at the instant the behaviors post, read only
  // when a range-limited channel can be posted to (the bodies do not move
  // within a Step, so this equals an update at its start).
  if (options_.messages == MessageReach::kCommRange && !running_.empty()) {
    comm_->Update(bodies, robot_body, &sensors);
  }
  for (auto it = running_.begin(); it != running_.end();) {
    if (types_[it->task] != nullptr && types_[it->task]->watches_target_motion) {
      ObserveTaskTarget(time, it->target_body, bodies, &it->target_moved_at);
    }
    std::vector<const sim::RobotReadings*> readings;
    for (const Member& m : it->members) readings.push_back(&sensors.Readings(m.robot));
    const std::size_t posted = it->channel->Posted();
    const std::vector<WheelCommand> cmds = it->behavior->Step(time, readings, *it->channel);
    records_[it->task].messages += static_cast<int>(it->channel->Posted() - posted);
    SampleLocalization(*it, bodies, robot_body);
    for (size_t i = 0; i < it->members.size() && i < cmds.size(); ++i) {
      commands_[it->members[i].robot] = cmds[i];
    }
    const BehaviorStatus status = it->behavior->Status();
    // Faults: before a failed task is judged, its members' drives are probed.
    if (status.state == BehaviorState::kFailed && DiagnoseFailure(time, *it, sensors)) {
      ++it;
      continue;
    }
    if (status.state != BehaviorState::kRunning) {
      Judge(time, *it, status, bodies, robot_body, object_body);
      it = running_.erase(it);
      // Freed robots may serve a task that is still waiting.
      if (next_round_ < 0 && std::any_of(records_.begin(), records_.end(), [](const TaskRecord& r) {
            return r.state == TaskState::kAnnounced;
          })) {
        next_round_ = time;
      }
    } else {
      ++it;
    }
  }
  WatchJams(time, bodies, robot_body, sensors);  // jams: report, yield
  ApplyProbes();  // faults: a suspect's wheels follow the drive probe
}

}  // namespace coalesce::behaviors
