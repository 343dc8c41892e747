#include "allocation/vig_adams.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <span>
#include <sstream>

#include "allocation/csp.h"
#include "allocation/task_views.h"

namespace coalesce::allocation {
namespace {

constexpr double kRelTol = 1e-9;

// Strictly greater beyond rounding: ties between mathematically equal values
// (all exact coalitions of Fig. 4 have e = 55) must stay ties.
bool Greater(double a, double b) {
  if (a <= b) return false;  // the common case, without the tolerance
  return a > b + kRelTol * std::max({1.0, std::fabs(a), std::fabs(b)});
}

std::string PathOr(const Tree& node, const std::string& fallback) {
  return node.path().empty() ? fallback : node.path();
}

double NumberIn(const Tree& node, const std::string& fallback_path, double lo, double hi,
                bool lo_open, const std::string& range) {
  if (node.kind() != Tree::Kind::kNumber) {
    throw InputError(PathOr(node, fallback_path), "a number in " + range, node.Describe());
  }
  const double v = node.AsNumber();
  if (v < lo || v > hi || (lo_open && v == lo)) {
    throw InputError(PathOr(node, fallback_path), "a number in " + range, node.Describe());
  }
  return v;
}

UnusedCost ParseUnusedCost(const Tree& node, const std::string& fallback_path) {
  UnusedCost cost;
  if (node.is_map()) {
    cost.by_dimension = true;
    for (const auto& [name, value] : node.AsMap()) {
      cost.per_dimension[name] = NumberIn(value, fallback_path + "." + name, 0,
                                          std::numeric_limits<double>::max(), false, "[0, inf)");
    }
  } else {
    cost.scalar = NumberIn(node, fallback_path, 0, std::numeric_limits<double>::max(), false,
                           "[0, inf) or a map of dimension -> cost");
  }
  return cost;
}

std::string Join(const std::vector<int>& robots, const Problem& problem) {
  std::string out;
  for (int r : robots) out += (out.empty() ? "" : ",") + problem.robots[r].id;
  return "{" + out + "}";
}

std::string Fmt(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

// Robots are one class (section IV-D) when they are interchangeable: the
// same type, capabilities and devices, and out of reach of the same tasks.
std::string ClassKey(const Problem& problem, int r, const std::vector<double>& caps) {
  const Robot& robot = problem.robots[r];
  std::ostringstream os;
  os.precision(17);
  os << robot.type << '|';
  for (size_t t = 0; t < problem.tasks.size(); ++t) os << (problem.tasks[t].Reaches(r) ? "" : "^" + std::to_string(t));
  for (double c : caps) os << c << ',';
  for (const Device& d : robot.devices) {
    os << '|' << d.kind;
    for (const auto& [k, v] : d.attributes) os << ';' << k << '=' << v;
  }
  return os.str();
}

struct RobotClass {
  std::vector<int> members;  // ascending robot index; available ones only
  std::vector<double> caps;
};

// A feasible, beneficial coalition-task pair. The cost of unutilised
// resources is value - e, and the BC and FTC are computed for the pairs that
// reach the stage-2 window only: stage 1 of a large team keeps millions of
// these.
struct PairEval {
  int task = -1;
  bool dead = false;  // a false positive of arc consistency
  double e = 0;       // expected net outcome
};

using Parts = std::span<const std::pair<int, int>>;  // (class, count), class ascending

// A stage-1 coalition: its parts and feasible pairs (task ascending) live in
// flat arrays, so that a candidate costs no allocation of its own.
struct Candidate {
  int parts_begin = 0;
  int parts_len = 0;
  int size = 0;
  int pairs_begin = 0;
  int pairs_len = 0;
};

// The concrete members: the lowest-index available robots of each class.
std::vector<int> Concretize(Parts parts, const std::vector<RobotClass>& classes) {
  std::vector<int> robots;
  for (const auto& [cls, count] : parts) {
    for (int i = 0; i < count; ++i) robots.push_back(classes[cls].members[i]);
  }
  std::sort(robots.begin(), robots.end());
  return robots;
}

// The concrete members a coalition sends to a task: of each class, the
// available robots nearest the task's place, ties by index. Section IV-D's
// classes are interchangeable in the model, so the value is the same for any
// members; the paper does not say which go, and the lowest indices sent a
// leader of one group to a follower 9 m away in another, which it could not
// see (zhang_parker_fig6_live). A task without a place, or robots without
// poses, get the lowest indices (and so does every task with the param
// nearest_members: false). Orders are cached per (class, task) for one
// stage-2 iteration (members leave between iterations).
class NearestMembers {
 public:
  NearestMembers(const Problem& problem, const std::vector<RobotClass>& classes, bool by_distance)
      : problem_(problem),
        classes_(classes),
        by_distance_(by_distance),
        cache_(classes.size() * problem.tasks.size()) {}

  // The members, ascending.
  std::vector<int> Members(Parts parts, int task) {
    std::vector<int> robots;
    for (const auto& [cls, count] : parts) {
      const Entry& e = Get(cls, task);
      robots.insert(robots.end(), e.order.begin(), e.order.begin() + count);
    }
    std::sort(robots.begin(), robots.end());
    return robots;
  }

  // Their summed distance to the task's place (the tie rule of stage 2).
  double Distance(Parts parts, int task) {
    double sum = 0;
    for (const auto& [cls, count] : parts) sum += Get(cls, task).prefix[count];
    return sum;
  }

 private:
  struct Entry {
    bool filled = false;
    std::vector<int> order;     // nearest first
    std::vector<double> prefix;  // prefix[i]: the summed distance of the first i
  };

  const Entry& Get(int cls, int task) {
    Entry& e = cache_[static_cast<size_t>(cls) * problem_.tasks.size() + task];
    if (e.filled) return e;
    const auto& place = by_distance_ ? problem_.tasks[task].place : std::nullopt;
    const auto distance = [&](int r) {
      const auto& pose = problem_.robots[r].pose;
      return pose && place ? std::hypot(pose->x - place->x, pose->y - place->y) : 0.0;
    };
    std::vector<std::pair<double, int>> by;  // (distance, index): ties by index
    for (int r : classes_[cls].members) by.emplace_back(distance(r), r);
    std::sort(by.begin(), by.end());
    e.prefix.assign(1, 0.0);
    for (const auto& [d, r] : by) {
      e.order.push_back(r);
      e.prefix.push_back(e.prefix.back() + d);
    }
    e.filled = true;
    return e;
  }

  const Problem& problem_;
  const std::vector<RobotClass>& classes_;
  bool by_distance_;
  std::vector<Entry> cache_;
};

bool Alive(Parts parts, const std::vector<RobotClass>& classes) {
  for (const auto& [cls, count] : parts) {
    if (static_cast<int>(classes[cls].members.size()) < count) return false;
  }
  return true;
}

// Per-dimension cost c_u for one task: the task's own `params.cost_unused`
// overrides the method's.
std::vector<double> CostVector(const std::vector<ResourceSpace::Dimension>& dims,
                               const std::vector<double>& requirement, const UnusedCost& cost,
                               const std::string& path) {
  std::vector<double> out(dims.size(), 0.0);
  if (!cost.by_dimension) {
    for (size_t u = 0; u < dims.size(); ++u) {
      if (requirement[u] > 0) out[u] = cost.scalar;
    }
    return out;
  }
  for (const auto& [name, c] : cost.per_dimension) {
    size_t u = 0;
    while (u < dims.size() && dims[u].name != name) ++u;
    if (u == dims.size()) {
      std::string names;
      for (const auto& d : dims) names += (names.empty() ? "" : ", ") + d.name;
      throw InputError(path + "." + name, "a resource dimension (one of {" + names + "})",
                       "'" + name + "'");
    }
    out[u] = c;
  }
  return out;
}

double UnusedCostOf(const std::vector<double>& coalition, const std::vector<double>& requirement,
                    const std::vector<double>& cost) {
  double total = 0;
  for (size_t u = 0; u < coalition.size(); ++u) {
    if (cost[u] > 0) total += cost[u] * std::max(0.0, coalition[u] - requirement[u]);
  }
  return total;
}

// Eq. 3 over a class multiset, with the net contributions of
// VigAdams::NetContributions: a member of class c has share s_c, the
// average over the required dimensions of caps_c[u] / B_C,u (by sums).
double ClassBalance(Parts parts, const std::vector<RobotClass>& classes,
                    const std::vector<double>& requirement, double task_value, int n) {
  if (task_value <= 0 || n == 0) return 0;
  std::array<double, 64> share{};
  int dims_used = 0;
  for (size_t u = 0; u < requirement.size(); ++u) {
    if (requirement[u] <= 0) continue;
    double total = 0;
    for (const auto& [cls, cnt] : parts) {
      for (int i = 0; i < cnt; ++i) total += classes[cls].caps[u];
    }
    if (total <= 0) continue;
    ++dims_used;
    for (size_t i = 0; i < parts.size(); ++i) share[i] += classes[parts[i].first].caps[u] / total;
  }
  double bc = 1;
  const double fair = task_value / static_cast<double>(n);
  for (size_t i = 0; i < parts.size(); ++i) {
    const double s = dims_used == 0 ? 1.0 / static_cast<double>(n) : share[i] / dims_used;
    const double r = task_value * s;
    for (int c = 0; c < parts[i].second; ++c) bc *= r / fair;
  }
  return bc;
}

// Number of class multisets of total size 1..k (the stage-1 enumeration),
// as a double so that it cannot overflow.
double CountCandidates(const std::vector<int>& capacity, int k) {
  std::vector<double> ways(k + 1, 0.0);
  ways[0] = 1;
  for (int cap : capacity) {
    std::vector<double> next(k + 1, 0.0);
    for (int s = 0; s <= k; ++s) {
      for (int c = 0; c <= cap && s + c <= k; ++c) next[s + c] += ways[s];
    }
    ways = std::move(next);
  }
  double total = 0;
  for (int s = 1; s <= k; ++s) total += ways[s];
  return total;
}

// The tallies of the paper's stage 1 over the class multisets of size 1..k
// (capacity[c] robots of class c at most): how many it forms, how many
// member evaluations they cost (section IV-A), and how many contain each
// class. Counted by polynomial products, not by visiting the multisets.
struct EnumerationCounts {
  double coalitions = 0;
  double member_evaluations = 0;
  std::vector<double> per_class;
};

std::vector<double> AddClass(const std::vector<double>& ways, int cap, int k) {
  std::vector<double> next(k + 1, 0.0);
  for (int s = 0; s <= k; ++s) {
    for (int c = 0; c <= cap && s + c <= k; ++c) next[s + c] += ways[s];
  }
  return next;
}

EnumerationCounts CountEnumeration(const std::vector<int>& capacity, int k) {
  const size_t n = capacity.size();
  std::vector<std::vector<double>> suffix(n + 1, std::vector<double>(k + 1, 0.0));
  suffix[n][0] = 1;
  for (size_t i = n; i-- > 0;) suffix[i] = AddClass(suffix[i + 1], capacity[i], k);
  EnumerationCounts counts;
  for (int s = 1; s <= k; ++s) {
    counts.coalitions += suffix[0][s];
    counts.member_evaluations += s * suffix[0][s];
  }
  std::vector<double> prefix(k + 1, 0.0);
  prefix[0] = 1;
  for (size_t i = 0; i < n; ++i) {
    double without = 0;  // multisets of size 1..k leaving class i out
    for (int s = 1; s <= k; ++s) {
      for (int a = 0; a <= s; ++a) without += prefix[a] * suffix[i + 1][s - a];
    }
    counts.per_class.push_back(counts.coalitions - without);
    prefix = AddClass(prefix, capacity[i], k);
  }
  return counts;
}

// Greater with twice the margin: for bounds computed in another order than
// the coalition's own B_C, so that a pruned task is one Greater would reject.
bool ClearlyGreater(double a, double b) {
  return a > b + 2 * kRelTol * std::max({1.0, std::fabs(a), std::fabs(b)});
}

// Stage 1 without the hopeless coalitions (issue 14). It visits the class
// multisets in the paper's enumeration order (by size; classes ascending, a
// class's larger count first), builds each B_C from its prefix's (the same
// additions, in the same order, as combining the whole coalition), and
// carries the tasks the prefix can still serve. A task leaves the list when
// the coalition would exceed its max_size, when a member fails its
// robot-level requirement (so does every superset), or when even the
// strongest remaining classes cannot raise a required dimension of B_C to
// B_t. A prefix with no task left is not extended. Each multiset reached is
// passed to `leaf` with exactly the tasks that pass steps a-b for it.
class CoalitionScreen {
 public:
  CoalitionScreen(const Problem& problem, const std::vector<ResourceSpace::Dimension>& dims,
                  const std::vector<RobotClass>& classes,
                  const std::vector<std::vector<double>>& requirement,
                  const std::vector<std::vector<double>>& robot_req)
      : problem_(problem), dims_(dims), classes_(classes), requirement_(requirement) {
    const size_t n = classes.size(), d = dims.size(), n_tasks = requirement.size();
    fits_.assign(n * n_tasks, 1);
    for (size_t c = 0; c < n; ++c) {
      for (size_t t = 0; t < n_tasks; ++t) {
        if (!problem.tasks[t].Reaches(classes[c].members.front())) fits_[c * n_tasks + t] = 0;
        for (size_t u = 0; u < d; ++u) {
          if (robot_req[t][u] > 0 && Greater(robot_req[t][u], classes[c].caps[u])) fits_[c * n_tasks + t] = 0;
        }
      }
    }
    required_.resize(n_tasks);
    for (size_t t = 0; t < n_tasks; ++t) {
      for (size_t u = 0; u < d; ++u) {
        if (requirement[t][u] > 0) required_[t].push_back(static_cast<int>(u));
      }
    }
    suffix_max_.assign((n + 1) * d, -std::numeric_limits<double>::infinity());
    for (size_t c = n; c-- > 0;) {
      for (size_t u = 0; u < d; ++u)
        suffix_max_[c * d + u] = std::max(suffix_max_[(c + 1) * d + u], classes[c].caps[u]);
    }
  }

  template <typename Leaf>
  void Enumerate(int k, const std::vector<int>& capacity, std::vector<std::pair<int, int>>& parts,
                 Leaf&& leaf) const {
    Walk walk{capacity, parts, std::vector<std::vector<double>>(k + 1, std::vector<double>(dims_.size(), 0.0)),
              std::vector<std::vector<int>>(k + 1), 0};
    for (int size = 1; size <= k; ++size) {
      walk.size = size;
      walk.live[0].clear();
      for (int t = 0; t < static_cast<int>(required_.size()); ++t) {
        const int max_size = problem_.tasks[t].max_size;
        if (max_size <= 0 || size <= max_size) walk.live[0].push_back(t);
      }
      if (!walk.live[0].empty()) Extend(walk, 0, 0, size, leaf);
    }
  }

 private:
  struct Walk {
    const std::vector<int>& capacity;
    std::vector<std::pair<int, int>>& parts;
    std::vector<std::vector<double>> caps;  // B_C of the prefix, by depth
    std::vector<std::vector<int>> live;     // tasks the prefix can serve, by depth
    int size;
  };

  template <typename Leaf>
  void Extend(Walk& w, int depth, int next, int remaining, Leaf& leaf) const {
    for (int cls = next; cls < static_cast<int>(classes_.size()); ++cls) {
      for (int c = std::min(remaining, w.capacity[cls]); c >= 1; --c) {
        const int left = remaining - c;
        CombineInto(w.caps[depth], cls, c, depth == 0, w.caps[depth + 1]);
        Screen(w, depth, cls, left);
        if (w.live[depth + 1].empty()) continue;
        w.parts.emplace_back(cls, c);
        if (left == 0) {
          leaf(w.size, w.caps[depth + 1], std::span<const int>(w.live[depth + 1]));
        } else {
          Extend(w, depth + 1, cls + 1, left, leaf);
        }
        w.parts.pop_back();
      }
    }
  }

  // Step 1, one class at a time: `out` = `prefix` combined with c robots of `cls`.
  void CombineInto(const std::vector<double>& prefix, int cls, int c, bool first,
               std::vector<double>& out) const {
    const std::vector<double>& v = classes_[cls].caps;
    for (size_t u = 0; u < dims_.size(); ++u) {
      switch (dims_[u].combine) {
        case Combine::kSum:
          out[u] = (first ? 0.0 : prefix[u]) + c * v[u];
          break;
        case Combine::kMax:
          out[u] = first ? v[u] : std::max(prefix[u], v[u]);
          break;
        case Combine::kMin:
          out[u] = first ? v[u] : std::min(prefix[u], v[u]);
          break;
      }
    }
  }

  // live[depth + 1]: the tasks of live[depth] that the prefix with `cls`
  // added can still serve, with `left` robots of classes after `cls` to come.
  void Screen(Walk& w, int depth, int cls, int left) const {
    const std::vector<double>& caps = w.caps[depth + 1];
    const size_t d = dims_.size(), n_tasks = required_.size();
    const double* best = &suffix_max_[(cls + 1) * d];
    std::vector<int>& out = w.live[depth + 1];
    out.clear();
    for (const int t : w.live[depth]) {
      if (!fits_[cls * n_tasks + t]) continue;
      bool can = true;
      for (const int u : required_[t]) {
        const double req = requirement_[t][u];
        if (left == 0) {
          can = !Greater(req, caps[u]);  // steps a-b, exactly
        } else if (dims_[u].combine == Combine::kSum) {
          can = !ClearlyGreater(req, caps[u] + left * best[u]);
        } else if (dims_[u].combine == Combine::kMax) {
          can = !ClearlyGreater(req, std::max(caps[u], best[u]));
        } else {
          can = !ClearlyGreater(req, caps[u]);  // a minimum only falls
        }
        if (!can) break;
      }
      if (can) out.push_back(t);
    }
  }

  const Problem& problem_;
  const std::vector<ResourceSpace::Dimension>& dims_;
  const std::vector<RobotClass>& classes_;
  const std::vector<std::vector<double>>& requirement_;
  std::vector<char> fits_;              // [class * n_tasks + task]: robot-level requirement met
  std::vector<std::vector<int>> required_;  // the dimensions with B_t,u > 0, per task
  std::vector<double> suffix_max_;      // [class * dims + u]: max capability of classes >= class
};

}  // namespace

// ---------------------------------------------------------------- options

VigAdamsOptions VigAdamsOptions::FromParams(const Tree& params) {
  VigAdamsOptions o;
  if (params.is_null()) return o;
  if (!params.is_map())
    throw InputError(PathOr(params, "allocation.params"), "a map", params.Describe());
  params.CheckKeys(
      {"k", "window", "balance", "ftc", "cost_unused", "class_reduction", "nearest_members",
       "max_candidates"});
  const std::string base = params.path().empty() ? "allocation.params" : params.path();
  if (const Tree* t = params.Find("k")) {
    if (t->kind() != Tree::Kind::kNumber)
      throw InputError(PathOr(*t, base + ".k"), "a whole number in [1, 64]", t->Describe());
    const double v = t->AsNumber();
    if (v != std::floor(v) || v < 1 || v > 64) {
      throw InputError(PathOr(*t, base + ".k"), "a whole number in [1, 64]", t->Describe());
    }
    o.k = static_cast<int>(v);
  }
  if (const Tree* t = params.Find("window")) {
    o.window = NumberIn(*t, base + ".window", 0, 1, false, "[0, 1]");
  }
  if (const Tree* t = params.Find("balance")) {
    if (t->kind() == Tree::Kind::kBool) {
      o.balance = t->AsBool() ? 1.0 : 0.0;
    } else {
      o.balance = NumberIn(*t, base + ".balance", 0, 1, false, "true, false or [0, 1]");
    }
  }
  if (const Tree* t = params.Find("ftc")) {
    if (t->kind() == Tree::Kind::kBool) {
      o.ftc = t->AsBool();
    } else if (t->is_map()) {
      t->CheckKeys({"enabled", "w_balance", "lambda", "size_function"});
      const std::string fb = base + ".ftc";
      o.ftc = true;
      if (const Tree* e = t->Find("enabled")) {
        if (e->kind() != Tree::Kind::kBool)
          throw InputError(PathOr(*e, fb + ".enabled"), "true or false", e->Describe());
        o.ftc = e->AsBool();
      }
      if (const Tree* w = t->Find("w_balance"))
        o.w_balance = NumberIn(*w, fb + ".w_balance", 0, 1, false, "[0, 1]");
      if (const Tree* l = t->Find("lambda"))
        o.lambda = NumberIn(*l, fb + ".lambda", 0, 1, true, "(0, 1]");
      if (const Tree* s = t->Find("size_function")) {
        const std::string v = s->kind() == Tree::Kind::kString ? s->AsString() : "";
        if (v == "increasing") {
          o.size_function = SizeFunctionKind::kIncreasing;
        } else if (v == "decreasing") {
          o.size_function = SizeFunctionKind::kDecreasing;
        } else {
          throw InputError(PathOr(*s, fb + ".size_function"), "increasing or decreasing",
                           s->Describe());
        }
      }
    } else {
      throw InputError(PathOr(*t, base + ".ftc"),
                       "true, false or a map {enabled, w_balance, lambda, size_function}",
                       t->Describe());
    }
  }
  if (const Tree* t = params.Find("cost_unused"))
    o.cost_unused = ParseUnusedCost(*t, PathOr(*t, base + ".cost_unused"));
  if (const Tree* t = params.Find("class_reduction")) {
    if (t->kind() != Tree::Kind::kBool)
      throw InputError(PathOr(*t, base + ".class_reduction"), "true or false", t->Describe());
    o.class_reduction = t->AsBool();
  }
  if (const Tree* t = params.Find("nearest_members")) {
    if (t->kind() != Tree::Kind::kBool)
      throw InputError(PathOr(*t, base + ".nearest_members"), "true or false", t->Describe());
    o.nearest_members = t->AsBool();
  }
  if (const Tree* t = params.Find("max_candidates")) {
    if (t->kind() != Tree::Kind::kNumber)
      throw InputError(PathOr(*t, base + ".max_candidates"), "a whole number in [1, 1e12]",
                       t->Describe());
    const double v = t->AsNumber();
    if (v != std::floor(v) || v < 1 || v > 1e12) {
      throw InputError(PathOr(*t, base + ".max_candidates"), "a whole number in [1, 1e12]",
                       t->Describe());
    }
    o.max_candidates = static_cast<long long>(v);
  }
  return o;
}

std::vector<ParamSpec> VigAdamsParamSpecs() {
  return {
      {"k", "integer", "3", "[1, 64]", "maximum coalition size"},
      {"window", "number", "0.05", "[0, 1]",
       "stage 2 keeps the pairs whose value is within this fraction of the best value"},
      {"balance", "bool|number", "true", "true|false|[0, 1]",
       "rank the window by the balance coefficient (eq. 3); false ranks by value; a number w "
       "ranks by w*BC + (1-w)*e/e_max (extension)"},
      {"ftc.enabled", "bool", "false (true when an ftc map is given)", "true|false",
       "rank the window by the fault-tolerance coefficient (eq. 18) instead"},
      {"ftc.w_balance", "number", "0.5", "[0, 1]", "w1 of eq. 18 (w2 = 1 - w1)"},
      {"ftc.lambda", "number", "0.5", "(0, 1]", "lambda of the size function, eq. 19"},
      {"ftc.size_function", "enum", "increasing", "increasing|decreasing",
       "f(n) = 1 - exp(-lambda n) favours larger coalitions; -f(n) smaller ones (Fig. 4)"},
      {"cost_unused", "number|map", "1", ">= 0",
       "cost per unit of unutilised capability: a scalar on the task's required dimensions, or "
       "a map dimension -> cost; a task's params.cost_unused overrides it"},
      {"class_reduction", "bool", "true", "true|false",
       "enumerate multisets of interchangeable robots (section IV-D) instead of subsets"},
      {"nearest_members", "bool", "true", "true|false",
       "of interchangeable robots, send the nearest the task's place (false: the lowest indices), "
       "and break equal keys towards the nearer coalition"},
      {"max_candidates", "integer", "20000000", "[1, 1e12]",
       "refuse a stage-1 enumeration larger than this"},
  };
}

// ---------------------------------------------------------- the paper's steps

std::vector<ResourceSpace::Dimension> VigAdams::Dimensions(const ResourceSpace& space) {
  if (!space.dimensions.empty() || space.kinds.empty()) return space.dimensions;
  std::vector<ResourceKind> kinds = space.kinds;
  std::stable_sort(kinds.begin(), kinds.end(), [](const ResourceKind& a, const ResourceKind& b) {
    return a.rarity != b.rarity ? a.rarity < b.rarity : a.name < b.name;
  });
  std::vector<ResourceSpace::Dimension> dims;
  for (const ResourceKind& kind : kinds) {
    dims.push_back({kind.name, Combine::kSum, 0});
    for (const AttributeSpec& a : kind.attributes) {
      dims.push_back({kind.name + "." + a.name, a.combine, a.max});
    }
  }
  return dims;
}

std::vector<double> VigAdams::CapabilityVector(const ResourceSpace& space,
                                               const std::vector<ResourceSpace::Dimension>& dims,
                                               const Robot& robot) {
  std::vector<double> caps(dims.size(), 0.0);
  if (space.kinds.empty()) {
    for (size_t u = 0; u < dims.size() && u < robot.resources.size(); ++u)
      caps[u] = robot.resources[u];
    return caps;
  }
  for (size_t u = 0; u < dims.size(); ++u) {
    const std::string& name = dims[u].name;
    const size_t dot = name.find('.');
    const std::string kind = dot == std::string::npos ? name : name.substr(0, dot);
    bool first = true;
    double value = 0;
    for (const Device& d : robot.devices) {
      if (d.kind != kind) continue;
      if (dot == std::string::npos) {
        value += 1;
        continue;
      }
      const double a = d.Amount(name.substr(dot + 1));
      switch (dims[u].combine) {
        case Combine::kSum:
          value += a;
          break;
        case Combine::kMax:
          value = first ? a : std::max(value, a);
          break;
        case Combine::kMin:
          value = first ? a : std::min(value, a);
          break;
      }
      first = false;
    }
    caps[u] = value;
  }
  return caps;
}

std::vector<double> VigAdams::CoalitionCapabilities(
    const std::vector<ResourceSpace::Dimension>& dims,
    const std::vector<std::vector<double>>& members) {
  std::vector<double> caps(dims.size(), 0.0);
  for (size_t u = 0; u < dims.size(); ++u) {
    for (size_t i = 0; i < members.size(); ++i) {
      const double v = members[i][u];
      switch (dims[u].combine) {
        case Combine::kSum:
          caps[u] += v;
          break;
        case Combine::kMax:
          caps[u] = i == 0 ? v : std::max(caps[u], v);
          break;
        case Combine::kMin:
          caps[u] = i == 0 ? v : std::min(caps[u], v);
          break;
      }
    }
  }
  return caps;
}

std::vector<double> VigAdams::RequirementVector(const std::vector<ResourceSpace::Dimension>& dims,
                                                const Task& task) {
  std::vector<double> req(dims.size(), 0.0);
  for (size_t u = 0; u < dims.size() && u < task.coalition_requires.size(); ++u) {
    req[u] = task.coalition_requires[u];
  }
  // A slot that devices of several kinds may fill (a role's information
  // need: own pose from gps or odometry) asks for no one kind: the
  // requirement vector is a necessary condition, and the CSP (step c) fills
  // such a slot exactly.
  std::map<std::string, int> slots_per_kind;
  for (const Need& need : task.needs) {
    if (!need.alternatives.empty()) continue;
    slots_per_kind[need.kind] += need.slot.empty() ? need.count : 1;
  }
  for (size_t u = 0; u < dims.size(); ++u) {
    auto it = slots_per_kind.find(dims[u].name);
    if (it != slots_per_kind.end()) req[u] = std::max(req[u], static_cast<double>(it->second));
  }
  return req;
}

double VigAdams::ExpectedNetOutcome(double task_value,
                                    const std::vector<ResourceSpace::Dimension>& dims,
                                    const std::vector<double>& coalition,
                                    const std::vector<double>& requirement,
                                    const UnusedCost& cost) {
  return task_value -
         UnusedCostOf(coalition, requirement, CostVector(dims, requirement, cost, "cost_unused"));
}

std::vector<double> VigAdams::NetContributions(double task_value,
                                               const std::vector<std::vector<double>>& members,
                                               const std::vector<double>& coalition,
                                               const std::vector<double>& requirement) {
  const size_t n = members.size();
  std::vector<double> share(n, 0.0);
  int dims_used = 0;
  for (size_t u = 0; u < coalition.size(); ++u) {
    if (requirement[u] <= 0) continue;
    double total = 0;
    for (const auto& m : members) total += m[u];
    if (total <= 0) continue;
    ++dims_used;
    for (size_t i = 0; i < n; ++i) share[i] += members[i][u] / total;
  }
  std::vector<double> r(n);
  for (size_t i = 0; i < n; ++i) {
    r[i] = task_value * (dims_used == 0 ? 1.0 / static_cast<double>(n) : share[i] / dims_used);
  }
  return r;
}

double VigAdams::BalanceCoefficient(const std::vector<double>& contributions, double task_value) {
  const double n = static_cast<double>(contributions.size());
  if (contributions.empty() || task_value <= 0) return 0;
  // (prod r_i) / (T/n)^n, as a product of ratios so that large n cannot overflow.
  double bc = 1;
  for (double r : contributions) bc *= r / (task_value / n);
  return bc;
}

double VigAdams::SizeFunction(int n, double lambda, SizeFunctionKind kind) {
  const double f = 1.0 - std::exp(-lambda * static_cast<double>(n));
  return kind == SizeFunctionKind::kIncreasing ? f : -f;
}

double VigAdams::FaultToleranceCoefficient(double balance, int n, double w_balance, double lambda,
                                           SizeFunctionKind kind) {
  return w_balance * balance + (1.0 - w_balance) * SizeFunction(n, lambda, kind);
}

// ---------------------------------------------------------------- the method

Result VigAdams::Allocate(const Problem& problem, const Tree& params) const {
  return Allocate(problem, VigAdamsOptions::FromParams(params));
}

Result VigAdams::Allocate(const Problem& problem, const VigAdamsOptions& opt) const {
  Result result;
  result.method = "vig-adams";
  const auto dims = Dimensions(problem.space);
  const int n_robots = static_cast<int>(problem.robots.size());
  const int n_tasks = static_cast<int>(problem.tasks.size());

  std::vector<std::vector<double>> robot_caps(n_robots);
  for (int r = 0; r < n_robots; ++r)
    robot_caps[r] = CapabilityVector(problem.space, dims, problem.robots[r]);

  // Robot classes (section IV-D), in order of their lowest member.
  std::vector<RobotClass> classes;
  {
    std::vector<std::string> keys;
    for (int r = 0; r < n_robots; ++r) {
      if (problem.robots[r].busy) continue;
      const std::string key =
          opt.class_reduction ? ClassKey(problem, r, robot_caps[r]) : std::to_string(r);
      size_t c = 0;
      while (c < keys.size() && keys[c] != key) ++c;
      if (c == keys.size()) {
        keys.push_back(key);
        classes.push_back({{}, robot_caps[r]});
      }
      classes[c].members.push_back(r);
    }
  }
  std::vector<int> capacity;
  int n_available = 0;
  for (const RobotClass& c : classes) {
    capacity.push_back(std::min<int>(static_cast<int>(c.members.size()), opt.k));
    n_available += static_cast<int>(c.members.size());
  }
  const double count = CountCandidates(capacity, opt.k);
  if (count > static_cast<double>(opt.max_candidates)) {
    throw InputError("allocation.params.k",
                     "a k giving at most " + std::to_string(opt.max_candidates) +
                         " stage-1 coalitions (lower k, or class_reduction: true)",
                     "k = " + std::to_string(opt.k) + " giving " + Fmt(count) + " coalitions of " +
                         std::to_string(classes.size()) + " robot classes");
  }

  // Per-task requirement vectors and cost vectors.
  std::vector<std::vector<double>> requirement(n_tasks), cost(n_tasks), robot_req(n_tasks);
  for (int t = 0; t < n_tasks; ++t) {
    const Task& task = problem.tasks[t];
    requirement[t] = RequirementVector(dims, task);
    UnusedCost task_cost = opt.cost_unused;
    std::string cost_path = "allocation.params.cost_unused";
    if (const Tree* c = task.params.is_map() ? task.params.Find("cost_unused") : nullptr) {
      cost_path = PathOr(*c, "tasks[" + std::to_string(t) + "].params.cost_unused");
      task_cost = ParseUnusedCost(*c, cost_path);
    }
    cost[t] = CostVector(dims, requirement[t], task_cost, cost_path);
    robot_req[t].assign(dims.size(), 0.0);
    for (size_t u = 0; u < dims.size() && u < task.robot_requires.size(); ++u)
      robot_req[t][u] = task.robot_requires[u];
  }

  // The coalition-independent part of each task's CSP, built once (and
  // checked: a constraint naming an unknown slot is bad input).
  std::vector<LocationalCsp> csp_work;
  for (int t = 0; t < n_tasks; ++t) csp_work.push_back(LocationalCspTemplate(problem, t));

  // ---- Stage 1: preliminary coalition evaluation.
  std::vector<Candidate> candidates;
  std::vector<std::pair<int, int>> all_parts;
  std::vector<PairEval> all_pairs;
  const auto parts_of = [&](const Candidate& c) {
    return Parts(all_parts.data() + c.parts_begin, static_cast<size_t>(c.parts_len));
  };
  const auto pair_of = [&](const Candidate& c, int i) -> PairEval& {
    return all_pairs[static_cast<size_t>(c.pairs_begin + i)];
  };
  std::vector<double> caps(dims.size());
  std::vector<PairEval> pairs_buf;
  long long ac_runs = 0, ac_rejects = 0, ac_revisions = 0;
  std::vector<long long> feasible_per_task(n_tasks, 0);
  std::vector<int> best_per_task(n_tasks, -1);
  std::vector<std::pair<int, int>> parts;
  std::vector<long long> per_class_load(classes.size(), 0);
  long long member_evaluations = 0;
  // Step 1: B_C of `parts`, combined class by class (a class of c identical
  // robots adds c times its vector under the sum rule).
  auto combine_caps = [&]() {
    std::fill(caps.begin(), caps.end(), 0.0);
    for (size_t u = 0; u < dims.size(); ++u) {
      bool first = true;
      for (const auto& [cls, cnt] : parts) {
        const double v = classes[cls].caps[u];
        switch (dims[u].combine) {
          case Combine::kSum:
            caps[u] += cnt * v;
            break;
          case Combine::kMax:
            caps[u] = first ? v : std::max(caps[u], v);
            break;
          case Combine::kMin:
            caps[u] = first ? v : std::min(caps[u], v);
            break;
        }
        first = false;
      }
    }
  };
  // Steps 2a-d for the coalition `parts` with B_C `coal`, over `tasks`.
  // `screened`: the pruned enumeration has already checked steps a-b (and
  // the size limit) for these tasks, and counts the evaluations itself.
  auto evaluate_tasks = [&](int size, const std::vector<double>& coal, std::span<const int> tasks,
                            bool screened) {
    const Parts view(parts.data(), parts.size());
    pairs_buf.clear();
    std::vector<int> concrete;
    for (const int t : tasks) {  // step 2
      const Task& task = problem.tasks[t];
      if (!screened) {
        ++result.stats.evaluated;
        if (task.max_size > 0 && size > task.max_size) continue;
        bool covers = true;  // steps a-b
        for (size_t u = 0; u < dims.size() && covers; ++u) {
          if (requirement[t][u] > 0 && Greater(requirement[t][u], coal[u])) covers = false;
        }
        for (const auto& [cls, cnt] : parts) {
          covers = covers && task.Reaches(classes[cls].members.front());
          for (size_t u = 0; u < dims.size() && covers; ++u) {
            if (robot_req[t][u] > 0 && Greater(robot_req[t][u], classes[cls].caps[u]))
              covers = false;
          }
        }
        if (!covers) continue;
      }
      if (!task.needs.empty()) {  // step c: arc consistency
        if (concrete.empty()) concrete = Concretize(view, classes);
        LocationalCsp& csp = csp_work[t];
        FillCspDomains(problem, t, concrete, csp);
        ++ac_runs;
        if (!EnforceArcConsistency(csp, &ac_revisions)) {
          ++ac_rejects;
          continue;
        }
      }
      ++result.stats.feasible;
      ++feasible_per_task[t];
      PairEval pair;  // step d
      pair.task = t;
      pair.e = task.value - UnusedCostOf(coal, requirement[t], cost[t]);
      if (pair.e <= 0) continue;  // never beneficial: stage 2 would skip it
      pairs_buf.push_back(pair);
    }
    if (!screened) {
      ++result.stats.generated;
      // Section IV-A: every member evaluates the coalition (no stage-1 messages).
      for (const auto& [cls, cnt] : parts) {
        ++per_class_load[cls];
        member_evaluations += cnt;
      }
    }
    if (!pairs_buf.empty()) {
      const int idx = static_cast<int>(candidates.size());
      for (const PairEval& p : pairs_buf) {
        const int b = best_per_task[p.task];
        if (b < 0) {
          best_per_task[p.task] = idx;
          continue;
        }
        for (int i = 0; i < candidates[b].pairs_len; ++i) {
          const PairEval& q = pair_of(candidates[b], i);
          if (q.task == p.task && Greater(p.e, q.e)) best_per_task[p.task] = idx;
        }
      }
      Candidate cand;
      cand.parts_begin = static_cast<int>(all_parts.size());
      cand.parts_len = static_cast<int>(parts.size());
      cand.size = size;
      cand.pairs_begin = static_cast<int>(all_pairs.size());
      cand.pairs_len = static_cast<int>(pairs_buf.size());
      all_parts.insert(all_parts.end(), parts.begin(), parts.end());
      all_pairs.insert(all_pairs.end(), pairs_buf.begin(), pairs_buf.end());
      candidates.push_back(cand);
    }
  };
  // Enumerate the class multisets of size 1..k, smaller coalitions first.
  if (opt.reference_search) {
    std::vector<int> every_task(n_tasks);
    for (int t = 0; t < n_tasks; ++t) every_task[t] = t;
    for (int size = 1; size <= opt.k; ++size) {
      auto recurse = [&](auto&& self, int cls, int remaining) -> void {
        if (remaining == 0) {
          combine_caps();
          evaluate_tasks(size, caps, every_task, false);
          return;
        }
        if (cls == static_cast<int>(classes.size())) return;
        for (int c = std::min(remaining, capacity[cls]); c >= 0; --c) {
          if (c > 0) parts.emplace_back(cls, c);
          self(self, cls + 1, remaining - c);
          if (c > 0) parts.pop_back();
        }
      };
      recurse(recurse, 0, size);
    }
  } else {
    const CoalitionScreen screen(problem, dims, classes, requirement, robot_req);
    screen.Enumerate(opt.k, capacity, parts,
                     [&](int size, const std::vector<double>& coal, std::span<const int> tasks) {
                       evaluate_tasks(size, coal, tasks, true);
                     });
    // The tallies of the paper's stage 1, which forms every multiset: the
    // screen leaves out whole subtrees it proves infeasible for every task.
    const EnumerationCounts counts = CountEnumeration(capacity, opt.k);
    result.stats.generated = static_cast<long long>(counts.coalitions);
    result.stats.evaluated += result.stats.generated * n_tasks;
    member_evaluations = static_cast<long long>(counts.member_evaluations);
    for (size_t c = 0; c < classes.size(); ++c)
      per_class_load[c] = static_cast<long long>(counts.per_class[c]);
  }
  for (int t = 0; t < n_tasks; ++t) {
    TraceEntry entry{"stage 1", t, {}, "kept", "", 0};
    if (best_per_task[t] < 0) {
      entry.verdict = "dropped";
      entry.why =
          feasible_per_task[t] == 0
              ? "no coalition of at most k robots covers the task and passes arc consistency"
              : std::to_string(feasible_per_task[t]) +
                    " feasible coalitions, none beneficial (e <= 0)";
    } else {
      const Candidate& b = candidates[best_per_task[t]];
      entry.robots = Concretize(parts_of(b), classes);
      for (int i = 0; i < b.pairs_len; ++i) {
        if (pair_of(b, i).task == t) entry.score = pair_of(b, i).e;
      }
      entry.why = std::to_string(feasible_per_task[t]) +
                  " feasible coalitions; best e = " + Fmt(entry.score);
    }
    result.trace.push_back(entry);
  }
  result.stats.extra["stage1.coalitions_with_a_feasible_task"] =
      static_cast<double>(candidates.size());
  result.stats.extra["csp.arc_consistency_runs"] = static_cast<double>(ac_runs);
  result.stats.extra["csp.arc_consistency_rejects"] = static_cast<double>(ac_rejects);
  result.stats.extra["csp.arc_revisions"] = static_cast<double>(ac_revisions);
  result.stats.extra["stage1.member_evaluations"] = static_cast<double>(member_evaluations);
  result.stats.extra["stage1.max_coalitions_per_agent"] =
      per_class_load.empty()
          ? 0.0
          : static_cast<double>(*std::max_element(per_class_load.begin(), per_class_load.end()));
  {
    // Eq. 1 and eq. 2 for n identical robots: coalitions per agent with the
    // Shehory-Kraus split (perfect distribution) and with Vig and Adams's
    // "evaluate the coalitions you are a member of".
    double with = 0, without = 0, binom_n = 1, binom_n1 = 1;
    const int n = n_available;
    for (int w = 1; w <= opt.k && w <= n; ++w) {
      binom_n = binom_n * (n - w + 1) / w;
      with += binom_n;
    }
    for (int w = 0; w <= opt.k - 1 && w <= n - 1; ++w) {
      if (w > 0) binom_n1 = binom_n1 * (n - w) / w;
      without += binom_n1;
    }
    result.stats.extra["eq1.coalitions_per_agent_split"] = n > 0 ? with / n : 0;
    result.stats.extra["eq2.coalitions_per_agent_member"] = n > 0 ? without : 0;
  }

  // ---- Stage 2: final coalition formation.
  std::vector<bool> task_alive(n_tasks, true);
  int tasks_left = n_tasks;
  long long false_positives = 0, csp_nodes = 0, role_rejects = 0;
  std::vector<std::string> role_why(n_tasks);  // the first role binding refusal per task
  const long long round1_bytes = 12 + 8;
  const long long round2_bytes = 12 + 4 + (n_robots + 7) / 8 + 8 + 8;
  int iteration = 1;
  struct Live {
    int cand;
    int pair;
  };
  struct Ranked {
    int cand;
    int pair;
    double key;
    double bc;
    double ftc;
    double distance;  // the members' summed distance to the task's place (NearestMembers)
    std::vector<int> robots;
  };
  std::vector<Live> h_ct;     // kept across iterations: its capacity is reused
  std::vector<Ranked> window;
  std::vector<int> open_candidates(candidates.size());
  for (size_t ci = 0; ci < candidates.size(); ++ci) open_candidates[ci] = static_cast<int>(ci);
  while (tasks_left > 0) {
    int active = 0;
    for (const RobotClass& c : classes) active += static_cast<int>(c.members.size());
    if (active == 0) break;
    const long long fanout = static_cast<long long>(active) * (active - 1);
    const std::string it_key = "stage2.iteration" + std::to_string(iteration);
    // Step 1 (round 1: every agent broadcasts its best value): H_CT holds each
    // live coalition's best live task.
    h_ct.clear();
    for (const int ci : open_candidates) {
      Candidate& c = candidates[ci];
      if (!Alive(parts_of(c), classes)) continue;
      if (!opt.reference_search) {
        // Pairs of formed tasks and false positives are skipped below for
        // good: drop them, in order, so later iterations do not see them.
        int kept = 0;
        for (int pi = 0; pi < c.pairs_len; ++pi) {
          const PairEval& p = pair_of(c, pi);
          if (!p.dead && task_alive[p.task]) pair_of(c, kept++) = p;
        }
        c.pairs_len = kept;
      }
      int best = -1;
      for (int pi = 0; pi < c.pairs_len; ++pi) {
        const PairEval& p = pair_of(c, pi);
        if (p.dead || !task_alive[p.task] || p.e <= 0) continue;
        if (best < 0 || Greater(p.e, pair_of(c, best).e)) best = pi;
      }
      if (best >= 0) h_ct.push_back({ci, best});
    }
    if (!opt.reference_search) {
      // Robots and tasks only leave and dead pairs stay dead: a coalition
      // missing from H_CT now is missing from it for good.
      open_candidates.clear();
      for (const Live& l : h_ct) open_candidates.push_back(l.cand);
    }
    result.stats.messages += fanout;
    result.stats.message_bytes += fanout * round1_bytes;
    result.stats.extra[it_key + ".messages"] += static_cast<double>(fanout);
    result.stats.extra[it_key + ".bytes"] += static_cast<double>(fanout * round1_bytes);
    if (h_ct.empty()) break;  // none of the possible coalitions is beneficial
    double e_max = 0;
    int max_at = -1;
    for (int i = 0; i < static_cast<int>(h_ct.size()); ++i) {
      const double e = pair_of(candidates[h_ct[i].cand], h_ct[i].pair).e;
      if (max_at < 0 || Greater(e, e_max)) {
        e_max = e;
        max_at = i;
      }
    }
    // Step 2: the window around e_max.
    const double threshold = e_max * (1.0 - opt.window);
    window.clear();
    NearestMembers nearest(problem, classes, opt.nearest_members);
    for (const Live& l : h_ct) {
      const PairEval& p = pair_of(candidates[l.cand], l.pair);
      if (Greater(threshold, p.e)) continue;
      double key = p.e;  // plain Shehory-Kraus
      const Candidate& c = candidates[l.cand];
      const double bc = ClassBalance(parts_of(c), classes, requirement[p.task],
                                     problem.tasks[p.task].value, c.size);  // eq. 3
      const double ftc = opt.ftc ? FaultToleranceCoefficient(bc, c.size, opt.w_balance, opt.lambda,
                                                             opt.size_function)
                                 : 0.0;
      if (opt.ftc) {
        key = ftc;  // eq. 18
      } else if (opt.balance > 0) {
        key = opt.balance * bc + (1.0 - opt.balance) * p.e / e_max;  // step 3
      }
      window.push_back({l.cand, l.pair, key, bc, ftc, nearest.Distance(parts_of(c), p.task), {}});
      if (opt.reference_search) window.back().robots = nearest.Members(parts_of(c), p.task);
    }
    // Steps 4-5 (round 2): the window pair with the highest key; ties go to
    // the higher value, then the smaller coalition, then the one nearer the
    // task's place (summed distance: ours, the paper is silent), then the
    // lower robot indices, then the lower task index.
    auto better = [&](const Ranked& a, const Ranked& b) {
      const PairEval& pa = pair_of(candidates[a.cand], a.pair);
      const PairEval& pb = pair_of(candidates[b.cand], b.pair);
      if (Greater(a.key, b.key)) return true;
      if (Greater(b.key, a.key)) return false;
      if (Greater(pa.e, pb.e)) return true;
      if (Greater(pb.e, pa.e)) return false;
      const Candidate& ca = candidates[a.cand];
      const Candidate& cb = candidates[b.cand];
      if (ca.size != cb.size) return ca.size < cb.size;
      if (Greater(b.distance, a.distance)) return true;
      if (Greater(a.distance, b.distance)) return false;
      const std::vector<int> ra = nearest.Members(parts_of(ca), pa.task);
      const std::vector<int> rb = nearest.Members(parts_of(cb), pb.task);
      if (ra != rb) return ra < rb;
      return pa.task < pb.task;
    };
    const size_t kMaxWindowTrace = 20;
    if (opt.reference_search) {
      std::sort(window.begin(), window.end(), better);
    } else {  // only the top of the window is chosen and traced
      const size_t top = std::min(window.size(), kMaxWindowTrace);
      std::partial_sort(window.begin(), window.begin() + static_cast<std::ptrdiff_t>(top),
                        window.end(), better);
      for (size_t i = 0; i < top; ++i) {
        const Ranked& w = window[i];
        window[i].robots = nearest.Members(parts_of(candidates[w.cand]), pair_of(candidates[w.cand], w.pair).task);
      }
    }
    result.stats.messages += fanout;
    result.stats.message_bytes += fanout * round2_bytes;
    result.stats.extra[it_key + ".messages"] += static_cast<double>(fanout);
    result.stats.extra[it_key + ".bytes"] += static_cast<double>(fanout * round2_bytes);
    {
      const Live& m = h_ct[max_at];
      result.trace.push_back({"stage 2", pair_of(candidates[m.cand], m.pair).task,
                              Concretize(parts_of(candidates[m.cand]), classes), "e_max",
                              "iteration " + std::to_string(iteration) + ": best value " +
                                  Fmt(e_max) + ", window keeps e >= " + Fmt(threshold) + " (" +
                                  std::to_string(window.size()) + " pairs)",
                              e_max});
    }
    for (size_t i = 0; i < window.size() && i < kMaxWindowTrace; ++i) {
      const PairEval& p = pair_of(candidates[window[i].cand], window[i].pair);
      result.trace.push_back({"window", p.task, window[i].robots, i == 0 ? "top" : "kept",
                              "e = " + Fmt(p.e) + ", BC = " + Fmt(window[i].bc) +
                                  (opt.ftc ? ", FTC = " + Fmt(window[i].ftc) : ""),
                              window[i].key});
    }
    if (window.size() > kMaxWindowTrace) {
      result.trace.push_back(
          {"window",
           -1,
           {},
           "kept",
           std::to_string(window.size() - kMaxWindowTrace) + " more pairs not listed",
           0});
    }
    const Ranked& chosen = window.front();
    PairEval& pick = pair_of(candidates[chosen.cand], chosen.pair);
    const Task& task = problem.tasks[pick.task];
    // The full CSP solve of the chosen coalition (section IV-B).
    std::map<std::string, int> slots;
    if (!task.needs.empty()) {
      LocationalCsp csp = BuildLocationalCsp(problem, pick.task, chosen.robots);
      const auto solution = SolveLocationalCsp(csp, &csp_nodes);
      if (!solution) {
        ++false_positives;
        pick.dead = true;
        result.trace.push_back({"csp", pick.task, chosen.robots, "dropped",
                                "false positive: arc consistent, but no assignment of the slots "
                                "exists; the next best pair is chosen",
                                pick.e});
        continue;
      }
      std::string why;
      for (size_t v = 0; v < csp.variables.size(); ++v) {
        const int r = (*solution)[v].robot;
        if (!csp.variables[v].anonymous) slots[csp.variables[v].name] = r;
        why += (why.empty() ? "" : ", ") + csp.variables[v].name + " = " + problem.robots[r].id;
      }
      result.trace.push_back({"csp", pick.task, chosen.robots, "kept", "solved: " + why, pick.e});
    }
    // The CSP over the task's roles (BindRoles), which the paper's slots
    // cannot say (each pusher sees the box; a follower's chain of sightings
    // to a member with gps): a pair whose members cannot play the roles goes
    // as a false positive does, and the next best pair is chosen, so the
    // common binding after the method never drops a vig-adams coalition.
    if (!task.roles.empty()) {
      if (const RoleBinding b = BindRoles(problem, pick.task, chosen.robots); !b.ok) {
        ++role_rejects;
        if (role_why[pick.task].empty()) role_why[pick.task] = b.why;
        pick.dead = true;
        result.trace.push_back({"role binding", pick.task, chosen.robots, "dropped",
                                b.why + "; the next best pair is chosen", pick.e});
        continue;
      }
    }
    Assignment a;
    a.task = pick.task;
    a.robots = chosen.robots;
    a.score = pick.e;
    a.score_name = "expected net outcome (task value - cost of unutilised resources)";
    a.slots = std::move(slots);
    a.details["net_value"] = pick.e;
    a.details["value"] = task.value;
    a.details["unused_cost"] = task.value - pick.e;
    a.details["balance"] = chosen.bc;
    if (opt.ftc) a.details["ftc"] = chosen.ftc;
    a.details["key"] = chosen.key;
    a.details["iteration"] = iteration;
    // The same figures by task id, so that problem files can check them.
    result.stats.extra["balance." + task.id] = chosen.bc;
    if (opt.ftc) result.stats.extra["ftc." + task.id] = chosen.ftc;
    result.stats.extra["net_value." + task.id] = pick.e;
    result.trace.push_back({"stage 2", pick.task, a.robots, "selected",
                            "iteration " + std::to_string(iteration) + ": " +
                                Join(a.robots, problem) + " forms for " + task.id,
                            chosen.key});
    result.assignments.push_back(std::move(a));
    // Steps 6-8: the members join; coalitions with them and the task are deleted.
    for (int r : chosen.robots) {
      for (RobotClass& c : classes) {
        auto it = std::find(c.members.begin(), c.members.end(), r);
        if (it != c.members.end()) c.members.erase(it);
      }
    }
    task_alive[pick.task] = false;
    --tasks_left;
    ++iteration;
  }
  result.stats.extra["csp.false_positives"] = static_cast<double>(false_positives);
  result.stats.extra["role_binding.rejects"] = static_cast<double>(role_rejects);
  result.stats.extra["csp.search_nodes"] = static_cast<double>(csp_nodes);
  for (int t = 0; t < n_tasks; ++t) {
    if (!task_alive[t]) continue;
    std::string why =
        feasible_per_task[t] == 0
            ? "no coalition of at most k robots meets the requirements and locational constraints"
            : "no beneficial coalition left among the remaining robots";
    if (!role_why[t].empty())
      why += " (the best cannot play the task's roles: " + role_why[t] + ")";
    result.unassigned.push_back({t, why});
  }
  std::vector<bool> used(n_robots, false);
  for (const Assignment& a : result.assignments) {
    for (int r : a.robots) used[r] = true;
  }
  for (int r = 0; r < n_robots; ++r) {
    if (!used[r]) result.idle.push_back(r);
  }
  return result;
}

void RegisterVigAdams(Registry& registry) {
  registry.Register({"vig-adams",
                     "Vig and Adams: Shehory-Kraus coalition formation modified for robots "
                     "(CSP locational constraints, balance and fault-tolerance coefficients)",
                     VigAdamsParamSpecs(), [] { return std::make_unique<VigAdams>(); },
                     [](const Problem& problem, const Tree& params) {
                       VigAdamsOptions::FromParams(params);
                       for (size_t t = 0; t < problem.tasks.size(); ++t) {
                         const Tree& tp = problem.tasks[t].params;
                         if (const Tree* c = tp.is_map() ? tp.Find("cost_unused") : nullptr) {
                           ParseUnusedCost(*c, PathOr(*c, "tasks[" + std::to_string(t) +
                                                              "].params.cost_unused"));
                         }
                       }
                     }});
}

}  // namespace coalesce::allocation
