// `coalesce bench sim`: simulation throughput with and without sensors
// against bare Box2D stepping the same bodies in the same run, the sensor
// system alone (grid versus brute force), and the cost of a rendered frame.
#include <box2d/box2d.h>
#include <malloc.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "behaviors/wander.h"
#include "sim/box2d_world.h"
#include "sim/mujoco_world.h"
#include "sim/render_bench.h"
#include "sim/rng.h"
#include "sim/sensor_bench.h"
#include "sim/sensors.h"
#include "sim/world.h"
#include "sim/world_factory.h"
#include "tools/cli/app.h"
#include "tools/cli/bench_util.h"

namespace coalesce::cli {
namespace {

struct Clock {
  using time_point = double;
  static double now() { return ThreadCpuSeconds(); }
};

double Seconds(double a, double b) { return b - a; }

b2PolygonShape BoxOf(const sim::Shape& s) {
  b2PolygonShape p;
  if (s.kind == sim::ShapeKind::kPolygon) {
    std::vector<b2Vec2> v;
    for (const sim::Vec2& q : s.vertices) v.emplace_back(static_cast<float>(q.x), static_cast<float>(q.y));
    p.Set(v.data(), static_cast<int>(v.size()));
  } else {
    p.SetAsBox(static_cast<float>(s.half_extents.x), static_cast<float>(s.half_extents.y));
  }
  return p;
}

void AddShape(b2Body* body, const sim::Shape& s, float density) {
  b2FixtureDef fd;
  fd.density = density;
  fd.friction = static_cast<float>(sim::Box2dWorld::kContactFriction);
  b2CircleShape circle;
  b2PolygonShape poly;
  if (s.kind == sim::ShapeKind::kCircle) {
    circle.m_radius = static_cast<float>(s.radius);
    fd.shape = &circle;
  } else {
    poly = BoxOf(s);
    fd.shape = &poly;
  }
  body->CreateFixture(&fd);
}

// The wheel commands [m/s] of every robot at every step, row by step, from
// the wander controllers driving blind (no readings): a function of the seed
// and the simulated time only, so the bare Box2D loop and Coalesce's loop
// without sensors replay the same commands, and neither pays for the
// controllers inside its timing.
std::vector<behaviors::WheelCommand> BlindCommands(const sim::WorldDef& def, std::int64_t steps) {
  std::vector<behaviors::WanderController> controllers;
  for (const sim::RobotDef& r : def.robots) {
    controllers.emplace_back(behaviors::WanderParams{}, sim::DeriveStream(7, r.id + "/wander"));
  }
  const sim::RobotReadings blind;
  std::vector<behaviors::WheelCommand> table;
  table.reserve(static_cast<std::size_t>(steps) * controllers.size());
  for (std::int64_t i = 0; i < steps; ++i) {
    const double t = static_cast<double>(i) * def.physics.time_step;  // as World::Time()
    for (behaviors::WanderController& c : controllers) table.push_back(c.Update(t, blind));
  }
  return table;
}

// Bare Box2D: the same walls, obstacles, pucks and robot bodies with the same
// contact friction, each movable body held by a friction joint to the ground,
// the same time step and iterations, and the robots following the same
// wheel commands (`commands`, from BlindCommands) by setting their velocity:
// forward (l + r) / 2 along the heading and yaw rate (r - l) / wheel_base.
// That is what any Box2D program driving these robots pays at least; since
// the robots go where Coalesce's go, both worlds meet the walls, pucks and
// each other alike. Coalesce holds each driving robot by its no-slip joint
// instead of a friction joint, so both solve one joint per movable body. The
// baseline keeps Box2D's default of letting resting bodies sleep (Coalesce
// steps every body), which if anything makes it faster than Coalesce could
// be.
double BareBox2dSeconds(const sim::WorldDef& def, std::int64_t steps,
                        const std::vector<behaviors::WheelCommand>& commands) {
  b2World world(b2Vec2(0, 0));
  b2BodyDef ground_def;
  b2Body* ground = world.CreateBody(&ground_def);
  const float w = static_cast<float>(def.arena.width), h = static_cast<float>(def.arena.height);
  const float t = static_cast<float>(def.arena.wall_thickness);
  // The walls Box2dWorld builds, in its order (south, east, north, west) and
  // with its lengths. The order matters: Box2D's broad-phase tree is built by
  // inserting proxies one by one, and the four arena-long walls inserted
  // first shape its top. At 10,000 robots this baseline's earlier order
  // (south, north, west, east, the side walls spanning the corners) gave a
  // tree of half the node area (b2World::GetTreeQuality 546 against 1059)
  // and 2.1x real time against 1.4x with Coalesce's order: most of the
  // "overhead" of 1.70x was this baseline stepping a luckier tree, not a
  // cost of Coalesce (with the same walls both spend the same time in
  // Box2D). Coalesce cannot take the other order without changing
  // trajectories: the tree's shape orders the pairs found in one step, and
  // so the contacts in the solver.
  const float walls[4][4] = {{w / 2, -t / 2, w / 2 + t, t / 2}, {w + t / 2, h / 2, t / 2, h / 2},
                             {w / 2, h + t / 2, w / 2 + t, t / 2}, {-t / 2, h / 2, t / 2, h / 2}};
  // Each wall its own static body, as in Coalesce: fixtures on the ground
  // body would never touch a robot, since bodies joined by a joint (the
  // friction joints) do not collide.
  for (const auto& wall : walls) {
    b2BodyDef wall_def;
    wall_def.position.Set(wall[0], wall[1]);
    b2PolygonShape box;
    box.SetAsBox(wall[2], wall[3]);
    b2FixtureDef fd;
    fd.shape = &box;
    fd.friction = static_cast<float>(sim::Box2dWorld::kContactFriction);
    world.CreateBody(&wall_def)->CreateFixture(&fd);
  }
  auto make = [&](const sim::Shape& shape, const sim::Pose2& pose, b2BodyType type, double mass) {
    b2BodyDef bd;
    bd.type = type;
    bd.position.Set(static_cast<float>(pose.x), static_cast<float>(pose.y));
    bd.angle = static_cast<float>(pose.theta);
    b2Body* b = world.CreateBody(&bd);
    AddShape(b, shape, 1.0f);
    if (type == b2_dynamicBody) {
      b2MassData md;
      b->GetMassData(&md);
      md.mass = static_cast<float>(mass);
      b->SetMassData(&md);
      b2FrictionJointDef fj;
      fj.Initialize(ground, b, b->GetWorldCenter());
      fj.maxForce = static_cast<float>(0.5 * mass * 9.81);
      fj.maxTorque = static_cast<float>(0.1 * mass * 9.81);
      world.CreateJoint(&fj);
    }
    return b;
  };
  for (const sim::ObstacleDef& o : def.obstacles) make(o.shape, o.pose, b2_staticBody, 0);
  for (const sim::ObjectDef& o : def.objects) make(o.shape, o.pose, b2_dynamicBody, o.mass);
  std::vector<b2Body*> robots;
  std::vector<float> wheel_base;
  for (const sim::RobotDef& r : def.robots) {
    const sim::RobotTypeDef& type = def.robot_types.at(r.type);
    robots.push_back(make(type.shape, r.pose, b2_dynamicBody, type.mass));
    wheel_base.push_back(static_cast<float>(type.wheel_base));
  }
  const float dt = static_cast<float>(def.physics.time_step);
  const std::size_t n = robots.size();
  const auto start = Clock::now();
  for (std::int64_t i = 0; i < steps; ++i) {
    const behaviors::WheelCommand* row = commands.data() + static_cast<std::size_t>(i) * n;
    for (std::size_t k = 0; k < n; ++k) {
      b2Body* b = robots[k];
      const float l = static_cast<float>(row[k].left), r = static_cast<float>(row[k].right);
      b->SetLinearVelocity(0.5f * (l + r) * b->GetWorldVector(b2Vec2(1, 0)));
      b->SetAngularVelocity((r - l) / wheel_base[k]);
    }
    world.Step(dt, def.physics.velocity_iterations, def.physics.position_iterations);
  }
  return Seconds(start, Clock::now());
}

// Our Box2D world with wandering robots. With sensors the wander controllers
// read the laser and bumper and run inside the timing, as in a live run;
// without (`commands` non-null) the robots replay the blind commands the bare
// loop replays. Controllers run every `control_every` physics steps (ARGoS
// steps its controllers at 10 Hz over 60 Hz physics), wheel commands holding
// in between.
double CoalesceSeconds(const sim::WorldDef& def, std::int64_t steps, bool sensors_on,
                       const std::vector<behaviors::WheelCommand>* commands,
                       double* sensor_seconds, const behaviors::WanderParams& wander = {},
                       int control_every = 1, const std::string& engine = "box2d") {
  std::unique_ptr<sim::World> world = sim::MakeWorld(engine, def);
  sim::SensorSystem sensors(def, 7);
  std::vector<behaviors::WanderController> controllers;
  for (const sim::RobotDef& r : def.robots) {
    controllers.emplace_back(wander, sim::DeriveStream(7, r.id + "/wander"));
  }
  sim::RobotReadings blind;
  double in_sensors = 0;
  // The split is this thread's CPU time from 1000 robots up, wall time
  // below: reading the CPU clock is a system call (1.5 us here), which twice
  // a step would weigh on a step of 10 robots but not on one of 1000.
  const bool cpu_split = def.robots.size() >= 1000;
  const auto start = Clock::now();
  for (std::int64_t i = 0; i < steps; ++i) {
    const double t = world->Time();
    for (size_t r = 0; r < controllers.size() && i % control_every == 0; ++r) {
      const behaviors::WheelCommand c =
          commands != nullptr
              ? (*commands)[static_cast<std::size_t>(i) * controllers.size() + r]
              : controllers[r].Update(t, sensors_on ? sensors.Readings(static_cast<int>(r)) : blind);
      world->SetWheelSpeeds(static_cast<int>(r), c.left, c.right);
    }
    world->Step();
    if (sensors_on && cpu_split) {
      const double s0 = ThreadCpuSeconds();
      sensors.Update(world->Time(), world->Bodies(), world->Contacts());
      in_sensors += ThreadCpuSeconds() - s0;
    } else if (sensors_on) {
      const auto s0 = std::chrono::steady_clock::now();
      sensors.Update(world->Time(), world->Bodies(), world->Contacts());
      in_sensors += std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
    }
  }
  if (sensor_seconds != nullptr) *sensor_seconds = in_sensors;
  return Seconds(start, Clock::now());
}

// Resident set size of this process [bytes], from /proc/self/statm.
double ResidentBytes() {
  std::ifstream in("/proc/self/statm");
  double pages = 0, resident = 0;
  in >> pages >> resident;
  return resident * static_cast<double>(sysconf(_SC_PAGESIZE));
}

// What one robot costs in memory: the growth of the resident set and of the
// heap in use while Coalesce's world and sensor system for `def` are built,
// stepped once and read once, over the robot count [bytes]. Measured before
// the row's timed runs, whose freed memory the allocator would reuse.
struct MemoryPerRobot {
  double rss = 0;
  double heap = 0;
};
MemoryPerRobot MeasureMemory(const sim::WorldDef& def) {
  const double rss0 = ResidentBytes();
  const double heap0 = static_cast<double>(mallinfo2().uordblks);
  MemoryPerRobot m;
  {
    std::unique_ptr<sim::World> world = sim::MakeBox2dWorld(def);
    sim::SensorSystem sensors(def, 7);
    world->Step();
    sensors.Update(world->Time(), world->Bodies(), world->Contacts());
    const double n = static_cast<double>(std::max<std::size_t>(1, def.robots.size()));
    m.rss = (ResidentBytes() - rss0) / n;
    m.heap = (static_cast<double>(mallinfo2().uordblks) - heap0) / n;
  }
  return m;
}


// Bare MuJoCo: the model MujocoWorld builds (sim::MakeMujocoLayout), stepped
// by mj_step with each robot's drive forces (sim::ApplyMujocoDrive, the
// model's actuation) written before each step, and nothing else: no body
// states copied out, no ground friction laid along the motion (each puck
// keeps the per-axis limits the MJCF starts with), no capacity check inside
// the loop. That is what any program driving these robots in MuJoCo pays.
// Its contact capacity is the first guess doubled until a whole run drops
// no contact (only that run is timed), so it works with as much room as
// MujocoWorld grows to, not more (MuJoCo clears arrays of that size).
double BareMujocoSeconds(const sim::WorldDef& def, std::int64_t steps,
                         const std::vector<behaviors::WheelCommand>& commands) {
  const sim::MujocoLayout layout = sim::MakeMujocoLayout(def);
  mjModel* m = sim::LoadMujocoXml(layout.xml);
  for (;;) {
    mjData* d = mj_makeData(m);
    for (size_t k = 0; k < def.robots.size(); ++k) {
      d->qpos[layout.robot_dof[k] + 2] = def.robots[k].pose.theta;
    }
    for (size_t k = 0; k < def.objects.size(); ++k) {
      d->qpos[layout.object_dof[k] + 2] = def.objects[k].pose.theta;
    }
    mj_forward(m, d);
    const std::size_t n = def.robots.size();
    const auto start = Clock::now();
    for (std::int64_t i = 0; i < steps; ++i) {
      const behaviors::WheelCommand* row = commands.data() + static_cast<std::size_t>(i) * n;
      for (int s = 0; s < layout.substeps; ++s) {
        for (std::size_t k = 0; k < n; ++k) {
          sim::ApplyMujocoDrive(layout.drives[k], row[k].left, row[k].right, d);
        }
        mj_step(m, d);
      }
    }
    const double seconds = Seconds(start, Clock::now());
    const bool dropped = d->warning[mjWARN_CONTACTFULL].number > 0 || d->warning[mjWARN_CNSTRFULL].number > 0;
    mj_deleteData(d);
    if (!dropped) {
      mj_deleteModel(m);
      return seconds;
    }
    m->nconmax *= 2;
    m->njmax *= 2;
    m->nstack *= 2;
  }
}

// `bench sim --engine mujoco`: the throughput table for MuJoCo.
void MujocoTable(const std::vector<int>& sizes, bool quick, int reps, Io& io) {
  char line[512];
  std::snprintf(line, sizeof line, "%6s %8s %4s | %10s %7s | %10s %7s %6s | %10s %7s | %9s\n",
                "robots", "sim s", "sub", "bare st/s", "bare RT", "no-sens", "RT", "ratio",
                "sensors", "RT", "sens ms/st");
  io.out << line;
  for (int n : sizes) {
    const double sim_seconds = quick ? 2 : (n <= 10 ? 20 : n <= 100 ? 10 : 2);
    sim::SensorBenchOptions world_options;
    world_options.robots = n;
    const sim::WorldDef def = sim::MakeSensorBenchWorld(world_options);
    const std::int64_t steps = static_cast<std::int64_t>(sim_seconds / def.physics.time_step);
    const std::vector<behaviors::WheelCommand> commands = BlindCommands(def, steps);
    std::vector<double> bare, plain, full, sens;
    for (int r = 0; r < reps; ++r) {
      bare.push_back(BareMujocoSeconds(def, steps, commands));
      plain.push_back(CoalesceSeconds(def, steps, false, &commands, nullptr, {}, 1, "mujoco"));
      double s = 0;
      full.push_back(CoalesceSeconds(def, steps, true, nullptr, &s, {}, 1, "mujoco"));
      sens.push_back(s);
    }
    const double b = Median(bare), p = Median(plain), f = Median(full), s = Median(sens);
    std::snprintf(line, sizeof line,
                  "%6d %8.0f %4d | %10.0f %6.1fx | %10.0f %6.1fx %5.2fx | %10.0f %6.1fx | %9.3f\n", n,
                  sim_seconds, sim::MakeMujocoLayout(def).substeps, steps / b, sim_seconds / b,
                  steps / p, sim_seconds / p, p / b, steps / f, sim_seconds / f, 1000 * s / steps);
    io.out << line;
  }
  io.out << "\n(sub: MuJoCo steps per 60 Hz step; ratio: CPU time of Coalesce without sensors over "
            "bare MuJoCo;\n RT: simulated over CPU time)\n";
}

constexpr const char* kHelp = R"(usage: coalesce bench sim [--quick] [--reps N] [--robots N] [--seconds S]
                          [--phase bare|no-sensors|sensors] [--engine box2d|mujoco]
       coalesce bench sim --sensor-system [--robots N] [--seconds S] [--reps N]
                          [--phase-groups G]

Prints, for 10, 100, 1000 and 10,000 wandering robots at 60 Hz physics
(20, 20, 10 and 2 simulated seconds), steps per second and the real-time
factor of bare Box2D stepping the same bodies with the same wheel commands
(wander driving blind, computed before the timing), once as Box2D ships
(stock: its step profiler reading the clock per island) and once with that
profiler off as Coalesce runs it, of Coalesce's world replaying those
commands without sensors, and of Coalesce with bumper, fiducial, camera and
a 16-beam laser on every robot at 10 Hz read by live wander controllers;
the memory a robot costs (resident set and heap growth while Coalesce's
world and sensors are built, over the robot count); an ARGoS-like row
(foot-bot-like discs of 17 cm with only a 24-ray 10 cm proximity ring at
10 Hz, controllers at 10 Hz, as ARGoS was measured); the sensor system
alone with its grid and brute force; and the time to draw and encode a
640x480 frame of 100 robots. Medians over --reps runs (default 3; one at
10,000 robots) of this thread's CPU time (the loop is single-threaded; CPU
time is steadier than wall time on a shared machine); rendering in wall
time. Figures for reports; never used by tests.
--robots N runs the throughput table for N robots only and skips the other
sections (for profiling one size); --seconds S sets its simulated time;
--phase runs one of its columns alone (the others print 0), for a profiler.
--engine mujoco prints the throughput table for the MuJoCo backend instead
(bare MuJoCo stepping the same model with the same commands, Coalesce
without and with sensors) and nothing else; --engine box2d is the default.
--sensor-system runs only the sensor system alone (kinematic motion, no
physics) for --robots N (default 10000) over --seconds S (default 1), with
SensorOptions::phase_groups G (default 1), and prints its CPU time per
60 Hz tick, the device updates per tick and the checksums of its readings
(equal before and after a change that must not alter a reading).
)";

