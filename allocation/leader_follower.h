// The leader-follower coalition method of Chen, Yan, Chen and Sun, "Resource
// Constrained Multirobot Task Allocation with a Leader-Follower Coalition
// Method": the resource model (eq. 1-11), preliminary coalitions by monitoring
// distance (A.1-A.2), refinement (B.1-B.4), submission and allocation by
// principle (15), tasks online in priority order; and `exhaustive-15`, the
// paper's comparison (section V): every feasible coalition, allocated by (15).
//
// Only the device form of the problem is used: counts n_{i,k} and functional
// elements (p_l)_{i,k} come from Robot::devices, normalised by the attribute
// maxima (p_l)_k of ResourceSpace::kinds. What eq. 8 cannot express is
// applied around the method, not inside it: robots below robot_requires
// leave the pool before A.1 (the only place Robot::resources is read), and
// a task with locational constraints or a coalition `requires` has each
// candidate coalition judged by the common check (requirements.h), refined
// from its preliminary coalition or dropped, with the reason in the trace.
// A task with roles is read in its device form (task_views.h, DeviceView).
#ifndef COALESCE_ALLOCATION_LEADER_FOLLOWER_H_
#define COALESCE_ALLOCATION_LEADER_FOLLOWER_H_

#include <string>
#include <vector>

#include "allocation/model.h"
#include "allocation/tree.h"

