// Method `optimal`: the exact optimum of total task value over disjoint
// coalitions (each robot in at most one coalition, each task served at most
// once), feasibility judged by MeetsTask.
//
// Step 0 (FormRobotClasses): free robots that MeetsTask cannot tell apart
// (the same devices by kind and attributes, the same resource vector, the
// same reach to every task) form one class. A coalition is then a count per
// class: every coalition with the same counts is feasible or infeasible
// alike, so the 167,960 ways to pick 11 of 20 equal small robots are one
// candidate. This is the symmetry breaking that lets the search answer Vig
// and Adams's 40-robot team and a 30-robot, 8-task warehouse in
// milliseconds; a team of all-different robots has one robot per class and
// is searched robot by robot.
// Step 1 (EnumerateMinimalCoalitions): per task, the inclusion-minimal
// feasible class counts, smallest first. A superset of a feasible coalition
// adds nothing to the total value (values belong to tasks, not coalitions)
// and only uses more robots, so an optimum built from minimal coalitions
// always exists. Robots that are busy or fail the task's robot_requires can
// never be members and are left out before enumerating, as are robots that
// contribute to none of the task's needs and summed or maximal requirements
// (CanContribute).
// Step 2 (SearchAssignments): depth-first branch and bound over the tasks in
// index order; each task takes one of its candidates that fits in the
// robots of each class left, or none. Bound, lexicographic like the
// objective: the value so far plus the values of the later tasks that still
// have a fitting candidate; with it, the robots so far plus each such task's
// smallest fitting candidate; with those, the distance so far plus theirs.
// Step 3 (NearestMembers): which robots of a class serve which task: the
// least total distance to the tasks' places (an assignment problem per
// class, solved exactly; the nearest ones when one task asks for the class).
// Ties: the larger total value wins; then fewer robots in total; then the
// least total distance from the members to their tasks' places (robots or
// tasks without a place add nothing), the rule optimal-ilp and hierarchical
// follow; then the first found (each task's candidates by size, then
// distance, then enumeration order; "none" last).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>

#include "allocation/method.h"
#include "allocation/requirements.h"
#include "allocation/task_views.h"

