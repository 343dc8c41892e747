// The project's own `coalesce` command: the library's command line with this
// project's method, controller and task type registered first, so its scenarios (and
// `my_coalesce list`) know them. CTest runs the scenarios through it.
#include <unistd.h>

#include <iostream>
#include <string>
#include <vector>

#include "extensions.h"
#include "tools/cli/app.h"

int main(int argc, char** argv) {
  custom_method::RegisterExtensions();
  const std::vector<std::string> args(argv + 1, argv + argc);
  coalesce::cli::Io io{std::cout, std::cerr, isatty(STDERR_FILENO) != 0};
  return coalesce::cli::Main(args, io);
}
