// The C++ twin of greedy() in tools/python/tests/greedy.py, registered only
// in test builds of the module: the test runs a physics scenario with each and
// compares the task records, so a Python method and a C++ method with the same
// decisions give the same run. Keep the two in step, line for line.
#include <algorithm>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "allocation/method.h"

namespace coalesce::python {
namespace {

// Tasks by priority (highest first, then file order); for each, free robots
// by squared distance to the task's place (then index) join while they fill a
// need, each device filling one unit of one need; a task whose needs are all
// met gets the coalition, scored with its value.
class GreedyForTests final : public allocation::Method {
 public:
  allocation::Result Allocate(const allocation::Problem& p, const allocation::Tree&) const override {
    allocation::Result result;
    std::vector<int> order(p.tasks.size());
    for (size_t t = 0; t < order.size(); ++t) order[t] = static_cast<int>(t);
    std::stable_sort(order.begin(), order.end(),
                     [&p](int a, int b) { return p.tasks[a].priority > p.tasks[b].priority; });
    std::vector<bool> used(p.robots.size(), false);
    for (int t : order) {
      const allocation::Task& task = p.tasks[t];
      std::vector<std::pair<double, int>> candidates;
      for (int r = 0; r < static_cast<int>(p.robots.size()); ++r) {
        const allocation::Robot& robot = p.robots[r];
        if (robot.busy || used[r]) continue;
        double d2 = 0;
        if (task.place && robot.pose) {
          const double dx = robot.pose->x - task.place->x;
          const double dy = robot.pose->y - task.place->y;
          d2 = dx * dx + dy * dy;
        }
        candidates.push_back({d2, r});
      }
      std::sort(candidates.begin(), candidates.end());
      std::vector<int> left;
      for (const allocation::Need& n : task.needs) left.push_back(n.count);
      allocation::Assignment a;
      a.task = t;
      for (const auto& [d2, r] : candidates) {
        bool helps = false;
        std::vector<bool> device_used(p.robots[r].devices.size(), false);
        for (size_t i = 0; i < task.needs.size(); ++i) {
          const allocation::Need& need = task.needs[i];
          for (size_t d = 0; d < p.robots[r].devices.size() && left[i] > 0; ++d) {
            const allocation::Device& device = p.robots[r].devices[d];
            if (device_used[d] || device.kind != need.kind) continue;
            bool enough = true;
            for (const auto& [attr, min] : need.min) enough = enough && device.Amount(attr) >= min;
            if (!enough) continue;
            device_used[d] = true;
            --left[i];
            helps = true;
            if (!need.slot.empty()) a.slots[need.slot] = r;
          }
        }
        if (helps) a.robots.push_back(r);
        if (std::all_of(left.begin(), left.end(), [](int n) { return n == 0; })) break;
      }
      if (a.robots.empty() || !std::all_of(left.begin(), left.end(), [](int n) { return n == 0; })) {
        continue;
      }
      std::sort(a.robots.begin(), a.robots.end());
      for (int r : a.robots) used[r] = true;
      a.score = task.value;
      a.score_name = "value";
      result.assignments.push_back(std::move(a));
    }
    return result;
  }
};

}  // namespace

void RegisterGreedyForTests(const std::string& name) {
  allocation::MethodInfo info;
  info.name = name;
  info.help = "test helper: greedy by priority and distance (tools/python/tests)";
  info.make = [] { return std::make_unique<GreedyForTests>(); };
  allocation::Registry::Global().Register(std::move(info));
}

}  // namespace coalesce::python
