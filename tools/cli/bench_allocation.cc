// coalesce bench allocation [--seeds N] [--quick]
//
// 1. Time per method (median over repetitions) against team size, on seeded
//    random device-form instances (allocation/instances.h); 180 robots is Ren
//    et al.'s team with bottom groups of 3 to 12. A method that throws for a
//    size (e.g. a team-size limit) is reported as skipped with its message; a
//    method whose run at one size exceeds the time budget is skipped at the
//    larger sizes; `optimal` is exponential and runs only up to 50 robots
//    (a * marks a run that hit its node limit: not proven optimal).
// 2. Each method's TotalValue over optimal's, on `seeds` random instances of
//    8 robots and 3 tasks declared by roles (InstanceOptions::roles; where
//    the optimum is computable and proven).
// 3. The explicit-form optimum (SolveExplicit) for n = 16, m = 8 (random and
//    superadditive values) and for an 18-agent partition.
// 4. Issue 14's sizes (ScaleSection): vig-adams 1000 x 100 on typed teams,
//    hierarchical 1000, leader-follower 10000 x 200, optimal-ilp 100 x 10
//    with its proof, bound and gap.
// Timing figures (thread CPU time) appear here only; no result depends on them.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <ostream>
#include <sstream>

#include "allocation/explicit_form.h"
#include "allocation/instances.h"
#include "allocation/method.h"
#include "behaviors/live/problem_loader.h"
#include "tools/cli/app.h"
#include "tools/cli/bench_util.h"

