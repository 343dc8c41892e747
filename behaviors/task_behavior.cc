#include "behaviors/task_behavior.h"

#include "behaviors/find_entity.h"
#include "behaviors/navigate.h"

namespace coalesce::behaviors {

// Each task type's behavior lives in its own file; this is the one place that
// names them all.
std::unique_ptr<TaskBehavior> MakeTaskBehavior(const std::string& type) {
  if (type == "navigate") return std::make_unique<NavigateBehavior>();
  if (type == "find_entity") return std::make_unique<FindEntityBehavior>();
  return nullptr;
}

}  // namespace coalesce::behaviors
