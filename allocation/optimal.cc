// Placeholder until the method lands: registers nothing.
#include "allocation/method.h"

namespace coalesce::allocation {

void RegisterOptimal(Registry& registry) { (void)registry; }

}  // namespace coalesce::allocation
