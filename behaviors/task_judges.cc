// The built-in task types' ground-truth judges (task_judge.h), moved here
// from the task manager so that each type's judgement is registered with the
// type (task_registry.cc) and a user's type can bring its own.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "behaviors/forage.h"
#include "behaviors/live_visibility.h"
#include "behaviors/navigate.h"
#include "behaviors/sentry.h"
#include "behaviors/task_judge.h"

namespace coalesce::behaviors {
namespace {

std::string Format(const char* format, double a, double b = 0, double c = 0) {
  char buf[200];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  return buf;
}

// Where a puck of a forage (goal area) or cleanup (arena wall) task belongs,
// judged on its true position [world frame, m]: the behavior's own test, on
// ground truth instead of camera estimates.
bool PuckInPlace(bool at_wall, const TaskSpec& spec, const sim::WorldDef& def, sim::Vec2 p) {
  if (at_wall) {
    const double w = def.arena.width, h = def.arena.height;
    return std::min({p.x, w - p.x, p.y, h - p.y}) < spec.goal_radius;
  }
  return spec.goal && std::hypot(p.x - spec.goal->x, p.y - spec.goal->y) < spec.goal_radius;
}

// Forage/cleanup: the pucks of the task's colour in place now that were not
// at the start of the run, counted from the objects' true poses.
void JudgePucks(bool at_wall, const JudgeInput& w, Verdict* v) {
  const TaskSpec& spec = w.spec;
  int delivered = 0;
  for (size_t i = 0; i < w.def.objects.size(); ++i) {
    const sim::ObjectDef& o = w.def.objects[i];
    if (o.kind != "puck" || (!spec.color.empty() && o.color_name != spec.color)) continue;
    const sim::Pose2& now = w.bodies[w.object_body[i]].pose;
    if (PuckInPlace(at_wall, spec, w.def, {now.x, now.y}) &&
        !PuckInPlace(at_wall, spec, w.def, {o.pose.x, o.pose.y})) {
      ++delivered;
    }
  }
  v->measured["delivered"] = delivered;
  v->measured["elapsed"] = w.time - w.started_at;
  if (const auto* forage = dynamic_cast<const ForageBehavior*>(&w.behavior)) {
    v->measured["delivered_believed"] = forage->Delivered();
  }
  if (v->success && delivered < spec.count) {
    v->success = false;
    v->reason = "the behavior reported done but " + std::to_string(delivered) + " of " +
                std::to_string(spec.count) + " pucks are in place";
  }
}

}  // namespace

// The box's true displacement and rotation since the task first started,
// against the distance asked for.
void JudgeBoxPush(const JudgeInput& w, Verdict* v) {
  if (w.target_object < 0) return;  // no box to measure: the behavior's word stands
  const sim::Pose2& now = w.bodies[w.object_body[w.target_object]].pose;
  const sim::Pose2& start = w.target_start;
  const double moved = std::hypot(now.x - start.x, now.y - start.y);
  const double rotation = std::abs(sim::WrapAngle(now.theta - start.theta)) * 180 / M_PI;
  v->measured["displacement"] = moved;
  v->measured["rotation_deg"] = rotation;
  if (v->success && moved + 1e-9 < w.spec.distance) {
    v->success = false;
    v->reason = "the behavior reported done but " + w.spec.target + " moved " + std::to_string(moved) +
                " m of " + std::to_string(w.spec.distance);
  }
}

// Navigate, judged on true poses: with one post per member, each member's
// distance to its post; in a line (navigate.h: member k at k * spacing
// behind the goal), the first member's distance to the goal and each
// follower's error in distance from the goal against its slot's. A behavior
// that believes it arrived while the world puts a member more than twice
// the goal radius from its place has not arrived.
void JudgeNavigate(const JudgeInput& w, Verdict* v) {
  const TaskSpec& spec = w.spec;
  if (!spec.goal && spec.posts.empty()) return;  // nowhere to be: nothing to measure
  auto at = [&](size_t i) {
    const sim::Pose2& p = w.bodies[w.robot_body[w.members[i].robot]].pose;
    return sim::Vec2{p.x, p.y};
  };
  double worst = 0;
  std::string worst_id;
  if (spec.posts.size() >= w.members.size()) {
    for (size_t i = 0; i < w.members.size(); ++i) {
      const double d = sim::Norm(at(i) - spec.posts[i]);
      if (d > worst) worst = d, worst_id = w.members[i].id;
    }
  } else if (!w.members.empty()) {
    const double spacing = TaskNumber(spec, NavigateParams(), "spacing");
    worst = sim::Norm(at(0) - *spec.goal);
    worst_id = w.members[0].id;
    double slot_error = 0;
    for (size_t i = 1; i < w.members.size(); ++i) {
      slot_error = std::max(slot_error, std::abs(sim::Norm(at(i) - *spec.goal) -
                                                 spacing * static_cast<double>(i)));
    }
    if (w.members.size() > 1) v->measured["line_slot_error"] = slot_error;
  }
  v->measured["farthest_from_goal"] = worst;
  if (v->success && worst > 2 * spec.goal_radius) {
    v->success = false;
    v->reason = "the behavior reported arrival but " + worst_id + " is " + Format("%.2f m", worst) +
                " from its place";
  }
}

// Find-entity: does a member's fiducial see the target robot now?
void JudgeFindEntity(const JudgeInput& w, Verdict* v) {
  const std::string& target_id = w.spec.target;
  int target = -1;
  for (int r = 0; r < static_cast<int>(w.def.robots.size()); ++r) {
    if (w.def.robots[r].id == target_id) target = r;
  }
  if (target < 0) return;  // no robot to look for: the behavior's word stands
  const LiveVisibility now(w.def, w.robots, w.bodies, w.robot_body, w.sensors);
  bool seen = false;
  for (const Member& m : w.members) seen = seen || now.FiducialSees(m.robot, target);
  v->measured["target_in_view"] = seen ? 1 : 0;
  if (v->success && !seen) {
    v->success = false;
    v->reason = "the behavior reported done but no searcher's fiducial sees " + target_id;
  }
}

void JudgeForage(const JudgeInput& w, Verdict* v) { JudgePucks(false, w, v); }
void JudgeCleanup(const JudgeInput& w, Verdict* v) { JudgePucks(true, w, v); }

// Sentry: the detection against the intruder's real motion (when it started
// moving, where it was when reported).
void JudgeSentry(const JudgeInput& w, Verdict* v) {
  const auto* sentry = dynamic_cast<const SentryBehavior*>(&w.behavior);
  if (sentry == nullptr || w.target_body < 0 || !sentry->Estimate()) return;
  const sim::Vec2 estimate = *sentry->Estimate();
  const sim::Pose2& truth = w.bodies[w.target_body].pose;
  const double error = std::hypot(estimate.x - truth.x, estimate.y - truth.y);
  v->measured["detected_at"] = sentry->DetectionTime();
  v->measured["detection_error"] = error;
  if (w.target_moved_at >= 0) {
    v->measured["intruder_moved_at"] = w.target_moved_at;
    v->measured["detection_time"] = sentry->DetectionTime() - w.target_moved_at;
  }
  const double tolerance = TaskNumber(w.spec, SentryParams(), "detect_within");
  if (!v->success) return;
  if (w.target_moved_at < 0) {
    v->success = false;
    v->reason = "a detection at t=" + Format("%.2f s", sentry->DetectionTime()) + " before " +
                w.spec.target + " moved";
  } else if (error > tolerance) {
    v->success = false;
    v->reason = "the detection lies " + Format("%.2f m", error) + " from " + w.spec.target +
                Format(" (tolerance %.2f m)", tolerance);
  }
}

void ResumeBoxPush(const sim::Pose2& start, const sim::Pose2& now, TaskSpec* spec,
                   std::map<std::string, double>* progress) {
  // The box is pushed on from where it stands for the rest of the way;
  // the behavior reports progress from the first start (moved_before).
  const double moved = (now.x - start.x) * spec->direction.x + (now.y - start.y) * spec->direction.y;
  spec->goal = sim::Vec2{now.x, now.y};
  spec->distance = std::max(0.05, spec->distance - moved);
  spec->numbers["moved_before"] = std::max(0.0, moved);
  (*progress)["displacement_so_far"] = std::hypot(now.x - start.x, now.y - start.y);
}

}  // namespace coalesce::behaviors
