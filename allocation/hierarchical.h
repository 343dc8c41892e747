// The hierarchical coalition method of Ren, Yu, Cao, Wu, Yu, Zhou and Tan,
// "An Optimal Task Allocation Approach for Large-Scale Multiple Robotic
// Systems With Hierarchical Framework and Resource Constraints" (IEEE Systems
// Journal, 2018): robot-level screening, managers in layers built from the
// robots' group paths, a bottom-up update of the managers' resource vectors
// (eq. 3-4), a top-down depth-first search for effective coalitions
// (Algorithm 1), the matching degree (eq. 2) and the optimum within the
// thresholds sigma1 and sigma2 (eq. 5). Tasks are allocated in turn; the robots
// of an allocated coalition are busy for the tasks after it.
//
// Every step is a static function of HierarchicalCoalition so that tests can
// drive them one by one; Allocate chains them. Resource vectors are in the
// problem's ResourceSpace dimensions (Robot::resources, Task::coalition_requires,
// Task::robot_requires), robots and managers are indices, nothing is owned
// across calls.
#ifndef COALESCE_ALLOCATION_HIERARCHICAL_H_
#define COALESCE_ALLOCATION_HIERARCHICAL_H_

#include <functional>
#include <string>
#include <vector>

#include "allocation/method.h"
#include "allocation/model.h"
#include "allocation/tree.h"

namespace coalesce::allocation {

// The method's parameters (allocation.params), with the paper's defaults.
struct HierarchicalParams {
  // Eq. 5: only coalitions with sigma1 <= |F(T), F(A_T)| <= sigma2 may win.
  // Section IV uses sigma1 = 0.5 and sigma2 = 1.5 (the paper's files state
  // them). The general default sigma1 = 0 admits an exact match (degree 0),
  // which the paper's 0.5 excludes: with it, a team that has just what a task
  // needs would never be allocated.
  double sigma1 = 0;
  double sigma2 = 1.5;
  // The default manager structure when no robot has a group path (section
  // II's layers are the scenario's to give): groups of at most `group_size`
  // robots under one top manager; for a task with a place, the qualified
  // robots in order of distance to it (TaskGroups), else spatial groups of
  // the poses (BuildManagerTree).
  int group_size = 6;
  // Eq. 5 has no solution when Omega_rc is not empty but no coalition's
  // degree lies within [sigma1, sigma2]. With device counts as dimensions
  // one surplus device already costs 2 / (f_max + f_min) = 2 > 1.5 wherever
  // some robot lacks the kind, so a task that every capable coalition
  // over-supplies was never allocated. true (the general default): the
  // coalition whose degree lies nearest the window wins (OptimalSelector);
  // false: the paper's reading, the task stays unassigned.
  bool window_fallback = true;
  // The most robot combinations one Com(Omega_rl, M) call of Algorithm 1 may
  // enumerate (the paper enumerates all 2^n - 1). When a manager has more,
  // enumeration stops after this many in lexicographic order: coalitions past
  // the limit are never candidates, so the winner can be worse than the
  // paper's; the truncation is counted in stats.extra["com_truncated"] and
  // traced. The default (2^22) never truncates a group of up to 22 robots.
  long long max_combinations = 1LL << 22;
  // How many per-candidate "eq. 5" trace entries one task may write; the
  // selected coalition and a summary are always traced.
  long long trace_candidates = 200;

  // Reads allocation.params (null: the defaults). Unknown keys, a negative
  // sigma1, sigma2 < sigma1 or a limit below 1 throw InputError with the
  // parameter's path.
  static HierarchicalParams FromTree(const Tree& params);
};

// The parameter specs shown by `coalesce methods` / --help.
std::vector<ParamSpec> HierarchicalParamSpecs();

// The method. Stateless; every function is deterministic.
class HierarchicalCoalition : public Method {
 public:
  // A resource vector F in the problem's resource space, with the number of
  // robots it integrates: an empty set (members == 0) has no resources and
  // meets no requirement.
  struct ResourceVector {
    std::vector<double> values;  // one per ResourceSpace dimension
    int members = 0;
  };

