#include "tools/cli/overlay.h"

#include <set>
#include <string>
#include <utility>
#include <vector>

namespace coalesce::cli {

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

}  // namespace coalesce::cli
