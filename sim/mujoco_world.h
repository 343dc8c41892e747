// The MuJoCo 2.2.2 backend of sim::World: the same top-down world as the
// Box2D backend (sim/box2d_world.h), built into an MJCF model generated from
// the WorldDef and loaded from memory.
//
// Model, per body kind (every shape but the circle is a prism of height 2 * kHalfHeight
// standing on z = 0; nothing moves in z, so the floor exists only through
// friction, as in Box2D):
// - Walls and obstacles: jointless (static) bodies; boxes are box geoms,
//   circles spheres (see the .cc), polygons convex meshes (prisms).
// - Objects and robots: planar bodies, joints slide x, slide y, hinge z in
//   that order, so qpos is the body origin's displacement and its heading,
//   and qvel its world velocity and yaw rate. Mass and yaw inertia are the
//   defined ones (inertial element; geoms carry no mass).
// - Ground friction (objects always, robots stopped by a fault): frictionloss
//   on the three joints: at most mu m g along x and along y, and mu m g times
//   the footprint's mean distance from its centre about z, the limits of
//   Box2D's friction joint. Box2D limits the length of the planar friction
//   force; frictionloss limits each world axis. To keep friction isotropic,
//   each step sets the two axes' limits to mu m g times the components of
//   the direction the body slides in (or, at rest, the direction the
//   friction had to push in the step before), so the limit is mu m g along
//   the motion whatever its direction.
// - Robots: a differential drive with its axle at the body origin. Each wheel
//   is a velocity servo acting at its wheel's contact point, (0, +-b/2) in
//   the body frame, along the heading, with its force limited to
//   max_force / 2: it pushes the wheel's point toward the commanded wheel
//   speed, as a force-limited wheel servo with rolling wheels does. A third
//   servo at the axle, across the heading, commands zero lateral velocity
//   with no force limit: the wheels' no-slip constraint. Gains are the
//   largest that never overshoot in one substep (deadbeat); the forces are
//   computed before each MuJoCo step from its state (ApplyMujocoDrive), as
//   MuJoCo's explicit actuators would be. A stopped robot loses the drive
//   and gets ground friction.
//
// Why planar joints and servos rather than a chassis on hinge-jointed wheels
// rolling on a floor: the wheel model needs a free joint and two hinges per
// robot (8 dofs instead of 3), several floor contacts per wheel with
// friction cones, and a small time step for stiff wheel-floor contact; an
// earlier probe here measured it 6-13x slower (17x / 1.4x / 0.28x real time
// at 10 / 100 / 400 robots against 110x / 16x / 3.6x), and it adds wheel
// slip and bounce that the definition (worlds/README.md: "the wheels never
// slip sideways", force-limited wheel speed servos) does not describe. The
// planar model gives exactly the defined drive: the same force limits per
// wheel, the same kinematics, contacts between bodies in 3-D.
//
// Body-to-body contacts: friction kContactFriction, elliptic cones, critically
// damped soft contacts (no restitution) as stiff as the substep allows.
// Each World::Step runs Substeps() MuJoCo steps of time_step / Substeps().
//
// Errors: MuJoCo's mju_user_error (its default prints, writes MUJOCO_LOG.TXT
// in the working directory and calls exit) throws MujocoError instead;
// mju_user_warning is recorded (MujocoWarnings()). A step that makes the
// state non-finite (MuJoCo's bad qpos / qvel / qacc warnings, after which it
// silently resets the state) throws MujocoError. Running out of contact or
// constraint capacity redoes the step with twice the capacity, so no contact
// is ever dropped and the result does not depend on the initial capacity.
//
// Deterministic: MuJoCo is single-threaded here, nothing depends on
// addresses or wall time; with the same definition and commands two worlds
// evolve bit for bit alike.
#ifndef COALESCE_SIM_MUJOCO_WORLD_H_
#define COALESCE_SIM_MUJOCO_WORLD_H_

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/world.h"

struct mjModel_;
struct mjData_;

