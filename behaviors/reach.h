// Which robots have a way to a task's place over the static map. A robot
// shut in a room whose walls leave no gap it fits through can never serve a
// task outside it; the allocation methods learn it from
// allocation::Task::out_of_reach, which the live loop fills each round
// (MarkOutOfReach), so that no method hands a task to robots that cannot get
// there (scenarios/papers/vig_adams_table3_*: the foragers' rooms).
#ifndef COALESCE_BEHAVIORS_REACH_H_
#define COALESCE_BEHAVIORS_REACH_H_

#include <memory>
#include <vector>

#include "allocation/model.h"
#include "behaviors/grid_planner.h"
#include "sim/world_def.h"

namespace coalesce::behaviors {

class ReachMap {
 public:
  // One region map per robot clearance: half the narrower side of the
  // type's body (it can turn to pass lengthwise), on a grid of `cell` m. A
  // world without obstacles is one region inside its arena.
  explicit ReachMap(const sim::WorldDef& def, double cell = 0.1);
  // Whether robot `robot` (index into def.robots) at `from` certainly has no
  // way to `to`: both lie in free regions of its clearance and the regions
  // differ. A place inside an obstacle, or next to none of the free cells,
  // is never cut off (only a certain exclusion excludes).
  bool CutOff(int robot, sim::Vec2 from, sim::Vec2 to) const;
  // Whether nobody can be cut off anywhere (a world without obstacles).
  bool Open() const { return layers_.empty(); }

 private:
  struct Layer {
    double clearance = 0;
    std::unique_ptr<GridMap> map;
    std::unique_ptr<Regions> regions;
  };
  std::vector<Layer> layers_;   // per distinct clearance
  std::vector<int> layer_of_;   // per robot; -1: no layer (no obstacles)
};

// Fills `snapshot`'s tasks' out_of_reach: the free robots with a pose that
// CutOff says have no way to the task's place (tasks without a place: none).
void MarkOutOfReach(const ReachMap& reach, allocation::Problem& snapshot);

}  // namespace coalesce::behaviors

#endif  // COALESCE_BEHAVIORS_REACH_H_