  // One manager M_{n,g,i} of the hierarchical framework.
  struct Manager {
    std::string name;               // from Robot::group; "(top)" for a virtual top manager
    int layer = 1;                  // n: 1 is the top layer
    int parent = -1;                // manager index, -1 for the top manager
    std::vector<int> subordinates;  // manager indices (layer n + 1), in order of first appearance
    std::vector<int> robots;        // robot indices directly below (bottom managers only), ascending
    // Filled by UpdateManagerVectors for the current task:
    std::vector<int> qualified;     // qualified robots of the whole subtree (Omega_rl), ascending
    ResourceVector vector;          // F(M), eq. 3-4
  };

  // The framework: managers[0] is the top manager M_{1,1,1}; robots form layer
  // `layers` (the paper's N).
  struct ManagerTree {
    std::vector<Manager> managers;
    int layers = 0;
    bool IsBottom(int m) const { return managers[m].subordinates.empty(); }
  };

  // One robot coalition C_r found by Algorithm 1 (a member of Omega_rc).
  struct CoalitionCandidate {
    std::vector<int> robots;        // ascending robot indices
    std::vector<double> vector;     // F(C_r)
    int manager = -1;               // the manager whose Com() produced it
    int number = 0;                 // 1-based position in Omega_rc (the paper's "no. 26")
    double matching_degree = 0;     // eq. 2, filled by the caller
    double distance = 0;            // members to the task's place, summed (0: no place); the tie
                                    // rule, filled by the caller where OptimalSelector::MayWin
  };

  struct SearchOptions {
    bool prune = true;              // false: visit every subtree (a test reference)
    long long max_combinations = 1LL << 22;
    int max_size = 0;               // Task::max_size, 0: unbounded
    bool keep = true;               // false: Omega_rc only streams through the sink
  };

  // Receives each member of Omega_rc as Algorithm 1 finds it (number set,
  // matching_degree 0). The reference is valid during the call only.
  using CandidateSink = std::function<void(CoalitionCandidate&)>;

  // What Algorithm 1 returns for one task.
  struct SearchOutcome {
    std::vector<CoalitionCandidate> effective;  // Omega_rc, in the order found
    long long found = 0;            // |Omega_rc| (also when not kept)
    long long generated = 0;        // combinations C_r enumerated by Com()
    long long managers_pruned = 0;  // subordinates skipped because F(T) is not <= F(M)
    long long managers_combined = 0;  // Com() calls
    long long truncated = 0;        // Com() calls stopped by max_combinations
    long long role_refused = 0;     // combinations meeting F(T) and the needs that cannot play
                                    // the task's roles (BindRoles): not effective
    std::vector<TraceEntry> trace;  // step "Algorithm 1"
  };

  Result Allocate(const Problem& problem, const Tree& params) const override;
  Result Allocate(const Problem& problem, const HierarchicalParams& params) const;

  // The integration rule of section II applied to one dimension:
  // F(a) + F(b) takes the sum, the maximum or the minimum.
  static double CombineValue(Combine rule, double a, double b);
  // F(a) + F(b) for two vectors (either may be empty: members == 0).
  static ResourceVector CombineVectors(const ResourceSpace& space, const ResourceVector& a,
                                       const ResourceVector& b);
  // F(C) of a set of robots (indices into problem.robots).
  static ResourceVector CoalitionVector(const Problem& problem, const std::vector<int>& robots);
  // Eq. 1: F(a) >= F(b) component by component. `requirement` may be shorter
  // than `have` (missing components need nothing). An empty `have` meets
  // nothing. Comparisons allow a relative 1e-9 so that sums such as
  // 0.1 + 0.2 meet 0.3.
  static bool Dominates(const ResourceVector& have, const std::vector<double>& requirement);

