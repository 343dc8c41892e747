// Placeholder until the method lands: registers nothing.
#include "allocation/method.h"

namespace coalesce::allocation {

void RegisterIqAsymtre(Registry& registry) { (void)registry; }

}  // namespace coalesce::allocation
