#include "sim/sensor_bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <string>
#include <vector>

#include "sim/rng.h"
#include "sim/sensor_scene.h"
#include "sim/sensors.h"

namespace coalesce::sim {

namespace {

void HashBytes(std::uint64_t& h, const void* data, std::size_t n) {
  const unsigned char* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ull;
  }
}
void HashDouble(std::uint64_t& h, double v) { HashBytes(h, &v, sizeof v); }
void HashInt(std::uint64_t& h, std::int64_t v) { HashBytes(h, &v, sizeof v); }

// Every field of a reading, for SensorBenchResult::full_checksum.
void HashReading(std::uint64_t& h, const DeviceReading& d) {
  HashInt(h, static_cast<int>(d.kind));
  HashInt(h, d.updates);
  const BumperReading& b = d.bumper;
  HashInt(h, b.contact + 2 * b.front + 4 * b.back + 8 * b.left + 16 * b.right);
  for (const BumpContact& c : b.contacts) {
    HashInt(h, c.body);
    HashDouble(h, c.point.x);
    HashDouble(h, c.point.y);
    HashInt(h, static_cast<int>(c.side));
  }
  for (const FiducialDetection& f : d.fiducial.detections) {
    HashInt(h, f.fiducial_id);
    HashInt(h, f.body);
    for (double v : {f.range, f.bearing, f.heading, f.quality}) HashDouble(h, v);
  }
  for (const CameraBlob& c : d.camera.blobs) {
    HashInt(h, c.body);
    HashBytes(h, c.color_name.data(), c.color_name.size());
    HashInt(h, c.color.r * 65536 + c.color.g * 256 + c.color.b);
    HashInt(h, c.fiducial_id);
    for (double v : {c.bearing, c.distance, c.angular_width, c.width_px}) HashDouble(h, v);
  }
  HashDouble(h, d.scan.max_range);
  for (double v : d.scan.bearings) HashDouble(h, v);
  for (double v : d.scan.ranges) HashDouble(h, v);
  for (int v : d.scan.hit_body) HashInt(h, v);
  for (double v : {d.pose.pose.x, d.pose.pose.y, d.pose.pose.theta}) HashDouble(h, v);
}

// The per-tick figures of SensorBenchResult from each tick's device updates
// and CPU time.
void SummariseTicks(const std::vector<std::int64_t>& updates, const std::vector<double>& cpu,
                    SensorBenchResult* result) {
  if (updates.empty()) return;
  result->min_tick_updates = *std::min_element(updates.begin(), updates.end());
  result->max_tick_updates = *std::max_element(updates.begin(), updates.end());
  double busy = 0, other = 0;
  int busy_n = 0, other_n = 0;
  for (std::size_t t = 0; t < updates.size(); ++t) {
    if (updates[t] == result->max_tick_updates) {
      busy += cpu[t];
      ++busy_n;
    } else {
      other += cpu[t];
      ++other_n;
    }
  }
  result->cpu_seconds_per_busy_tick = busy / busy_n;
  result->cpu_seconds_per_other_tick = other_n > 0 ? other / other_n : 0;
}

}  // namespace

