#include "sim/sensors.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "sim/line_of_sight.h"

namespace coalesce::sim {

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kDueSlack = 1e-9;  // s; tick times accumulate rounding

std::string FormatNumber(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

// Reads and checks one numeric attribute, which ResolveDeviceDefaults put
// there; `path` prefixes the key in errors. The checks stay for definitions
// built in code, which skip ValidateWorldDef.
class AttrReader {
 public:
  AttrReader(const DeviceDef& def, std::string path) : def_(def), path_(std::move(path)) {}

  double Positive(const std::string& key) const {
    const double v = def_.Attr(key);
    if (!(v > 0) || !std::isfinite(v)) Fail(key, "a finite number > 0", v);
    return v;
  }
  double NonNegative(const std::string& key) const {
    const double v = def_.Attr(key);
    if (!(v >= 0) || !std::isfinite(v)) Fail(key, "a finite number >= 0", v);
    return v;
  }
  // A field of view in degrees, (0, 360]; returned in radians.
  double Fov() const {
    const double v = def_.Attr("fov");
    if (!(v > 0 && v <= 360)) Fail("fov", "degrees in (0, 360]", v);
    return v * kDeg;
  }
  int IntAtLeast(const std::string& key, int min) const {
    const double v = def_.Attr(key);
    if (!(v >= min) || v != std::floor(v) || v > 1e6)
      Fail(key, "an integer >= " + std::to_string(min), v);
    return static_cast<int>(v);
  }

 private:
  [[noreturn]] void Fail(const std::string& key, const std::string& expected, double got) const {
    throw std::invalid_argument(path_ + "." + key + ": expected " + expected + ", got " +
                                FormatNumber(got));
  }
  const DeviceDef& def_;
  std::string path_;
};

// The attributes the sensor model of `ds.kind` reads into its state (a
// template because SensorSystem::DeviceState is private).
template <typename DeviceState>
void ReadAttributes(const AttrReader& a, DeviceState& ds) {
  ds.rate = a.Positive("rate");
  switch (ds.kind) {
    case DeviceKind::kFiducial:
      ds.fov = a.Fov();
      ds.range = a.Positive("range");
      ds.noise_range = a.NonNegative("noise_range");
      ds.noise_bearing = a.NonNegative("noise_bearing");
      ds.noise_heading = a.NonNegative("noise_heading");
      ds.quality_a = a.Positive("quality_a");
      ds.quality_b = a.Positive("quality_b");
      break;
    case DeviceKind::kCamera:
      ds.fov = a.Fov();
      ds.range = a.Positive("range");
      ds.resolution_x = a.Positive("resolution_x");
      ds.noise_range = a.NonNegative("noise_range");
      ds.noise_bearing = a.NonNegative("noise_bearing");
      break;
    case DeviceKind::kLaser:
      ds.fov = a.Fov();
      ds.range = a.Positive("range");
      ds.beams = a.IntAtLeast("beams", 1);
      ds.noise_range = a.NonNegative("noise_range");
      break;
    case DeviceKind::kSonar:
      ds.count = a.IntAtLeast("count", 1);
      ds.fov = a.Fov();
      ds.range = a.Positive("range");
      ds.rays = a.IntAtLeast("rays", 1);
      ds.noise_range = a.NonNegative("noise_range");
      break;
    case DeviceKind::kGps:
      ds.noise_xy = a.NonNegative("noise_xy");
      ds.noise_theta = a.NonNegative("noise_theta");
      break;
    case DeviceKind::kOdometry:
      ds.noise_v = a.NonNegative("noise_v");
      ds.noise_w = a.NonNegative("noise_w");
      break;
    case DeviceKind::kComm:
      ds.range = a.Positive("range");
      break;
    default:
      break;
  }
}

void ClearReading(DeviceReading& r) {
  r.valid = false;
  r.bumper = BumperReading{};
  r.fiducial.detections.clear();
  r.camera.blobs.clear();
  r.scan.bearings.clear();
  r.scan.ranges.clear();
  r.scan.hit_body.clear();
  r.pose = PoseReading{};
}

// WrapAngle for angles already within (-3 pi, 3 pi): one exact subtraction
// (Sterbenz) instead of std::remainder, with the same result.
inline double WrapNear(double a) {
  if (a > M_PI) return a < 3 * M_PI ? a - 2 * M_PI : WrapAngle(a);
  if (a <= -M_PI) return a > -3 * M_PI ? a + 2 * M_PI : WrapAngle(a);
  return a;
}

// The field-of-view test in two parts. BeforeFieldOfView is the cheap
// necessary condition (a cosine against the margin, `dist` = |local|) that
// rejects most targets outside a narrow field; InFieldOfView decides, on
// the bearing of `local` (sensor frame), which it writes to `bearing`. A
// target is in view when both hold; callers run the costly line of sight
// between the two.
inline bool BeforeFieldOfView(Vec2 local, double dist, double fov, double cos_margin) {
  return !(fov < 2 * M_PI && local.x < dist * cos_margin);
}
inline bool InFieldOfView(Vec2 local, double fov, double* bearing) {
  *bearing = std::atan2(local.y, local.x);
  return std::fabs(*bearing) <= 0.5 * fov;
}

bool UsesIndex(DeviceKind k) {
  return k == DeviceKind::kFiducial || k == DeviceKind::kCamera || k == DeviceKind::kLaser ||
         k == DeviceKind::kSonar;
}

bool HasReading(DeviceKind k) {
  return k != DeviceKind::kArm && k != DeviceKind::kContainer && k != DeviceKind::kComm &&
         k != DeviceKind::kOther;
}

// How to gather the bodies around a robot's sensor origin so that they cover
// every ray its index devices cast: the radius is a laser's or sonar's
// range, and for fiducial and camera the range plus the largest small body's
// bound (occlusion rays end on a target's silhouette, within its bound of its
// centre). When every such device looks at most 90 degrees to either side of
// one mount heading, bodies wholly behind the sensor by more than that bound
// are left out. Rays beyond either limit (to a large target) use the grid.
struct GatherPlan {
  double radius = 0;
  bool half_plane = true;
  double slack = 0;  // m
};

// What a robot's devices need of a gathering, independent of the bodies
// (RobotState::gather_needs, computed once per robot).
template <typename Needs, typename Devices>
Needs NeedsOf(const Devices& devices) {
  Needs needs;
  bool first = true;
  double theta = 0;
  for (const auto& d : devices) {
    if (d.kind == DeviceKind::kLaser || d.kind == DeviceKind::kSonar) {
      needs.ray_range = std::max(needs.ray_range, d.range);
    } else if (d.kind == DeviceKind::kFiducial || d.kind == DeviceKind::kCamera) {
      needs.sight_range = std::max(needs.sight_range, d.range);
    } else {
      continue;
    }
    // A sonar's transducers ring the robot, whatever the width of each cone.
    if (d.kind == DeviceKind::kSonar || d.fov > M_PI || (!first && d.def.mount.theta != theta))
      needs.half_plane = false;
    theta = d.def.mount.theta;
    first = false;
  }
  return needs;
}

// The plan for this tick's bodies. max(range + bound) over the devices is
// max(range) + bound exactly (adding a constant is monotonic in rounding).
template <typename Needs>
GatherPlan PlanGather(const Needs& needs, double small_bound) {
  GatherPlan plan;
  plan.slack = small_bound + 1e-6;
  plan.radius = needs.ray_range;
  if (needs.sight_range >= 0) plan.radius = std::max(plan.radius, needs.sight_range + small_bound);
  plan.half_plane = needs.half_plane;
  return plan;
}

// Gathers the bodies around `origin` for the robot body `self` unless `near`
// holds them already (the fiducial sensor, camera and laser of a robot
// usually share one origin and so one gathering per tick). `axis`: the
// sensor's heading.
void EnsureNear(const SpatialIndex& index, Vec2 origin, Vec2 axis, int self, const GatherPlan& plan,
                NearBodies* near) {
  const bool same_plane = plan.half_plane
                              ? near->slack == plan.slack && near->axis.x == axis.x &&
                                    near->axis.y == axis.y
                              : near->slack == std::numeric_limits<double>::infinity();
  if (near->radius >= plan.radius && near->ignore == self && near->origin.x == origin.x &&
      near->origin.y == origin.y && same_plane)
    return;
  index.GatherNear(origin, plan.radius, self, near, plan.half_plane ? &axis : nullptr, plan.slack);
}

bool NearIsFor(const NearBodies& near, Vec2 origin, int self) {
  return near.radius >= 0 && near.ignore == self && near.origin.x == origin.x &&
         near.origin.y == origin.y;
}

BumpSide SideOf(Vec2 p, Vec2 half) {
  const double nx = std::fabs(p.x) / std::max(half.x, 1e-12);
  const double ny = std::fabs(p.y) / std::max(half.y, 1e-12);
  if (nx >= ny) return p.x >= 0 ? BumpSide::kFront : BumpSide::kBack;
  return p.y >= 0 ? BumpSide::kLeft : BumpSide::kRight;
}

}  // namespace

SensorOptions SensorOptionsOf(const WorldDef& def) {
  SensorOptions options;
  options.phase_groups = def.sensing.phase_groups;
  return options;
}

SensorSystem::SensorSystem(const WorldDef& def, std::uint64_t seed)
    : SensorSystem(def, seed, SensorOptionsOf(def)) {}

SensorSystem::SensorSystem(const WorldDef& def, std::uint64_t seed, SensorOptions options)
    : seed_(seed), options_(options), index_(options.cell_size, options.brute_force) {
  // A definition built in code has not met the loader's check.
  if (options_.phase_groups < 1)
    throw std::invalid_argument("sensing.phase_groups: expected an integer >= 1, got " +
                                std::to_string(options_.phase_groups));
  for (const ObjectDef& o : def.objects) object_color_names_.push_back(o.color_name);
  robots_.resize(def.robots.size());
  for (std::size_t r = 0; r < def.robots.size(); ++r) {
    const RobotDef& rd = def.robots[r];
    auto type_it = def.robot_types.find(rd.type);
    if (type_it == def.robot_types.end())
      throw std::invalid_argument("robots[" + std::to_string(r) +
                                  "].type: expected a declared robot type, got " + rd.type);
    const RobotTypeDef& type = type_it->second;
    RobotState& rs = robots_[r];
    rs.id = rd.id;
    rs.shape = type.shape;
    rs.start_pose = rd.pose;
    rs.readings.robot = static_cast<int>(r);
    rs.readings.robot_id = rd.id;
    std::map<std::string, int> per_kind;
    for (std::size_t i = 0; i < type.devices.size(); ++i) {
      const DeviceDef& dd = type.devices[i];
      const std::string path =
          "robot_types." + type_it->first + ".devices[" + std::to_string(i) + "]";
      DeviceState ds;
      ds.def = dd;
      if (ds.def.name.empty()) {
        const int n = ++per_kind[dd.kind];
        ds.def.name = n == 1 ? dd.kind : dd.kind + "_" + std::to_string(n);
      }
      for (const DeviceState& other : rs.devices)
        if (other.def.name == ds.def.name)
          throw std::invalid_argument(path + ".name: expected a name unique on the robot, got " +
                                      ds.def.name);
      ds.kind = ParseDeviceKind(dd.kind);
      // A definition built in code has not met the loader: resolve it here,
      // from the same table.
      allocation::ResolveDeviceDefaults(ds.def.kind, ds.def.attributes);
      ReadAttributes(AttrReader(ds.def, path), ds);
      ds.rendered = ds.kind == DeviceKind::kCamera && dd.model == CameraModel::kRendered;
      if (ds.kind == DeviceKind::kLaser) {
        // Beams span the field of view edge to edge; a full circle would put
        // the first and last beam on the same line, so it is divided into
        // equal gaps instead.
        const bool full = ds.fov >= 2 * M_PI - 1e-12;
        const double step =
            ds.beams == 1 ? 0.0 : (full ? ds.fov / ds.beams : ds.fov / (ds.beams - 1));
        for (int b = 0; b < ds.beams; ++b) {
          const double bearing = ds.beams == 1 ? 0.0 : WrapAngle(-0.5 * ds.fov + b * step);
          ds.beam_bearings.push_back(bearing);
          ds.ray_dirs.push_back({std::cos(bearing), std::sin(bearing)});
        }
      } else if (ds.kind == DeviceKind::kSonar) {
        // Transducers evenly around the ring, rays spread across each cone.
        for (int b = 0; b < ds.count; ++b) {
          const double axis = WrapAngle(b * (2 * M_PI / ds.count));
          ds.beam_bearings.push_back(axis);
          for (int j = 0; j < ds.rays; ++j) {
            const double ray = axis - 0.5 * ds.fov + (j + 0.5) * (ds.fov / ds.rays);
            ds.ray_dirs.push_back({std::cos(ray), std::sin(ray)});
          }
        }
      }
      if (ds.fov > 0) ds.fov_cos_margin = std::cos(std::min(0.5 * ds.fov + 1e-6, M_PI));
      if (options_.phase_groups > 1) {
        const int g = static_cast<int>(r % static_cast<std::size_t>(options_.phase_groups));
        ds.phase = g / (options_.phase_groups * ds.rate);
      }
      ds.stream_name = rd.id + "/" + ds.def.name;
      ds.rng = DeriveStream(seed_, ds.stream_name);
      rs.devices.push_back(std::move(ds));
    }
  }
  SetUpRenderedCameras(def);
  // Pointers into devices are taken only now that no vector grows any more.
  for (RobotState& rs : robots_) {
    rs.gather_needs = NeedsOf<GatherNeeds>(rs.devices);
    rs.readings.devices.resize(rs.devices.size());
    for (std::size_t i = 0; i < rs.devices.size(); ++i) {
      DeviceReading& out = rs.readings.devices[i];
      out.name = rs.devices[i].def.name;
      out.kind = rs.devices[i].kind;
      out.def = &rs.devices[i].def;
    }
  }
  contacts_of_robot_.resize(robots_.size());
  Reset();
}

void SensorSystem::Reset() {
  slots_.clear();
  slot_begin_.clear();
  for (RobotState& rs : robots_) {
    slot_begin_.push_back(static_cast<int>(slots_.size()));
    for (std::size_t i = 0; i < rs.devices.size(); ++i) {
      DeviceState& ds = rs.devices[i];
      ds.rng = DeriveStream(seed_, ds.stream_name);
      ds.next_k = 0;
      Slot slot;
      slot.due = DueTime(ds);
      // The bumper, odometry's integration and pure resources run on every
      // Update; every other device when due.
      slot.every_update = ds.kind == DeviceKind::kBumper || ds.kind == DeviceKind::kOdometry ||
                          !HasReading(ds.kind);
      slots_.push_back(slot);
      ds.odom = Pose2{};
      ds.odom_started = false;
      DeviceReading& out = rs.readings.devices[i];
      ClearReading(out);
      out.enabled = true;
      out.stamp = 0;
      out.updates = 0;
    }
  }
  robot_positions_.clear();
  for (const RobotState& rs : robots_) robot_positions_.push_back({rs.start_pose.x, rs.start_pose.y});
  device_updates_ = 0;
  last_time_ = 0;
  has_time_ = false;
}

const RobotReadings& SensorSystem::Readings(int robot) const {
  if (robot < 0 || robot >= RobotCount())
    throw std::out_of_range("SensorSystem::Readings: no robot " + std::to_string(robot));
  return robots_[robot].readings;
}

SensorSystem::DeviceState& SensorSystem::FindDevice(int robot, const std::string& device) {
  return const_cast<DeviceState&>(std::as_const(*this).FindDevice(robot, device));
}

const SensorSystem::DeviceState& SensorSystem::FindDevice(int robot,
                                                          const std::string& device) const {
  if (robot < 0 || robot >= RobotCount())
    throw std::out_of_range("SensorSystem: no robot " + std::to_string(robot));
  for (const DeviceState& d : robots_[robot].devices)
    if (d.def.name == device) return d;
  throw std::out_of_range("SensorSystem: robot " + robots_[robot].id + " has no device " + device);
}

void SensorSystem::SetDeviceEnabled(int robot, const std::string& device, bool enabled) {
  const DeviceState& ds = FindDevice(robot, device);
  RobotState& rs = robots_[robot];
  DeviceReading& out = rs.readings.devices[&ds - rs.devices.data()];
  if (out.enabled == enabled) return;
  out.enabled = enabled;
  slots_[static_cast<std::size_t>(slot_begin_[static_cast<std::size_t>(robot)] +
                                  (&ds - rs.devices.data()))]
      .enabled = enabled;
  if (!enabled) ClearReading(out);
}

bool SensorSystem::DeviceEnabled(int robot, const std::string& device) const {
  const DeviceState& ds = FindDevice(robot, device);
  const RobotState& rs = robots_[robot];
  return rs.readings.devices[&ds - rs.devices.data()].enabled;
}

bool SensorSystem::InCommRange(int robot_a, int robot_b) const {
  if (robot_a < 0 || robot_a >= RobotCount() || robot_b < 0 || robot_b >= RobotCount())
    throw std::out_of_range("SensorSystem::InCommRange: no such robot");
  auto comm_range = [&](int r) {
    const RobotState& rs = robots_[r];
    for (std::size_t i = 0; i < rs.devices.size(); ++i)
      if (rs.devices[i].kind == DeviceKind::kComm && rs.readings.devices[i].enabled)
        return rs.devices[i].range;
    return -1.0;
  };
  const double ra = comm_range(robot_a), rb = comm_range(robot_b);
  if (ra < 0 || rb < 0) return false;
  return Norm(robot_positions_[robot_a] - robot_positions_[robot_b]) <= std::min(ra, rb);
}

double SensorSystem::DueTime(const DeviceState& dev) {
  // Without a phase, the expression of old, so that due instants (and so
  // readings) stay the same bits.
  if (dev.phase == 0) return static_cast<double>(dev.next_k) / dev.rate - kDueSlack;
  return static_cast<double>(dev.next_k) / dev.rate + dev.phase - kDueSlack;
}

void SensorSystem::MapBodies(const std::vector<BodyState>& bodies) {
  // A world lists the same bodies in the same order at every step: the map
  // of the last call holds while every robot's body is still where it was.
  if (bodies.size() == body_robot_.size() && robot_body_.size() == robots_.size()) {
    bool same = true;
    for (int r = 0; same && r < RobotCount(); ++r) {
      const BodyState& b = bodies[static_cast<std::size_t>(robot_body_[r])];
      same = b.kind == BodyKind::kRobot && b.index == r;
    }
    if (same) return;
  }
  robot_body_.assign(robots_.size(), -1);
  body_robot_.assign(bodies.size(), -1);
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const BodyState& b = bodies[i];
    if (b.kind == BodyKind::kRobot && b.index >= 0 && b.index < RobotCount()) {
      robot_body_[b.index] = static_cast<int>(i);
      body_robot_[i] = b.index;
    }
  }
  for (int r = 0; r < RobotCount(); ++r)
    if (robot_body_[r] < 0)
      throw std::invalid_argument("SensorSystem::Update: robot " + robots_[r].id +
                                  " has no body in the body list");
}

