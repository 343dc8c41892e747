// The engine-neutral world interface. Behaviors, sensors and the renderer see
// the world only through this header, so a MuJoCo backend can replace Box2D
// without touching them. The definition is read-only; the state is separate
// and evolves only through Step() with a fixed time step.
#ifndef COALESCE_SIM_WORLD_H_
#define COALESCE_SIM_WORLD_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/geometry.h"
#include "sim/world_def.h"

namespace coalesce::sim {

enum class BodyKind { kWall, kObstacle, kObject, kRobot };

// The live state of one body, in the world frame. Bodies() lists walls first,
// then obstacles, objects and robots, each in definition order; the order and
// the indices never change during a run.
struct BodyState {
  BodyKind kind = BodyKind::kWall;
  int index = 0;            // index within its kind (robot 3, object 0, ...)
  std::string id;
  Shape shape;
  Pose2 pose;
  Vec2 velocity;            // m/s, of the body origin
  double angular_velocity = 0;  // rad/s
  Color color;
  int fiducial_id = -1;     // >= 0 when a fiducial sensor can read this body
};

// A touching contact between two bodies (indices into Bodies()).
struct Contact {
  int body_a = 0;
  int body_b = 0;
  Vec2 point;               // world frame
  Vec2 normal;              // world frame, from a to b
};

class World {
 public:
  virtual ~World() = default;

  virtual const WorldDef& Def() const = 0;
  virtual std::string EngineName() const = 0;

  // Advances the world by one fixed time step (Def().physics.time_step).
  virtual void Step() = 0;
  // Simulated time [s] and number of steps since the last reset.
  virtual double Time() const = 0;
  virtual std::int64_t StepCount() const = 0;
  // Restores the state at construction: same poses, zero velocities, time 0.
  virtual void Reset() = 0;

  // Commands the wheel surface speeds [m/s] of robot `robot` (index into
  // Def().robots), clamped to the type's max_wheel_speed; they hold until the
  // next command. A stopped robot (SetRobotEnabled false) ignores them.
  virtual void SetWheelSpeeds(int robot, double left, double right) = 0;
  virtual void SetRobotEnabled(int robot, bool enabled) = 0;

  virtual const std::vector<BodyState>& Bodies() const = 0;
  virtual int RobotBody(int robot) const = 0;    // index into Bodies()
  virtual int ObjectBody(int object) const = 0;  // index into Bodies()
  virtual std::vector<Contact> Contacts() const = 0;

  // A hash of every body's pose and velocity bits: equal hashes mean equal
  // states, bit for bit.
  virtual std::uint64_t StateHash() const = 0;
};

// Builds the Box2D backend. Throws std::invalid_argument with the issues'
// text when ValidateWorldDef reports any; the loader validates first so a
// user sees file:line:col instead.
std::unique_ptr<World> MakeBox2dWorld(const WorldDef& def);

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_WORLD_H_
