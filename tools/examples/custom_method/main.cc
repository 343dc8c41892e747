// A user's program against the installed Coalesce package: it registers an
// allocation method of its own ("nearest": each task, in file order, gets
// the nearest idle robot that can serve it alone), runs a scenario with it
// in physics and prints what happened. Exit 0 when the scenario's
// expectations pass.
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>

#include "allocation/method.h"
#include "allocation/requirements.h"
#include "tools/cli/run.h"

namespace {

using namespace coalesce;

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

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: custom_method SCENARIO\n";
    return 2;
  }
  allocation::Registry::Global().Register(
      {"nearest", "each task gets the nearest idle robot that can serve it alone", {},
       [] { return std::make_unique<Nearest>(); }});
  try {
    const cli::LoadedScenario scenario = cli::LoadRunScenario(argv[1]);
    cli::RunOptions options;
    options.method = "nearest";
    cli::Run run(scenario, options);
    const cli::RunResult result = run.RunToEnd();
    for (const auto& t : result.tasks) {
      std::cout << t.id << ": " << behaviors::TaskStateName(t.state) << " by";
      for (const auto& id : t.coalition) std::cout << " " << id;
      std::cout << "\n";
    }
    for (const auto& c : result.criteria) {
      std::cout << (c.passed ? "PASS " : "FAIL ") << c.text << " (measured " << c.measured << ")\n";
    }
    return result.passed ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}
