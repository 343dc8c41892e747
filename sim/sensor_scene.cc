#include "sim/sensor_scene.h"

#include <stdexcept>
#include <string>

namespace coalesce::sim {

BodyState MakeWallBody(int index, Vec2 centre, Vec2 half_extents, double theta) {
  BodyState b;
  b.kind = BodyKind::kWall;
  b.index = index;
  b.id = "wall_" + std::to_string(index);
  b.shape.kind = ShapeKind::kBox;
  b.shape.half_extents = half_extents;
  b.pose = {centre.x, centre.y, theta};
  b.color = {60, 60, 60};
  return b;
}

std::vector<BodyState> BodiesFromDef(const WorldDef& def) {
  std::vector<BodyState> out;
  if (def.arena.walls) {
    const double w = def.arena.width, h = def.arena.height, t = def.arena.wall_thickness;
    const Vec2 horizontal{0.5 * w + t, 0.5 * t}, vertical{0.5 * t, 0.5 * h + t};
    out.push_back(MakeWallBody(0, {0.5 * w, -0.5 * t}, horizontal));
    out.push_back(MakeWallBody(1, {0.5 * w, h + 0.5 * t}, horizontal));
    out.push_back(MakeWallBody(2, {-0.5 * t, 0.5 * h}, vertical));
    out.push_back(MakeWallBody(3, {w + 0.5 * t, 0.5 * h}, vertical));
    const char* names[] = {"wall_south", "wall_north", "wall_west", "wall_east"};
    for (int i = 0; i < 4; ++i) out[i].id = names[i];
  }
  for (std::size_t i = 0; i < def.obstacles.size(); ++i) {
    const ObstacleDef& o = def.obstacles[i];
    BodyState b;
    b.kind = BodyKind::kObstacle;
    b.index = static_cast<int>(i);
    b.id = o.id;
    b.shape = o.shape;
    b.pose = o.pose;
    b.color = o.color;
    out.push_back(std::move(b));
  }
  for (std::size_t i = 0; i < def.objects.size(); ++i) {
    const ObjectDef& o = def.objects[i];
    BodyState b;
    b.kind = BodyKind::kObject;
    b.index = static_cast<int>(i);
    b.id = o.id;
    b.shape = o.shape;
    b.pose = o.pose;
    b.color = o.color;
    b.fiducial_id = o.fiducial_id;
    out.push_back(std::move(b));
  }
  for (std::size_t i = 0; i < def.robots.size(); ++i) {
    const RobotDef& r = def.robots[i];
    auto it = def.robot_types.find(r.type);
    if (it == def.robot_types.end())
      throw std::invalid_argument("robots[" + std::to_string(i) +
                                  "].type: expected a declared robot type, got " + r.type);
    BodyState b;
    b.kind = BodyKind::kRobot;
    b.index = static_cast<int>(i);
    b.id = r.id;
    b.shape = it->second.shape;
    // world_def.h documents a 0.45 x 0.38 box as the default body; a type
    // left with an empty box gets it here too.
    if (b.shape.kind == ShapeKind::kBox && b.shape.half_extents.x == 0 &&
        b.shape.half_extents.y == 0)
      b.shape.half_extents = {0.225, 0.19};
    b.pose = r.pose;
    b.color = it->second.color;
    b.fiducial_id = r.fiducial_id >= 0 ? r.fiducial_id : static_cast<int>(i) + 1;
    out.push_back(std::move(b));
  }
  return out;
}

}  // namespace coalesce::sim
