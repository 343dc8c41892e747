#include <unistd.h>

#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "tools/cli/app.h"
#include "tools/sweep/sweep.h"

int main(int argc, char** argv) {
  // cli::Main catches every std::exception; this is the net for the rest
  // (a throw of another type, or a failure building the argument list), so
  // no exception ends the process through std::terminate.
  try {
    coalesce::sweep::RegisterCommands();
    std::vector<std::string> args(argv + 1, argv + argc);
    coalesce::cli::Io io{std::cout, std::cerr, isatty(STDERR_FILENO) == 1};
    return coalesce::cli::Main(args, io);
  } catch (const std::exception& e) {
    std::cerr << "coalesce: failed: " << e.what() << "\n";
  } catch (...) {
    std::cerr << "coalesce: failed with an unknown exception\n";
  }
  return coalesce::cli::kExitRunFailed;
}
