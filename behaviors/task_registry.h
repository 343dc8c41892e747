// Task types by name: each names the behavior that carries a task of that
// type out, its numeric parameters (TaskSpec::numbers) with defaults and
// ranges, and the judge that holds the behavior's word against the world
// (task_judge.h). The built-in types register themselves on first use; a
// user's own type joins with TaskRegistry::Global().Register before a
// scenario naming it is loaded, without editing the library. Scenario
// loading rejects a task type this registry does not know, and a number its
// type does not declare or that lies outside its range.
//
// What the task manager still decides by name: nothing about a registered
// type. The find-entity plan step of IQ-ASyMTRe (allocation's PlanStep) runs
// as the built-in "find_entity" type (task_manager_plan.cc): the method
// names the step, the manager maps it to the type that carries it out.
// Outside it, by name still: tools/cli/overlay.cc draws the built-in types'
// areas (a picture, not a verdict; another type gets the plain marks), and
// allocation's IQ-ASyMTRe picks motor schemas by type (allocation must not
// see this registry).
#ifndef COALESCE_BEHAVIORS_TASK_REGISTRY_H_
#define COALESCE_BEHAVIORS_TASK_REGISTRY_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "allocation/model.h"
#include "behaviors/named_registry.h"
#include "behaviors/task_behavior.h"
#include "behaviors/task_judge.h"

namespace coalesce::behaviors {

// The fields after `make` have defaults, so {name, help, make} still
// declares a type; name the rest with designated initializers.
struct TaskTypeInfo {
  std::string name;  // as written in a scenario's tasks[].type
  std::string help;  // one line
  // A fresh behavior for one task (TaskBehavior::Start is called next).
  std::function<std::unique_ptr<TaskBehavior>()> make;
  // The keys a scenario's tasks[].numbers may set; the loader checks each
  // against its range and fills in the defaults.
  std::vector<NumberParam> params{};
  // The roles a task of this type needs, with counts from the task
  // (task_roles.h): every method's view derives from them
  // (allocation/task_views.h) and the coalition is bound to them before it
  // runs. Empty: the type declares none, and a task states its needs.
  std::function<std::vector<allocation::Role>(const TaskSpec&)> roles{};
  // The ground-truth judge when the behavior finishes; empty: the
  // behavior's word stands.
  TaskJudge judge{};
  // What is left after a repair; empty: the task restarts as first given.
  TaskResume resume{};
  // The task manager records when spec.target first moves while the task
  // runs (JudgeInput::target_moved_at): a sentry's intruder.
  bool watches_target_motion = false;
  // Its members may back off and wait to let another coalition by
  // (jam_monitor.h's yield rule): robots that only drive somewhere, not
  // ones holding a box or a post.
  bool yields_in_jams = false;
  // Member 0 takes the goal and the others line up behind it by index
  // (navigate.h): the task manager hands members nearest the goal first,
  // member 0 one that can play the type's first role (TaskManager::RoleOrder).
  bool lines_up_at_goal = false;
};

class TaskRegistry : public NamedRegistry<TaskTypeInfo> {
 public:
  // The process-wide registry, built-in types registered on first use.
  static TaskRegistry& Global();
  // As NamedRegistry::Register; also throws when `make` is empty or a
  // parameter's default lies outside its range.
  void Register(TaskTypeInfo info);
};

}  // namespace coalesce::behaviors

#endif  // COALESCE_BEHAVIORS_TASK_REGISTRY_H_
