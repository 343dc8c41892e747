// What a run draws on its snapshots and video frames: the renderer's
// options from the scenario's `render:` keys and, per frame, the overlay
// (coalition colours, device fields, sight lines, task areas and outcomes,
// failed robots, trails, the legend) built from the live state. Plain data
// for sim::Renderer; the run loop calls these.
#ifndef COALESCE_BEHAVIORS_LIVE_OVERLAY_H_
#define COALESCE_BEHAVIORS_LIVE_OVERLAY_H_

#include <deque>
#include <map>
#include <vector>

#include "behaviors/live/scenario_file.h"
#include "behaviors/task_manager.h"
#include "sim/render.h"
#include "sim/sensors.h"
#include "sim/video.h"
#include "sim/world.h"

namespace coalesce::live {

// The renderer's options for scenario `s` (render: width, height,
// pixels_per_metre, legend, antialias, ids, font_size).
sim::RenderOptions MakeRenderOptions(const Scenario& s);
// The video encoder's options (render: video_fps, video_preset, video_crf).
sim::VideoOptions MakeVideoOptions(const Scenario& s);

// What an overlay remembers between frames: each robot's recent positions
// (for `render: {trails: S}`) and where each sentry task's intruder was when
// its detection was first seen. Optional: without it, no trails are drawn
// and a detection is marked where the intruder is now.
class OverlayMemory {
 public:
  // Records every robot's position at `time` [s] and forgets those older
  // than `seconds`; call it every step (or every frame: trails then have
  // one point per frame). No-op when seconds <= 0.
  void Sample(const sim::World& world, int robots, double time, double seconds);
  // Oldest first, world frame [m].
  const std::deque<std::pair<double, sim::Vec2>>& TrailOf(int robot) const;
  // The position remembered for task `task`'s detection, or nullptr.
  const sim::Vec2* Detection(int task) const;
  void RememberDetection(int task, sim::Vec2 where) { detections_.emplace(task, where); }

 private:
  std::vector<std::deque<std::pair<double, sim::Vec2>>> trails_;
  std::map<int, sim::Vec2> detections_;
  double last_sample_ = -1;
};

// The overlay of the frame at simulated `time` [s]: robots serving a task in
// their coalition's palette colour with a labelled line to its place; every
// enabled device's field (fiducial, camera, laser with its measured beams,
// sonar) as `render: {fov, fields}` asks; fiducial sight lines and
// localization links; each announced task's area (goal disc, watched
// circle, posts), the detection moment and, once judged, its succeeded or
// failed mark, which stays; failed robots; trails from `memory`; and a
// legend that stays the same through the run. `tasks` and `memory` may be null.
sim::RenderOverlay MakeOverlay(const Scenario& s, const sim::SensorSystem& sensors, const sim::World& world,
                               double time, const behaviors::TaskManager* tasks, OverlayMemory* memory = nullptr);

// The legend of scenario `s`: its robot types, the field kinds it draws,
// and the task marks its task types can produce.
std::vector<sim::LegendEntry> ScenarioLegend(const Scenario& s);

}  // namespace coalesce::live

#endif  // COALESCE_BEHAVIORS_LIVE_OVERLAY_H_
