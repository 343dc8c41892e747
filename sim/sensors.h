// The simulated sensors: turn the world's bodies and contacts into each
// robot's device readings, each device at its own rate in simulated time,
// with noise from its own random stream. Engine-neutral: it reads only the
// definition, the body states and the contacts (World::Bodies(),
// World::Contacts()), so it is tested without physics and runs on any backend.
//
// Device kinds and their attributes (DeviceDef::attributes), defaults in
// brackets; angles in degrees, lengths in metres, noise values are standard
// deviations of zero-mean Gaussians drawn from the device's stream:
//   every sensor  rate [10] Hz (bumper: every Update, the rate is ignored)
//   bumper        -
//   fiducial      fov [180], range [4], noise_range [0.02], noise_bearing [0.01 rad],
//                 noise_heading [0.02 rad], quality_a [2], quality_b [2]
//   camera        fov [60], range [6], resolution_x [640], noise_range [0.05],
//                 noise_bearing [0.005 rad]
//   laser         fov [180], range [8], beams [16], noise_range [0.01]
//   sonar         count [8], fov [30] per transducer, range [5], rays [3] per cone,
//                 noise_range [0.02]
//   gps           noise_xy [0.05], noise_theta [0.02 rad]   ("localization" is a synonym)
//   odometry      noise_v [0.05], noise_w [0.05]: relative (multiplicative) noise on the
//                 forward and angular speed, drawn every Update
//   arm, container, comm and other kinds: resources without a reading (lift, capacity,
//                 range [10] for comm, ... are read from DeviceDef by whoever needs them)
//
// Visibility (fiducial and camera): a body is a candidate when its centre is
// within range and within the field of view of the sensor. It is seen when
// the segment from the sensor origin to its centre, or to one of the two
// extreme points of its silhouette (tangent points of a circle, the extreme
// vertices of a box or polygon as seen from the sensor), meets no other body
// (walls, obstacles, objects, robots; the observing robot itself is ignored).
// The silhouette points make a large target half hidden behind a small
// obstacle count as seen, as it would be for a real sensor that needs only
// part of the target.
//
// Geometry of the readings (see sensor_readings.h for the frames):
//   fiducial  range and bearing to the target's centre; quality is
//             FiducialQuality(true range, true bearing, range, fov, quality_a, quality_b).
//   camera    angular_width is the silhouette's true angular extent; width_px maps
//             it linearly, width / fov * resolution_x (an equiangular image).
//             With `model: rendered` (DeviceDef::model) none of the above: the
//             blobs are segmented from the onboard image (sim/rendered_camera.h,
//             sensors_rendered.cc), then get the same noise.
//   laser     beams from -fov/2 to +fov/2 inclusive, evenly spaced (fov = 360:
//             `beams` equal gaps starting at -180 deg); a beam that hits nothing
//             reads exactly `range` with no noise.
//   sonar     transducer i on the axis at i * 360 / count deg; its reading is the
//             nearest hit over `rays` rays at the centres of equal slices of its cone.
//   gps       the robot body's pose (not the mount's) with noise.
//   odometry  starts at the true pose on the first Update, then integrates the
//             body's forward speed (velocity projected on its heading) and angular
//             speed, each times (1 + N(0, noise)), along exact arcs.
#ifndef COALESCE_SIM_SENSORS_H_
#define COALESCE_SIM_SENSORS_H_

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "sim/rng.h"
#include "sim/sensor_readings.h"
#include "sim/spatial_index.h"
#include "sim/world.h"
#include "sim/world_def.h"

namespace coalesce::sim {

class RenderedCameras;  // sim/rendered_camera.h

// What controllers see of the sensors: per robot, its devices' last
// readings. Behaviors depend on this interface only.
class RobotSensors {
 public:
  virtual ~RobotSensors() = default;
  virtual int RobotCount() const = 0;
  // robot: index into WorldDef::robots. The reference stays valid as long as
  // the sensor system lives; its contents change on each Update.
  virtual const RobotReadings& Readings(int robot) const = 0;
};

struct SensorOptions {
  double cell_size = 2.0;    // m, pitch of the spatial grid
  bool brute_force = false;  // test every body on every ray (reference, benchmark)
  // Phase staggering: robot r's devices with rate f are due at
  // k / f + (r mod phase_groups) / (phase_groups f) instead of k / f, so
  // with phase_groups = 6 and 60 Hz ticks each tick runs the 10 Hz devices
  // of a sixth of the robots, not all of them on one tick in six. The same
  // work on average, a sixth of it at the worst tick (what pacing a run in
  // real time needs). It changes readings (robots sense at other instants);
  // 1, the default, keeps every device due at k / f as before. World key
  // sensing.phase_groups (WorldDef::sensing).
  int phase_groups = 1;
};

// The options a world asks for (WorldDef::sensing), the rest at their defaults.
SensorOptions SensorOptionsOf(const WorldDef& def);

class SensorSystem final : public RobotSensors {
 public:
  // Copies what it needs from `def` (robot ids, types and devices, object
  // colour names). Each device's stream is DeriveStream(seed, robot_id + "/" +
  // device_name). Unnamed devices are named kind, kind_2, kind_3, ... on their
  // robot. Throws std::invalid_argument naming the key path on a bad
  // attribute ("robot_types.pusher.devices[2].beams: expected an integer >= 1,
  // got 0") or an unknown robot type.
  // The options are the world's (SensorOptionsOf(def): its `sensing` key)
  // unless given.
  SensorSystem(const WorldDef& def, std::uint64_t seed);
  SensorSystem(const WorldDef& def, std::uint64_t seed, SensorOptions options);
  SensorSystem(const SensorSystem&) = delete;
  SensorSystem& operator=(const SensorSystem&) = delete;

