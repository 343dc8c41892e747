// `coalesce sweep` and `coalesce report`: flags and dispatch only; the work
// is in experiment.cc, plan.cc, pool.cc, collect.cc and tools/report/.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <climits>
#include <cstdlib>
#include <filesystem>
#include <future>
#include <ostream>
#include <sstream>

#include "tools/sweep/sweep.h"

#ifndef COALESCE_SOURCE_DIR
#define COALESCE_SOURCE_DIR ""
#endif

namespace coalesce::sweep {
namespace {

namespace fs = std::filesystem;

constexpr const char* kHelp = R"(usage: coalesce sweep EXPERIMENT [flags]
       coalesce sweep --collect DIR
       coalesce sweep --run DIR RUN_ID

Expands EXPERIMENT (tools/sweep/README.md) into runs, each an ordinary
`coalesce run SCENARIO --seed N --out DIR/runs/ID --quiet --no-video --method M
[--param k=v]...`, runs them and writes DIR/results.csv (one row per run and
task), DIR/summary.csv and DIR/summary.md (per cell: success with 95 % Wilson
intervals, median and IQR), DIR/comparisons.csv (paired McNemar and Wilcoxon
signed-rank tests) and DIR/provenance.json.

flags:
  --out DIR            results folder (default out/sweeps/<experiment name>)
  --jobs N             runs at once (default: the number of cores)
  --run-timeout S      kill a run after S wall seconds; recorded as timeout
                       (default: the experiment's run_timeout, else none)
  --resume             skip runs whose status file matches the run's hash
  --shard I/N          run only the runs with index % N == I (no collecting)
  --emit-commands      write the plan and print one command line per run
                       (`coalesce sweep --run DIR ID`: runs it, leaves its status)
  --slurm              submit a job array of --shards shards and a dependent
                       collect job (sbatch); then returns
  --partition P        sbatch --partition
  --time T             sbatch --time for each array task
  --max-parallel K     at most K array tasks at once (--array=...%K)
  --shards N           array tasks (default: the number of runs, at most 100)
  --collect DIR        collect DIR again (after shards, or any runner)
  --run DIR RUN_ID     run one run of DIR's plan and write its status file
  --coalesce PATH      the executable each run starts (default: this one)
  --help               this text

Ctrl-C stops the sweep: running runs are killed and leave nothing; the
complete ones stay, and --resume continues. Exit codes: 0 the sweep ran
(its runs' outcomes are rows, whatever they are), 2 bad input (the
experiment, a scenario or a flag; nothing is written), 130 interrupted.
)";

constexpr const char* kReportHelp = R"(usage: coalesce report DIR [--run ID] [--out FOLDER]

Plots of a sweep's results folder with matplotlib (python3-matplotlib), as PNG
and SVG into DIR/plots (or FOLDER): success rate per method with 95 % Wilson
intervals, completion-time ECDFs per method, scaling curves against team size,
and the task timeline (Gantt) of one run (--run ID: its id in results.csv;
default the first run with tasks). Runs tools/report/report.
)";

struct Flags {
  std::string experiment, out, collect, run_dir, run_id, shard, partition, time_limit, coalesce;
  int jobs = 0, max_parallel = 0, shards = 0;
  double run_timeout = -1;
  bool resume = false, emit = false, slurm = false;
};

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::string SelfExe() {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return "coalesce";
  buf[n] = '\0';
  return buf;
}

Flags Parse(const std::vector<std::string>& args) {
  Flags f;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw UsageError(a + ": expected a value, got nothing");
      return args[++i];
    };
    auto number = [&](double lo) {
      const std::string v = value();
      char* end = nullptr;
      const double d = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !(d >= lo)) {
        throw UsageError(a + ": expected a number >= " + FormatDouble(lo) + ", got \"" + v + "\"");
      }
      return d;
    };
    auto whole = [&](int lo) {
      const double d = number(lo);
      if (d != static_cast<int>(d)) throw UsageError(a + ": expected a whole number, got " + FormatDouble(d));
      return static_cast<int>(d);
    };
    if (a == "--out") f.out = value();
    else if (a == "--jobs") f.jobs = whole(1);
    else if (a == "--run-timeout") f.run_timeout = number(0);
    else if (a == "--resume") f.resume = true;
    else if (a == "--shard") f.shard = value();
    else if (a == "--emit-commands") f.emit = true;
    else if (a == "--slurm") f.slurm = true;
    else if (a == "--partition") f.partition = value();
    else if (a == "--time") f.time_limit = value();
    else if (a == "--max-parallel") f.max_parallel = whole(1);
    else if (a == "--shards") f.shards = whole(1);
    else if (a == "--collect") f.collect = value();
    else if (a == "--run") {
      f.run_dir = value();
      f.run_id = value();
    } else if (a == "--coalesce") f.coalesce = value();
    else if (!a.empty() && a[0] == '-') throw UsageError("unknown flag '" + a + "'; see 'coalesce sweep --help'");
    else if (f.experiment.empty()) f.experiment = a;
    else throw UsageError("one experiment file only, got '" + f.experiment + "' and '" + a + "'");
  }
  if (f.collect.empty() && f.run_dir.empty() && f.experiment.empty()) {
    throw UsageError("expected an experiment file; see 'coalesce sweep --help'");
  }
  if (f.coalesce.empty()) f.coalesce = SelfExe();
  return f;
}