Vec2 SensorSystem::CosSin(double theta) {
  const auto bits = std::bit_cast<std::uint64_t>(theta);
  for (int k = 0; k < 2; ++k)
    if (std::bit_cast<std::uint64_t>(trig_theta_[k]) == bits) return trig_cs_[k];
  const int k = trig_next_;
  trig_next_ = 1 - k;
  trig_theta_[k] = theta;
  trig_cs_[k] = {std::cos(theta), std::sin(theta)};
  return trig_cs_[k];
}

Pose2 SensorSystem::SensorPose(const BodyState& body, const DeviceDef& dev) {
  // ToWorld's expression on a remembered cosine and sine: the same bits.
  const Pose2& b = body.pose;
  const Vec2 cs = CosSin(b.theta);
  const double mx = dev.mount.x, my = dev.mount.y;
  return {b.x + cs.x * mx - cs.y * my, b.y + cs.y * mx + cs.x * my, b.theta + dev.mount.theta};
}

bool SensorSystem::Sees(Vec2 origin, int self, const BodyState& target, int target_index) {
  // The fiducial sensor and the camera of one robot often share the mount
  // point and many targets; within one Update the answer is the same.
  if (memo_.self != self || memo_.origin.x != origin.x || memo_.origin.y != origin.y) {
    memo_.self = self;
    memo_.origin = origin;
    memo_.seen.clear();
  }
  for (const auto& [id, visible] : memo_.seen)
    if (id == target_index) return visible;
  const bool use_near = NearIsFor(near_, origin, self);
  const Vec2 heading = index_.HeadingOf(target_index);
  const bool visible = SightRule(origin, target, &heading, [&](Vec2 to) {
    return use_near ? index_.OccludedNear(near_, to, target_index)
                    : index_.Occluded(origin, to, self, target_index);
  });
  memo_.seen.emplace_back(target_index, visible);
  return visible;
}

