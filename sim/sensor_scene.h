// Engine-neutral scenes for sensor tests and benchmarks: the body list a
// backend would report at time zero, built from a WorldDef without physics.
#ifndef COALESCE_SIM_SENSOR_SCENE_H_
#define COALESCE_SIM_SENSOR_SCENE_H_

#include <vector>

#include "sim/world.h"
#include "sim/world_def.h"

namespace coalesce::sim {

// The bodies of `def` at their definition poses, in World::Bodies() order:
// walls (when def.arena.walls: four boxes of def.arena.wall_thickness lying
// outside the arena rectangle, south, north, west, east, overlapping at the
// corners), then obstacles, objects and robots in definition order. Robots
// take their type's shape (an empty box becomes the documented default
// 0.45 x 0.38 box) and colour and fiducial id RobotDef::fiducial_id,
// or index + 1 when it is -1; objects keep theirs. Velocities are zero.
// Throws std::invalid_argument for a robot of an unknown type.
std::vector<BodyState> BodiesFromDef(const WorldDef& def);

// A box-shaped wall body (kind kWall) centred at `centre`, for tests that
// place walls by hand.
BodyState MakeWallBody(int index, Vec2 centre, Vec2 half_extents, double theta = 0);

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_SENSOR_SCENE_H_