// --sensor-system: the sensor system alone, for profiling and for comparing
// two binaries (the checksums).
int SensorSystemTable(int robots, double seconds, int reps, int phase_groups, Io& io) {
  sim::SensorBenchOptions o;
  o.robots = robots;
  o.seconds = seconds;
  o.phase_groups = phase_groups;
  std::vector<double> per_tick, busy, other, worst;
  char line[512];
  for (int r = 0; r < reps; ++r) {
    const sim::SensorBenchResult b = sim::RunSensorBench(o);
    per_tick.push_back(b.cpu_seconds_per_tick);
    busy.push_back(b.cpu_seconds_per_busy_tick);
    other.push_back(b.cpu_seconds_per_other_tick);
    worst.push_back(b.cpu_seconds_max_tick);
    std::snprintf(line, sizeof line,
                  "sensor system, %d robots, %g s, phase groups %d, run %d: %.3f ms/tick CPU "
                  "(ticks with the most updates %.3f, others %.3f, worst %.3f); device updates "
                  "%lld, per tick %lld-%lld; checksum %016llx, full %016llx\n",
                  robots, seconds, phase_groups, r + 1, 1000 * b.cpu_seconds_per_tick,
                  1000 * b.cpu_seconds_per_busy_tick, 1000 * b.cpu_seconds_per_other_tick,
                  1000 * b.cpu_seconds_max_tick, static_cast<long long>(b.device_updates),
                  static_cast<long long>(b.min_tick_updates),
                  static_cast<long long>(b.max_tick_updates),
                  static_cast<unsigned long long>(b.checksum),
                  static_cast<unsigned long long>(b.full_checksum));
    io.out << line;
  }
  std::snprintf(line, sizeof line,
                "median of %d: %.3f ms/tick CPU (most updates %.3f, others %.3f, worst %.3f)\n",
                reps, 1000 * Median(per_tick), 1000 * Median(busy), 1000 * Median(other),
                1000 * Median(worst));
  io.out << line;
  return kExitOk;
}