void SensorSystem::RunBumper(int robot, DeviceState&, DeviceReading& out,
                             const std::vector<BodyState>& bodies,
                             const std::vector<Contact>& contacts) {
  const int self = robot_body_[robot];
  const BodyState& me = bodies[self];
  const Vec2 half = HalfExtents(me.shape);
  BumperReading& b = out.bumper;
  b.contact = b.front = b.back = b.left = b.right = false;
  b.contacts.clear();
  for (int k : contacts_of_robot_[robot]) {
    const Contact& c = contacts[k];
    BumpContact bc;
    bc.body = c.body_a == self ? c.body_b : c.body_a;
    bc.point = ToBody(me.pose, c.point);
    bc.side = SideOf(bc.point, half);
    b.contact = true;
    switch (bc.side) {
      case BumpSide::kFront: b.front = true; break;
      case BumpSide::kBack: b.back = true; break;
      case BumpSide::kLeft: b.left = true; break;
      case BumpSide::kRight: b.right = true; break;
    }
    b.contacts.push_back(bc);
  }
}

void SensorSystem::QueryFieldOfView(const DeviceState& dev, Vec2 origin, Vec2 axis) {
  // A field of view of at most 180 degrees lies in the half-plane ahead, so
  // bodies behind the sensor are not even candidates. Gathered with a half
  // plane, the bodies around the origin hold the candidates only of a sensor
  // looking along its axis.
  const bool plane_fits = near_.slack == std::numeric_limits<double>::infinity() ||
                          (dev.fov <= M_PI && near_.axis.x == axis.x && near_.axis.y == axis.y);
  if (near_.radius >= dev.range && near_.origin.x == origin.x && near_.origin.y == origin.y &&
      plane_fits) {
    // Every body whose centre is within range is among the gathered ones
    // (its lower bound is at most its centre's distance); the sensing robot
    // is left out there, as its callers skip it anyway. The same tests as
    // the centre grid's, in ascending body order like its answer.
    // The cosine test of BeforeFieldOfView is made here too, on the same bits,
    // so that a narrow camera sorts and visits only its few candidates.
    candidates_.clear();
    const double r2 = dev.range * dev.range;
    // Within the half plane ahead (fov <= 180 degrees) a margin of at most
    // zero rejects nothing, and the square root is saved.
    const bool narrow =
        dev.fov < 2 * M_PI && !(dev.fov <= M_PI && dev.fov_cos_margin <= 0);
    for (const NearBodies::Item& it : near_.items) {
      // In order of near, a lower bound on the centre's distance too: the
      // rest are out of range.
      if (it.near > dev.range) break;
      const Vec2 d = Vec2{it.x, it.y} - origin;
      const double d2 = Dot(d, d);
      if (!(d2 <= r2) || (dev.fov <= M_PI && !(Dot(axis, d) >= 0))) continue;
      if (narrow && Dot(axis, d) < std::sqrt(d2) * dev.fov_cos_margin) continue;
      candidates_.push_back(it.id);
    }
    std::sort(candidates_.begin(), candidates_.end());
    return;
  }
  if (dev.fov <= M_PI) {
    index_.QueryCentresAhead(origin, dev.range, axis, &candidates_);
  } else {
    index_.QueryCentres(origin, dev.range, &candidates_);
  }
}

