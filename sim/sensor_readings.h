// What a robot's devices report: plain structs, engine-neutral, so that
// controllers (behaviors/) read them without seeing any engine type.
//
// Frames and units, for every reading:
// - The sensor frame is the device's `mount` pose (DeviceDef::mount) composed
//   with the robot's body pose: its origin is the mount point, its x axis the
//   sensor axis.
// - Bearings [rad] are measured from the sensor axis, counter-clockwise
//   positive, in (-pi, pi]. Ranges and distances are metres from the sensor
//   origin. Poses are in the world frame (x east, y north, theta in rad CCW
//   from +x).
// - `stamp` is the simulated time [s] of the update that produced a reading.
#ifndef COALESCE_SIM_SENSOR_READINGS_H_
#define COALESCE_SIM_SENSOR_READINGS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "sim/geometry.h"
#include "sim/world_def.h"

namespace coalesce::sim {

enum class DeviceKind {
  kBumper,
  kFiducial,
  kCamera,
  kLaser,
  kSonar,
  kGps,
  kOdometry,
  kArm,
  kContainer,
  kComm,
  kOther,  // a kind the scenario declares; a pure resource with no reading
};

// "bumper" -> kBumper, ..., "localization" and "gps" -> kGps; anything else kOther.
DeviceKind ParseDeviceKind(const std::string& kind);
const char* DeviceKindName(DeviceKind kind);

enum class BumpSide { kFront, kBack, kLeft, kRight };
const char* BumpSideName(BumpSide side);

// One touching contact seen by the bumper.
struct BumpContact {
  int body = -1;     // the other body, index into World::Bodies()
  Vec2 point;        // contact point in the robot body frame [m]
  BumpSide side = BumpSide::kFront;
};

// bumper: whether the robot touches anything now, and on which sides. The
// side comes from the contact point in the body frame: the face of the
// body's bounding box it lies nearest to, measured in units of the half
// extents (|x|/hx against |y|/hy), so a box's corners split along its
// diagonals and a circle's sides are 90-degree sectors.
struct BumperReading {
  bool contact = false;
  bool front = false, back = false, left = false, right = false;
  std::vector<BumpContact> contacts;  // in Contacts() order
};

// One body seen by the laser fiducial sensor.
struct FiducialDetection {
  int fiducial_id = -1;
  int body = -1;          // ground truth, index into Bodies() (for tests and the recorder)
  double range = 0;       // m, to the target's centre, with noise
  double bearing = 0;     // rad, with noise
  double heading = 0;     // rad, target heading relative to the sensor axis, with noise
  double quality = 0;     // [0, 1], FiducialQuality() of the true range and bearing
};
struct FiducialReading {
  std::vector<FiducialDetection> detections;  // ascending body index
};

// One blob seen by the camera.
struct CameraBlob {
  int body = -1;           // ground truth, index into Bodies()
  std::string color_name;  // the object's color_name; empty for robots
  Color color;             // the body's RGB colour
  int fiducial_id = -1;    // the body's fiducial id, -1 if none
  double bearing = 0;      // rad, to the centre, with noise
  double distance = 0;     // m, estimate of the distance to the centre, with noise
  double angular_width = 0;  // rad, apparent width of the silhouette (true geometry)
  double width_px = 0;       // angular_width / fov * resolution_x (equiangular image)
};
struct CameraReading {
  std::vector<CameraBlob> blobs;  // ascending body index
};

// A scan of range readings: laser beams or sonar transducers.
struct RangeScan {
  double max_range = 0;          // m; a reading equal to it means nothing was hit
  std::vector<double> bearings;  // rad, of each beam / transducer axis
  std::vector<double> ranges;    // m, with noise, clamped to [0, max_range]
  std::vector<int> hit_body;     // ground truth per beam, -1 none (tests, recorder)
};

// gps (pose with noise) and odometry (integrated, drifting pose).
struct PoseReading {
  Pose2 pose;
};

// The last reading of one device. Only the member matching `kind` is
// filled; `valid` is false until the first update and while the device is
// disabled (a dead device goes silent: its members are cleared).
struct DeviceReading {
  std::string name;
  DeviceKind kind = DeviceKind::kOther;
  const DeviceDef* def = nullptr;  // owned by the SensorSystem, lives as long as it does
  bool enabled = true;
  bool valid = false;
  double stamp = 0;          // s, simulated time of the last update
  std::int64_t updates = 0;  // number of updates so far (pure resources: 0, only valid)
  BumperReading bumper;
  FiducialReading fiducial;
  CameraReading camera;
  RangeScan scan;            // laser and sonar
  PoseReading pose;          // gps and odometry
};

// Everything one robot's devices report, in the order of its type's devices.
struct RobotReadings {
  int robot = -1;            // index into WorldDef::robots
  std::string robot_id;
  std::vector<DeviceReading> devices;

  // The device called `name`, or nullptr.
  const DeviceReading* Find(const std::string& name) const;
  // The first device of `kind`, or nullptr.
  const DeviceReading* FirstOf(DeviceKind kind) const;
  // Every device of `kind`, in order.
  std::vector<const DeviceReading*> AllOf(DeviceKind kind) const;
};

// A beam whose range changed between two scans.
struct MotionBeam {
  int beam = 0;
  double bearing = 0;   // rad, sensor frame
  double previous = 0;  // m
  double current = 0;   // m
};

// The beams whose range changed by more than `threshold` [m] between two
// scans of the same sensor (the sentry's motion detector). Scans of
// different lengths compare over their common prefix.
std::vector<MotionBeam> DetectMotion(const RangeScan& previous_scan, const RangeScan& current_scan,
                                     double threshold);

// The laser fiducial sensor's information quality, in [0, 1], of a target at
// distance `distance` [m] and bearing `bearing` [rad] from a sensor with
// range `range` [m] and field of view `fov` [rad]:
//   q = (1 - (d / range)^a) * (1 - (|bearing| / (fov / 2))^b), clamped to [0, 1].
// It is 1 on the axis at zero distance and falls to 0 at the edge of range
// or of the field of view; larger exponents keep it high for longer.
// a and b are the device attributes quality_a, quality_b (defaults in
// allocation/device_attributes.h).
double FiducialQuality(double distance, double bearing, double range, double fov, double a,
                       double b);

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_SENSOR_READINGS_H_
