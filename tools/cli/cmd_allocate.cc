// coalesce allocate PROBLEM [--method M] [--param key=value]... [--json]
//                           [--trace] [--list-methods] [--help]
#include <algorithm>
#include <cmath>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "allocation/explicit_form.h"
#include "allocation/method.h"
#include "behaviors/live/expectations.h"
#include "behaviors/live/params.h"
#include "behaviors/live/problem_loader.h"
#include "sim/json.h"
#include "tools/cli/app.h"

namespace coalesce::cli {
namespace {

using allocation::Tree;

constexpr const char* kUsage = R"(usage: coalesce allocate PROBLEM [--method M] [--param key=value]...
                         [--json] [--trace]
       coalesce allocate --list-methods
       coalesce allocate --help [--method M]

Forms coalitions for the robots and tasks of PROBLEM (YAML or JSON; the device,
plain and explicit forms of allocation/README.md).

Without --method: runs the file's allocation.method with allocation.params and
every (method, params) pair the file's `expect:` entries name, prints each
run's assignments, unassigned tasks, idle robots and statistics, then every
expectation with its measured value and PASS or FAIL.
With --method M: runs M only (with the file's params when M is the file's
method, and with the params of M's expectations) and checks M's expectations.

  --param key=value  override one method parameter (dotted keys nest: ftc.lambda=0.5)
  --json             one JSON object per run, one per line (JSON Lines); the
                     expectation verdicts then go to stderr
  --trace            include the method's trace (why candidates were kept or dropped)
  --list-methods     the registered methods with one line each
exit codes: 0 success, 1 an expectation failed, 2 bad input
)";

void WriteTree(sim::JsonWriter& w, const Tree& t) {
  switch (t.kind()) {
    case Tree::Kind::kNull: w.Null(); break;
    case Tree::Kind::kBool: w.Bool(t.AsBool()); break;
    case Tree::Kind::kNumber: w.Number(t.AsNumber()); break;
    case Tree::Kind::kString: w.String(t.AsString()); break;
    case Tree::Kind::kList:
      w.BeginArray();
      for (const Tree& i : t.AsList()) WriteTree(w, i);
      w.EndArray();
      break;
    case Tree::Kind::kMap:
      w.BeginObject();
      for (const auto& [k, v] : t.AsMap()) {
        w.Key(k);
        WriteTree(w, v);
      }
      w.EndObject();
      break;
  }
}

std::string TreeJson(const Tree& t) {
  sim::JsonWriter w;
  WriteTree(w, t);
  return w.str();
}

struct Run {
  std::string method;
  Tree params;
  allocation::Result result;
  double total_value = 0;
  std::string key;  // method + canonical params
};

std::string RunKey(const std::string& method, const Tree& params) {
  return method + " " + TreeJson(params);
}

// The explicit form shown through the common result type: robots and tasks
// by index; `shell` names them "0", "1", ...
allocation::Result ExplicitResult(const allocation::ExplicitProblem& ep,
                                  const allocation::ExplicitSolution& sol,
                                  allocation::Problem& shell) {
  shell.robots.clear();
  shell.tasks.clear();
  for (int i = 0; i < ep.n_agents; ++i) {
    allocation::Robot robot;
    robot.id = std::to_string(i);
    shell.robots.push_back(robot);
  }
  for (int t = 0; t < ep.n_tasks; ++t) {
    allocation::Task task;
    task.id = std::to_string(t);
    shell.tasks.push_back(task);
  }
  allocation::Result r;
  r.method = "optimal";
  std::uint32_t used = 0;
  for (int t = 0; t < ep.n_tasks; ++t) {
    const std::uint32_t c = sol.coalition[t];
    if (c == 0) {
      std::ostringstream os;
      if (ep.partition) {
        os << "empty coalition (adds values[0][" << t << "] = " << ep.values[0][t] << ")";
      } else {
        os << "no coalition adds value";
      }
      r.unassigned.push_back({t, os.str()});
      continue;
    }
    allocation::Assignment a;
    a.task = t;
    for (int i = 0; i < ep.n_agents; ++i) {
      if (c & (1u << i)) a.robots.push_back(i);
    }
    a.score = ep.values[c][t];
    a.score_name = "value";
    r.assignments.push_back(a);
    used |= c;
  }
  for (int i = 0; i < ep.n_agents; ++i) {
    if (!(used & (1u << i))) r.idle.push_back(i);
  }
  r.stats.evaluated = sol.states;
  r.stats.extra["dp_states"] = static_cast<double>(sol.states);
  r.stats.extra["proven_optimal"] = 1;
  return r;
}

std::string RobotIds(const allocation::Problem& p, const std::vector<int>& robots) {
  std::string s;
  for (int r : robots) s += (s.empty() ? "" : ", ") + p.robots[r].id;
  return s;
}

void PrintStats(std::ostream& os, const allocation::Stats& s) {
  os << "  stats: generated " << s.generated << ", evaluated " << s.evaluated << ", feasible "
     << s.feasible << ", executable " << s.executable << ", messages " << s.messages << " ("
     << s.message_bytes << " bytes)";
  for (const auto& [k, v] : s.extra) os << ", " << k << " " << v;
  os << "\n";
}

void PrintText(std::ostream& os, const allocation::Problem& p, const Run& run, bool trace) {
  os << "method " << run.method;
  if (!run.params.is_null()) os << " " << TreeJson(run.params);
  os << "\n";
  const allocation::Result& r = run.result;
  for (const auto& a : r.assignments) {
    os << "  " << p.tasks[a.task].id << " <- [" << RobotIds(p, a.robots) << "]  "
       << (a.score_name.empty() ? "score" : a.score_name) << " " << a.score;
    if (a.leader >= 0) os << "  leader " << p.robots[a.leader].id;
    if (!a.slots.empty()) {
      os << "  slots {";
      bool first = true;
      for (const auto& [slot, robot] : a.slots) {
        os << (first ? "" : ", ") << slot << ": " << p.robots[robot].id;
        first = false;
      }
      os << "}";
    }
    for (const auto& [k, v] : a.details) os << "  " << k << " " << v;
    os << "\n";
  }
  for (const auto& u : r.unassigned) {
    os << "  " << p.tasks[u.task].id << " unassigned: " << u.reason << "\n";
  }
  // A plan step is a precondition (IQ-ASyMTRe's information task) that a
  // waiting task needs before it can be assigned.
  for (const auto& step : r.plan) {
    os << "  plan " << step.id << " (" << step.type << ") by [" << RobotIds(p, step.robots) << "]";
    if (step.enables >= 0) os << " enables " << p.tasks[step.enables].id;
    os << "  score " << step.score << "\n";
  }
  if (!r.idle.empty()) os << "  idle: " << RobotIds(p, r.idle) << "\n";
  os << "  total value " << run.total_value << "\n";
  PrintStats(os, r.stats);
  if (trace) {
    for (const auto& e : r.trace) {
      os << "  trace " << e.step;
      if (e.task >= 0) os << "  task " << p.tasks[e.task].id;
      if (!e.robots.empty()) os << "  [" << RobotIds(p, e.robots) << "]";
      os << "  " << e.verdict << "  score " << e.score;
      if (!e.why.empty()) os << "  " << e.why;
      os << "\n";
    }
  }
}

void WriteRobotRef(sim::JsonWriter& w, const allocation::Problem& p, int r, bool by_index) {
  if (r < 0) {
    w.Null();
  } else if (by_index) {
    w.Int(r);
  } else {
    w.String(p.robots[r].id);
  }
}

void WriteTaskRef(sim::JsonWriter& w, const allocation::Problem& p, int t, bool by_index) {
  if (t < 0) {
    w.Null();
  } else if (by_index) {
    w.Int(t);
  } else {
    w.String(p.tasks[t].id);
  }
}

std::string RunJson(const allocation::Problem& p, const Run& run, bool by_index, bool trace) {
  const allocation::Result& r = run.result;
  sim::JsonWriter w;
  w.BeginObject();
  w.Key("method").String(run.method);
  w.Key("assignments").BeginArray();
  for (const auto& a : r.assignments) {
    w.BeginObject();
    w.Key("task");
    WriteTaskRef(w, p, a.task, by_index);
    w.Key("robots").BeginArray();
    for (int x : a.robots) WriteRobotRef(w, p, x, by_index);
    w.EndArray();
    w.Key("score").Number(a.score);
    w.Key("score_name").String(a.score_name);
    w.Key("leader");
    WriteRobotRef(w, p, a.leader, by_index);
    w.Key("slots").BeginObject();
    for (const auto& [slot, robot] : a.slots) {
      w.Key(slot);
      WriteRobotRef(w, p, robot, by_index);
    }
    w.EndObject();
    w.Key("details").BeginObject();
    for (const auto& [k, v] : a.details) w.Key(k).Number(v);
    w.EndObject();
    w.EndObject();
  }
  w.EndArray();
  w.Key("unassigned").BeginArray();
  for (const auto& u : r.unassigned) {
    w.BeginObject();
    w.Key("task");
    WriteTaskRef(w, p, u.task, by_index);
    w.Key("reason").String(u.reason);
    w.EndObject();
  }
  w.EndArray();
  w.Key("plan").BeginArray();
  for (const auto& step : r.plan) {
    w.BeginObject();
    w.Key("id").String(step.id);
    w.Key("type").String(step.type);
    w.Key("robots").BeginArray();
    for (int x : step.robots) WriteRobotRef(w, p, x, by_index);
    w.EndArray();
    w.Key("target");
    WriteRobotRef(w, p, step.target, by_index);
    w.Key("enables");
    WriteTaskRef(w, p, step.enables, by_index);
    w.Key("score").Number(step.score);
    w.Key("details").BeginObject();
    for (const auto& [k, v] : step.details) w.Key(k).Number(v);
    w.EndObject();
    w.EndObject();
  }
  w.EndArray();
  w.Key("idle").BeginArray();
  for (int x : r.idle) WriteRobotRef(w, p, x, by_index);
  w.EndArray();
  w.Key("total_value").Number(run.total_value);
  w.Key("stats").BeginObject();
  w.Key("generated").Int(r.stats.generated);
  w.Key("evaluated").Int(r.stats.evaluated);
  w.Key("feasible").Int(r.stats.feasible);
  w.Key("executable").Int(r.stats.executable);
  w.Key("messages").Int(r.stats.messages);
  w.Key("message_bytes").Int(r.stats.message_bytes);
  w.Key("extra").BeginObject();
  for (const auto& [k, v] : r.stats.extra) w.Key(k).Number(v);
  w.EndObject();
  w.EndObject();
  w.Key("trace").BeginArray();
  if (trace) {
    for (const auto& e : r.trace) {
      w.BeginObject();
      w.Key("step").String(e.step);
      w.Key("task");
      WriteTaskRef(w, p, e.task, by_index);
      w.Key("robots").BeginArray();
      for (int x : e.robots) WriteRobotRef(w, p, x, by_index);
      w.EndArray();
      w.Key("verdict").String(e.verdict);
      w.Key("why").String(e.why);
      w.Key("score").Number(e.score);
      w.EndObject();
    }
  }
  w.EndArray();
  w.EndObject();
  return w.str();
}

int ListMethods(Io& io) {
  for (const allocation::MethodInfo* m : allocation::Registry::Global().List()) {
    io.out << m->name << "  " << m->help << "\n";
  }
  return kExitOk;
}

int MethodHelp(Io& io, const std::string& name) {
  const allocation::MethodInfo* m = allocation::Registry::Global().Find(name);
  if (m == nullptr) throw live::UsageError("--method: no method '" + name + "' (see --list-methods)");
  io.out << m->name << ": " << m->help << "\nparameters:\n";
  if (m->params.empty()) io.out << "  (none)\n";
  for (const auto& p : m->params) {
    io.out << "  " << p.name << " (" << p.type << ", default " << p.default_value << ", "
           << p.range << ")  " << p.help << "\n";
  }
  return kExitOk;
}

int Allocate(const std::vector<std::string>& args, Io& io) {
  std::string file, method;
  std::vector<std::string> param_args;
  bool json = false, trace = false, help = false, list = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw live::UsageError(a + ": expected a value, got nothing");
      return args[++i];
    };
    if (a == "--method") {
      method = value();
    } else if (a == "--param") {
      param_args.push_back(value());
    } else if (a == "--json") {
      json = true;
    } else if (a == "--trace") {
      trace = true;
    } else if (a == "--list-methods") {
      list = true;
    } else if (a == "--help" || a == "-h") {
      help = true;
    } else if (!a.empty() && a[0] == '-') {
      throw live::UsageError("unknown flag '" + a + "'; see 'coalesce allocate --help'");
    } else if (file.empty()) {
      file = a;
    } else {
      throw live::UsageError("one problem file only, got '" + file + "' and '" + a + "'");
    }
  }
  if (help) {
    if (!method.empty()) return MethodHelp(io, method);
    io.out << kUsage;
    return kExitOk;
  }
  if (list) return ListMethods(io);
  if (file.empty()) throw live::UsageError("expected a problem file; see 'coalesce allocate --help'");
  if (!method.empty() && allocation::Registry::Global().Find(method) == nullptr) {
    std::string names;
    for (const auto* m : allocation::Registry::Global().List()) {
      names += (names.empty() ? "" : ", ") + m->name;
    }
    throw live::UsageError("--method: expected one of {" + names + "}, got \"" + method + "\"");
  }

