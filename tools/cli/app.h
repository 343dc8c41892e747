// The `coalesce` command line as a library entry point, so tests (and users
// embedding Coalesce) run exactly what the executable runs.
#ifndef COALESCE_TOOLS_CLI_APP_H_
#define COALESCE_TOOLS_CLI_APP_H_

#include <iosfwd>
#include <string>
#include <vector>

namespace coalesce::cli {

// Exit codes: 0 success, 1 a scenario's expectations failed, 2 bad input
// (scenario, world, problem file or command line).
constexpr int kExitOk = 0;
constexpr int kExitExpectFailed = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitFailed = 3;  // a run failed for a reason that is not the input's

struct Io {
  std::ostream& out;
  std::ostream& err;
  bool interactive = false;  // stderr is a terminal: progress bars allowed
};

// Runs `coalesce ARGS...` (args excludes the program name). Never throws:
// bad input (LoadError, allocation::InputError) is printed and gives
// kExitBadInput, anything else gives kExitFailed with its message.
int Main(const std::vector<std::string>& args, Io& io);

// The subcommands, each in its own file; args exclude the subcommand name.
int RunCommand(const std::vector<std::string>& args, Io& io);       // cmd_run.cc
int AllocateCommand(const std::vector<std::string>& args, Io& io);  // cmd_allocate.cc
int BenchSimCommand(const std::vector<std::string>& args, Io& io);         // bench_sim.cc
int BenchAllocationCommand(const std::vector<std::string>& args, Io& io);  // bench_allocation.cc
int BenchScenariosCommand(const std::vector<std::string>& args, Io& io);   // bench_scenarios.cc

}  // namespace coalesce::cli

#endif  // COALESCE_TOOLS_CLI_APP_H_
