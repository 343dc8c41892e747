// Ren et al.'s hierarchical coalition method; see hierarchical.h for the
// steps and the paper. Choices where the paper is silent or ambiguous are
// written next to the code that makes them.
#include "allocation/hierarchical.h"

#include "allocation/requirements.h"
#include "allocation/task_views.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <sstream>
#include <tuple>
#include <utility>

namespace coalesce::allocation {
namespace {

constexpr double kRelativeSlack = 1e-9;

std::string Num(double v) {
  std::ostringstream os;
  os.precision(7);
  os << v;
  return os.str();
}

// The requirement in the space's dimensions: missing components are 0 (the
// paper's "f_k = 0 means ... no need of this resource").
std::vector<double> Padded(const std::vector<double>& v, size_t dims) {
  std::vector<double> out(dims, 0.0);
  for (size_t k = 0; k < dims && k < v.size(); ++k) out[k] = v[k];
  return out;
}

// F(T) of the task in the space's dimensions. The paper's tasks are vectors
// only; a task of the device form may also state needs (device counts with
// minimum attributes, locational constraints). Chosen: n devices of kind K
// need at least n in K's count dimension, so that count joins F(T) (for the
// pruning of Algorithm 1 and for eq. 2), and an effective coalition must
// also pass the common MeetsTask check of the needs.
// Ren et al.'s F(T): the task's vector, raised to what its needs ask for
// (task_views.h, RenRequirement).
std::vector<double> TaskRequirement(const Problem& problem, const Task& task) {
  return RenRequirement(problem, task);
}

bool AtLeast(double have, double need) {
  return have >= need - kRelativeSlack * std::max(1.0, std::fabs(need));
}

// "s6 9 < 10": the first dimension in which `have` falls short, for traces.
std::string Shortfall(const ResourceSpace& space, const std::vector<double>& have,
                      const std::vector<double>& need) {
  for (size_t k = 0; k < need.size() && k < have.size(); ++k) {
    if (!AtLeast(have[k], need[k])) {
      return space.dimensions[k].name + " " + Num(have[k]) + " < " + Num(need[k]);
    }
  }
  return "no qualified robot";
}

// Each robot's distance to the task's place (0 without a pose or a place),
// once per task: the tie rule sums them over many tied candidates.
std::vector<double> DistancesToPlace(const Problem& problem, const Task& task) {
  std::vector<double> d(problem.robots.size(), 0.0);
  for (size_t r = 0; r < d.size() && task.place; ++r) {
    const std::optional<Position>& p = problem.robots[r].pose;
    if (p) d[r] = std::hypot(p->x - task.place->x, p->y - task.place->y);
  }
  return d;
}

std::string ManagerLabel(const HierarchicalCoalition::Manager& m) {
  return m.name + " (layer " + std::to_string(m.layer) + ")";
}

std::string ParamPath(const Tree& node, const std::string& key) {
  return node.path().empty() ? "allocation.params." + key : node.path();
}

// The state of one Algorithm 1 run.
class Searcher {
 public:
  Searcher(const Problem& problem, const HierarchicalCoalition::ManagerTree& tree,
           const std::vector<double>& requirement,
           const HierarchicalCoalition::SearchOptions& options, int task_index,
           const HierarchicalCoalition::CandidateSink& sink, bool check_needs, bool check_roles)
      : problem_(problem), tree_(tree), requirement_(requirement), options_(options),
        task_index_(task_index), sink_(sink), check_needs_(check_needs),
        check_roles_(check_roles) {
    // Com() may test hundreds of thousands of combinations against the
    // needs: MeetsTask's answer without its per-call allocations.
    if (check_needs_) checker_.emplace(problem_, task_index_);
  }

  HierarchicalCoalition::SearchOutcome Run() {
    // Line 1-2: n = 1, Omega_rc empty, search(M_1). A framework of one
    // manager (no layer between the top and the robots) is its own bottom
    // manager: Com over its robots when it meets the task.
    if (tree_.IsBottom(0)) {
      if (Meets(0)) {
        Trace(0, "combined", "Algorithm 1 lines 5-8: bottom manager meets F(T)");
        Com(0);
      } else {
        Trace(0, "pruned", "F(T) not <= F(M): " + ShortfallOf(0));
      }
    } else {
      Search(0);
    }
    if (out_.role_refused > 0) {
      TraceEntry e{"Algorithm 1", task_index_, {}, "summary",
                   std::to_string(out_.role_refused) +
                       " combinations meeting F(T) cannot play the task's roles (BindRoles): "
                       "not effective",
                   0};
      out_.trace.push_back(std::move(e));
    }
    return std::move(out_);
  }

