// Engine-neutral description of a world: plain structs with defaults, filled by
// the loader (sim/world_file.h) or by code, checked by ValidateWorldDef before a
// backend builds them. Units: metres, kilograms, seconds, radians; device
// angles (fov) are degrees because that is how data sheets state them.
#ifndef COALESCE_SIM_WORLD_DEF_H_
#define COALESCE_SIM_WORLD_DEF_H_

#include <map>
#include <string>
#include <vector>

#include "allocation/device_attributes.h"
#include "sim/geometry.h"

namespace coalesce::sim {

// How a camera device computes its readings (`model:` in a device map,
// worlds/README.md): the geometric model of sim/sensors.h, or colour
// segmentation of the onboard image MuJoCo's renderer draws
// (sim/rendered_camera.h).
enum class CameraModel { kGeometric, kRendered };

// A device on a robot: at once a sensor or actuator in the world and a
// resource for allocation. `kind` is one of bumper, camera, fiducial, laser,
// sonar, gps (localization), odometry, arm, container, comm, or a kind the
// scenario declares. `attributes` hold the numeric attributes (fov [deg],
// range [m], rate [Hz], ...), every one of the kind's: the table with units,
// defaults and ranges is allocation/device_attributes.h.
struct DeviceDef {
  std::string kind;
  std::string name;  // unique on its robot; defaults to kind, kind_2, ...
  std::map<std::string, double> attributes;
  Pose2 mount;       // in the robot body frame
  CameraModel model = CameraModel::kGeometric;  // cameras only
  // An attribute of the kind. The loader (or SensorSystem, for a definition
  // built in code) resolves every default from allocation/device_attributes.h,
  // so a missing one is a bug: it throws instead of guessing.
  double Attr(const std::string& key) const {
    return allocation::RequireAttribute(attributes, kind, name, key);
  }
};

// A differential-drive robot body.
struct RobotTypeDef {
  std::string name;
  Shape shape{ShapeKind::kBox, 0, {0.225, 0.19}, {}};  // default: 0.45 x 0.38 box (length x width)
  double mass = 9;              // kg
  double wheel_base = 0.33;     // m, distance between the wheels
  double max_wheel_speed = 0.7; // m/s
  double max_force = 25;        // N, total traction force of both wheels
  double ground_friction = 0.6; // Coulomb coefficient of the chassis on the floor
  Color color;
  std::vector<DeviceDef> devices;
};

struct RobotDef {
  std::string id;
  std::string type;             // key into WorldDef::robot_types
  Pose2 pose;
  std::vector<std::string> group;  // manager path, top manager first (Ren et al.)
  int fiducial_id = -1;         // id a fiducial sensor reads; -1: index + 1
};

// A static obstacle.
struct ObstacleDef {
  std::string id;
  Shape shape;
  Pose2 pose;
  Color color{90, 90, 90};
};

// A movable object: a box to push or a puck to forage.
struct ObjectDef {
  std::string id;
  std::string kind = "box";     // box | puck
  Shape shape;
  Pose2 pose;
  double mass = 10;             // kg
  double ground_friction = 0.5; // Coulomb coefficient against the floor
  Color color{200, 140, 60};
  std::string color_name;       // what a camera reports, e.g. "red"
  int fiducial_id = -1;         // >= 0: carries a fiducial a laser fiducial sensor reads
};

struct ArenaDef {
  double width = 10;            // m, along x; the arena spans [0, width] x [0, height]
  double height = 10;           // m, along y
  bool walls = true;
  double wall_thickness = 0.1;  // m, walls lie outside the arena rectangle
};

struct PhysicsDef {
  double time_step = 1.0 / 60.0;  // s
  int velocity_iterations = 8;
  int position_iterations = 3;
  double gravity = 9.81;          // m/s^2, only for ground friction forces (top-down world)
};

// How the sensors are run (sim/sensors.h, SensorOptions): world key `sensing`.
struct SensingDef {
  // Phase staggering: robot r's devices of rate f are due at
  // k / f + (r mod phase_groups) / (phase_groups f), so each 60 Hz step
  // carries a share of the 10 Hz work instead of all of it one step in six.
  // It changes readings (robots sense at other instants); 1 keeps them.
  int phase_groups = 1;
};

struct WorldDef {
  std::string name;
  ArenaDef arena;
  PhysicsDef physics;
  SensingDef sensing;
  std::vector<ObstacleDef> obstacles;
  std::vector<ObjectDef> objects;
  std::map<std::string, RobotTypeDef> robot_types;
  std::vector<RobotDef> robots;
};

// One problem found in a definition. `path` names the element as the loader
// spells it ("robots[3].pose", "robot_types.pusher.body.mass"), so the loader can
// turn it into file:line:col.
struct DefIssue {
  std::string path;
  std::string expected;
  std::string got;
};

// Physical nonsense is rejected before a backend is built: non-finite or
// non-positive masses and sizes, robots overlapping each other, an obstacle,
// an object or a wall at start, an unknown robot type, duplicate ids.
std::vector<DefIssue> ValidateWorldDef(const WorldDef& def);

// Gives every device of every robot type each attribute of its kind it lacks,
// with the table's default (allocation/device_attributes.h). The loader calls
// it once; code that builds a WorldDef by hand calls it before using one.
void ResolveDeviceDefaults(WorldDef& def);

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_WORLD_DEF_H_
