// Loads a scenario: a world (a file or inline), robots, tasks, a method, run
// settings and pass criteria. The world keys are read by sim/world_file.h, the
// allocation keys (resource_space, tasks, allocation, allocation
// expectations) by problem_loader; this file reads what a run adds. Keys are
// documented in scenarios/README.md.
#ifndef COALESCE_BEHAVIORS_LIVE_SCENARIO_FILE_H_
#define COALESCE_BEHAVIORS_LIVE_SCENARIO_FILE_H_

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "allocation/tree.h"
#include "behaviors/fault_monitor.h"
#include "behaviors/jam_monitor.h"
#include "behaviors/task_behavior.h"
#include "sim/render_view.h"
#include "sim/world_def.h"
#include "sim/yaml_file.h"

namespace coalesce::live {

// The strict YAML reader lives in sim/ (sim/yaml_file.h); the run library
// names its types as it always has.
using sim::Document;
using sim::JoinPath;
using sim::LoadError;
using sim::Mark;
using sim::Node;

// A scripted wheel command: from time `at` [s] on, robot `robot` drives its
// wheels at `left`, `right` [m/s] until its next command.
struct ScriptCommand {
  int robot = 0;  // index into WorldDef::robots
  double at = 0;
  double left = 0;
  double right = 0;
};

// The controller of one robot when no task drives it.
struct ControllerSpec {
  std::string behavior = "idle";  // a behaviors::ControllerRegistry name (idle | wander | script | ...)
  std::map<std::string, double> params;  // the file's values of the controller's parameters
};

struct RenderSpec {
  int width = 640;
  int height = 480;
  bool size_given = false;          // width or height written in the file
  double pixels_per_metre = 0;      // 0: fit the arena into the image
  double snapshot_every = 0;        // s; 0: first and last instant only
  std::vector<double> snapshots_at;  // s, further instants
  bool video = false;
  double video_fps = 30;            // frames per simulated second
  std::string video_preset = "ultrafast";  // x264 preset (sim/video.h)
  int video_crf = 23;               // x264 constant rate factor
  bool fov = true;                  // draw sensor fields of view
  // Which device kinds' fields are drawn when fov is on.
  std::vector<std::string> fields = {"fiducial", "camera", "laser", "sonar"};
  bool sight_lines = true;          // draw fiducial sight lines
  bool legend = true;               // a legend panel on the right
  bool antialias = true;            // coverage-faded edges
  bool ids = true;                  // robot ids beside the robots
  int font_size = 14;               // em size of labels [px]
  double trails = 0;                // s of each robot's path drawn behind it; 0: none
  sim::RenderView view = sim::RenderView::kTopDown;  // render.view, render.camera (sim/render_view.h)
  sim::PerspectiveCamera camera;
  // render.onboard: robots (ids) whose cameras' onboard images are saved
  // (sim/rendered_camera.h), at the first instant, every `onboard_every`
  // seconds and at the last.
  std::vector<std::string> onboard;
  double onboard_every = 1;  // s
};

// A fault the run injects at simulated time `at` [s] into robot `robot`:
// its drive dies (stop: the wheels give no force from then on, whatever they
// are commanded; the body stays as an obstacle), or one of its devices
// stops producing readings (kill; as a resource it is gone too).
// A program (a test) may instead aim the fault at whoever serves a task at
// that instant (`task`): the fault is the run's either way, injected at its
// step, physically, and told to the task manager.
struct FaultSpec {
  double at = 0;
  int robot = 0;        // index into WorldDef::robots
  // When not empty: the robot with the lowest index that task `task` (a
  // TaskSpec id) drives at `at`, in place of `robot`; a task nobody serves
  // then gets no fault (no fault_injected event).
  std::string task;
  bool stop = false;    // true: the drive; false: the device below
  std::string device;   // the killed device's name on the robot (DeviceDef::name)
  Mark mark;
};

// One pass criterion on what happened in the world.
struct RunExpectation {
  allocation::Tree check;  // {object|robot, displacement|rotation_deg|distance|position...}
  Mark mark;
};

struct Scenario {
  std::string path;
  std::string name;
  std::shared_ptr<const Document> doc;
  std::shared_ptr<const Document> world_doc;  // null when the world is inline
  sim::WorldDef world;
  std::string engine = "box2d";
  std::uint64_t seed = 1;
  double duration = 10;             // s
  double trajectory_rate = 10;      // rows per simulated second
  std::vector<ControllerSpec> controllers;  // one per robot
  std::vector<ScriptCommand> script;        // sorted by time, then robot
  RenderSpec render;
  std::vector<RunExpectation> expect;
  // How each task is carried out in the world (the task keys the allocation
  // methods do not read), in the order of the file's tasks; empty without tasks.
  std::vector<behaviors::TaskSpec> tasks;
  double reannounce_every = 5;       // s, allocation.reannounce
  // Faults to inject, sorted by time then file order; `has_faults` (the key
  // is present, even as an empty list) turns the live loop's fault monitor on.
  std::vector<FaultSpec> faults;
  bool has_faults = false;
  bool messages_everyone = false;    // allocation.messages: everyone (else comm device range)
  // Scenario keys fault_monitor and jams (behaviors/live/monitor_keys.h).
  behaviors::FaultMonitorOptions fault_monitor;
  behaviors::JamOptions jams;
  // What loading found doubtful but not wrong ("file:line:col: path: ..."),
  // for summary.json `warnings` (task_roles_check.h).
  std::vector<std::string> warnings;
};

// The top-level keys a scenario may hold.
const std::vector<std::string>& ScenarioKeys();

// Reads and checks a scenario; bad input throws LoadError.
Scenario LoadScenario(const std::string& path);
Scenario ParseScenario(const std::string& text, const std::string& file);

// Resolves `name` as written in `from_file`: against the folder of
// `from_file` first, then against each of its ancestor folders, so
// "worlds/arena.yaml" works from scenarios/papers/. Empty when not found.
std::string ResolveInclude(const std::string& from_file, const std::string& name);

}  // namespace coalesce::live

#endif  // COALESCE_BEHAVIORS_LIVE_SCENARIO_FILE_H_
