// The task manager's jam watch (behaviors/jam_monitor.h): every step it shows
// the monitor where each robot is, which task drives it and whether it was
// told to move; reports jams as events; lets yielding members back off and
// wait; and keeps a robot jammed against a dead one out of the fault
// monitor's stall check (it is blocked, not broken).
#include <string>

#include "behaviors/task_manager.h"

namespace coalesce::behaviors {
namespace {

// Cruise speed [m/s] of a member backing off to let another coalition by.
constexpr double kYieldSpeed = 0.4;

}  // namespace

void TaskManager::WatchJams(double time, const std::vector<sim::BodyState>& bodies,
                            const std::vector<int>& robot_body, const sim::RobotSensors& sensors) {
  const size_t n = def_.robots.size();
  std::vector<JamRobot> view(n);
  for (size_t r = 0; r < n; ++r) {
    JamRobot& v = view[r];
    v.id = def_.robots[r].id;
    v.pose = bodies[robot_body[r]].pose;
    v.radius = LimitsOf(&def_.robot_types.at(def_.robots[r].type), kYieldSpeed).radius;
    v.task = driver_[r];
    v.priority = v.task >= 0 && v.task < static_cast<int>(problem_.tasks.size())
                     ? problem_.tasks[v.task].priority
                     : 0;
    v.failed = Failed(static_cast<int>(r));
    v.can_yield = v.task >= 0 && types_[v.task] != nullptr && types_[v.task]->yields_in_jams;
    // A member of a running task stands still for a reason of its own or
    // because it is blocked; its command does not tell which (a blocked
    // local planner stops), so a driven robot counts as trying.
    v.trying = v.task >= 0 && !v.failed;
    v.can_step_aside = v.task < 0 && !v.failed && r < options_.standing.size() && options_.standing[r];
  }
  for (const JamRecord& jam : jams_.Observe(time, view)) EmitJam(jam, "jam");
  const std::vector<JamRecord>& all = jams_.Jams();
  for (size_t j = 0; j < all.size(); ++j) {
    if (all[j].end >= 0 && !jam_end_reported_.count(all[j].id)) {
      jam_end_reported_.insert(all[j].id);
      EmitJam(all[j], "jam_ended");
    }
  }
  for (size_t r = 0; r < n; ++r) {
    const int robot = static_cast<int>(r);
    if (driver_[r] >= 0 && jams_.Yielding(robot)) {
      commands_[r] = jams_.YieldCommand(robot, sensors.Readings(robot),
                                        LimitsOf(&def_.robot_types.at(def_.robots[r].type), kYieldSpeed));
    }
    if (jams_.SteppingAside(robot)) {
      commands_[r] = jams_.StepAsideCommand(robot, sensors.Readings(robot),
                                            LimitsOf(&def_.robot_types.at(def_.robots[r].type), kYieldSpeed));
    }
    // Blocked by a dead robot: its standstill is no stall of its own drive.
    if (monitor_ != nullptr && jams_.BlockedByDead(robot)) monitor_->ResetMotion(robot);
  }
}

void TaskManager::EmitJam(const JamRecord& jam, const std::string& type) {
  TaskEvent e;
  e.time = type == "jam" ? jam.detected_at : jam.end;
  e.type = type;
  for (int r : jam.robots) e.robots.push_back(def_.robots[r].id);
  e.numbers = {{"jam", jam.id}, {"start", jam.start}, {"x", jam.place.x}, {"y", jam.place.y}};
  e.texts["cause"] = jam.cause;
  if (jam.goes_on >= 0) {
    e.texts["goes_on"] = records_[jam.goes_on].id;
    std::string yielding;
    for (int t : jam.yielding) yielding += (yielding.empty() ? "" : " ") + records_[t].id;
    e.texts["yielding"] = yielding;
  }
  if (!jam.aside.empty()) {
    std::string aside;
    for (int r : jam.aside) aside += (aside.empty() ? "" : " ") + def_.robots[r].id;
    e.texts["stepping_aside"] = aside;
  }
  if (type == "jam_ended") e.texts["resolution"] = jam.resolution;
  events_.push_back(std::move(e));
}

}  // namespace coalesce::behaviors
