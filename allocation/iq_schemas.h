// The IQ-ASyMTRe reasoning of Zhang and Parker ("Task Allocation with
// Executable Coalitions in Multirobot Tasks", section III-A and [17]): robot
// capabilities as schemas over information instances with referents, the
// and-or solution space built from a task's required motor schemas, the
// extraction of potential solutions, their instantiation on the actual robots
// with the visibility query, information and coalition quality, and the
// expected cost of a coalition (section III-B.2).
//
// Information instances: F_G(X) is the global position of entity X, F_R(Y, X)
// the position of Y relative to X (what X's sensor sees of Y). Each instance
// also has a location: the robot that holds it (F_G(X)@R). Referents are
// symbols ("self" is the robot that runs the motor schema; "X1", "X2", ...
// are bound to robots on instantiation).
//
// The solution space for F_G is recursive (F_G(Y) <= F_G(X) + F_R(Y, X), and
// F_G(X) is again an F_G problem on X). The builder stops the recursion with a
// reference back to the node it repeats; extraction then yields solution
// fragments: terminal ones (no reference) and step ones (exactly one
// reference, to be solved on the newly bound robot). A potential solution is a
// chain step* terminal, and instantiation binds the chain to distinct robots
// layer by layer (a dynamic program over (coalition, chain end)), so the
// robots of an instantiated solution are exactly its coalition (section
// III-B.1: providers of information and the executor are all members).
#ifndef COALESCE_ALLOCATION_IQ_SCHEMAS_H_
#define COALESCE_ALLOCATION_IQ_SCHEMAS_H_

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "allocation/model.h"

