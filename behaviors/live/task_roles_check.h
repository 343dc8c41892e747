// Roles at load: each task gets its type's role table (behaviors/task_roles.h)
// in the allocation problem, a task that states no needs gets the needs
// derived from it (allocation/task_views.h), and what a run would otherwise
// only find out by failing is said before it starts.
#ifndef COALESCE_BEHAVIORS_LIVE_TASK_ROLES_CHECK_H_
#define COALESCE_BEHAVIORS_LIVE_TASK_ROLES_CHECK_H_

#include <string>
#include <vector>

#include "allocation/model.h"
#include "behaviors/task_behavior.h"
#include "sim/yaml_file.h"

namespace coalesce::live {

// Attaches the roles of `specs[i]`'s type to problem.tasks[i] (matched by
// id). A count the task does not set (numbers.pushers, ...) takes the
// table's default, or 1 when the task states requirements of its own
// (needs, requires or robot_requires: they decide its size; members beyond
// bind as further instances). Then:
//  - error (LoadError at the task's `type`): a role fewer robots of the team
//    can play, alone, than its count; no method could ever serve the task;
//  - warning ("file:line:col: tasks[i]: ..."): a task that states its own
//    needs which a robot type can fill but whose roles that type can play
//    none of (a method may pick it; the binding then refuses the coalition).
// Returns the warnings, for summary.json `warnings` and stderr. `doc` gives
// the positions; it may be null (a program's tasks: positions are paths).
std::vector<std::string> AttachRoles(const std::vector<behaviors::TaskSpec>& specs,
                                     allocation::Problem& problem, const sim::Document* doc);

}  // namespace coalesce::live

#endif  // COALESCE_BEHAVIORS_LIVE_TASK_ROLES_CHECK_H_
