// Micro-benchmark of the sensor models, called by `coalesce bench sim`: N
// robots with bumper, fiducial, camera and a 16-beam laser, all at 10 Hz, in
// a random non-overlapping layout, moved kinematically (no physics) at 60 Hz
// ticks. Wall-clock and CPU time are measured here and nowhere else in sim/.
#ifndef COALESCE_SIM_SENSOR_BENCH_H_
#define COALESCE_SIM_SENSOR_BENCH_H_

#include <cstdint>

#include "sim/world_def.h"

namespace coalesce::sim {

struct SensorBenchOptions {
  int robots = 100;
  double seconds = 1.0;      // simulated time to run
  double tick_hz = 60;       // Update calls per simulated second
  double sensor_hz = 10;     // rate of the fiducial, camera and laser
  std::uint64_t seed = 1;
  bool brute_force = false;  // test every body on every ray instead of the grid
  double cell_size = 2.0;    // m, grid pitch
  int phase_groups = 1;      // SensorOptions::phase_groups (6: staggered over 60 Hz ticks)
  // Which sensors the robots carry; to see what each costs.
  bool bumper = true;
  bool fiducial = true;
  bool camera = true;
  bool laser = true;
  // The laser's beams, range [m] and field of view [deg].
  int laser_beams = 16;
  double laser_range = 8;
  double laser_fov = 180;
  // > 0: the robots are discs of this radius [m] (with `wheel_base` [m] and
  // `max_wheel_speed` [m/s]) instead of the default 0.45 x 0.38 m box; for
  // the ARGoS-like row (foot-bot: 0.085 m, 0.14 m, 0.3 m/s).
  double robot_radius = 0;
  double wheel_base = 0.33;
  double max_wheel_speed = 0.7;
};

// The ARGoS-like comparison of `coalesce bench sim`: foot-bot-like robots
// (discs of 17 cm diameter, 0.14 m wheel base) with proximity sensing only,
// a 360-degree ring of 24 rays of 10 cm at 10 Hz as ARGoS's foot-bot
// proximity sensor, and no bumper, fiducial or camera.
SensorBenchOptions ArgosLikeBenchOptions(int robots);

struct SensorBenchResult {
  int robots = 0;
  int bodies = 0;                 // walls + obstacles + pucks + robots
  int ticks = 0;
  std::int64_t device_updates = 0;
  std::int64_t detections = 0;    // fiducial + camera detections, summed over the run
  double wall_seconds = 0;        // total wall time of the Update calls
  double seconds_per_tick = 0;    // wall_seconds / ticks
  double cpu_seconds = 0;         // process CPU time of the Update calls (steadier on a
  double cpu_seconds_per_tick = 0;  // loaded machine than wall time)
  double cpu_seconds_max_tick = 0;  // the costliest tick's CPU time
  std::uint64_t checksum = 0;     // hash of every reading: equal for grid and brute force
  // Hash of every field of every reading produced (bumper, fiducial, camera,
  // scans, poses): what a change that must not alter readings leaves equal.
  std::uint64_t full_checksum = 0;
  // Device updates run by one tick, the fewest and the most over the ticks
  // (phase staggering evens them out), and the mean CPU time of the ticks
  // that ran the most and of the others.
  std::int64_t min_tick_updates = 0;
  std::int64_t max_tick_updates = 0;
  double cpu_seconds_per_busy_tick = 0;
  double cpu_seconds_per_other_tick = 0;
};

// The benchmark world: a square arena of about 4 m^2 per robot, robots on a
// jittered 2 m lattice with random headings, robots / 10 box obstacles and
// robots / 10 coloured pucks on free lattice cells.
// `options` selects sensor_hz and the sensors carried; robots and seed are
// taken from it too.
WorldDef MakeSensorBenchWorld(const SensorBenchOptions& options);

SensorBenchResult RunSensorBench(const SensorBenchOptions& options);

// The same scene run with the grid and with brute force (options.brute_force
// is ignored), for `coalesce bench sim` to print the gain.
struct SensorBenchComparison {
  SensorBenchResult grid;
  SensorBenchResult brute_force;
  double speedup = 0;           // brute_force.cpu_seconds / grid.cpu_seconds
  bool same_readings = false;   // checksums equal: the grid changes nothing but time
};
SensorBenchComparison CompareSensorBench(const SensorBenchOptions& options);

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_SENSOR_BENCH_H_
