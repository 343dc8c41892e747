// Runs one task behavior in real physics (Box2D) with the real sensors and an
// all-connected message channel, the way the live loop will: readings ->
// behavior -> wheel commands -> physics step -> sensors. Robots that are not
// members can be driven by a script (an intruder).
#ifndef COALESCE_TESTS_BEHAVIORS_TASK_HARNESS_H_
#define COALESCE_TESTS_BEHAVIORS_TASK_HARNESS_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "behaviors/comm_channel.h"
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

class TaskRun {
 public:
  TaskRun(const sim::WorldDef& def, std::uint64_t seed)
      : def_(def), world_(sim::MakeBox2dWorld(def_)), sensors_(def_, seed) {
    sensors_.Update(0, world_->Bodies(), world_->Contacts());
  }

  // Member for robot `id` with `role`; its type points into this run's def.
  Member MemberFor(const std::string& id, const std::string& role) const {
    for (std::size_t i = 0; i < def_.robots.size(); ++i) {
      if (def_.robots[i].id != id) continue;
      return Member{static_cast<int>(i), id, role, &def_.robot_types.at(def_.robots[i].type)};
    }
    return Member{};
  }

  // Robot `robot` (not a member) replays `script`.
  void Script(int robot, std::vector<ScriptController::Step> script) {
    scripts_.push_back({robot, ScriptController(std::move(script))});
  }

  // Steps until the behavior is no longer running or `seconds` have passed,
  // calling `each_step` after every physics step. Returns the time.
  double Run(TaskBehavior& behavior, const TaskSpec& task, const std::vector<Member>& members,
             double seconds, const std::function<void()>& each_step = {}) {
    behavior.Start(world_->Time(), task, members);
    const int steps = static_cast<int>(seconds / def_.physics.time_step);
    for (int i = 0; i < steps && behavior.Status().state == BehaviorState::kRunning; ++i) {
      std::vector<const sim::RobotReadings*> readings;
      for (const Member& m : members) readings.push_back(&sensors_.Readings(m.robot));
      const std::vector<WheelCommand> commands = behavior.Step(world_->Time(), readings, channel_);
      for (std::size_t k = 0; k < members.size() && k < commands.size(); ++k) {
        world_->SetWheelSpeeds(members[k].robot, commands[k].left, commands[k].right);
      }
      for (auto& [robot, script] : scripts_) {
        const WheelCommand c = script.Update(world_->Time(), sensors_.Readings(robot));
        world_->SetWheelSpeeds(robot, c.left, c.right);
      }
      world_->Step();
      sensors_.Update(world_->Time(), world_->Bodies(), world_->Contacts());
      if (each_step) each_step();
    }
    return world_->Time();
  }

  const sim::BodyState& Object(int object) const {
    return world_->Bodies()[static_cast<std::size_t>(world_->ObjectBody(object))];
  }
  const sim::BodyState& Robot(int robot) const {
    return world_->Bodies()[static_cast<std::size_t>(world_->RobotBody(robot))];
  }
  const sim::World& World() const { return *world_; }
  const AllChannel& Messages() const { return channel_; }
  const sim::WorldDef& Def() const { return def_; }

 private:
  sim::WorldDef def_;
  std::unique_ptr<sim::World> world_;
  sim::SensorSystem sensors_;
  AllChannel channel_;
  std::vector<std::pair<int, ScriptController>> scripts_;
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
