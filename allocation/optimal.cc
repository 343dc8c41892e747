// Method `optimal`: the exact optimum of total task value over disjoint
// coalitions (each robot in at most one coalition, each task served at most
// once), feasibility judged by MeetsTask.
//
// Step 1 (EnumerateMinimalCoalitions): per task, the inclusion-minimal
// feasible coalitions, smallest first. A superset of a feasible coalition adds
// nothing to the total value (values belong to tasks, not coalitions) and only
// uses more robots, so an optimum built from minimal coalitions always exists.
// Robots that are busy or fail the task's robot_requires can never be members
// and are left out before enumerating, as are robots that contribute to none
// of the task's needs and summed or maximal requirements (CanContribute).
// Step 2 (SearchAssignments): depth-first branch and bound over the tasks in
// index order; each task takes one of its candidates disjoint from the robots
// used so far, or none. Bound: the value so far plus the values of the later
// tasks that still have a disjoint candidate.
// Ties: the larger total value wins; then fewer robots in total; then the
// first found, i.e. the lexicographically smallest choice sequence (task 0's
// coalition by size then robot indices, then task 1's, ...; "none" last).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>

#include "allocation/method.h"
#include "allocation/requirements.h"

namespace coalesce::allocation {
namespace {

struct Candidate {
  std::vector<int> robots;  // sorted
  std::map<std::string, int> slots;
};

class OptimalMethod : public Method {
 public:
  Result Allocate(const Problem& problem, const Tree& params) const override;
};

struct Search {
  const Problem* problem = nullptr;
  std::vector<std::vector<Candidate>> candidates;  // per task
  long long node_limit = 0;
  long long nodes = 0;
  bool limit_hit = false;

  std::vector<char> used;
  std::vector<int> current;  // candidate index per task, -1 none
  double current_value = 0;
  int current_robots = 0;

  bool have_best = false;
  std::vector<int> best;
  double best_value = 0;
  int best_robots = 0;

  bool Disjoint(const Candidate& c) const {
    for (int r : c.robots) {
      if (used[r]) return false;
    }
    return true;
  }

  double Bound(size_t t) const {
    double b = 0;
    for (size_t u = t; u < candidates.size(); ++u) {
      for (const Candidate& c : candidates[u]) {
        if (Disjoint(c)) {
          b += problem->tasks[u].value;
          break;
        }
      }
    }
    return b;
  }

  static bool Better(double v, int robots, double best_v, int best_r) {
    const double eps = 1e-9 * (1 + std::fabs(best_v));
    if (v > best_v + eps) return true;
    if (v < best_v - eps) return false;
    return robots < best_r;
  }

