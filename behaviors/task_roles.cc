#include "behaviors/task_roles.h"

#include <algorithm>
#include <string>

namespace coalesce::behaviors {
namespace {

using allocation::InfoNeed;
using allocation::Need;
using allocation::Role;

// What every built-in behavior steers by: its own pose (OwnPose,
// task_motion.h, reads gps, then odometry).
InfoNeed OwnPoseNeed() { return {"own_pose", {"gps", "odometry"}, {}}; }

int Count(const TaskSpec& task, const char* key, int fallback) {
  const auto it = task.numbers.find(key);
  return it == task.numbers.end() ? fallback : static_cast<int>(it->second);
}

Need Device(const char* kind) {
  Need n;
  n.kind = kind;
  return n;
}

}  // namespace

std::vector<Role> BoxPushRoles(const TaskSpec& task) {
  // box_push.cc: a member with a bumper pushes; it squares up to the box
  // from laser segments, fiducial or camera fixes, and steers by OwnPose; a
  // member with a camera and no bumper watches the box.
  Role pusher{"pusher", Count(task, "pushers", 2), {Device("bumper")},
              {{"target_pose", {"fiducial", "camera", "laser"}, {}}, OwnPoseNeed()}};
  Role watcher{"watcher", 0, {}, {{"target_pose", {"camera"}, {}}, OwnPoseNeed()}};
  return {pusher, watcher};
}

std::vector<Role> NavigateRoles(const TaskSpec& task) {
  // navigate.cc: members without gps localize by their fiducial sighting of
  // a localized teammate and its posted pose (the IQ-ASyMTRe chain
  // F_G(self) <= F_G(X) + F_R(self, X)).
  // A member leads by gps (navigate.cc); odometry alone gives no arena frame.
  Role leader{"leader", 1, {}, {{"own_pose", {"gps"}, {}}}};
  Role follower{"follower", Count(task, "followers", 0), {}, {{"own_pose", {"gps"}, {"fiducial"}}}};
  return {leader, follower};
}

std::vector<Role> ForageRoles(const TaskSpec& task) {
  // forage.cc: pucks are found with the camera; delivery steers by OwnPose.
  return {{"forager", Count(task, "foragers", 1), {}, {{"entity_pose", {"camera"}, {}}, OwnPoseNeed()}}};
}

std::vector<Role> SentryRoles(const TaskSpec& task) {
  // sentry.cc: a guard without a laser fails at start.
  const int posts = std::max(1, static_cast<int>(task.posts.size()));
  return {{"guard", posts, {Device("laser")}, {OwnPoseNeed()}}};
}

std::vector<Role> FindEntityRoles(const TaskSpec&) {
  // find_entity.cc: the target is found by its fiducial. The sweep needs the
  // arena frame, which only gps gives: from odometry alone (a start-relative
  // frame) PlanSweep can only spiral out from the start, which walls and
  // robots cut short (a method picking such a seeker failed its search in
  // scenarios/convoy_find_entity.yaml). IQ-ASyMTRe's find-entity plan steps
  // are not declared tasks and keep their spiral.
  return {{"seeker", 1, {}, {{"entity_pose", {"fiducial"}, {}}, {"own_pose", {"gps"}, {}}}}};
}

std::vector<NumberParam> RoleCountParams(const std::string& type) {
  auto count = [](const char* name, double lo, const char* help) {
    NumberParam p{name, 0, lo, 100, help};
    p.has_default = false;
    return p;
  };
  if (type == "box_push") return {count("pushers", 1, "pushers the task needs [2]")};
  if (type == "navigate") return {count("followers", 0, "followers beside the leader [0]")};
  if (type == "forage" || type == "cleanup") return {count("foragers", 1, "foragers the task needs [1]")};
  return {};
}

}  // namespace coalesce::behaviors