  // Runs every enabled device that is due at simulated time `time` [s]: a
  // device with rate f updates at the first Update with time >= k / f for
  // k = 0, 1, 2, ... (plus its phase with SensorOptions::phase_groups > 1;
  // a late Update runs it once and skips the missed instants). The bumper runs on every call, odometry integrates on every
  // call. `bodies` is World::Bodies() (every robot of the definition must be
  // present, kind kRobot with its index), `contacts` World::Contacts().
  // Times must not decrease between calls except after Reset().
  void Update(double time, const std::vector<BodyState>& bodies,
              const std::vector<Contact>& contacts);

  // Back to the state at construction: streams re-derived, readings invalid,
  // schedules at zero, odometry uninitialised, every device enabled.
  void Reset();

  int RobotCount() const override { return static_cast<int>(robots_.size()); }
  const RobotReadings& Readings(int robot) const override;

  // Kills (false) or revives (true) a device. A dead device goes silent: its
  // reading is marked invalid and cleared, it draws no noise and odometry
  // stops integrating. Revived, a device runs at the next Update (odometry
  // resumes from its last estimate, missing the motion while it was dead).
  // Throws std::out_of_range for an unknown robot or device name.
  void SetDeviceEnabled(int robot, const std::string& device, bool enabled);
  bool DeviceEnabled(int robot, const std::string& device) const;

  // True when both robots have an enabled comm device and their body centres
  // are within the smaller of the two comm ranges, at the poses of the last
  // Update (the definition's poses before the first).
  bool InCommRange(int robot_a, int robot_b) const;

  // The index built at the last Update that needed it (for reuse by the
  // allocation layer's visibility queries on the same tick).
  const SpatialIndex& Index() const { return index_; }
  // Number of device updates run since construction or Reset (all robots).
  std::int64_t DeviceUpdates() const { return device_updates_; }

 private:
  // What a sensing tick reads comes first, the definition (strings and an
  // attribute map, read at construction) last: at 10,000 robots each
  // device's state is a cache miss, and this way its first lines hold
  // everything a run of the device needs.
  struct DeviceState {
    DeviceKind kind = DeviceKind::kOther;
    Rng rng;
    double rate = 10;          // Hz
    double phase = 0;          // s, SensorOptions::phase_groups' offset, < 1 / rate
    std::int64_t next_k = 0;   // due at next_k / rate + phase
    // Cached attributes (angles in radians).
    double fov = 0, range = 0, noise_range = 0, noise_bearing = 0, noise_heading = 0;
    double quality_a = 2, quality_b = 2, resolution_x = 640;
    double fov_cos_margin = -1;  // cos(fov / 2 + 1e-6): field-of-view pre-test
    // Laser and sonar: bearing of each beam or transducer, and the unit
    // direction of each ray in the sensor frame (one per laser beam, `rays`
    // per sonar transducer), computed once.
    std::vector<double> beam_bearings;
    std::vector<Vec2> ray_dirs;
    int beams = 16, count = 8, rays = 3;
    double noise_xy = 0, noise_theta = 0, noise_v = 0, noise_w = 0;
    Pose2 odom;                // odometry estimate, world frame
    bool odom_started = false;
    bool rendered = false;     // a camera with model: rendered
    DeviceDef def;
    std::string stream_name;
  };
  // Of a robot's laser/sonar (ray_range [m]) and fiducial/camera
  // (sight_range [m], < 0: none) devices, and whether they all look one way
  // (half_plane): what a gathering of bodies around it has to cover.
  struct GatherNeeds {
    double ray_range = 0;
    double sight_range = -1;
    bool half_plane = true;
  };
  struct RobotState {
    std::string id;
    Shape shape;
    Pose2 start_pose;
    std::vector<DeviceState> devices;
    RobotReadings readings;
    GatherNeeds gather_needs;
  };

