// Picks a physics backend by name, for scenarios (`engine:`) and the
// command line (`--engine`).
#ifndef COALESCE_SIM_WORLD_FACTORY_H_
#define COALESCE_SIM_WORLD_FACTORY_H_

#include <memory>
#include <string>
#include <vector>

#include "sim/world.h"
#include "sim/world_def.h"

namespace coalesce::sim {

// The engine names MakeWorld accepts, the default first: "box2d", "mujoco".
const std::vector<std::string>& EngineNames();

// Builds `def` in the named engine. Throws std::invalid_argument for a name
// not in EngineNames() and whatever the backend throws for a bad definition.
std::unique_ptr<World> MakeWorld(const std::string& engine, const WorldDef& def);

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_WORLD_FACTORY_H_
