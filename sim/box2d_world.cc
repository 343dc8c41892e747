// Placeholder: the simulation-core work fills this in.
#include <stdexcept>

#include "sim/world.h"

namespace coalesce::sim {

std::unique_ptr<World> MakeBox2dWorld(const WorldDef&) {
  throw std::logic_error("the Box2D backend is not built yet");
}

}  // namespace coalesce::sim
