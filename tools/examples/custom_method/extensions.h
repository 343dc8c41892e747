// What this project adds to Coalesce without editing it: an allocation
// method ("nearest"), a controller ("circle") and a task type ("turn", with
// its parameter and its own ground-truth judge), registered by name with
// help text, as the library registers its own.
#ifndef CUSTOM_METHOD_EXTENSIONS_H_
#define CUSTOM_METHOD_EXTENSIONS_H_

#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <vector>

#include "allocation/method.h"
#include "allocation/requirements.h"
#include "behaviors/controller_registry.h"
#include "behaviors/task_registry.h"

namespace custom_method {

using namespace coalesce;

// Each task, in file order, gets the nearest idle robot that can serve it alone.
class Nearest : public allocation::Method {
 public:
  allocation::Result Allocate(const allocation::Problem& p, const allocation::Tree&) const override {
    allocation::Result r;
    std::vector<bool> taken(p.robots.size(), false);
    for (int t = 0; t < static_cast<int>(p.tasks.size()); ++t) {
      int best = -1;
      double best_d = std::numeric_limits<double>::infinity();
      for (int i = 0; i < static_cast<int>(p.robots.size()); ++i) {
        if (taken[i] || !allocation::MeetsTask(p, t, {i})) continue;
        const double d = Distance(p, i, t);
        if (d < best_d) best_d = d, best = i;
      }
      if (best < 0) continue;
      taken[best] = true;
      allocation::Assignment a;
      a.task = t;
      a.robots = {best};
      a.score = -best_d;
      a.score_name = "minus distance [m]";
      r.assignments.push_back(a);
    }
    return r;
  }

 private:
  static double Distance(const allocation::Problem& p, int robot, int task) {
    const auto& pose = p.robots[robot].pose;
    const auto& place = p.tasks[task].place;
    if (!pose || !place) return 0;
    return std::hypot(pose->x - place->x, pose->y - place->y);
  }
};

// Drives a circle: both wheels at `speed`, the right one `turn` faster.
// With CUSTOM_METHOD_DRIFT=1 in the environment it turns 20% harder from
// t = 1 s on: the deliberately changed controller a reference run catches.
class Circle : public behaviors::Controller {
 public:
  Circle(double speed, double turn) : speed_(speed), turn_(turn), drift_(std::getenv("CUSTOM_METHOD_DRIFT") != nullptr) {}
  behaviors::WheelCommand Update(double time, const sim::RobotReadings&) override {
    const double turn = drift_ && time >= 1.0 ? 1.2 * turn_ : turn_;
    return {speed_ - turn / 2, speed_ + turn / 2};
  }
  void Reset() override {}

 private:
  double speed_, turn_;
  bool drift_;
};

// The "turn" task: every member turns in place at `speed` for `seconds`,
// then believes it is done. Its judge measures the first member's true
// heading change in the world (turned_deg) and fails the task when the robot
// turned less than 30 degrees, whatever the behavior believes.
inline const std::vector<behaviors::NumberParam>& TurnParams() {
  static const std::vector<behaviors::NumberParam> params = {
      {.name = "speed", .default_value = 0.2, .min = 0, .max = 1, .help = "wheel speed", .unit = "m/s"},
      {.name = "seconds", .default_value = 2, .min = 0, .max = 60, .help = "turning time", .unit = "s"}};
  return params;
}

class Turn : public behaviors::TaskBehavior {
 public:
  void Start(double time, const behaviors::TaskSpec& task,
             const std::vector<behaviors::Member>& members) override {
    end_ = time + behaviors::TaskNumber(task, TurnParams(), "seconds");
    speed_ = behaviors::TaskNumber(task, TurnParams(), "speed");
    members_ = members.size();
  }
  std::vector<behaviors::WheelCommand> Step(double time, const std::vector<const sim::RobotReadings*>&,
                                            behaviors::Channel&) override {
    done_ = time >= end_;
    return std::vector<behaviors::WheelCommand>(
        members_, done_ ? behaviors::WheelCommand{} : behaviors::WheelCommand{-speed_, speed_});
  }
  behaviors::BehaviorStatus Status() const override {
    return done_ ? behaviors::BehaviorStatus{behaviors::BehaviorState::kDone, "done", "turned"}
                 : behaviors::BehaviorStatus{behaviors::BehaviorState::kRunning, "turn", ""};
  }

 private:
  double end_ = 0, speed_ = 0;
  size_t members_ = 0;
  bool done_ = false;
};

inline void JudgeTurn(const behaviors::JudgeInput& w, behaviors::Verdict* v) {
  if (w.members.empty()) return;
  const int robot = w.members[0].robot;
  const double now = w.bodies[w.robot_body[robot]].pose.theta;
  const double turned = std::abs(sim::WrapAngle(now - w.def.robots[robot].pose.theta)) * 180 / M_PI;
  v->measured["turned_deg"] = turned;
  if (v->success && turned < 30) {
    v->success = false;
    v->reason = "the behavior reported done but the robot turned less than 30 degrees";
  }
}

inline void RegisterExtensions() {
  allocation::Registry::Global().Register(
      {"nearest", "each task gets the nearest idle robot that can serve it alone", {},
       [] { return std::make_unique<Nearest>(); }});
  behaviors::ControllerRegistry::Global().Register(
      {"circle",
       "drive a circle (CUSTOM_METHOD_DRIFT=1: turn 20% harder from t = 1 s)",
       {{"speed", 0.3, 0, 1, "mean wheel speed [m/s]"},
        {"turn", 0.1, -1, 1, "right wheel minus left wheel speed [m/s]"}},
       [](const behaviors::ControllerContext& c) {
         return std::make_unique<Circle>(c.params.at("speed"), c.params.at("turn"));
       }});
  behaviors::TaskRegistry::Global().Register({.name = "turn",
                                              .help = "turn in place for a while (judged on the true heading)",
                                              .make = [] { return std::make_unique<Turn>(); },
                                              .params = TurnParams(),
                                              .judge = JudgeTurn});
}

}  // namespace custom_method

#endif  // CUSTOM_METHOD_EXTENSIONS_H_