namespace coalesce::allocation {

// Two coalition utilities closer than this are a tie under principle (15).
inline constexpr double kUtilityTieTolerance = 1e-9;

// Eq. 9: f(p) = 1 - e^{-p}, the utility of one functional element whose value
// p is normalised to [0, 1] by the element's maximum (p_l)_k.
double FunctionalElementUtility(double normalised_value);

// A task's constraint on one device kind s_k (eq. 5-7): n_{j,k} devices, each
// with at least (p_l)_{j,k} of every functional element, weighted lambda_{j,k}
// in eq. 11.
struct ResourceConstraint {
  int kind = -1;             // index into ResourceSpace::kinds
  int count = 0;             // n_{j,k}
  std::vector<double> min;   // raw units (not normalised), one per attribute of the kind; 0: none
  double weight = 0;         // lambda_{j,k}
};

// A task's constraints in rarity order: needs[0] is the key resource (A.1).
// Only kinds the task needs appear; every other kind has lambda_{j,k} = 0.
struct TaskConstraints {
  std::vector<ResourceConstraint> needs;
};

// Builds task `task`'s constraints from its Need list. Several needs of one
// kind are merged (Chen et al. have one (n, P, lambda) per kind): counts add,
// each minimum is the strictest, the weight the largest. This is conservative:
// every coalition found meets every need. Throws InputError (path
// "tasks[i].needs[n].kind" or ".min.<attr>") for an undeclared kind or
// attribute, and (path "resource_space.<kind>.attributes.<attr>.max") for a
// maximum that is not positive.
TaskConstraints BuildTaskConstraints(const Problem& problem, int task);

// Eq. 8: every functional element of `device` (of the constraint's kind) is at
// least the task's minimum. Compared in raw units, which is the same as
// comparing the normalised values (one positive maximum per element) and
// immune to rounding in the division. A missing attribute counts as 0.
bool DeviceIsUseful(const ResourceSpace& space, const Device& device,
                    const ResourceConstraint& constraint);

// Eq. 10: u_{i,k} = n_{i,k} / L_k * sum_l f((p_l)_{i,k}), over the robot's
// devices of the constraint's kind that satisfy eq. 8 only. A robot with two
// useful devices of one kind has n_{i,k} = 2, and each device contributes its
// own elements: sum over useful devices of (1 / L_k) sum_l f(p_l / (p_l)_k),
// which is the paper's formula when the devices are alike. A kind with no
// attributes (L_k = 0) contributes n_{i,k}.
double ResourceUtility(const ResourceSpace& space, const Robot& robot,
                       const ResourceConstraint& constraint);

// Number of the robot's devices that satisfy eq. 8 for the constraint: its
// contribution to n_{j,k}.
int UsefulDeviceCount(const ResourceSpace& space, const Robot& robot,
                      const ResourceConstraint& constraint);

// Eq. 11: u_i(t_j) = sum_k lambda_{j,k} u_{i,k}, counting only the
// constraints from index `from_need` on (B.3.2: when s_1..s_{k-1} are met,
// only s_k..s_K count). from_need = 0 is the full eq. 11.
double RobotUtility(const ResourceSpace& space, const Robot& robot,
                    const TaskConstraints& constraints, int from_need = 0);

// A robot as one task sees it (B.1): per constraint q, its useful device
// count, its device count of that kind whether useful or not, and weighted
// utility lambda_q u_{i,q}; suffix[q] = sum over q' >= q (suffix has
// needs.size() + 1 entries, the last 0). to_place: its distance to the
// task's place (m; 0 without a pose or a place), which only breaks ties of
// equal utility under principle (15): Chen et al.'s model is blind to
// distance beyond d, and a team of one type ties everywhere. ProfileRobot
// leaves it 0; the online loop fills it. B.3.3 keeps its lower-index order
// among equal followers.
struct RobotProfile {
  std::vector<int> useful;
  std::vector<int> held;
  std::vector<double> utility;
  std::vector<double> suffix;
  double to_place = 0;
};
RobotProfile ProfileRobot(const ResourceSpace& space, const Robot& robot,
                          const TaskConstraints& constraints);
// Profiles of every robot of the problem (index = robot index).
std::vector<RobotProfile> ProfileRobots(const Problem& problem, const TaskConstraints& constraints);

// A.1: the robots in `available` (robot indices) holding at least one device
// of the key resource (needs[0]) that satisfies eq. 8. Ascending.
std::vector<int> NominateLeaders(const std::vector<RobotProfile>& profiles,
                                 const std::vector<int>& available);

// Eq. 12-13: C_i(t_j) = {L_i = {r_i}, F_i}.
struct PreliminaryCoalition {
  int leader = -1;              // robot index
  std::vector<int> followers;   // robot indices, ascending
};

// A.2: for each leader, the other robots of `available` whose Euclidean
// distance (x, y of Robot::pose, metres) to the leader is less than
// `monitoring_distance` (m, > 0). A robot may follow several leaders, and a
// leader may follow another (the paper's C_8(t_1) holds r_10). A robot with
// no pose is at no known distance: it follows nobody and a leader without a
// pose has no followers. A uniform grid of cell d keeps this O(I) per leader
// in the worst case and O(neighbours) in practice.
std::vector<PreliminaryCoalition> FormPreliminaryCoalitions(
    const Problem& problem, const std::vector<int>& leaders, const std::vector<int>& available,
    double monitoring_distance);

// Eq. 14: SC_i(t_j) = {L_i^SC, F_i^SC, u_i^SC}, the outcome of B.1-B.4.
struct SubmittedCoalition {
  int leader = -1;
  std::vector<int> followers;      // in the order B.3.3 took them
  std::vector<double> gains;       // utility each follower added (B.3.2 count), same order
  double leader_utility = 0;       // B.2: full eq. 11 of the leader
  double utility = 0;              // u_i^SC(t_j)
  bool submitted = false;          // B.4 reached
  int failed_need = -1;            // B.3.4: index into TaskConstraints::needs
  std::vector<int> Robots() const;  // leader and followers, ascending
};

// B.1-B.4 on one preliminary coalition. B.2 moves the leader in with its full
// utility; B.3 visits the constraints in rarity order and, while the
// coalition's useful devices of s_k are fewer than n_{j,k}, takes the
// remaining follower with the largest utility over s_k..s_K (B.3.2) among
// those holding a useful s_k (B.3.3; equal utilities: lower robot index), and
// adds that utility; a follower's devices of later kinds count towards those
// kinds too. Fails (B.3.4) when no follower holds a useful s_k. When `trace`
// is given, the B.3.3 selections, a B.3.4 failure or the B.4 submission (with
// B.2's leader utility) are appended for task `task`.
SubmittedCoalition RefineCoalition(const TaskConstraints& constraints,
                                   const std::vector<RobotProfile>& profiles,
                                   const PreliminaryCoalition& coalition,
                                   std::vector<TraceEntry>* trace = nullptr, int task = -1,
                                   const Problem* problem = nullptr);

// A coalition bidding for a task under principle (15).
struct CoalitionCandidate {
  int leader = -1;
  std::vector<int> robots;  // ascending
  double utility = 0;
  double distance = 0;      // members' summed distance to the task's place (m)
};

// Principle (15): among the candidates of smallest size, the one of largest
// utility. Utilities within kUtilityTieTolerance tie; ties go to the smaller
// summed distance to the task's place (the paper does not say; its scores
// are blind to distance, so on a team of one type every coalition ties, and
// the lowest robot indices sent far robots to the crate: warehouse_30), then
// the lexicographically smallest robot set, then the lowest leader index
// (the paper's SC_5(t_2) and SC_9(t_2) are the same set with equal utility
// 0.7, and it picks SC_5). Returns the index into `candidates`, -1 when empty.
int AllocateByPrinciple15(const std::vector<CoalitionCandidate>& candidates);

// True when the robots' useful devices meet every constraint's count.
bool MeetsConstraints(const TaskConstraints& constraints,
                      const std::vector<RobotProfile>& profiles, const std::vector<int>& robots);

// The utility u^SC of a fixed coalition `robots` (ascending, containing
// `leader`) under the B.2-B.3 accounting: RefineCoalition with the other
// members as followers. Members refinement does not take add nothing (a
// surplus member serves no unmet constraint); on a minimum-size feasible
// coalition refinement takes every member. Returns -1 when infeasible.
double CoalitionUtility(const TaskConstraints& constraints,
                        const std::vector<RobotProfile>& profiles, int leader,
                        const std::vector<int>& robots);

// The order tasks are served online: decreasing priority, then earlier
// arrival, then id, then index.
std::vector<int> TaskOrder(const Problem& problem);

struct LeaderFollowerParams {
  double monitoring_distance = 3.0;  // d, m, > 0 (the paper gives no value)
  // Per task, how many preliminary coalitions (in leader order) get their
  // A.2, B.3 and B.4 trace entries and their (15) verdict; the rest are
  // counted in one A.2 summary entry, and (15)'s selection is always traced.
  // A 10,000-robot round has thousands of leaders a task, and writing all
  // their entries took most of the round (as hierarchical's trace_candidates).
  long long trace_coalitions = 200;
  // When no preliminary coalition submits at d but the available robots
  // together meet the task's constraints, d doubles until one does or d
  // covers every robot (trace step A.2, verdict "widened"). Not in the paper,
  // which gives no d: a team spread wider than d (two foragers 4.7 m apart,
  // d = 3) otherwise never serves a task it can serve.
  bool widen = true;
};
// Reads allocation.params ({monitoring_distance, trace_coalitions, widen}); null
// gives the defaults.
LeaderFollowerParams ParseLeaderFollowerParams(const Tree& params);

// The leader-follower method: for each task in TaskOrder, A.1, A.2, B.1-B.4
// on the robots neither busy nor taken by an earlier task, then (15).
// Assignments carry score = u^SC ("utility") and the leader; stats count
// preliminary coalitions (generated, evaluated) and submitted ones
// (feasible); messages = task announcements to available robots plus bids.
Result AllocateLeaderFollower(const Problem& problem, const LeaderFollowerParams& params);

struct Exhaustive15Params {
  // kMonitoring (default): a coalition is a leader holding a useful key
  // resource and members each within d of it, the structure of eq. 12-13 and
  // A.2; this is the only reading under which the paper's comparison
  // (section V) gives its published result. kAll: every subset of the
  // available robots, no distance condition.
  enum class Scope { kMonitoring, kAll };
  Scope scope = Scope::kMonitoring;
  double monitoring_distance = 3.0;  // m, > 0, for kMonitoring
  int max_pool = 20;                 // a leader with more candidate members: task unassigned
  bool widen = true;                 // kMonitoring: d doubles as LeaderFollowerParams::widen
};
// Reads {monitoring_distance, scope: monitoring|all, max_pool, widen}.
Exhaustive15Params ParseExhaustive15Params(const Tree& params);

// exhaustive-15: for each task in TaskOrder, every coalition of available
// robots that meets the task's constraints (within the scope), scored by
// CoalitionUtility (the best leader in it), allocated by (15). Sizes are
// enumerated upwards and the search stops after the first size with a
// feasible coalition: (15) minimises size first, so the choice is the one a
// complete enumeration makes. Stats: generated = distinct coalitions formed,
// evaluated = (leader, coalition) utilities computed, feasible = distinct
// coalitions meeting the constraints.
Result AllocateExhaustive15(const Problem& problem, const Exhaustive15Params& params);

}  // namespace coalesce::allocation

#endif  // COALESCE_ALLOCATION_LEADER_FOLLOWER_H_
