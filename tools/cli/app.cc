#include "tools/cli/app.h"

#include <exception>
#include <map>
#include <ostream>
#include <utility>

#include "allocation/tree.h"
#include "tools/cli/version.h"
#include "sim/yaml_file.h"

namespace coalesce::cli {

using sim::LoadError;
namespace {

constexpr const char* kUsage = R"(usage: coalesce COMMAND [ARGS...]

Heterogeneous robots form coalitions for multi-robot tasks and carry them out
in a physics world, headless.

commands:
  --version           print the version
  run SCENARIO        run a scenario headless; write summary, events, trajectories,
                      snapshots and video; check its expectations
  allocate PROBLEM    form coalitions for a problem file with one method
  bench sim           simulation throughput and rendering figures
  bench allocation    time and optimality ratio of every allocation method
  bench scenarios     wall time per phase of every physics paper scenario
  list [WHAT]         the registered methods, task types, controllers; the device table
%EXTRA%
Run 'coalesce COMMAND --help' for the flags of one command; 'coalesce --version'
prints the version and commit.
exit codes: 0 success, 1 an expectation failed, 2 bad input, 3 a run failed,
            130 stopped by SIGINT or SIGTERM
)";

int Bench(const std::vector<std::string>& args, Io& io) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    io.out << "usage: coalesce bench sim|allocation|scenarios [--help]\n";
    return args.empty() ? kExitBadInput : kExitOk;
  }
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (args[0] == "sim") return BenchSimCommand(rest, io);
  if (args[0] == "allocation") return BenchAllocationCommand(rest, io);
  if (args[0] == "scenarios") return BenchScenariosCommand(rest, io);
  io.err << "coalesce bench: unknown benchmark '" << args[0] << "' (sim, allocation, scenarios)\n";
  return kExitBadInput;
}

struct Extra {
  std::string help;
  CommandFn fn;
};
std::map<std::string, Extra>& Extras() {
  static std::map<std::string, Extra> extras;
  return extras;
}

std::string Usage() {
  std::string extra;
  for (const auto& [name, e] : Extras()) {
    std::string head = "  " + name;
    head.resize(22, ' ');
    extra += head + e.help + "\n";
  }
  std::string usage = kUsage;
  usage.replace(usage.find("%EXTRA%\n"), 8, extra);
  return usage;
}

}  // namespace

void RegisterCommand(const std::string& name, const std::string& help, CommandFn fn) {
  Extras()[name] = Extra{help, fn};
}

std::string VersionText() { return std::string("coalesce ") + kVersion + " (commit " + kCommit + ")"; }

int Main(const std::vector<std::string>& args, Io& io) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    io.out << Usage();
    return args.empty() ? kExitBadInput : kExitOk;
  }
  if (args[0] == "--version" || args[0] == "version") {
    io.out << VersionText() << "\n";
    return kExitOk;
  }
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  try {
    if (args[0] == "run") return RunCommand(rest, io);
    if (args[0] == "allocate") return AllocateCommand(rest, io);
    if (args[0] == "bench") return Bench(rest, io);
    if (args[0] == "list") return ListCommand(rest, io);
    if (auto it = Extras().find(args[0]); it != Extras().end()) return it->second.fn(rest, io);
  } catch (const LoadError& e) {
    io.err << e.what() << "\n";
    return kExitBadInput;
  } catch (const allocation::InputError& e) {
    // The last catch: every loader maps these to file:line:col, so one that
    // reaches here is a gap in a loader, still the input's fault.
    io.err << "coalesce " << args[0] << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    io.err << "coalesce " << args[0] << ": failed: " << e.what() << "\n";
    return kExitRunFailed;
  }
  io.err << "coalesce: unknown command '" << args[0] << "'; see 'coalesce --help'\n";
  return kExitBadInput;
}

}  // namespace coalesce::cli
