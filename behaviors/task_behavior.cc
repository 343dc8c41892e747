#include "behaviors/task_behavior.h"

#include "behaviors/box_push.h"
#include "behaviors/forage.h"
#include "behaviors/sentry.h"
#include "behaviors/find_entity.h"
#include "behaviors/navigate.h"

namespace coalesce::behaviors {

// Each task type's behavior lives in its own file; this is the one place that
// names them all.
std::unique_ptr<TaskBehavior> MakeTaskBehavior(const std::string& type) {
  if (type == "box_push") return std::make_unique<BoxPushBehavior>();
  if (type == "forage") return std::make_unique<ForageBehavior>(false);
  if (type == "cleanup") return std::make_unique<ForageBehavior>(true);
  if (type == "sentry") return std::make_unique<SentryBehavior>();
  if (type == "navigate") return std::make_unique<NavigateBehavior>();
  if (type == "find_entity") return std::make_unique<FindEntityBehavior>();
  return nullptr;
}

}  // namespace coalesce::behaviors
