// Off-screen top-down rendering of a world with OSMesa (software OpenGL,
// fixed-function pipeline fed from vertex arrays, no display needed). The
// renderer draws from the read-only definition, the live body states and an
// overlay of analysis marks; it never sees an engine.
#ifndef COALESCE_SIM_RENDER_H_
#define COALESCE_SIM_RENDER_H_

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "sim/geometry.h"
#include "sim/image.h"
#include "sim/world.h"
#include "sim/world_def.h"

namespace coalesce::sim {

// A color with opacity, for translucent overlay marks (alpha 255: opaque).
struct ColorA {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
  std::uint8_t a = 255;
};

// A sensor's field of view drawn as a translucent wedge: apex at the device
// mount, centred on the mount heading, opening `fov_deg`, radius `range`.
// fov_deg >= 360 draws a full disc.
struct FovWedge {
  int robot = 0;          // index into WorldDef::robots (BodyState::index of a robot)
  Pose2 mount;            // device pose in the robot body frame [m, rad]
  double fov_deg = 60;    // [deg]
  double range = 1;       // [m]
  ColorA color{60, 120, 255, 60};
};

// A straight segment between the origins of two bodies, e.g. a fiducial
// sensor on body_a seeing body_b.
struct SightLine {
  int body_a = 0;         // index into the bodies vector passed to Render
  int body_b = 0;
  ColorA color{0, 150, 0, 255};
};

// A line from a robot to a world point (a task's place), the point marked
// with a small cross and `label` written beside it.
struct PointLine {
  int robot = 0;          // index into WorldDef::robots
  Vec2 point;             // world frame [m]
  std::string label;
  ColorA color{170, 0, 170, 255};
};

// Text anchored at a world point (its top-left corner at the point).
struct TextLabel {
  Vec2 position;          // world frame [m]
  std::string text;
  ColorA color{20, 20, 20, 255};
};

// Everything drawn on top of the bodies. Empty by default: a plain snapshot.
struct RenderOverlay {
  // Replaces a robot's fill color (key: index into WorldDef::robots), e.g. to
  // color coalitions.
  std::map<int, Color> robot_colors;
  std::vector<FovWedge> fov_wedges;
  std::vector<SightLine> sight_lines;
  std::vector<PointLine> point_lines;
  std::vector<TextLabel> labels;
  // Simulated time [s] written in the top-left corner ("t = 12.50 s");
  // negative: not written.
  double time = -1;
};

struct RenderOptions {
  int width = 640;        // [px]
  int height = 480;       // [px]
  int margin = 28;        // [px] kept free around the arena and its walls
  int text_scale = 2;     // [px per font cell]; glyphs are 5x7 cells
  bool robot_ids = true;  // write each robot's id beside it
  Color background{225, 225, 225};
  Color floor{250, 250, 244};
  Color wall{60, 60, 70};
};

// The shapes of one frame in drawing order (render.cc).
class DrawList;

// Owns one OSMesa RGBA context (with a 24-bit depth buffer), its color
// buffer and the frame's vertex storage, created in the constructor and
// reused for every frame. Not copyable; several renderers may
// live at once (each Render makes its own context current). Not thread-safe.
class Renderer {
 public:
  // Throws std::runtime_error when OSMesa cannot create a context or the size
  // is not positive.
  explicit Renderer(const RenderOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Draws the arena of `def` with the bodies in `bodies` (as World::Bodies()
  // lists them: walls, obstacles, objects, robots) and `overlay`, top-down,
  // x to the right and y up. Returns width x height RGB8, top row first. The
  // same input gives the same pixels.
  Image Render(const WorldDef& def, const std::vector<BodyState>& bodies,
               const RenderOverlay& overlay = {});

  // The pixel (column from the left, row from the top, as fractional
  // coordinates of the pixel grid) where world point `p` lands for arena
  // `arena`. Pixel (i, j) covers [i, i+1) x [j, j+1).
  Vec2 WorldToPixel(const ArenaDef& arena, Vec2 p) const;
  // Pixels per metre for arena `arena`.
  double PixelsPerMetre(const ArenaDef& arena) const;

  const RenderOptions& options() const { return options_; }
  // GL_VERSION and GL_RENDERER of the context, e.g. "4.5 (Compatibility
  // Profile) Mesa 22.3.6 / llvmpipe".
  std::string GlInfo() const { return gl_info_; }

 private:
  struct View {
    double scale = 1;     // px per m
    double origin_x = 0;  // px column of world x = 0
    double origin_y = 0;  // px row (from the top) of world y = 0
  };
  View ComputeView(const ArenaDef& arena) const;
  void MakeCurrent();

  RenderOptions options_;
  void* context_ = nullptr;              // OSMesaContext
  std::vector<std::uint8_t> buffer_;     // RGBA, bottom row first
  std::unique_ptr<DrawList> draw_list_;  // the frame's shapes, storage reused between frames
  std::string gl_info_;
};

// Width in pixels of `text` drawn with the built-in 5x7 font at `scale`.
int TextWidth(const std::string& text, int scale);

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_RENDER_H_
