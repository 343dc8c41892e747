// A user's own task type, registered with its parameters and its own
// ground-truth judge (behaviors/task_registry.h), runs through the live loop
// in physics: the judge's verdict and measured value land in the task's
// record and event, whatever the behavior believed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "behaviors/task_manager.h"
#include "behaviors/task_registry.h"
#include "tests/behaviors/nav_harness.h"

namespace coalesce::behaviors {
namespace {

// The parameters of "drive_ahead": how fast, how long, and how far the
// judge asks the first member to have truly gone.
const std::vector<NumberParam>& DriveAheadParams() {
  static const std::vector<NumberParam> params = {
      {.name = "speed", .default_value = 0.3, .min = 0, .max = 1, .help = "both wheels", .unit = "m/s"},
      {.name = "for", .default_value = 1.0, .min = 0, .max = 10, .help = "driving time", .unit = "s"},
      {.name = "min_travel", .default_value = 0.2, .min = 0, .max = 10,
       .help = "the judge's least true distance from the start", .unit = "m"},
  };
  return params;
}

// Drives every member straight ahead for `for` seconds and then believes it
// is done, without looking at any sensor: only the judge can tell.
class DriveAhead final : public TaskBehavior {
 public:
  void Start(double time, const TaskSpec& task, const std::vector<Member>& members) override {
    start_ = time;
    speed_ = TaskNumber(task, DriveAheadParams(), "speed");
    for_ = TaskNumber(task, DriveAheadParams(), "for");
    members_ = members.size();
  }
  std::vector<WheelCommand> Step(double time, const std::vector<const sim::RobotReadings*>&,
                                 Channel&) override {
    done_ = time - start_ >= for_;
    return std::vector<WheelCommand>(members_, done_ ? WheelCommand{} : WheelCommand{speed_, speed_});
  }
  BehaviorStatus Status() const override {
    if (!done_) return {BehaviorState::kRunning, "drive", ""};
    return {BehaviorState::kDone, "done", "drove ahead"};
  }