void SensorSystem::PrefetchCandidates(const std::vector<BodyState>& bodies) const {
  // Each candidate's state is read next, in no order over a large body list
  // (at 10,000 robots nearly always a cache miss, several lines each):
  // asked for together, the misses overlap.
  for (int id : candidates_) {
    const char* p = reinterpret_cast<const char*>(&bodies[static_cast<std::size_t>(id)]);
    for (std::size_t at = 0; at < sizeof(BodyState); at += 64) __builtin_prefetch(p + at);
  }
}

void SensorSystem::PrefetchDueDevices(int robot, double time) const {
  // A robot's device states and readings live in their own heap blocks:
  // while one robot senses, the next one's due devices are fetched.
  const RobotState& rs = robots_[static_cast<std::size_t>(robot)];
  const Slot* slots = slots_.data() + slot_begin_[static_cast<std::size_t>(robot)];
  for (std::size_t i = 0; i < rs.devices.size(); ++i) {
    if (!slots[i].enabled || (!slots[i].every_update && time < slots[i].due)) continue;
    const char* state = reinterpret_cast<const char*>(&rs.devices[i]);
    const char* reading = reinterpret_cast<const char*>(&rs.readings.devices[i]);
    for (std::size_t at = 0; at < 192; at += 64) __builtin_prefetch(state + at);
    for (std::size_t at = 0; at < sizeof(DeviceReading); at += 64) __builtin_prefetch(reading + at);
  }
}

