// Collecting a sweep: every run's exit-status file (trusted over any
// scheduler's report), summary.json and events.jsonl become rows of
// results.csv; the rows of a cell become its line in summary.csv and
// summary.md; pairs of cells on the same scenario, faults and seeds become
// paired tests in comparisons.csv.
//
// Reproducible columns first, measured wall times last (prefix wall_), so a
// sweep's results compare byte for byte with another sweep's after cutting
// the wall_ columns: the order of rows is the plan's, never completion order.
#include <sys/utsname.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <set>
#include <sstream>

#include "allocation/method.h"
#include "behaviors/live/problem_loader.h"
#include "tools/sweep/sweep.h"

#ifndef COALESCE_SOURCE_DIR
#define COALESCE_SOURCE_DIR ""
#endif

namespace coalesce::sweep {
namespace {

namespace fs = std::filesystem;

struct TaskRow {
  std::string id, type, outcome, reason, coalition;
  double announced = -1, allocated = -1, started = -1, finished = -1;
  int coalition_size = 0, rounds = 0, repairs = 0, faults = 0;
  double value = NAN;  // the task's declared value (NAN: a plan step)
  int messages = -1;   // -1: the run did not report them
  // The last round that offered it (coalesce run --reference-optimal): the
  // method's and the optimum's total value; NAN when not computed (the note says why).
  double round_value = NAN, round_optimal = NAN;
  std::string optimal_note;
};

struct RunRow {
  const RunSpec* spec = nullptr;
  RunStatus status;
  std::string run_status;
  bool has_summary = false;
  std::vector<TaskRow> tasks;
  double distance = NAN, makespan = NAN, run_value = NAN, optimal_value = NAN;
  int faults_injected = 0, faults_detected = 0, succeeded = 0;
  double wall_run = NAN, wall_allocation = NAN;
};

std::string RunStatusName(const RunStatus& s) {
  if (!s.present) return "missing";
  if (s.timed_out) return "timeout";
  if (s.signal != 0) return "crashed (signal " + std::to_string(s.signal) + ")";
  switch (s.exit_code) {
    case 0: return "ok";
    case 1: return "expectations_failed";
    case 2: return "bad_input";
    case 3: return "run_failed";
    default: return "exit " + std::to_string(s.exit_code);
  }
}

std::string Num(double v) { return std::isnan(v) ? "" : FormatDouble(v); }
std::string Time(double v) { return v < 0 || std::isnan(v) ? "" : FormatDouble(v); }

// Task values from the scenario the run read (a plan step's value is none).
std::map<std::string, double> TaskValues(const std::string& scenario_file) {
  std::map<std::string, double> values;
  try {
    const YAML::Node doc = YAML::LoadFile(scenario_file);
    if (doc["tasks"] && doc["tasks"].IsSequence()) {
      for (const YAML::Node& t : doc["tasks"]) {
        values[t["id"].as<std::string>()] = t["value"] ? t["value"].as<double>() : 0.0;
      }
    }
  } catch (const std::exception&) {
  }
  return values;
}

// The optimum's total value of the scenario's problem at the start (every
// task, the start poses): the first round's instance. Blank beyond 60
// robots or when the exact method gives up (the node limit).
double OptimalValue(const std::string& scenario_file) {
  try {
    const live::ProblemFile pf = live::LoadProblemFile(scenario_file);
    if (pf.problem.tasks.empty()) return NAN;
    const allocation::Result r = allocation::RunMethod("optimal", pf.problem, allocation::Tree());
    // Past the node limit, the best found is the optimum only when it serves
    // every task (the bound); otherwise it is no reference.
    double all = 0;
    for (const allocation::Task& t : pf.problem.tasks) all += t.value;
    const double found = allocation::TotalValue(pf.problem, r);
    const auto hit = r.stats.extra.find("node_limit_hit");
    return hit != r.stats.extra.end() && hit->second != 0 && found < all - 1e-9 ? NAN : found;
  } catch (const std::exception&) {
    return NAN;
  }
}

// What one collection parses or computes once per scenario file or start
// problem instead of once per run.
struct Caches {
  std::map<std::string, std::map<std::string, double>> values_by_file;
};

// summary.json's per-round reference (-1: none) into the row's NAN
// convention; `reference`: the run was asked for it (--reference-optimal).
void ReadRoundReference(const YAML::Node& t, bool reference, TaskRow& tr) {
  if (!reference || !t["round_value"]) return;
  const double value = t["round_value"].as<double>(), optimal = t["round_optimal"].as<double>();
  if (value >= 0) tr.round_value = value;
  if (optimal >= 0) tr.round_optimal = optimal;
  tr.optimal_note = t["optimal_note"].as<std::string>();
  if (value < 0 && tr.optimal_note.empty()) tr.optimal_note = "no allocation round offered it";
}

void ReadRun(const Plan& plan, const CollectPrep& prep, RunRow& row, Caches& caches) {
  const RunSpec& r = *row.spec;
  row.status = ReadStatus(StatusFile(plan, r));
  if (row.status.present && row.status.hash != r.hash) row.status.present = false;  // another plan's
  row.run_status = RunStatusName(row.status);
  if (row.status.present) row.wall_run = row.status.wall_seconds;
  const std::string dir = RunDir(plan, r);
  if (!row.status.present || !fs::exists(dir + "/summary.json")) return;
  YAML::Node s;
  try {
    s = YAML::LoadFile(dir + "/summary.json");  // JSON is YAML
  } catch (const std::exception&) {
    return;
  }
  row.has_summary = true;
  // Parsed once per scenario file: runs of a file share it.
  auto& values_by_file = caches.values_by_file;
  if (!values_by_file.count(r.scenario_file)) values_by_file[r.scenario_file] = TaskValues(r.scenario_file);
  const std::map<std::string, double>& values = values_by_file[r.scenario_file];
  // task_started is in the event log only; the first start is the one
  // reported (a repaired task restarts).
  // A task no round could allocate has no reason in summary.json; the
  // method's last word on it (task_unassigned) says why, which is what a
  // comparison of methods needs to show.
  std::map<std::string, double> started;
  std::map<std::string, std::string> unassigned;
  std::ifstream events(dir + "/events.jsonl");
  for (std::string line; std::getline(events, line);) {
    const bool is_start = line.find("\"task_started\"") != std::string::npos;
    const bool is_unassigned = line.find("\"task_unassigned\"") != std::string::npos;
    if (!is_start && !is_unassigned) continue;
    const YAML::Node e = YAML::Load(line);
    const std::string task = e["task"].as<std::string>();
    if (is_start && !started.count(task)) started[task] = e["t"].as<double>();
    if (is_unassigned && e["reason"]) unassigned[task] = e["reason"].as<std::string>();
  }
  const bool reference = std::find(r.args.begin(), r.args.end(), "--reference-optimal") != r.args.end();
  row.distance = 0;
  for (const YAML::Node& robot : s["robots"]) row.distance += robot["distance"].as<double>();
  bool all_done = true;
  double last = 0;
  row.run_value = 0;
  if (s["tasks"]) {
    for (const YAML::Node& t : s["tasks"]) {
      TaskRow tr;
      tr.id = t["id"].as<std::string>();
      tr.type = t["type"].as<std::string>();
      tr.outcome = t["outcome"].as<std::string>();
      tr.reason = t["reason"].as<std::string>();
      for (const YAML::Node& m : t["coalition"]) tr.coalition += (tr.coalition.empty() ? "" : " ") + m.as<std::string>();
      tr.coalition_size = static_cast<int>(t["coalition"].size());
      tr.announced = t["announced_at"].as<double>();
      tr.allocated = t["allocated_at"].as<double>();
      tr.finished = t["finished_at"].as<double>();
      tr.rounds = t["rounds"].as<int>();
      tr.repairs = t["repairs"].as<int>();
      tr.faults = t["faults"].as<int>();
      if (t["messages"]) tr.messages = t["messages"].as<int>();
      ReadRoundReference(t, reference, tr);
      if (started.count(tr.id)) tr.started = started[tr.id];
      if (tr.reason.empty() && tr.allocated < 0 && unassigned.count(tr.id)) {
        tr.reason = "unassigned: " + unassigned[tr.id];
      }
      if (auto it = values.find(tr.id); it != values.end()) tr.value = it->second;
      if (tr.outcome == "succeeded") {
        ++row.succeeded;
        if (!std::isnan(tr.value)) row.run_value += tr.value;
        last = std::max(last, tr.finished);
      } else if (tr.value == tr.value) {
        all_done = false;  // a file task that did not succeed; plan steps do not count
      }
      row.tasks.push_back(tr);
    }
  }
  // Makespan: when the last task succeeded, for runs where every task did.
  row.makespan = all_done && !row.tasks.empty() ? last : NAN;
  if (s["task_counts"]) {
    row.faults_injected = s["task_counts"]["faults_injected"].as<int>();
    row.faults_detected = s["task_counts"]["faults_detected"].as<int>();
  }
  if (s["timing"] && s["timing"]["phases"]) row.wall_allocation = s["timing"]["phases"]["allocation"].as<double>();
  if (auto it = prep.optimal_by_file.find(r.scenario_file); it != prep.optimal_by_file.end()) {
    row.optimal_value = it->second;
  }
}

const char* kResultColumns =
    "cell,scenario,team_size,method,params,faults,seed,run,run_status,exit_code,task,task_type,outcome,reason,"
    "announced_at,allocated_at,allocation_delay,started_at,finished_at,completion_time,coalition_size,"
    "coalition,rounds,repairs,task_faults,value,run_tasks,run_succeeded,run_value,optimal_value_start,"
    "round_value,optimal_value_round,optimal_note,"
    "makespan,distance,faults_injected,faults_detected,messages,wall_run_seconds,wall_allocation_seconds";

std::string RunPrefix(const RunRow& row) {
  const RunSpec& r = *row.spec;
  std::ostringstream os;
  os << r.cell << "," << CsvField(r.scenario) << "," << r.team_size << "," << r.method << "," << CsvField(r.params)
     << "," << CsvField(r.faults) << "," << r.seed << "," << r.id << "," << CsvField(row.run_status) << ","
     << (row.status.present && row.status.exit_code >= 0 ? std::to_string(row.status.exit_code) : "");
  return os.str();
}

// The run's columns around the task's own `t` (null: a row without a task).
std::string RunSuffix(const RunRow& row, const TaskRow* t) {
  std::ostringstream os;
  os << (row.has_summary ? std::to_string(row.tasks.size()) : "") << ","
     << (row.has_summary ? std::to_string(row.succeeded) : "") << "," << Num(row.run_value) << ","
     << Num(row.optimal_value) << ",";
  if (t) {
    os << Num(t->round_value) << "," << Num(t->round_optimal) << "," << CsvField(t->optimal_note) << ",";
  } else {
    os << ",,,";
  }
  os << Num(row.makespan) << "," << Num(row.distance) << ","
     << (row.has_summary ? std::to_string(row.faults_injected) : "") << ","
     << (row.has_summary ? std::to_string(row.faults_detected) : "") << ","
     << (t && t->messages >= 0 ? std::to_string(t->messages) : "") << "," << Num(row.wall_run) << ","
     << Num(row.wall_allocation);
  return os.str();
}

struct Stat {
  double median = NAN, q1 = NAN, q3 = NAN;
};
Stat Describe(const std::vector<double>& v) {
  if (v.empty()) return {};
  return {Quantile(v, 0.5), Quantile(v, 0.25), Quantile(v, 0.75)};
}
std::string StatCsv(const Stat& s) { return Num(s.median) + "," + Num(s.q1) + "," + Num(s.q3); }
std::string StatMd(const Stat& s, int precision = 2) {
  if (std::isnan(s.median)) return "-";
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.*f [%.*f, %.*f]", precision, s.median, precision, s.q1, precision, s.q3);
  return buf;
}

struct CellSummary {
  const RunSpec* first = nullptr;
  int runs = 0, runs_done = 0, runs_all = 0, tasks = 0, tasks_ok = 0;
  std::vector<double> completion, makespan, distance, value, wall_alloc;
  std::vector<double> messages;   // per started task
  std::vector<double> round_gap;  // per task: round_value - optimal_value_round (<= 0)
  double optimal = NAN;
  std::map<std::string, int> status_counts;
};

std::string Shell(const std::string& cmd) {
  std::string out;
  if (FILE* p = popen(cmd.c_str(), "r")) {
    char buf[256];
    while (fgets(buf, sizeof buf, p)) out += buf;
    pclose(p);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

std::string JsonString(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      q += '\\';
      q += c;
    } else if (c == '\n') {
      q += "\\n";
    } else if (static_cast<unsigned char>(c) < 0x20) {
      q += ' ';
    } else {
      q += c;
    }
  }
  return q + "\"";
}

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

// The file's first "model name" line, without the key.
std::string CpuName() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("model name", 0) != 0) continue;
    std::string cpu = line.substr(line.find(':') + 1);
    while (!cpu.empty() && cpu.front() == ' ') cpu.erase(0, 1);
    return cpu;
  }
  return "";
}

}  // namespace

