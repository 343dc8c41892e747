#include "behaviors/reach.h"

#include <algorithm>

namespace coalesce::behaviors {

ReachMap::ReachMap(const sim::WorldDef& def, double cell) {
  layer_of_.assign(def.robots.size(), -1);
  if (def.obstacles.empty()) return;
  for (size_t r = 0; r < def.robots.size(); ++r) {
    const auto type = def.robot_types.find(def.robots[r].type);
    if (type == def.robot_types.end()) continue;
    const sim::Vec2 half = sim::HalfExtents(type->second.shape);
    // Slightly under the body's half width, and over half a cell: a thinner
    // inflation would let the regions leak through a wall lying on a cell
    // boundary.
    const double clearance = std::max(0.6 * cell, 0.95 * std::min(half.x, half.y));
    auto same = std::find_if(layers_.begin(), layers_.end(),
                             [&](const Layer& l) { return l.clearance == clearance; });
    if (same == layers_.end()) {
      Layer l;
      l.clearance = clearance;
      l.map = std::make_unique<GridMap>(def, cell, clearance);
      l.regions = std::make_unique<Regions>(*l.map);
      layers_.push_back(std::move(l));
      same = layers_.end() - 1;
    }
    layer_of_[r] = static_cast<int>(same - layers_.begin());
  }
}

bool ReachMap::CutOff(int robot, sim::Vec2 from, sim::Vec2 to) const {
  if (robot < 0 || robot >= static_cast<int>(layer_of_.size()) || layer_of_[robot] < 0) return false;
  const Regions& regions = *layers_[layer_of_[robot]].regions;
  const int a = regions.Of(from), b = regions.Of(to);
  return a >= 0 && b >= 0 && a != b;
}

void MarkOutOfReach(const ReachMap& reach, allocation::Problem& snapshot) {
  for (allocation::Task& t : snapshot.tasks) {
    t.out_of_reach.clear();
    if (!t.place || reach.Open()) continue;
    for (int r = 0; r < static_cast<int>(snapshot.robots.size()); ++r) {
      const allocation::Robot& robot = snapshot.robots[r];
      if (robot.busy || !robot.pose) continue;
      if (reach.CutOff(r, {robot.pose->x, robot.pose->y}, {t.place->x, t.place->y})) t.out_of_reach.push_back(r);
    }
  }
}

}  // namespace coalesce::behaviors
