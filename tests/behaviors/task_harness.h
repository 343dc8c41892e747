// Runs one task behavior in real physics (Box2D) with the real sensors and an
// all-connected message channel, through the run library's one step loop
// (live::Run): readings -> behavior -> wheel commands -> physics step ->
// sensors. The behavior and its members are the run's team (live::TeamDriver);
// robots that are not members follow the scenario's controllers: idle, or a
// script (an intruder).
#ifndef COALESCE_TESTS_BEHAVIORS_TASK_HARNESS_H_
#define COALESCE_TESTS_BEHAVIORS_TASK_HARNESS_H_

#include <algorithm>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "behaviors/comm_channel.h"
#include "behaviors/live/run.h"
#include "behaviors/task_behavior.h"
#include "behaviors/wander.h"
#include "sim/sensors.h"
#include "sim/world.h"

namespace coalesce::behaviors::harness {

// Every message reaches every member (behaviors::CoalitionChannel without a
// comm model), with the whole log kept for the tests to inspect.
class AllChannel final : public Channel {
 public:
  void Post(const Message& message) override {
    messages_.push_back(message);
    channel_.Post(message);
  }
  const Message* Latest(int robot, const std::string& topic, int from = -1) const override {
    return channel_.Latest(robot, topic, from);
  }
  std::vector<Message> ReceivedSince(int robot, std::size_t* cursor) const override {
    return channel_.ReceivedSince(robot, cursor);
  }
  const std::vector<Message>& All() const { return messages_; }
  size_t size() const { return messages_.size(); }
  int Count(const std::string& topic) const {
    int n = 0;
    for (const Message& m : messages_) n += m.topic == topic ? 1 : 0;
    return n;
  }

 private:
  std::vector<Message> messages_;
  CoalitionChannel channel_{{}, nullptr};
};

// The behavior under test as the run's team: each step it gets its members'
// readings and `channel`, and its members follow its commands. A member it
// gave no command keeps its last one (none yet: it is not driven).
class BehaviorTeam final : public live::TeamDriver {
 public:
  BehaviorTeam(TaskBehavior& behavior, std::vector<Member> members, Channel& channel)
      : behavior_(behavior), members_(std::move(members)), channel_(channel) {}

  void Step(double time, const live::Run& run) override {
    std::vector<const sim::RobotReadings*> readings;
    for (const Member& m : members_) readings.push_back(&run.Sensors().Readings(m.robot));
    const std::vector<WheelCommand> commands = behavior_.Step(time, readings, channel_);
    for (std::size_t k = 0; k < members_.size() && k < commands.size(); ++k) {
      commands_[members_[k].robot] = commands[k];
    }
    if (stopped_at_ < 0 && behavior_.Status().state != BehaviorState::kRunning) stopped_at_ = time;
  }
  bool Drives(int robot) const override { return commands_.count(robot) > 0; }
  WheelCommand Command(int robot) const override { return commands_.at(robot); }

  bool Running() const { return behavior_.Status().state == BehaviorState::kRunning; }
  const TaskBehavior& Behavior() const { return behavior_; }
  // The time of the step in which the behavior stopped running (-1: not yet).
  double StoppedAt() const { return stopped_at_; }

 private:
  TaskBehavior& behavior_;
  std::vector<Member> members_;
  Channel& channel_;
  std::map<int, WheelCommand> commands_;
  double stopped_at_ = -1;
};

// Calls `call` after every physics step (not on the run's initial state).
class EachStep final : public live::RunObserver {
 public:
  explicit EachStep(std::function<void(const live::Run&)> call) : call_(std::move(call)) {}
  void OnStep(const live::Run& run) override {
    if (run.StepIndex() > 0 && call_) call_(run);
  }

 private:
  std::function<void(const live::Run&)> call_;
};

// Robot `robot` replays `script` (its controller becomes the scenario's
// `script` controller, as a scenario file's script: key makes it).
inline void AddScript(live::Scenario& s, int robot, const std::vector<ScriptController::Step>& script) {
  s.controllers[robot].behavior = "script";
  for (const ScriptController::Step& step : script) {
    s.script.push_back({robot, step.at, step.command.left, step.command.right});
  }
  std::stable_sort(s.script.begin(), s.script.end(), [](const live::ScriptCommand& a, const live::ScriptCommand& b) {
    return a.at != b.at ? a.at < b.at : a.robot < b.robot;
  });
}

class TaskRun {
 public:
  TaskRun(const sim::WorldDef& def, std::uint64_t seed) : scenario_(live::ScenarioFromDef(def, "task_run")) {
    scenario_.scenario.seed = seed;
  }
  TaskRun(const TaskRun&) = delete;  // the run holds the scenario by reference
  TaskRun& operator=(const TaskRun&) = delete;

  // Member for robot `id` with `role`; its type points into this run's def.
  Member MemberFor(const std::string& id, const std::string& role) const {
    const sim::WorldDef& def = Def();
    for (std::size_t i = 0; i < def.robots.size(); ++i) {
      if (def.robots[i].id != id) continue;
      return Member{static_cast<int>(i), id, role, &def.robot_types.at(def.robots[i].type)};
    }
    return Member{};
  }

  // Robot `robot` (not a member) replays `script`.
  void Script(int robot, std::vector<ScriptController::Step> script) {
    AddScript(scenario_.scenario, robot, script);
  }

