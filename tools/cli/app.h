// The `coalesce` command line as a library entry point, so tests (and users
// embedding Coalesce) run exactly what the executable runs.
#ifndef COALESCE_TOOLS_CLI_APP_H_
#define COALESCE_TOOLS_CLI_APP_H_

#include <iosfwd>
#include <string>
#include <vector>

namespace coalesce::cli {

// Exit codes, the same for every command.
constexpr int kExitOk = 0;            // success
constexpr int kExitExpectFailed = 1;  // a scenario's expectations failed
constexpr int kExitBadInput = 2;      // bad input: scenario, world, problem file or command line
constexpr int kExitRunFailed = 3;     // a run failed for a reason not the input's (ffmpeg missing, NaN state)
constexpr int kExitInterrupted = 130; // stopped by SIGINT or SIGTERM (128 + SIGINT, as shells report)

struct Io {
  std::ostream& out;
  std::ostream& err;
  bool interactive = false;  // stderr is a terminal: progress bars allowed
};

// "coalesce 0.2.0 (commit 1a2b3c4d5e6f)": the project version and the
// commit the build was configured from; summary.json and sweeps record it.
std::string VersionText();

// Runs `coalesce ARGS...` (args excludes the program name). Never throws:
// bad input (LoadError, allocation::InputError) is printed and gives
// kExitBadInput, anything else gives kExitRunFailed with its message.
int Main(const std::vector<std::string>& args, Io& io);

// A subcommand that lives outside this library (tools/sweep registers
// `sweep` and `report`), so the layers above the CLI can join its command
// line without the CLI depending on them. `help` is one line for the usage.
using CommandFn = int (*)(const std::vector<std::string>& args, Io& io);
void RegisterCommand(const std::string& name, const std::string& help, CommandFn fn);

// The subcommands, each in its own file; args exclude the subcommand name.
int RunCommand(const std::vector<std::string>& args, Io& io);       // cmd_run.cc
int AllocateCommand(const std::vector<std::string>& args, Io& io);  // cmd_allocate.cc
int BenchSimCommand(const std::vector<std::string>& args, Io& io);         // bench_sim.cc
int BenchAllocationCommand(const std::vector<std::string>& args, Io& io);  // bench_allocation.cc
int BenchScenariosCommand(const std::vector<std::string>& args, Io& io);   // bench_scenarios.cc
int ListCommand(const std::vector<std::string>& args, Io& io);             // cmd_list.cc

}  // namespace coalesce::cli

#endif  // COALESCE_TOOLS_CLI_APP_H_