  void Run(size_t t) {
    if (limit_hit) return;
    if (++nodes > node_limit) {
      limit_hit = true;
      return;
    }
    if (t == candidates.size()) {
      if (!have_best || Better(current_value, current_robots, best_value, best_robots)) {
        have_best = true;
        best = current;
        best_value = current_value;
        best_robots = current_robots;
      }
      return;
    }
    if (have_best) {
      const double bound = current_value + Bound(t);
      const double eps = 1e-9 * (1 + std::fabs(best_value));
      // No completion can beat the best in value, nor tie it with fewer robots.
      if (bound < best_value - eps) return;
      if (bound <= best_value + eps && current_robots >= best_robots) return;
    }
    const double value = problem->tasks[t].value;
    for (size_t c = 0; c < candidates[t].size(); ++c) {
      const Candidate& cand = candidates[t][c];
      if (!Disjoint(cand)) continue;
      for (int r : cand.robots) used[r] = 1;
      current[t] = static_cast<int>(c);
      current_value += value;
      current_robots += static_cast<int>(cand.robots.size());
      Run(t + 1);
      current_value -= value;
      current_robots -= static_cast<int>(cand.robots.size());
      current[t] = -1;
      for (int r : cand.robots) used[r] = 0;
      if (limit_hit) return;
    }
    Run(t + 1);
  }
};

bool ContainsAny(const std::vector<int>& subset, const std::vector<Candidate>& found) {
  for (const Candidate& c : found) {
    if (std::includes(subset.begin(), subset.end(), c.robots.begin(), c.robots.end())) return true;
  }
  return false;
}

// Whether a robot adds to a need or to a summed or maximal requirement of
// the task: a device filling a need, a positive value in a summed dimension,
// or a value reaching the requirement of a maximal dimension.
bool CanContribute(const Problem& problem, const Task& t, const Robot& robot) {
  for (const Need& need : t.needs) {
    for (const Device& d : robot.devices) {
      if (DeviceFillsNeed(d, need)) return true;
    }
  }
  const auto& dims = problem.space.dimensions;
  for (size_t d = 0; d < t.coalition_requires.size() && d < dims.size(); ++d) {
    const double req = t.coalition_requires[d];
    if (req <= 0) continue;
    if (dims[d].combine == Combine::kSum && robot.resources[d] > 0) return true;
    if (dims[d].combine == Combine::kMax && robot.resources[d] >= req) return true;
  }
  return false;
}

// Depth-first enumeration of the k-robot coalitions over `eligible` (in
// index order), for k = 1, 2, ...: so every feasible proper subset of a
// coalition has been found before it, and a coalition containing one is
// skipped as not minimal. A prefix is cut when it already contains a found
// coalition, or when even the best completion cannot meet a monotone part of
// the task (a relaxation, so never wrong): per summed dimension the prefix sum
// plus min(suffix sum, remaining slots x suffix maximum), per maximal
// dimension the larger of the prefix and suffix maxima, per need the
// qualifying devices likewise.
class CoalitionSearch {
 public:
  CoalitionSearch(const Problem& problem, int task, const std::vector<int>& eligible,
                  long long& budget, Stats& stats, std::vector<Candidate>& out)
      : problem_(problem), task_(task), eligible_(eligible), budget_(budget), stats_(stats),
        out_(out), n_(static_cast<int>(eligible.size())), use_masks_(n_ <= 64) {
    const Task& t = problem.tasks[task];
    const auto& dims = problem.space.dimensions;
    for (size_t d = 0; d < t.coalition_requires.size() && d < dims.size(); ++d) {
      if (t.coalition_requires[d] > 0 && dims[d].combine != Combine::kMin) {
        Bound b;
        b.sum = dims[d].combine == Combine::kSum;
        b.required = t.coalition_requires[d];
        for (int r : eligible) b.value.push_back(problem.robots[r].resources[d]);
        bounds_.push_back(std::move(b));
      }
    }
    for (const Need& need : t.needs) {
      Bound b;
      b.sum = true;
      b.required = need.count;
      for (int r : eligible) {
        int c = 0;
        for (const Device& dev : problem.robots[r].devices) c += DeviceFillsNeed(dev, need) ? 1 : 0;
        b.value.push_back(c);
      }
      bounds_.push_back(std::move(b));
    }
    for (Bound& b : bounds_) {
      b.suffix_sum.assign(n_ + 1, 0);
      b.suffix_max.assign(n_ + 1, 0);
      for (int p = n_ - 1; p >= 0; --p) {
        b.suffix_sum[p] = b.suffix_sum[p + 1] + b.value[p];
        b.suffix_max[p] = std::max(b.suffix_max[p + 1], b.value[p]);
      }
    }
  }

  // Enumerates the k-robot coalitions; false when the budget ran out.
  bool Run(int k) {
    k_ = k;
    positions_.assign(k, 0);
    levels_.assign(k + 1, std::vector<double>(bounds_.size(), 0.0));
    return Extend(0, 0, 0);
  }

 private:
  struct Bound {
    bool sum = true;      // sum: add up; otherwise the maximum
    double required = 0;
    std::vector<double> value;  // per eligible position
    std::vector<double> suffix_sum, suffix_max;
  };

  bool ContainsFound(int len, std::uint64_t mask) const {
    if (use_masks_) {
      for (std::uint64_t f : found_masks_) {
        if ((f & ~mask) == 0) return true;
      }
      return false;
    }
    std::vector<int> prefix;
    for (int i = 0; i < len; ++i) prefix.push_back(eligible_[positions_[i]]);
    return ContainsAny(prefix, out_);
  }

  // Whether `more` robots from positions >= from can still complete level `len`.
  bool Completable(int len, int from, int more) const {
    for (size_t i = 0; i < bounds_.size(); ++i) {
      const Bound& b = bounds_[i];
      const double have = levels_[len][i];
      double best;
      if (more == 0) {
        best = have;
      } else if (b.sum) {
        best = have + std::min(b.suffix_sum[from], more * b.suffix_max[from]);
      } else {
        best = std::max(have, b.suffix_max[from]);
      }
      // The tolerance only weakens the cut, against rounding in the sums.
      if (best + 1e-9 * (1 + b.required) < b.required) return false;
    }
    return true;
  }

