// Placeholder until this command lands.
#include <ostream>

#include "tools/cli/app.h"

namespace coalesce::cli {

int AllocateCommand(const std::vector<std::string>& args, Io& io) {
  (void)args;
  io.err << "coalesce: this command is not built yet\n";
  return kExitBadInput;
}

}  // namespace coalesce::cli
