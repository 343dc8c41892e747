#include "behaviors/task_registry.h"

#include <stdexcept>
#include <utility>

#include "behaviors/box_push.h"
#include "behaviors/find_entity.h"
#include "behaviors/forage.h"
#include "behaviors/navigate.h"
#include "behaviors/sentry.h"
#include "behaviors/task_roles.h"

namespace coalesce::behaviors {
namespace {

std::vector<NumberParam> WithRoleCounts(std::vector<NumberParam> params, const std::string& type) {
  for (NumberParam& p : RoleCountParams(type)) params.push_back(std::move(p));
  return params;
}

// The built-in types, in the order error messages list them. Each type's
// behavior and parameters live in its own file, the judges in
// task_judges.cc; this is the one place that names them all.
void RegisterBuiltins(TaskRegistry& r) {
  r.Register({.name = "box_push",
              .help = "push the target box `distance` m along `direction`; a watcher may track it",
              .make = [] { return std::make_unique<BoxPushBehavior>(); },
              .params = WithRoleCounts(BoxPushParams(), "box_push"),
              .roles = BoxPushRoles,
              .judge = JudgeBoxPush,
              .resume = ResumeBoxPush});
  r.Register({.name = "forage",
              .help = "search for `count` pucks (of `color`) and push them into the goal area",
              .make = [] { return std::make_unique<ForageBehavior>(false); },
              .params = WithRoleCounts(ForageParams(), "forage"),
              .roles = ForageRoles,
              .judge = JudgeForage});
  r.Register({.name = "cleanup",
              .help = "push `count` pucks (of `color`) against the arena walls",
              .make = [] { return std::make_unique<ForageBehavior>(true); },
              .params = WithRoleCounts(ForageParams(), "cleanup"),
              .roles = ForageRoles,
              .judge = JudgeCleanup});
  r.Register({.name = "sentry",
              .help = "go to the posts and watch for motion with the lasers (an intruder)",
              .make = [] { return std::make_unique<SentryBehavior>(); },
              .params = WithRoleCounts(SentryParams(), "sentry"),
              .roles = SentryRoles,
              .judge = JudgeSentry,
              .watches_target_motion = true});
  r.Register({.name = "navigate",
              .help = "drive to the goal (or one post per member), localizing from teammates without gps",
              .make = [] { return std::make_unique<NavigateBehavior>(); },
              .params = WithRoleCounts(NavigateParams(), "navigate"),
              .roles = NavigateRoles,
              .judge = JudgeNavigate,
              .yields_in_jams = true,
              .lines_up_at_goal = true});
  r.Register({.name = "find_entity",
              .help = "search until a fiducial sensor sees the target robot, then face it",
              .make = [] { return std::make_unique<FindEntityBehavior>(); },
              .params = WithRoleCounts(FindEntityParams(), "find_entity"),
              .roles = FindEntityRoles,
              .judge = JudgeFindEntity});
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
  CheckNumberParams("task type '" + info.name + "'", info.params);
  NamedRegistry::Register(std::move(info));
}

// The one dispatch from a type name to its behavior.
std::unique_ptr<TaskBehavior> MakeTaskBehavior(const std::string& type) {
  const TaskTypeInfo* info = TaskRegistry::Global().Find(type);
  return info != nullptr ? info->make() : nullptr;
}

double TaskNumber(const TaskSpec& task, const std::vector<NumberParam>& declared, const std::string& key) {
  const auto it = task.numbers.find(key);
  if (it != task.numbers.end()) return it->second;
  const NumberParam* p = FindNumberParam(declared, key);
  if (p == nullptr || !p->has_default) {
    throw std::logic_error("task parameter '" + key + "' has no declared default");
  }
  return p->default_value;
}

void ResolveTaskNumbers(const std::vector<NumberParam>& declared, TaskSpec* task) {
  for (const NumberParam& p : declared) {
    if (p.has_default && !task->numbers.count(p.name)) task->numbers[p.name] = p.default_value;
  }
}

}  // namespace coalesce::behaviors
