// `coalesce sweep`: an experiment file (scenarios x methods with parameter
// grids x fault settings x seeds) expanded into independent `coalesce run`
// processes, run by a local process pool, by shards of a Slurm job array or
// by any other runner given the emitted command lines, then collected into
// results.csv, summary.csv and summary.md. The file format and the folder
// layout are documented in tools/sweep/README.md.
//
// Every run is an ordinary `coalesce run SCENARIO --seed N --out DIR --quiet
// --no-video [--method M] [--param k=v]...`; the sweep adds nothing to a run
// but a derived scenario file when the run needs one (a generated team, a
// duration override, drawn faults), so any row of results.csv is reproduced
// by the command line recorded beside it.
#ifndef COALESCE_TOOLS_SWEEP_SWEEP_H_
#define COALESCE_TOOLS_SWEEP_SWEEP_H_

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sim/yaml_file.h"
#include "tools/cli/app.h"

namespace coalesce::sweep {

// --- The experiment file (experiment.cc) ---

// The scenario generator's settings (generator.cc; README "Generated
// scenarios"). One entry with a list of team sizes expands into one
// scenario per size.
struct GeneratorSpec {
  int robots = 10;
  // Fractions of the built-in robot types (laser, camera, bumper); they are
  // normalised, counts by largest remainder.
  std::map<std::string, double> mix = {{"laser", 0.5}, {"camera", 0.3}, {"bumper", 0.2}};
  double box_push_per_robot = 0.1;  // box_push tasks per robot (at least one)
  double navigate_per_robot = 0.05; // navigate tasks per robot
  double obstacle_density = 0.1;    // fraction of layout cells holding an obstacle
  bool traps = false;               // true: obstacles are U-shaped pockets
  double cell = 4;                  // m, layout cell side
};

// A fault setting: per-robot probabilities, drawn per run from the run's
// seed and each robot's id (so a seed is the same fault draw for every
// method), injected at a time uniform in `window`.
struct FaultSetting {
  std::string name = "none";
  double drive_p = 0;                   // probability a team robot's drive stops
  double device_p = 0;                  // probability a team robot loses `device_kind`
  std::string device_kind;              // e.g. laser
  double window_lo = 0, window_hi = 0;  // s
  bool Any() const { return drive_p > 0 || device_p > 0; }
};

struct ScenarioEntry {
  std::string label;                 // the `scenario` column
  std::string file;                  // absolute path, empty when generated
  std::optional<GeneratorSpec> generate;
  std::vector<std::uint64_t> seeds;  // the entry's own `seeds:`; empty: the experiment's
};

struct MethodEntry {
  std::string name;
  // Dotted key -> value text as given ("3", "0.5", "decreasing"), in the
  // grid's order; the `params` column is "k=3;ftc.lambda=0.5".
  std::vector<std::pair<std::string, std::string>> params;
};

struct Experiment {
  std::string file;  // as given
  std::string name;
  std::string text;  // the file's bytes (provenance)
  std::vector<ScenarioEntry> scenarios;
  std::vector<MethodEntry> methods;  // the grid, expanded
  std::vector<std::uint64_t> seeds;
  std::vector<FaultSetting> faults;
  std::optional<double> duration;
  double run_timeout = 0;  // s; 0: none
  std::vector<std::string> measures;
  // Runs solve every allocation round with `optimal` too (`coalesce run
  // --reference-optimal`): results.csv's optimal_value_round.
  bool optimal_per_round = true;
};

// Reads and checks an experiment file; bad input throws sim::LoadError
// with file:line:col, before anything is written.
Experiment LoadExperiment(const std::string& file);
// The same for `text` read as if from `file` (scenario paths resolve beside
// it): the fuzz target's entry, which reads and writes no file of its own.
Experiment ParseExperiment(const std::string& text, const std::string& file);

// The measures summary.md may report (README).
const std::vector<std::string>& MeasureNames();

// --- The plan: one entry per run (plan.cc) ---

struct RunSpec {
  int index = 0;           // position in the plan
  std::string id;          // "c003-s0007": cell and seed, also the run's folder
  int cell = 0;
  std::string cell_label;  // "vig_adams_table3_reading1_run | vig-adams | k=3 | none"
  std::string scenario;    // ScenarioEntry::label
  int team_size = 0;       // robots with at least one device (the team)
  std::string method;
  std::string params;      // "k=3;ftc.lambda=0.5"
  std::uint64_t seed = 0;
  std::string faults;      // FaultSetting::name
  // The scenario file the run reads: the original file, or the derived one
  // under OUT/scenarios/ (its text in `derived_text`, written before the run).
  std::string scenario_file;
  std::string derived_text;
  std::vector<std::string> args;  // after the executable: run FILE --seed ... (no --out)
  std::string hash;               // of the version, args and the scenario text: --resume's key
};

struct Plan {
  Experiment experiment;
  std::string out;             // the results folder (absolute)
  std::vector<RunSpec> runs;
  std::string hash;            // of every run's hash, in order
};

// Expands the experiment into runs whose outputs live under `out`. Loads
// every scenario once (bad scenario: LoadError) to count its team and draw
// faults. Writes nothing.
Plan MakePlan(const Experiment& experiment, const std::string& out);

// The run's folder (`coalesce run --out`), its exit-status file and its log.
std::string RunDir(const Plan& plan, const RunSpec& run);
std::string StatusFile(const Plan& plan, const RunSpec& run);
std::string LogFile(const Plan& plan, const RunSpec& run);

// The full command line of a run, shell-quoted, with `coalesce` as the
// executable path given.
std::string CommandLine(const std::string& coalesce, const Plan& plan, const RunSpec& run);

// Writes OUT/plan.tsv (what --collect reads), OUT/experiment.yaml (the
// file's copy) and every derived scenario of the runs `which` selects (all
// when empty). Idempotent: shards write the same bytes.
void WritePlanFiles(const Plan& plan, const std::vector<int>& which);

// Reads OUT/plan.tsv back (--collect DIR); throws std::runtime_error.
Plan ReadPlan(const std::string& out);

// --- The generator (generator.cc) ---

// A scenario in the format of scenarios/README.md for `spec` under `seed`:
// the same (spec, seed, duration) always gives the same text.
std::string GenerateScenario(const GeneratorSpec& spec, std::uint64_t seed, double duration,
                             const std::string& name);

// --- Running (pool.cc) ---

// The exit-status file every run leaves (OUT/status/<id>.json): the
// collector trusts these, never a scheduler's report.
struct RunStatus {
  bool present = false;
  std::string hash;
  int exit_code = -1;   // -1 when killed by a signal or timed out
  int signal = 0;
  bool timed_out = false;
  double wall_seconds = 0;
  double started_at = 0;  // Unix time [s]
};
RunStatus ReadStatus(const std::string& file);

struct PoolOptions {
  std::string coalesce;  // the executable every run execs
  int jobs = 1;
  double run_timeout = 0;  // s; 0: none
  bool resume = false;
  bool progress = false;   // a progress bar with ETA on err
};

// Runs `which` (plan indices) with up to `jobs` processes; each run's exit
// status lands in its status file. Returns 130 when interrupted (SIGINT or
// SIGTERM: running children are killed, their partial outputs removed, no
// status written for them), else 0.
int RunPool(const Plan& plan, const std::vector<int>& which, const PoolOptions& options, cli::Io& io);

// --- Collecting (collect.cc) ---

// Reads every run's status, summary.json and events.jsonl and writes
// results.csv, summary.csv, summary.md, comparisons.csv and provenance.json
// into plan.out. `sweep_wall` [s] is the wall time of the sweep (0: from the
// status files). Returns the number of runs without a status file.
int Collect(const Plan& plan, double sweep_wall, cli::Io& io);

// What collecting computes besides reading the runs: the start optimum of
// each distinct start problem (by scenario file; absent: none) and the
// provenance's commit and CPU. The local sweep prepares it on a thread while
// the runs run (it was most of a 10-run sweep's own time); the scenario
// files must be written (WritePlanFiles) first.
struct CollectPrep {
  std::map<std::string, double> optimal_by_file;
  std::string commit, cpu;
  bool dirty = false;
};
CollectPrep PrepareCollect(const Plan& plan);
int Collect(const Plan& plan, double sweep_wall, const CollectPrep& prep, cli::Io& io);

// --- Statistics (stats.cc) ---

struct Interval {
  double lo = 0, hi = 0;
};
// Wilson score interval for k successes in n trials at 95 % (z = 1.96).
Interval Wilson(int k, int n);
// Linear-interpolation quantile (type 7, as numpy's default) of `v`.
double Quantile(std::vector<double> v, double q);
// Exact two-sided McNemar test on the discordant pairs (b, c).
double McNemarP(int b, int c);
// Wilcoxon signed-rank test, two-sided, on paired differences (zeros
// dropped): exact for up to 25 untied differences, else the normal
// approximation with tie and continuity corrections. 1 when nothing differs.
double WilcoxonP(const std::vector<double>& differences);

// --- The command (cmd_sweep.cc) ---

int SweepCommand(const std::vector<std::string>& args, cli::Io& io);
// Registers `sweep` and `report` with the `coalesce` command line.
void RegisterCommands();

// Helpers shared by the files above (util.cc).
std::string CsvField(const std::string& s);
std::string ShellQuote(const std::string& s);
std::string FormatDouble(double v);  // shortest text that reads back the same
std::string Hex64(std::uint64_t v);
void WriteFileAtomic(const std::string& path, const std::string& text);
std::string ReadFile(const std::string& path);
std::string Version();

}  // namespace coalesce::sweep

#endif  // COALESCE_TOOLS_SWEEP_SWEEP_H_