namespace coalesce::sim {

// An error MuJoCo reported through mju_user_error, or a state gone
// non-finite. A world that threw it must not be stepped again.
class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Installs the process-wide mju_user_error / mju_user_warning handlers
// (idempotent, thread-safe). Every MujocoWorld calls it; call it yourself
// before calling MuJoCo directly.
void InstallMujocoHandlers();

// Warnings MuJoCo reported through mju_user_warning since the process
// started (or the last ClearMujocoWarnings), oldest first, at most 100.
std::vector<std::string> MujocoWarnings();
void ClearMujocoWarnings();

// One robot's differential drive in a MuJoCo model (see the top comment).
struct MujocoDrive {
  int dof = 0;                 // first qpos/qvel index of the robot (x, y, yaw)
  double wheel_gain = 0;       // N per m/s of wheel speed error
  double lateral_gain = 0;     // N per m/s of sideways speed
  double max_wheel_force = 0;  // N
  double wheel_base = 0;       // m
};

// Writes the drive's generalized forces for wheel speed commands `left`,
// `right` [m/s] into data->qfrc_applied, from the robot's state in `data`.
// Called before every MuJoCo step.
void ApplyMujocoDrive(const MujocoDrive& drive, double left, double right, mjData_* data);

// How a WorldDef becomes a MuJoCo model; shared with `coalesce bench sim`,
// whose bare MuJoCo loop steps the same model without this class.
struct MujocoLayout {
  std::string xml;   // the MJCF text
  int substeps = 1;  // MuJoCo steps per World::Step
  // Joint addresses: robot i's first qpos/qvel index is robot_dof[i] (x, y,
  // yaw follow), object j's object_dof[j].
  std::vector<int> robot_dof;
  std::vector<int> object_dof;
  std::vector<MujocoDrive> drives;  // per robot
};
MujocoLayout MakeMujocoLayout(const WorldDef& def);

// Loads MJCF text from memory (a one-file VFS). Throws MujocoError with
// MuJoCo's message when it does not compile. The caller owns the model
// (mj_deleteModel).
mjModel_* LoadMujocoXml(const std::string& xml);

class MujocoWorld : public World {
 public:
  static constexpr double kContactFriction = 0.4;
  static constexpr double kHalfHeight = 0.1;  // m, half the prisms' height
  // Bodies closer than this [m] are reported touching (Contacts(), the
  // bumpers) without any force between them. Box2D keeps resting bodies in
  // its contact list within its 5 mm linear slop; MuJoCo's soft contacts
  // open and close by micrometres while a robot pushes a light puck, so
  // without the band a pushing robot's bumper would flicker (a geom margin
  // with an equal gap: detected, never in the solver).
  static constexpr double kTouchDistance = 0.005;

  // Builds the world from `def` (copied). Throws std::invalid_argument with
  // one "path: expected X, got Y" line per issue when ValidateWorldDef
  // reports any, MujocoError when MuJoCo rejects the model.
  explicit MujocoWorld(const WorldDef& def);
  ~MujocoWorld() override;
  MujocoWorld(const MujocoWorld&) = delete;
  MujocoWorld& operator=(const MujocoWorld&) = delete;

  const WorldDef& Def() const override { return def_; }
  std::string EngineName() const override { return "mujoco"; }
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

  bool RobotEnabled(int robot) const;
  int Substeps() const { return layout_.substeps; }
  // Times the contact or constraint capacity was doubled (see above).
  int CapacityGrowths() const { return growths_; }
  const mjModel_* Model() const { return model_; }
  const mjData_* Data() const { return data_; }

 private:
  struct Ground {  // ground friction of one planar body
    int dof = 0;
    double force = 0;             // N, mu m g
    double torque = 0;            // N m
    bool active = false;          // objects always, robots while stopped
    double dir_x = 1, dir_y = 0;  // unit direction the friction limit is laid along
  };
  struct RobotRuntime {
    const RobotTypeDef* type = nullptr;
    int dof = 0;
    int ground = -1;  // index into grounds_
    double left = 0, right = 0;
    bool enabled = true;
  };

  void Build();
  void BuildStates();
  void ResetData();
  void SetServos(int robot, bool on);
  void AlignGroundFriction();
  void CollectFrictionForces();
  void SubStep();
  void GrowCapacity();
  void CheckFinite();
  void RefreshStates();

  WorldDef def_;
  MujocoLayout layout_;
  mjModel_* model_ = nullptr;
  mjData_* data_ = nullptr;
  std::vector<RobotRuntime> robots_;
  std::vector<Ground> grounds_;
  std::vector<BodyState> bodies_;
  std::vector<int> body_of_geom_;  // Bodies() index per MuJoCo geom
  std::vector<int> dof_of_body_;   // first dof per Bodies() entry, -1 if static
  std::vector<Pose2> start_;       // per Bodies() entry
  std::vector<double> saved_;      // qpos, qvel, qacc_warmstart before a substep
  std::vector<double> friction_;   // per dof: its friction row's force, last substep
  int first_object_ = 0;
  int first_robot_ = 0;
  int growths_ = 0;
  std::int64_t steps_ = 0;
};

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_MUJOCO_WORLD_H_