  // Section III-A: robot r is qualified for `task` (a member of Omega_rl)
  // when it is spare (busy[r] false) and F(R) >= F~_T(R). Chosen beyond the
  // paper: a coalition-level requirement on a min-type dimension is also
  // applied to each robot, since the minimum over a coalition can meet it
  // only if every member does; this keeps the manager-vector pruning of
  // Algorithm 1 exact. Dropped robots are traced (step "screening").
  static std::vector<bool> ScreenRobots(const Problem& problem, const Task& task,
                                        const std::vector<bool>& busy, int task_index,
                                        std::vector<TraceEntry>* trace);

  // Section II: the managers in layers from Robot::group (the manager path,
  // top manager first). A manager is identified by its whole path prefix.
  // When the paths do not share one first name, a virtual top manager
  // "(top)" is added above them; when every path is empty, the top manager
  // holds all robots (N = 2). Paths of different lengths throw InputError
  // ("robots[i].group").
  static ManagerTree BuildManagerTree(const Problem& problem);
  // The same, except that when every path is empty and the team has more
  // than `default_group_size` robots (> 0), the robots are split into
  // spatial groups first: the set is halved at the median of its longer
  // extent (x or y of the poses; robots without a pose come last, in index
  // order) until each part has at most default_group_size robots; the parts,
  // named g1, g2, ... in that order, are the bottom managers under a virtual
  // top manager "(top)" (N = 3).
  static ManagerTree BuildManagerTree(const Problem& problem, int default_group_size);
  // The spatial groups above, as one-name group paths per robot.
  static std::vector<std::vector<std::string>> SpatialGroups(const Problem& problem, int size);
  // Whether the default structure applies: no robot has a group path and the
  // team has more than `default_group_size` robots (> 0).
  static bool UsesDefaultGroups(const Problem& problem, int default_group_size);
  // The default groups for one task with a place, as one-name group paths per
  // robot (g1 nearest). Chosen beyond the paper, which assumes every robot in
  // one base and names "the current position of robot" as future work
  // (section V): fixed spatial groups cut neighbours apart at their medians,
  // and Com() of Algorithm 1 never combines robots of two groups once any
  // group has found a coalition (lines 12-15), so the nearest coalition of
  // robots on either side of a cut was never a candidate. Here the robots
  // that are qualified (`qualified`) and supply F(T) (a value > 0 in a
  // required sum- or max-type dimension; every robot when F(T) requires
  // none) come first, nearest the task's place first (ties: index order;
  // robots without a pose after those with one), then every other robot in
  // the same order; the list is cut into groups of `size`.
  static std::vector<std::vector<std::string>> TaskGroups(const Problem& problem, const Task& task,
                                                          const std::vector<bool>& qualified,
                                                          int size);
  // BuildManagerTree over explicit paths (one per robot).
  static ManagerTree TreeFromPaths(const std::vector<std::vector<std::string>>& paths);

  // Eq. 4 for the bottom managers (their qualified robots only) and eq. 3
  // bottom-up for the others, each dimension with its combine rule.
  static void UpdateManagerVectors(const Problem& problem, const std::vector<bool>& qualified,
                                   ManagerTree& tree);

  // Algorithm 1: depth-first from the top manager. A subordinate whose F(M)
  // does not meet F(T) is pruned; a bottom manager that meets it enumerates
  // its qualified robots (Com, lines 6-8); after the loop, when Omega_rc is
  // still empty and the manager itself meets F(T), it combines all qualified
  // robots of its subordinates (lines 12-15). For a task of the problem with
  // roles, a combination is effective only if it can also play them
  // (BindRoles, task_views.h): F(T) and the needs count devices, while the
  // roles say which member must carry which together (two pushers, each with
  // its own bumper and camera), and a coalition that cannot play them is
  // refused after the allocation, leaving the task unserved when another
  // effective coalition could have served it.
  // Each member of Omega_rc also goes to `sink` when one is given; with
  // options.keep false it is not stored (the allocation streams it into eq. 5
  // instead of holding tens of thousands of coalitions).
  static SearchOutcome SearchCoalitions(const Problem& problem, const Task& task,
                                        const ManagerTree& tree, const SearchOptions& options,
                                        int task_index, const CandidateSink& sink = nullptr);

