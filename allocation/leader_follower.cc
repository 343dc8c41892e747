// Placeholder until the method lands: registers nothing.
#include "allocation/method.h"

namespace coalesce::allocation {

void RegisterLeaderFollower(Registry& registry) { (void)registry; }

}  // namespace coalesce::allocation
