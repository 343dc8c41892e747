// `coalesce bench scenarios`: runs each physics paper scenario in-process
// (through the run library, no video, into a temporary output folder that is removed
// afterwards) and prints the simulated time, the wall time of the loop, the
// real-time factor and where the wall time went, phase by phase, as `coalesce
// run` writes it into summary.json's `timing` section.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "behaviors/live/run.h"
#include "behaviors/live/run_output.h"
#include "sim/yaml_file.h"
#include "tools/cli/app.h"
#include "tools/cli/bench_util.h"

namespace coalesce::cli {

using sim::Document;
using sim::LoadError;
using sim::Node;
namespace {

namespace fs = std::filesystem;

constexpr const char* kHelp = R"(usage: coalesce bench scenarios [FILE...] [--dir DIR]

Runs every physics scenario (a file with a world: or arena: key) of DIR
(default scenarios/papers), or the FILEs given, one after the other in this
process without video, and prints per scenario: simulated time, wall time of
the loop, real-time factor, and the wall time spent in allocation rounds,
sensing, physics, behaviors (task behaviors and controllers) and recording
(trajectories, events, snapshots), from summary.json's `timing` section.
"total" is the whole run including loading, setup and writing the output.
Each run writes into a temporary folder that is removed afterwards. Wall
times, not CPU times: on a shared machine they include other jobs' load.

flags:
  --dir DIR   the folder to list (default scenarios/papers)
  --help      this text

exit codes: 0 every scenario ran and passed, 1 one failed its expectations
or could not run, 2 bad input
)";

struct Row {
  std::string name;
  int exit_code = 0;
  double simulated = 0, wall = 0, total = 0;
  double allocation = 0, sensing = 0, physics = 0, behaviors = 0, recording = 0;

  // The figures of `r` added to these (for the table's last line).
  void Add(const Row& r) {
    simulated += r.simulated;
    wall += r.wall;
    total += r.total;
    allocation += r.allocation;
    sensing += r.sensing;
    physics += r.physics;
    behaviors += r.behaviors;
    recording += r.recording;
  }
};

// One line of the table under `label`; `result` (empty on the sum line)
// closes it.
std::string TableLine(const std::string& label, const Row& r, const std::string& result) {
  char buf[400];
  std::snprintf(buf, sizeof buf, "%-32s %7.2f %7.3f %7.1fx | %7.3f %7.3f %7.3f %7.3f %7.3f | %7.3f",
                label.c_str(), r.simulated, r.wall, r.wall > 0 ? r.simulated / r.wall : 0.0,
                r.allocation, r.sensing, r.physics, r.behaviors, r.recording, r.total);
  return std::string(buf) + (result.empty() ? "" : "  " + result) + "\n";
}

// A physics scenario has a world; allocation-only problem files do not.
bool IsPhysicsScenario(const fs::path& file) {
  try {
    const std::unique_ptr<sim::Document> doc = sim::Document::Load(file.string());
    const sim::Node root = doc->Root();
    return root.IsMap() && (root.Find("world") || root.Find("arena"));
  } catch (const sim::LoadError&) {
    return false;
  }
}

// One scenario through the run library, writing its outputs (no video) into
// a scratch folder as `coalesce run` would, so recording is measured too.
Row RunOne(const fs::path& file, const fs::path& scratch, Io& io) {
  Row row;
  row.name = file.stem().string();
  const fs::path out = scratch / row.name;
  const auto start = std::chrono::steady_clock::now();
  try {
    const live::LoadedScenario scenario = live::LoadRunScenario(file.string());
    live::Run run(scenario);
    live::OutputOptions oo;
    oo.out_dir = out.string();
    oo.video = false;
    live::RunOutput output(run, oo);
    run.AddObserver(&output);
    const live::RunResult r = run.RunToEnd();
    row.exit_code = r.passed ? kExitOk : kExitExpectFailed;
    row.wall = r.wall_seconds;
    row.simulated = r.simulated;
    row.allocation = r.phases.allocation;
    row.sensing = r.phases.sensing;
    row.physics = r.phases.physics;
    row.behaviors = r.phases.behaviors;
    row.recording = r.phases.recording;
  } catch (const sim::LoadError& e) {
    io.err << "coalesce bench scenarios: " << file.string() << " did not run:\n" << e.what() << "\n";
    row.exit_code = kExitBadInput;
  } catch (const std::exception& e) {
    io.err << "coalesce bench scenarios: " << file.string() << " did not run: " << e.what() << "\n";
    row.exit_code = kExitRunFailed;
  }
  row.total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::error_code ignored;
  fs::remove_all(out, ignored);
  return row;
}

std::string ResultText(int exit_code) {
  switch (exit_code) {
    case kExitOk: return "pass";
    case kExitExpectFailed: return "FAIL";
    case kExitBadInput: return "bad input";
    default: return "run failed";
  }
}

}  // namespace

