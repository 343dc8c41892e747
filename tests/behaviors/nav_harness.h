// Runs one task behavior in real physics (Box2D) with real sensors and an
// all-connected message channel, for the behavior tests.
#ifndef COALESCE_TESTS_BEHAVIORS_NAV_HARNESS_H_
#define COALESCE_TESTS_BEHAVIORS_NAV_HARNESS_H_

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "allocation/model.h"
#include "behaviors/task_behavior.h"
#include "behaviors/task_manager.h"
#include "tests/behaviors/task_harness.h"
#include "sim/sensors.h"
#include "sim/world.h"

namespace coalesce::behaviors::testing {

// The channel and definition builders are box-push's harness's.
using harness::AllChannel;
using harness::Device;
using harness::Robot;

// A round robot (radius 0.2 m); `gps` adds localization.
inline sim::RobotTypeDef RoundRobot(const std::string& name, bool gps) {
  sim::RobotTypeDef t;
  t.name = name;
  t.shape.kind = sim::ShapeKind::kCircle;
  t.shape.radius = 0.2;
  t.mass = 6;
  t.wheel_base = 0.3;
  t.max_wheel_speed = 0.7;
  t.max_force = 20;
  t.devices = {Device("laser", {{"fov", 180}, {"range", 4}, {"beams", 31}, {"rate", 10}}),
               Device("fiducial", {{"fov", 180}, {"range", 4}, {"rate", 10}}),
               Device("odometry", {{"rate", 10}}), Device("bumper")};
  if (gps) t.devices.push_back(Device("gps", {{"rate", 10}}));
  return t;
}

inline sim::ObstacleDef Block(const std::string& id, sim::Vec2 centre, sim::Vec2 half) {
  sim::ObstacleDef o;
  o.id = id;
  o.shape.kind = sim::ShapeKind::kBox;
  o.shape.half_extents = half;
  o.pose = {centre.x, centre.y, 0};
  return o;
}

// The coalition of robots `robots` (indices into def.robots), roles from gps.
inline std::vector<Member> MembersOf(const sim::WorldDef& def, const std::vector<int>& robots) {
  std::vector<Member> members;
  for (int r : robots) {
    Member m;
    m.robot = r;
    m.id = def.robots[r].id;
    m.type = &def.robot_types.at(def.robots[r].type);
    bool gps = false;
    for (const sim::DeviceDef& d : m.type->devices) gps = gps || d.kind == "gps";
    m.role = gps ? "leader" : "follower";
    m.fiducial_id = def.robots[r].fiducial_id >= 0 ? def.robots[r].fiducial_id : r + 1;
    members.push_back(m);
  }
  return members;
}

struct RunResult {
  BehaviorStatus status;
  double end_time = 0;                 // s, when the behavior stopped running (or max_time)
  std::vector<sim::Pose2> final_poses; // true poses of every robot, by robot index
  std::uint64_t hash = 0;              // world state hash at the end
  int obstacle_contacts = 0;           // steps with a member touching an obstacle or wall
  std::vector<std::vector<sim::Pose2>> trail;  // true member poses every 0.5 s
};

// Steps world, sensors and behavior until the behavior stops or `max_time`
// [s] passes; `after_step` sees the world after every physics step, `roles`
// override the members' roles, `setup` may kill devices before the start.
inline RunResult RunTask(const sim::WorldDef& def, std::uint64_t seed, TaskBehavior& behavior,
                         const TaskSpec& task, const std::vector<int>& robots, double max_time,
                         const std::function<void(const sim::World&, const sim::SensorSystem&)>&
                             after_step = nullptr,
                         const std::vector<std::string>& roles = {},
                         const std::function<void(sim::SensorSystem&)>& setup = nullptr) {
  std::unique_ptr<sim::World> world = sim::MakeBox2dWorld(def);
  sim::SensorSystem sensors(def, seed);
  if (setup) setup(sensors);
  AllChannel channel;
  RunResult result;
  sensors.Update(world->Time(), world->Bodies(), world->Contacts());
  std::vector<Member> members = MembersOf(def, robots);
  for (size_t i = 0; i < roles.size() && i < members.size(); ++i) members[i].role = roles[i];
  behavior.Start(world->Time(), task, members);
  const int steps = static_cast<int>(std::lround(max_time / def.physics.time_step));
  std::vector<int> member_body;
  for (int r : robots) member_body.push_back(world->RobotBody(r));
  for (int s = 0; s < steps; ++s) {
    std::vector<const sim::RobotReadings*> readings;
    for (int r : robots) readings.push_back(&sensors.Readings(r));
    const std::vector<WheelCommand> commands = behavior.Step(world->Time(), readings, channel);
    if (behavior.Status().state != BehaviorState::kRunning) break;
    for (size_t i = 0; i < robots.size(); ++i)
      world->SetWheelSpeeds(robots[i], commands[i].left, commands[i].right);
    world->Step();
    sensors.Update(world->Time(), world->Bodies(), world->Contacts());
    bool touching = false;
    for (const sim::Contact& c : world->Contacts()) {
      for (int b : member_body) {
        const int other = c.body_a == b ? c.body_b : (c.body_b == b ? c.body_a : -1);
        if (other < 0) continue;
        const sim::BodyKind k = world->Bodies()[other].kind;
        touching = touching || k == sim::BodyKind::kObstacle || k == sim::BodyKind::kWall;
      }
    }
    if (touching) ++result.obstacle_contacts;
    if (s % 30 == 0) {
      std::vector<sim::Pose2> poses;
      for (int b : member_body) poses.push_back(world->Bodies()[b].pose);
      result.trail.push_back(poses);
    }
    if (after_step) after_step(*world, sensors);
    if (std::getenv("NAVDBG") != nullptr && s % 60 == 0) {
      std::printf("%5.1f", world->Time());
      for (int b : member_body)
        std::printf(" (%.2f %.2f %.2f)", world->Bodies()[b].pose.x, world->Bodies()[b].pose.y,
                    world->Bodies()[b].pose.theta);
      std::printf(" %s\n", behavior.Status().phase.c_str());
    }
  }
  result.status = behavior.Status();
  result.end_time = world->Time();
  for (size_t r = 0; r < def.robots.size(); ++r)
    result.final_poses.push_back(world->Bodies()[world->RobotBody(static_cast<int>(r))].pose);
  result.hash = world->StateHash();
  return result;
}

// The allocation side of `def`'s team: each robot's devices as resources of
// `space` (already finished), with its start pose when `with_poses`.
inline std::vector<allocation::Robot> AllocationRobots(const sim::WorldDef& def,
                                                      const allocation::ResourceSpace& space,
                                                      bool with_poses = false) {
  std::vector<allocation::Robot> out;
  for (const sim::RobotDef& r : def.robots) {
    allocation::Robot robot;
    robot.id = r.id;
    robot.type = r.type;
    for (const sim::DeviceDef& d : def.robot_types.at(r.type).devices) {
      robot.devices.push_back({d.kind, d.name, d.attributes});
    }
    allocation::DeriveRobotResources(space, robot);
    if (with_poses) robot.pose = allocation::Position{r.pose.x, r.pose.y, r.pose.theta};
    out.push_back(robot);
  }
  return out;
}

// A live-loop test's inputs: the world, the allocation problem and the
// tasks' execution parameters, as the scenario loader makes them.
struct Live {
  sim::WorldDef def;
  allocation::Problem problem;
  std::vector<TaskSpec> specs;
};

// One navigate task "go" (value 10, announced at 0.5 s) needing gps, to
// `goal`, for `l`'s team (already in l->def) over a gps-only resource space.
inline void AddGpsNavigateTask(Live* l, sim::Vec2 goal, double time_limit, bool with_poses = false) {
  allocation::ResourceKind gps;
  gps.name = "gps";
  l->problem.space.kinds = {gps};
  allocation::FinishResourceSpace(l->problem.space);
  l->problem.robots = AllocationRobots(l->def, l->problem.space, with_poses);
  allocation::Task task;
  task.id = "go";
  task.type = "navigate";
  task.value = 10;
  task.arrival = 0.5;
  allocation::Need need;
  need.kind = "gps";
  task.needs = {need};
  l->problem.tasks = {task};
  TaskSpec spec;
  spec.id = "go";
  spec.type = "navigate";
  spec.goal = goal;
  spec.goal_radius = 0.3;
  spec.time_limit = time_limit;
  l->specs = {spec};
}

// The live loop as the run command drives it, in real physics: each step the
// task manager sees the world and the sensors, the robots it drives get its
// wheel commands (the others stand), physics steps, the sensors update.
class LiveLoop {
 public:
  // `def` must outlive the loop; `seed` seeds the sensors.
  LiveLoop(const sim::WorldDef& def, std::uint64_t seed)
      : world_(sim::MakeBox2dWorld(def)), sensors_(def, seed) {
    for (int r = 0; r < static_cast<int>(def.robots.size()); ++r) {
      robot_body_.push_back(world_->RobotBody(r));
    }
    for (int o = 0; o < static_cast<int>(def.objects.size()); ++o) {
      object_body_.push_back(world_->ObjectBody(o));
    }
    sensors_.Update(0, world_->Bodies(), world_->Contacts());
  }