WorldDef MakeSensorBenchWorld(const SensorBenchOptions& options) {
  const int robots = options.robots;
  const std::uint64_t seed = options.seed;
  const double sensor_hz = options.sensor_hz;
  WorldDef def;
  def.name = "sensor_bench";
  const double pitch = 2.0;
  const int extra = robots / 10;
  const int cells_needed = robots + 2 * extra;
  const int side = std::max(1, static_cast<int>(std::ceil(std::sqrt(cells_needed))));
  def.arena.width = def.arena.height = side * pitch;

  RobotTypeDef type;
  type.name = "bench";
  if (options.robot_radius > 0) {
    type.shape.kind = ShapeKind::kCircle;
    type.shape.radius = options.robot_radius;
  } else {
    type.shape.kind = ShapeKind::kBox;
    type.shape.half_extents = {0.225, 0.19};
  }
  type.wheel_base = options.wheel_base;
  type.max_wheel_speed = options.max_wheel_speed;
  auto device = [&](const std::string& kind, std::map<std::string, double> attrs) {
    DeviceDef d;
    d.kind = kind;
    d.attributes = std::move(attrs);
    type.devices.push_back(d);
  };
  if (options.bumper) device("bumper", {});
  if (options.fiducial) device("fiducial", {{"fov", 180}, {"range", 4}, {"rate", sensor_hz}});
  if (options.camera) device("camera", {{"fov", 60}, {"range", 6}, {"rate", sensor_hz}});
  if (options.laser)
    device("laser", {{"fov", options.laser_fov},
                     {"range", options.laser_range},
                     {"beams", static_cast<double>(options.laser_beams)},
                     {"rate", sensor_hz}});
  def.robot_types[type.name] = type;

  // Shuffle the lattice cells (Fisher-Yates on our own stream); a body within
  // 0.5 m of its cell centre and under 0.35 m in radius cannot touch another.
  Rng rng = DeriveStream(seed, "sensor_bench/layout");
  std::vector<int> cells(side * side);
  for (int i = 0; i < side * side; ++i) cells[i] = i;
  for (int i = side * side - 1; i > 0; --i) {
    const int j = static_cast<int>(rng.NextU64() % static_cast<std::uint64_t>(i + 1));
    std::swap(cells[i], cells[j]);
  }
  auto place = [&](int k) {
    const int c = cells[k];
    return Pose2{(c % side + 0.5) * pitch + rng.Uniform(-0.5, 0.5),
                 (c / side + 0.5) * pitch + rng.Uniform(-0.5, 0.5), rng.Uniform(-M_PI, M_PI)};
  };
  int k = 0;
  for (int i = 0; i < robots; ++i) {
    RobotDef r;
    r.id = "r" + std::to_string(i);
    r.type = type.name;
    r.pose = place(k++);
    def.robots.push_back(r);
  }
  for (int i = 0; i < extra; ++i) {
    ObstacleDef o;
    o.id = "obstacle" + std::to_string(i);
    o.shape.kind = ShapeKind::kBox;
    o.shape.half_extents = {0.3, 0.15};
    o.pose = place(k++);
    def.obstacles.push_back(o);
  }
  for (int i = 0; i < extra; ++i) {
    ObjectDef o;
    o.id = "puck" + std::to_string(i);
    o.kind = "puck";
    o.shape.kind = ShapeKind::kCircle;
    o.shape.radius = 0.1;
    o.pose = place(k++);
    o.color_name = "red";
    def.objects.push_back(o);
  }
  return def;
}

SensorBenchOptions ArgosLikeBenchOptions(int robots) {
  SensorBenchOptions o;
  o.robots = robots;
  o.bumper = o.fiducial = o.camera = false;
  o.laser = true;
  o.laser_beams = 24;
  o.laser_range = 0.1;
  o.laser_fov = 360;
  o.robot_radius = 0.085;
  o.wheel_base = 0.14;
  o.max_wheel_speed = 0.3;
  return o;
}