  // Eq. 2: sqrt(sum_k [2 / (f_k^max + f_k^min) * (f_k(T) - f_k(A))]^2) over
  // the dimensions the task requires (f_k(T) > 0). `f_max` and `f_min` are
  // per dimension; a dimension with f_max + f_min <= 0 is left out.
  static double MatchingDegree(const std::vector<double>& task, const std::vector<double>& coalition,
                               const std::vector<double>& f_max, const std::vector<double>& f_min);
  // f_k^max and f_k^min of eq. 2: over every robot of the problem.
  static void ResourceRange(const Problem& problem, std::vector<double>& f_max,
                            std::vector<double>& f_min);

  // Eq. 5 one candidate at a time: the largest matching degree among those
  // with sigma1 <= degree <= sigma2; ties go to the first offered. With
  // `fallback` (HierarchicalParams::window_fallback), when no candidate lies
  // within the window, the one whose degree is nearest it wins (the least
  // surplus above sigma2, or the most below sigma1). Equal degrees, and equal
  // gaps, go to the smaller distance, then to the first. Traces (step "eq.
  // 5") the first `trace_limit` candidates, then a summary and the selected
  // one on Finish(). `trace` may be null; it must outlive the selector.
  class OptimalSelector {
   public:
    OptimalSelector(double sigma1, double sigma2, int task_index, long long trace_limit,
                    std::vector<TraceEntry>* trace, bool fallback = false);
    void Offer(const CoalitionCandidate& candidate);
    // Whether a candidate of degree `d` would win or tie the best so far:
    // only then is its distance (the tie rule) worth computing.
    bool MayWin(double d) const {
      if (Inside(d)) return best_index_ < 0 || d >= best_.matching_degree;
      return fallback_ && best_index_ < 0 &&
             (outside_index_ < 0 || Gap(d) <= Gap(outside_.matching_degree));
    }
    void Finish();
    bool found() const { return best_index() >= 0; }
    // 0-based, in offer order; -1: none.
    long long best_index() const { return best_index_ >= 0 ? best_index_ : outside_index_; }
    const CoalitionCandidate& best() const { return best_index_ >= 0 ? best_ : outside_; }
    // Whether the winner lies outside the window (the fallback chose it).
    bool outside() const { return best_index_ < 0 && outside_index_ >= 0; }
    long long offered() const { return offered_; }
    long long in_window() const { return in_window_; }

   private:
    bool Inside(double d) const { return d >= sigma1_ && d <= sigma2_; }
    double Gap(double d) const { return d < sigma1_ ? sigma1_ - d : d - sigma2_; }
    double sigma1_, sigma2_;
    int task_index_;
    long long trace_limit_;
    std::vector<TraceEntry>* trace_;
    bool fallback_;
    long long offered_ = 0, in_window_ = 0, best_index_ = -1, outside_index_ = -1;
    CoalitionCandidate best_, outside_;
  };

  // Eq. 5 over a whole Omega_rc (OptimalSelector on each in turn): the index
  // of the winner; -1 when none lies within [sigma1, sigma2] (with
  // `fallback`: only when Omega_rc is empty).
  static int SelectOptimalCoalition(const std::vector<CoalitionCandidate>& candidates,
                                    double sigma1, double sigma2, int task_index,
                                    long long trace_limit, std::vector<TraceEntry>* trace,
                                    bool fallback = false);
};

}  // namespace coalesce::allocation

#endif  // COALESCE_ALLOCATION_HIERARCHICAL_H_
