#include "sim/world_factory.h"

#include <stdexcept>

#include "sim/mujoco_world.h"

namespace coalesce::sim {

const std::vector<std::string>& EngineNames() {
  static const std::vector<std::string> names = {"box2d", "mujoco"};
  return names;
}

std::unique_ptr<World> MakeWorld(const std::string& engine, const WorldDef& def) {
  if (engine == "box2d") return MakeBox2dWorld(def);
  if (engine == "mujoco") return std::make_unique<MujocoWorld>(def);
  throw std::invalid_argument("engine: expected box2d or mujoco, got '" + engine + "'");
}

}  // namespace coalesce::sim