  live::ProblemFile pf = live::LoadProblemFile(file);
  // The runs: the file's (or --method's) base run first, then each
  // (method, params) pair the expectations name.
  std::vector<Run> runs;
  const auto add_run = [&runs](const std::string& m, const Tree& params) {
    const std::string key = RunKey(m, params);
    for (const Run& r : runs) {
      if (r.key == key) return;
    }
    Run run;
    run.method = m;
    run.params = params;
    run.key = key;
    runs.push_back(std::move(run));
  };
  const std::string base = method.empty() ? pf.method : method;
  if (base.empty()) {
    throw pf.doc->ErrorAt("allocation.method", "a method name (or --method M)", "nothing");
  }
  if (pf.is_explicit && base != "optimal") {
    throw live::UsageError("--method: expected optimal (the only method of the explicit form), got \"" +
                     base + "\"");
  }
  Tree base_params = base == pf.method ? pf.params : Tree();
  for (const std::string& p : param_args) live::SetParam(base_params, p);
  add_run(base, base_params);
  // An expectation's run: its method (or the file's), its params (or the
  // file's when it runs the file's method).
  std::vector<int> expectation_run(pf.expectations.size(), -1);
  for (size_t i = 0; i < pf.expectations.size(); ++i) {
    const live::AllocationExpectation& e = pf.expectations[i];
    const std::string m = e.method.empty() ? pf.method : e.method;
    if (!method.empty() && m != method) continue;
    Tree params = !e.params.is_null() ? e.params : (m == base ? base_params : Tree());
    add_run(m, params);
    const std::string key = RunKey(m, params);
    for (size_t r = 0; r < runs.size(); ++r) {
      if (runs[r].key == key) expectation_run[i] = static_cast<int>(r);
    }
  }

