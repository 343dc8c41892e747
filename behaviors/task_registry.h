// Task types by name: each names the behavior that carries a task of that
// type out. The built-in types register themselves on first use; a user's
// own type joins with TaskRegistry::Global().Register before a scenario
// naming it is loaded, without editing the library. Scenario loading rejects
// a task type this registry does not know.
#ifndef COALESCE_BEHAVIORS_TASK_REGISTRY_H_
#define COALESCE_BEHAVIORS_TASK_REGISTRY_H_

#include <functional>
#include <memory>
#include <string>

#include "behaviors/named_registry.h"
#include "behaviors/task_behavior.h"

namespace coalesce::behaviors {

struct TaskTypeInfo {
  std::string name;  // as written in a scenario's tasks[].type
  std::string help;  // one line
  // A fresh behavior for one task (TaskBehavior::Start is called next).
  std::function<std::unique_ptr<TaskBehavior>()> make;
};

class TaskRegistry : public NamedRegistry<TaskTypeInfo> {
 public:
  // The process-wide registry, built-in types registered on first use.
  static TaskRegistry& Global();
  // As NamedRegistry::Register; also throws when `make` is empty.
  void Register(TaskTypeInfo info);
};

}  // namespace coalesce::behaviors

#endif  // COALESCE_BEHAVIORS_TASK_REGISTRY_H_
