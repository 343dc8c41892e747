// Vig and Adams, "Multi-Robot Coalition Formation" (IEEE T-RO 2006): the
// Shehory-Kraus coalition algorithm modified for robots.
//
// Stage 1 (section IV-E): every coalition of at most k robots is formed; its
// capability vector B_C is combined from the members' vectors; for each task
// whose requirement vector it covers, the locational constraints are checked
// by arc consistency (section IV-B) and the expected net outcome e (the task
// value minus the cost of unutilised resources) is computed; each coalition
// keeps its best task (the pair goes into H_CT).
// Stage 2: iteratively, the best value e_max is located, every pair within
// the window (default 5%) of it is retained, the pairs are ranked by the
// balance coefficient (eq. 3) or the fault-tolerance coefficient (eq. 18-21),
// the chosen coalition's CSP is solved in full (a false positive of arc
// consistency falls back to the next best pair), the coalition is formed and
// its members and task are deleted.
//
// Coalitions have at most k members: Table I forms pairs with k = 2 (the
// text of section V-B says "fewer than k", which would forbid them).
//
// Reading of stage 2 used here (the printed steps are ambiguous): e_max is
// the best value over all agents' lists (Shehory-Kraus's original exchange of
// best values, one broadcast round), and the window pair with the highest
// ranking key wins (a second broadcast round). The literal reading, with a
// per-agent e_max and step 5 choosing by value, cannot give Table I readings
// 1-3 "with BC": robot 3 would broadcast {1,3} for task 2 at value 100 and win.
//
// Ties in stage 2 (equal key and value) go to the smaller coalition, then to
// the lower robot indices, then to the lower task index; a robot class
// contributes its lowest-index robots (section IV-D). Fig. 4(a)'s {R1, R34,
// R35} and Table I's {1,3} follow from this rule.
//
// Distributed cost model (section IV-A, Fig. 13), simulated centrally but
// counted. Stage 1 needs no messages: each agent evaluates the coalitions it
// is a member of (eq. 2). stats.extra "stage1.member_evaluations" sums the
// members of every enumerated coalition (the evaluations the team makes in
// all), "stage1.max_coalitions_per_agent" is the busiest agent's list, and
// "eq1.coalitions_per_agent_split" / "eq2.coalitions_per_agent_member" give
// eq. 1 and eq. 2 for n identical robots. Stage 2 sends, per selection round,
// one message from every active agent to every other active agent. A
// message is a 12-byte header (sender, iteration, round; 4 bytes each) plus
// its payload: round 1 carries the agent's best value (8 bytes); round 2 the
// task id (4), the coalition as a bitmask over the team (ceil(n / 8) bytes),
// the value (8) and the ranking key (8). A false positive of the CSP repeats
// both rounds.
#ifndef COALESCE_ALLOCATION_VIG_ADAMS_H_
#define COALESCE_ALLOCATION_VIG_ADAMS_H_

#include <map>
#include <string>
#include <vector>

#include "allocation/method.h"
#include "allocation/model.h"
#include "allocation/tree.h"

namespace coalesce::allocation {

// The size function of eq. 19 and its decreasing counterpart -f(n) (Fig. 4(b)).
enum class SizeFunctionKind { kIncreasing, kDecreasing };

// The cost of unutilised resources, in monetary (task value) units per unit
// of over-supplied capability. A scalar applies to every dimension the task
// requires at the coalition level; a map applies to the named dimensions only
// (and may name dimensions the task does not require, whose whole supply is
// then unutilised).
struct UnusedCost {
  double scalar = 1;
  bool by_dimension = false;
  std::map<std::string, double> per_dimension;
};

struct VigAdamsOptions {
  int k = 3;             // maximum coalition size
  double window = 0.05;  // fraction of e_max kept in stage 2 step 2
  // Stage 2 ranking without the FTC: 0 ranks by value (Shehory-Kraus);
  // 1 ranks by the BC (stage 2 step 3-4); in between (an extension, not in
  // the paper) ranks by balance * BC + (1 - balance) * e / e_max.
  double balance = 1;
  bool ftc = false;        // rank by the FTC (eq. 18) instead
  double w_balance = 0.5;  // w1 of eq. 18; w2 = 1 - w1
  double lambda = 0.5;     // eq. 19 says 0 < lambda < 1; Fig. 3 plots 1.0 too
  SizeFunctionKind size_function = SizeFunctionKind::kIncreasing;
  UnusedCost cost_unused;
  bool class_reduction = true;          // section IV-D
  // Which of a class's interchangeable robots go: the nearest the task's
  // place (true), or the lowest indices, as the papers' Fig. 4 coalitions
  // {r1, r34, r35} are listed (false).
  bool nearest_members = true;
  long long max_candidates = 20000000;  // guard on the stage-1 enumeration
  // Not a param: true runs the search as it was before its pruning (every
  // class multiset evaluated against every task, stage 2 rescanning every
  // candidate and sorting the whole window). Kept so that tests can check the
  // pruned search against it on random instances.
  bool reference_search = false;