  allocation::Problem shell;
  const allocation::Problem* problem = &pf.problem;
  for (Run& run : runs) {
    if (pf.is_explicit) {
      allocation::ExplicitSolution sol;
      try {
        sol = allocation::SolveExplicit(pf.explicit_problem);
      } catch (const std::invalid_argument& e) {
        throw pf.doc->ErrorAt("values", "a well-formed explicit problem", e.what());
      }
      run.result = ExplicitResult(pf.explicit_problem, sol, shell);
      run.total_value = sol.value;
      problem = &shell;
      continue;
    }
    try {
      run.result = allocation::RunMethod(run.method, pf.problem, run.params);
    } catch (const allocation::InputError& e) {
      if (e.path().rfind("--param", 0) == 0) {
        throw live::UsageError(e.path() + ": expected " + e.expected() + ", got " + e.got());
      }
      if (e.path().empty()) throw live::UsageError(run.method + ": " + e.what());
      throw pf.doc->ErrorAt(e.path(), e.expected(), e.got());
    }
    run.total_value = allocation::TotalValue(pf.problem, run.result);
  }

  for (const Run& run : runs) {
    if (json) {
      io.out << RunJson(*problem, run, pf.is_explicit, trace) << "\n";
    } else {
      PrintText(io.out, *problem, run, trace);
    }
  }
  std::ostream& verdicts = json ? io.err : io.out;
  bool all_pass = true;
  int checked = 0;
  for (size_t i = 0; i < pf.expectations.size(); ++i) {
    if (expectation_run[i] < 0) continue;
    const Run& run = runs[expectation_run[i]];
    live::MeasuredAllocation measured{problem, &run.result, run.total_value};
    const live::ExpectationOutcome o = live::EvaluateExpectation(pf.expectations[i].check, measured);
    all_pass = all_pass && o.pass;
    ++checked;
    const sim::Mark& mk = pf.expectations[i].mark;
    verdicts << (o.pass ? "PASS" : "FAIL") << "  " << mk.file << ":" << mk.line << "  ["
             << run.method << "] expected " << o.expected << "; measured " << o.measured << "\n";
  }
  if (checked > 0) {
    verdicts << (all_pass ? "all " + std::to_string(checked) + " expectation(s) passed"
                          : "some expectations FAILED")
             << "\n";
  }
  return all_pass ? kExitOk : kExitExpectFailed;
}

}  // namespace

int AllocateCommand(const std::vector<std::string>& args, Io& io) {
  try {
    return Allocate(args, io);
  } catch (const live::UsageError& e) {
    io.err << "coalesce allocate: " << e.what() << "\n";
    return kExitBadInput;
  }
}

}  // namespace coalesce::cli
