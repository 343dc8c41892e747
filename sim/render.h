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
#include "sim/render_view.h"
#include "sim/text.h"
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

// What a field of view belongs to: each kind has its own color in the
// palette (FieldColor) and its own legend entry.
enum class FieldKind { kFiducial, kCamera, kLaser, kSonar, kOther };

// A sensor's field of view drawn as a translucent wedge: apex at the device
// mount, centred on the mount heading, opening `fov_deg`, radius `range`.
// fov_deg >= 360 draws a full disc. `beams` (bearing [rad, device frame],
// measured range [m]) are drawn as rays from the apex, as a laser or sonar
// reports them.
struct FovWedge {
  int robot = 0;          // index into WorldDef::robots (BodyState::index of a robot)
  Pose2 mount;            // device pose in the robot body frame [m, rad]
  double fov_deg = 60;    // [deg]
  double range = 1;       // [m]
  ColorA color{60, 120, 255, 60};
  FieldKind kind = FieldKind::kOther;
  std::vector<Vec2> beams{};  // (bearing, range) per beam; empty: no rays
};

// A straight segment between the origins of two bodies, e.g. a fiducial
// sensor on body_a seeing body_b.
struct SightLine {
  int body_a = 0;         // index into the bodies vector passed to Render
  int body_b = 0;
  ColorA color{0, 150, 0, 255};
};

// A line from a robot to a world point (a task's place), the point marked
// with a small cross and `label` written beside it (placed off the bodies).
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

// Where a task stands, for its mark: announced and waiting for a coalition,
// being carried out, or judged. Judged marks stay on every later frame.
enum class TaskOutcome { kPending, kActive, kSucceeded, kFailed };

// What a task's place looks like on the floor.
enum class TaskArea {
  kNone,    // a point only (a navigate goal): a cross
  kGoal,    // a goal area (forage, cleanup): a translucent disc of `radius`
  kWatch,   // a watched circle (sentry): a dashed circle of `radius`
};

// One task drawn at its place: the area, the posts its members hold, the
// instant an intruder was reported and the outcome mark (a tick for
// succeeded, a cross for failed) with `label` beside it.
struct TaskMark {
  std::string label;      // e.g. "forage1 succeeded"
  Vec2 place;             // world frame [m]
  bool has_place = false; // false: only posts (and the label at the first post)
  TaskArea area = TaskArea::kNone;
  double radius = 0;      // [m], of kGoal and kWatch
  std::vector<Vec2> posts{};  // navigate posts, world frame [m]
  TaskOutcome outcome = TaskOutcome::kPending;
  ColorA color{0, 114, 178, 255};  // the coalition's color
  bool detected = false;  // an intruder was reported at `detection`
  Vec2 detection;         // world frame [m]
};

// A robot's recent path, oldest point first, drawn fading towards the oldest.
struct Trail {
  int robot = 0;            // index into WorldDef::robots
  std::vector<Vec2> points{};  // world frame [m]
  ColorA color{80, 80, 80, 200};
};

// The symbol a legend entry shows beside its text.
enum class LegendSymbol {
  kRobot,        // a filled body in `color`
  kField,        // a translucent wedge in `color`
  kLine,         // a line: sight lines, member-to-task lines
  kGoalArea,     // TaskArea::kGoal
  kWatchCircle,  // TaskArea::kWatch
  kPost,         // a navigate post
  kDetection,    // the instant an intruder was reported
  kSucceeded,    // the succeeded mark
  kFailed,       // the failed mark
  kFailedRobot,  // a failed robot's marking
  kTrail,        // a trail
};

struct LegendEntry {
  LegendSymbol symbol = LegendSymbol::kRobot;
  ColorA color;
  std::string text;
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
  std::vector<TaskMark> tasks;
  // Robots marked failed (index into WorldDef::robots): hatched, crossed and
  // outlined in the failure color, whatever robot_colors says.
  std::vector<int> failed_robots;
  std::vector<Trail> trails;
  // The legend's entries, drawn in the panel RenderOptions::legend reserves;
  // empty: DefaultLegend(def, overlay).
  std::vector<LegendEntry> legend;
  // Simulated time [s] written in the top-left corner ("t = 12.50 s");
  // negative: not written.
  double time = -1;
};

// The colour-blind-safe palette of Okabe and Ito (2008), used for
// coalitions, fields and marks: distinguishable under the common forms of
// colour-vision deficiency; marks also differ in shape.
namespace palette {
inline constexpr Color kOrange{230, 159, 0};
inline constexpr Color kSkyBlue{86, 180, 233};
inline constexpr Color kBluishGreen{0, 158, 115};
inline constexpr Color kYellow{240, 228, 66};
inline constexpr Color kBlue{0, 114, 178};
inline constexpr Color kVermillion{213, 94, 0};
inline constexpr Color kReddishPurple{204, 121, 167};
inline constexpr Color kBlack{0, 0, 0};
// Coalition k is drawn in Coalition(k): the palette without black.
Color Coalition(int k);
// The fill of each field kind (translucent, alpha below).
Color Field(FieldKind kind);
inline constexpr Color kSucceeded = kBluishGreen;
inline constexpr Color kFailed = kVermillion;
inline constexpr Color kDetection = kYellow;
}  // namespace palette

