// The Box2D 2.4.1 backend of sim::World: a top-down world with zero gravity in
// the plane, in which the floor acts only through friction.
//
// Model, per body kind:
// - Walls: four static boxes of ArenaDef::wall_thickness outside the arena
//   rectangle [0, width] x [0, height] (south, east, north, west).
// - Obstacles: static bodies.
// - Objects: dynamic bodies of the defined mass, held by a b2FrictionJoint to
//   a static ground body: maximum force mu m g (Coulomb, mu = ground_friction,
//   g = PhysicsDef::gravity) and maximum torque mu m g times the mean distance
//   of the footprint from its centre of mass (uniform pressure), so an object
//   stops when nobody pushes it.
// - Robots: differential drive. Each wheel is a velocity servo whose ground
//   force is at most max_force / 2; per step the drive computes the wheel
//   forces that would bring the forward speed to (l + r) / 2 and the yaw rate
//   to (r - l) / wheel_base within the step, clamps each wheel separately,
//   and applies their sum along the heading and their torque
//   (f_r - f_l) wheel_base / 2. The no-slip constraint (no sideways velocity
//   of the axle midpoint, which is the body origin) is a b2WheelJoint from
//   the static ground body to the robot whose line is moved, before each
//   step, to pass through the robot's origin along its heading: the
//   point-on-line constraint is solved by the constraint solver together
//   with the contacts, so a box pushing a robot sideways cannot make it drift
//   (an impulse that cancels the lateral velocity after the step would let
//   contacts move it within the step). The wheel joint's spring is off
//   (stiffness 0) and its motor unused, so it constrains nothing else; no
//   extra body carries the line, so a robot costs one body and one joint.
//   An enabled robot has no chassis friction joint: its wheels
//   roll, and the servo brakes it to the commanded speed (zero when not
//   commanded). A disabled robot (a fault) loses the drive and the no-slip
//   joint and becomes a passive body held by a b2FrictionJoint with Coulomb
//   ground friction like an object (mu = RobotTypeDef::ground_friction).
//
// Body-to-body contacts use friction kContactFriction and no restitution.
// Sleeping is off, so every body is stepped every step; with the same
// definition and commands two worlds evolve bit for bit alike (the build uses
// -ffp-contract=off).
#ifndef COALESCE_SIM_BOX2D_WORLD_H_
#define COALESCE_SIM_BOX2D_WORLD_H_

#include <memory>
#include <vector>

#include "sim/world.h"

class b2World;
class b2Body;
class b2WheelJoint;
class b2FrictionJoint;

namespace coalesce::sim {

class Box2dWorld : public World {
 public:
  // Coulomb friction coefficient between two bodies' surfaces.
  static constexpr double kContactFriction = 0.4;

  // Builds the world from `def` (copied). Throws std::invalid_argument with
  // one "path: expected X, got Y" line per issue when ValidateWorldDef
  // reports any.
  explicit Box2dWorld(const WorldDef& def);
  ~Box2dWorld() override;
  Box2dWorld(const Box2dWorld&) = delete;
  Box2dWorld& operator=(const Box2dWorld&) = delete;

  const WorldDef& Def() const override { return def_; }
  std::string EngineName() const override { return "box2d"; }
  void Step() override;
  double Time() const override;
  std::int64_t StepCount() const override { return steps_; }
  void Reset() override;
  void SetWheelSpeeds(int robot, double left, double right) override;
  void SetRobotEnabled(int robot, bool enabled) override;
  const std::vector<BodyState>& Bodies() const override { return bodies_; }
  int RobotBody(int robot) const override;
  int ObjectBody(int object) const override;
  std::vector<Contact> Contacts() const override;
  std::uint64_t StateHash() const override;

  // Whether robot `robot` is driving (not stopped by SetRobotEnabled(false)).
  bool RobotEnabled(int robot) const;

 private:
  struct RobotRuntime {
    const RobotTypeDef* type = nullptr;  // into def_, which never changes
    b2Body* body = nullptr;
    b2WheelJoint* no_slip = nullptr;    // ground to robot, moved each step; null while disabled
    b2FrictionJoint* friction = nullptr;  // ground friction, only while disabled
    double left = 0, right = 0;         // commanded wheel speeds [m/s]
    bool enabled = true;
    double max_friction_force = 0;      // N, used while disabled
    double max_friction_torque = 0;     // N m, used while disabled
  };

  void Build();
  b2Body* AddBody(bool dynamic, const Shape& shape, const Pose2& pose, double mass, int body_index);
  void ApplyDrive(RobotRuntime& r);
  void AttachNoSlip(RobotRuntime& r);
  // Coulomb ground friction for `body` (an object, or a disabled robot):
  // a friction joint from the ground at its centre of mass, limits in N and
  // N m. The joint is owned by world_.
  b2FrictionJoint* AttachGroundFriction(b2Body* body, double max_force, double max_torque);
  // Copies poses and velocities from Box2D; all = false skips the static bodies.
  void RefreshStates(bool all);

  WorldDef def_;
  std::unique_ptr<b2World> world_;
  b2Body* ground_ = nullptr;
  std::vector<b2Body*> body_ptrs_;  // parallel to bodies_
  std::vector<RobotRuntime> robots_;
  std::vector<BodyState> bodies_;
  int first_object_ = 0;
  int first_robot_ = 0;
  std::int64_t steps_ = 0;
};

// Box2D 2.4.1 times every step, every island of every step and each solver
// phase with gettimeofday for b2World::GetProfile(), which Coalesce never
// reads: at 1000 robots (1000 islands) that is about 6000 clock reads per
// step, 8% of the step on this project's machine. This library defines
// b2Timer's members itself; libbox2d calls them through its PLT, so in a
// process linking this library Box2D's own timers are replaced (ELF symbol
// interposition) by ones that read the clock only while profiling is on.
// Off by default; on, GetProfile() reports as stock Box2D does. Process-wide,
// safe to call from any thread. Where interposition does not happen (another
// platform, a Box2D built with hidden visibility), this changes nothing.
void SetBox2dProfiling(bool on);
bool Box2dProfiling();

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_BOX2D_WORLD_H_