CollectPrep PrepareCollect(const Plan& plan) {
  CollectPrep prep;
  // The exact search costs about half a second at 40 robots: once per
  // distinct start problem, not per run. The key is the scenario text
  // without what does not change the start problem (seed, duration, faults),
  // so a file's runs share one, and each generated layout has its own.
  std::map<std::string, double> optimal_by_key;
  for (const RunSpec& r : plan.runs) {
    if (r.team_size > 60 || prep.optimal_by_file.count(r.scenario_file)) continue;
    std::string key;
    try {
      YAML::Node doc = YAML::LoadFile(r.scenario_file);
      for (const char* k : {"seed", "duration", "faults"}) doc.remove(k);
      YAML::Emitter e;
      e << doc;
      key = e.c_str();
    } catch (const std::exception&) {
      continue;
    }
    if (!optimal_by_key.count(key)) optimal_by_key[key] = OptimalValue(r.scenario_file);
    prep.optimal_by_file[r.scenario_file] = optimal_by_key[key];
  }
  const std::string source = COALESCE_SOURCE_DIR;
  if (!source.empty()) {
    prep.commit = Shell("git -C '" + source + "' rev-parse HEAD 2>/dev/null");
    prep.dirty = !Shell("git -C '" + source + "' status --porcelain --untracked-files=no 2>/dev/null").empty();
  }
  prep.cpu = CpuName();
  return prep;
}