SensorBenchResult RunSensorBench(const SensorBenchOptions& options) {
  const WorldDef def = MakeSensorBenchWorld(options);
  std::vector<BodyState> bodies = BodiesFromDef(def);
  SensorOptions sensor_options;
  sensor_options.brute_force = options.brute_force;
  sensor_options.cell_size = options.cell_size;
  sensor_options.phase_groups = options.phase_groups;
  SensorSystem sensors(def, options.seed, sensor_options);

  // Each robot drives forward at 0.3 m/s on its own constant turn rate and
  // turns back when it leaves the arena; poses change every tick, so the
  // grid is rebuilt on every sensing tick as it would be in a run.
  Rng motion = DeriveStream(options.seed, "sensor_bench/motion");
  const int first_robot = static_cast<int>(bodies.size()) - options.robots;
  for (int i = first_robot; i < static_cast<int>(bodies.size()); ++i)
    bodies[i].angular_velocity = motion.Uniform(-0.5, 0.5);
  const std::vector<Contact> contacts;
  const double dt = 1.0 / options.tick_hz;
  const int ticks = static_cast<int>(std::lround(options.seconds * options.tick_hz));

  SensorBenchResult result;
  result.robots = options.robots;
  result.bodies = static_cast<int>(bodies.size());
  result.ticks = ticks;
  std::uint64_t h = 0xcbf29ce484222325ull, full = h;
  double wall = 0, cpu = 0;
  std::vector<std::int64_t> tick_updates;
  std::vector<double> tick_cpu_seconds;
  for (int t = 0; t < ticks; ++t) {
    const double time = t * dt;
    if (t > 0) {
      for (int i = first_robot; i < static_cast<int>(bodies.size()); ++i) {
        BodyState& b = bodies[i];
        b.pose.theta = WrapAngle(b.pose.theta + b.angular_velocity * dt);
        b.velocity = {0.3 * std::cos(b.pose.theta), 0.3 * std::sin(b.pose.theta)};
        b.pose.x += b.velocity.x * dt;
        b.pose.y += b.velocity.y * dt;
        if (b.pose.x < 0.3 || b.pose.x > def.arena.width - 0.3 || b.pose.y < 0.3 ||
            b.pose.y > def.arena.height - 0.3)
          b.pose.theta = WrapAngle(b.pose.theta + M_PI);
      }
    }
    const std::clock_t cpu_start = std::clock();
    const auto start = std::chrono::steady_clock::now();
    sensors.Update(time, bodies, contacts);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double tick_cpu = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    cpu += tick_cpu;
    result.cpu_seconds_max_tick = std::max(result.cpu_seconds_max_tick, tick_cpu);
    tick_cpu_seconds.push_back(tick_cpu);
    tick_updates.push_back(sensors.DeviceUpdates() - result.device_updates);
    result.device_updates = sensors.DeviceUpdates();
    for (int r = 0; r < sensors.RobotCount(); ++r) {
      for (const DeviceReading& d : sensors.Readings(r).devices) {
        if (!d.valid || d.stamp != time) continue;
        HashReading(full, d);
        result.detections += static_cast<std::int64_t>(d.fiducial.detections.size() +
                                                       d.camera.blobs.size());
        for (const FiducialDetection& f : d.fiducial.detections) {
          HashBytes(h, &f.body, sizeof f.body);
          HashDouble(h, f.range);
        }
        for (const CameraBlob& c : d.camera.blobs) {
          HashBytes(h, &c.body, sizeof c.body);
          HashDouble(h, c.distance);
        }
        for (double v : d.scan.ranges) HashDouble(h, v);
      }
    }
  }
  SummariseTicks(tick_updates, tick_cpu_seconds, &result);
  result.wall_seconds = wall;
  result.seconds_per_tick = ticks > 0 ? wall / ticks : 0;
  result.cpu_seconds = cpu;
  result.cpu_seconds_per_tick = ticks > 0 ? cpu / ticks : 0;
  result.checksum = h;
  result.full_checksum = full;
  return result;
}

SensorBenchComparison CompareSensorBench(const SensorBenchOptions& options) {
  SensorBenchOptions o = options;
  SensorBenchComparison c;
  o.brute_force = false;
  c.grid = RunSensorBench(o);
  o.brute_force = true;
  c.brute_force = RunSensorBench(o);
  c.speedup = c.grid.cpu_seconds > 0 ? c.brute_force.cpu_seconds / c.grid.cpu_seconds : 0;
  c.same_readings = c.grid.checksum == c.brute_force.checksum;
  return c;
}

}  // namespace coalesce::sim