  // Parses allocation.params. Bad values throw InputError with the param's
  // path ("allocation.params.ftc.lambda").
  static VigAdamsOptions FromParams(const Tree& params);
};

// The method's parameters, for --help.
std::vector<ParamSpec> VigAdamsParamSpecs();

// Result details: each assignment's score is the expected net outcome e;
// details hold "net_value", "value", "unused_cost", "balance" (BC, eq. 3),
// "ftc" (eq. 18, when enabled), "key" (the stage-2 ranking key) and
// "iteration". stats.extra holds "balance.<task id>", "ftc.<task id>" and
// "net_value.<task id>" for each formed coalition, the CSP counters
// ("csp.false_positives", ...), the per-agent loads of eq. 1 and eq. 2 and
// the messages and bytes of each stage-2 iteration ("stage2.iteration<i>.*").
class VigAdams : public Method {
 public:
  Result Allocate(const Problem& problem, const Tree& params) const override;
  Result Allocate(const Problem& problem, const VigAdamsOptions& options) const;

  // The resource dimensions: problem.space.dimensions, or, when the device
  // form left them empty, "K" (count, sum) and "K.attr" per kind and
  // attribute, kinds by rarity then name (mirrors FinishResourceSpace).
  static std::vector<ResourceSpace::Dimension> Dimensions(const ResourceSpace& space);
  // A robot's capability vector B_{A_i} over `dims` (section III-A). Device
  // form: counts of devices per kind and attributes combined over the robot's
  // devices of that kind by the dimension's rule (mirrors
  // DeriveRobotResources). Plain form (no kinds): robot.resources.
  static std::vector<double> CapabilityVector(const ResourceSpace& space,
                                              const std::vector<ResourceSpace::Dimension>& dims,
                                              const Robot& robot);
  // B_C (stage 1 step 1): the members' vectors combined per dimension by its
  // rule (the paper sums; sum is every paper instance's rule).
  static std::vector<double> CoalitionCapabilities(
      const std::vector<ResourceSpace::Dimension>& dims,
      const std::vector<std::vector<double>>& members);
  // The task's coalition-level requirement B_t: coalition_requires, raised on
  // each count dimension "K" to the number of the task's slots of kind K.
  static std::vector<double> RequirementVector(const std::vector<ResourceSpace::Dimension>& dims,
                                               const Task& task);
  // Stage 1 step d: e = taskvalue - sum_u c_u * max(0, B_C,u - B_t,u).
  static double ExpectedNetOutcome(double task_value,
                                   const std::vector<ResourceSpace::Dimension>& dims,
                                   const std::vector<double>& coalition,
                                   const std::vector<double>& requirement, const UnusedCost& cost);
  // Net contributions r_i of eq. 3: r_i = taskvalue * s_i, where s_i is
  // member i's share b_i,u / sum_j b_j,u averaged over the task's required
  // dimensions u, so the r_i sum to taskvalue and BC <= 1 (the corollary of
  // eq. 17). In Fig. 4 and Table I (one dimension, taskvalue = requirement,
  // exact coalitions) r_i is the member's own capability b_i. `members` are
  // the members' capability vectors, `coalition` is B_C.
  static std::vector<double> NetContributions(double task_value,
                                              const std::vector<std::vector<double>>& members,
                                              const std::vector<double>& coalition,
                                              const std::vector<double>& requirement);
  // Eq. 3: BC = (r_1 * ... * r_n) / (taskvalue / n)^n. 1 for a perfectly
  // balanced coalition; taskvalue must be > 0.
  static double BalanceCoefficient(const std::vector<double>& contributions, double task_value);
  // Eq. 19: f(n) = 1 - exp(-lambda n); the decreasing variant is -f(n).
  static double SizeFunction(int n, double lambda, SizeFunctionKind kind);
  // Eq. 18 / 20: FTC = w1 * BC + (1 - w1) * size function.
  static double FaultToleranceCoefficient(double balance, int n, double w_balance, double lambda,
                                          SizeFunctionKind kind);
};

}  // namespace coalesce::allocation

#endif  // COALESCE_ALLOCATION_VIG_ADAMS_H_
