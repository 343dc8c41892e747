// A task type's ground-truth judge: when a task's behavior finishes (done or
// failed), the task manager holds what the behavior believes against what
// the world says (a box's measured displacement, robots' true distances to
// their posts, pucks' true positions) through the judge its type registered
// (task_registry.h). The judge sees engine-neutral body states only, never
// an engine type, and may overrule a behavior's success, never its failure.
#ifndef COALESCE_BEHAVIORS_TASK_JUDGE_H_
#define COALESCE_BEHAVIORS_TASK_JUDGE_H_

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "allocation/model.h"
#include "behaviors/task_behavior.h"
#include "sim/sensors.h"
#include "sim/world.h"
#include "sim/world_def.h"

namespace coalesce::behaviors {

// What the world says about one task at the instant its behavior finished.
// Everything is read-only and lives only for the judge's call.
struct JudgeInput {
  double time = 0;                            // s, now
  double started_at = 0;                      // s, when its coalition was allocated
  const TaskSpec& spec;                       // as the coalition started it
  const std::vector<Member>& members;         // in the behavior's order
  const TaskBehavior& behavior;               // for what it believes (a *_believed measure)
  const sim::WorldDef& def;                   // the world as built (start poses, arena)
  const std::vector<sim::BodyState>& bodies;  // World::Bodies() now, world frame
  const std::vector<int>& robot_body;         // robot r's index into bodies
  const std::vector<int>& object_body;        // object o's index into bodies
  // spec.target: its index into def.objects (-1: not an object), its body
  // (an object or a robot, -1: none) and the object's pose when the task
  // first started (before any repair).
  int target_object = -1;
  int target_body = -1;
  sim::Pose2 target_start;
  // s: when the target was first seen moving while the task ran (types with
  // TaskTypeInfo::watches_target_motion), -1 not yet or not watched.
  double target_moved_at = -1;
  // The allocation robots (WorldDef order) and the live sensors (their
  // devices' enabled flags), for visibility questions (LiveVisibility).
  const std::vector<allocation::Robot>& robots;
  const sim::RobotSensors* sensors = nullptr;
};

// The outcome so far: the behavior's word, which the judge may overrule.
struct Verdict {
  bool success = false;                    // the behavior reported done
  std::string reason;                      // the behavior's reason; the judge's when it overrules
  std::map<std::string, double> measured;  // TaskRecord::measured; the judge adds its values
};

// Clears `verdict->success` (with a reason) when the world disagrees with
// the behavior, and adds what it measured. Never throws for a world that
// lacks what it looks for: the behavior's word then stands.
using TaskJudge = std::function<void(const JudgeInput& world, Verdict* verdict)>;

// A repaired task restarts with a new coalition (behaviors/task_repair.cc)
// from where its target object stands: `start` is the object's pose at the
// task's first start, `now` its pose now. Sets `spec` to what is left of the
// task and adds what was achieved so far to `progress` (the task_repaired
// event's numbers).
using TaskResume = std::function<void(const sim::Pose2& start, const sim::Pose2& now, TaskSpec* spec,
                                      std::map<std::string, double>* progress)>;

// The built-in types' judges (task_judges.cc), registered by task_registry.cc.
void JudgeBoxPush(const JudgeInput& world, Verdict* verdict);
void JudgeNavigate(const JudgeInput& world, Verdict* verdict);
void JudgeFindEntity(const JudgeInput& world, Verdict* verdict);
void JudgeForage(const JudgeInput& world, Verdict* verdict);
void JudgeCleanup(const JudgeInput& world, Verdict* verdict);
void JudgeSentry(const JudgeInput& world, Verdict* verdict);
// box_push: pushed on from where the box stands for the rest of the way.
void ResumeBoxPush(const sim::Pose2& start, const sim::Pose2& now, TaskSpec* spec,
                   std::map<std::string, double>* progress);

}  // namespace coalesce::behaviors

#endif  // COALESCE_BEHAVIORS_TASK_JUDGE_H_
