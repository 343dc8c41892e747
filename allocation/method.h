// The one face every coalition method shows, and the registry that names
// them. A user's own method joins by calling Registry::Register from their own
// code; nothing here needs editing.
#ifndef COALESCE_ALLOCATION_METHOD_H_
#define COALESCE_ALLOCATION_METHOD_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "allocation/model.h"
#include "allocation/tree.h"

namespace coalesce::allocation {

// A named parameter with its range, for --help and validation (OMPL style).
struct ParamSpec {
  std::string name;         // dotted for nested maps: "ftc.lambda"
  std::string type;         // number | integer | bool | string | enum
  std::string default_value;
  std::string range;        // "[0, 1]", "k >= 1", "increasing|decreasing"
  std::string help;
};

class Method {
 public:
  virtual ~Method() = default;
  // Forms coalitions for the problem's tasks. `params` is the scenario's
  // allocation.params map (or null); a bad parameter throws InputError with
  // its path. Deterministic: the same problem and params give the same result.
  virtual Result Allocate(const Problem& problem, const Tree& params) const = 0;
};

struct MethodInfo {
  std::string name;         // as on the command line: leader-follower, vig-adams, ...
  std::string help;         // one line
  std::vector<ParamSpec> params;
  std::function<std::unique_ptr<Method>()> make;
  // Optional: reads `params` (and the tasks' own params) as Allocate would
  // and throws the InputError Allocate would throw, without allocating, so a
  // loader rejects a bad parameter with its position before a run starts.
  // (A default member initializer, so four-field registrations stay warning-free.)
  std::function<void(const Problem& problem, const Tree& params)> check_params = {};
};

class Registry {
 public:
  // The process-wide registry, with the built-in methods registered on first use.
  static Registry& Global();

  // Throws std::invalid_argument when the name is taken.
  void Register(MethodInfo info);
  const MethodInfo* Find(const std::string& name) const;
  // Sorted by name.
  std::vector<const MethodInfo*> List() const;

 private:
  std::vector<std::unique_ptr<MethodInfo>> methods_;
};

// Runs method `name` on `problem`: validates the problem, allocates, and fills
// `unassigned` and `idle` consistently. Throws InputError for an unknown method
// (path "allocation.method") or a bad parameter.
Result RunMethod(const std::string& name, const Problem& problem, const Tree& params);

// Checks `params` for method `name` on `problem` with the method's
// check_params (nothing for a method without one); throws the InputError
// RunMethod would throw for a bad parameter or an unknown method.
void CheckMethodParams(const std::string& name, const Problem& problem, const Tree& params);

// Each built-in method registers itself through one of these (one per file).
void RegisterLeaderFollower(Registry& registry);  // leader-follower, exhaustive-15
void RegisterVigAdams(Registry& registry);        // vig-adams
void RegisterHierarchical(Registry& registry);    // hierarchical
void RegisterIqAsymtre(Registry& registry);       // iq-asymtre
void RegisterOptimal(Registry& registry);         // optimal
void RegisterOptimalIlp(Registry& registry);      // optimal-ilp

}  // namespace coalesce::allocation

#endif  // COALESCE_ALLOCATION_METHOD_H_
