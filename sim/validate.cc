// Placeholder: the simulation-core work fills this in.
#include "sim/world_def.h"

namespace coalesce::sim {

std::vector<DefIssue> ValidateWorldDef(const WorldDef&) { return {}; }

}  // namespace coalesce::sim