// The wander parameters of the ARGoS-like row: slower, and avoiding at the
// 10 cm the proximity rays reach.
behaviors::WanderParams ArgosLikeWander() {
  behaviors::WanderParams w;
  w.speed = 0.2;
  w.avoid_distance = 0.08;
  w.turn_speed = 0.1;
  return w;
}

}  // namespace

int BenchSimCommand(const std::vector<std::string>& args, Io& io) {
  int reps = 3;
  int only_robots = 0;
  double only_seconds = 0;
  std::string only_phase;
  bool quick = false;
  bool sensor_system = false;
  int phase_groups = 1;
  std::string engine = "box2d";
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--help" || args[i] == "-h") {
      io.out << kHelp;
      return kExitOk;
    } else if (args[i] == "--quick") {
      quick = true;
    } else if (args[i] == "--sensor-system") {
      sensor_system = true;
    } else if (args[i] == "--phase-groups" && i + 1 < args.size()) {
      phase_groups = std::max(1, std::atoi(args[++i].c_str()));
    } else if (args[i] == "--reps" && i + 1 < args.size()) {
      reps = std::max(1, std::atoi(args[++i].c_str()));
    } else if (args[i] == "--robots" && i + 1 < args.size()) {
      only_robots = std::max(1, std::atoi(args[++i].c_str()));
    } else if (args[i] == "--seconds" && i + 1 < args.size()) {
      only_seconds = std::max(0.1, std::atof(args[++i].c_str()));
    } else if (args[i] == "--phase" && i + 1 < args.size()) {
      only_phase = args[++i];
      if (only_phase != "bare" && only_phase != "no-sensors" && only_phase != "sensors") {
        io.err << "coalesce bench sim: --phase expects bare, no-sensors or sensors, got '"
               << only_phase << "'\n";
        return kExitBadInput;
      }
    } else if (args[i] == "--engine" && i + 1 < args.size() &&
               (args[i + 1] == "box2d" || args[i + 1] == "mujoco")) {
      engine = args[++i];
    } else {
      io.err << "coalesce bench sim: unknown argument '" << args[i] << "'\n";
      return kExitBadInput;
    }
  }
  if (sensor_system) {
    io.out << "coalesce bench sim --sensor-system on " << MachineDescription() << "\n";
    return SensorSystemTable(only_robots > 0 ? only_robots : 10000,
                             only_seconds > 0 ? only_seconds : 1, reps, phase_groups, io);
  }
  io.out << "coalesce bench sim on " << MachineDescription() << ", one thread, CPU time; medians of "
         << reps << " runs (one at 10,000 robots)\n\n";
  if (engine == "mujoco") {
    MujocoTable(only_robots > 0 ? std::vector<int>{only_robots} : std::vector<int>{10, 100, 1000},
                quick, reps, io);
    return kExitOk;
  }
  char line[512];
  std::snprintf(line, sizeof line,
                "%6s %6s | %8s | %10s %7s | %10s %7s %6s | %10s %7s | %9s | %s\n", "robots",
                "sim s", "stock RT", "bare st/s", "bare RT", "no-sens", "RT", "ratio", "sensors",
                "RT", "sens ms/st", "kB/robot RSS heap");
  io.out << line;
  const std::vector<int> sizes = only_robots > 0 ? std::vector<int>{only_robots}
                                                 : std::vector<int>{10, 100, 1000, 10000};
  // Seconds per CPU second, or 0 for a column --phase skipped.
  auto rt = [](double sim_s, double cpu_s) { return cpu_s > 0 ? sim_s / cpu_s : 0.0; };
  for (int n : sizes) {
    const double sim_seconds = only_seconds > 0 ? only_seconds
                               : quick         ? (n >= 10000 ? 0.5 : 2)
                               : n <= 100      ? 20
                               : n <= 1000     ? 10
                                               : 2;
    const int row_reps = n >= 10000 && only_robots == 0 ? 1 : reps;
    sim::SensorBenchOptions world_options;
    world_options.robots = n;
    const sim::WorldDef def = sim::MakeSensorBenchWorld(world_options);
    const MemoryPerRobot memory = MeasureMemory(def);
    const std::int64_t steps = static_cast<std::int64_t>(sim_seconds / def.physics.time_step);
    const std::vector<behaviors::WheelCommand> commands = BlindCommands(def, steps);
    std::vector<double> stock, bare, plain, full, sens;
    auto runs = [&](const char* phase) { return only_phase.empty() || only_phase == phase; };
    for (int r = 0; r < row_reps; ++r) {
      sim::SetBox2dProfiling(true);
      stock.push_back(only_phase.empty() ? BareBox2dSeconds(def, steps, commands) : 0);
      sim::SetBox2dProfiling(false);
      bare.push_back(runs("bare") ? BareBox2dSeconds(def, steps, commands) : 0);
      plain.push_back(runs("no-sensors") ? CoalesceSeconds(def, steps, false, &commands, nullptr)
                                         : 0);
      double s = 0;
      full.push_back(runs("sensors") ? CoalesceSeconds(def, steps, true, nullptr, &s) : 0);
      sens.push_back(s);
    }
    const double b = Median(bare), p = Median(plain), f = Median(full), s = Median(sens);
    const double st = Median(stock);
    std::snprintf(line, sizeof line,
                  "%6d %6g | %7.1fx | %10.0f %6.1fx | %10.0f %6.1fx %5.2fx | %10.0f %6.1fx | %9.3f "
                  "| %8.1f %5.1f\n",
                  n, sim_seconds, rt(sim_seconds, st), rt(steps, b), rt(sim_seconds, b),
                  rt(steps, p), rt(sim_seconds, p), b > 0 ? p / b : 0.0, rt(steps, f),
                  rt(sim_seconds, f), 1000 * s / static_cast<double>(steps), memory.rss / 1024,
                  memory.heap / 1024);
    io.out << line;
  }
  io.out << "\n(ratio: CPU time of Coalesce without sensors over bare Box2D; RT: simulated over CPU "
            "time;\n stock: bare Box2D with its step profiler's timers on, as Box2D ships; every other "
            "column\n runs with them off, see SetBox2dProfiling; sens ms/st: sensing per 60 Hz step, CPU "
            "time\n from 1000 robots up, wall time below;\n kB/robot: growth of the resident set and of the heap in use while one "
            "world and its\n sensors are built, stepped and read, over the robot count)\n\n";
  if (only_robots > 0) return kExitOk;

  // ARGoS's figures were measured on this machine with its foot-bot and the
  // 24-ray proximity sensor, dynamics2d, one thread, 60 Hz physics and
  // 10 Hz control; the same robots and sensing here, so a reader compares
  // like with like.
  io.out << "ARGoS-like: foot-bot-like discs (17 cm), only a 24-ray 10 cm proximity ring at 10 Hz,\n"
            "controllers at 10 Hz, 60 Hz physics (ARGoS3 dynamics2d, one thread, measured here "
            "earlier:\n95.5x real time at 100 robots, 5.9x at 1000)\n";
  for (int n : {100, 1000, 10000}) {
    const sim::SensorBenchOptions o = sim::ArgosLikeBenchOptions(n);
    const sim::WorldDef def = sim::MakeSensorBenchWorld(o);
    const double sim_seconds = quick ? (n >= 10000 ? 0.5 : 2) : (n >= 10000 ? 2 : 10);
    const std::int64_t steps = static_cast<std::int64_t>(sim_seconds / def.physics.time_step);
    std::vector<double> cpu;
    for (int r = 0; r < (n >= 10000 ? 1 : reps); ++r)
      cpu.push_back(CoalesceSeconds(def, steps, true, nullptr, nullptr, ArgosLikeWander(), 6));
    std::snprintf(line, sizeof line, "  %5d robots, %4g s simulated: %7.1fx real time\n", n,
                  sim_seconds, rt(sim_seconds, Median(cpu)));
    io.out << line;
  }
  io.out << "\n";

  io.out << "sensor system alone (" << (quick ? "0.5" : "2")
         << " s simulated, 10,000 robots 1 s; brute force at 1000 robots 0.5 s, not at 10,000;\n"
            "60 Hz ticks, sensors at 10 Hz):\n";
  for (int n : {100, 1000, 10000}) {
    sim::SensorBenchOptions o;
    o.robots = n;
    o.seconds = quick ? 0.5 : (n >= 10000 ? 1 : 2);
    std::vector<double> grid, brute, worst, staggered, staggered_worst;
    for (int r = 0; r < (n >= 10000 ? 1 : reps); ++r) {
      const sim::SensorBenchResult g = sim::RunSensorBench(o);
      grid.push_back(g.cpu_seconds_per_tick);
      worst.push_back(g.cpu_seconds_max_tick);
      // Phase staggering (SensorOptions::phase_groups): the same work spread
      // over the six ticks of a 10 Hz period.
      sim::SensorBenchOptions p = o;
      p.phase_groups = 6;
      const sim::SensorBenchResult st = sim::RunSensorBench(p);
      staggered.push_back(st.cpu_seconds_per_tick);
      staggered_worst.push_back(st.cpu_seconds_max_tick);
      if (n <= 100 || (!quick && n <= 1000)) {
        sim::SensorBenchOptions b = o;
        b.brute_force = true;
        b.seconds = n <= 100 ? o.seconds : 0.5;
        brute.push_back(sim::RunSensorBench(b).cpu_seconds_per_tick);
      }
    }
    if (brute.empty()) {
      std::snprintf(line, sizeof line, "  %5d robots: grid %.3f ms/tick, brute force skipped\n",
                    n, 1000 * Median(grid));
    } else {
      std::snprintf(line, sizeof line,
                    "  %5d robots: grid %.3f ms/tick, brute force %.3f ms/tick (%.1fx)\n", n,
                    1000 * Median(grid), 1000 * Median(brute),
                    Median(grid) > 0 ? Median(brute) / Median(grid) : 0.0);
    }
    io.out << line;
    std::snprintf(line, sizeof line,
                  "         worst tick %.3f ms; staggered in 6 phase groups: %.3f ms/tick, worst "
                  "tick %.3f ms\n",
                  1000 * Median(worst), 1000 * Median(staggered), 1000 * Median(staggered_worst));
    io.out << line;
  }

  const std::string scratch =
      (std::filesystem::temp_directory_path() / ("coalesce-bench-" + std::to_string(getpid()))).string();
  std::filesystem::create_directories(scratch);
  const sim::RenderBenchResult rb = sim::BenchRender(100, 640, 480, quick ? 10 : 60, scratch);
  std::filesystem::remove_all(scratch);
  std::snprintf(line, sizeof line,
                "\nrendering 640x480, 100 robots (%s), median of %d frames:\n"
                "  draw %.2f ms, PNG level 1 %.2f ms, draw + PNG %.2f ms (CPU: draw %.2f ms, PNG %.2f ms);\n"
                "  video (x264 preset %s): frame piped %.2f ms, draw + pipe %.2f ms a frame (paced by ffmpeg's encoder)\n",
                rb.gl_info.c_str(), rb.frames, rb.draw_ms, rb.png_ms, rb.draw_png_ms, rb.draw_cpu_ms, rb.png_cpu_ms,
                rb.video_preset.c_str(), rb.video_frame_ms, rb.video_period_ms);
  io.out << line;
  if (!rb.video_error.empty()) io.out << "  video: " << rb.video_error << "\n";
  // The perspective view: as set (no shadows, no multisampling), with a
  // 1024 shadow map, and with 4 multisamples too.
  for (const auto& [samples, shadow] : {std::pair{0, 0}, std::pair{0, 1024}, std::pair{4, 1024}}) {
    const sim::PerspectiveBenchResult pb = sim::BenchPerspective(100, 640, 480, quick ? 10 : 60, samples, shadow);
    std::snprintf(line, sizeof line,
                  "  perspective view (MuJoCo, OSMesa, %d samples, shadow map %d): %.2f ms a frame (CPU %.2f ms)\n",
                  samples, shadow, pb.frame_ms, pb.frame_cpu_ms);
    io.out << line;
  }
  return kExitOk;
}

}  // namespace coalesce::cli