void SensorSystem::RunFiducial(int robot, DeviceState& dev, DeviceReading& out,
                               const std::vector<BodyState>& bodies) {
  const int self = robot_body_[robot];
  const Pose2 sp = SensorPose(bodies[self], dev.def);
  const Vec2 o{sp.x, sp.y}, axis = CosSin(sp.theta);
  out.fiducial.detections.clear();
  EnsureNear(index_, o, axis, self, PlanGather(robots_[robot].gather_needs, index_.MaxSmallBound()),
             &near_);
  QueryFieldOfView(dev, o, axis);
  PrefetchCandidates(bodies);
  for (int id : candidates_) {
    if (id == self) continue;
    const BodyState& t = bodies[id];
    if (t.fiducial_id < 0) continue;
    const Vec2 delta = Vec2{t.pose.x, t.pose.y} - o;
    const double d2 = Dot(delta, delta);
    if (d2 > dev.range * dev.range) continue;
    const double d = std::sqrt(d2);
    const Vec2 local{Dot(axis, delta), Cross(axis, delta)};
    if (!BeforeFieldOfView(local, d, dev.fov, dev.fov_cos_margin)) continue;
    // The line of sight before the bearing's atan2: many candidates are hidden.
    if (!Sees(o, self, t, id)) continue;
    double bearing;
    if (!InFieldOfView(local, dev.fov, &bearing)) continue;
    FiducialDetection det;
    det.fiducial_id = t.fiducial_id;
    det.body = id;
    det.range = std::max(0.0, dev.rng.Normal(d, dev.noise_range));
    det.bearing = WrapNear(dev.rng.Normal(bearing, dev.noise_bearing));
    det.heading = WrapNear(dev.rng.Normal(WrapNear(t.pose.theta - sp.theta), dev.noise_heading));
    det.quality = FiducialQuality(d, bearing, dev.range, dev.fov, dev.quality_a, dev.quality_b);
    out.fiducial.detections.push_back(det);
  }
}

