// The task manager's fault handling: it watches every robot through the
// fault monitor (behaviors/fault_monitor.h), drops a member found faulty
// (stalled drive, or a silent device its task needs), and repairs the task:
// the task is announced again and an allocation round runs at once with the
// remaining and free robots, so the scenario's method decides the new
// coalition; the behavior restarts with it from where the task stands. When
// no coalition can be formed, the task fails with the reason and what was
// measured so far.
#include <algorithm>
#include <optional>

#include "behaviors/task_manager.h"

namespace coalesce::behaviors {
namespace {

bool IsPoseKind(sim::DeviceKind k) {
  return k == sim::DeviceKind::kGps || k == sim::DeviceKind::kOdometry;
}

// Where a robot's own working pose device (gps, else odometry) says it is.
std::optional<sim::Pose2> LastPose(const sim::RobotReadings& r, const std::vector<std::string>& lost) {
  for (sim::DeviceKind kind : {sim::DeviceKind::kGps, sim::DeviceKind::kOdometry}) {
    for (const sim::DeviceReading* d : r.AllOf(kind)) {
      if (!d->valid || std::find(lost.begin(), lost.end(), d->name) != lost.end()) continue;
      return d->pose.pose;
    }
  }
  return std::nullopt;
}

}  // namespace

void TaskManager::NoteInjectedFault(double time, int robot, const std::string& what) {
  injected_.push_back({time, robot, what});
}

bool TaskManager::Failed(int robot) const {
  return robot >= 0 && robot < static_cast<int>(failed_.size()) && failed_[robot];
}

TaskCounts TaskManager::Counts() const {
  TaskCounts c;
  for (const TaskRecord& r : records_) {
    if (r.state == TaskState::kSucceeded) {
      ++c.completed;
      if (r.faults > 0) ++c.completed_despite_faults;
    }
    if (r.state == TaskState::kFailed) ++c.failed;
    if (std::string(TaskOutcome(r)) == "unassigned") ++c.unassigned;
    c.repairs += r.repairs;
  }
  c.faults_injected = static_cast<int>(injected_.size());
  c.faults_detected = faults_detected_;
  return c;
}

void TaskManager::ApplyFaults(allocation::Problem& snapshot) const {
  if (monitor_ == nullptr) return;
  for (size_t r = 0; r < snapshot.robots.size(); ++r) {
    allocation::Robot& robot = snapshot.robots[r];
    if (failed_[r]) robot.busy = true;
    const std::vector<std::string>& lost = monitor_->LostDevices(static_cast<int>(r));
    if (lost.empty()) continue;
    // A dead device is no resource: the robot bids with what still works.
    const size_t before = robot.devices.size();
    robot.devices.erase(std::remove_if(robot.devices.begin(), robot.devices.end(),
                                       [&](const allocation::Device& d) {
                                         return std::find(lost.begin(), lost.end(), d.name) !=
                                                lost.end();
                                       }),
                        robot.devices.end());
    if (robot.devices.size() != before) allocation::DeriveRobotResources(snapshot.space, robot);
  }
}

void TaskManager::ApplyProbes() {
  if (monitor_ == nullptr) return;
  for (int r = 0; r < static_cast<int>(driver_.size()); ++r) {
    if (driver_[r] >= 0 && monitor_->Probing(r)) commands_[r] = monitor_->ProbeCommand(r);
  }
}

TaskSpec TaskManager::StartSpec(double time, Running& run, const std::vector<sim::BodyState>& bodies,
                                const std::vector<int>& object_body) {
  const int task = run.task;
  auto it = origins_.find(task);
  if (it == origins_.end()) {
    origins_[task] = Origin{time, run.target_start};
    return specs_[task];
  }
  const Origin& origin = it->second;
  run.target_start = origin.target_start;
  TaskSpec& kept = specs_[task];
  // Posts (sentry, navigate): a member that stays keeps its post; newcomers
  // take the posts left free, in order. The stored spec follows, so the
  // judge pairs members with their posts.
  if (!kept.posts.empty() && previous_posts_.count(task)) {
    const std::map<int, sim::Vec2>& had = previous_posts_.at(task);
    std::vector<sim::Vec2> free = kept.posts;
    std::vector<std::optional<sim::Vec2>> mine(run.members.size());
    for (size_t i = 0; i < run.members.size(); ++i) {
      auto p = had.find(run.members[i].robot);
      if (p == had.end()) continue;
      for (auto f = free.begin(); f != free.end(); ++f) {
        if (f->x == p->second.x && f->y == p->second.y) {
          mine[i] = *f;
          free.erase(f);
          break;
        }
      }
    }
    std::vector<sim::Vec2> posts;
    for (size_t i = 0; i < mine.size(); ++i) {
      if (!mine[i] && !free.empty()) {
        mine[i] = free.front();
        free.erase(free.begin());
      }
      if (mine[i]) posts.push_back(*mine[i]);
    }
    if (posts.size() == run.members.size()) {
      for (const sim::Vec2& f : free) posts.push_back(f);
      kept.posts = posts;
    }
  }
  TaskSpec spec = kept;
  if (spec.time_limit > 0) spec.time_limit = std::max(1e-3, spec.time_limit - (time - origin.time));
  // The new coalition plans around the members that failed on this task.
  for (const std::string& id : records_[task].failed_members) {
    for (const auto& [robot, at] : failed_at_) {
      if (def_.robots[robot].id != id) continue;
      spec.blocked.push_back({at.x, at.y});
      spec.blocked_heading.push_back(at.theta);
    }
  }
  // What is left of it, from where its target object stands (the type's
  // resume, e.g. box_push: the rest of the way from here).
  const int object = ObjectIndex(spec.target);
  if (types_[task] != nullptr && types_[task]->resume && object >= 0) {
    std::map<std::string, double> progress;  // reported by RepairTask
    types_[task]->resume(origin.target_start, bodies[object_body[object]].pose, &spec, &progress);
  }
  return spec;
}

void TaskManager::MonitorFaults(double time, const std::vector<sim::BodyState>& bodies,
                                const std::vector<int>& robot_body,
                                const std::vector<int>& object_body,
                                const sim::RobotSensors& sensors) {
  if (!options_.faults.enabled) return;
  if (monitor_ == nullptr) {
    monitor_ = std::make_unique<FaultMonitor>(def_, options_.faults);
    monitor_->NoteBodies(bodies);  // pucks give way: pressing on one is no block
    failed_.assign(def_.robots.size(), false);
  }
  std::vector<FaultDetection> found;
  for (int r = 0; r < static_cast<int>(def_.robots.size()); ++r) {
    monitor_->Observe(time, r, commands_[r], driver_[r] >= 0 && !failed_[r], sensors.Readings(r),
                      &found);
  }
  // Which tasks lose a member, in task order for determinism.
  std::map<int, std::vector<int>> repair;
  std::map<int, std::string> cause;
  for (const FaultDetection& f : found) {
    if (f.how == "probe_started" || f.how == "probe_cleared") {
      TaskEvent e;
      e.time = time;
      e.type = f.how == "probe_started" ? "drive_probe_started" : "drive_probe_cleared";
      e.task = driver_[f.robot] >= 0 ? problem_.tasks[driver_[f.robot]].id : "";
      e.robots = {def_.robots[f.robot].id};
      e.texts["detail"] = f.detail;
      events_.push_back(std::move(e));
      continue;
    }
    ++faults_detected_;
    const int task = driver_[f.robot];
    bool fatal = f.how == "stalled";
    if (!fatal && task >= 0) {
      // A silent device matters when the task needs its kind, or when it was
      // the member's last working pose source.
      for (const allocation::Need& n : problem_.tasks[task].needs) fatal = fatal || n.kind == f.kind;
      const sim::DeviceKind kind = sim::ParseDeviceKind(f.kind);
      if (!fatal && IsPoseKind(kind)) {
        bool pose_left = false;
        for (const sim::DeviceReading& d : sensors.Readings(f.robot).devices) {
          const std::vector<std::string>& lost = monitor_->LostDevices(f.robot);
          if (IsPoseKind(d.kind) && std::find(lost.begin(), lost.end(), d.name) == lost.end()) {
            pose_left = true;
          }
        }
        fatal = !pose_left;
      }
    }
    TaskEvent e;
    e.time = time;
    e.type = "fault_detected";
    e.task = task >= 0 ? problem_.tasks[task].id : "";
    e.robots = {def_.robots[f.robot].id};
    e.texts["robot"] = def_.robots[f.robot].id;
    e.texts["how"] = f.how;
    e.texts["detail"] = f.detail;
    if (!f.device.empty()) e.texts["device"] = f.device;
    e.texts["consequence"] = !fatal ? (task >= 0 ? "the task does not need it" : "resource lost")
                                    : (task >= 0 ? "dropped from its coalition" : "robot failed");
    // The delay after the matching injection (bookkeeping, not detection).
    const std::string want = f.how == "stalled" ? "stop" : f.device;
    for (const Injected& in : injected_) {
      if (in.robot == f.robot && in.what == want && in.time <= time + 1e-9) {
        e.numbers["delay"] = time - in.time;
        e.numbers["injected_at"] = in.time;
      }
    }
    if (!e.numbers.count("delay")) e.texts["injected"] = "none (a fault nobody injected)";
    events_.push_back(std::move(e));
    if (!fatal) continue;
    const bool already = failed_[f.robot];
    failed_[f.robot] = true;
    // A stalled drive was probed standing still: the probe's mean fix is
    // where it stands (a push re-planned beside it, a puck slid off its face).
    std::optional<sim::Pose2> at = monitor_->Stalled(f.robot) ? monitor_->MeanPose(f.robot) : std::nullopt;
    if (!at) at = LastPose(sensors.Readings(f.robot), monitor_->LostDevices(f.robot));
    if (at) failed_at_[f.robot] = *at;
    if (task < 0 || already) continue;  // one repair per robot
    TaskRecord& rec = records_[task];
    ++rec.faults;
    rec.failed_members.push_back(def_.robots[f.robot].id);
    repair[task].push_back(f.robot);
    std::string& c = cause[task];
    c += (c.empty() ? "" : "; ") + def_.robots[f.robot].id + " " +
         (f.how == "stalled" ? "stalled" : f.device + " silent");
  }
  for (const auto& [task, robots] : repair) {
    RepairTask(time, task, robots, cause[task], bodies, robot_body, object_body);
  }
}

bool TaskManager::DiagnoseFailure(double time, const Running& run,
                                  const sim::RobotSensors& sensors) {
  if (monitor_ == nullptr) return false;
  auto it = diagnosing_.find(run.task);
  if (it == diagnosing_.end()) {
    bool any = false;
    for (const Member& m : run.members) {
      if (!monitor_->StartProbe(time, m.robot, sensors.Readings(m.robot))) continue;
      any = true;
      TaskEvent e;
      e.time = time;
      e.type = "drive_probe_started";
      e.task = problem_.tasks[run.task].id;
      e.robots = {m.id};
      e.texts["detail"] = "its task's behavior gave up: " + run.behavior->Status().reason;
      events_.push_back(std::move(e));
    }
    if (!any) return false;
    diagnosing_[run.task] = time;
    return true;
  }
  // Probes end after probe_time; a stalled member is repaired by
  // MonitorFaults at the start of a step, which ends this run.
  if (time - it->second < options_.faults.probe_time + 0.1) return true;
  diagnosing_.erase(it);
  return false;
}

void TaskManager::RepairTask(double time, int task, const std::vector<int>& faulty,
                             const std::string& cause, const std::vector<sim::BodyState>& bodies,
                             const std::vector<int>& robot_body,
                             const std::vector<int>& object_body) {
  auto it = std::find_if(running_.begin(), running_.end(),
                         [&](const Running& r) { return r.task == task; });
  if (it == running_.end()) return;
  Running old = std::move(*it);
  running_.erase(it);
  diagnosing_.erase(task);
  // Which post each member held (the judge pairs members[i] with posts[i]),
  // for StartSpec to keep the stayers on theirs.
  if (const std::vector<sim::Vec2>& posts = specs_[task].posts; !posts.empty()) {
    std::map<int, sim::Vec2>& had = previous_posts_[task];
    had.clear();
    for (size_t i = 0; i < old.members.size() && i < posts.size(); ++i) {
      had[old.members[i].robot] = posts[i];
    }
  }
  std::vector<int> old_robots;
  for (const Member& m : old.members) {
    old_robots.push_back(m.robot);
    driver_[m.robot] = -1;
    commands_[m.robot] = {};
    monitor_->ResetMotion(m.robot);
  }
  TaskRecord& rec = records_[task];
  rec.state = TaskState::kAnnounced;
  Emit(time, "task_reannounced", task, {}, {}, {{"reason", "repair: " + cause}});
  const size_t events_before = events_.size();
  AllocationRound(time, bodies, robot_body, object_body);
  if (rec.state == TaskState::kRunning) {
    ++rec.repairs;
    std::vector<int> now;
    for (const Running& r : running_) {
      if (r.task != task) continue;
      for (const Member& m : r.members) {
        now.push_back(m.robot);
        monitor_->ResetMotion(m.robot);
      }
    }
    std::string replaced;
    for (int r : faulty) replaced += (replaced.empty() ? "" : ", ") + def_.robots[r].id;
    std::map<std::string, double> numbers;
    const int object = ObjectIndex(specs_[task].target);
    if (types_[task] != nullptr && types_[task]->resume && object >= 0) {
      TaskSpec rest = specs_[task];  // the restarted spec is the behavior's; only progress here
      types_[task]->resume(origins_[task].target_start, bodies[object_body[object]].pose, &rest,
                           &numbers);
    }
    Emit(time, "task_repaired", task, now, numbers, {{"replaced", replaced}, {"cause", cause}});
    return;
  }
  if (rec.state != TaskState::kAnnounced) return;  // failed in the round (no behavior)
  // No coalition: the task fails, judged in the world as it stands.
  std::string why = "no coalition could be formed without " + cause;
  for (size_t i = events_before; i < events_.size(); ++i) {
    if (events_[i].type == "task_unassigned" && events_[i].task == problem_.tasks[task].id &&
        events_[i].texts.count("reason")) {
      why += ": " + events_[i].texts.at("reason");
    }
  }
  // The judge frees the old members; the round may have given some of them
  // to another task, which keeps them.
  const std::vector<int> drivers = driver_;
  BehaviorStatus status;
  status.state = BehaviorState::kFailed;
  status.reason = why;
  Judge(time, old, status, bodies, robot_body, object_body);
  for (int r : old_robots) {
    if (drivers[r] >= 0) driver_[r] = drivers[r];
  }
}

}  // namespace coalesce::behaviors
