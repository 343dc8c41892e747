#include "behaviors/task_registry.h"

#include <stdexcept>
#include <utility>

#include "behaviors/box_push.h"
#include "behaviors/find_entity.h"
#include "behaviors/forage.h"
#include "behaviors/navigate.h"
#include "behaviors/sentry.h"

namespace coalesce::behaviors {
namespace {

// The built-in types, in the order error messages list them. Each type's
// behavior lives in its own file; this is the one place that names them all.
void RegisterBuiltins(TaskRegistry& r) {
  r.Register({"box_push", "push the target box `distance` m along `direction`; a watcher may track it",
              [] { return std::make_unique<BoxPushBehavior>(); }});
  r.Register({"forage", "search for `count` pucks (of `color`) and push them into the goal area",
              [] { return std::make_unique<ForageBehavior>(false); }});
  r.Register({"cleanup", "push `count` pucks (of `color`) against the arena walls",
              [] { return std::make_unique<ForageBehavior>(true); }});
  r.Register({"sentry", "go to the posts and watch for motion with the lasers (an intruder)",
              [] { return std::make_unique<SentryBehavior>(); }});
  r.Register({"navigate", "drive to the goal (or one post per member), localizing from teammates without gps",
              [] { return std::make_unique<NavigateBehavior>(); }});
  r.Register({"find_entity", "search until a fiducial sensor sees the target robot, then face it",
              [] { return std::make_unique<FindEntityBehavior>(); }});
}

}  // namespace

TaskRegistry& TaskRegistry::Global() {
  static TaskRegistry* registry = [] {
    auto* r = new TaskRegistry();
    RegisterBuiltins(*r);
    return r;
  }();
  return *registry;
}

void TaskRegistry::Register(TaskTypeInfo info) {
  if (!info.make) throw std::invalid_argument("task type '" + info.name + "' needs a factory");
  NamedRegistry::Register(std::move(info));
}

// The one dispatch from a type name to its behavior.
std::unique_ptr<TaskBehavior> MakeTaskBehavior(const std::string& type) {
  const TaskTypeInfo* info = TaskRegistry::Global().Find(type);
  return info != nullptr ? info->make() : nullptr;
}

}  // namespace coalesce::behaviors
