#include "behaviors/live/overlay.h"

#include <algorithm>
#include <set>
#include <string>

#include "sim/sensor_readings.h"

namespace coalesce::live {
namespace {

// The field kind a device draws as, or kOther for devices without a field.
sim::FieldKind FieldOf(sim::DeviceKind kind) {
  switch (kind) {
    case sim::DeviceKind::kFiducial: return sim::FieldKind::kFiducial;
    case sim::DeviceKind::kCamera: return sim::FieldKind::kCamera;
    case sim::DeviceKind::kLaser: return sim::FieldKind::kLaser;
    case sim::DeviceKind::kSonar: return sim::FieldKind::kSonar;
    default: return sim::FieldKind::kOther;
  }
}

bool DrawsField(const Scenario& s, sim::FieldKind kind) {
  if (!s.render.fov || kind == sim::FieldKind::kOther) return false;
  return std::find(s.render.fields.begin(), s.render.fields.end(), sim::FieldKindName(kind)) != s.render.fields.end();
}

// Field of view and range of a device, as resolved at load.
sim::FovWedge WedgeOf(const sim::DeviceReading& d, int robot) {
  sim::FovWedge w;
  w.robot = robot;
  w.mount = d.def->mount;
  w.kind = FieldOf(d.kind);
  w.color = sim::FieldColor(w.kind);
  // A sonar's fov is one transducer's cone; its transducers ring the body.
  w.fov_deg = d.kind == sim::DeviceKind::kSonar ? 360 : d.def->Attr("fov");
  w.range = d.def->Attr("range");
  // The measured rays, when there is a scan: where the device's beams stop.
  if (d.valid && (d.kind == sim::DeviceKind::kLaser || d.kind == sim::DeviceKind::kSonar)) {
    for (std::size_t i = 0; i < d.scan.bearings.size() && i < d.scan.ranges.size(); ++i) {
      w.beams.push_back({d.scan.bearings[i], d.scan.ranges[i]});
    }
    if (d.scan.max_range > 0) w.range = d.scan.max_range;
  }
  return w;
}

sim::Color CoalitionColor(int task) { return sim::palette::Coalition(task); }

sim::TaskOutcome OutcomeOf(behaviors::TaskState state) {
  switch (state) {
    case behaviors::TaskState::kRunning: return sim::TaskOutcome::kActive;
    case behaviors::TaskState::kSucceeded: return sim::TaskOutcome::kSucceeded;
    case behaviors::TaskState::kFailed: return sim::TaskOutcome::kFailed;
    default: return sim::TaskOutcome::kPending;
  }
}

int BodyOfId(const Scenario& s, const sim::World& world, const std::string& id) {
  for (int r = 0; r < static_cast<int>(s.world.robots.size()); ++r) {
    if (s.world.robots[r].id == id) return world.RobotBody(r);
  }
  for (int o = 0; o < static_cast<int>(s.world.objects.size()); ++o) {
    if (s.world.objects[o].id == id) return world.ObjectBody(o);
  }
  return -1;
}

// Task `t`'s mark: its area, posts, detection and outcome, labelled with its
// id and state.
sim::TaskMark TaskMarkOf(const Scenario& s, const sim::World& world, const behaviors::TaskManager& tasks, int t,
                         OverlayMemory* memory) {
  const behaviors::TaskSpec& spec = tasks.Spec(t);
  const behaviors::TaskRecord& rec = tasks.Records()[t];
  sim::TaskMark m;
  m.outcome = OutcomeOf(rec.state);
  const sim::Color c = CoalitionColor(t);
  m.color = {c.r, c.g, c.b, 255};
  m.posts = spec.posts;
  m.label = spec.id + " " + behaviors::TaskStateName(rec.state);
  if (spec.goal) {
    m.place = *spec.goal;
    m.has_place = true;
    if (spec.type == "forage" || spec.type == "cleanup") m.area = sim::TaskArea::kGoal;
    if (spec.type == "sentry") m.area = sim::TaskArea::kWatch;
    if (m.area != sim::TaskArea::kNone) m.radius = spec.goal_radius;
  } else if (const int body = BodyOfId(s, world, spec.target); body >= 0 && spec.type != "find_entity") {
    // A box push: the mark rides on its box.
    const sim::Pose2& p = world.Bodies()[body].pose;
    m.place = {p.x, p.y};
    m.has_place = true;
  }
  auto detected = rec.measured.find("detected_at");
  if (spec.type == "sentry" && detected != rec.measured.end()) {
    const int body = BodyOfId(s, world, spec.target);
    const sim::Vec2* remembered = memory != nullptr ? memory->Detection(t) : nullptr;
    if (remembered == nullptr && body >= 0) {
      const sim::Pose2& p = world.Bodies()[body].pose;
      if (memory != nullptr) memory->RememberDetection(t, {p.x, p.y});
      m.detection = {p.x, p.y};
      m.detected = true;
    } else if (remembered != nullptr) {
      m.detection = *remembered;
      m.detected = true;
    }
    char at[48];
    std::snprintf(at, sizeof at, ", intruder at %.1f s", detected->second);
    m.label += at;
  }
  return m;
}

void AddTaskLines(const Scenario& s, const sim::World& world, const behaviors::TaskManager& tasks,
                  const std::set<int>& linked, sim::RenderOverlay& o) {
  for (int r = 0; r < static_cast<int>(s.world.robots.size()); ++r) {
    const int t = tasks.DrivingTask(r);
    if (t < 0) continue;
    const sim::Color c = CoalitionColor(t);
    o.robot_colors[r] = c;
    if (linked.count(r)) continue;
    const behaviors::TaskSpec& spec = tasks.Spec(t);  // plan steps are tasks beyond the file's
    const sim::ColorA line{c.r, c.g, c.b, 200};
    if (spec.goal) {
      // The label is the task mark's; the line only joins member and place.
      o.point_lines.push_back({r, *spec.goal, "", line});
    } else if (spec.type == "find_entity") {
      // An information task of a plan: a line to the robot searched for.
      const int body = BodyOfId(s, world, spec.target);
      if (body < 0) continue;
      const sim::Pose2& p = world.Bodies()[body].pose;
      o.point_lines.push_back({r, {p.x, p.y}, spec.id + " " + behaviors::TaskStateName(tasks.Records()[t].state), line});
    }
  }
}

void AddTasks(const Scenario& s, const sim::World& world, const behaviors::TaskManager& tasks,
              const std::set<int>& linked, OverlayMemory* memory, sim::RenderOverlay& o) {
  for (int r = 0; r < static_cast<int>(s.world.robots.size()); ++r) {
    if (tasks.Failed(r)) o.failed_robots.push_back(r);
  }
  AddTaskLines(s, world, tasks, linked, o);
  for (int t = 0; t < static_cast<int>(tasks.Records().size()); ++t) {
    const behaviors::TaskRecord& rec = tasks.Records()[t];
    // Not yet announced tasks are not drawn; judged ones stay.
    if (rec.state == behaviors::TaskState::kPending && rec.announced_at < 0) continue;
    if (tasks.Spec(t).type == "find_entity" && !tasks.Spec(t).goal) continue;  // drawn as its line
    o.tasks.push_back(TaskMarkOf(s, world, tasks, t, memory));
  }
}

void AddFieldsAndSightLines(const Scenario& s, const sim::SensorSystem& sensors, const sim::World& world,
                            sim::RenderOverlay& o) {
  for (int r = 0; r < static_cast<int>(s.world.robots.size()); ++r) {
    for (const sim::DeviceReading& d : sensors.Readings(r).devices) {
      if (d.def == nullptr || !d.enabled) continue;
      if (DrawsField(s, FieldOf(d.kind))) o.fov_wedges.push_back(WedgeOf(d, r));
      if (s.render.sight_lines && d.kind == sim::DeviceKind::kFiducial && d.valid) {
        for (const sim::FiducialDetection& det : d.fiducial.detections) {
          o.sight_lines.push_back({world.RobotBody(r), det.body, sim::ColorA{0, 158, 115, 200}});
        }
      }
    }
  }
}

void AddTrails(const Scenario& s, const OverlayMemory& memory, sim::RenderOverlay& o) {
  for (int r = 0; r < static_cast<int>(s.world.robots.size()); ++r) {
    const auto& trail = memory.TrailOf(r);
    if (trail.size() < 2) continue;
    sim::Trail t;
    t.robot = r;
    auto it = o.robot_colors.find(r);
    const sim::Color base = it != o.robot_colors.end() ? it->second : s.world.robot_types.at(s.world.robots[r].type).color;
    t.color = {static_cast<std::uint8_t>(base.r * 3 / 4), static_cast<std::uint8_t>(base.g * 3 / 4),
               static_cast<std::uint8_t>(base.b * 3 / 4), 220};
    for (const auto& [when, where] : trail) t.points.push_back(where);
    o.trails.push_back(std::move(t));
  }
}

}  // namespace

sim::RenderOptions MakeRenderOptions(const Scenario& s) {
  sim::RenderOptions o;
  o.width = s.render.width;
  o.height = s.render.height;
  o.legend = s.render.legend;
  o.antialias = s.render.antialias;
  o.robot_ids = s.render.ids;
  o.font_px = s.render.font_size;
  o.id_font_px = std::max(6, s.render.font_size - 3);
  o.pixels_per_metre = s.render.pixels_per_metre;
  o.view = s.render.view;
  o.camera = s.render.camera;
  // A scale without a size: the image is as large as the arena needs.
  if (s.render.pixels_per_metre > 0 && !s.render.size_given) {
    sim::FitImageToScale(s.world.arena, s.render.pixels_per_metre, &o);
  }
  return o;
}

sim::VideoOptions MakeVideoOptions(const Scenario& s) {
  sim::VideoOptions v;
  v.fps = s.render.video_fps;
  v.preset = s.render.video_preset;
  v.crf = s.render.video_crf;
  return v;
}

void OverlayMemory::Sample(const sim::World& world, int robots, double time, double seconds) {
  if (seconds <= 0) return;
  // At most 20 points a second: a trail is a picture, not a trajectory.
  if (last_sample_ >= 0 && time - last_sample_ < 0.05 - 1e-9) return;
  last_sample_ = time;
  trails_.resize(robots);
  for (int r = 0; r < robots; ++r) {
    const sim::Pose2& p = world.Bodies()[world.RobotBody(r)].pose;
    trails_[r].push_back({time, {p.x, p.y}});
    while (!trails_[r].empty() && trails_[r].front().first < time - seconds - 1e-9) trails_[r].pop_front();
  }
}

const std::deque<std::pair<double, sim::Vec2>>& OverlayMemory::TrailOf(int robot) const {
  static const std::deque<std::pair<double, sim::Vec2>> kNone;
  return robot >= 0 && robot < static_cast<int>(trails_.size()) ? trails_[robot] : kNone;
}

const sim::Vec2* OverlayMemory::Detection(int task) const {
  auto it = detections_.find(task);
  return it == detections_.end() ? nullptr : &it->second;
}

std::vector<sim::LegendEntry> ScenarioLegend(const Scenario& s) {
  std::vector<sim::LegendEntry> out;
  std::set<std::string> seen;
  for (const sim::RobotDef& r : s.world.robots) {
    if (!seen.insert(r.type).second) continue;
    const sim::Color c = s.world.robot_types.at(r.type).color;
    out.push_back({sim::LegendSymbol::kRobot, {c.r, c.g, c.b, 255}, r.type});
  }
  std::set<sim::FieldKind> kinds;
  for (const sim::RobotDef& r : s.world.robots) {
    for (const sim::DeviceDef& d : s.world.robot_types.at(r.type).devices) {
      const sim::FieldKind k = FieldOf(sim::ParseDeviceKind(d.kind));
      if (DrawsField(s, k)) kinds.insert(k);
    }
  }
  for (sim::FieldKind k : kinds) out.push_back({sim::LegendSymbol::kField, sim::FieldColor(k), sim::FieldKindName(k)});
  if (s.render.sight_lines && kinds.count(sim::FieldKind::kFiducial)) {
    out.push_back({sim::LegendSymbol::kLine, {0, 158, 115, 255}, "fiducial sees"});
  }
  std::set<std::string> types;
  for (const behaviors::TaskSpec& t : s.tasks) types.insert(t.type);
  const sim::ColorA task{0, 114, 178, 255};
  if (!s.tasks.empty()) out.push_back({sim::LegendSymbol::kLine, task, "member to task"});
  if (types.count("forage") || types.count("cleanup")) out.push_back({sim::LegendSymbol::kGoalArea, task, "goal area"});
  if (types.count("sentry")) {
    out.push_back({sim::LegendSymbol::kWatchCircle, task, "watched area"});
    out.push_back({sim::LegendSymbol::kDetection, {240, 228, 66, 255}, "intruder reported"});
  }
  bool posts = false;
  for (const behaviors::TaskSpec& t : s.tasks) posts |= !t.posts.empty();
  if (posts) out.push_back({sim::LegendSymbol::kPost, task, "post"});
  if (!s.tasks.empty()) {
    out.push_back({sim::LegendSymbol::kSucceeded, {0, 158, 115, 255}, "task succeeded"});
    out.push_back({sim::LegendSymbol::kFailed, {213, 94, 0, 255}, "task failed"});
  }
  if (s.has_faults) out.push_back({sim::LegendSymbol::kFailedRobot, {213, 94, 0, 255}, "failed robot"});
  if (s.render.trails > 0) out.push_back({sim::LegendSymbol::kTrail, {80, 80, 80, 220}, "trail"});
  return out;
}

sim::RenderOverlay MakeOverlay(const Scenario& s, const sim::SensorSystem& sensors, const sim::World& world,
                               double time, const behaviors::TaskManager* tasks, OverlayMemory* memory) {
  sim::RenderOverlay o;
  o.time = time;
  // The chains a follower localizes through (follower, the teammate its
  // fiducial fix comes from), drawn with the sight lines; a linked robot
  // shows that link instead of its task line.
  std::vector<std::pair<int, int>> links;
  if (tasks != nullptr && s.render.sight_lines) links = tasks->LocalizationLinks();
  std::set<int> linked;
  for (const auto& link : links) linked.insert(link.first);
  if (tasks != nullptr) AddTasks(s, world, *tasks, linked, memory, o);
  AddFieldsAndSightLines(s, sensors, world, o);
  // Drawn over the plain sight lines.
  for (const auto& [robot, via] : links) {
    o.sight_lines.push_back({world.RobotBody(robot), world.RobotBody(via), sim::ColorA{0, 40, 230, 255}});
  }
  if (memory != nullptr) {
    memory->Sample(world, static_cast<int>(s.world.robots.size()), time, s.render.trails);
    AddTrails(s, *memory, o);
  }
  o.legend = ScenarioLegend(s);
  return o;
}

}  // namespace coalesce::live
