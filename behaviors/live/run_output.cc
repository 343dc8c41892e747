#include "behaviors/live/run_output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <utility>

#include "behaviors/live/overlay.h"

namespace coalesce::live {
namespace {

// Times within this of an instant count as reaching it (steps are
// multiples of the time step, instants are written in decimal).
constexpr double kSlack = 1e-9;

sim::RecorderOptions RecorderOptionsOf(const Scenario& s) {
  sim::RecorderOptions o;
  o.trajectory_rate = s.trajectory_rate;
  o.video = MakeVideoOptions(s);
  return o;
}

sim::JsonValue StringList(const std::vector<std::string>& items) {
  sim::JsonValue list = sim::JsonValue::Array();
  for (const std::string& item : items) list.Push(item);
  return list;
}

// onboard/ROBOT.DEVICE/tSSSS.SS.png, named as the snapshots are.
std::string OnboardName(const std::string& robot, const std::string& device, double time) {
  char stamp[32];
  std::snprintf(stamp, sizeof stamp, "t%07.2f.png", time);
  return "onboard/" + robot + "." + device + "/" + stamp;
}

}  // namespace

sim::JsonValue TaskRecordJson(const behaviors::TaskRecord& t) {
  sim::JsonValue measured = sim::JsonValue::Object();
  for (const auto& [k, v] : t.measured) measured.Set(k, v);
  sim::JsonValue entry = sim::JsonValue::Object({{"id", t.id},
                                 {"type", t.type},
                                 {"outcome", behaviors::TaskOutcome(t)},
                                 {"coalition", StringList(t.coalition)},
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
                                 {"messages", t.messages},            // on its coalition channels
                                 {"round_value", t.round_value},      // -1: no reference (--reference-optimal)
                                 {"round_optimal", t.round_optimal},
                                 {"optimal_note", t.optimal_note},
                                 {"failed_members", StringList(t.failed_members)}});  // faults: found faulty
  // Only a task with members localized through a teammate has the section,
  // so every other summary reads as before.
  if (!t.localization.empty()) {
    sim::JsonValue list = sim::JsonValue::Array();
    for (const behaviors::LocalizationError& l : t.localization) {
      list.Push(sim::JsonValue::Object({{"robot", l.robot},
                                        {"samples", l.samples},
                                        {"rms_error", l.RmsError()},
                                        {"max_error", l.max_error},
                                        {"final_trace", l.final_trace}}));
    }
    entry.Set("localization", std::move(list));
  }
  return entry;
}

RunOutput::RunOutput(const Run& run, OutputOptions options)
    : options_(std::move(options)),
      snapshot_every_(options_.snapshot_every.value_or(run.Settings().render.snapshot_every)),
      video_(options_.video.value_or(run.Settings().render.video)),
      video_fps_(run.Settings().render.video_fps),
      recorder_(options_.out_dir,
                sim::RunInfo{run.Settings().path, run.Settings().seed, run.World().EngineName()},
                RecorderOptionsOf(run.Settings())),
      renderer_(MakeRenderOptions(run.Settings())),
      snapshots_at_(run.Settings().render.snapshots_at) {
  std::sort(snapshots_at_.begin(), snapshots_at_.end());
  for (const std::string& w : run.Settings().warnings) recorder_.AddWarning(w);
  SetUpOnboard(run);
}

// Every camera device of each robot asked for; a robot id the world does
// not have is std::invalid_argument (the loader and the command check first).
void RunOutput::SetUpOnboard(const Run& run) {
  const sim::WorldDef& world = run.Settings().world;
  onboard_every_ = run.Settings().render.onboard_every;
  for (const std::string& id : options_.onboard.value_or(run.Settings().render.onboard)) {
    const auto robot = std::find_if(world.robots.begin(), world.robots.end(),
                                    [&](const sim::RobotDef& r) { return r.id == id; });
    if (robot == world.robots.end()) throw std::invalid_argument("onboard images: no robot " + id);
    for (const sim::DeviceDef& d : world.robot_types.at(robot->type).devices) {
      if (d.kind != "camera") continue;
      onboard_cameras_.push_back({static_cast<int>(robot - world.robots.begin()), id, d});
      if (onboard_cameras_.back().camera.name.empty()) onboard_cameras_.back().camera.name = "camera";
    }
  }
  if (!onboard_cameras_.empty()) onboard_ = std::make_unique<sim::RenderedCameras>(world);
}

void RunOutput::WriteOnboard(const Run& run, double t) {
  for (const OnboardCamera& c : onboard_cameras_) {
    const std::string name = OnboardName(c.robot_id, c.camera.name, t);
    const std::filesystem::path path = std::filesystem::path(recorder_.staging_dir()) / name;
    std::filesystem::create_directories(path.parent_path());
    sim::WritePng(path.string(), onboard_->Render(c.robot, c.camera, run.World().Bodies()));
    onboard_files_.push_back(name);
  }
  next_onboard_ = std::max(next_onboard_,
                           static_cast<std::int64_t>(std::floor((t + kSlack) / onboard_every_)));
  while (static_cast<double>(next_onboard_) * onboard_every_ <= t + kSlack) ++next_onboard_;
}

RunOutput::~RunOutput() = default;

void RunOutput::OnEvent(const Run& /*run*/, const RunEvent& event) {
  recorder_.Event(event.time, event.type, event.fields);
}

// The first instant, every snapshot_every seconds, each snapshots_at
// instant, and the last instant (OnStep).
bool RunOutput::SnapshotDue(double t) const {
  if (next_at_ < snapshots_at_.size() && snapshots_at_[next_at_] <= t + kSlack) return true;
  return snapshot_every_ > 0 && static_cast<double>(next_every_) * snapshot_every_ <= t + kSlack;
}

bool RunOutput::FrameDue(double t) const {
  return video_ && t + kSlack >= static_cast<double>(next_frame_) / video_fps_;
}

void RunOutput::OnStep(const Run& run) {
  const double t = run.Time();
  recorder_.Record(t, run.World().Bodies());
  // Trails get a point every step, not only at drawn frames.
  memory_.Sample(run.World(), static_cast<int>(run.Settings().world.robots.size()), t,
                 run.Settings().render.trails);
  const bool first = run.StepIndex() == 0;
  const bool last = run.Done();
  if (onboard_ && (first || last || static_cast<double>(next_onboard_) * onboard_every_ <= t + kSlack)) {
    WriteOnboard(run, t);
  }
  const bool snapshot = first || last || SnapshotDue(t);
  const bool frame = FrameDue(t);
  if (!snapshot && !frame) return;
  const sim::Image image = renderer_.Render(run.Settings().world, run.World().Bodies(),
                                            MakeOverlay(run.Settings(), run.Sensors(), run.World(), t,
                                                        run.Tasks(), &memory_));
  if (snapshot) {
    recorder_.WriteSnapshot(t, image);
    while (next_at_ < snapshots_at_.size() && snapshots_at_[next_at_] <= t + kSlack) ++next_at_;
    if (snapshot_every_ > 0) {
      // The next multiple after t: computed (a long run at a small interval
      // would count for long), then stepped past what round-off left due.
      next_every_ = std::max(next_every_,
                             static_cast<std::int64_t>(std::floor((t + kSlack) / snapshot_every_)));
      while (static_cast<double>(next_every_) * snapshot_every_ <= t + kSlack) ++next_every_;
    }
  }
  if (frame) {
    recorder_.AddVideoFrame(image);
    while (static_cast<double>(next_frame_) / video_fps_ <= t + kSlack) ++next_frame_;
  }
}

void RunOutput::OnFinish(const Run& run, const RunResult& r) {
  if (run.Tasks() != nullptr) {
    sim::JsonValue list = sim::JsonValue::Array();
    for (const behaviors::TaskRecord& t : r.tasks) list.Push(TaskRecordJson(t));
    recorder_.SetSection("tasks", std::move(list));
    // `tasks` stays a list (readers index it); its tally sits beside it.
    sim::JsonValue tally = sim::JsonValue::Object();
    for (const std::string& name : FaultCountNames()) tally.Set(name, FaultCount(*r.counts, name));
    recorder_.SetSection("task_counts", std::move(tally));
    // Jams (behaviors/jam_monitor.h): robots by id, the yield rule's tasks by id.
    sim::JsonValue jams = sim::JsonValue::Array();
    for (const behaviors::JamRecord& j : run.Tasks()->Jams()) {
      std::vector<std::string> robots, yielding, aside;
      for (int i : j.robots) robots.push_back(run.Settings().world.robots[i].id);
      for (int i : j.aside) aside.push_back(run.Settings().world.robots[i].id);
      for (int t : j.yielding) yielding.push_back(r.tasks[t].id);
      jams.Push(sim::JsonValue::Object(
          {{"id", j.id}, {"robots", StringList(robots)}, {"place", sim::JsonValue::Array({j.place.x, j.place.y})},
           {"start", j.start}, {"detected_at", j.detected_at}, {"end", j.end}, {"cause", j.cause},
           {"goes_on", j.goes_on >= 0 ? r.tasks[j.goes_on].id : ""}, {"yielding", StringList(yielding)},
           {"aside", StringList(aside)}, {"resolution", j.resolution}}));
    }
    recorder_.SetSection("jams", std::move(jams));
    recorder_.SetSection("method", r.method);
  }
  if (onboard_) recorder_.SetSection("onboard", StringList(onboard_files_));
  recorder_.SetSection("expectations", CriteriaJson(r.criteria));
  recorder_.SetSection("passed", r.passed);
  const double wall = r.wall_seconds;
  recorder_.SetSection(
      "timing", sim::JsonValue::Object({{"wall_seconds", wall},
                                        {"real_time_factor", wall > 0 ? r.simulated / wall : 0.0},
                                        {"phases", PhaseJson(r.phases)},
                                        {"note", "wall-clock figures: not part of the deterministic result"}}));
  recorder_.Commit();
}

}  // namespace coalesce::live
