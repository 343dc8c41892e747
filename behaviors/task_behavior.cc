#include "behaviors/task_behavior.h"

namespace coalesce::behaviors {

// Each task type's behavior lives in its own file; this is the one place that
// names them all.
std::unique_ptr<TaskBehavior> MakeTaskBehavior(const std::string& type) {
  (void)type;
  return nullptr;
}

}  // namespace coalesce::behaviors