 private:
  bool Meets(int m) const {
    return HierarchicalCoalition::Dominates(tree_.managers[m].vector, requirement_);
  }
  std::string ShortfallOf(int m) const {
    const auto& v = tree_.managers[m].vector;
    if (v.members == 0) return "no qualified robot";
    return Shortfall(problem_.space, v.values, requirement_);
  }
  void Trace(int m, const std::string& verdict, const std::string& why) {
    TraceEntry e;
    e.step = "Algorithm 1";
    e.task = task_index_;
    e.robots = tree_.managers[m].qualified;
    e.verdict = verdict;
    e.why = ManagerLabel(tree_.managers[m]) + ": " + why;
    out_.trace.push_back(std::move(e));
  }

  // search(M_{n,g,i}), lines 2-18.
  void Search(int m) {
    Trace(m, "searched", "Algorithm 1 line 2: search its subordinates");
    for (int s : tree_.managers[m].subordinates) {
      // Lines 4-5: a subordinate that cannot meet F(T) is not considered.
      // The test is exact: sum and max only grow with more robots, and
      // screening made every qualified robot meet each min-type requirement,
      // so no subset of a pruned subtree meets F(T) either.
      if (options_.prune && !Meets(s)) {
        ++out_.managers_pruned;
        Trace(s, "pruned", "Algorithm 1 line 4: F(T) not <= F(M): " + ShortfallOf(s));
        continue;
      }
      if (tree_.IsBottom(s)) {
        Trace(s, "combined", "Algorithm 1 lines 5-8: layer N-1 manager meets F(T)");
        Com(s);
      } else {
        Search(s);
      }
    }
    // Lines 12-15. Omega_rc is the one set of line 1, shared by the whole
    // recursion: a manager combines its subordinates only when nothing was
    // found before it in depth-first order (so in section IV-A the
    // combination of groups 1 and 2 for T2 happens, being searched first,
    // and the later group 3 still adds its own coalitions). Section III-B
    // makes the combination conditional on the manager having sufficient
    // resources; that test (not in the listing) keeps the top manager from
    // enumerating the whole team for a task nobody can do.
    if (out_.found == 0) {
      if (Meets(m)) {
        Trace(m, "combined",
              "Algorithm 1 lines 12-15: Omega_rc empty, no subordinate found a coalition; "
              "combining its subordinates' robots");
        Com(m);
      } else if (m == 0) {
        Trace(m, "pruned", "F(T) not <= F(M_1): " + ShortfallOf(m));
      }
    }
  }

  // Com(Omega_rl, M): every combination of the manager's qualified robots, in
  // lexicographic order of robot index (the order that numbers Fig. 1's
  // coalitions: {R_{4,2,8}, R_{4,2,9}, R_{4,2,10}} is no. 26), keeping those
  // with F(T) <= F(C_r) (lines 7-8, 14-15).
  void Com(int m) {
    ++out_.managers_combined;
    pool_ = &tree_.managers[m].qualified;
    manager_ = m;
    budget_ = options_.max_combinations;
    stopped_ = false;
    const size_t dims = problem_.space.dimensions.size();
    stack_vectors_.assign(pool_->size(), std::vector<double>(dims, 0.0));
    chosen_.clear();
    Enumerate(0);
    if (stopped_) {
      ++out_.truncated;
      Trace(m, "truncated",
            "Com stopped after max_combinations = " + std::to_string(options_.max_combinations) +
                " combinations");
    }
  }

  void Enumerate(size_t start) {
    const size_t depth = chosen_.size();
    const auto& rules = problem_.space.dimensions;
    for (size_t j = start; j < pool_->size(); ++j) {
      if (budget_ == 0) {
        stopped_ = true;
        return;
      }
      --budget_;
      ++out_.generated;
      const int r = (*pool_)[j];
      const std::vector<double>& f = problem_.robots[r].resources;
      std::vector<double>& v = stack_vectors_[depth];
      if (depth == 0) {
        v = f;
      } else {
        const std::vector<double>& prev = stack_vectors_[depth - 1];
        for (size_t k = 0; k < v.size(); ++k) {
          v[k] = HierarchicalCoalition::CombineValue(rules[k].combine, prev[k], f[k]);
        }
      }
      chosen_.push_back(r);
      bool meets = true;
      for (size_t k = 0; k < requirement_.size(); ++k) {
        if (!AtLeast(v[k], requirement_[k])) {
          meets = false;
          break;
        }
      }
      // v is CombineResources(chosen_): the same operations in the same order.
      if (meets && check_needs_) meets = checker_->Meets(chosen_, &v);
      if (meets && check_roles_ && !BindRoles(problem_, task_index_, chosen_).ok) {
        meets = false;
        ++out_.role_refused;
      }
      if (meets) {
        // One scratch candidate, reused: no allocation per coalition unless
        // Omega_rc is kept.
        ++out_.found;
        scratch_.robots.assign(chosen_.begin(), chosen_.end());
        scratch_.vector.assign(v.begin(), v.end());
        scratch_.manager = manager_;
        scratch_.number = static_cast<int>(out_.found);
        scratch_.matching_degree = 0;
        if (sink_) sink_(scratch_);
        if (options_.keep) out_.effective.push_back(scratch_);
      }
      if (options_.max_size <= 0 || static_cast<int>(chosen_.size()) < options_.max_size) {
        Enumerate(j + 1);
      }
      chosen_.pop_back();
      if (stopped_) return;
    }
  }