void SensorSystem::RunCamera(int robot, DeviceState& dev, DeviceReading& out,
                             const std::vector<BodyState>& bodies) {
  if (dev.rendered) return RunRenderedCamera(robot, dev, out, bodies);
  const int self = robot_body_[robot];
  const Pose2 sp = SensorPose(bodies[self], dev.def);
  const Vec2 o{sp.x, sp.y}, axis = CosSin(sp.theta);
  out.camera.blobs.clear();
  EnsureNear(index_, o, axis, self, PlanGather(robots_[robot].gather_needs, index_.MaxSmallBound()),
             &near_);
  QueryFieldOfView(dev, o, axis);
  PrefetchCandidates(bodies);
  for (int id : candidates_) {
    if (id == self) continue;
    const BodyState& t = bodies[id];
    const std::string* color_name = nullptr;
    if (t.kind == BodyKind::kObject && t.index >= 0 &&
        t.index < static_cast<int>(object_color_names_.size()) &&
        !object_color_names_[t.index].empty())
      color_name = &object_color_names_[t.index];
    if (color_name == nullptr && t.fiducial_id < 0) continue;
    const Vec2 delta = Vec2{t.pose.x, t.pose.y} - o;
    const double d2 = Dot(delta, delta);
    if (d2 > dev.range * dev.range) continue;
    const Vec2 local{Dot(axis, delta), Cross(axis, delta)};
    if (!BeforeFieldOfView(local, std::sqrt(d2), dev.fov, dev.fov_cos_margin)) continue;
    if (!Sees(o, self, t, id)) continue;
    double bearing;
    if (!InFieldOfView(local, dev.fov, &bearing)) continue;
    Vec2 left, right;
    double width;
    const Vec2 heading = index_.HeadingOf(id);
    SilhouetteExtremes(o, t, &left, &right, &width, &heading);
    CameraBlob blob;
    blob.body = id;
    if (color_name != nullptr) blob.color_name = *color_name;
    blob.color = t.color;
    blob.fiducial_id = t.fiducial_id;
    blob.bearing = WrapNear(dev.rng.Normal(bearing, dev.noise_bearing));
    blob.distance = std::max(0.0, dev.rng.Normal(std::sqrt(d2), dev.noise_range));
    blob.angular_width = width;
    blob.width_px = width / dev.fov * dev.resolution_x;
    out.camera.blobs.push_back(std::move(blob));
  }
}