int Collect(const Plan& plan, double sweep_wall, cli::Io& io) { return Collect(plan, sweep_wall, PrepareCollect(plan), io); }

int Collect(const Plan& plan, double sweep_wall, const CollectPrep& prep, cli::Io& io) {
  std::vector<RunRow> rows(plan.runs.size());
  Caches caches;
  int missing = 0;
  double first_start = INFINITY, last_end = 0;
  for (size_t i = 0; i < plan.runs.size(); ++i) {
    rows[i].spec = &plan.runs[i];
    ReadRun(plan, prep, rows[i], caches);
    if (!rows[i].status.present) ++missing;
    if (rows[i].status.present) {
      first_start = std::min(first_start, rows[i].status.started_at);
      last_end = std::max(last_end, rows[i].status.started_at + rows[i].status.wall_seconds);
    }
  }

  // results.csv: one row per run and task; a run without tasks (a crash, a
  // timeout, a scenario without tasks) is one row with its status.
  std::ostringstream csv;
  csv << kResultColumns << "\n";
  for (const RunRow& row : rows) {
    if (row.tasks.empty()) {
      csv << RunPrefix(row) << ",,,,,,,,,,,,,,,,," << RunSuffix(row, nullptr) << "\n";
      continue;
    }
    for (const TaskRow& t : row.tasks) {
      const bool ok = t.outcome == "succeeded";
      csv << RunPrefix(row) << "," << CsvField(t.id) << "," << t.type << "," << t.outcome << "," << CsvField(t.reason)
          << "," << Time(t.announced) << "," << Time(t.allocated) << ","
          << (t.allocated >= 0 ? Num(t.allocated - t.announced) : "") << "," << Time(t.started) << ","
          << Time(t.finished) << "," << (ok ? Num(t.finished - t.announced) : "") << "," << t.coalition_size << ","
          << CsvField(t.coalition) << "," << t.rounds << "," << t.repairs << "," << t.faults << "," << Num(t.value)
          << "," << RunSuffix(row, &t) << "\n";
    }
  }
  WriteFileAtomic(plan.out + "/results.csv", csv.str());

  // Per cell.
  std::map<int, CellSummary> cells;
  for (const RunRow& row : rows) {
    CellSummary& c = cells[row.spec->cell];
    if (c.first == nullptr) c.first = row.spec;
    ++c.runs;
    ++c.status_counts[row.run_status];
    if (!row.has_summary) {
      // A run that left no record: its file tasks count as not succeeded.
      continue;
    }
    ++c.runs_done;
    bool all = true;
    for (const TaskRow& t : row.tasks) {
      if (std::isnan(t.value)) continue;  // plan steps are means, not tasks of the file
      ++c.tasks;
      if (t.messages >= 0 && t.started >= 0) c.messages.push_back(t.messages);
      if (!std::isnan(t.round_value) && !std::isnan(t.round_optimal)) c.round_gap.push_back(t.round_value - t.round_optimal);
      if (t.outcome == "succeeded") {
        ++c.tasks_ok;
        c.completion.push_back(t.finished - t.announced);
      } else {
        all = false;
      }
    }
    if (all) ++c.runs_all;
    if (!std::isnan(row.makespan)) c.makespan.push_back(row.makespan);
    c.distance.push_back(row.distance);
    c.value.push_back(row.run_value);
    if (!std::isnan(row.wall_allocation)) c.wall_alloc.push_back(row.wall_allocation);
    c.optimal = row.optimal_value;
  }
  // Runs without a record still count in the run success rate's n: a
  // crash is a failure of the method's run, not a missing data point.
  std::ostringstream sc;
  sc << "cell,scenario,team_size,method,params,faults,runs,runs_with_record,runs_all_succeeded,run_success,"
        "run_success_lo,run_success_hi,tasks,tasks_succeeded,task_success,task_success_lo,task_success_hi,"
        "completion_median,completion_q1,completion_q3,makespan_median,makespan_q1,makespan_q3,distance_median,"
        "distance_q1,distance_q3,value_median,value_q1,value_q3,optimal_value_start,statuses,"
        "wall_allocation_median,wall_allocation_q1,wall_allocation_q3,messages_median,messages_q1,messages_q3,"
        "round_gap_median,round_gap_min,round_gap_tasks\n";
  std::ostringstream md;
  md << "# " << plan.experiment.name << "\n\n";
  md << plan.runs.size() << " runs in " << cells.size() << " cells (experiment hash " << plan.hash
     << "). Success: share with a 95 % Wilson interval; other columns: median [IQR]. Completion time: "
        "announcement to success of each succeeded task [s, simulated]; makespan: the last success of a run "
        "whose every task succeeded [s]; distance: driven by the whole team [m]; allocation: wall time in "
        "allocation rounds per run [s, measured, not reproducible].\n\n";
  const std::vector<std::string>& m = plan.experiment.measures;
  auto has = [&](const std::string& name) { return std::find(m.begin(), m.end(), name) != m.end(); };
  md << "| scenario | robots | method | faults | runs | runs all tasks ok |";
  if (has("success")) md << " task success |";
  if (has("completion_time")) md << " completion [s] |";
  if (has("makespan")) md << " makespan [s] |";
  if (has("distance")) md << " distance [m] |";
  if (has("value")) md << " value (optimum) |";
  if (has("allocation_time")) md << " allocation [s wall] |";
  if (has("messages")) md << " messages per task |";
  if (has("round_optimum")) md << " round value - optimum (tasks) |";
  md << " not ok |\n|---|---|---|---|---|---|";
  for (const char* k : {"success", "completion_time", "makespan", "distance", "value", "allocation_time", "messages",
                        "round_optimum"}) {
    if (has(k)) md << "---|";
  }
  md << "---|\n";
  for (const auto& [id, c] : cells) {
    const RunSpec& r = *c.first;
    const Interval run_ci = Wilson(c.runs_all, c.runs);
    const Interval task_ci = Wilson(c.tasks_ok, c.tasks);
    std::string statuses;
    for (const auto& [k, n] : c.status_counts) statuses += (statuses.empty() ? "" : ";") + k + "=" + std::to_string(n);
    sc << id << "," << CsvField(r.scenario) << "," << r.team_size << "," << r.method << "," << CsvField(r.params) << ","
       << CsvField(r.faults) << "," << c.runs << "," << c.runs_done << "," << c.runs_all << ","
       << Num(c.runs ? static_cast<double>(c.runs_all) / c.runs : NAN) << "," << Num(run_ci.lo) << "," << Num(run_ci.hi)
       << "," << c.tasks << "," << c.tasks_ok << "," << Num(c.tasks ? static_cast<double>(c.tasks_ok) / c.tasks : NAN)
       << "," << Num(task_ci.lo) << "," << Num(task_ci.hi) << "," << StatCsv(Describe(c.completion)) << ","
       << StatCsv(Describe(c.makespan)) << "," << StatCsv(Describe(c.distance)) << "," << StatCsv(Describe(c.value))
       << "," << Num(c.optimal) << "," << CsvField(statuses) << "," << StatCsv(Describe(c.wall_alloc)) << ","
       << StatCsv(Describe(c.messages)) << "," << Num(Describe(c.round_gap).median) << ","
       << Num(c.round_gap.empty() ? NAN : *std::min_element(c.round_gap.begin(), c.round_gap.end())) << ","
       << c.round_gap.size() << "\n";
    char buf[128];
    md << "| " << r.scenario << " | " << r.team_size << " | " << r.method << (r.params.empty() ? "" : " " + r.params)
       << " | " << r.faults << " | " << c.runs << " | " << c.runs_all << " |";
    if (has("success")) {
      std::snprintf(buf, sizeof buf, " %d/%d = %.2f [%.2f, %.2f] |", c.tasks_ok, c.tasks,
                    c.tasks ? static_cast<double>(c.tasks_ok) / c.tasks : 0.0, task_ci.lo, task_ci.hi);
      md << buf;
    }
    if (has("completion_time")) md << " " << StatMd(Describe(c.completion), 1) << " |";
    if (has("makespan")) md << " " << StatMd(Describe(c.makespan), 1) << " |";
    if (has("distance")) md << " " << StatMd(Describe(c.distance), 1) << " |";
    if (has("value")) md << " " << StatMd(Describe(c.value), 0) << (std::isnan(c.optimal) ? "" : " (" + Num(c.optimal) + ")") << " |";
    if (has("allocation_time")) md << " " << StatMd(Describe(c.wall_alloc), 3) << " |";
    if (has("messages")) md << " " << StatMd(Describe(c.messages), 0) << " |";
    if (has("round_optimum")) {
      md << " " << StatMd(Describe(c.round_gap), 0) << " (" << c.round_gap.size() << ") |";
    }
    // The counts by reference, not `[&c]`: clang 14 (tools/fuzz) cannot
    // capture a structured binding.
    auto count = [&counts = c.status_counts](const std::string& k) {
      const auto it = counts.find(k);
      return it == counts.end() ? 0 : it->second;
    };
    const int not_ok = c.runs - count("ok") - count("expectations_failed");
    md << " " << (not_ok > 0 ? std::to_string(not_ok) + " (" + statuses + ")" : "0") << " |\n";
  }
  WriteFileAtomic(plan.out + "/summary.csv", sc.str());

  // Paired comparisons: cells of the same scenario and fault setting, on the
  // same (seed, task) pairs. McNemar on success, Wilcoxon signed-rank on the
  // completion times of pairs where both succeeded.
  std::ostringstream cmp;
  cmp << "scenario,faults,cell_a,method_a,params_a,cell_b,method_b,params_b,pairs,a_only,b_only,mcnemar_p,"
         "both_succeeded,median_completion_difference,wilcoxon_p\n";
  md << "\n## Paired comparisons\n\nSame scenario, fault setting, seed and task. McNemar (exact) on success: "
        "pairs where only A / only B succeeded; Wilcoxon signed-rank on completion time where both succeeded "
        "(difference A - B, s).\n\n| scenario | faults | A | B | pairs | only A | only B | McNemar p | both | "
        "median A-B [s] | Wilcoxon p |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  using Key = std::pair<std::uint64_t, std::string>;  // (seed, task)
  std::map<int, std::map<Key, const TaskRow*>> by_cell;
  std::map<int, std::map<std::uint64_t, bool>> recorded;  // cell -> seed -> has a record
  for (const RunRow& row : rows) {
    recorded[row.spec->cell][row.spec->seed] = row.has_summary;
    for (const TaskRow& t : row.tasks) {
      if (!std::isnan(t.value)) by_cell[row.spec->cell][{row.spec->seed, t.id}] = &t;
    }
  }
  std::vector<int> ids;
  for (const auto& [id, c] : cells) ids.push_back(id);
  for (size_t i = 0; i < ids.size(); ++i) {
    for (size_t j = i + 1; j < ids.size(); ++j) {
      const RunSpec& a = *cells[ids[i]].first;
      const RunSpec& b = *cells[ids[j]].first;
      if (a.scenario != b.scenario || a.faults != b.faults) continue;
      // The union of (seed, task) pairs either side recorded: a task of a
      // crashed run counts as not succeeded, paired with the other side's.
      std::set<Key> keys;
      for (const auto& [k, t] : by_cell[ids[i]]) keys.insert(k);
      for (const auto& [k, t] : by_cell[ids[j]]) keys.insert(k);
      int pairs = 0, a_only = 0, b_only = 0;
      std::vector<double> diffs;
      for (const Key& k : keys) {
        if (!recorded[ids[i]].count(k.first) || !recorded[ids[j]].count(k.first)) continue;
        const auto ta = by_cell[ids[i]].find(k), tb = by_cell[ids[j]].find(k);
        const bool sa = ta != by_cell[ids[i]].end() && ta->second->outcome == "succeeded";
        const bool sb = tb != by_cell[ids[j]].end() && tb->second->outcome == "succeeded";
        ++pairs;
        if (sa && !sb) ++a_only;
        if (sb && !sa) ++b_only;
        if (sa && sb) {
          diffs.push_back((ta->second->finished - ta->second->announced) - (tb->second->finished - tb->second->announced));
        }
      }
      const double pm = McNemarP(a_only, b_only);
      const double pw = WilcoxonP(diffs);
      const double med = diffs.empty() ? NAN : Quantile(diffs, 0.5);
      cmp << CsvField(a.scenario) << "," << CsvField(a.faults) << "," << ids[i] << "," << a.method << ","
          << CsvField(a.params) << "," << ids[j] << "," << b.method << "," << CsvField(b.params) << "," << pairs << ","
          << a_only << "," << b_only << "," << Num(pm) << "," << diffs.size() << "," << Num(med) << ","
          << (diffs.empty() ? "" : Num(pw)) << "\n";
      char buf[200];
      std::snprintf(buf, sizeof buf, " %d | %d | %d | %.3g | %zu | %s | %s |\n", pairs, a_only, b_only, pm,
                    diffs.size(), diffs.empty() ? "-" : FormatDouble(std::round(med * 100) / 100).c_str(),
                    diffs.empty() ? "-" : FormatDouble(std::round(pw * 1000) / 1000).c_str());
      md << "| " << a.scenario << " | " << a.faults << " | " << a.method << (a.params.empty() ? "" : " " + a.params)
         << " | " << b.method << (b.params.empty() ? "" : " " + b.params) << " |" << buf;
    }
  }
  WriteFileAtomic(plan.out + "/comparisons.csv", cmp.str());

  // Provenance: what ran, where, from which source, how long.
  if (sweep_wall <= 0 && last_end > 0) sweep_wall = last_end - first_start;
  struct utsname u {};
  uname(&u);
  const std::string& commit = prep.commit;
  const bool dirty = prep.dirty;
  const std::string& cpu = prep.cpu;
  std::ostringstream prov;
  prov << "{\n  \"experiment\": " << JsonString(plan.experiment.name) << ",\n  \"experiment_file\": "
       << JsonString(plan.experiment.file) << ",\n  \"experiment_copy\": \"experiment.yaml\",\n  \"experiment_hash\": "
       << JsonString(plan.hash) << ",\n  \"commit\": " << JsonString(commit) << ",\n  \"source_modified\": "
       << (dirty ? "true" : "false") << ",\n  \"version\": " << JsonString(Version()) << ",\n  \"machine\": {\"host\": "
       << JsonString(u.nodename) << ", \"system\": " << JsonString(std::string(u.sysname) + " " + u.release + " " + u.machine)
       << ", \"cpu\": " << JsonString(cpu) << ", \"cores\": " << sysconf(_SC_NPROCESSORS_ONLN) << "},\n  \"runs\": "
       << plan.runs.size() << ",\n  \"runs_missing\": " << missing << ",\n  \"sweep_wall_seconds\": " << Num(sweep_wall)
       << ",\n  \"collected_at\": " << JsonString(UtcNow()) << "\n}\n";
  WriteFileAtomic(plan.out + "/provenance.json", prov.str());

  md << "\n## Provenance\n\nExperiment file: `" << plan.experiment.file << "` (copy: experiment.yaml); "
     << Version() << "; commit " << (commit.empty() ? "unknown" : commit) << (dirty ? " (modified)" : "")
     << "; machine " << u.nodename << " (" << cpu << ", " << sysconf(_SC_NPROCESSORS_ONLN) << " cores); sweep wall time "
     << (std::isnan(sweep_wall) ? std::string("?") : FormatDouble(std::round(sweep_wall * 10) / 10)) << " s.\n";
  WriteFileAtomic(plan.out + "/summary.md", md.str());
  io.out << "coalesce sweep: collected " << plan.runs.size() - missing << "/" << plan.runs.size() << " runs into "
         << plan.out << "/ (results.csv, summary.csv, summary.md, comparisons.csv, provenance.json)\n";
  return missing;
}

}  // namespace coalesce::sweep
