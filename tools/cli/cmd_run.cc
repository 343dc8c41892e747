// `coalesce run`: one scenario, headless, as fast as it goes (or paced),
// writing summary.json, events.jsonl, trajectories.csv, PNG snapshots and an
// MP4 video into an output folder that appears only when the run is complete.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <ostream>
#include <set>
#include <thread>

#include "behaviors/task_manager.h"
#include "behaviors/wander.h"
#include "sim/recorder.h"
#include "sim/render.h"
#include "sim/rng.h"
#include "sim/sensors.h"
#include "sim/world.h"
#include "sim/world_factory.h"
#include "tools/cli/app.h"
#include "tools/cli/problem_loader.h"
#include "tools/cli/run_expectations.h"
#include "tools/cli/scenario_loader.h"

namespace coalesce::cli {
namespace {

constexpr const char* kHelp = R"(usage: coalesce run SCENARIO [flags]

Runs SCENARIO headless and writes into the output folder:
  summary.json       seed, engine, duration, per-robot distance, per-object
                     displacement and rotation, warnings, expectation results
  events.jsonl       one JSON object per event (contacts, detections)
  trajectories.csv   t,id,x,y,theta of every robot and object
  snapshots/*.png    top-down snapshots
  video.mp4          H.264 video (with --video)
The folder appears only when the run completes; a failed run leaves nothing.

flags:
  --out DIR              output folder (default out/<scenario name>)
  --seed N               override the scenario's seed
  --duration S           override the simulated duration [s]
  --snapshot-every S     a PNG snapshot every S simulated seconds (0: first and last)
  --video                also write video.mp4 (needs ffmpeg)
  --no-video             do not write a video even if the scenario asks for one
  --realtime-factor X    pace the run at X times real time (default: as fast as it goes)
  --quiet                no progress bar and no per-criterion lines
  --engine E             box2d or mujoco: overrides the scenario's engine:
  --help                 this text

exit codes: 0 every expectation passed, 1 an expectation failed,
            2 bad input (file:line:col: key: expected X, got Y), 3 the run failed
)";

struct RunFlags {
  std::string scenario;
  std::string out;
  std::optional<std::uint64_t> seed;
  std::optional<double> duration;
  std::optional<double> snapshot_every;
  std::optional<bool> video;
  std::optional<std::string> engine;
  double realtime_factor = 0;
  bool quiet = false;
};

// Flags are checked like any input: a bad one is exit code 2 with the flag
// named.
bool ParseDouble(const std::string& s, double* v) {
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return !s.empty() && end != s.c_str() && *end == '\0' && std::isfinite(*v);
}

int ParseFlags(const std::vector<std::string>& args, RunFlags& f, Io& io) {
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](double lo) -> std::optional<double> {
      double v = 0;
      if (i + 1 >= args.size() || !ParseDouble(args[i + 1], &v) || v < lo) {
        io.err << "coalesce run: " << a << ": expected a number >= " << lo << ", got "
               << (i + 1 < args.size() ? "\"" + args[i + 1] + "\"" : "nothing") << "\n";
        return std::nullopt;
      }
      ++i;
      return v;
    };
    if (a == "--help" || a == "-h") {
      io.out << kHelp;
      return -1;
    } else if (a == "--out") {
      if (i + 1 >= args.size()) {
        io.err << "coalesce run: --out: expected a folder, got nothing\n";
        return kExitBadInput;
      }
      f.out = args[++i];
    } else if (a == "--seed") {
      auto v = value(0);
      if (!v || *v != std::floor(*v)) return kExitBadInput;
      f.seed = static_cast<std::uint64_t>(*v);
    } else if (a == "--duration") {
      auto v = value(1e-9);
      if (!v) return kExitBadInput;
      f.duration = *v;
    } else if (a == "--snapshot-every") {
      auto v = value(0);
      if (!v) return kExitBadInput;
      f.snapshot_every = *v;
    } else if (a == "--realtime-factor") {
      auto v = value(1e-6);
      if (!v) return kExitBadInput;
      f.realtime_factor = *v;
    } else if (a == "--video") {
      f.video = true;
    } else if (a == "--no-video") {
      f.video = false;
    } else if (a == "--quiet") {
      f.quiet = true;
    } else if (a == "--engine") {
      const auto& names = sim::EngineNames();
      if (i + 1 >= args.size() || std::find(names.begin(), names.end(), args[i + 1]) == names.end()) {
        io.err << "coalesce run: --engine: expected box2d or mujoco, got "
               << (i + 1 < args.size() ? "\"" + args[i + 1] + "\"" : "nothing") << "\n";
        return kExitBadInput;
      }
      f.engine = args[++i];
    } else if (!a.empty() && a[0] == '-') {
      io.err << "coalesce run: unknown flag '" << a << "'; see 'coalesce run --help'\n";
      return kExitBadInput;
    } else if (f.scenario.empty()) {
      f.scenario = a;
    } else {
      io.err << "coalesce run: expected one scenario, got a second: '" << a << "'\n";
      return kExitBadInput;
    }
  }
  if (f.scenario.empty()) {
    io.err << "coalesce run: expected a scenario file; see 'coalesce run --help'\n";
    return kExitBadInput;
  }
  return kExitOk;
}

std::unique_ptr<behaviors::Controller> MakeController(const Scenario& s, int robot) {
  const ControllerSpec& spec = s.controllers[robot];
  if (spec.behavior == "wander") {
    behaviors::WanderParams p;
    p.speed = spec.speed;
    p.avoid_distance = spec.avoid_distance;
    p.turn_speed = spec.turn_speed;
    return std::make_unique<behaviors::WanderController>(
        p, sim::DeriveStream(s.seed, s.world.robots[robot].id + "/wander"));
  }
  std::vector<behaviors::ScriptController::Step> steps;
  if (spec.behavior == "script") {
    for (const ScriptCommand& c : s.script) {
      if (c.robot == robot) steps.push_back({c.at, {c.left, c.right}});
    }
  }
  return std::make_unique<behaviors::ScriptController>(std::move(steps));
}

// The overlay of a plain run: every robot's sensing devices as wedges and
// what its fiducial sensors see as sight lines.
sim::RenderOverlay MakeOverlay(const Scenario& s, const sim::SensorSystem& sensors,
                               const sim::World& world, double time,
                               const behaviors::TaskManager* tasks) {
  sim::RenderOverlay o;
  o.time = time;
  // Robots serving a task take their coalition's color and a line to the
  // task's place, labelled with the task and its state.
  static const sim::Color kCoalition[] = {{230, 90, 20},  {20, 160, 80},  {200, 30, 140},
                                          {240, 190, 0},  {0, 150, 200},  {120, 60, 200}};
  // The chains a follower localizes through (follower, the teammate its
  // fiducial fix comes from), drawn with the sight lines; a linked robot
  // shows that link (below) instead of its task line.
  std::vector<std::pair<int, int>> links;
  if (tasks != nullptr && s.render.sight_lines) links = tasks->LocalizationLinks();
  std::set<int> linked;
  for (const auto& link : links) linked.insert(link.first);
  if (tasks != nullptr) {
    for (int r = 0; r < static_cast<int>(s.world.robots.size()); ++r) {
      if (tasks->Failed(r)) o.robot_colors[r] = sim::Color{90, 90, 90};  // faults: dropped as faulty
      const int t = tasks->DrivingTask(r);
      if (t < 0) continue;
      const sim::Color c = kCoalition[t % 6];
      o.robot_colors[r] = c;
      if (linked.count(r)) continue;
      const behaviors::TaskSpec& spec = tasks->Spec(t);  // plan steps are tasks beyond the file's
      if (spec.goal) {
        o.point_lines.push_back({r, *spec.goal,
                                 spec.id + " " + behaviors::TaskStateName(tasks->Records()[t].state),
                                 sim::ColorA{c.r, c.g, c.b, 200}});
      } else if (spec.type == "find_entity") {
        // An information task of a plan: a line to the robot searched for.
        for (int k = 0; k < static_cast<int>(s.world.robots.size()); ++k) {
          if (s.world.robots[k].id != spec.target) continue;
          const sim::Pose2& p = world.Bodies()[world.RobotBody(k)].pose;
          // The snapshot font has no '>': "find-entity:F3->L3" reads "find-entity F3 for L3".
          std::string label = spec.id;
          if (const size_t arrow = label.find("->"); arrow != std::string::npos) label.replace(arrow, 2, " for ");
          if (const size_t colon = label.find(':'); colon != std::string::npos) label[colon] = ' ';
          o.point_lines.push_back({r, {p.x, p.y},
                                   label + " " + behaviors::TaskStateName(tasks->Records()[t].state),
                                   sim::ColorA{c.r, c.g, c.b, 200}});
        }
      }
    }
  }
  for (int r = 0; r < static_cast<int>(s.world.robots.size()); ++r) {
    const sim::RobotReadings& readings = sensors.Readings(r);
    for (const sim::DeviceReading& d : readings.devices) {
      if (d.def == nullptr || !d.enabled) continue;
      if (s.render.fov && (d.kind == sim::DeviceKind::kFiducial || d.kind == sim::DeviceKind::kCamera)) {
        sim::FovWedge w;
        w.robot = r;
        w.mount = d.def->mount;
        w.fov_deg = d.def->Attr("fov", d.kind == sim::DeviceKind::kCamera ? 60 : 180);
        w.range = d.def->Attr("range", d.kind == sim::DeviceKind::kCamera ? 6 : 4);
        w.color = d.kind == sim::DeviceKind::kCamera ? sim::ColorA{255, 170, 0, 35}
                                                     : sim::ColorA{60, 120, 255, 35};
        o.fov_wedges.push_back(w);
      }
      if (s.render.sight_lines && d.kind == sim::DeviceKind::kFiducial && d.valid) {
        for (const sim::FiducialDetection& det : d.fiducial.detections) {
          o.sight_lines.push_back({world.RobotBody(r), det.body, sim::ColorA{0, 150, 0, 200}});
        }
      }
    }
  }
  // Drawn over the plain sight lines.
  for (const auto& [robot, via] : links) {
    o.sight_lines.push_back({world.RobotBody(robot), world.RobotBody(via), sim::ColorA{0, 40, 230, 255}});
  }
  return o;
}

// Pairs of bodies in contact, a stable set to diff between steps.
std::set<std::pair<int, int>> ContactPairs(const std::vector<sim::Contact>& contacts) {
  std::set<std::pair<int, int>> pairs;
  for (const sim::Contact& c : contacts) {
    pairs.insert({std::min(c.body_a, c.body_b), std::max(c.body_a, c.body_b)});
  }
  return pairs;
}

// --- Phase timers (summary.json `timing.phases`, `coalesce bench scenarios`) ---
// Wall-clock seconds per phase of the loop, accumulated lap by lap: each Lap
// charges the time since the previous one to a phase. Never part of a result.
struct PhaseTimes {
  double allocation = 0;  // allocation rounds (TaskManager::AllocationWallSeconds)
  double sensing = 0;     // SensorSystem::Update
  double physics = 0;     // World::Step and the step's contact query
  double behaviors = 0;   // fault injection, task behaviors, controllers (allocation taken out)
  double recording = 0;   // trajectories, events, rendering snapshots and video frames
  double other = 0;       // pacing (--realtime-factor) and the progress bar
};

// steady_clock: a vDSO read, no system call (unlike this thread's CPU clock).
class PhaseTimer {
 public:
  PhaseTimer() : last_(std::chrono::steady_clock::now()) {}
  void Lap(double& phase) {
    const auto now = std::chrono::steady_clock::now();
    phase += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }

 private:
  std::chrono::steady_clock::time_point last_;
};

sim::JsonValue PhaseJson(const PhaseTimes& p) {
  return sim::JsonValue::Object({{"allocation", p.allocation},
                                 {"sensing", p.sensing},
                                 {"physics", p.physics},
                                 {"behaviors", p.behaviors},
                                 {"recording", p.recording},
                                 {"other", p.other}});
}
// --- end of phase timers ---

void ShowProgress(Io& io, double t, double duration, double wall) {
  const int width = 30;
  const int filled = static_cast<int>(width * std::min(1.0, t / duration));
  char buf[160];
  std::snprintf(buf, sizeof buf, "\r[%-*s] t = %7.2f / %.2f s  %6.1fx real time ", width,
                std::string(filled, '#').c_str(), t, duration, wall > 0 ? t / wall : 0.0);
  io.err << buf << std::flush;
}

}  // namespace

int RunCommand(const std::vector<std::string>& args, Io& io) {
  RunFlags flags;
  if (int rc = ParseFlags(args, flags, io); rc != kExitOk) return rc < 0 ? kExitOk : rc;

  Scenario s = LoadScenario(flags.scenario);
  // The allocation part (tasks, method, allocation criteria) is checked as
  // strictly as `coalesce allocate` checks it, before anything runs.
  std::optional<ProblemFile> problem;
  if (s.doc->Root().Find("tasks")) problem = LoadProblemFile(flags.scenario);
  const std::string method = problem && !problem->method.empty() ? problem->method : "optimal";
  if (flags.seed) s.seed = *flags.seed;
  if (flags.duration) s.duration = *flags.duration;
  if (flags.snapshot_every) s.render.snapshot_every = *flags.snapshot_every;
  if (flags.video) s.render.video = *flags.video;
  if (flags.engine) s.engine = *flags.engine;
  const std::string out = flags.out.empty() ? "out/" + s.name : flags.out;

  try {
    std::unique_ptr<sim::World> world = sim::MakeWorld(s.engine, s.world);
    sim::SensorSystem sensors(s.world, s.seed);
    // The live loop: tasks arrive, the method forms coalitions from the live
    // world, task behaviors drive their members until each task is judged.
    std::unique_ptr<behaviors::TaskManager> tasks;
    if (problem && !problem->problem.tasks.empty()) {
      if (problem->problem.robots.size() != s.world.robots.size()) {
        throw LoadError(problem->doc->MarkOf("tasks"), "robots",
                        "the team listed under robots: in the scenario itself",
                        "tasks for a team defined elsewhere");
      }
      std::vector<behaviors::TaskSpec> specs;
      for (behaviors::TaskSpec spec : s.tasks) {
        // After --seed: a behavior's random walk follows the run's seed.
        spec.numbers["seed"] = static_cast<double>(s.seed % (1ULL << 52));
        specs.push_back(std::move(spec));
      }
      behaviors::TaskManagerOptions topts;
      topts.method = method;
      topts.params = problem->params;
      topts.reannounce_every = s.reannounce_every;
      topts.faults.enabled = s.has_faults;  // faults: the coalition watches for them
      topts.messages = s.messages_everyone ? behaviors::MessageReach::kEveryone
                                           : behaviors::MessageReach::kCommRange;
      tasks = std::make_unique<behaviors::TaskManager>(s.world, problem->problem, std::move(specs), topts);
    }
    std::vector<int> robot_body, object_body;
    for (int r = 0; r < static_cast<int>(s.world.robots.size()); ++r) robot_body.push_back(world->RobotBody(r));
    for (int o = 0; o < static_cast<int>(s.world.objects.size()); ++o) object_body.push_back(world->ObjectBody(o));
    std::vector<std::unique_ptr<behaviors::Controller>> controllers;
    for (int r = 0; r < static_cast<int>(s.world.robots.size()); ++r) {
      controllers.push_back(MakeController(s, r));
    }
    sim::RecorderOptions ropts;
    ropts.trajectory_rate = s.trajectory_rate;
    ropts.video.fps = s.render.video_fps;
    sim::Recorder recorder(out, sim::RunInfo{flags.scenario, s.seed, world->EngineName()}, ropts);
    sim::RenderOptions render_options;
    render_options.width = s.render.width;
    render_options.height = s.render.height;
    sim::Renderer renderer(render_options);

    const double dt = s.world.physics.time_step;
    const std::int64_t steps = static_cast<std::int64_t>(std::ceil(s.duration / dt - 1e-9));
    const double end_time = static_cast<double>(steps) * dt;
    std::vector<double> snapshot_times = s.render.snapshots_at;
    if (s.render.snapshot_every > 0) {
      for (double t = 0; t <= end_time + 1e-9; t += s.render.snapshot_every) snapshot_times.push_back(t);
    } else {
      snapshot_times.push_back(0);
    }
    snapshot_times.push_back(end_time);
    std::sort(snapshot_times.begin(), snapshot_times.end());
    size_t next_snapshot = 0;
    std::int64_t next_frame = 0;

    auto render_due = [&](double t, bool last) {
      const bool snapshot = next_snapshot < snapshot_times.size() &&
                            snapshot_times[next_snapshot] <= t + 1e-9;
      const bool frame = s.render.video && t + 1e-9 >= static_cast<double>(next_frame) / s.render.video_fps;
      if (!snapshot && !frame && !last) return;
      sim::Image image = renderer.Render(s.world, world->Bodies(), MakeOverlay(s, sensors, *world, t, tasks.get()));
      if (snapshot || last) {
        recorder.WriteSnapshot(t, image);
        while (next_snapshot < snapshot_times.size() && snapshot_times[next_snapshot] <= t + 1e-9) {
          ++next_snapshot;
        }
      }
      if (frame) {
        recorder.AddVideoFrame(image);
        while (static_cast<double>(next_frame) / s.render.video_fps <= t + 1e-9) ++next_frame;
      }
    };

    std::set<std::pair<int, int>> touching;
    std::vector<std::set<int>> seen(s.world.robots.size());
    auto record_events = [&](double t, const std::vector<sim::Contact>& contacts) {
      const std::vector<sim::BodyState>& bodies = world->Bodies();
      std::set<std::pair<int, int>> now = ContactPairs(contacts);
      for (const auto& p : now) {
        if (!touching.count(p)) {
          recorder.Event(t, "contact_began",
                         sim::JsonValue::Object({{"a", bodies[p.first].id}, {"b", bodies[p.second].id}}));
        }
      }
      for (const auto& p : touching) {
        if (!now.count(p)) {
          recorder.Event(t, "contact_ended",
                         sim::JsonValue::Object({{"a", bodies[p.first].id}, {"b", bodies[p.second].id}}));
        }
      }
      touching = std::move(now);
      for (int r = 0; r < static_cast<int>(seen.size()); ++r) {
        std::set<int> now_seen;
        for (const sim::DeviceReading& d : sensors.Readings(r).devices) {
          if (d.kind != sim::DeviceKind::kFiducial || !d.valid) continue;
          for (const sim::FiducialDetection& det : d.fiducial.detections) now_seen.insert(det.body);
        }
        for (int b : now_seen) {
          if (!seen[r].count(b)) {
            recorder.Event(t, "detection_began",
                           sim::JsonValue::Object({{"robot", s.world.robots[r].id}, {"sees", bodies[b].id}}));
          }
        }
        for (int b : seen[r]) {
          if (!now_seen.count(b)) {
            recorder.Event(t, "detection_ended",
                           sim::JsonValue::Object({{"robot", s.world.robots[r].id}, {"sees", bodies[b].id}}));
          }
        }
        seen[r] = std::move(now_seen);
      }
    };

    const auto wall_start = std::chrono::steady_clock::now();
    auto wall_seconds = [&] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    };
    double last_progress = -1;
    const bool progress = io.interactive && !flags.quiet;
    // Four clock reads a step (five with pacing or a progress bar): each lap
    // closes one phase. Without pacing or progress there is nothing to charge
    // to `other`, and the loop's own bookkeeping falls to the next phase.
    const bool pacing_or_progress = flags.realtime_factor > 0 || progress;
    PhaseTimes phases;
    PhaseTimer lap;

    // Contacts are gathered once per step and shared by the sensors and the
    // event log.
    std::vector<sim::Contact> contacts = world->Contacts();
    lap.Lap(phases.physics);
    sensors.Update(world->Time(), world->Bodies(), contacts);
    lap.Lap(phases.sensing);
    recorder.Record(world->Time(), world->Bodies());
    record_events(world->Time(), contacts);
    render_due(world->Time(), false);
    lap.Lap(phases.recording);
    auto task_events = [&] {
      if (!tasks) return;
      for (const behaviors::TaskEvent& e : tasks->TakeEvents()) {
        sim::JsonValue fields = sim::JsonValue::Object();
        if (!e.task.empty()) fields.Set("task", e.task);  // a fault on an idle robot has none
        if (!e.robots.empty()) {
          sim::JsonValue robots = sim::JsonValue::Array();
          for (const std::string& r : e.robots) robots.Push(r);
          fields.Set("robots", std::move(robots));
        }
        for (const auto& [k, v] : e.numbers) fields.Set(k, v);
        for (const auto& [k, v] : e.texts) fields.Set(k, v);
        recorder.Event(e.time, e.type, fields);
      }
    };
    // Faults: each is injected at its instant, physically (the drive, the
    // device); the task manager is told only for its bookkeeping.
    size_t next_fault = 0;
    auto inject_faults = [&](double t) {
      for (; next_fault < s.faults.size() && s.faults[next_fault].at <= t + 1e-9; ++next_fault) {
        const FaultSpec& f = s.faults[next_fault];
        sim::JsonValue fields = sim::JsonValue::Object(
            {{"robot", s.world.robots[f.robot].id}, {"fault", f.stop ? "stop" : "kill"}});
        if (f.stop) {
          world->SetRobotEnabled(f.robot, false);
        } else {
          sensors.SetDeviceEnabled(f.robot, f.device, false);
          fields.Set("device", f.device);
        }
        recorder.Event(t, "fault_injected", fields);
        if (tasks) tasks->NoteInjectedFault(t, f.robot, f.stop ? "stop" : f.device);
      }
    };
    for (std::int64_t i = 0; i < steps; ++i) {
      const double t = world->Time();
      inject_faults(t);
      if (tasks) tasks->Step(t, world->Bodies(), robot_body, object_body, sensors);
      for (int r = 0; r < static_cast<int>(controllers.size()); ++r) {
        // A robot serving a task follows its task behavior; the others their
        // own controller.
        const behaviors::WheelCommand c = tasks && tasks->Drives(r)
                                              ? tasks->Command(r)
                                              : controllers[r]->Update(t, sensors.Readings(r));
        world->SetWheelSpeeds(r, c.left, c.right);
      }
      lap.Lap(phases.behaviors);
      world->Step();
      const double now = world->Time();
      contacts = world->Contacts();
      lap.Lap(phases.physics);
      sensors.Update(now, world->Bodies(), contacts);
      lap.Lap(phases.sensing);
      // The step's task events, logged here with the rest of the recording:
      // nothing is logged between tasks->Step and here, so the log's order is
      // that of logging them right after it.
      task_events();
      recorder.Record(now, world->Bodies());
      record_events(now, contacts);
      render_due(now, i + 1 == steps);
      lap.Lap(phases.recording);
      if (pacing_or_progress) {
        if (flags.realtime_factor > 0) {
          const double ahead = now / flags.realtime_factor - wall_seconds();
          if (ahead > 0) std::this_thread::sleep_for(std::chrono::duration<double>(ahead));
        }
        if (const double w = wall_seconds(); progress && w - last_progress > 0.2) {
          last_progress = w;
          ShowProgress(io, now, end_time, w);
        }
        lap.Lap(phases.other);
      }
    }
    const double wall = wall_seconds();
    // Allocation rounds run inside TaskManager::Step, timed there.
    if (tasks) {
      phases.allocation = tasks->AllocationWallSeconds();
      phases.behaviors -= phases.allocation;
    }
    if (progress) {
      ShowProgress(io, world->Time(), end_time, wall);
      io.err << "\n";
    }

    std::vector<behaviors::TaskRecord> records;
    if (tasks) records = tasks->Records();
    std::optional<behaviors::TaskCounts> counts;
    if (tasks) counts = tasks->Counts();
    std::vector<CriterionResult> results =
        EvaluateRunExpectations(s, recorder.motions(), records, counts ? &*counts : nullptr);
    if (tasks) {
      // The paper's expected coalitions, checked on the ones the live loop formed.
      for (CriterionResult& r : EvaluateLiveAllocation(*problem, method, records)) {
        results.push_back(r);
      }
    }
    if (tasks) {
      sim::JsonValue list = sim::JsonValue::Array();
      for (const behaviors::TaskRecord& t : records) {
        sim::JsonValue coalition = sim::JsonValue::Array();
        for (const std::string& r : t.coalition) coalition.Push(r);
        sim::JsonValue measured = sim::JsonValue::Object();
        for (const auto& [k, v] : t.measured) measured.Set(k, v);
        sim::JsonValue dropped = sim::JsonValue::Array();  // faults: members found faulty
        for (const std::string& r : t.failed_members) dropped.Push(r);
        list.Push(sim::JsonValue::Object({{"id", t.id},
                                          {"type", t.type},
                                          {"outcome", behaviors::TaskStateName(t.state)},
                                          {"coalition", std::move(coalition)},
                                          {"leader", t.leader},
                                          {"enables", t.enables},  // a plan step's initiating task
                                          {"score", t.score},
                                          {"score_name", t.score_name},
                                          {"announced_at", t.announced_at},
                                          {"allocated_at", t.allocated_at},
                                          {"finished_at", t.finished_at},
                                          {"rounds", t.rounds},
                                          {"reason", t.reason},
                                          {"measured", std::move(measured)},
                                          {"faults", t.faults},
                                          {"repairs", t.repairs},
                                          {"failed_members", std::move(dropped)}}));
      }
      recorder.SetSection("tasks", std::move(list));
      // `tasks` stays a list (readers index it); its tally sits beside it.
      sim::JsonValue tally = sim::JsonValue::Object();
      for (const std::string& name : FaultCountNames()) tally.Set(name, FaultCount(*counts, name));
      recorder.SetSection("task_counts", std::move(tally));
      recorder.SetSection("method", method);
    }
    bool all_passed = true;
    for (const CriterionResult& r : results) all_passed = all_passed && r.passed;
    recorder.SetSection("expectations", CriteriaJson(results));
    recorder.SetSection("passed", all_passed);
    recorder.SetSection("timing", sim::JsonValue::Object({{"wall_seconds", wall},
                                                          {"real_time_factor", wall > 0 ? world->Time() / wall : 0.0},
                                                          {"phases", PhaseJson(phases)},
                                                          {"note", "wall-clock figures: not part of the deterministic result"}}));
    recorder.Commit();

    if (!flags.quiet) {
      for (const CriterionResult& r : results) {
        io.out << (r.passed ? "PASS " : "FAIL ") << r.text << " (measured " << r.measured << ")\n";
      }
    }
    char buf[200];
    std::snprintf(buf, sizeof buf, "%s: %.2f s simulated in %.2f s wall (%.1fx real time), %lld steps\n",
                  s.name.c_str(), world->Time(), wall, wall > 0 ? world->Time() / wall : 0.0,
                  static_cast<long long>(world->StepCount()));
    io.out << buf << "wrote " << out << "/\n";
    return all_passed ? kExitOk : kExitExpectFailed;
  } catch (const LoadError&) {
    throw;
  } catch (const std::exception& e) {
    io.err << "coalesce run: " << flags.scenario << ": the run failed: " << e.what()
           << " (nothing was written to " << out << ")\n";
    return 3;
  }
}

}  // namespace coalesce::cli