std::pair<int, int> ParseShard(const std::string& s) {
  const size_t slash = s.find('/');
  try {
    if (slash != std::string::npos) {
      size_t used = 0;
      const int i = std::stoi(s.substr(0, slash), &used);
      const int n = std::stoi(s.substr(slash + 1));
      if (used == slash && n >= 1 && i >= 0 && i < n && std::to_string(n) == s.substr(slash + 1)) return {i, n};
    }
  } catch (const std::exception&) {
  }
  throw UsageError("--shard: expected I/N with 0 <= I < N, got \"" + s + "\"");
}

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string Capture(const std::string& cmd, int* rc) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) {
    *rc = -1;
    return out;
  }
  char buf[256];
  while (fgets(buf, sizeof buf, p)) out += buf;
  const int status = pclose(p);
  *rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

// The Slurm path: the plan is written here; each array task runs its shard
// (`--shard $SLURM_ARRAY_TASK_ID/N --resume`, so a requeued task skips what
// it finished); a job depending on the whole array (afterany: it collects
// whatever finished) writes the results. The collector reads the runs' own
// status files, never sacct: a failed array task whose record expired
// would otherwise read as success.
int SubmitSlurm(const Flags& f, const Plan& plan, cli::Io& io) {
  const int shards = f.shards > 0 ? std::min<int>(f.shards, static_cast<int>(plan.runs.size()))
                                  : std::min<int>(100, static_cast<int>(plan.runs.size()));
  const std::string dir = plan.out + "/slurm";
  fs::create_directories(dir);
  const std::string exe = ShellQuote(f.coalesce);
  std::ostringstream array;
  array << "#!/bin/sh\n# coalesce sweep: one shard of " << plan.experiment.name << " per array task.\n"
        << "exec " << exe << " sweep " << ShellQuote(fs::absolute(plan.experiment.file).string()) << " --out "
        << ShellQuote(plan.out) << " --shard \"$SLURM_ARRAY_TASK_ID/" << shards << "\" --resume --jobs 1 --coalesce "
        << exe << (f.run_timeout >= 0 ? " --run-timeout " + FormatDouble(f.run_timeout) : "") << "\n";
  WriteFileAtomic(dir + "/array.sh", array.str());
  WriteFileAtomic(dir + "/collect.sh", "#!/bin/sh\nexec " + exe + " sweep --collect " + ShellQuote(plan.out) + "\n");
  std::string opts;
  if (!f.partition.empty()) opts += " --partition=" + ShellQuote(f.partition);
  const std::string array_range = "0-" + std::to_string(shards - 1) +
                                  (f.max_parallel > 0 ? "%" + std::to_string(f.max_parallel) : "");
  int rc = 0;
  const std::string job = Capture("sbatch --parsable --job-name=" + ShellQuote("sweep-" + plan.experiment.name) + opts +
                                      (f.time_limit.empty() ? "" : " --time=" + ShellQuote(f.time_limit)) +
                                      " --array=" + array_range + " --output=" + ShellQuote(dir + "/shard-%a.out") +
                                      " " + ShellQuote(dir + "/array.sh"),
                                  &rc);
  if (rc != 0 || job.empty()) {
    io.err << "coalesce sweep: --slurm: sbatch failed (exit " << rc << "): " << job << "\n";
    return 3;
  }
  const std::string array_id = job.substr(0, job.find(';'));
  const std::string collect =
      Capture("sbatch --parsable --job-name=" + ShellQuote("collect-" + plan.experiment.name) + opts +
                  " --dependency=afterany:" + array_id + " --output=" + ShellQuote(dir + "/collect.out") + " " +
                  ShellQuote(dir + "/collect.sh"),
              &rc);
  if (rc != 0 || collect.empty()) {
    io.err << "coalesce sweep: --slurm: sbatch of the collect job failed (exit " << rc << "): " << collect << "\n";
    return 3;
  }
  WriteFileAtomic(dir + "/jobs", array_id + "\n" + collect.substr(0, collect.find(';')) + "\n");
  io.out << "coalesce sweep: submitted " << plan.runs.size() << " runs as job array " << array_id << " (" << shards
         << " shards), collect job " << collect.substr(0, collect.find(';')) << "; results in " << plan.out << "/\n";
  return 0;
}