 private:
  double start_ = 0, speed_ = 0, for_ = 0;
  size_t members_ = 0;
  bool done_ = false;
};

// The first member's true distance from where the world put it at the start.
void JudgeDriveAhead(const JudgeInput& w, Verdict* v) {
  if (w.members.empty()) return;
  const int robot = w.members[0].robot;
  const sim::Pose2& now = w.bodies[w.robot_body[robot]].pose;
  const sim::Pose2& start = w.def.robots[robot].pose;
  const double travelled = std::hypot(now.x - start.x, now.y - start.y);
  v->measured["travelled"] = travelled;
  const double least = TaskNumber(w.spec, DriveAheadParams(), "min_travel");
  if (v->success && travelled < least) {
    v->success = false;
    v->reason = "the judge: " + w.members[0].id + " travelled " + std::to_string(travelled) + " m";
  }
}

// Once per process: gtest may run these tests in one process or in many.
void RegisterDriveAhead() {
  static const bool done = [] {
    TaskRegistry::Global().Register({.name = "drive_ahead",
                                     .help = "drive straight ahead for a while",
                                     .make = [] { return std::make_unique<DriveAhead>(); },
                                     .params = DriveAheadParams(),
                                     .judge = JudgeDriveAhead});
    return true;
  }();
  (void)done;
}

// One robot with gps in an open 6 x 4 m arena and one drive_ahead task for it.
testing::Live DriveAheadLive() {
  testing::Live l;
  l.def.arena.width = 6;
  l.def.arena.height = 4;
  l.def.robot_types["sentry"] = harness::SentryType();
  l.def.robots = {harness::Robot("a", "sentry", {1.0, 2.0, 0.0})};
  testing::AddGpsNavigateTask(&l, {4.0, 2.0}, 10);
  l.problem.tasks[0].id = l.specs[0].id = "ahead";
  l.problem.tasks[0].type = l.specs[0].type = "drive_ahead";
  l.specs[0].numbers.clear();
  return l;
}

struct Outcome {
  TaskRecord record;
  std::vector<TaskEvent> events;
};

// Runs the live loop for 3 s; `hold` stops robot a's drive one step after
// the task is allocated (0.5 s), a fault nobody tells the behavior (no
// fault monitor), so it believes it drove.
Outcome RunDriveAhead(const testing::Live& l, bool hold) {
  testing::LiveLoop loop(l, 4);
  if (hold) loop.Fault(testing::StopServing("ahead", 0.52));
  Outcome o;
  o.events = loop.Run(3.0);
  o.record = loop.Manager().Records()[0];
  return o;
}

TEST(UserTaskType, ItsJudgesVerdictAndMeasureLandInTheRecord) {
  RegisterDriveAhead();
  const Outcome o = RunDriveAhead(DriveAheadLive(), false);
  ASSERT_EQ(o.record.state, TaskState::kSucceeded) << o.record.reason;
  EXPECT_EQ(o.record.reason, "drove ahead");
  // 0.3 m/s for 1 s (the declared defaults), less the start-up.
  ASSERT_TRUE(o.record.measured.count("travelled"));
  EXPECT_GT(o.record.measured.at("travelled"), 0.2);
  EXPECT_LT(o.record.measured.at("travelled"), 0.35);
}

TEST(UserTaskType, ItsJudgeOverrulesABehaviorTheWorldDisagreesWith) {
  // The wheels are held: the behavior believes it drove, the judge sees the
  // robot where it started. A task manager that skipped the registered
  // judge would record a success with nothing measured.
  RegisterDriveAhead();
  const Outcome o = RunDriveAhead(DriveAheadLive(), true);
  EXPECT_EQ(o.record.state, TaskState::kFailed);
  EXPECT_EQ(o.record.reason.rfind("the judge: a travelled", 0), 0u) << o.record.reason;
  ASSERT_TRUE(o.record.measured.count("travelled"));
  EXPECT_LT(o.record.measured.at("travelled"), 0.02);
  const auto failed = std::find_if(o.events.begin(), o.events.end(),
                                   [](const TaskEvent& e) { return e.type == "task_failed"; });
  ASSERT_NE(failed, o.events.end());
  EXPECT_TRUE(failed->numbers.count("travelled"));
}

TEST(UserTaskType, ItsParametersOverrideTheDeclaredDefaults) {
  // Asked for 5 m in 1 s, the judge fails it although the robot drove.
  RegisterDriveAhead();
  testing::Live l = DriveAheadLive();
  l.specs[0].numbers["min_travel"] = 5;
  const Outcome o = RunDriveAhead(l, false);
  EXPECT_EQ(o.record.state, TaskState::kFailed);
  ASSERT_TRUE(o.record.measured.count("travelled"));
  EXPECT_GT(o.record.measured.at("travelled"), 0.2);
}

TEST(UserTaskType, ADefaultOutsideItsRangeIsRefused) {
  EXPECT_THROW(TaskRegistry::Global().Register(
                   {.name = "bad_default",
                    .help = "never registered",
                    .make = [] { return std::make_unique<DriveAhead>(); },
                    .params = {{.name = "speed", .default_value = 2, .min = 0, .max = 1}}}),
               std::invalid_argument);
  EXPECT_EQ(TaskRegistry::Global().Find("bad_default"), nullptr);
}

TEST(UserTaskType, TaskNumberReadsTheFileElseTheDeclaration) {
  TaskSpec spec;
  EXPECT_EQ(TaskNumber(spec, DriveAheadParams(), "speed"), 0.3);
  spec.numbers["speed"] = 0.5;
  EXPECT_EQ(TaskNumber(spec, DriveAheadParams(), "speed"), 0.5);
  EXPECT_THROW(TaskNumber(spec, DriveAheadParams(), "nope"), std::logic_error);
  ResolveTaskNumbers(DriveAheadParams(), &spec);
  EXPECT_EQ(spec.numbers.at("speed"), 0.5);
  EXPECT_EQ(spec.numbers.at("min_travel"), 0.2);
}

}  // namespace
}  // namespace coalesce::behaviors