  const Problem& problem_;
  const HierarchicalCoalition::ManagerTree& tree_;
  const std::vector<double>& requirement_;
  const HierarchicalCoalition::SearchOptions& options_;
  const int task_index_;
  const HierarchicalCoalition::CandidateSink& sink_;
  const bool check_needs_;
  const bool check_roles_;
  std::optional<TaskChecker> checker_;
  HierarchicalCoalition::SearchOutcome out_;
  HierarchicalCoalition::CoalitionCandidate scratch_;
  // Com() state.
  const std::vector<int>* pool_ = nullptr;
  int manager_ = -1;
  long long budget_ = 0;
  bool stopped_ = false;
  std::vector<std::vector<double>> stack_vectors_;
  std::vector<int> chosen_;
};

}  // namespace

// ---------------------------------------------------------------- params

HierarchicalParams HierarchicalParams::FromTree(const Tree& params) {
  HierarchicalParams p;
  if (params.is_null()) return p;
  params.CheckKeys(
      {"sigma1", "sigma2", "max_combinations", "trace_candidates", "group_size", "window_fallback"});
  if (const Tree* t = params.Find("window_fallback")) p.window_fallback = t->AsBool();
  if (const Tree* t = params.Find("group_size")) {
    p.group_size = static_cast<int>(t->AsInt(1, 1000000));
  }
  if (const Tree* t = params.Find("sigma1")) {
    p.sigma1 = t->AsNumber();
    if (p.sigma1 < 0) throw InputError(ParamPath(*t, "sigma1"), "a number >= 0", t->Describe());
  }
  if (const Tree* t = params.Find("sigma2")) {
    p.sigma2 = t->AsNumber();
    if (p.sigma2 < p.sigma1) {
      throw InputError(ParamPath(*t, "sigma2"), "a number >= sigma1 (" + Num(p.sigma1) + ")",
                       t->Describe());
    }
  } else if (p.sigma2 < p.sigma1) {
    throw InputError(ParamPath(*params.Find("sigma1"), "sigma1"),
                     "a number <= sigma2 (" + Num(p.sigma2) + ")",
                     params.Find("sigma1")->Describe());
  }
  if (const Tree* t = params.Find("max_combinations")) {
    p.max_combinations = t->AsInt(1, std::numeric_limits<long long>::max() / 2);
  }
  if (const Tree* t = params.Find("trace_candidates")) {
    p.trace_candidates = t->AsInt(0, 1LL << 40);
  }
  return p;
}

std::vector<ParamSpec> HierarchicalParamSpecs() {
  return {
      {"sigma1", "number", "0", ">= 0",
       "eq. 5: lowest matching degree a winning coalition may have (section IV: 0.5, which "
       "excludes an exact match, degree 0; the general default admits it)"},
      {"sigma2", "number", "1.5", ">= sigma1",
       "eq. 5: highest matching degree a winning coalition may have; coalitions with much "
       "more than the task needs are excluded (section IV: 1.5)"},
      {"max_combinations", "integer", "4194304", ">= 1",
       "most combinations one Com() of Algorithm 1 enumerates; past it the rest of that "
       "manager's combinations are never candidates (counted in stats.extra.com_truncated)"},
      {"trace_candidates", "integer", "200", ">= 0",
       "per task, how many candidates get their own eq. 5 trace entry"},
      {"group_size", "integer", "6", "[1, 1000000]",
       "when no robot has a group: groups of at most this many robots are the bottom "
       "managers under one top manager (for a task with a place the qualified robots "
       "nearest it first, else a median bisection of the poses)"},
      {"window_fallback", "bool", "true", "true|false",
       "when no effective coalition's degree lies within [sigma1, sigma2], the one nearest "
       "the window wins (false: eq. 5 as printed, the task stays unassigned)"},
  };
}

// ---------------------------------------------------------------- vectors

double HierarchicalCoalition::CombineValue(Combine rule, double a, double b) {
  switch (rule) {
    case Combine::kSum:
      return a + b;
    case Combine::kMax:
      return std::max(a, b);
    case Combine::kMin:
      return std::min(a, b);
  }
  return a + b;
}

HierarchicalCoalition::ResourceVector HierarchicalCoalition::CombineVectors(
    const ResourceSpace& space, const ResourceVector& a, const ResourceVector& b) {
  if (a.members == 0) return b;
  if (b.members == 0) return a;
  ResourceVector out;
  out.members = a.members + b.members;
  out.values.resize(space.dimensions.size(), 0.0);
  for (size_t k = 0; k < out.values.size(); ++k) {
    const double x = k < a.values.size() ? a.values[k] : 0.0;
    const double y = k < b.values.size() ? b.values[k] : 0.0;
    out.values[k] = CombineValue(space.dimensions[k].combine, x, y);
  }
  return out;
}

HierarchicalCoalition::ResourceVector HierarchicalCoalition::CoalitionVector(
    const Problem& problem, const std::vector<int>& robots) {
  ResourceVector out;
  for (int r : robots) {
    ResourceVector one{Padded(problem.robots[r].resources, problem.space.dimensions.size()), 1};
    out = CombineVectors(problem.space, out, one);
  }
  return out;
}

bool HierarchicalCoalition::Dominates(const ResourceVector& have,
                                      const std::vector<double>& requirement) {
  if (have.members == 0) return false;
  for (size_t k = 0; k < requirement.size(); ++k) {
    const double h = k < have.values.size() ? have.values[k] : 0.0;
    if (!AtLeast(h, requirement[k])) return false;
  }
  return true;
}

// ---------------------------------------------------------------- steps

std::vector<bool> HierarchicalCoalition::ScreenRobots(const Problem& problem, const Task& task,
                                                      const std::vector<bool>& busy,
                                                      int task_index,
                                                      std::vector<TraceEntry>* trace) {
  const size_t dims = problem.space.dimensions.size();
  const std::vector<double> robot_level = Padded(task.robot_requires, dims);
  const std::vector<double> coalition_level = Padded(task.coalition_requires, dims);
  std::vector<bool> qualified(problem.robots.size(), false);
  std::vector<int> kept;
  for (size_t r = 0; r < problem.robots.size(); ++r) {
    const std::vector<double> f = Padded(problem.robots[r].resources, dims);
    std::string why;
    if (busy[r]) {
      why = "busy (B(R) = 1)";
    } else if (!task.Reaches(static_cast<int>(r))) {
      why = "no way to the task's place (common check)";
    } else {
      for (size_t k = 0; k < dims && why.empty(); ++k) {
        if (!AtLeast(f[k], robot_level[k])) {
          why = problem.space.dimensions[k].name + " " + Num(f[k]) + " < " + Num(robot_level[k]) +
                " (robot-level F~_T)";
        } else if (problem.space.dimensions[k].combine == Combine::kMin &&
                   !AtLeast(f[k], coalition_level[k])) {
          why = problem.space.dimensions[k].name + " " + Num(f[k]) + " < " +
                Num(coalition_level[k]) + " (min-type: no coalition with this robot meets F(T))";
        }
      }
    }
    if (why.empty()) {
      qualified[r] = true;
      kept.push_back(static_cast<int>(r));
    } else if (trace != nullptr) {
      trace->push_back({"screening", task_index, {static_cast<int>(r)}, "dropped", why, 0});
    }
  }
  if (trace != nullptr) {
    trace->push_back({"screening", task_index, kept, "kept",
                      std::to_string(kept.size()) + " qualified robots (Omega_rl)", 0});
  }
  return qualified;
}

HierarchicalCoalition::ManagerTree HierarchicalCoalition::BuildManagerTree(
    const Problem& problem) {
  std::vector<std::vector<std::string>> paths;
  for (const Robot& r : problem.robots) paths.push_back(r.group);
  return TreeFromPaths(paths);
}

bool HierarchicalCoalition::UsesDefaultGroups(const Problem& problem, int default_group_size) {
  bool grouped = false;
  for (const Robot& r : problem.robots) grouped |= !r.group.empty();
  return !grouped && default_group_size > 0 &&
         static_cast<int>(problem.robots.size()) > default_group_size;
}

HierarchicalCoalition::ManagerTree HierarchicalCoalition::BuildManagerTree(
    const Problem& problem, int default_group_size) {
  if (!UsesDefaultGroups(problem, default_group_size)) return BuildManagerTree(problem);
  return TreeFromPaths(SpatialGroups(problem, default_group_size));
}

namespace {

// BuildManagerTree(problem, size)'s spatial groups as one-name paths.
void Bisect(const Problem& problem, std::vector<int> robots, int size,
            std::vector<std::vector<int>>& parts) {
  if (static_cast<int>(robots.size()) <= size) {
    parts.push_back(std::move(robots));
    return;
  }
  double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
  for (int r : robots) {
    const Position& p = *problem.robots[r].pose;
    lo_x = std::min(lo_x, p.x);
    hi_x = std::max(hi_x, p.x);
    lo_y = std::min(lo_y, p.y);
    hi_y = std::max(hi_y, p.y);
  }
  const bool along_x = hi_x - lo_x >= hi_y - lo_y;
  std::stable_sort(robots.begin(), robots.end(), [&](int a, int b) {
    const Position& pa = *problem.robots[a].pose;
    const Position& pb = *problem.robots[b].pose;
    return along_x ? pa.x < pb.x : pa.y < pb.y;
  });
  const auto mid = robots.begin() + static_cast<long>((robots.size() + 1) / 2);
  Bisect(problem, std::vector<int>(robots.begin(), mid), size, parts);
  Bisect(problem, std::vector<int>(mid, robots.end()), size, parts);
}

}  // namespace

std::vector<std::vector<std::string>> HierarchicalCoalition::TaskGroups(
    const Problem& problem, const Task& task, const std::vector<bool>& qualified, int size) {
  const std::vector<double> f = TaskRequirement(problem, task);
  const auto& dims = problem.space.dimensions;
  bool any_dim = false;  // F(T) requires a sum- or max-type dimension
  for (size_t k = 0; k < f.size(); ++k) any_dim |= f[k] > 0 && dims[k].combine != Combine::kMin;
  auto supplies = [&](int r) {
    if (!any_dim) return true;
    const std::vector<double>& v = problem.robots[r].resources;
    for (size_t k = 0; k < f.size() && k < v.size(); ++k) {
      if (f[k] > 0 && dims[k].combine != Combine::kMin && v[k] > 0) return true;
    }
    return false;
  };
  // Sort keys: (not a supplier, no pose, distance, index).
  const std::vector<double> to_place = DistancesToPlace(problem, task);
  std::vector<std::tuple<bool, bool, double, int>> keys;
  for (int r = 0; r < static_cast<int>(problem.robots.size()); ++r) {
    keys.emplace_back(!(qualified[r] && supplies(r)), !problem.robots[r].pose, to_place[r], r);
  }
  std::sort(keys.begin(), keys.end());
  std::vector<std::vector<std::string>> paths(problem.robots.size());
  for (size_t i = 0; i < keys.size(); ++i) {
    paths[std::get<3>(keys[i])] = {"g" + std::to_string(i / static_cast<size_t>(size) + 1)};
  }
  return paths;
}

std::vector<std::vector<std::string>> HierarchicalCoalition::SpatialGroups(const Problem& problem,
                                                                          int size) {
  std::vector<int> placed, unplaced;
  for (int r = 0; r < static_cast<int>(problem.robots.size()); ++r) {
    (problem.robots[r].pose ? placed : unplaced).push_back(r);
  }
  std::vector<std::vector<int>> parts;
  if (!placed.empty()) Bisect(problem, placed, size, parts);
  for (size_t i = 0; i < unplaced.size(); i += static_cast<size_t>(size)) {
    parts.emplace_back(unplaced.begin() + static_cast<long>(i),
                       unplaced.begin() + static_cast<long>(std::min(unplaced.size(), i + size)));
  }
  std::vector<std::vector<std::string>> paths(problem.robots.size());
  for (size_t g = 0; g < parts.size(); ++g) {
    for (int r : parts[g]) paths[r] = {"g" + std::to_string(g + 1)};
  }
  return paths;
}

HierarchicalCoalition::ManagerTree HierarchicalCoalition::TreeFromPaths(
    const std::vector<std::vector<std::string>>& paths) {
  ManagerTree tree;
  const size_t n = paths.size();
  size_t depth = n == 0 ? 0 : paths[0].size();
  for (size_t r = 0; r < n; ++r) {
    const auto& g = paths[r];
    if (g.size() != depth) {
      throw InputError("robots[" + std::to_string(r) + "].group",
                       "a manager path of " + std::to_string(depth) + " names (as robots[0]'s)",
                       "a list of " + std::to_string(g.size()));
    }
  }
  bool shared_top = depth > 0;
  for (size_t r = 1; r < n && shared_top; ++r) {
    shared_top = paths[r][0] == paths[0][0];
  }
  Manager top;
  top.name = shared_top ? paths[0][0] : "(top)";
  top.layer = 1;
  tree.managers.push_back(top);
  // A manager is the path prefix that leads to it; std::map only looks nodes
  // up, the tree's order is the order of first appearance among the robots.
  std::map<std::vector<std::string>, int> index;
  const size_t first = shared_top ? 1 : 0;
  for (size_t r = 0; r < n; ++r) {
    const auto& g = paths[r];
    int parent = 0;
    std::vector<std::string> prefix;
    for (size_t d = first; d < depth; ++d) {
      prefix.push_back(g[d]);
      auto it = index.find(prefix);
      if (it == index.end()) {
        Manager m;
        m.name = g[d];
        m.layer = tree.managers[parent].layer + 1;
        m.parent = parent;
        const int id = static_cast<int>(tree.managers.size());
        tree.managers.push_back(m);
        tree.managers[parent].subordinates.push_back(id);
        it = index.emplace(prefix, id).first;
      }
      parent = it->second;
    }
    tree.managers[parent].robots.push_back(static_cast<int>(r));
  }
  tree.layers = 1;
  for (const Manager& m : tree.managers) tree.layers = std::max(tree.layers, m.layer + 1);
  return tree;
}

void HierarchicalCoalition::UpdateManagerVectors(const Problem& problem,
                                                 const std::vector<bool>& qualified,
                                                 ManagerTree& tree) {
  // Subordinates always come after their manager, so a reverse sweep is
  // bottom-up.
  const size_t dims = problem.space.dimensions.size();
  for (int m = static_cast<int>(tree.managers.size()) - 1; m >= 0; --m) {
    Manager& man = tree.managers[m];
    man.vector = ResourceVector{};
    man.qualified.clear();
    if (tree.IsBottom(m)) {
      // Eq. 4: the spare qualified robots of the group only.
      for (int r : man.robots) {
        if (!qualified[r]) continue;
        man.qualified.push_back(r);
        man.vector = CombineVectors(problem.space, man.vector,
                                    ResourceVector{Padded(problem.robots[r].resources, dims), 1});
      }
    } else {
      // Eq. 3: integrate the subordinate managers.
      for (int s : man.subordinates) {
        const Manager& sub = tree.managers[s];
        man.qualified.insert(man.qualified.end(), sub.qualified.begin(), sub.qualified.end());
        man.vector = CombineVectors(problem.space, man.vector, sub.vector);
      }
      std::sort(man.qualified.begin(), man.qualified.end());
    }
  }
}

HierarchicalCoalition::SearchOutcome HierarchicalCoalition::SearchCoalitions(
    const Problem& problem, const Task& task, const ManagerTree& tree,
    const SearchOptions& options, int task_index, const CandidateSink& sink) {
  const std::vector<double> requirement = TaskRequirement(problem, task);
  // The needs are checked only for a task of the problem (MeetsTask takes
  // its index); the step tests pass free-standing vector tasks.
  const bool of_problem = task_index >= 0 && task_index < static_cast<int>(problem.tasks.size()) &&
                          &problem.tasks[task_index] == &task;
  const bool check_needs = (!task.needs.empty() || !task.constraints.empty()) && of_problem;
  const bool check_roles = !task.roles.empty() && of_problem;
  Searcher searcher(problem, tree, requirement, options, task_index, sink, check_needs,
                    check_roles);
  return searcher.Run();
}

double HierarchicalCoalition::MatchingDegree(const std::vector<double>& task,
                                             const std::vector<double>& coalition,
                                             const std::vector<double>& f_max,
                                             const std::vector<double>& f_min) {
  // Only the dimensions the task requires count: section IV-A says T1 needs
  // "only the first five resources", and Fig. 1's 1.496297 for
  // {R_{4,2,8}, R_{4,2,9}, R_{4,2,10}} comes out exactly over s1-s5 (over all
  // seven dimensions the coalition's manipulators would add 1.9 more).
  double sum = 0;
  for (size_t k = 0; k < task.size(); ++k) {
    if (task[k] <= 0) continue;
    const double range = (k < f_max.size() ? f_max[k] : 0.0) + (k < f_min.size() ? f_min[k] : 0.0);
    if (range <= 0) continue;
    const double a = k < coalition.size() ? coalition[k] : 0.0;
    const double term = (2.0 / range) * (task[k] - a);
    sum += term * term;
  }
  return std::sqrt(sum);
}

void HierarchicalCoalition::ResourceRange(const Problem& problem, std::vector<double>& f_max,
                                          std::vector<double>& f_min) {
  // Over every robot of the problem, busy and unqualified ones included: the
  // printed degrees need it (T1's 1.496297 uses f_2^min = 30 of R_{4,4,18}
  // and f_5^min = 6 of R_{4,2,7}, both screened out for T1), and it keeps one
  // task's degrees independent of which robots earlier tasks made busy.
  const size_t dims = problem.space.dimensions.size();
  f_max.assign(dims, 0.0);
  f_min.assign(dims, 0.0);
  for (size_t r = 0; r < problem.robots.size(); ++r) {
    const std::vector<double> f = Padded(problem.robots[r].resources, dims);
    for (size_t k = 0; k < dims; ++k) {
      f_max[k] = r == 0 ? f[k] : std::max(f_max[k], f[k]);
      f_min[k] = r == 0 ? f[k] : std::min(f_min[k], f[k]);
    }
  }
}

HierarchicalCoalition::OptimalSelector::OptimalSelector(double sigma1, double sigma2,
                                                        int task_index, long long trace_limit,
                                                        std::vector<TraceEntry>* trace,
                                                        bool fallback)
    : sigma1_(sigma1), sigma2_(sigma2), task_index_(task_index), trace_limit_(trace_limit),
      trace_(trace), fallback_(fallback) {}

void HierarchicalCoalition::OptimalSelector::Offer(const CoalitionCandidate& c) {
  // Eq. 5 as printed: the argmax of |F(T), F(A_T)| subject to the window.
  // The distance grows with surplus resources, so the largest one inside
  // [sigma1, sigma2] is the coalition with the most spare capacity that is
  // still "reasonable"; sigma2 excludes the wasteful ones, sigma1 the ones
  // too close to the bare requirement. Section IV's winners (1.496297 and
  // 1.462313 against sigma2 = 1.5, with smaller distances available) confirm
  // the argmax reading.
  const double d = c.matching_degree;
  const bool inside = d >= sigma1_ && d <= sigma2_;
  if (inside) {
    ++in_window_;
    // Equal degrees (a team of one robot type ties everywhere; the paper
    // does not say) go to the coalition nearest the task's place.
    const bool nearer_tie = d == best_.matching_degree && c.distance < best_.distance;
    if (best_index_ < 0 || d > best_.matching_degree || nearer_tie) {
      best_index_ = offered_;
      best_ = c;
    }
  } else if (fallback_ && best_index_ < 0) {
    // No candidate inside yet: keep the one nearest the window (the least
    // surplus beyond sigma2), should none ever lie inside.
    const double gap = Gap(d);
    const double best_gap = outside_index_ < 0 ? 0 : Gap(outside_.matching_degree);
    if (outside_index_ < 0 || gap < best_gap || (gap == best_gap && c.distance < outside_.distance)) {
      outside_index_ = offered_;
      outside_ = c;
    }
  }
  if (trace_ != nullptr && offered_ < trace_limit_) {
    trace_->push_back({"eq. 5", task_index_, c.robots, inside ? "kept" : "dropped",
                       "no. " + std::to_string(c.number) + ": matching degree " + Num(d) +
                           (inside ? " in " : " outside ") + "[" + Num(sigma1_) + ", " +
                           Num(sigma2_) + "]",
                       d});
  }
  ++offered_;
}

void HierarchicalCoalition::OptimalSelector::Finish() {
  if (trace_ == nullptr) return;
  if (offered_ > trace_limit_) {
    trace_->push_back({"eq. 5", task_index_, {}, "summary",
                       std::to_string(offered_ - trace_limit_) + " more candidates not traced; " +
                           std::to_string(offered_ - in_window_) + " of all " +
                           std::to_string(offered_) + " outside the window",
                       0});
  }
  if (outside()) {
    trace_->push_back({"eq. 5", task_index_, outside_.robots, "selected",
                       "no. " + std::to_string(outside_.number) +
                           ": none within [sigma1, sigma2]; the matching degree nearest the "
                           "window (window_fallback)",
                       outside_.matching_degree});
  } else if (found()) {
    trace_->push_back({"eq. 5", task_index_, best_.robots, "selected",
                       "no. " + std::to_string(best_.number) +
                           ": largest matching degree within [sigma1, sigma2]",
                       best_.matching_degree});
  }
}

int HierarchicalCoalition::SelectOptimalCoalition(
    const std::vector<CoalitionCandidate>& candidates, double sigma1, double sigma2,
    int task_index, long long trace_limit, std::vector<TraceEntry>* trace, bool fallback) {
  OptimalSelector selector(sigma1, sigma2, task_index, trace_limit, trace, fallback);
  for (const CoalitionCandidate& c : candidates) selector.Offer(c);
  selector.Finish();
  return static_cast<int>(selector.best_index());
}

// ---------------------------------------------------------------- allocate

Result HierarchicalCoalition::Allocate(const Problem& problem, const Tree& params) const {
  // Tasks with roles are read in their device form (task_views.h).
  if (HasRoleTasks(problem)) {
    return Allocate(WithDeviceViews(problem), HierarchicalParams::FromTree(params));
  }
  return Allocate(problem, HierarchicalParams::FromTree(params));
}

Result HierarchicalCoalition::Allocate(const Problem& problem,
                                       const HierarchicalParams& params) const {
  const size_t dims = problem.space.dimensions.size();
  for (size_t r = 0; r < problem.robots.size(); ++r) {
    if (problem.robots[r].resources.size() != dims) {
      throw InputError("robots[" + std::to_string(r) + "].resources",
                       std::to_string(dims) + " values (one per resource dimension)",
                       std::to_string(problem.robots[r].resources.size()) + " values");
    }
  }
  Result result;
  result.method = "hierarchical";
  ManagerTree tree = BuildManagerTree(problem, params.group_size);
  const bool default_groups = UsesDefaultGroups(problem, params.group_size);
  std::vector<double> f_max, f_min;
  ResourceRange(problem, f_max, f_min);
  std::vector<bool> busy(problem.robots.size());
  for (size_t r = 0; r < problem.robots.size(); ++r) busy[r] = problem.robots[r].busy;

  // Tasks in turn, as they arrive (section IV-A: T2 arrives while T1 runs);
  // at the same instant the higher priority first, then file order.
  std::vector<int> order(problem.tasks.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const Task& x = problem.tasks[a];
    const Task& y = problem.tasks[b];
    if (x.arrival != y.arrival) return x.arrival < y.arrival;
    return x.priority > y.priority;
  });