void SensorSystem::RunRanges(int robot, DeviceState& dev, DeviceReading& out,
                             const std::vector<BodyState>& bodies) {
  const int self = robot_body_[robot];
  const Pose2 sp = SensorPose(bodies[self], dev.def);
  const Vec2 o{sp.x, sp.y};
  RangeScan& scan = out.scan;
  scan.max_range = dev.range;
  scan.bearings.clear();
  scan.ranges.clear();
  scan.hit_body.clear();
  const Vec2 heading = CosSin(sp.theta);
  const double ca = heading.x, sa = heading.y;
  EnsureNear(index_, o, {ca, sa}, self,
             PlanGather(robots_[robot].gather_needs, index_.MaxSmallBound()), &near_);
  const int per_beam = dev.kind == DeviceKind::kLaser ? 1 : dev.rays;
  // All rays at once: each nearby body is tested against the rays it spans.
  index_.FanFirstHits(near_, {ca, sa}, dev.ray_dirs, dev.range, &fan_);
  for (std::size_t i = 0; i < dev.beam_bearings.size(); ++i) {
    // Sonar: the nearest echo over the rays of the transducer's cone.
    RayHit best;
    best.distance = dev.range;
    for (int j = 0; j < per_beam; ++j) {
      const RayHit hit = fan_.hits[i * per_beam + j];
      if (hit.body >= 0 && (best.body < 0 || hit.distance < best.distance)) best = hit;
    }
    scan.bearings.push_back(dev.beam_bearings[i]);
    scan.hit_body.push_back(best.body);
    scan.ranges.push_back(best.body < 0 ? dev.range
                                        : std::clamp(dev.rng.Normal(best.distance, dev.noise_range),
                                                     0.0, dev.range));
  }
}

void SensorSystem::RunGps(int robot, DeviceState& dev, DeviceReading& out,
                          const std::vector<BodyState>& bodies) {
  const Pose2& p = bodies[robot_body_[robot]].pose;
  out.pose.pose.x = dev.rng.Normal(p.x, dev.noise_xy);
  out.pose.pose.y = dev.rng.Normal(p.y, dev.noise_xy);
  out.pose.pose.theta = WrapAngle(dev.rng.Normal(p.theta, dev.noise_theta));
}

