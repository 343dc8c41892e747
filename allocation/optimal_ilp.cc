#include "allocation/optimal_ilp.h"

#include <coin/Cbc_C_Interface.h>
#include <glpk.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <sstream>

#include "allocation/requirements.h"
#include "allocation/task_views.h"

namespace coalesce::allocation {
namespace {

std::string Num(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

// Column bookkeeping of the direct formulation.
struct Columns {
  std::vector<int> y;                      // per task, -1: task cannot be served
  std::vector<std::map<int, int>> x;       // per task: robot -> column
  struct Z {
    int task, slot, robot, device, col;
  };
  std::vector<Z> z;
  // Per task, per slot: its need index and name.
  std::vector<std::vector<std::pair<int, std::string>>> slots;
};

// Whether a robot can be a member of task t's coalition at all: not busy,
// within the task's reach, every robot_requires met, and every min-type coalition requirement met by
// the robot itself (the minimum over members reaches it only if each member
// does). The comparisons are MeetsTask's.
bool MayJoin(const Problem& problem, const Task& t, int r) {
  const Robot& robot = problem.robots[r];
  if (robot.busy || !t.Reaches(r)) return false;
  const auto& dims = problem.space.dimensions;
  for (size_t d = 0; d < t.robot_requires.size() && d < dims.size(); ++d) {
    const double v = d < robot.resources.size() ? robot.resources[d] : 0.0;
    if (t.robot_requires[d] > 0 && v < t.robot_requires[d]) return false;
  }
  for (size_t d = 0; d < t.coalition_requires.size() && d < dims.size(); ++d) {
    const double v = d < robot.resources.size() ? robot.resources[d] : 0.0;
    if (t.coalition_requires[d] > 0 && dims[d].combine == Combine::kMin &&
        v < t.coalition_requires[d]) {
      return false;
    }
  }
  return true;
}

// The rows, one family per condition of MeetsTask (requirements.h):
//  robot:     sum_t x_{r,t} <= 1                     (disjoint coalitions)
//  link:      x_{r,t} <= y_t
//  slot:      sum_{r,j} z_{t,s,r,j} = y_t            (a) every slot filled when served
//  device:    sum_s z_{t,s,r,j} <= x_{r,t}           (a) one slot per device, members only
//  same:      sum_j z_{t,s1,r,j} = sum_j z_{t,s2,r,j} per robot (one robot fills both)
//  different: sum_j z_{t,s1,r,j} + sum_j z_{t,s2,r,j} <= 1 per robot
//  sum dim:   sum_r f_{r,d} x_{r,t} >= F_d y_t       (b) summed requirement
//  max dim:   sum_{r: f_{r,d} >= F_d} x_{r,t} >= y_t (b) some member reaches it
//  min dim and robot_requires: x_{r,t} absent for robots below (MayJoin)  (b), (c)
//  size:      sum_r x_{r,t} <= max_size             (d)
//  non-empty: sum_r x_{r,t} >= y_t
// Metres from a robot to a task's place; 0 when either is unknown.
double Distance(const Robot& robot, const Task& task) {
  if (!robot.pose || !task.place) return 0;
  return std::hypot(robot.pose->x - task.place->x, robot.pose->y - task.place->y);
}

double LargestDistance(const Problem& problem) {
  double largest = 0;
  for (const Task& t : problem.tasks) {
    for (const Robot& r : problem.robots) largest = std::max(largest, Distance(r, t));
  }
  return largest;
}

IlpModel BuildIlpModel(const Problem& problem, int max_coalition_size, Columns& cols) {
  IlpModel m;
  const auto& dims = problem.space.dimensions;
  const int n_tasks = static_cast<int>(problem.tasks.size());
  const int n_robots = static_cast<int>(problem.robots.size());
  double min_value = std::numeric_limits<double>::infinity();
  for (const Task& t : problem.tasks) {
    if (t.value > 0) min_value = std::min(min_value, t.value);
  }
  const double eps = std::isfinite(min_value) ? 1e-3 * min_value / (n_robots + 1) : 0;
  // Among optima with the fewest robots, the least total distance from the
  // members to their tasks' places (where both are known): each member adds
  // at most eps / (n + 1), so all of them together stay below one eps and
  // never outweigh a robot fewer. Without it the solver's first optimum sends
  // robots from across the arena while equal ones stand next to the task.
  const double reach = LargestDistance(problem);
  const double eps_distance = reach > 0 ? eps / (n_robots + 1) / reach : 0;
  auto add_col = [&](double obj, std::string name) {
    m.objective.push_back(obj);
    m.names.push_back(std::move(name));
    return static_cast<int>(m.objective.size()) - 1;
  };
  cols.y.assign(n_tasks, -1);
  cols.x.assign(n_tasks, {});
  cols.slots.assign(n_tasks, {});
  std::vector<std::vector<int>> robot_rows(n_robots);
  for (int t = 0; t < n_tasks; ++t) {
    const Task& task = problem.tasks[t];
    // A task worth nothing adds nothing (`optimal` never needs to serve it).
    if (!(task.value > 0)) continue;
    std::vector<int> members;
    for (int r = 0; r < n_robots; ++r) {
      if (MayJoin(problem, task, r)) members.push_back(r);
    }
    if (members.empty()) continue;
    const int y = add_col(task.value, "y[" + task.id + "]");
    cols.y[t] = y;
    for (int r : members) {
      const int x = add_col(-eps - eps_distance * Distance(problem.robots[r], task),
                            "x[" + problem.robots[r].id + "," + task.id + "]");
      cols.x[t][r] = x;
      robot_rows[r].push_back(x);
      m.rows.push_back({{x, y}, {1, -1}, -std::numeric_limits<double>::infinity(), 0});  // link
    }
    // (a) slots: per need, `count` copies; z per qualifying device of a member.
    std::map<std::string, int> slot_of_name;
    // per slot: robot -> z columns of that robot's devices
    std::vector<std::map<int, std::vector<int>>> z_by_robot;
    std::map<std::pair<int, int>, std::vector<int>> z_by_device;  // (robot, device) -> z
    for (int n = 0; n < static_cast<int>(task.needs.size()); ++n) {
      const Need& need = task.needs[n];
      for (int c = 0; c < need.count; ++c) {
        const int s = static_cast<int>(cols.slots[t].size());
        cols.slots[t].push_back({n, need.slot});
        if (!need.slot.empty()) slot_of_name[need.slot] = s;
        z_by_robot.emplace_back();
        IlpModel::Row row{{y}, {-1}, 0, 0};
        for (int r : members) {
          const auto& devices = problem.robots[r].devices;
          for (int j = 0; j < static_cast<int>(devices.size()); ++j) {
            if (!DeviceFillsNeed(devices[j], need)) continue;
            const int z = add_col(0, "z[" + task.id + ",s" + std::to_string(s) + "," +
                                         problem.robots[r].id + ",d" + std::to_string(j) + "]");
            cols.z.push_back({t, s, r, j, z});
            row.col.push_back(z);
            row.coef.push_back(1);
            z_by_robot[s][r].push_back(z);
            z_by_device[{r, j}].push_back(z);
          }
        }
        m.rows.push_back(std::move(row));
      }
    }
    for (const auto& [rd, zs] : z_by_device) {
      IlpModel::Row row{zs, std::vector<double>(zs.size(), 1.0),
                        -std::numeric_limits<double>::infinity(), 0};
      row.col.push_back(cols.x[t][rd.first]);
      row.coef.push_back(-1);
      m.rows.push_back(std::move(row));
    }
    // Locational constraints over named slots (unknown names are skipped, as
    // MeetsTask's search does).
    for (const Constraint& c : task.constraints) {
      std::vector<int> ids;
      for (const std::string& name : c.slots) {
        auto it = slot_of_name.find(name);
        if (it != slot_of_name.end()) ids.push_back(it->second);
      }
      for (size_t i = 0; i < ids.size(); ++i) {
        for (size_t k = i + 1; k < ids.size(); ++k) {
          if (c.kind == Constraint::Kind::kSame && k != i + 1) continue;  // a chain suffices
          if (ids[i] == ids[k]) continue;
          for (int r : members) {
            IlpModel::Row row{{}, {}, 0, 0};
            const double sign = c.kind == Constraint::Kind::kSame ? -1 : 1;
            for (int z : z_by_robot[ids[i]][r]) {
              row.col.push_back(z);
              row.coef.push_back(1);
            }
            for (int z : z_by_robot[ids[k]][r]) {
              row.col.push_back(z);
              row.coef.push_back(sign);
            }
            if (row.col.empty()) continue;
            if (c.kind == Constraint::Kind::kSame) {
              row.lo = row.hi = 0;
            } else {
              row.lo = -std::numeric_limits<double>::infinity();
              row.hi = 1;
            }
            m.rows.push_back(std::move(row));
          }
        }
      }
    }
    // (b) coalition vector: summed and maximal dimensions.
    bool monotone = !task.needs.empty();
    for (size_t d = 0; d < task.coalition_requires.size() && d < dims.size(); ++d) {
      const double req = task.coalition_requires[d];
      if (!(req > 0) || dims[d].combine == Combine::kMin) continue;
      monotone = true;
      IlpModel::Row row{{y}, {-(dims[d].combine == Combine::kSum ? req : 1.0)}, 0,
                        std::numeric_limits<double>::infinity()};
      for (int r : members) {
        const auto& res = problem.robots[r].resources;
        const double v = d < res.size() ? res[d] : 0.0;
        const double coef = dims[d].combine == Combine::kSum ? v : (v >= req ? 1.0 : 0.0);
        if (coef == 0) continue;
        row.col.push_back(cols.x[t][r]);
        row.coef.push_back(coef);
      }
      m.rows.push_back(std::move(row));
    }
    // (d) size, and non-empty where nothing else forces a member.
    int cap = task.max_size;
    if (max_coalition_size > 0) cap = cap > 0 ? std::min(cap, max_coalition_size) : max_coalition_size;
    if (cap > 0 || !monotone) {
      IlpModel::Row row{{}, {}, 0, 0};
      for (int r : members) {
        row.col.push_back(cols.x[t][r]);
        row.coef.push_back(1);
      }
      if (cap > 0) {
        IlpModel::Row size = row;
        size.lo = -std::numeric_limits<double>::infinity();
        size.hi = cap;
        m.rows.push_back(std::move(size));
      }
      if (!monotone) {
        row.col.push_back(y);
        row.coef.push_back(-1);
        row.hi = std::numeric_limits<double>::infinity();
        m.rows.push_back(std::move(row));
      }
    }
  }
  for (int r = 0; r < n_robots; ++r) {
    if (robot_rows[r].size() < 2) continue;  // the link row already bounds it by 1
    m.rows.push_back({robot_rows[r], std::vector<double>(robot_rows[r].size(), 1.0),
                      -std::numeric_limits<double>::infinity(), 1});
  }
  return m;
}

IlpSolution SolveWithCbc(const IlpModel& model, double time_limit) {
  const int n = static_cast<int>(model.objective.size());
  const int m = static_cast<int>(model.rows.size());
  // Column-major matrix for Cbc_loadProblem.
  std::vector<std::vector<std::pair<int, double>>> by_col(n);
  for (int i = 0; i < m; ++i) {
    const auto& row = model.rows[i];
    for (size_t k = 0; k < row.col.size(); ++k) by_col[row.col[k]].push_back({i, row.coef[k]});
  }
  std::vector<CoinBigIndex> start(n + 1, 0);
  std::vector<int> index;
  std::vector<double> value;
  for (int j = 0; j < n; ++j) {
    start[j] = static_cast<CoinBigIndex>(index.size());
    for (const auto& [i, v] : by_col[j]) {
      index.push_back(i);
      value.push_back(v);
    }
  }
  start[n] = static_cast<CoinBigIndex>(index.size());
  std::vector<double> col_lb(n, 0.0), col_ub(n, 1.0), row_lb(m), row_ub(m);
  for (int i = 0; i < m; ++i) {
    row_lb[i] = std::isinf(model.rows[i].lo) ? -std::numeric_limits<double>::max() : model.rows[i].lo;
    row_ub[i] = std::isinf(model.rows[i].hi) ? std::numeric_limits<double>::max() : model.rows[i].hi;
  }
  Cbc_Model* cbc = Cbc_newModel();
  Cbc_loadProblem(cbc, n, m, start.data(), index.data(), value.data(), col_lb.data(),
                  col_ub.data(), model.objective.data(), row_lb.data(), row_ub.data());
  for (int j = 0; j < n; ++j) Cbc_setInteger(cbc, j);
  Cbc_setObjSense(cbc, -1);  // maximise
  Cbc_setLogLevel(cbc, 0);
  Cbc_setAllowableGap(cbc, 1e-9);
  Cbc_setAllowableFractionGap(cbc, 0);
  if (time_limit > 0) Cbc_setMaximumSeconds(cbc, time_limit);
  Cbc_setParameter(cbc, "threads", "1");
  Cbc_solve(cbc);
  IlpSolution s;
  s.proven_optimal = Cbc_isProvenOptimal(cbc) != 0;
  s.nodes = Cbc_getNodeCount(cbc);
  const double* sol = Cbc_getColSolution(cbc);
  s.feasible = sol != nullptr && (s.proven_optimal || Cbc_secondaryStatus(cbc) != 1);
  if (Cbc_isProvenInfeasible(cbc)) s.feasible = false;
  if (sol != nullptr) s.values.assign(sol, sol + n);
  s.objective = Cbc_getObjValue(cbc);
  s.bound = s.proven_optimal ? s.objective : Cbc_getBestPossibleObjValue(cbc);
  s.status = s.proven_optimal ? "optimal (CBC)"
                              : "CBC status " + std::to_string(Cbc_status(cbc)) + "/" +
                                    std::to_string(Cbc_secondaryStatus(cbc));
  Cbc_deleteModel(cbc);
  return s;
}

IlpSolution SolveWithGlpk(const IlpModel& model, double time_limit) {
  const int n = static_cast<int>(model.objective.size());
  const int m = static_cast<int>(model.rows.size());
  glp_term_out(GLP_OFF);
  glp_prob* lp = glp_create_prob();
  glp_set_obj_dir(lp, GLP_MAX);
  if (m > 0) glp_add_rows(lp, m);
  if (n > 0) glp_add_cols(lp, n);
  std::vector<int> ia{0}, ja{0};
  std::vector<double> ar{0};
  for (int i = 0; i < m; ++i) {
    const auto& row = model.rows[i];
    const bool lo = !std::isinf(row.lo), hi = !std::isinf(row.hi);
    const int type = lo && hi ? (row.lo == row.hi ? GLP_FX : GLP_DB) : lo ? GLP_LO : hi ? GLP_UP : GLP_FR;
    glp_set_row_bnds(lp, i + 1, type, lo ? row.lo : 0, hi ? row.hi : 0);
    for (size_t k = 0; k < row.col.size(); ++k) {
      ia.push_back(i + 1);
      ja.push_back(row.col[k] + 1);
      ar.push_back(row.coef[k]);
    }
  }
  for (int j = 0; j < n; ++j) {
    glp_set_col_kind(lp, j + 1, GLP_BV);
    glp_set_obj_coef(lp, j + 1, model.objective[j]);
  }
  glp_load_matrix(lp, static_cast<int>(ia.size()) - 1, ia.data(), ja.data(), ar.data());
  glp_iocp parm;
  glp_init_iocp(&parm);
  parm.presolve = GLP_ON;
  parm.msg_lev = GLP_MSG_OFF;
  parm.mip_gap = 0;
  if (time_limit > 0) parm.tm_lim = static_cast<int>(std::min(time_limit * 1000, 2e9));
  const int rc = glp_intopt(lp, &parm);
  const int status = glp_mip_status(lp);
  IlpSolution s;
  s.proven_optimal = rc == 0 && status == GLP_OPT;
  s.feasible = status == GLP_OPT || status == GLP_FEAS;
  s.nodes = -1;
  s.values.resize(n);
  for (int j = 0; j < n; ++j) s.values[j] = glp_mip_col_val(lp, j + 1);
  s.objective = glp_mip_obj_val(lp);
  s.bound = s.proven_optimal ? s.objective : std::numeric_limits<double>::infinity();
  s.status = s.proven_optimal ? "optimal (GLPK)"
                              : "GLPK intopt " + std::to_string(rc) + ", status " +
                                    std::to_string(status);
  glp_delete_prob(lp);
  return s;
}

}  // namespace

IlpSolution SolveIlp(const IlpModel& model, IlpSolver solver, double time_limit) {
  if (model.objective.empty()) {
    IlpSolution s;
    s.proven_optimal = s.feasible = true;
    s.status = "empty model";
    return s;
  }
  return solver == IlpSolver::kCbc ? SolveWithCbc(model, time_limit)
                                   : SolveWithGlpk(model, time_limit);
}

OptimalIlpOptions OptimalIlpOptions::FromParams(const Tree& params) {
  OptimalIlpOptions o;
  if (params.is_null()) return o;
  params.CheckKeys({"solver", "max_coalition_size", "time_limit"});
  const std::string base = params.path().empty() ? "allocation.params" : params.path();
  if (const Tree* t = params.Find("solver")) {
    const std::string v = t->kind() == Tree::Kind::kString ? t->AsString() : "";
    if (v == "cbc") {
      o.solver = IlpSolver::kCbc;
    } else if (v == "glpk") {
      o.solver = IlpSolver::kGlpk;
    } else {
      throw InputError(t->path().empty() ? base + ".solver" : t->path(), "cbc or glpk",
                       t->Describe());
    }
  }
  if (const Tree* t = params.Find("max_coalition_size")) {
    o.max_coalition_size = static_cast<int>(t->AsInt(0, 1000000));
  }
  if (const Tree* t = params.Find("time_limit")) {
    if (t->kind() != Tree::Kind::kNumber || !(t->AsNumber() > 0) || t->AsNumber() > 1e6) {
      throw InputError(t->path().empty() ? base + ".time_limit" : t->path(),
                       "a number of seconds in (0, 1e6]", t->Describe());
    }
    o.time_limit = t->AsNumber();
  }
  return o;
}

std::vector<ParamSpec> OptimalIlpParamSpecs() {
  return {
      {"solver", "enum", "cbc", "cbc|glpk",
       "the MIP solver: CBC (coinor-libcbc) or GLPK (libglpk); CBC is the faster on "
       "tools/bench/results/allocation.txt's instances"},
      {"max_coalition_size", "integer", "0", "k >= 0 (0: only the tasks' max_size)",
       "largest coalition allowed, as optimal's parameter"},
      {"time_limit", "number", "60", "(0, 1e6] s",
       "solver time limit; when reached the best solution found is returned with "
       "stats.extra.proven_optimal = 0 and its gap (then the result depends on machine speed)"},
  };
}

Result OptimalIlp::Allocate(const Problem& problem, const Tree& params) const {
  return Allocate(problem, OptimalIlpOptions::FromParams(params));
}

namespace {

// At most this many solves per allocation: each refused coalition adds one
// cut, and a team's sighting chains rarely need more than a few.
constexpr int kBindingRounds = 64;

// The role binding every method's answer goes through (BindRoles,
// task_views.h) is not in the programme's rows: sighting chains and role
// matchings are no linear family. A served coalition the binding refuses
// gets a cut and the programme is solved again. The binding is monotone
// (more members never bind fewer roles), so when coalition C of task t is
// refused so is every subset of C, and the cut sum_{r not in C} x_{r,t} >=
// y_t removes them all and no coalition the binding accepts (a stuck
// sighting chain's cut is stronger, below). Each solve has the whole time
// limit. Returns the last solution; `settled` is false when the rounds ran
// out with a refused coalition left (the caller's binding then drops it).
IlpSolution SolveWithBinding(const Problem& problem, IlpModel& model, const Columns& cols,
                             const OptimalIlpOptions& o, int* cuts, bool* settled) {
  *cuts = 0;
  for (int round = 0;; ++round) {
    IlpSolution sol = SolveIlp(model, o.solver, o.time_limit);
    *settled = true;
    if (!sol.feasible) return sol;
    for (int t = 0; t < static_cast<int>(problem.tasks.size()); ++t) {
      if (cols.y[t] < 0 || sol.values[cols.y[t]] < 0.5 || problem.tasks[t].roles.empty()) continue;
      std::vector<int> robots;
      IlpModel::Row cut{{cols.y[t]}, {-1}, 0, std::numeric_limits<double>::infinity()};
      for (const auto& [r, x] : cols.x[t]) {
        if (sol.values[x] > 0.5) {
          robots.push_back(r);
        } else {
          cut.col.push_back(x);
          cut.coef.push_back(1);
        }
      }
      if (BindRoles(problem, t, robots).ok) continue;
      // A stuck sighting chain has a stronger cut: some robot the chain's
      // members see joins (ChainFrontier).
      if (const auto frontier = ChainFrontier(problem, t, robots)) {
        cut = {{cols.y[t]}, {-1}, 0, std::numeric_limits<double>::infinity()};
        for (int v : *frontier) {
          const auto x = cols.x[t].find(v);
          if (x == cols.x[t].end()) continue;
          cut.col.push_back(x->second);
          cut.coef.push_back(1);
        }
      }
      *settled = false;
      if (round + 1 < kBindingRounds) {
        model.rows.push_back(std::move(cut));
        ++*cuts;
      }
    }
    if (*settled || round + 1 >= kBindingRounds) return sol;
  }
}

}  // namespace

Result OptimalIlp::Allocate(const Problem& problem, const OptimalIlpOptions& o) const {
  Result result;
  result.method = "optimal-ilp";
  Columns cols;
  IlpModel model = BuildIlpModel(problem, o.max_coalition_size, cols);
  int cuts = 0;
  bool settled = true;
  const IlpSolution sol = SolveWithBinding(problem, model, cols, o, &cuts, &settled);
  bool proven = sol.proven_optimal && settled;
  const int n_tasks = static_cast<int>(problem.tasks.size());
  result.stats.generated = static_cast<long long>(model.objective.size());
  result.stats.evaluated = static_cast<long long>(model.rows.size());
  std::vector<std::string> reason(n_tasks);
  double total = 0;
  if (sol.feasible) {
    for (int t = 0; t < n_tasks; ++t) {
      if (cols.y[t] < 0 || sol.values[cols.y[t]] < 0.5) continue;
      Assignment a;
      a.task = t;
      for (const auto& [r, x] : cols.x[t]) {
        if (sol.values[x] > 0.5) a.robots.push_back(r);
      }
      for (const Columns::Z& z : cols.z) {
        if (z.task != t || sol.values[z.col] < 0.5) continue;
        const std::string& name = cols.slots[t][z.slot].second;
        if (!name.empty()) a.slots[name] = z.robot;
      }
      std::string why;
      if (!MeetsTask(problem, t, a.robots, &why)) {
        // The solver's tolerances let a sum come out a hair short.
        proven = false;
        reason[t] = "the solver's coalition fails MeetsTask (" + why + "); dropped";
        result.trace.push_back({"ilp", t, a.robots, "dropped", reason[t], 0});
        continue;
      }
      a.score = problem.tasks[t].value;
      a.score_name = "value";
      total += a.score;
      ++result.stats.feasible;
      result.trace.push_back({"ilp", t, a.robots, "selected", "y = 1 in the solution", a.score});
      result.assignments.push_back(std::move(a));
    }
  }
  for (int t = 0; t < n_tasks; ++t) {
    bool served = false;
    for (const Assignment& a : result.assignments) served = served || a.task == t;
    if (served) continue;
    if (reason[t].empty()) {
      reason[t] = !(problem.tasks[t].value > 0) ? "value 0: serving it adds nothing"
                  : cols.y[t] < 0 ? "no robot may join (busy, out of reach, robot_requires or a min-type requirement)"
                  : proven ? "not in the optimum (infeasible, or its robots serve more value elsewhere)"
                           : "not in the best solution found";
    }
    result.unassigned.push_back({t, reason[t]});
  }
  // The objective carries -eps per member; the bound on the total value is
  // the solver's bound plus the largest possible robot penalty.
  double penalty_max = 0;
  for (double c : model.objective) {
    if (c < 0) penalty_max -= c;
  }
  double bound = sol.proven_optimal ? total : sol.bound + penalty_max;
  if (!std::isfinite(bound)) bound = std::numeric_limits<double>::infinity();
  result.stats.extra["proven_optimal"] = proven ? 1 : 0;
  result.stats.extra["objective"] = total;
  result.stats.extra["bound"] = proven ? total : bound;
  result.stats.extra["gap"] = proven ? 0 : bound - total;
  result.stats.extra["columns"] = static_cast<double>(model.objective.size());
  result.stats.extra["rows"] = static_cast<double>(model.rows.size());
  result.stats.extra["nodes"] = static_cast<double>(sol.nodes);
  result.stats.extra["binding_cuts"] = cuts;
  result.trace.push_back({"ilp", -1, {}, proven ? "optimal" : "not proven",
                          sol.status + ": " + std::to_string(model.objective.size()) +
                              " columns, " + std::to_string(model.rows.size()) +
                              " rows, total value " + Num(total),
                          total});
  return result;
}

void RegisterOptimalIlp(Registry& registry) {
  registry.Register(MethodInfo{
      "optimal-ilp",
      "exact optimum of total task value (as optimal) by a 0-1 integer programme over "
      "robot-task and device-slot variables, solved by CBC or GLPK",
      OptimalIlpParamSpecs(), [] { return std::make_unique<OptimalIlp>(); }});
}

}  // namespace coalesce::allocation