int BenchScenariosCommand(const std::vector<std::string>& args, Io& io) {
  std::vector<fs::path> files;
  fs::path dir = "scenarios/papers";
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--help" || args[i] == "-h") {
      io.out << kHelp;
      return kExitOk;
    } else if (args[i] == "--dir") {
      if (i + 1 >= args.size()) {
        io.err << "coalesce bench scenarios: --dir: expected a folder, got nothing\n";
        return kExitBadInput;
      }
      dir = args[++i];
    } else if (!args[i].empty() && args[i][0] == '-') {
      io.err << "coalesce bench scenarios: unknown flag '" << args[i]
             << "'; see 'coalesce bench scenarios --help'\n";
      return kExitBadInput;
    } else {
      if (!fs::is_regular_file(args[i])) {
        io.err << "coalesce bench scenarios: " << args[i] << ": expected a scenario file, got no such file\n";
        return kExitBadInput;
      }
      files.push_back(args[i]);
    }
  }
  if (files.empty()) {
    if (!fs::is_directory(dir)) {
      io.err << "coalesce bench scenarios: --dir: expected a folder of scenarios, got '" << dir.string()
             << "' (run from the repository root or pass --dir)\n";
      return kExitBadInput;
    }
    for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
      const fs::path& p = e.path();
      if (e.is_regular_file() && p.extension() == ".yaml" && IsPhysicsScenario(p)) files.push_back(p);
    }
    // Directory order is the file system's; the table is sorted by name.
    std::sort(files.begin(), files.end());
  }
  if (files.empty()) {
    io.err << "coalesce bench scenarios: no physics scenario (a file with world: or arena:) in "
           << dir.string() << "\n";
    return kExitBadInput;
  }

  const fs::path scratch =
      fs::temp_directory_path() / ("coalesce-bench-scenarios-" + std::to_string(getpid()));
  std::error_code ec;
  fs::create_directories(scratch, ec);
  if (ec) {
    io.err << "coalesce bench scenarios: cannot create " << scratch.string() << ": " << ec.message() << "\n";
    return kExitRunFailed;
  }

  io.out << "coalesce bench scenarios on " << MachineDescription()
         << "; wall-clock seconds, no video, one run each\n\n";
  char buf[400];
  std::snprintf(buf, sizeof buf, "%-32s %7s %7s %8s | %7s %7s %7s %7s %7s | %7s  %s\n", "scenario",
                "sim s", "wall s", "RT", "alloc", "sensing", "physics", "behav", "record", "total",
                "result");
  io.out << buf << std::string(124, '-') << "\n";
  Row sum;
  bool all_ok = true;
  for (const fs::path& f : files) {
    const Row r = RunOne(f, scratch, io);
    all_ok = all_ok && r.exit_code == kExitOk;
    io.out << TableLine(r.name, r, ResultText(r.exit_code)) << std::flush;
    sum.Add(r);
  }
  fs::remove_all(scratch, ec);
  io.out << std::string(124, '-') << "\n";
  io.out << TableLine("all (" + std::to_string(files.size()) + ")", sum, "");
  return all_ok ? kExitOk : kExitExpectFailed;
}

}  // namespace coalesce::cli