void SensorSystem::IntegrateOdometry(int robot, DeviceState& dev,
                                     const std::vector<BodyState>& bodies, double dt) {
  const BodyState& b = bodies[robot_body_[robot]];
  if (!dev.odom_started) {
    // Odometry starts from the true pose at its first update: the robot knows
    // where it was put down, then only its wheels.
    dev.odom = b.pose;
    dev.odom_started = true;
    return;
  }
  if (!(dt > 0)) return;
  // The body's velocity after a step is the one the integrator applied over
  // that step, so it is used for the interval that ends now. A differential
  // drive measures forward and angular speed; lateral slip goes unseen.
  const double v_true = Dot(b.velocity, {std::cos(b.pose.theta), std::sin(b.pose.theta)});
  const double v = v_true * (1.0 + dev.rng.Normal(0, dev.noise_v));
  const double w = b.angular_velocity * (1.0 + dev.rng.Normal(0, dev.noise_w));
  Pose2& p = dev.odom;
  const double dth = w * dt;
  if (std::fabs(dth) < 1e-9) {
    p.x += v * dt * std::cos(p.theta + 0.5 * dth);
    p.y += v * dt * std::sin(p.theta + 0.5 * dth);
  } else {
    // Exact integration of a constant-curvature arc.
    p.x += v / w * (std::sin(p.theta + dth) - std::sin(p.theta));
    p.y -= v / w * (std::cos(p.theta + dth) - std::cos(p.theta));
  }
  p.theta = WrapAngle(p.theta + dth);
}

void SensorSystem::Update(double time, const std::vector<BodyState>& bodies,
                          const std::vector<Contact>& contacts) {
  MapBodies(bodies);
  const double dt = has_time_ ? time - last_time_ : 0.0;
  for (auto& list : contacts_of_robot_) list.clear();
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    const Contact& c = contacts[k];
    const int n = static_cast<int>(bodies.size());
    const int ra = c.body_a >= 0 && c.body_a < n ? body_robot_[c.body_a] : -1;
    const int rb = c.body_b >= 0 && c.body_b < n ? body_robot_[c.body_b] : -1;
    if (ra >= 0) contacts_of_robot_[ra].push_back(static_cast<int>(k));
    if (rb >= 0 && rb != ra) contacts_of_robot_[rb].push_back(static_cast<int>(k));
  }
  bool index_built = false;
  memo_.self = -1;  // bodies moved: no visibility carries over between updates
  near_.radius = -1;
  for (int r = 0; r < RobotCount(); ++r) {
    RobotState& rs = robots_[r];
    if (r + 1 < RobotCount()) PrefetchDueDevices(r + 1, time);
    robot_positions_[r] = {bodies[robot_body_[r]].pose.x, bodies[robot_body_[r]].pose.y};
    Slot* slots = slots_.data() + slot_begin_[static_cast<std::size_t>(r)];
    for (std::size_t i = 0; i < rs.devices.size(); ++i) {
      // Decided on the packed slot, so a device that is not due costs no
      // visit to its (large) state and reading.
      Slot& slot = slots[i];
      if (!slot.enabled || (!slot.every_update && time < slot.due)) continue;
      DeviceState& dev = rs.devices[i];
      DeviceReading& out = rs.readings.devices[i];
      if (!HasReading(dev.kind)) {
        // Pure resources: present and working while enabled.
        out.valid = true;
        out.stamp = time;
        continue;
      }
      if (dev.kind == DeviceKind::kOdometry) IntegrateOdometry(r, dev, bodies, dt);
      if (dev.kind != DeviceKind::kBumper) {
        if (time < slot.due) continue;
        const double since_phase = dev.phase == 0 ? time : time - dev.phase;
        dev.next_k =
            std::max(dev.next_k,
                     static_cast<std::int64_t>(std::floor(since_phase * dev.rate + kDueSlack))) +
            1;
        slot.due = DueTime(dev);
      }
      if (UsesIndex(dev.kind) && !index_built) {
        index_.Build(bodies);
        index_built = true;
      }
      switch (dev.kind) {
        case DeviceKind::kBumper: RunBumper(r, dev, out, bodies, contacts); break;
        case DeviceKind::kFiducial: RunFiducial(r, dev, out, bodies); break;
        case DeviceKind::kCamera: RunCamera(r, dev, out, bodies); break;
        case DeviceKind::kLaser:
        case DeviceKind::kSonar: RunRanges(r, dev, out, bodies); break;
        case DeviceKind::kGps: RunGps(r, dev, out, bodies); break;
        case DeviceKind::kOdometry: out.pose.pose = dev.odom; break;
        default: break;
      }
      out.valid = true;
      out.stamp = time;
      ++out.updates;
      ++device_updates_;
    }
  }
  last_time_ = time;
  has_time_ = true;
}

}  // namespace coalesce::sim