  // Runs `steps` physics steps; returns the events `manager` emitted.
  // `before(t)` runs at the start of each step, before the manager (fault
  // injection); `command(t, robot, &c)` may replace a robot's wheel command.
  std::vector<TaskEvent> Run(
      TaskManager& manager, int steps, const std::function<void(double)>& before = {},
      const std::function<void(double, int, WheelCommand*)>& command = {}) {
    std::vector<TaskEvent> events;
    for (int i = 0; i < steps; ++i) {
      const double t = world_->Time();
      if (before) before(t);
      manager.Step(t, world_->Bodies(), robot_body_, object_body_, sensors_);
      for (int r = 0; r < static_cast<int>(robot_body_.size()); ++r) {
        WheelCommand c = manager.Drives(r) ? manager.Command(r) : WheelCommand{};
        if (command) command(t, r, &c);
        world_->SetWheelSpeeds(r, c.left, c.right);
      }
      world_->Step();
      sensors_.Update(world_->Time(), world_->Bodies(), world_->Contacts());
      for (TaskEvent& e : manager.TakeEvents()) events.push_back(std::move(e));
    }
    return events;
  }

  sim::World& World() { return *world_; }
  sim::SensorSystem& Sensors() { return sensors_; }
  const sim::Pose2& RobotPose(int robot) const { return world_->Bodies()[robot_body_[robot]].pose; }
  int Robots() const { return static_cast<int>(robot_body_.size()); }

 private:
  std::unique_ptr<sim::World> world_;
  sim::SensorSystem sensors_;
  std::vector<int> robot_body_, object_body_;
};

// The body index of every robot in `bodies` (sim::BodiesFromDef order).
inline std::vector<int> RobotBodies(const std::vector<sim::BodyState>& bodies) {
  std::vector<int> robot_body;
  for (int b = 0; b < static_cast<int>(bodies.size()); ++b) {
    if (bodies[b].kind == sim::BodyKind::kRobot) robot_body.push_back(b);
  }
  return robot_body;
}

inline double Dist(const sim::Pose2& p, sim::Vec2 q) { return std::hypot(p.x - q.x, p.y - q.y); }

}  // namespace coalesce::behaviors::testing

#endif  // COALESCE_TESTS_BEHAVIORS_NAV_HARNESS_H_