// A field's wedge color at the opacity the overlay draws fields with.
ColorA FieldColor(FieldKind kind);
const char* FieldKindName(FieldKind kind);

// The legend of a frame when the overlay gives none: the robot types of
// `def` with their colors, each field kind in `overlay`, and each kind of
// task mark, failed robot and trail it holds.
std::vector<LegendEntry> DefaultLegend(const WorldDef& def, const RenderOverlay& overlay);

struct RenderOptions {
  int width = 640;        // [px]
  int height = 480;       // [px]
  int margin = 28;        // [px] kept free around the arena and its walls
  // Pixels per metre; 0: the largest that fits the arena into the image.
  double pixels_per_metre = 0;
  int font_px = 14;       // em size of labels and the time [px]
  int id_font_px = 11;    // em size of robot ids [px]
  std::string font_path = kDefaultFontPath;  // missing: the bitmap font (Renderer::text_error)
  bool robot_ids = true;  // write each robot's id beside it
  bool antialias = true;  // coverage-faded edges on every shape
  // A panel of legend_width px on the right of the image holds the legend;
  // the arena is fitted into what is left, so the legend covers nothing.
  bool legend = false;
  int legend_width = 150;  // [px]
  Color background{225, 225, 225};
  Color floor{250, 250, 244};
  Color wall{60, 60, 70};
  // kPerspective: the frame is MuJoCo's perspective view from `camera`
  // (sim/mujoco_render.h) instead of the top-down drawing: the bodies in
  // their colours (robot_colors apply), lit from above, failed robots grey
  // with the failure cross on their roofs and task areas on the floor
  // (MuJoCo decor, so bodies hide them), under the 2-D marks (outcomes,
  // posts, detections), labels placed off the projected bodies, the time
  // and the legend panel, as from above. No fields, sight lines or trails.
  // Works on either engine (the model is built from the definition, for
  // drawing only).
  RenderView view = RenderView::kTopDown;
  PerspectiveCamera camera;
  // Multisamples per pixel and shadow map size (0: no shadows) of the
  // perspective view. llvmpipe here, 640x480, 100 robots: 4.5 ms CPU a frame
  // as set, 14 ms with a 1024 map, 34 ms with 4 samples as well
  // (tools/bench/results/render.txt). Shadows are off: at 1024 the floor of
  // a 10 m arena shows shadow acne (dotted self-shadowing).
  int perspective_samples = 0;
  int perspective_shadow_size = 0;
};

// The image size [px] that shows `arena` (with its walls) at `ppm` pixels
// per metre inside `options`' margins and legend panel.
void FitImageToScale(const ArenaDef& arena, double ppm, RenderOptions* options);

// The shapes of one frame (draw_list.h).
class DrawList;
class MujocoRenderer;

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
  // Why the TrueType font could not be loaded and the bitmap font is used
  // ("" when FreeType text works); callers print it once as a warning.
  const std::string& text_error() const { return text_->error(); }
  TextRenderer& text() { return *text_; }
  // Where the last frame's labels (task labels, point-line labels, robot
  // ids, free labels) were placed [px].
  const std::vector<PixelBox>& label_boxes() const { return label_boxes_; }
  // The legend panel of a frame [px]; empty when options().legend is off.
  PixelBox LegendPanel() const;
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
  void SetUpFrame();
  // The frame's parts, in drawing order (render.cc).
  struct Frame;
  void DrawFloorAndWalls(Frame& f);
  void DrawTaskAreas(Frame& f);
  void DrawTrails(Frame& f);
  void DrawFields(Frame& f);
  void DrawBodies(Frame& f);
  void DrawFailedRobots(Frame& f);
  void DrawLines(Frame& f);
  void DrawTaskMarks(Frame& f);
  void DrawScaleBarAndTime(Frame& f);
  void DrawTime(Frame& f);
  // The perspective view's parts: MuJoCo's picture under the 2-D marks.
  void DrawScenePixels(const Image& scene);
  void AddProjectedBodies(Frame& f);
  void DrawLegend(Frame& f);
  void PlaceLabels(Frame& f);
  void Submit();
  Image ReadBack(const Frame& f);
  Image RenderPerspective(const WorldDef& def, const std::vector<BodyState>& bodies,
                          const RenderOverlay& overlay);

  RenderOptions options_;
  void* context_ = nullptr;              // OSMesaContext
  std::vector<std::uint8_t> buffer_;     // RGBA, bottom row first
  std::unique_ptr<DrawList> draw_list_;  // the frame's shapes, storage reused between frames
  std::unique_ptr<TextRenderer> text_;   // glyphs cached across frames
  std::vector<PixelBox> label_boxes_;
  unsigned int gl_buffer_ = 0;           // vertex buffer object, lives with the context
  std::size_t gl_capacity_ = 0;          // [bytes] allocated in gl_buffer_
  std::string gl_info_;
  std::unique_ptr<MujocoRenderer> perspective_;  // built at the first perspective frame
  std::string perspective_world_;                // the name of the world it was built for
  std::vector<std::uint8_t> scene_rows_;         // its picture bottom row first, for glDrawPixels
};


}  // namespace coalesce::sim

#endif  // COALESCE_SIM_RENDER_H_
