// What this project adds to Coalesce without editing it: an allocation
// method ("nearest") and a controller ("circle"), registered by name with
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
}

}  // namespace custom_method

#endif  // CUSTOM_METHOD_EXTENSIONS_H_