  // Steps until the behavior is no longer running or `seconds` have passed,
  // calling `each_step` after every physics step. Returns the time. Once per
  // TaskRun.
  double Run(TaskBehavior& behavior, const TaskSpec& task, const std::vector<Member>& members,
             double seconds, const std::function<void()>& each_step = {}) {
    scenario_.scenario.duration = seconds;
    team_ = std::make_unique<BehaviorTeam>(behavior, members, channel_);
    live::RunOptions options;
    options.team = team_.get();
    run_ = std::make_unique<live::Run>(scenario_, std::move(options));
    each_step_ = std::make_unique<EachStep>([each_step](const live::Run&) {
      if (each_step) each_step();
    });
    run_->AddObserver(each_step_.get());
    behavior.Start(0, task, members);
    while (!run_->Done() && team_->Running()) run_->Step();
    return run_->Time();
  }

  const sim::BodyState& Object(int object) const {
    return World().Bodies()[static_cast<std::size_t>(World().ObjectBody(object))];
  }
  const sim::BodyState& Robot(int robot) const {
    return World().Bodies()[static_cast<std::size_t>(World().RobotBody(robot))];
  }
  const sim::World& World() const { return run_->World(); }
  const AllChannel& Messages() const { return channel_; }
  const sim::WorldDef& Def() const { return scenario_.scenario.world; }

 private:
  live::LoadedScenario scenario_;
  AllChannel channel_;
  std::unique_ptr<BehaviorTeam> team_;
  std::unique_ptr<EachStep> each_step_;
  std::unique_ptr<live::Run> run_;  // last: destroyed before what it points to
};

inline sim::DeviceDef Device(const std::string& kind, std::map<std::string, double> attributes = {},
                             sim::Pose2 mount = {}) {
  sim::DeviceDef d;
  d.kind = kind;
  d.name = kind;
  d.attributes = std::move(attributes);
  allocation::ResolveDeviceDefaults(kind, d.attributes);  // as the loader does
  d.mount = mount;
  return d;
}

// The arena's pusher (worlds/arena_10x10.yaml) with a gps added.
inline sim::RobotTypeDef PusherType() {
  sim::RobotTypeDef t;
  t.name = "pusher";
  t.shape.kind = sim::ShapeKind::kBox;
  t.shape.half_extents = {0.225, 0.19};
  t.mass = 9;
  t.wheel_base = 0.33;
  t.max_wheel_speed = 0.7;
  t.max_force = 25;
  t.ground_friction = 0.6;
  t.devices = {Device("bumper"), Device("camera", {{"fov", 60}, {"range", 6}, {"rate", 10}}),
               Device("fiducial", {{"fov", 180}, {"range", 4}, {"rate", 10}}, {0.2, 0, 0}),
               Device("gps", {{"rate", 10}})};
  return t;
}

// The arena's watcher: laser and camera, no pose source.
inline sim::RobotTypeDef WatcherType() {
  sim::RobotTypeDef t;
  t.name = "watcher";
  t.shape.kind = sim::ShapeKind::kCircle;
  t.shape.radius = 0.2;
  t.mass = 6;
  t.wheel_base = 0.3;
  t.max_wheel_speed = 0.7;
  t.max_force = 20;
  t.devices = {Device("laser", {{"fov", 270}, {"range", 8}, {"beams", 16}, {"rate", 10}}),
               Device("camera", {{"fov", 60}, {"range", 6}, {"rate", 10}})};
  return t;
}

// A sentry: the watcher's body with a 180-degree laser and a gps.
inline sim::RobotTypeDef SentryType() {
  sim::RobotTypeDef t = WatcherType();
  t.name = "sentry";
  t.devices = {Device("laser", {{"fov", 180}, {"range", 8}, {"beams", 16}, {"rate", 10}}),
               Device("gps", {{"rate", 10}})};
  return t;
}

// A forager: the pusher's body with a bumper, a camera, a sonar ring and a gps.
inline sim::RobotTypeDef ForagerType() {
  sim::RobotTypeDef t = PusherType();
  t.name = "forager";
  t.devices = {Device("bumper"), Device("camera", {{"fov", 60}, {"range", 6}, {"rate", 10}}),
               Device("sonar", {{"count", 8}, {"range", 5}, {"rate", 10}}),
               Device("gps", {{"rate", 10}})};
  return t;
}

inline sim::RobotDef Robot(const std::string& id, const std::string& type, sim::Pose2 pose) {
  sim::RobotDef r;
  r.id = id;
  r.type = type;
  r.pose = pose;
  return r;
}

inline sim::ObjectDef BoxObject(const std::string& id, double size, sim::Pose2 pose, double mass,
                                double friction, const std::string& color_name, int fiducial) {
  sim::ObjectDef o;
  o.id = id;
  o.kind = "box";
  o.shape.kind = sim::ShapeKind::kBox;
  o.shape.half_extents = {size / 2, size / 2};
  o.pose = pose;
  o.mass = mass;
  o.ground_friction = friction;
  o.color_name = color_name;
  o.fiducial_id = fiducial;
  return o;
}

inline sim::ObjectDef Puck(const std::string& id, sim::Vec2 at, const std::string& color_name) {
  sim::ObjectDef o;
  o.id = id;
  o.kind = "puck";
  o.shape.kind = sim::ShapeKind::kCircle;
  o.shape.radius = 0.05;
  o.pose = {at.x, at.y, 0};
  o.mass = 0.2;
  o.ground_friction = 0.5;
  o.color_name = color_name;
  return o;
}

}  // namespace coalesce::behaviors::harness

#endif  // COALESCE_TESTS_BEHAVIORS_TASK_HARNESS_H_
