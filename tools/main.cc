#include <unistd.h>

#include <iostream>
#include <string>
#include <vector>

#include "tools/cli/app.h"
#include "tools/sweep/sweep.h"

int main(int argc, char** argv) {
  coalesce::sweep::RegisterCommands();
  std::vector<std::string> args(argv + 1, argv + argc);
  coalesce::cli::Io io{std::cout, std::cerr, isatty(STDERR_FILENO) == 1};
  return coalesce::cli::Main(args, io);
}
