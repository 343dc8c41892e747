// The built-in task types' role tables: who a task of each type needs, as
// devices and as information (allocation::Role), with counts from the task.
// One declaration per type, beside the judges (task_judges.cc) and the
// behaviors that play the roles; every coalition method's view of a task is
// derived from it (allocation/task_views.h). The behaviors receive members
// by role (Member::role): box_push reads "watcher", navigate "follower".
#ifndef COALESCE_BEHAVIORS_TASK_ROLES_H_
#define COALESCE_BEHAVIORS_TASK_ROLES_H_

#include <vector>

#include "allocation/model.h"
#include "behaviors/named_registry.h"
#include "behaviors/task_behavior.h"

namespace coalesce::behaviors {

// box_push: `pushers` (numbers.pushers, default 2) robots with a bumper that
// see the box (fiducial, camera or laser) and know their own pose (gps or
// odometry); further members with a camera watch (role "watcher").
std::vector<allocation::Role> BoxPushRoles(const TaskSpec& task);
// navigate: a leader that knows its own pose, and numbers.followers
// (default 0) followers localized by it or a teammate through a fiducial
// sensor when they have no gps or odometry of their own.
std::vector<allocation::Role> NavigateRoles(const TaskSpec& task);
// forage and cleanup: numbers.foragers (default 1) robots that find pucks
// with a camera and know their own pose.
std::vector<allocation::Role> ForageRoles(const TaskSpec& task);
// sentry: one guard per post (at least one) that watches with a laser and
// knows its own pose.
std::vector<allocation::Role> SentryRoles(const TaskSpec& task);
// find_entity: a seeker whose fiducial sensor finds the target robot and
// that knows its own pose.
std::vector<allocation::Role> FindEntityRoles(const TaskSpec& task);

// The role counts a scenario may set in tasks[].numbers (pushers, followers,
// foragers), without defaults: absent, the table's default applies, or one
// each when the task states its own needs or requirement vectors (they
// then decide the size).
std::vector<NumberParam> RoleCountParams(const std::string& type);

}  // namespace coalesce::behaviors

#endif  // COALESCE_BEHAVIORS_TASK_ROLES_H_