int Sweep(const std::vector<std::string>& args, cli::Io& io) {
  for (const std::string& a : args) {
    if (a == "--help" || a == "-h") {
      io.out << kHelp;
      return cli::kExitOk;
    }
  }
  const Flags f = Parse(args);
  if (!f.collect.empty()) {
    const Plan plan = ReadPlan(f.collect);
    Collect(plan, 0, io);
    return cli::kExitOk;
  }
  if (!f.run_dir.empty()) {
    const Plan plan = ReadPlan(f.run_dir);
    for (const RunSpec& r : plan.runs) {
      if (r.id != f.run_id) continue;
      PoolOptions opt;
      opt.coalesce = f.coalesce;
      opt.run_timeout = f.run_timeout > 0 ? f.run_timeout : 0;
      const int rc = RunPool(plan, {r.index}, opt, io);
      return rc != 0 ? rc : ReadStatus(StatusFile(plan, r)).exit_code;
    }
    throw UsageError("--run: no run '" + f.run_id + "' in " + f.run_dir + "/plan.tsv");
  }
  // Everything is read and checked before anything is written.
  const Experiment e = LoadExperiment(f.experiment);
  const Plan plan = MakePlan(e, f.out.empty() ? "out/sweeps/" + e.name : f.out);
  std::vector<int> which;
  if (!f.shard.empty()) {
    const auto [i, n] = ParseShard(f.shard);
    for (const RunSpec& r : plan.runs) {
      if (r.index % n == i) which.push_back(r.index);
    }
  } else {
    for (const RunSpec& r : plan.runs) which.push_back(r.index);
  }
  WritePlanFiles(plan, f.shard.empty() ? std::vector<int>{} : which);
  if (f.emit) {
    for (int i : which) {
      io.out << ShellQuote(f.coalesce) << " sweep --run " << ShellQuote(plan.out) << " " << plan.runs[i].id << "\n";
    }
    return cli::kExitOk;
  }
  if (f.slurm) return SubmitSlurm(f, plan, io);

  PoolOptions opt;
  opt.coalesce = f.coalesce;
  opt.jobs = f.jobs > 0 ? f.jobs : std::max(1, static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN)));
  opt.run_timeout = f.run_timeout >= 0 ? f.run_timeout : e.run_timeout;
  opt.resume = f.resume;
  opt.progress = io.interactive;
  io.err << "coalesce sweep: " << e.name << ": " << which.size() << " runs (" << plan.runs.size() << " in the plan) with "
         << opt.jobs << " jobs into " << plan.out << "/\n";
  const auto t0 = std::chrono::steady_clock::now();
  // The start optima and provenance facts while the runs run: the sweep's
  // process is idle then, and they were most of a short sweep's own cost.
  std::future<CollectPrep> prep;
  if (f.shard.empty()) prep = std::async(std::launch::async, PrepareCollect, std::cref(plan));
  if (const int rc = RunPool(plan, which, opt, io); rc != 0) return rc;
  if (!f.shard.empty()) return cli::kExitOk;  // the collect job (or --collect) gathers the shards
  Collect(plan, Seconds(t0), prep.get(), io);
  return cli::kExitOk;
}

int Report(const std::vector<std::string>& args, cli::Io& io) {
  for (const std::string& a : args) {
    if (a == "--help" || a == "-h") {
      io.out << kReportHelp;
      return cli::kExitOk;
    }
  }
  const std::string script = std::string(COALESCE_SOURCE_DIR) + "/tools/report/report";
  // Debian's interpreter: python3-matplotlib is installed for it, and a
  // python3 earlier on PATH (pyenv, a venv) may not have matplotlib.
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  std::vector<std::string> argv = {python, script};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargv;
  for (std::string& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  io.out.flush();
  const pid_t pid = fork();
  if (pid == 0) {
    execvp(cargv[0], cargv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 3;
}

int SweepCommandImpl(const std::vector<std::string>& args, cli::Io& io) { return SweepCommand(args, io); }

}  // namespace

int SweepCommand(const std::vector<std::string>& args, cli::Io& io) {
  try {
    return Sweep(args, io);
  } catch (const UsageError& e) {
    io.err << "coalesce sweep: " << e.what() << "\n";
    return cli::kExitBadInput;
  } catch (const sim::LoadError& e) {
    io.err << e.what() << "\n";
    return cli::kExitBadInput;
  } catch (const std::exception& e) {
    io.err << "coalesce sweep: " << e.what() << "\n";
    return 3;
  }
}

void RegisterCommands() {
  cli::RegisterCommand("sweep", "experiments: methods x params x faults x seeds as runs, locally or on Slurm",
                       SweepCommandImpl);
  cli::RegisterCommand("report", "plots of a sweep's results (matplotlib: PNG and SVG)", Report);
}

}  // namespace coalesce::sweep