  // Per device, packed and flat over the robots (robot r's at
  // slot_begin_[r] onwards, in device order): what Update looks at first.
  struct Slot {
    double due = 0;             // s; DueTime of the device
    bool every_update = false;  // bumper, odometry (integration), pure resources
    bool enabled = true;        // mirrors DeviceReading::enabled
  };
  // The time from which a device with rate f is due, next_k / f less the
  // slack for accumulated rounding of tick times.
  static double DueTime(const DeviceState& dev);
  DeviceState& FindDevice(int robot, const std::string& device);
  const DeviceState& FindDevice(int robot, const std::string& device) const;
  void MapBodies(const std::vector<BodyState>& bodies);
  Pose2 SensorPose(const BodyState& body, const DeviceDef& dev);
  // {cos, sin} of `theta`, remembered for the last two angles asked (the
  // devices of one robot ask for its heading and their own in turn).
  Vec2 CosSin(double theta);
  // The visibility rule above, for body `target_index` from `origin`,
  // ignoring body `self`; memoised per (self, origin) within one Update.
  bool Sees(Vec2 origin, int self, const BodyState& target, int target_index);
  void RunBumper(int robot, DeviceState& dev, DeviceReading& out,
                 const std::vector<BodyState>& bodies, const std::vector<Contact>& contacts);
  // Fills candidates_ with the bodies whose centres may lie in the device's
  // field of view.
  void QueryFieldOfView(const DeviceState& dev, Vec2 origin, Vec2 axis);
  // Asks the cache for the body states of candidates_ ahead of their tests.
  void PrefetchCandidates(const std::vector<BodyState>& bodies) const;
  // Asks the cache for the states and readings of the devices of `robot`
  // due at `time` (the next robot of Update's loop).
  void PrefetchDueDevices(int robot, double time) const;
  void RunFiducial(int robot, DeviceState& dev, DeviceReading& out,
                   const std::vector<BodyState>& bodies);
  void RunCamera(int robot, DeviceState& dev, DeviceReading& out,
                 const std::vector<BodyState>& bodies);
  // The rendered-camera hook (sensors_rendered.cc): builds rendered_ when a
  // camera device has model: rendered; reads such a camera from pixels.
  void SetUpRenderedCameras(const WorldDef& def);
  void RunRenderedCamera(int robot, DeviceState& dev, DeviceReading& out,
                         const std::vector<BodyState>& bodies);
  void RunRanges(int robot, DeviceState& dev, DeviceReading& out,
                 const std::vector<BodyState>& bodies);
  void RunGps(int robot, DeviceState& dev, DeviceReading& out,
              const std::vector<BodyState>& bodies);
  void IntegrateOdometry(int robot, DeviceState& dev, const std::vector<BodyState>& bodies,
                         double dt);

  std::uint64_t seed_;
  SensorOptions options_;
  std::vector<RobotState> robots_;
  std::vector<Slot> slots_;
  std::vector<int> slot_begin_;
  std::vector<std::string> object_color_names_;  // by object index
  std::vector<int> robot_body_;                  // robot index -> body index
  std::vector<int> body_robot_;                  // body index -> robot index or -1
  std::vector<Vec2> robot_positions_;            // at the last Update
  std::vector<std::vector<int>> contacts_of_robot_;  // scratch, per tick
  std::vector<int> candidates_;                  // scratch
  struct VisibilityMemo {
    int self = -1;
    Vec2 origin;
    std::vector<std::pair<int, bool>> seen;  // (target body, visible)
  };
  VisibilityMemo memo_;
  NearBodies near_;  // scratch: the bodies around the current sensor origin
  RayFan fan_;       // scratch: a laser's or sonar's rays
  // CosSin's memo: two angles and their {cos, sin}, compared bit for bit.
  double trig_theta_[2] = {0, 0};
  Vec2 trig_cs_[2] = {{1, 0}, {1, 0}};
  int trig_next_ = 0;
  SpatialIndex index_;
  // Null unless a camera has model: rendered, so a system without one never
  // makes a GL context. The deleter lives with the hook, which alone sees
  // the complete type.
  struct RenderedCamerasDeleter {
    void operator()(RenderedCameras* cameras) const;
  };
  std::unique_ptr<RenderedCameras, RenderedCamerasDeleter> rendered_;
  std::int64_t device_updates_ = 0;
  double last_time_ = 0;
  bool has_time_ = false;
};

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_SENSORS_H_