namespace coalesce::cli {
namespace {

struct Clock {
  static double now() { return ThreadCpuSeconds(); }
};

double Seconds(double a, double b) { return b - a; }

std::string FormatTime(double s) {
  std::ostringstream os;
  os << std::fixed;
  if (s < 1e-3) {
    os << std::setprecision(1) << s * 1e6 << " us";
  } else if (s < 1) {
    os << std::setprecision(2) << s * 1e3 << " ms";
  } else {
    os << std::setprecision(2) << s << " s";
  }
  return os.str();
}

allocation::InstanceOptions TeamOptions(int robots) {
  allocation::InstanceOptions o;
  o.robots = robots;
  o.tasks = std::clamp(robots / 10, 3, 20);
  o.arena = std::max(10.0, std::sqrt(static_cast<double>(robots)) * 3);
  if (robots >= 180) {
    o.group_min = 3;  // Ren et al.: groups of 3 to 12 robots
    o.group_max = 12;
  }
  return o;
}

void TimingSection(std::ostream& out, bool quick) {
  const std::vector<int> sizes = quick ? std::vector<int>{10, 20, 50, 180}
                                       : std::vector<int>{10, 20, 50, 180, 500, 1000};
  const double budget = quick ? 1.0 : 5.0;  // s per run before larger sizes are skipped
  out << "\n== CPU time per allocation round (median; device-form random instances, seed 1) ==\n";
  out << "budget: a run over " << budget << " s skips the method at larger sizes\n";
  out << std::left << std::setw(18) << "method";
  for (int n : sizes) out << std::setw(14) << (std::to_string(n) + " robots");
  out << "\n";
  std::vector<std::string> notes;
  for (const allocation::MethodInfo* info : allocation::Registry::Global().List()) {
    out << std::left << std::setw(18) << info->name;
    std::string skip_reason;
    for (int n : sizes) {
      if (!skip_reason.empty()) {
        out << std::setw(14) << "skipped";
        continue;
      }
      if ((info->name == "optimal" && n > 50) || (info->name == "optimal-ilp" && n > 100)) {
        skip_reason = info->name == "optimal"
                          ? "optimal: exponential exact search, run up to 50 robots"
                          : "optimal-ilp: exact, run up to 100 robots (see the scale section)";
        notes.push_back(skip_reason);
        out << std::setw(14) << "skipped";
        continue;
      }
      const allocation::Problem p = allocation::RandomInstance(TeamOptions(n), 1);
      const int reps = n <= 50 ? 5 : (n <= 180 ? 3 : 1);
      std::vector<double> times;
      bool unproven = false;
      try {
        for (int r = 0; r < reps; ++r) {
          const auto t0 = Clock::now();
          const allocation::Result res = allocation::RunMethod(info->name, p, allocation::Tree());
          times.push_back(Seconds(t0, Clock::now()));
          auto it = res.stats.extra.find("proven_optimal");
          unproven = it != res.stats.extra.end() && it->second == 0;
          if (times.back() > budget) break;
        }
      } catch (const std::exception& e) {
        skip_reason = info->name + " at " + std::to_string(n) + " robots: " + e.what();
        notes.push_back(skip_reason);
        out << std::setw(14) << "skipped";
        continue;
      }
      const double med = Median(times);
      out << std::setw(14) << (FormatTime(med) + (unproven ? "*" : ""));
      if (unproven) {
        notes.push_back(info->name + " at " + std::to_string(n) +
                        " robots: node limit reached, not proven optimal (*)");
      }
      if (times.back() > budget) {
        skip_reason = info->name + " took " + FormatTime(times.back()) + " at " +
                      std::to_string(n) + " robots (> " + FormatTime(budget) + " budget)";
        notes.push_back(skip_reason);
      }
    }
    out << "\n";
  }
  for (const std::string& n : notes) out << "  note: " << n << "\n";
}


// The settings the targets are stated for (issue 3): each method on the team
// size its paper uses, against its target, CPU time, median of 5.
void TargetSection(std::ostream& out) {
  out << "\n== paper settings against their targets (CPU time, median of 5) ==\n";
  struct Target {
    std::string method;
    std::string setting;
    allocation::Problem problem;
    allocation::Tree params;
    double target;  // s
  };
  std::vector<Target> targets;
  {
    allocation::InstanceOptions o = TeamOptions(1000);
    o.tasks = 20;
    targets.push_back({"leader-follower", "1000 robots, 20 tasks", allocation::RandomInstance(o, 1),
                       allocation::Tree(), 0.050});
  }
  {
    allocation::InstanceOptions o = TeamOptions(40);
    o.tasks = 7;
    allocation::Tree params = allocation::Tree::Map("allocation.params");
    params.Set("k", allocation::Tree::Number(3, "allocation.params.k"));
    targets.push_back({"vig-adams", "k = 3, 40 robots, 7 tasks", allocation::RandomInstance(o, 1),
                       params, 0.100});
  }
  {
    allocation::InstanceOptions o = TeamOptions(180);
    o.group_min = o.group_max = 12;
    o.device_form = false;  // Ren et al.'s resource vectors
    targets.push_back({"hierarchical", "180 robots, groups of 12", allocation::RandomInstance(o, 1),
                       allocation::Tree(), 0.020});
  }
  // IQ-ASyMTRe's tasks need schemas the random generator does not make: its
  // paper's 12-robot team (8 leaders, 4 followers) from the scenario file.
  const std::string iq_file = "scenarios/papers/zhang_parker_fig6_table2.yaml";
  try {
    live::ProblemFile f = live::LoadProblemFile(iq_file);
    targets.push_back({"iq-asymtre", "12 robots (" + iq_file + ")", std::move(f.problem), f.params,
                       0.010});
  } catch (const std::exception& e) {
    out << "  iq-asymtre: skipped, " << e.what() << " (run from the repository root)\n";
  }
  out << std::left << std::setw(18) << "method" << std::setw(44) << "setting" << std::setw(12)
      << "time" << std::setw(12) << "target" << "\n";
  for (const Target& t : targets) {
    std::vector<double> times;
    for (int r = 0; r < 5; ++r) {
      const auto t0 = Clock::now();
      allocation::RunMethod(t.method, t.problem, t.params);
      times.push_back(Seconds(t0, Clock::now()));
    }
    const double med = Median(times);
    out << std::left << std::setw(18) << t.method << std::setw(44) << t.setting << std::setw(12)
        << FormatTime(med) << std::setw(12) << ("< " + FormatTime(t.target))
        << (med < t.target ? "met" : "NOT met") << "\n";
  }
}

// Issue 14's sizes: one allocation round each, CPU time, median of `reps`.
// vig-adams runs on teams built from a catalogue of robot types (Vig and
// Adams's class reduction, section IV-D, enumerates class multisets, so its
// cost follows the number of types, not of robots); with every robot unique
// (robot_types = 0) there is nothing to reduce and stage 1 has C(n, 3)
// coalitions. optimal-ilp reports its proven optimum, bound and gap, with
// optimal's branch and bound on the same instance beside it.
void ScaleSection(std::ostream& out, bool quick) {
  out << "\n== allocation at scale (issue 14; CPU time per round, median) ==\n";
  struct Row {
    std::string method, setting;
    allocation::Problem problem;
    double target;  // s
  };
  std::vector<Row> rows;
  for (int types : {20, 40}) {
    allocation::InstanceOptions o = TeamOptions(1000);
    o.tasks = 100;
    o.robot_types = types;
    rows.push_back({"vig-adams", "1000 robots of " + std::to_string(types) + " types, 100 tasks",
                    allocation::RandomInstance(o, 1), 1.0});
  }
  {
    rows.push_back({"hierarchical", "1000 robots, 20 tasks, groups of 3-12",
                    allocation::RandomInstance(TeamOptions(1000), 1), 0.1});
  }
  {
    allocation::InstanceOptions o = TeamOptions(10000);
    o.tasks = 200;
    rows.push_back({"leader-follower", "10000 robots, 200 tasks", allocation::RandomInstance(o, 1),
                    1.0});
  }
  {
    allocation::InstanceOptions o = TeamOptions(100);
    o.tasks = 10;
    rows.push_back({"optimal-ilp", "100 robots, 10 tasks (CBC)", allocation::RandomInstance(o, 1),
                    10.0});
  }
  const int reps = quick ? 1 : 3;
  out << std::left << std::setw(18) << "method" << std::setw(40) << "setting" << std::setw(12)
      << "time" << std::setw(12) << "target" << "result\n";
  for (const Row& row : rows) {
    std::vector<double> times;
    allocation::Result res;
    for (int r = 0; r < reps; ++r) {
      const auto t0 = Clock::now();
      res = allocation::RunMethod(row.method, row.problem, allocation::Tree());
      times.push_back(Seconds(t0, Clock::now()));
    }
    const double med = Median(times);
    std::ostringstream result;
    result << "value " << allocation::TotalValue(row.problem, res) << ", "
           << res.assignments.size() << "/" << row.problem.tasks.size() << " tasks";
    if (row.method == "optimal-ilp") {
      result << ", proven_optimal " << res.stats.extra.at("proven_optimal") << ", bound "
             << res.stats.extra.at("bound") << ", gap " << res.stats.extra.at("gap") << ", "
             << res.stats.extra.at("columns") << " columns, " << res.stats.extra.at("rows")
             << " rows, " << res.stats.extra.at("nodes") << " nodes";
    }
    out << std::flush;
    out << std::left << std::setw(18) << row.method << std::setw(40) << row.setting
        << std::setw(12) << FormatTime(med) << std::setw(12) << ("< " + FormatTime(row.target))
        << (med < row.target ? "met; " : "NOT met; ") << result.str() << "\n";
    if (row.method == "optimal-ilp") {
      // The same optimum by the other solver and by the branch and bound.
      allocation::Tree glpk = allocation::Tree::Map("allocation.params");
      glpk.Set("solver", allocation::Tree::String("glpk", "allocation.params.solver"));
      glpk.Set("time_limit", allocation::Tree::Number(60, "allocation.params.time_limit"));
      // The branch and bound's enumeration at 100 robots runs for minutes
      // before its default limit: a smaller one shows it unproven sooner.
      allocation::Tree bb_params = allocation::Tree::Map("allocation.params");
      bb_params.Set("node_limit", allocation::Tree::Number(200000, "allocation.params.node_limit"));
      for (const std::string& m : {std::string("optimal-ilp/glpk"), std::string("optimal")}) {
        const auto t0 = Clock::now();
        const allocation::Result other =
            m == "optimal" ? allocation::RunMethod("optimal", row.problem, bb_params)
                           : allocation::RunMethod("optimal-ilp", row.problem, glpk);
        const double t = Seconds(t0, Clock::now());
        out << std::left << std::setw(18) << m << std::setw(40) << "  same instance, one run"
            << std::setw(12) << FormatTime(t) << std::setw(12) << "" << "value "
            << allocation::TotalValue(row.problem, other) << ", proven_optimal "
            << other.stats.extra.at("proven_optimal") << "\n";
      }
    }
  }
}

void RatioSection(std::ostream& out, int seeds) {
  out << "\n== TotalValue(method) / TotalValue(optimal), " << seeds
      << " random instances (8 robots, 3 tasks declared by roles: box_push, navigate, forage, sentry, find_entity) ==\n";
  struct Acc {
    double sum = 0, min = 1e300;
    int n = 0, equal = 0, errors = 0;
    std::string first_error;
  };
  std::map<std::string, Acc> acc;
  int skipped = 0;
  const auto methods = allocation::Registry::Global().List();
  for (int s = 0; s < seeds; ++s) {
    allocation::InstanceOptions o;
    o.robots = 8;
    o.tasks = 3;
    // Tasks declared by roles (InstanceOptions::roles): every method reads
    // each of them in its own view, so the ratios measure the methods, not
    // which input forms they can read.
    o.device_form = true;
    o.roles = true;
    const allocation::Problem p = allocation::RandomInstance(o, 1000 + s);
    const allocation::Result opt = allocation::RunMethod("optimal", p, allocation::Tree());
    const double best = allocation::TotalValue(p, opt);
    if (best <= 0 || opt.stats.extra.at("proven_optimal") != 1) {
      ++skipped;
      continue;
    }
    for (const allocation::MethodInfo* info : methods) {
      Acc& a = acc[info->name];
      try {
        const allocation::Result r = allocation::RunMethod(info->name, p, allocation::Tree());
        const double ratio = allocation::TotalValue(p, r) / best;
        a.sum += ratio;
        a.min = std::min(a.min, ratio);
        ++a.n;
        if (std::fabs(ratio - 1) < 1e-9) ++a.equal;
      } catch (const std::exception& e) {
        if (a.errors++ == 0) a.first_error = e.what();
      }
    }
  }
  out << std::left << std::setw(18) << "method" << std::setw(12) << "mean" << std::setw(12)
      << "min" << std::setw(14) << "= optimum" << "errors\n";
  for (const auto& [name, a] : acc) {
    out << std::left << std::setw(18) << name;
    if (a.n > 0) {
      out << std::setw(12) << std::setprecision(4) << a.sum / a.n << std::setw(12) << a.min
          << std::setw(14) << (std::to_string(a.equal) + "/" + std::to_string(a.n));
    } else {
      out << std::setw(12) << "-" << std::setw(12) << "-" << std::setw(14) << "-";
    }
    out << a.errors << (a.errors ? " (" + a.first_error + ")" : "") << "\n";
  }
  out << "instances without a positive proven optimum (left out): " << skipped << "\n";
}

void ExplicitSection(std::ostream& out, bool quick) {
  out << "\n== explicit form: SolveExplicit (exact DP over subsets) ==\n";
  struct Case {
    const char* name;
    int n, m;
    bool partition, superadditive;
  };
  std::vector<Case> cases = {{"n=16 m=8 random", 16, 8, false, false},
                             {"n=16 m=8 superadditive (no pruning)", 16, 8, false, true},
                             {"n=18 m=3 partition", 18, 3, true, false},
                             {"n=18 m=4 partition", 18, 4, true, false}};
  if (quick) cases.resize(2);
  for (const Case& c : cases) {
    const allocation::ExplicitProblem p =
        allocation::RandomExplicitInstance(c.n, c.m, c.partition, 7, 0, 1, c.superadditive);
    std::vector<double> times;
    allocation::ExplicitSolution sol;
    for (int r = 0; r < 3; ++r) {
      const auto t0 = Clock::now();
      sol = allocation::SolveExplicit(p);
      times.push_back(Seconds(t0, Clock::now()));
    }
    out << std::left << std::setw(40) << c.name << std::setw(12) << FormatTime(Median(times))
        << "value " << std::setprecision(10) << sol.value << "  states " << sol.states << "\n";
  }
}

}  // namespace

int BenchAllocationCommand(const std::vector<std::string>& args, Io& io) {
  int seeds = 100;
  bool quick = false;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--help" || args[i] == "-h") {
      io.out << "usage: coalesce bench allocation [--seeds N] [--quick]\n"
                "  time per method against team size, each method's total value over the\n"
                "  optimum's on N random instances (default 100), explicit-form DP timings\n";
      return kExitOk;
    } else if (args[i] == "--quick") {
      quick = true;
    } else if (args[i] == "--seeds" && i + 1 < args.size()) {
      char* end = nullptr;
      const long v = std::strtol(args[++i].c_str(), &end, 10);
      if (*end != '\0' || v < 1 || v > 100000) {
        io.err << "coalesce bench allocation: --seeds: expected a whole number in [1, 100000], got \""
               << args[i] << "\"\n";
        return kExitBadInput;
      }
      seeds = static_cast<int>(v);
    } else {
      io.err << "coalesce bench allocation: unknown argument '" << args[i] << "'\n";
      return kExitBadInput;
    }
  }
  if (quick && seeds == 100) seeds = 20;
  io.out << "coalesce bench allocation on " << MachineDescription() << ", one thread, CPU time\n";
  io.out << "methods:";
  for (const auto* m : allocation::Registry::Global().List()) io.out << " " << m->name;
  io.out << "\n";
  TargetSection(io.out);
  ScaleSection(io.out, quick);
  TimingSection(io.out, quick);
  RatioSection(io.out, seeds);
  ExplicitSection(io.out, quick);
  return kExitOk;
}

}  // namespace coalesce::cli