  long long pruned = 0, com_calls = 0, truncated = 0, in_window_total = 0;
  for (int t : order) {
    const Task& task = problem.tasks[t];
    const std::vector<bool> qualified = ScreenRobots(problem, task, busy, t, &result.trace);
    // The default groups of a task with a place are its own (TaskGroups).
    ManagerTree task_tree;
    if (default_groups && task.place) {
      task_tree = TreeFromPaths(TaskGroups(problem, task, qualified, params.group_size));
    }
    ManagerTree& framework = task.place && default_groups ? task_tree : tree;
    UpdateManagerVectors(problem, qualified, framework);
    SearchOptions options;
    options.max_combinations = params.max_combinations;
    options.max_size = task.max_size;
    options.keep = false;
    const std::vector<double> requirement = TaskRequirement(problem, task);
    // Algorithm 1's trace comes before eq. 5's, so eq. 5 entries wait here.
    std::vector<TraceEntry> eq5_trace;
    OptimalSelector selector(params.sigma1, params.sigma2, t, params.trace_candidates, &eq5_trace,
                             params.window_fallback);
    const std::vector<double> to_place = DistancesToPlace(problem, task);
    SearchOutcome found = SearchCoalitions(
        problem, task, framework, options, t, [&](CoalitionCandidate& c) {
          c.matching_degree = MatchingDegree(requirement, c.vector, f_max, f_min);
          if (selector.MayWin(c.matching_degree)) {
            c.distance = 0;
            for (int r : c.robots) c.distance += to_place[r];
          }
          selector.Offer(c);
        });
    selector.Finish();
    result.trace.insert(result.trace.end(), std::make_move_iterator(found.trace.begin()),
                        std::make_move_iterator(found.trace.end()));
    result.trace.insert(result.trace.end(), std::make_move_iterator(eq5_trace.begin()),
                        std::make_move_iterator(eq5_trace.end()));
    result.stats.generated += found.generated;
    result.stats.feasible += found.found;
    result.stats.evaluated += found.found;
    pruned += found.managers_pruned;
    com_calls += found.managers_combined;
    truncated += found.truncated;
    in_window_total += selector.in_window();
    if (!selector.found()) {
      Unassigned u{t, ""};
      if (found.found == 0) {
        u.reason = "no effective coalition: Algorithm 1 found no robot combination meeting F(T)";
      } else {
        u.reason = std::to_string(found.found) +
                   " effective coalitions, none with matching degree in [" + Num(params.sigma1) +
                   ", " + Num(params.sigma2) + "] (eq. 5)";
      }
      result.unassigned.push_back(u);
      continue;
    }
    const CoalitionCandidate& win = selector.best();
    Assignment a;
    a.task = t;
    a.robots = win.robots;
    a.score = win.matching_degree;
    a.score_name = "matching_degree";
    a.details["candidates"] = static_cast<double>(found.found);
    a.details["in_window"] = static_cast<double>(selector.in_window());
    a.details["candidate_no"] = win.number;
    if (selector.outside()) a.details["outside_window"] = 1;
    a.details["qualified"] =
        static_cast<double>(std::count(qualified.begin(), qualified.end(), true));
    for (int r : a.robots) busy[r] = true;
    result.assignments.push_back(std::move(a));
  }
  result.stats.extra["layers"] = tree.layers;
  result.stats.extra["managers"] = static_cast<double>(tree.managers.size());
  result.stats.extra["managers_pruned"] = static_cast<double>(pruned);
  result.stats.extra["com_calls"] = static_cast<double>(com_calls);
  result.stats.extra["com_truncated"] = static_cast<double>(truncated);
  result.stats.extra["in_window"] = static_cast<double>(in_window_total);
  std::vector<bool> used(problem.robots.size(), false);
  for (const Assignment& a : result.assignments) {
    for (int r : a.robots) used[r] = true;
  }
  for (size_t r = 0; r < problem.robots.size(); ++r) {
    if (!used[r]) result.idle.push_back(static_cast<int>(r));
  }
  return result;
}

void RegisterHierarchical(Registry& registry) {
  registry.Register({"hierarchical",
                     "Ren et al.: managers in layers, bottom-up resource vectors, top-down "
                     "Algorithm 1, matching degree (eq. 2) within [sigma1, sigma2] (eq. 5)",
                     HierarchicalParamSpecs(),
                     [] { return std::make_unique<HierarchicalCoalition>(); },
                     [](const Problem&, const Tree& params) { HierarchicalParams::FromTree(params); }});
}

}  // namespace coalesce::allocation
