// The parts of the task manager that IQ-ASyMTRe's live loop needs (Zhang and
// Parker, section III-C and IV-C, Algorithm 1): the live visibility of a
// round, range-limited coalition channels, chain-ordered members, and the
// partial-order plans of the IMS phase. When a round leaves a task without
// an executable coalition and the method planned an information task for it
// (Result::plan, a find-entity PlanStep), that step becomes a task of its own:
// announced, allocated to the step's robots (the IMS Auction's award), carried
// out by behaviors/find_entity and judged in the world (does the searcher's
// fiducial see the potential leader now?). Meanwhile the initiating task waits
// (kWaiting: not re-offered, no re-announcement timer); when the step
// finishes the initiating task is announced again and a round runs for it
// (the Easy Auction of Fig. 8(d)).
#include <algorithm>
#include <cmath>
#include <functional>

#include "allocation/task_views.h"
#include "behaviors/live_visibility.h"
#include "behaviors/navigate.h"
#include "behaviors/task_manager.h"

namespace coalesce::behaviors {

std::shared_ptr<const allocation::Visibility> TaskManager::LiveVisibilityNow(
    const allocation::Problem& snapshot, const std::vector<sim::BodyState>& bodies,
    const std::vector<int>& robot_body) const {
  return std::make_shared<LiveVisibility>(def_, snapshot.robots, bodies, robot_body, sensors_);
}

std::unique_ptr<CoalitionChannel> TaskManager::MakeChannel(const std::vector<Member>& members) const {
  std::vector<int> robots;
  for (const Member& m : members) robots.push_back(m.robot);
  return std::make_unique<CoalitionChannel>(
      std::move(robots), options_.messages == MessageReach::kCommRange ? comm_ : nullptr);
}

std::vector<int> TaskManager::MemberOrder(int task, const allocation::Assignment& a,
                                          const std::function<double(int)>& to_goal) const {
  if (a.chain.empty()) return RoleOrder(task, a, a.robots, to_goal);
  // The chain runs executor -> ... -> terminal; the behavior puts member 0
  // at the front (navigate: at the goal, the others in line behind it), so
  // the terminal (the leader) comes first and each follower behind the robot
  // it localizes through.
  std::vector<int> order(a.chain.rbegin(), a.chain.rend());
  for (int r : a.robots) {
    if (std::find(order.begin(), order.end(), r) == order.end()) order.push_back(r);
  }
  return RoleOrder(task, a, order, nullptr);
}

std::vector<int> TaskManager::RoleOrder(int task, const allocation::Assignment& a, std::vector<int> order,
                                        const std::function<double(int)>& to_goal) const {
  // A type whose members line up behind member 0 (navigate) gets them
  // nearest the goal first, so that nobody drives through the line to a slot
  // behind a teammate, and as member 0 the nearest that can play its first
  // role (the leader: the one the line localizes from), whichever the binding
  // labelled leader; spares last. A chain's order (to_goal null) stays.
  const std::vector<allocation::Role>& roles = problem_.tasks[task].roles;
  if (to_goal == nullptr || roles.empty() || types_[task] == nullptr || !types_[task]->lines_up_at_goal) return order;
  const auto spare = [&](int r) {
    const auto it = a.roles.find(r);
    return it != a.roles.end() && it->second == allocation::kSpareRole;
  };
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) {
    if (spare(x) != spare(y)) return spare(y);
    return to_goal(x) < to_goal(y);
  });
  const auto front = std::find_if(order.begin(), order.end(), [&](int r) {
    return !spare(r) && allocation::WhyCannotPlay(problem_, r, order, roles.front()).empty();
  });
  if (front != order.end()) std::rotate(order.begin(), front, front + 1);
  return order;
}

void TaskManager::StartPlanSteps(double time, const allocation::Result& result,
                                 const std::vector<int>& offered) {
  for (const allocation::PlanStep& step : result.plan) {
    if (step.type != "find-entity" || step.enables < 0 ||
        step.enables >= static_cast<int>(offered.size()) || step.robots.empty()) {
      continue;
    }
    const int initiating = offered[step.enables];
    if (records_[initiating].state != TaskState::kAnnounced) continue;
    bool robots_free = true;
    for (int r : step.robots) robots_free &= driver_[r] < 0;
    if (!robots_free) continue;

    // The information task, as a task of its own.
    const int sub = static_cast<int>(problem_.tasks.size());
    allocation::Task task;
    task.id = step.id;
    int same_id = 0;
    for (const allocation::Task& t : problem_.tasks) same_id += t.id.rfind(step.id, 0) == 0;
    if (same_id > 0) task.id += "#" + std::to_string(same_id + 1);  // a second try after a failure
    // The method names the step; the type that carries it out is the
    // built-in find_entity (the one name the task manager knows).
    task.type = "find_entity";
    task.arrival = time;
    task.priority = problem_.tasks[initiating].priority;
    problem_.tasks.push_back(task);
    TaskSpec spec;
    spec.id = task.id;
    spec.type = "find_entity";
    const bool has_target = step.target >= 0 && step.target < static_cast<int>(def_.robots.size());
    if (has_target) {
      spec.target = def_.robots[step.target].id;
      const int fid = def_.robots[step.target].fiducial_id;
      spec.numbers["target_fiducial"] = fid >= 0 ? fid : step.target + 1;
    }
    spec.numbers["arena_width"] = def_.arena.width;
    spec.numbers["arena_height"] = def_.arena.height;
    spec.map = map_;
    // The initiating task's deadline bounds the search too.
    spec.time_limit = specs_[initiating].time_limit;
    types_.push_back(TaskRegistry::Global().Find(spec.type));
    if (types_.back() != nullptr) ResolveTaskNumbers(types_.back()->params, &spec);
    specs_.push_back(spec);
    TaskRecord rec;
    rec.id = task.id;
    rec.type = task.type;
    rec.enables = problem_.tasks[initiating].id;
    records_.push_back(rec);
    enables_.push_back(initiating);
    waits_on_.push_back(-1);
    waits_on_[initiating] = sub;

    // Algorithm 1: the initiating task is put on hold, the information task
    // is announced and awarded to the step's robots (the IMS Auction's bid).
    records_[initiating].state = TaskState::kWaiting;
    Emit(time, "task_waiting", initiating, {}, {}, {{"on", task.id}});
    TaskRecord& r = records_[sub];
    r.state = TaskState::kAnnounced;
    r.announced_at = time;
    r.rounds = 1;
    Emit(time, "task_announced", sub, {}, {{"priority", task.priority}},
         {{"enables", problem_.tasks[initiating].id}, {"plan_step", step.id}});
    for (int robot : step.robots) r.coalition.push_back(def_.robots[robot].id);
    r.score = step.score;
    r.score_name = "information_task_cost";
    r.allocated_at = time;
    Emit(time, "task_allocated", sub, step.robots, {{"score", step.score}},
         {{"method", options_.method}, {"score_name", r.score_name}});

    Running run;
    run.task = sub;
    run.behavior = MakeTaskBehavior(task.type);
    for (int robot : step.robots) {
      run.members.push_back(MemberFor(robot, "searcher"));
      driver_[robot] = sub;
    }
    run.channel = MakeChannel(run.members);
    run.behavior->Start(time, specs_[sub], run.members);
    r.state = TaskState::kRunning;
    Emit(time, "task_started", sub, step.robots);
    running_.push_back(std::move(run));
  }
}

