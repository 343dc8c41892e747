// Which view a frame is drawn in, and the scenario keys that choose it
// (`render: {view: perspective, camera: {...}}`, worlds/README.md). Kept
// apart from render.h so a scenario reader needs no GL header.
#ifndef COALESCE_SIM_RENDER_VIEW_H_
#define COALESCE_SIM_RENDER_VIEW_H_

#include <string>
#include <vector>

#include "sim/yaml_file.h"

namespace coalesce::sim {

// A point or direction in the world, z up [m].
struct Point3 {
  double x = 0;
  double y = 0;
  double z = 0;
};

// The top-down 2-D renderer (sim/render.h) or MuJoCo's perspective view
// (sim/mujoco_render.h).
enum class RenderView { kTopDown, kPerspective };

// Where the perspective view looks from. Two forms:
// - orbit (MuJoCo's free camera): from `distance` away from `look_at`, in
//   the direction given by `azimuth` (about z from +x: 90 looks north, along
//   +y) and `elevation` (negative: from above);
// - pose: from `position` towards `look_at` (has_position).
// Defaults: look_at the arena's centre on the floor, azimuth 90, elevation
// -50, and the distance that fits the arena with its walls into the image.
struct PerspectiveCamera {
  double azimuth = 90;     // [deg]
  double elevation = -50;  // [deg], in [-89, 89]
  double distance = 0;     // [m]; 0: fit the arena
  Point3 look_at;
  bool look_at_given = false;  // false: the arena's centre
  Point3 position;
  bool has_position = false;
  double fovy = 45;        // [deg], vertical field of view
};

// The keys of the render section read here.
const std::vector<std::string>& RenderViewKeys();

// Reads `render.view` (top_down | perspective) and `render.camera`
// ({azimuth, elevation, distance, look_at, fovy} or {position, look_at,
// fovy}) from the render section `render`; bad input fails at its node.
void ReadRenderView(const Node& render, RenderView* view, PerspectiveCamera* camera);

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_RENDER_VIEW_H_
