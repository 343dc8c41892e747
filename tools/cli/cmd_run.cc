// `coalesce run`: one scenario, headless, as fast as it goes (or paced),
// writing summary.json, events.jsonl, trajectories.csv, PNG snapshots and an
// MP4 video into an output folder that appears only when the run is complete.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>
#include <thread>

#include <atomic>
#include <csignal>

#include "behaviors/live/junit.h"
#include "behaviors/live/params.h"
#include "behaviors/live/reference.h"
#include "behaviors/live/run.h"
#include "behaviors/live/run_output.h"
#include "sim/world_factory.h"
#include "tools/cli/app.h"

namespace coalesce::cli {
namespace {

constexpr const char* kHelp = R"(usage: coalesce run SCENARIO [flags]

Runs SCENARIO headless and writes into the output folder:
  summary.json       seed, engine, duration, per-robot distance, per-object
                     displacement and rotation, warnings, expectation results
  events.jsonl       one JSON object per event (contacts, detections)
  trajectories.csv   t,id,x,y,theta of every robot and object
  snapshots/*.png    top-down snapshots
  video.mp4          H.264 video (with --video)
The folder appears only when the run completes; a failed run leaves nothing.

flags:
  --out DIR              output folder (default out/<scenario name>)
  --seed N               override the scenario's seed
  --duration S           override the simulated duration [s]
  --snapshot-every S     a PNG snapshot every S simulated seconds (0: first and last)
  --video                also write video.mp4 (needs ffmpeg)
  --no-video             do not write a video even if the scenario asks for one
  --onboard ID[,ID...]   save what these robots' cameras see as
                         onboard/ID.DEVICE/tSSSS.SS.png (in place of the
                         scenario's render.onboard; every render.onboard.every
                         seconds, default 1)
  --method M             allocate with method M instead of the file's (see
                         'coalesce allocate --list-methods'); the file's
                         allocation criteria then apply only to entries naming M
  --param KEY=VALUE      override one method parameter (dotted keys nest:
                         ftc.lambda=0.5); repeatable; as for 'coalesce allocate'
  --realtime-factor X    pace the run at X times real time (default: as fast as it goes)
  --keep-partial         on SIGINT/SIGTERM keep the staging folder OUT.partial-PID
  --engine E             box2d or mujoco: overrides the scenario's engine
  --junit FILE           also write the expectations as JUnit XML to FILE (one
                         testcase per criterion, its measured value, a <failure>
                         when it failed), written atomically
  --compare-to DIR       compare the run, as it goes, with an earlier run's output
                         folder DIR (trajectories.csv, events.jsonl): the first
                         divergence (time, body, quantity, values, tolerance) is
                         printed and fails the run like an expectation
  --pose-tolerance X     --compare-to: allowed difference of x, y [m] and heading
                         [rad] (default 1e-6)
  --time-tolerance S     --compare-to: allowed difference of event times [s]
                         (default 1e-6)
  --quiet                no progress bar and no per-criterion lines (failed
                         criteria still go to stderr)
  --reference-optimal    also solve each allocation round with 'optimal' (up to 60
                         free robots) and report both totals per task in summary.json
  --help                 this text

exit codes: 0 every expectation passed, 1 an expectation failed,
            2 bad input (file:line:col: key: expected X, got Y), 3 the run failed,
            130 stopped by SIGINT or SIGTERM (nothing written unless --keep-partial)
)";

struct RunFlags {
  std::string scenario;
  std::string out;
  std::optional<std::uint64_t> seed;
  std::optional<double> duration;
  std::optional<double> snapshot_every;
  std::optional<bool> video;
  std::optional<std::vector<std::string>> onboard;  // --onboard, robot ids
  std::string method;
  std::vector<std::string> params;  // KEY=VALUE
  std::optional<std::string> engine;
  double realtime_factor = 0;
  bool quiet = false;
  bool keep_partial = false;
  std::string junit;       // --junit FILE
  std::string compare_to;  // --compare-to DIR
  live::ReferenceTolerances tolerances;
  bool reference_optimal = false;
};

// Flags are checked like any input: a bad one is exit code 2 with the flag
// named.
bool ParseDouble(const std::string& s, double* v) {
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return !s.empty() && end != s.c_str() && *end == '\0' && std::isfinite(*v);
}

int ParseFlags(const std::vector<std::string>& args, RunFlags& f, Io& io) {
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](double lo) -> std::optional<double> {
      double v = 0;
      if (i + 1 >= args.size() || !ParseDouble(args[i + 1], &v) || v < lo) {
        io.err << "coalesce run: " << a << ": expected a number >= " << lo << ", got "
               << (i + 1 < args.size() ? "\"" + args[i + 1] + "\"" : "nothing") << "\n";
        return std::nullopt;
      }
      ++i;
      return v;
    };
    if (a == "--help" || a == "-h") {
      io.out << kHelp;
      return -1;
    } else if (a == "--out") {
      if (i + 1 >= args.size()) {
        io.err << "coalesce run: --out: expected a folder, got nothing\n";
        return kExitBadInput;
      }
      f.out = args[++i];
    } else if (a == "--seed") {
      auto v = value(0);
      if (!v || *v != std::floor(*v)) return kExitBadInput;
      f.seed = static_cast<std::uint64_t>(*v);
    } else if (a == "--duration") {
      auto v = value(1e-9);
      if (!v) return kExitBadInput;
      if (*v > live::kMaxDuration) {
        io.err << "coalesce run: --duration: expected at most " << live::kMaxDuration << " s, got " << args[i] << "\n";
        return kExitBadInput;
      }
      f.duration = *v;
    } else if (a == "--snapshot-every") {
      auto v = value(0);
      if (!v) return kExitBadInput;
      if (*v > 0 && *v < 1e-3) {
        io.err << "coalesce run: --snapshot-every: expected 0 or at least 0.001 s, got " << args[i] << "\n";
        return kExitBadInput;
      }
      f.snapshot_every = *v;
    } else if (a == "--realtime-factor") {
      auto v = value(1e-6);
      if (!v) return kExitBadInput;
      f.realtime_factor = *v;
    } else if (a == "--method" || a == "--param") {
      if (i + 1 >= args.size()) {
        io.err << "coalesce run: " << a << ": expected a value, got nothing\n";
        return kExitBadInput;
      }
      (a == "--method" ? f.method : f.params.emplace_back()) = args[++i];
    } else if (a == "--engine") {
      const auto& names = sim::EngineNames();
      if (i + 1 >= args.size() || std::find(names.begin(), names.end(), args[i + 1]) == names.end()) {
        io.err << "coalesce run: --engine: expected box2d or mujoco, got "
               << (i + 1 < args.size() ? "\"" + args[i + 1] + "\"" : "nothing") << "\n";
        return kExitBadInput;
      }
      f.engine = args[++i];
    } else if (a == "--onboard") {
      if (i + 1 >= args.size() || args[i + 1].empty()) {
        io.err << "coalesce run: --onboard: expected robot ids ID[,ID...], got nothing\n";
        return kExitBadInput;
      }
      f.onboard.emplace();
      std::stringstream ids(args[++i]);
      for (std::string id; std::getline(ids, id, ',');) f.onboard->push_back(id);
    } else if (a == "--junit" || a == "--compare-to") {
      if (i + 1 >= args.size()) {
        io.err << "coalesce run: " << a << ": expected a " << (a == "--junit" ? "file" : "folder")
               << ", got nothing\n";
        return kExitBadInput;
      }
      (a == "--junit" ? f.junit : f.compare_to) = args[++i];
    } else if (a == "--pose-tolerance" || a == "--time-tolerance") {
      auto v = value(0);
      if (!v) return kExitBadInput;
      (a == "--pose-tolerance" ? f.tolerances.pose : f.tolerances.time) = *v;
    } else if (a == "--keep-partial") {
      f.keep_partial = true;
    } else if (a == "--video") {
      f.video = true;
    } else if (a == "--no-video") {
      f.video = false;
    } else if (a == "--quiet") {
      f.quiet = true;
    } else if (a == "--reference-optimal") {
      f.reference_optimal = true;
    } else if (!a.empty() && a[0] == '-') {
      io.err << "coalesce run: unknown flag '" << a << "'; see 'coalesce run --help'\n";
      return kExitBadInput;
    } else if (f.scenario.empty()) {
      f.scenario = a;
    } else {
      io.err << "coalesce run: expected one scenario, got a second: '" << a << "'\n";
      return kExitBadInput;
    }
  }
  if (f.scenario.empty()) {
    io.err << "coalesce run: expected a scenario file; see 'coalesce run --help'\n";
    return kExitBadInput;
  }
  return kExitOk;
}

// The progress bar and pacing: an observer whose time is charged to the
// `other` phase.
class Progress : public live::RunObserver {
 public:
  Progress(Io& io, double realtime_factor, bool bar)
      : io_(io), realtime_factor_(realtime_factor), bar_(bar) {}
  Kind kind() const override { return Kind::kOther; }
  void OnStep(const live::Run& run) override {
    if (run.StepIndex() == 0) return;
    if (realtime_factor_ > 0) {
      const double ahead = run.Time() / realtime_factor_ - run.WallSeconds();
      if (ahead > 0) std::this_thread::sleep_for(std::chrono::duration<double>(ahead));
    }
    if (const double w = run.WallSeconds(); bar_ && (w - last_ > 0.2 || run.Done())) {
      last_ = w;
      Show(run.Time(), run.EndTime(), w);
      if (run.Done()) io_.err << "\n";
    }
  }

 private:
  void Show(double t, double duration, double wall) {
    const int width = 30;
    const int filled = static_cast<int>(width * std::min(1.0, t / duration));
    char buf[160];
    std::snprintf(buf, sizeof buf, "\r[%-*s] t = %7.2f / %.2f s  %6.1fx real time ", width,
                  std::string(filled, '#').c_str(), t, duration, wall > 0 ? t / wall : 0.0);
    io_.err << buf << std::flush;
  }

  Io& io_;
  double realtime_factor_;
  bool bar_;
  double last_ = -1;
};

// SIGINT and SIGTERM ask the run to stop at the next step; the command then
// removes its staging folder and exits 130.
std::atomic<int> g_stop_signal{0};
extern "C" void OnStopSignal(int sig) { g_stop_signal.store(sig); }

class StopSignals {
 public:
  StopSignals() {
    g_stop_signal.store(0);
    old_int_ = std::signal(SIGINT, OnStopSignal);
    old_term_ = std::signal(SIGTERM, OnStopSignal);
  }
  ~StopSignals() {
    std::signal(SIGINT, old_int_);
    std::signal(SIGTERM, old_term_);
  }
  int received() const { return g_stop_signal.load(); }

 private:
  void (*old_int_)(int) = SIG_DFL;
  void (*old_term_)(int) = SIG_DFL;
};

live::RunOptions OptionsOf(const RunFlags& flags) {
  live::RunOptions o;
  o.seed = flags.seed;
  o.duration = flags.duration;
  o.method = flags.method;
  o.engine = flags.engine;
  o.reference_optimal = flags.reference_optimal;
  for (const std::string& p : flags.params) live::SetParam(o.params, p);
  return o;
}

void PrintResult(Io& io, const live::RunResult& r, bool quiet, const std::string& out) {
  for (const live::CriterionResult& c : r.criteria) {
    // Quiet runs (CTest) still say why they failed.
    if (quiet && c.passed) continue;
    (quiet ? io.err : io.out) << (c.passed ? "PASS " : "FAIL ") << c.text << " (measured " << c.measured
                              << ")\n";
  }
  char buf[200];
  std::snprintf(buf, sizeof buf, "%s: %.2f s simulated in %.2f s wall (%.1fx real time), %lld steps\n",
                r.name.c_str(), r.simulated, r.wall_seconds,
                r.wall_seconds > 0 ? r.simulated / r.wall_seconds : 0.0, static_cast<long long>(r.steps));
  io.out << buf << "wrote " << out << "/\n";
}

// --onboard: every id a robot of the world with a camera device.
bool CheckOnboardRobots(const std::vector<std::string>& ids, const sim::WorldDef& world, Io& io) {
  std::vector<std::string> with_camera;
  for (const sim::RobotDef& r : world.robots) {
    const auto& devices = world.robot_types.at(r.type).devices;
    if (std::any_of(devices.begin(), devices.end(),
                    [](const sim::DeviceDef& d) { return d.kind == "camera"; })) {
      with_camera.push_back(r.id);
    }
  }
  for (const std::string& id : ids) {
    if (std::find(with_camera.begin(), with_camera.end(), id) != with_camera.end()) continue;
    std::string list;
    for (const std::string& c : with_camera) list += (list.empty() ? "" : ", ") + c;
    io.err << "coalesce run: --onboard: expected the id of a robot with a camera ("
           << (list.empty() ? "none has one" : list) << "), got \"" << id << "\"\n";
    return false;
  }
  return true;
}

}  // namespace


int RunCommand(const std::vector<std::string>& args, Io& io) {
  RunFlags flags;
  if (int rc = ParseFlags(args, flags, io); rc != kExitOk) return rc < 0 ? kExitOk : rc;
  // Before anything is written, so a signal never finds a staging folder
  // without the handler that removes it.
  const StopSignals signals;
  const live::LoadedScenario scenario = live::LoadRunScenario(flags.scenario);
  // What loading found doubtful (task roles, task_roles_check.h): said now,
  // and kept in summary.json's `warnings`.
  for (const std::string& w : scenario.scenario.warnings) io.err << "warning: " << w << "\n";
  std::optional<live::Run> built;
  try {
    const live::RunOptions options = OptionsOf(flags);
    if (!flags.method.empty()) live::CheckMethodName(flags.method);
    built.emplace(scenario, options);
  } catch (const live::UsageError& e) {
    io.err << "coalesce run: " << e.what() << "\n";
    return kExitBadInput;
  }
  live::Run& run = *built;
  if (flags.onboard && !CheckOnboardRobots(*flags.onboard, run.Settings().world, io)) return kExitBadInput;
  std::optional<live::ReferenceCheck> reference;
  if (!flags.compare_to.empty()) {
    try {
      reference.emplace(live::LoadReferenceRun(flags.compare_to), flags.tolerances, sim::Mark{"--compare-to", 0, 0});
    } catch (const std::runtime_error& e) {
      io.err << "coalesce run: --compare-to: expected a run's output folder (trajectories.csv, "
             << "events.jsonl), got \"" << flags.compare_to << "\" (" << e.what() << ")\n";
      return kExitBadInput;
    }
    run.AddObserver(&*reference);
  }
  const std::string out = flags.out.empty() ? "out/" + run.Settings().name : flags.out;
  try {
    live::OutputOptions oo;
    oo.out_dir = out;
    oo.snapshot_every = flags.snapshot_every;
    oo.video = flags.video;
    oo.onboard = flags.onboard;
    live::RunOutput output(run, oo);
    Progress progress(io, flags.realtime_factor, io.interactive && !flags.quiet);
    run.AddObserver(&output);
    if (flags.realtime_factor > 0 || (io.interactive && !flags.quiet)) run.AddObserver(&progress);
    while (!run.Done() && signals.received() == 0) run.Step();
    if (const int sig = signals.received(); sig != 0) {
      flags.keep_partial ? output.Keep() : output.Abort();
      io.err << "coalesce run: stopped by " << (sig == SIGINT ? "SIGINT" : "SIGTERM") << " at t = "
             << run.Time() << " s; "
             << (flags.keep_partial ? "kept the partial output in " + output.staging_dir()
                                    : "nothing was written to " + out)
             << "\n";
      return kExitInterrupted;
    }
    const live::RunResult result = run.Finish();
    PrintResult(io, result, flags.quiet, out);
    if (!flags.junit.empty()) {
      try {
        live::WriteJunit(flags.junit, result);
      } catch (const std::runtime_error& e) {
        io.err << "coalesce run: " << e.what() << " (the output folder " << out << " is complete)\n";
        return kExitRunFailed;
      }
    }
    return result.passed ? kExitOk : kExitExpectFailed;
  } catch (const sim::LoadError&) {
    throw;
  } catch (const std::exception& e) {
    io.err << "coalesce run: " << flags.scenario << ": the run failed: " << e.what()
           << " (nothing was written to " << out << ")\n";
    return kExitRunFailed;
  }
}

}  // namespace coalesce::cli