void TaskManager::PlanStepFinished(double time, int step_task, bool success) {
  const int initiating = enables_[step_task];
  if (initiating < 0 || records_[initiating].state != TaskState::kWaiting ||
      waits_on_[initiating] != step_task) {
    return;
  }
  waits_on_[initiating] = -1;
  records_[initiating].state = TaskState::kAnnounced;
  Emit(time, "task_reannounced", initiating, {}, {},
       {{"reason", "precondition " + problem_.tasks[step_task].id +
                       (success ? " succeeded" : " failed")}});
  plan_round_due_ = true;
}

bool TaskManager::PreconditionsMet(double time, int task) {
  TaskRecord& rec = records_[task];
  for (const std::string& id : specs_[task].after) {
    const int pre = problem_.TaskIndex(id);  // the loader checked that it exists
    const TaskState state = pre < 0 ? TaskState::kSucceeded : records_[pre].state;
    if (state == TaskState::kSucceeded) continue;
    if (state == TaskState::kFailed) {
      // Its coalition could not be given what it presupposes: failed
      // unstarted, so that the run ends with the outcome said, not "pending".
      rec.state = TaskState::kFailed;
      rec.finished_at = time;
      rec.reason = "precondition " + id + " failed";
      Emit(time, "task_failed", task, {}, {}, {{"reason", rec.reason}});
    } else if (rec.waiting_on != id) {
      rec.waiting_on = id;
      Emit(time, "task_waiting", task, {}, {}, {{"on", id}});
    }
    return false;
  }
  return true;
}

double LocalizationError::RmsError() const {
  return samples > 0 ? std::sqrt(sum_squares / samples) : 0.0;
}

void TaskManager::SampleLocalization(const Running& run, const std::vector<sim::BodyState>& bodies,
                                     const std::vector<int>& robot_body) {
  const auto* nav = dynamic_cast<const NavigateBehavior*>(run.behavior.get());
  if (nav == nullptr) return;
  TaskRecord& rec = records_[run.task];
  bool sampled = false;
  for (int i = 0; i < static_cast<int>(run.members.size()); ++i) {
    Matrix3 covariance;
    sim::Pose2 est;
    if (!nav->Filtered(i, &covariance) || !nav->PoseEstimate(i, &est)) continue;
    const sim::Pose2& truth = bodies[robot_body[run.members[i].robot]].pose;
    const double error = std::hypot(est.x - truth.x, est.y - truth.y);
    const std::string& id = def_.robots[run.members[i].robot].id;
    auto e = std::find_if(rec.localization.begin(), rec.localization.end(),
                          [&](const LocalizationError& l) { return l.robot == id; });
    if (e == rec.localization.end()) e = rec.localization.insert(rec.localization.end(), {.robot = id});
    ++e->samples;
    e->sum_squares += error * error;
    e->max_error = std::max(e->max_error, error);
    e->final_trace = covariance(0, 0) + covariance(1, 1);
    sampled = true;
  }
  if (!sampled) return;
  double rms = 0, worst = 0, trace = 0;
  for (const LocalizationError& l : rec.localization) {
    rms = std::max(rms, l.RmsError());
    worst = std::max(worst, l.max_error);
    trace = std::max(trace, l.final_trace);
  }
  rec.measured["localization_rms_error"] = rms;
  rec.measured["localization_max_error"] = worst;
  rec.measured["localization_final_trace"] = trace;
}

std::vector<std::pair<int, int>> TaskManager::LocalizationLinks() const {
  std::vector<std::pair<int, int>> links;
  for (const Running& run : running_) {
    const auto* nav = dynamic_cast<const NavigateBehavior*>(run.behavior.get());
    if (nav == nullptr) continue;
    for (int i = 0; i < static_cast<int>(run.members.size()); ++i) {
      const int via = nav->Localizer(i);
      if (via >= 0 && via < static_cast<int>(run.members.size())) {
        links.push_back({run.members[i].robot, run.members[via].robot});
      }
    }
  }
  return links;
}

}  // namespace coalesce::behaviors