namespace coalesce::allocation {

// An information instance pattern: type ("F_G", "F_R"), referent symbols and
// the symbol of the robot that holds it.
struct InformationInstance {
  std::string type;
  std::vector<std::string> referents;
  std::string location;
  bool operator==(const InformationInstance&) const = default;
  std::string ToString() const;  // "F_R(self,X1)@X1"
};

// The information types of the navigation domain, with their referent
// counts (the paper's (F_i, N_i)).
struct InformationType {
  std::string name;
  int referents = 1;
};
const std::vector<InformationType>& NavigationInformationTypes();

// Environmental sensors (ES), perceptual schemas (PS; an EPS reads an ES
// directly), reduction schemas (RPS, Table I), communication schemas (CS)
// and motor schemas (MS; an IMS is a motor schema that outputs information).
enum class SchemaKind { kEnvironmentalSensor, kPerceptual, kReduction, kCommunication, kMotor };
const char* SchemaKindName(SchemaKind kind);

// One schema, written in the symbols "s" (the robot it runs on, bound when the
// schema is used), "X" and "Y" (other referents, bound to fresh symbols).
struct Schema {
  std::string name;                         // "EPS:fiducial", "RPS:global+relative", ...
  SchemaKind kind = SchemaKind::kPerceptual;
  std::string sensor;                       // device kind an EPS/PS reads ("" for none)
  std::vector<InformationInstance> inputs;
  std::optional<InformationInstance> output;  // motor schemas: none
  // For an EPS: the referent it observes ("X"): instantiable only if the
  // robot's sensor sees that robot now (the visibility query).
  std::string observes;
  double cost = 0;                          // per activation, arbitrary cost units
};

// The schema costs the library is built with (section III-B.2: the cost of a
// coalition sums the activated MSs, PSs, ESs and CSs).
struct SchemaCosts {
  double motor = 1;
  double sensor = 1;         // an ES, counted with each PS/EPS that reads it
  double perceptual = 1;
  double reduction = 0.5;
  double communication = 1;
};

// The schema library of the paper's navigation domain: gps localization (a
// PS on the gps ES), relative position from a fiducial or camera EPS, the two
// RPSs of Table I, CS for any instance, and the motor schemas go_to_goal and
// localize, both needing F_G(s)@s.
struct SchemaLibrary {
  std::vector<Schema> schemas;
  const Schema* FindMotor(const std::string& name) const;  // nullptr: unknown
  static SchemaLibrary Navigation(const SchemaCosts& costs);
};

// The and-or solution space (Fig. 1). Node 0 is the root AND over the required
// motor schemas. An OR node (the paper's tOR) is an information instance and
// lists the schemas that can produce it; an AND node is one schema applied
// with bound symbols and lists one OR child per input. A recursion node is an
// OR node whose instance repeats an ancestor's with a fresh robot symbol: it is
// solved by the same subtree on the new robot.
struct SolutionNode {
  enum class Kind { kAnd, kOr, kRecursion };
  Kind kind = Kind::kOr;
  InformationInstance info;           // OR and recursion nodes
  int schema = -1;                    // AND: index into the library (root: -1)
  std::map<std::string, std::string> binding;  // AND: schema symbol -> tree symbol
  std::vector<int> children;
  int repeats = -1;                   // recursion: the OR node it repeats
};
struct SolutionSpace {
  std::vector<SolutionNode> nodes;
  std::vector<int> motor_schemas;     // library indices of the root's MSs
  int CountKind(SolutionNode::Kind kind) const;
};

// Builds the solution space for a task's required motor schemas (section
// III-A.2): for each MS input, every schema whose output unifies with it, and
// recursively their inputs. A branch that repeats an instance already on its
// path is cut (no cycles); a CS takes information only from a robot it is
// about. Throws std::invalid_argument for an unknown motor schema.
SolutionSpace BuildSolutionSpace(const SchemaLibrary& library,
                                 const std::vector<std::string>& motor_schemas);

// One activated schema of a fragment, with its symbols bound.
struct SchemaUse {
  int schema = -1;
  std::string host;        // symbol of the robot it runs on
  std::string source;      // CS: symbol of the sending robot
  std::string observed;    // EPS: symbol of the robot it observes
  std::string sensor;      // PS/EPS: device kind
};
// A potential solution fragment for one required instance F_G(self)@self:
// the schema uses below it down to the leaves, and, for a step fragment, the
// symbol ("X1") of the robot whose own F_G problem it relies on.
struct SolutionFragment {
  std::vector<SchemaUse> uses;
  std::string next;        // "" for a terminal fragment
  std::string Describe(const SchemaLibrary& library) const;
};
struct PotentialSolutions {
  std::vector<SolutionFragment> terminals;  // e.g. gps localization on self
  std::vector<SolutionFragment> steps;      // e.g. F_G(X1) via CS + F_R(self, X1)
  std::vector<int> motor_schemas;
};
// Extracts the potential solutions (section III-A.2): one decision per OR node
// from the root to the leaves. Supports spaces whose root needs F_G(self)@self
// (every MS of the navigation library); throws std::invalid_argument otherwise.
PotentialSolutions ExtractPotentialSolutions(const SchemaLibrary& library,
                                             const SolutionSpace& space);

// How instantiation judges the live configuration.
struct InstantiationModel {
  double reliability = 0.8;   // CS reliability factor (Fig. 2: 0.8)
  double gps_quality = 1;     // information quality of a gps PS (Fig. 2, section IV-A: 1)
  double min_quality = 0;     // a sighting counts only with quality > this
  bool require_comm = true;   // a CS needs a comm device on both robots, within range
  // Feasibility instead of executability: every EPS whose robot has the
  // sensor kind, and every CS, is taken as available whatever the configuration.
  bool ignore_configuration = false;
};

// A fragment instantiated on two robots: its cost and the product of its
// information qualities (sightings times the reliability of each CS).
struct Label {
  double cost = 0;
  double quality = 1;
  int fragment = -1;
  int parent = -1;             // index of the previous label in the search (-1: none)
};

// The link options from robot `self` to robot `next` (step fragments with
// self and X1 bound): the Pareto set of (cost, quality). Empty when no step
// fragment is instantiable now: an EPS whose robot does not see its target
// (out of range, out of field of view or occluded, as Visibility says), or a
// CS without comm.
std::vector<Label> InstantiateStep(const SchemaLibrary& library, const PotentialSolutions& solutions,
                                   const Problem& problem, const Visibility& visibility,
                                   const InstantiationModel& model, int self, int next);
// The terminal options on robot `self` (e.g. it has gps).
std::vector<Label> InstantiateTerminal(const SchemaLibrary& library,
                                       const PotentialSolutions& solutions, const Problem& problem,
                                       const InstantiationModel& model, int self);

// The information quality of one sighting-based instance, F_R from the sensor
// model and the live relative configuration: the sighting's quality, times
// the reliability for each CS that carries it (section III-A.3).
double InformationQuality(const Sighting& sighting, int communications, double reliability);
// Coalition quality: the product of the information qualities (section III-A.3).
double CoalitionQuality(const std::vector<double>& information_qualities);
// F(Q, task type) = Q^gamma (gamma 0: the task ignores quality; 1: success
// ratio equals quality). Expected cost = cost / F(Q, type) (section III-B.2);
// infinite when F is 0.
double SuccessRatio(double quality, double gamma);
double ExpectedCost(double cost, double quality, double gamma);

// One coalition found by InstantiateOnRobots.
struct InstantiatedSolution {
  std::vector<int> robots;     // sorted ascending; contains the executor
  std::vector<int> chain;      // executor first, the robot that terminates last
  std::vector<int> fragments;  // step fragments along the chain, then the terminal
  double cost = 0;             // summed schema costs, motor schemas included
  double quality = 0;          // coalition quality
};
struct InstantiationLimits {
  int max_size = 0;            // 0: any size (else the non-super-additive bound k)
  long long max_states = 1000000;  // search budget over (coalition, chain end) states
  // Chains whose expected cost cannot end at or below this are not extended
  // (cost only grows and quality only falls along a chain): the task's reward.
  double max_expected_cost = std::numeric_limits<double>::infinity();
};
struct Instantiation {
  std::vector<InstantiatedSolution> solutions;  // one per coalition, the lowest expected cost
  long long states = 0;
  bool truncated = false;      // the budget ran out: some coalitions are missing
};
// Binds the potential solutions of `executor`'s required instance to the
// actual robots (not in `excluded`), with `gamma` choosing among a
// coalition's alternatives by expected cost. Every coalition listed is
// executable now; its robots are exactly those its solution uses.
Instantiation InstantiateOnRobots(const SchemaLibrary& library, const PotentialSolutions& solutions,
                                  const Problem& problem, const Visibility& visibility,
                                  const InstantiationModel& model, int executor,
                                  const std::vector<bool>& excluded, double gamma,
                                  const InstantiationLimits& limits);

// The coalitions (sorted robot lists) that contain `executor` and for which
// some potential solution uses exactly their robots: with
// model.ignore_configuration the feasible ones, else the executable ones.
// Appends to `out`; returns false when the budget cut the count short.
bool CollectCoalitions(const SchemaLibrary& library, const PotentialSolutions& solutions,
                       const Problem& problem, const Visibility& visibility,
                       const InstantiationModel& model, int executor,
                       const std::vector<bool>& excluded, const InstantiationLimits& limits,
                       std::vector<std::vector<int>>& out);

// The same as local masks: bit j of a mask is robot `robots[j]` (the robots a
// chain from the executor reaches, executor first, at most 64).
bool CollectCoalitionMasks(const SchemaLibrary& library, const PotentialSolutions& solutions,
                           const Problem& problem, const Visibility& visibility,
                           const InstantiationModel& model, int executor,
                           const std::vector<bool>& excluded, const InstantiationLimits& limits,
                           std::vector<int>& robots, std::vector<uint64_t>& out);

// The device-level facts the schemas need.
bool HasDeviceKind(const Robot& robot, const std::string& kind);
// Whether robots a and b can run a CS now: both have a comm device and, with
// poses, their distance is within both comm ranges (a comm device without a
// range attribute reaches anywhere).
bool CanCommunicate(const Problem& problem, int a, int b);

}  // namespace coalesce::allocation

#endif  // COALESCE_ALLOCATION_IQ_SCHEMAS_H_
