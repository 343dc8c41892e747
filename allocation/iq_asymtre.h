// The iq-asymtre method: task allocation with executable coalitions (Zhang
// and Parker, sections III-B to III-D). Each task names the motor schemas it
// needs (by default from its type) and, optionally, the robot that must run
// them; IQ-ASyMTRe (allocation/iq_schemas.h) finds the executable coalitions
// for it from the live configuration (Problem::visibility, or poses when that
// is null). The Easy auction (Algorithms 1-2) collects bids whose expected
// cost does not exceed the task's reward and assigns them greedily; a task
// with no beneficial bid goes to the IMS auction, where its executor submits
// information task requests (find-entity) that the auctioneer auctions in
// turn and records as preconditions of the initiating task (Result::plan).
//
// Task params (strict): robot (id of the robot that runs the motor schemas;
// absent: any free robot may), goal ([x, y] m, carried for the behavior),
// motor_schemas (list of go_to_goal | localize; default navigate ->
// [go_to_goal], localize -> [localize]). A task of another type with roles
// (Task::roles) has one executor per role instance, whose motor schema needs
// the role's information (task_views.h, IqExecutorViews): its coalition is
// the executors and their own-pose chains, bid as one in the Easy auction
// (allocation/README.md, "One task, every method"). Other tasks without
// motor schemas are left unassigned.
#ifndef COALESCE_ALLOCATION_IQ_ASYMTRE_H_
#define COALESCE_ALLOCATION_IQ_ASYMTRE_H_

#include <map>
#include <string>
#include <vector>

#include "allocation/iq_schemas.h"
#include "allocation/method.h"

namespace coalesce::allocation {

struct IqAsymtreConfig {
  int k = 0;                         // maximum coalition size (non-super-additive bound); 0: any
  SchemaCosts costs;
  double find_entity_cost = 2;       // IMS find-entity, per activation
  double find_entity_cost_per_m = 0.5;  // plus this per metre between searcher and target
  double find_entity_quality = 0.75;    // sighting quality assumed once the entity is found
  InstantiationModel model;          // reliability, gps quality, min quality, comm rule
  // F(Q, type) = Q^gamma: gamma per task type, `default` for the rest.
  std::map<std::string, double> success{{"navigate", 0.5}, {"localize", 1}, {"track", 2}};
  double success_default = 1;
  double quality_a = 2;              // pose fallback sensor model exponents (distance, bearing)
  double quality_b = 2;
  bool ims = true;                   // run the IMS phase for tasks without beneficial bids
  double bid_wait = 1;               // s, the auctioneer's wait for bids per phase
  long long max_states = 200000;     // search budget per executor

  double Gamma(const std::string& task_type) const;
};

// Parses allocation.params; unknown keys and values out of range throw
// InputError with the key's path.
IqAsymtreConfig ParseIqAsymtreParams(const Tree& params);
std::vector<ParamSpec> IqAsymtreParamSpecs();

// What a task asks of IQ-ASyMTRe, from its type and params.
struct IqTaskSpec {
  std::vector<std::string> motor_schemas;  // empty: not a task this method can serve
  std::vector<int> executors;              // robot indices that may run them
  double gamma = 1;
};
// Throws InputError (path "tasks[i].params...") for bad task params.
IqTaskSpec ParseIqTask(const Problem& problem, int task, const IqAsymtreConfig& config);

// Section IV-B, Table II: over all tasks, the distinct coalitions (robot sets)
// that are feasible (a potential solution uses exactly their robots, whatever
// the configuration) and executable (the same, now), of size <= config.k
// (any size when 0), and how many tasks have an executable coalition.
struct CoalitionCounts {
  long long feasible = 0;
  long long executable = 0;
  int tasks_enabled = 0;
  bool complete = true;              // false: the search budget cut a count short
};
CoalitionCounts CountCoalitions(const Problem& problem, const Visibility& visibility,
                                const IqAsymtreConfig& config);

// The pose-based visibility used when Problem::visibility is null. Mirrors
// GeometricVisibility (allocation/visibility.h): a device with fov [deg] and
// range [m] sees a robot with d <= range and |bearing| <= fov/2, quality
// q = (1 - (d/range)^a) (1 - (|bearing|/(fov/2))^b), clamped to [0, 1], with a
// and b from the device's quality_a / quality_b or the given defaults; no
// occlusion. Copies the robots.
class IqPoseVisibility : public Visibility {
 public:
  IqPoseVisibility(const std::vector<Robot>& robots, double a, double b);
  std::optional<Sighting> Sees(int observer, int device, int target) const override;

 private:
  std::vector<Robot> robots_;
  double a_, b_;
};

class IqAsymtre : public Method {
 public:
  Result Allocate(const Problem& problem, const Tree& params) const override;
};

}  // namespace coalesce::allocation

#endif  // COALESCE_ALLOCATION_IQ_ASYMTRE_H_