  bool Extend(int len, int from, std::uint64_t mask) {
    if (len == k_) {
      ++stats_.evaluated;
      std::vector<int> subset(k_);
      for (int i = 0; i < k_; ++i) subset[i] = eligible_[positions_[i]];
      Candidate c;
      if (MeetsTask(problem_, task_, subset, nullptr, &c.slots)) {
        ++stats_.feasible;
        c.robots = std::move(subset);
        out_.push_back(std::move(c));
        found_masks_.push_back(mask);
      }
      return true;
    }
    for (int p = from; p <= n_ - (k_ - len); ++p) {
      if (--budget_ < 0) return false;
      ++stats_.generated;
      positions_[len] = p;
      const std::uint64_t m = use_masks_ ? (mask | (std::uint64_t{1} << p)) : 0;
      for (size_t i = 0; i < bounds_.size(); ++i) {
        const Bound& b = bounds_[i];
        levels_[len + 1][i] =
            b.sum ? levels_[len][i] + b.value[p] : std::max(levels_[len][i], b.value[p]);
      }
      if (ContainsFound(len + 1, m)) continue;
      if (!Completable(len + 1, p + 1, k_ - len - 1)) continue;
      if (!Extend(len + 1, p + 1, m)) return false;
    }
    return true;
  }

  const Problem& problem_;
  int task_;
  const std::vector<int>& eligible_;
  long long& budget_;
  Stats& stats_;
  std::vector<Candidate>& out_;
  int n_;
  bool use_masks_;
  int k_ = 0;
  std::vector<Bound> bounds_;
  std::vector<int> positions_;
  std::vector<std::vector<double>> levels_;  // per prefix length: sums or maxima per bound
  std::vector<std::uint64_t> found_masks_;
};

// Step 1. Returns false when the node budget ran out (the list may then miss
// coalitions).
bool EnumerateMinimalCoalitions(const Problem& problem, int task, int max_size,
                                long long& budget, Stats& stats, std::vector<Candidate>& out,
                                std::string& none_reason) {
  const Task& t = problem.tasks[task];
  const auto& dims = problem.space.dimensions;
  // When the task asks for a device or a summed or maximal resource, a robot
  // that contributes to none of them is in no inclusion-minimal feasible
  // coalition: dropping it keeps the slots filled, sums and maxima met,
  // minima no lower, and the coalition non-empty.
  bool has_monotone_requirement = !t.needs.empty();
  for (size_t d = 0; d < t.coalition_requires.size() && d < dims.size(); ++d) {
    if (t.coalition_requires[d] > 0 && dims[d].combine != Combine::kMin) {
      has_monotone_requirement = true;
    }
  }
  std::vector<int> eligible;
  int busy = 0, screened = 0, cut_off = 0;
  for (int r = 0; r < static_cast<int>(problem.robots.size()); ++r) {
    const Robot& robot = problem.robots[r];
    if (robot.busy) {
      ++busy;
      continue;
    }
    if (!t.Reaches(r)) {
      ++cut_off;
      continue;
    }
    bool ok = true;
    for (size_t d = 0; d < t.robot_requires.size() && d < dims.size(); ++d) {
      if (t.robot_requires[d] > 0 && robot.resources[d] < t.robot_requires[d]) ok = false;
    }
    if (!ok) {
      ++screened;
      continue;
    }
    if (has_monotone_requirement && !CanContribute(problem, t, robot)) continue;
    eligible.push_back(r);
  }
  const int n = static_cast<int>(eligible.size());
  int k_max = n;
  if (t.max_size > 0) k_max = std::min(k_max, t.max_size);
  if (max_size > 0) k_max = std::min(k_max, max_size);
  none_reason.clear();
  if (n == 0) {
    none_reason = "no eligible robot (" + std::to_string(busy) + " busy, " +
                  (cut_off > 0 ? std::to_string(cut_off) + " with no way to its place, " : "") +
                  std::to_string(screened) + " below robot_requires, the rest contribute "
                  "nothing)";
    return true;
  }
  CoalitionSearch search(problem, task, eligible, budget, stats, out);
  for (int k = 1; k <= k_max; ++k) {
    if (!search.Run(k)) return false;
  }
  if (out.empty()) {
    std::string why;
    MeetsTask(problem, task, eligible, &why);
    none_reason = "no feasible coalition of at most " + std::to_string(k_max) + " robots" +
                  (why.empty() ? "" : " (all eligible robots together: " + why + ")");
  }
  return true;
}

struct OptimalParams {
  int max_size = 0;
  long long node_limit = 5000000;
};

OptimalParams ParseOptimalParams(const Tree& params) {
  params.CheckKeys({"max_coalition_size", "node_limit"});
  OptimalParams p;
  if (params.Find("max_coalition_size") != nullptr) {
    p.max_size = static_cast<int>(params.At("max_coalition_size").AsInt(0, 1000000));
  }
  if (params.Find("node_limit") != nullptr) {
    p.node_limit = params.At("node_limit").AsInt(1, 1000000000000LL);
  }
  return p;
}

Result OptimalMethod::Allocate(const Problem& problem, const Tree& params) const {
  const OptimalParams parsed = ParseOptimalParams(params);
  const int max_size = parsed.max_size;
  const long long node_limit = parsed.node_limit;
  Result result;
  result.method = "optimal";
  Search search;
  search.problem = &problem;
  search.node_limit = node_limit;
  search.candidates.resize(problem.tasks.size());
  std::vector<std::string> none_reason(problem.tasks.size());
  long long budget = node_limit;
  bool complete = true;
  for (int t = 0; t < static_cast<int>(problem.tasks.size()); ++t) {
    if (!complete) {
      none_reason[t] = "not enumerated: node limit reached";
      continue;
    }
    complete = EnumerateMinimalCoalitions(problem, t, max_size, budget, result.stats,
                                          search.candidates[t], none_reason[t]);
    TraceEntry e;
    e.step = "step 1: minimal feasible coalitions";
    e.task = t;
    e.verdict = complete ? "enumerated" : "truncated";
    e.why = std::to_string(search.candidates[t].size()) + " inclusion-minimal feasible coalition(s)" +
            (none_reason[t].empty() ? "" : "; " + none_reason[t]);
    result.trace.push_back(e);
  }
  // The search gets what enumeration left of the budget.
  search.node_limit = std::max<long long>(budget, 1);
  search.used.assign(problem.robots.size(), 0);
  search.current.assign(problem.tasks.size(), -1);
  if (complete) search.Run(0);
  const bool proven = complete && !search.limit_hit;

  result.stats.extra["search_nodes"] = static_cast<double>(search.nodes);
  result.stats.extra["proven_optimal"] = proven ? 1 : 0;
  result.stats.extra["node_limit_hit"] = proven ? 0 : 1;
  if (search.have_best) {
    for (int t = 0; t < static_cast<int>(problem.tasks.size()); ++t) {
      const int c = search.best[t];
      if (c < 0) continue;
      const Candidate& cand = search.candidates[t][c];
      Assignment a;
      a.task = t;
      a.robots = cand.robots;
      a.score = problem.tasks[t].value;
      a.score_name = "value";
      a.slots = cand.slots;
      result.assignments.push_back(a);
      result.trace.push_back(
          {"step 2: branch and bound", t, cand.robots, "selected", "part of the best assignment",
           a.score});
    }
  }
  for (int t = 0; t < static_cast<int>(problem.tasks.size()); ++t) {
    if (search.have_best && search.best[t] >= 0) continue;
    std::string reason = none_reason[t];
    if (reason.empty()) {
      reason = problem.tasks[t].value <= 0
                   ? "value 0: serving it adds nothing"
                   : "its feasible coalitions need robots that serve more value elsewhere";
    }
    result.unassigned.push_back({t, reason});
  }
  if (!proven) {
    std::ostringstream os;
    os << "node limit " << node_limit << " reached: the result is the best found, "
       << "not proven optimal";
    result.trace.push_back({"step 2: branch and bound", -1, {}, "limit", os.str(), 0});
  }
  return result;
}

}  // namespace

void RegisterOptimal(Registry& registry) {
  registry.Register(MethodInfo{
      "optimal",
      "exact optimum of total task value over disjoint coalitions (minimal feasible coalitions, "
      "branch and bound)",
      {
          {"max_coalition_size", "integer", "0", "k >= 0 (0: only the tasks' max_size)",
           "largest coalition enumerated; a bound below the optimum's sizes loses optimality"},
          {"node_limit", "integer", "5000000", "n >= 1",
           "coalitions enumerated plus search nodes; when reached the result is not proven "
           "optimal (stats.extra.proven_optimal = 0)"},
      },
      [] { return std::make_unique<OptimalMethod>(); },
      [](const Problem&, const Tree& params) { ParseOptimalParams(params); }});
}

}  // namespace coalesce::allocation