namespace coalesce::allocation {
namespace {

// Robots MeetsTask cannot tell apart (Step 0), ascending indices.
struct RobotClass {
  std::vector<int> robots;
};

// A candidate coalition of one task: how many robots of which class.
struct Candidate {
  std::vector<std::pair<int, int>> counts;  // (class, count), class ascending, count > 0
  int size = 0;
  double distance = 0;  // each class's nearest members alone: a lower bound
};

// Metres from a robot to a task's place; 0 when either is unknown (as
// optimal-ilp's tie rule).
double Distance(const Robot& robot, const Task& task) {
  if (!robot.pose || !task.place) return 0;
  return std::hypot(robot.pose->x - task.place->x, robot.pose->y - task.place->y);
}

// The information needs of `t`'s roles for which the role binding follows
// sighting chains (task_views.h, MembersWithInfo): the problem says who sees
// whom, the need may be derived through a teammate (InfoNeed::via_teammate),
// its role must be played (a count, or the task's own robot, who may play
// any role), and some robot of the team lacks a source but carries a via
// device. Elsewhere sightings change no answer.
std::vector<const InfoNeed*> SightingNeeds(const Problem& problem, const Task& t) {
  std::vector<const InfoNeed*> out;
  if (problem.visibility == nullptr) return out;
  const bool own = RequiredMember(problem, t) >= 0;
  for (const Role& role : t.roles) {
    if (role.count == 0 && !own) continue;
    for (const InfoNeed& info : role.info) {
      if (info.via_teammate.empty()) continue;
      const bool needy =
          std::any_of(problem.robots.begin(), problem.robots.end(), [&](const Robot& r) {
            return !CarriesKind(r, info.sources) && CarriesKind(r, info.via_teammate);
          });
      if (needy) out.push_back(&info);
    }
  }
  return out;
}

// Per robot, whether it can be a link of some task's sighting chain: it
// carries a source or a via device of one of its SightingNeeds. Who sees
// whom tells such robots apart, so each is its own class.
std::vector<bool> ChainLinks(const Problem& problem) {
  std::vector<bool> link(problem.robots.size(), false);
  for (const Task& t : problem.tasks) {
    for (const InfoNeed* info : SightingNeeds(problem, t)) {
      for (size_t r = 0; r < problem.robots.size(); ++r) {
        const Robot& robot = problem.robots[r];
        if (CarriesKind(robot, info->sources) || CarriesKind(robot, info->via_teammate))
          link[r] = true;
      }
    }
  }
  return link;
}

// What MeetsTask and the role binding read of a robot, as bytes: its
// devices (kind and attributes; not the name, which no condition reads), its
// resources, whether each task reaches it, and its index when it is a chain
// link (ChainLinks). Robots with equal signatures are interchangeable in
// every coalition of every task.
std::string Signature(const Problem& problem, int r, bool chain_link) {
  const Robot& robot = problem.robots[r];
  std::string s;
  const auto add_number = [&s](double v) {
    char bytes[sizeof v];
    std::memcpy(bytes, &v, sizeof v);
    s.append(bytes, sizeof v);
  };
  for (const Device& d : robot.devices) {
    s += d.kind;
    s += '\0';
    for (const auto& [key, v] : d.attributes) {
      s += key;
      s += '\0';
      add_number(v);
    }
    s += '\1';
  }
  s += '\2';
  for (double v : robot.resources) add_number(v);
  for (const Task& t : problem.tasks) s += t.Reaches(r) ? 'y' : 'n';
  if (chain_link) s += "\3" + std::to_string(r);
  return s;
}

// Step 0. Busy robots are in no class (never members). Classes are ordered
// by their first robot. With merge false, one robot per class (the
// fallback, below).
std::vector<RobotClass> FormRobotClasses(const Problem& problem, bool merge) {
  std::vector<RobotClass> classes;
  std::map<std::string, int> class_of;
  const std::vector<bool> chain_link = merge ? ChainLinks(problem) : std::vector<bool>();
  for (int r = 0; r < static_cast<int>(problem.robots.size()); ++r) {
    if (problem.robots[r].busy) continue;
    if (!merge) {
      classes.push_back({{r}});
      continue;
    }
    const auto [it, fresh] =
        class_of.emplace(Signature(problem, r, chain_link[r]), static_cast<int>(classes.size()));
    if (fresh) {
      classes.push_back({{r}});
    } else {
      classes[it->second].robots.push_back(r);
    }
  }
  return classes;
}

// Per task and class, the members' distances ascending and their running
// sums: nearest[t][k][c] is the least distance c robots of class k can
// bring to task t alone, order[t][k] those robots nearest first (ties by
// index).
struct Distances {
  std::vector<std::vector<std::vector<double>>> nearest;
  std::vector<std::vector<std::vector<int>>> order;
  std::vector<std::vector<double>> of;  // [task][robot]
};

Distances MeasureDistances(const Problem& problem, const std::vector<RobotClass>& classes) {
  Distances d;
  const size_t n_tasks = problem.tasks.size();
  d.of.assign(n_tasks, std::vector<double>(problem.robots.size(), 0.0));
  d.nearest.resize(n_tasks);
  d.order.resize(n_tasks);
  for (size_t t = 0; t < n_tasks; ++t) {
    for (size_t r = 0; r < problem.robots.size(); ++r) {
      d.of[t][r] = Distance(problem.robots[r], problem.tasks[t]);
    }
    for (const RobotClass& c : classes) {
      std::vector<int> order = c.robots;
      std::stable_sort(order.begin(), order.end(),
                       [&](int a, int b) { return d.of[t][a] < d.of[t][b]; });
      std::vector<double> sums{0.0};
      for (int r : order) sums.push_back(sums.back() + d.of[t][r]);
      d.nearest[t].push_back(std::move(sums));
      d.order[t].push_back(std::move(order));
    }
  }
  return d;
}

// The least total cost of giving each row its own column (rows <= columns),
// and the column of each row: the Hungarian method with potentials
// (Kuhn-Munkres, O(rows^2 columns)).
double MinCostAssignment(const std::vector<std::vector<double>>& cost, std::vector<int>& column) {
  const int n = static_cast<int>(cost.size());
  const int m = n == 0 ? 0 : static_cast<int>(cost[0].size());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0), v(m + 1, 0);
  std::vector<int> row_of(m + 1, 0), way(m + 1, 0);  // 1-based; row_of[0]: the row being placed
  for (int i = 1; i <= n; ++i) {
    row_of[0] = i;
    int j0 = 0;
    std::vector<double> min_to(m + 1, inf);
    std::vector<char> done(m + 1, 0);
    do {
      done[j0] = 1;
      const int i0 = row_of[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (done[j]) continue;
        const double cur = cost[i0 - 1][j - 1] - u[i0] - v[j];
        if (cur < min_to[j]) {
          min_to[j] = cur;
          way[j] = j0;
        }
        if (min_to[j] < delta) {
          delta = min_to[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (done[j]) {
          u[row_of[j]] += delta;
          v[j] -= delta;
        } else {
          min_to[j] -= delta;
        }
      }
      j0 = j1;
    } while (row_of[j0] != 0);
    do {
      const int j1 = way[j0];
      row_of[j0] = row_of[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  column.assign(n, -1);
  double total = 0;
  for (int j = 1; j <= m; ++j) {
    if (row_of[j] == 0) continue;
    column[row_of[j] - 1] = j - 1;
    total += cost[row_of[j] - 1][j - 1];
  }
  return total;
}

// Step 3 for one class: which of its robots serve which of the tasks that
// take `count` of them, by least total distance. Returns the distance;
// `members` (when given) receives (task, robot) pairs.
double NearestMembers(const std::vector<RobotClass>& classes, const Distances& d, int k,
                      const std::vector<std::pair<int, int>>& demand,
                      std::vector<std::pair<int, int>>* members) {
  if (demand.size() == 1) {
    const auto [t, count] = demand[0];
    if (members != nullptr) {
      for (int i = 0; i < count; ++i) members->push_back({t, d.order[t][k][i]});
    }
    return d.nearest[t][k][count];
  }
  const std::vector<int>& robots = classes[k].robots;
  std::vector<std::vector<double>> cost;
  std::vector<int> row_task;
  for (const auto& [t, count] : demand) {
    for (int i = 0; i < count; ++i) {
      std::vector<double> row;
      for (int r : robots) row.push_back(d.of[t][r]);
      cost.push_back(std::move(row));
      row_task.push_back(t);
    }
  }
  std::vector<int> column;
  const double total = MinCostAssignment(cost, column);
  if (members != nullptr) {
    for (size_t i = 0; i < column.size(); ++i) members->push_back({row_task[i], robots[column[i]]});
  }
  return total;
}

// Per class, the tasks of an assignment that take its robots and how many.
std::vector<std::vector<std::pair<int, int>>> DemandPerClass(
    const std::vector<std::vector<Candidate>>& candidates, const std::vector<int>& choice,
    size_t n_classes) {
  std::vector<std::vector<std::pair<int, int>>> demand(n_classes);
  for (size_t t = 0; t < choice.size(); ++t) {
    if (choice[t] < 0) continue;
    for (const auto& [k, count] : candidates[t][choice[t]].counts) {
      demand[k].push_back({static_cast<int>(t), count});
    }
  }
  return demand;
}

struct Search {
  const Problem* problem = nullptr;
  const std::vector<RobotClass>* classes = nullptr;
  const Distances* distances = nullptr;
  std::vector<std::vector<Candidate>> candidates;  // per task
  long long node_limit = 0;
  long long nodes = 0;
  bool limit_hit = false;

  std::vector<int> left;     // per class: robots not used so far
  std::vector<int> current;  // candidate index per task, -1 none
  double current_value = 0;
  int current_robots = 0;
  double current_distance = 0;  // the candidates' own lower bounds

  bool have_best = false;
  std::vector<int> best;
  double best_value = 0;
  int best_robots = 0;
  double best_distance = 0;  // exact (Step 3)

  bool Fits(const Candidate& c) const {
    for (const auto& [k, count] : c.counts) {
      if (left[k] < count) return false;
    }
    return true;
  }

  struct Bound {
    double value = 0;
    int robots = 0;
    double distance = 0;
  };

  // What the later tasks can still add, each on its own: a task with a
  // fitting candidate adds its value, its smallest fitting candidate's
  // robots and the least distance among those (candidates are sorted by
  // size, then distance, so the first that fits gives both).
  Bound Remaining(size_t t) const {
    Bound b;
    for (size_t u = t; u < candidates.size(); ++u) {
      for (const Candidate& c : candidates[u]) {
        if (!Fits(c)) continue;
        b.value += problem->tasks[u].value;
        b.robots += c.size;
        b.distance += c.distance;
        break;
      }
    }
    return b;
  }

  static double Eps(double x) { return 1e-9 * (1 + std::fabs(x)); }

  bool Better(double v, int robots, double distance) const {
    if (!have_best) return true;
    if (v > best_value + Eps(best_value)) return true;
    if (v < best_value - Eps(best_value)) return false;
    if (robots != best_robots) return robots < best_robots;
    return distance < best_distance - Eps(best_distance);
  }

  // No completion beats the best: a completion reaching the value bound
  // serves every task the bound counts, so it has at least their robots and
  // distance; one below the bound's value is below the best's.
  bool Pruned(size_t t) const {
    if (!have_best) return false;
    const Bound b = Remaining(t);
    const double value = current_value + b.value;
    if (value < best_value - Eps(best_value)) return true;
    if (value > best_value + Eps(best_value)) return false;
    const int robots = current_robots + b.robots;
    if (robots != best_robots) return robots > best_robots;
    return current_distance + b.distance >= best_distance - Eps(best_distance);
  }

  double ExactDistance() const {
    const auto demand = DemandPerClass(candidates, current, classes->size());
    double total = 0;
    for (size_t k = 0; k < demand.size(); ++k) {
      if (!demand[k].empty()) {
        total += NearestMembers(*classes, *distances, static_cast<int>(k), demand[k], nullptr);
      }
    }
    return total;
  }

  void Leaf() {
    // The exact distance is no less than the candidates' own bounds.
    if (!Better(current_value, current_robots, current_distance)) return;
    const double distance = ExactDistance();
    if (!Better(current_value, current_robots, distance)) return;
    have_best = true;
    best = current;
    best_value = current_value;
    best_robots = current_robots;
    best_distance = distance;
  }

  void Take(size_t t, int c, int sign) {
    const Candidate& cand = candidates[t][c];
    for (const auto& [k, count] : cand.counts) left[k] -= sign * count;
    current[t] = sign > 0 ? c : -1;
    current_value += sign * problem->tasks[t].value;
    current_robots += sign * cand.size;
    current_distance += sign * cand.distance;
  }

  void Run(size_t t) {
    if (limit_hit) return;
    if (++nodes > node_limit) {
      limit_hit = true;
      return;
    }
    if (t == candidates.size()) {
      Leaf();
      return;
    }
    if (Pruned(t)) return;
    for (size_t c = 0; c < candidates[t].size(); ++c) {
      if (!Fits(candidates[t][c])) continue;
      Take(t, static_cast<int>(c), +1);
      Run(t + 1);
      Take(t, static_cast<int>(c), -1);
      if (limit_hit) return;
    }
    Run(t + 1);
  }
};

// Whether `robot` can be an inner link of one of `needs`' sighting chains:
// it lacks the need's sources and carries its via device.
bool IsRelay(const Robot& robot, const std::vector<const InfoNeed*>& needs) {
  return std::any_of(needs.begin(), needs.end(), [&](const InfoNeed* info) {
    return !CarriesKind(robot, info->sources) && CarriesKind(robot, info->via_teammate);
  });
}

// Whether a robot adds to a need or to a summed or maximal requirement of
// the task: a device filling a need, a positive value in a summed dimension,
// or a value reaching the requirement of a maximal dimension, or it may
// relay a sighting chain.
bool CanContribute(const Problem& problem, const Task& t, const Robot& robot) {
  // A relay of a sighting chain (F2 between F1 and the leader) fills no
  // slot, yet without it the task's own robot cannot play its role.
  for (const InfoNeed* info : SightingNeeds(problem, t)) {
    if (CarriesKind(robot, info->via_teammate)) return true;
  }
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

// Depth-first enumeration of the class counts of k robots over the
// eligible classes (in class order), for k = 1, 2, ...: so every feasible
// proper sub-multiset of a coalition has been found before it, and a
// coalition containing one is skipped as not minimal. A prefix is cut when
// it already contains a found coalition, or when even the best completion
// cannot meet a monotone part of the task (a relaxation, so never wrong):
// per summed dimension the prefix sum plus min(suffix sum, remaining slots x
// suffix maximum), per maximal dimension the larger of the prefix and suffix
// maxima, per need the qualifying devices likewise. Each count vector is
// judged on one representative coalition (each class's first robots), by
// MeetsTask and, for a task with roles, by the role binding every method's
// answer goes through (BindRoles): a coalition the binding refuses is never
// executed, so it is no candidate. Both read what the class signature holds
// (sightings included: a robot in a sighting chain is its own class).
class CoalitionSearch {
 public:
  // relay: per eligible position, whether its class is a chain's relay
  // (IsRelay); at most core_cap members of a coalition are not.
  CoalitionSearch(const Problem& problem, int task, const std::vector<RobotClass>& classes,
                  const std::vector<int>& eligible, const std::vector<bool>& relay, int core_cap,
                  long long& budget, Stats& stats, std::vector<Candidate>& out)
      : problem_(problem),
        task_(task),
        bind_roles_(!problem.tasks[task].roles.empty()),
        checker_(problem, task),
        classes_(classes),
        eligible_(eligible),
        relay_(relay),
        core_cap_(core_cap),
        budget_(budget),
        stats_(stats),
        out_(out),
        n_(static_cast<int>(eligible.size())),
        use_masks_(n_ <= 64),
        count_(n_, 0) {
    const Task& t = problem.tasks[task];
    const auto& dims = problem.space.dimensions;
    for (size_t d = 0; d < t.coalition_requires.size() && d < dims.size(); ++d) {
      if (t.coalition_requires[d] > 0 && dims[d].combine != Combine::kMin) {
        Bound b;
        b.sum = dims[d].combine == Combine::kSum;
        b.required = t.coalition_requires[d];
        for (int k : eligible) b.value.push_back(problem.robots[classes[k].robots[0]].resources[d]);
        bounds_.push_back(std::move(b));
      }
    }
    for (const Need& need : t.needs) {
      Bound b;
      b.sum = true;
      b.required = need.count;
      for (int k : eligible) {
        int c = 0;
        for (const Device& dev : problem.robots[classes[k].robots[0]].devices) {
          c += DeviceFillsNeed(dev, need) ? 1 : 0;
        }
        b.value.push_back(c);
      }
      bounds_.push_back(std::move(b));
    }
    suffix_robots_.assign(n_ + 1, 0);
    for (int p = n_ - 1; p >= 0; --p) suffix_robots_[p] = suffix_robots_[p + 1] + Size(p);
    for (Bound& b : bounds_) {
      b.suffix_sum.assign(n_ + 1, 0);
      b.suffix_max.assign(n_ + 1, 0);
      for (int p = n_ - 1; p >= 0; --p) {
        b.suffix_sum[p] = b.suffix_sum[p + 1] + Size(p) * b.value[p];
        b.suffix_max[p] = std::max(b.suffix_max[p + 1], b.value[p]);
      }
    }
  }

  // Enumerates the k-robot coalitions; false when the budget ran out.
  bool Run(int k) {
    k_ = k;
    levels_.assign(k + 1, std::vector<double>(bounds_.size(), 0.0));
    return Extend(0, 0, 0, 0, 0);
  }

 private:
  struct Bound {
    bool sum = true;      // sum: add up; otherwise the maximum
    double required = 0;
    std::vector<double> value;  // per eligible class, one robot's
    std::vector<double> suffix_sum, suffix_max;
  };
  struct Found {
    std::uint64_t mask = 0;  // eligible positions with a count (use_masks_)
    std::vector<std::pair<int, int>> counts;  // (position, count)
  };

  int Size(int p) const { return static_cast<int>(classes_[eligible_[p]].robots.size()); }

  bool ContainsFound(std::uint64_t mask) const {
    for (const Found& f : found_) {
      if (use_masks_ && (f.mask & ~mask) != 0) continue;
      bool contained = true;
      for (const auto& [p, c] : f.counts) {
        if (count_[p] < c) {
          contained = false;
          break;
        }
      }
      if (contained) return true;
    }
    return false;
  }

  // Whether `more` robots from positions >= from can still complete level `depth`.
  bool Completable(int depth, int from, int more) const {
    if (suffix_robots_[from] < more) return false;
    for (size_t i = 0; i < bounds_.size(); ++i) {
      const Bound& b = bounds_[i];
      const double have = levels_[depth][i];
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

  void Judge(std::uint64_t mask) {
    ++stats_.evaluated;
    std::vector<int> coalition;
    Candidate c;
    Found f;
    f.mask = mask;
    for (int p = 0; p < n_; ++p) {
      if (count_[p] == 0) continue;
      const std::vector<int>& robots = classes_[eligible_[p]].robots;
      coalition.insert(coalition.end(), robots.begin(), robots.begin() + count_[p]);
      c.counts.push_back({eligible_[p], count_[p]});
      f.counts.push_back({p, count_[p]});
    }
    std::sort(coalition.begin(), coalition.end());
    if (!checker_.Meets(coalition)) return;
    if (bind_roles_ && !BindRoles(problem_, task_, coalition).ok) return;
    ++stats_.feasible;
    c.size = k_;
    out_.push_back(std::move(c));
    found_.push_back(std::move(f));
  }

  bool Extend(int placed, int from, int depth, std::uint64_t mask, int core) {
    if (placed == k_) {
      Judge(mask);
      return true;
    }
    for (int p = from; p < n_; ++p) {
      const std::uint64_t m = use_masks_ ? (mask | (std::uint64_t{1} << p)) : 0;
      const int most = relay_[p] ? Size(p) : std::min(Size(p), core_cap_ - core);
      for (int c = 1; c <= std::min(most, k_ - placed); ++c) {
        if (--budget_ < 0) return false;
        ++stats_.generated;
        count_[p] = c;
        for (size_t i = 0; i < bounds_.size(); ++i) {
          const Bound& b = bounds_[i];
          levels_[depth + 1][i] = b.sum ? levels_[depth][i] + c * b.value[p]
                                        : std::max(levels_[depth][i], b.value[p]);
        }
        // A larger count of this class contains the found coalition too.
        if (ContainsFound(m)) break;
        if (!Completable(depth + 1, p + 1, k_ - placed - c)) continue;
        if (!Extend(placed + c, p + 1, depth + 1, m, core + (relay_[p] ? 0 : c))) return false;
      }
      count_[p] = 0;
    }
    return true;
  }

  const Problem& problem_;
  int task_;
  bool bind_roles_;  // the task has roles
  TaskChecker checker_;
  const std::vector<RobotClass>& classes_;
  const std::vector<int>& eligible_;  // class indices
  const std::vector<bool>& relay_;    // per eligible position
  int core_cap_;
  long long& budget_;
  Stats& stats_;
  std::vector<Candidate>& out_;
  int n_;
  bool use_masks_;
  int k_ = 0;
  std::vector<int> count_;  // per eligible position, the prefix's
  std::vector<int> suffix_robots_;
  std::vector<Bound> bounds_;
  std::vector<std::vector<double>> levels_;  // per prefix depth: sums or maxima per bound
  std::vector<Found> found_;
};

// The classes whose robots may be members of task t's minimal coalitions,
// with the reason when there is none.
std::vector<int> EligibleClasses(const Problem& problem, int task,
                                 const std::vector<RobotClass>& classes, std::string& none_reason) {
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
  for (const Robot& robot : problem.robots) busy += robot.busy ? 1 : 0;
  for (int k = 0; k < static_cast<int>(classes.size()); ++k) {
    const int r = classes[k].robots[0];
    const int size = static_cast<int>(classes[k].robots.size());
    const Robot& robot = problem.robots[r];
    if (!t.Reaches(r)) {
      cut_off += size;
      continue;
    }
    bool ok = true;
    for (size_t d = 0; d < t.robot_requires.size() && d < dims.size(); ++d) {
      if (t.robot_requires[d] > 0 && robot.resources[d] < t.robot_requires[d]) ok = false;
    }
    if (!ok) {
      screened += size;
      continue;
    }
    if (has_monotone_requirement && !CanContribute(problem, t, robot)) continue;
    eligible.push_back(k);
  }
  none_reason.clear();
  if (eligible.empty()) {
    none_reason = "no eligible robot (" + std::to_string(busy) + " busy, " +
                  (cut_off > 0 ? std::to_string(cut_off) + " with no way to its place, " : "") +
                  std::to_string(screened) + " below robot_requires, the rest contribute "
                  "nothing)";
  }
  return eligible;
}

// The most robots that fill the task's slots in one filling: one per slot,
// except that the slots a chain of `same` constraints links are one robot's.
long long SlotFillers(const Task& t) {
  std::map<std::string, int> named;
  long long slots = 0;
  for (const Need& need : t.needs) {
    if (!need.slot.empty()) named.emplace(need.slot, static_cast<int>(named.size()));
    slots += need.count;
  }
  std::vector<int> parent(named.size());
  for (size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int>(i);
  const auto root = [&parent](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (const Constraint& c : t.constraints) {
    if (c.kind != Constraint::Kind::kSame) continue;
    int first = -1;
    for (const std::string& name : c.slots) {
      auto it = named.find(name);
      if (it == named.end()) continue;  // unknown names are skipped, as MeetsTask does
      const int r = root(it->second);
      if (first < 0) {
        first = r;
      } else if (r != first) {
        parent[r] = first;
        --slots;
      }
    }
  }
  return slots;
}

// The largest an inclusion-minimal feasible coalition of the task can be.
// Take one of its slot fillings: a member that fills no slot, is not
// critical to a summed requirement (the sum less its value would fall short)
// and is not the only one reaching a maximal requirement can leave, and the
// rest still meets the task (minima only rise). So a minimal coalition has
// at most one member per slot (SlotFillers), one per maximal requirement, and per summed
// requirement R_d fewer than R_d / v + 1 critical members, v the least
// positive value among the eligible robots (m critical members with slack
// X = sum - R_d each bring more than X and at least v, so m v <= R_d + X
// and m X < R_d + X: m < R_d / v + 1 either way); the bound takes
// floor(R_d / v) + 1, rounded up against floating point. Without such
// requirements, any single member of a feasible coalition is feasible
// alone. Sighting chains (SightingNeeds) add members that fill no slot and
// cannot leave: in a minimal coalition each is on a simple chain from a
// role instance that derives its information to a member with a source.
// Its inner links are relays (IsRelay: one with the source ends the chain),
// so besides the relays a minimal coalition holds at most the bound below
// plus one chain end per such role instance; CoalitionSearch caps the
// members that are not relays at that, and the relays at their number.
int MinimalSizeBound(const Problem& problem, const Task& t, const std::vector<RobotClass>& classes,
                     const std::vector<int>& eligible) {
  const auto& dims = problem.space.dimensions;
  long long bound = SlotFillers(t);
  if (!SightingNeeds(problem, t).empty()) {
    for (const Role& role : t.roles) {
      const bool chained = std::any_of(role.info.begin(), role.info.end(),
                                       [](const InfoNeed& i) { return !i.via_teammate.empty(); });
      if (chained) bound += std::max(role.count, RequiredMember(problem, t) >= 0 ? 1 : 0);
    }
  }
  for (size_t d = 0; d < t.coalition_requires.size() && d < dims.size(); ++d) {
    const double req = t.coalition_requires[d];
    if (!(req > 0) || dims[d].combine == Combine::kMin) continue;
    if (dims[d].combine == Combine::kMax) {
      ++bound;
      continue;
    }
    double least = std::numeric_limits<double>::infinity();
    for (int k : eligible) {
      const double v = problem.robots[classes[k].robots[0]].resources[d];
      if (v > 0) least = std::min(least, v);
    }
    if (!std::isfinite(least)) continue;  // nobody adds to it: no feasible coalition at all
    bound += static_cast<long long>(std::min(std::floor(req / least * (1 + 1e-9)), 1e6)) + 1;
  }
  return static_cast<int>(std::clamp<long long>(bound, 1, 1000000));
}

// Step 1. Returns false when the node budget ran out (the list may then miss
// coalitions). The candidates come out by size, then distance.
bool EnumerateMinimalCoalitions(const Problem& problem, int task, int max_size,
                                const std::vector<RobotClass>& classes, const Distances& dist,
                                long long& budget, Stats& stats, std::vector<Candidate>& out,
                                std::string& none_reason) {
  const Task& t = problem.tasks[task];
  const std::vector<int> eligible = EligibleClasses(problem, task, classes, none_reason);
  if (eligible.empty()) return true;
  int n = 0;
  for (int k : eligible) n += static_cast<int>(classes[k].robots.size());
  int k_cap = n;
  if (t.max_size > 0) k_cap = std::min(k_cap, t.max_size);
  if (max_size > 0) k_cap = std::min(k_cap, max_size);
  const std::vector<const InfoNeed*> sighting_needs = SightingNeeds(problem, t);
  std::vector<bool> relay;
  int relays = 0;
  for (int k : eligible) {
    relay.push_back(IsRelay(problem.robots[classes[k].robots[0]], sighting_needs));
    relays += relay.back() ? static_cast<int>(classes[k].robots.size()) : 0;
  }
  const int core = MinimalSizeBound(problem, t, classes, eligible);
  const int k_max = std::min(k_cap, core + relays);
  CoalitionSearch search(problem, task, classes, eligible, relay, core, budget, stats, out);
  bool complete = true;
  for (int k = 1; k <= k_max && complete; ++k) complete = search.Run(k);
  for (Candidate& c : out) {
    for (const auto& [k, count] : c.counts) c.distance += dist.nearest[task][k][count];
  }
  std::stable_sort(out.begin(), out.end(), [](const Candidate& a, const Candidate& b) {
    return a.size != b.size ? a.size < b.size : a.distance < b.distance;
  });
  if (complete && out.empty()) {
    std::vector<int> all;
    for (int k : eligible) all.insert(all.end(), classes[k].robots.begin(), classes[k].robots.end());
    std::sort(all.begin(), all.end());
    std::string why;
    MeetsTask(problem, task, all, &why);
    none_reason = "no feasible coalition of at most " + std::to_string(k_cap) + " robots" +
                  (why.empty() ? "" : " (all eligible robots together: " + why + ")");
  }
  return complete;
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

std::string DescribeCounts(const Problem& problem, const std::vector<RobotClass>& classes,
                           const Candidate& c) {
  std::ostringstream os;
  for (size_t i = 0; i < c.counts.size(); ++i) {
    const auto [k, count] = c.counts[i];
    os << (i > 0 ? " + " : "") << count << " of " << problem.robots[classes[k].robots[0]].id;
    if (classes[k].robots.size() > 1) os << "'s class (" << classes[k].robots.size() << ")";
  }
  return os.str();
}

// Steps 1 and 2 over the given classes.
struct Solved {
  Search search;
  std::vector<std::string> none_reason;
  bool complete = true;  // every task enumerated within the budget
  bool proven = false;
};

void Solve(const Problem& problem, const OptimalParams& params,
           const std::vector<RobotClass>& classes, const Distances& dist, Result& result,
           Solved& s) {
  const int n_tasks = static_cast<int>(problem.tasks.size());
  s.search.problem = &problem;
  s.search.classes = &classes;
  s.search.distances = &dist;
  s.search.candidates.resize(n_tasks);
  s.none_reason.assign(n_tasks, "");
  long long budget = params.node_limit;
  for (int t = 0; t < n_tasks; ++t) {
    if (!s.complete) {
      s.none_reason[t] = "not enumerated: node limit reached (not proven optimal)";
      continue;
    }
    // A task worth nothing never enters an optimum (it only adds robots).
    if (!(problem.tasks[t].value > 0)) continue;
    s.complete = EnumerateMinimalCoalitions(problem, t, params.max_size, classes, dist, budget,
                                            result.stats, s.search.candidates[t], s.none_reason[t]);
    TraceEntry e;
    e.step = "step 1: minimal feasible coalitions";
    e.task = t;
    e.verdict = s.complete ? "enumerated" : "truncated";
    e.why = std::to_string(s.search.candidates[t].size()) +
            " inclusion-minimal feasible coalition(s) over " + std::to_string(classes.size()) +
            " robot classes" + (s.none_reason[t].empty() ? "" : "; " + s.none_reason[t]);
    result.trace.push_back(e);
  }
  // The search gets what enumeration left of the budget, and at least one
  // dive through the tasks, so a truncated run still has its best found.
  s.search.node_limit = std::max<long long>(budget, n_tasks + 1);
  s.search.left.resize(classes.size());
  for (size_t k = 0; k < classes.size(); ++k) {
    s.search.left[k] = static_cast<int>(classes[k].robots.size());
  }
  s.search.current.assign(n_tasks, -1);
  s.search.Run(0);
  s.proven = s.complete && !s.search.limit_hit;
}

// Step 3: the members of the best assignment, per task (ascending).
std::vector<std::vector<int>> ChooseMembers(const Problem& problem,
                                            const std::vector<RobotClass>& classes,
                                            const Distances& dist, const Search& search) {
  std::vector<std::vector<int>> members(problem.tasks.size());
  if (!search.have_best) return members;
  const auto demand = DemandPerClass(search.candidates, search.best, classes.size());
  for (size_t k = 0; k < demand.size(); ++k) {
    if (demand[k].empty()) continue;
    std::vector<std::pair<int, int>> chosen;
    NearestMembers(classes, dist, static_cast<int>(k), demand[k], &chosen);
    for (const auto& [t, r] : chosen) members[t].push_back(r);
  }
  for (std::vector<int>& m : members) std::sort(m.begin(), m.end());
  return members;
}

// Whether every chosen coalition meets its task as its representative did;
// fills the assignments. False means Step 0 merged robots MeetsTask tells
// apart (a condition it does not know): the caller solves again per robot.
bool Assign(const Problem& problem, const std::vector<RobotClass>& classes, const Solved& s,
            const std::vector<std::vector<int>>& members, Result& result) {
  const Search& search = s.search;
  if (!search.have_best) return true;
  for (int t = 0; t < static_cast<int>(problem.tasks.size()); ++t) {
    const int c = search.best[t];
    if (c < 0) continue;
    Assignment a;
    a.task = t;
    a.robots = members[t];
    if (!MeetsTask(problem, t, a.robots, nullptr, &a.slots)) return false;
    a.score = problem.tasks[t].value;
    a.score_name = "value";
    result.assignments.push_back(a);
    result.trace.push_back({"step 2: branch and bound", t, a.robots, "selected",
                            "part of the best assignment: " +
                                DescribeCounts(problem, classes, search.candidates[t][c]) +
                                ", the nearest (step 3)",
                            a.score});
  }
  return true;
}

void ReportUnassigned(const Problem& problem, const Solved& s, Result& result) {
  for (int t = 0; t < static_cast<int>(problem.tasks.size()); ++t) {
    if (s.search.have_best && s.search.best[t] >= 0) continue;
    std::string reason = s.none_reason[t];
    if (reason.empty()) {
      reason = !(problem.tasks[t].value > 0) ? "value 0: serving it adds nothing"
               : s.proven ? "its feasible coalitions need robots that serve more value elsewhere"
                          : "not in the best assignment found before the node limit (not proven "
                            "optimal)";
    }
    result.unassigned.push_back({t, reason});
  }
}

class OptimalMethod : public Method {
 public:
  Result Allocate(const Problem& problem, const Tree& params) const override;
};

Result OptimalMethod::Allocate(const Problem& problem, const Tree& params) const {
  const OptimalParams parsed = ParseOptimalParams(params);
  for (bool merge : {true, false}) {
    Result result;
    result.method = "optimal";
    const std::vector<RobotClass> classes = FormRobotClasses(problem, merge);
    const Distances dist = MeasureDistances(problem, classes);
    Solved s;
    Solve(problem, parsed, classes, dist, result, s);
    if (!Assign(problem, classes, s, ChooseMembers(problem, classes, dist, s.search), result) &&
        merge) {
      continue;
    }
    ReportUnassigned(problem, s, result);
    result.stats.extra["search_nodes"] = static_cast<double>(s.search.nodes);
    result.stats.extra["proven_optimal"] = s.proven ? 1 : 0;
    result.stats.extra["node_limit_hit"] = s.proven ? 0 : 1;
    if (!s.proven) {
      std::ostringstream os;
      os << "node limit " << parsed.node_limit << " reached: the result is the best found, "
         << "not proven optimal";
      result.trace.push_back({"step 2: branch and bound", -1, {}, "limit", os.str(), 0});
    }
    return result;
  }
  return {};  // not reached: one robot per class always verifies
}

}  // namespace

void RegisterOptimal(Registry& registry) {
  registry.Register(MethodInfo{
      "optimal",
      "exact optimum of total task value over disjoint coalitions (minimal feasible coalitions "
      "over classes of interchangeable robots, branch and bound; ties to fewer robots, then the "
      "nearest)",
      {
          {"max_coalition_size", "integer", "0", "k >= 0 (0: only the tasks' max_size)",
           "largest coalition enumerated; a bound below the optimum's sizes loses optimality"},
          {"node_limit", "integer", "5000000", "n >= 1",
           "coalitions enumerated plus search nodes; when reached the result is the best found, "
           "not proven optimal (stats.extra.proven_optimal = 0, the unassigned tasks' reasons "
           "say so)"},
      },
      [] { return std::make_unique<OptimalMethod>(); },
      [](const Problem&, const Tree& params) { ParseOptimalParams(params); }});
}

}  // namespace coalesce::allocation
