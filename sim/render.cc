#include "sim/render.h"

#define GL_GLEXT_PROTOTYPES 1  // glGenBuffers and friends, exported by libOSMesa
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstddef>
#include <cstring>
#include <set>
#include <stdexcept>

#include "sim/draw_list.h"
#include "sim/mujoco_render.h"
#include "sim/label_layout.h"

#if defined(__SANITIZE_ADDRESS__)
// Mesa's OSMesa keeps each framebuffer it creates on a global list and never
// frees it (a few hundred bytes per context, owned by the library, not us);
// LeakSanitizer in the ASan build would otherwise fail every program that
// renders. Only allocations made inside libOSMesa are exempted.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }
#endif

namespace coalesce::sim {

// ---------------------------------------------------------------------------
// Palette and legend.

namespace palette {
Color Coalition(int k) {
  static constexpr Color kOrder[] = {kVermillion, kBlue, kBluishGreen, kReddishPurple, kOrange, kSkyBlue, kYellow};
  const int n = static_cast<int>(sizeof kOrder / sizeof kOrder[0]);
  return kOrder[((k % n) + n) % n];
}

Color Field(FieldKind kind) {
  switch (kind) {
    case FieldKind::kFiducial: return kBlue;
    case FieldKind::kCamera: return kOrange;
    case FieldKind::kLaser: return kReddishPurple;
    case FieldKind::kSonar: return kBluishGreen;
    case FieldKind::kOther: break;
  }
  return {120, 120, 120};
}
}  // namespace palette

ColorA FieldColor(FieldKind kind) {
  const Color c = palette::Field(kind);
  // Lasers sweep 270 degrees over 8 m: fainter, or they wash the floor out.
  const std::uint8_t alpha = kind == FieldKind::kLaser ? 28 : 45;
  return {c.r, c.g, c.b, alpha};
}

const char* FieldKindName(FieldKind kind) {
  switch (kind) {
    case FieldKind::kFiducial: return "fiducial";
    case FieldKind::kCamera: return "camera";
    case FieldKind::kLaser: return "laser";
    case FieldKind::kSonar: return "sonar";
    case FieldKind::kOther: break;
  }
  return "field";
}

namespace {
ColorA Opaque(Color c) { return {c.r, c.g, c.b, 255}; }
}  // namespace

std::vector<LegendEntry> DefaultLegend(const WorldDef& def, const RenderOverlay& overlay) {
  std::vector<LegendEntry> out;
  std::set<std::string> types;
  for (const RobotDef& r : def.robots) {
    if (!types.insert(r.type).second) continue;
    auto it = def.robot_types.find(r.type);
    if (it != def.robot_types.end()) out.push_back({LegendSymbol::kRobot, Opaque(it->second.color), r.type});
  }
  std::set<FieldKind> kinds;
  for (const FovWedge& w : overlay.fov_wedges) kinds.insert(w.kind);
  for (FieldKind k : kinds) out.push_back({LegendSymbol::kField, FieldColor(k), FieldKindName(k)});
  bool goal = false, watch = false, post = false, ok = false, failed = false, detection = false;
  for (const TaskMark& t : overlay.tasks) {
    goal |= t.area == TaskArea::kGoal;
    watch |= t.area == TaskArea::kWatch;
    post |= !t.posts.empty();
    ok |= t.outcome == TaskOutcome::kSucceeded;
    failed |= t.outcome == TaskOutcome::kFailed;
    detection |= t.detected;
  }
  const ColorA task = Opaque(palette::kBlue);
  if (goal) out.push_back({LegendSymbol::kGoalArea, task, "goal area"});
  if (watch) out.push_back({LegendSymbol::kWatchCircle, task, "watched area"});
  if (post) out.push_back({LegendSymbol::kPost, task, "post"});
  if (detection) out.push_back({LegendSymbol::kDetection, Opaque(palette::kDetection), "intruder reported"});
  if (ok) out.push_back({LegendSymbol::kSucceeded, Opaque(palette::kSucceeded), "task succeeded"});
  if (failed) out.push_back({LegendSymbol::kFailed, Opaque(palette::kFailed), "task failed"});
  if (!overlay.failed_robots.empty()) {
    out.push_back({LegendSymbol::kFailedRobot, Opaque(palette::kFailed), "failed robot"});
  }
  if (!overlay.trails.empty()) out.push_back({LegendSymbol::kTrail, {80, 80, 80, 200}, "trail"});
  return out;
}

void FitImageToScale(const ArenaDef& arena, double ppm, RenderOptions* options) {
  const double wall = arena.walls ? arena.wall_thickness : 0.0;
  const int w = static_cast<int>(std::ceil((arena.width + 2 * wall) * ppm)) + 2 * options->margin +
                (options->legend ? options->legend_width : 0);
  const int h = static_cast<int>(std::ceil((arena.height + 2 * wall) * ppm)) + 2 * options->margin;
  options->width = w;
  options->height = h;
  options->pixels_per_metre = ppm;
}

namespace {

// Mesa's software rasterisers accept 16384 x 16384; larger is a mistake here.
constexpr int kMaxSize = 16384;

constexpr Color kInk{20, 20, 20};

Color Darker(Color c) {
  return {static_cast<std::uint8_t>(c.r * 3 / 5), static_cast<std::uint8_t>(c.g * 3 / 5),
          static_cast<std::uint8_t>(c.b * 3 / 5)};
}

// Black on light fills, white on dark ones (Rec. 601 luma).
Color Contrasting(Color c) {
  const int luma = (299 * c.r + 587 * c.g + 114 * c.b) / 1000;
  return luma > 140 ? Color{25, 25, 25} : Color{255, 255, 255};
}

int CircleSegments(double radius_px) {
  const int n = static_cast<int>(std::ceil(2 * M_PI * radius_px / 3.0));
  return std::clamp(n, 12, 96);
}

// The outline of `shape` at `pose` (world frame, m).
std::vector<Vec2> ShapeOutlineWorld(const Shape& shape, const Pose2& pose, double scale) {
  std::vector<Vec2> out;
  switch (shape.kind) {
    case ShapeKind::kCircle: {
      const int n = CircleSegments(shape.radius * scale);
      out.reserve(n);
      for (int i = 0; i < n; ++i) {
        const double a = 2 * M_PI * i / n;
        out.push_back(ToWorld(pose, {shape.radius * std::cos(a), shape.radius * std::sin(a)}));
      }
      break;
    }
    case ShapeKind::kBox: {
      const double hx = shape.half_extents.x, hy = shape.half_extents.y;
      out = {ToWorld(pose, {-hx, -hy}), ToWorld(pose, {hx, -hy}), ToWorld(pose, {hx, hy}),
             ToWorld(pose, {-hx, hy})};
      break;
    }
    case ShapeKind::kPolygon:
      out.reserve(shape.vertices.size());
      for (const Vec2& v : shape.vertices) out.push_back(ToWorld(pose, v));
      break;
  }
  return out;
}

PixelBox BoundsOf(const std::vector<Vec2>& px) {
  if (px.empty()) return {};
  double x0 = px[0].x, x1 = px[0].x, y0 = px[0].y, y1 = px[0].y;
  for (const Vec2& p : px) {
    x0 = std::min(x0, p.x);
    x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y);
    y1 = std::max(y1, p.y);
  }
  return {static_cast<int>(std::floor(x0)), static_cast<int>(std::floor(y0)), static_cast<int>(std::ceil(x1)),
          static_cast<int>(std::ceil(y1))};
}

PixelBox BoxAround(Vec2 p, int r) {
  const int x = static_cast<int>(std::lround(p.x)), y = static_cast<int>(std::lround(p.y));
  return {x - r, y - r, x + r + 1, y + r + 1};
}

// The part of the line through `p` along `d` inside convex polygon `poly`
// (Cyrus-Beck); false when it misses.
bool ClipToConvex(const std::vector<Vec2>& poly, Vec2 p, Vec2 d, Vec2* a, Vec2* b) {
  double t0 = -1e9, t1 = 1e9;
  Vec2 c{0, 0};
  for (const Vec2& v : poly) c = c + v;
  c = (1.0 / poly.size()) * c;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 e0 = poly[i], e1 = poly[(i + 1) % poly.size()];
    Vec2 n{e1.y - e0.y, -(e1.x - e0.x)};
    if (Dot(n, c - e0) > 0) n = (-1.0) * n;  // outward
    const double num = Dot(n, e0 - p), den = Dot(n, d);
    if (std::abs(den) < 1e-12) {
      if (num < 0) return false;
      continue;
    }
    const double t = num / den;
    if (den > 0) t1 = std::min(t1, t);
    else t0 = std::max(t0, t);
  }
  if (t0 >= t1) return false;
  *a = p + t0 * d;
  *b = p + t1 * d;
  return true;
}

}  // namespace

// Text waiting for the CPU pass after the read-back, in drawing order.
struct TextItem {
  std::string text;
  int size = 14;
  int x = 0, y = 0;  // top-left of the line box [px]
  Color color;
};

// One frame's inputs and what its parts hand on to each other.
struct Renderer::Frame {
  const WorldDef& def;
  const std::vector<BodyState>& bodies;
  const RenderOverlay& overlay;
  View view;
  DrawList& list;
  std::vector<const BodyState*> robot_body;  // by index into def.robots
  std::vector<TextItem> text;
  // Labels still to place: what they name and what they say.
  struct PendingLabel {
    PixelBox anchor;
    std::string text;
    Color color;
    int size;
    bool backdrop;  // a translucent white box behind the text
    bool task;      // a task's label: placed before the others
  };
  std::vector<PendingLabel> labels;
  std::vector<PixelBox> obstacles;  // bodies and marks labels must not cover
  // The perspective view: world points are projected through this camera
  // into the scene's pw x height pixels (null: top-down, through `view`).
  const CameraFrame* camera = nullptr;
  double fovy = 45;  // [deg]
  int pw = 0, ph = 0;

  // The pixel of world point `p` at height `z` [m] (top-down: z is
  // ignored); a point behind the perspective camera lands far off the image.
  Vec2 Px(Vec2 p, double z = 0) const {
    if (camera == nullptr) return {view.origin_x + view.scale * p.x, view.origin_y - view.scale * p.y};
    const Point3 q = ProjectToImage(*camera, fovy, pw, ph, {p.x, p.y, z});
    return q.z > 0 ? Vec2{q.x, q.y} : Vec2{-1e9, -1e9};
  }
  // The perspective view: the box body `b` covers, its footprint and its
  // top projected; empty when part of it is behind the camera.
  PixelBox ProjectedBounds(const BodyState& b) const {
    std::vector<Vec2> px;
    for (const Vec2& p : ShapeOutlineWorld(b.shape, b.pose, 40)) {
      px.push_back(Px(p));
      px.push_back(Px(p, MujocoRenderer::BodyHeight()));
      if (px[px.size() - 2].x < -1e8 || px.back().x < -1e8) return {};
    }
    return BoundsOf(px);
  }
  std::vector<Vec2> PxAll(std::vector<Vec2> pts) const {
    for (Vec2& p : pts) p = Px(p);
    return pts;
  }
  void IndexRobots() {
    for (const BodyState& b : bodies) {
      if (b.kind != BodyKind::kRobot || b.index < 0) continue;
      if (static_cast<std::size_t>(b.index) >= robot_body.size()) robot_body.resize(b.index + 1, nullptr);
      robot_body[b.index] = &b;
    }
  }
  const BodyState* Robot(int i) const {
    return i >= 0 && static_cast<std::size_t>(i) < robot_body.size() ? robot_body[i] : nullptr;
  }
};

Renderer::Renderer(const RenderOptions& options) : options_(options) {
  if (options_.width <= 0 || options_.height <= 0 || options_.width > kMaxSize ||
      options_.height > kMaxSize) {
    throw std::runtime_error("renderer: image size must be within 1.." +
                             std::to_string(kMaxSize) + ", got " +
                             std::to_string(options_.width) + "x" + std::to_string(options_.height));
  }
  options_.font_px = std::max(options_.font_px, 6);
  options_.id_font_px = std::max(options_.id_font_px, 6);
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
  if (ctx == nullptr) throw std::runtime_error("renderer: OSMesaCreateContextExt failed");
  context_ = ctx;
  draw_list_ = std::make_unique<DrawList>();
  text_ = std::make_unique<TextRenderer>(options_.font_path);
  buffer_.assign(static_cast<std::size_t>(options_.width) * options_.height * 4, 0);
  MakeCurrent();
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  gl_info_ = std::string(version ? version : "?") + " / " + (renderer ? renderer : "?");
}

Renderer::~Renderer() {
  if (context_ != nullptr) {
    OSMesaContext ctx = static_cast<OSMesaContext>(context_);
    if (OSMesaGetCurrentContext() == ctx) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(ctx);
  }
}

void Renderer::MakeCurrent() {
  if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(context_), buffer_.data(), GL_UNSIGNED_BYTE,
                         options_.width, options_.height)) {
    throw std::runtime_error("renderer: OSMesaMakeCurrent failed");
  }
}

PixelBox Renderer::LegendPanel() const {
  if (!options_.legend) return {};
  const int x0 = std::max(0, options_.width - options_.legend_width);
  return {x0, 0, options_.width, options_.height};
}

Renderer::View Renderer::ComputeView(const ArenaDef& arena) const {
  const double wall = arena.walls ? arena.wall_thickness : 0.0;
  const double span_x = std::max(arena.width + 2 * wall, 1e-6);
  const double span_y = std::max(arena.height + 2 * wall, 1e-6);
  const double panel = options_.legend ? options_.legend_width : 0;
  const double free_x = std::max(options_.width - panel - 2.0 * options_.margin, 1.0);
  const double free_y = std::max(options_.height - 2.0 * options_.margin, 1.0);
  View v;
  v.scale = options_.pixels_per_metre > 0 ? options_.pixels_per_metre : std::min(free_x / span_x, free_y / span_y);
  // Centred in the part of the image left of the legend panel.
  v.origin_x = 0.5 * (options_.width - panel) - v.scale * 0.5 * arena.width;
  v.origin_y = 0.5 * options_.height + v.scale * 0.5 * arena.height;
  return v;
}

Vec2 Renderer::WorldToPixel(const ArenaDef& arena, Vec2 p) const {
  const View v = ComputeView(arena);
  return {v.origin_x + v.scale * p.x, v.origin_y - v.scale * p.y};
}

double Renderer::PixelsPerMetre(const ArenaDef& arena) const { return ComputeView(arena).scale; }

// ---------------------------------------------------------------------------
// The parts of a frame.

void Renderer::DrawFloorAndWalls(Frame& f) {
  const ArenaDef& arena = f.def.arena;
  // Nothing lies under the floor and the walls: drawn unblended.
  f.list.SetBlend(false);
  const bool aa = f.list.antialias();
  f.list.SetAntialias(false);
  const Vec2 a = f.Px({0, 0}), b = f.Px({arena.width, arena.height});
  f.list.FillRect(a.x, b.y, b.x, a.y, Opaque(options_.floor));
  bool have_walls = false;
  for (const BodyState& body : f.bodies) have_walls |= body.kind == BodyKind::kWall;
  // Walls: the backend's wall bodies when it lists them, else the frame the
  // definition describes (walls lie outside the arena rectangle).
  if (have_walls) {
    for (const BodyState& body : f.bodies) {
      if (body.kind != BodyKind::kWall) continue;
      f.list.FillPolygon(f.PxAll(ShapeOutlineWorld(body.shape, body.pose, f.view.scale)), Opaque(options_.wall));
    }
  } else if (arena.walls) {
    const double t = arena.wall_thickness, aw = arena.width, ah = arena.height;
    auto rect = [&](double x0, double y0, double x1, double y1) {
      const Vec2 p = f.Px({x0, y0}), q = f.Px({x1, y1});
      f.list.FillRect(p.x, q.y, q.x, p.y, Opaque(options_.wall));
    };
    rect(-t, -t, aw + t, 0);
    rect(-t, ah, aw + t, ah + t);
    rect(-t, 0, 0, ah);
    rect(aw, 0, aw + t, ah);
  }
  f.list.SetAntialias(aa);
  f.list.SetBlend(true);
}

void Renderer::DrawTaskAreas(Frame& f) {
  for (const TaskMark& t : f.overlay.tasks) {
    if (!t.has_place || t.radius <= 0) continue;
    const Vec2 c = f.Px(t.place);
    const double r = t.radius * f.view.scale;
    ColorA edge = t.color;
    edge.a = 230;
    if (t.area == TaskArea::kGoal) {
      // A goal area: tinted floor inside a solid rim.
      std::vector<Vec2> disc;
      const int n = CircleSegments(r);
      for (int i = 0; i < n; ++i) disc.push_back({c.x + r * std::cos(2 * M_PI * i / n), c.y + r * std::sin(2 * M_PI * i / n)});
      f.list.FillPolygon(disc, {t.color.r, t.color.g, t.color.b, 40});
      f.list.StrokeLoop(disc, 2.0, edge);
    } else if (t.area == TaskArea::kWatch) {
      // A watched circle: dashed, the floor left clear to show intruders.
      f.list.DashedCircle(c, r, 2.0, std::max(12, static_cast<int>(r / 6)), 0.55, edge);
    }
  }
}

void Renderer::DrawTrails(Frame& f) {
  for (const Trail& t : f.overlay.trails) {
    const std::size_t n = t.points.size();
    for (std::size_t i = 1; i < n; ++i) {
      // Older segments fade: alpha grows linearly from the oldest point.
      ColorA c = t.color;
      c.a = static_cast<std::uint8_t>(t.color.a * (0.15 + 0.85 * i / (n - 1)));
      f.list.Segment(f.Px(t.points[i - 1]), f.Px(t.points[i]), 2.0, c);
    }
  }
}

void Renderer::DrawFields(Frame& f) {
  const int h = options_.height;
  {
    // Clipped to the floor: the walls stop every sensor.
    const Vec2 a = f.Px({0, 0}), b = f.Px({f.def.arena.width, f.def.arena.height});
    const int x0 = static_cast<int>(std::lround(a.x)), x1 = static_cast<int>(std::lround(b.x));
    const int top = static_cast<int>(std::lround(b.y)), bottom = static_cast<int>(std::lround(a.y));
    // GL counts scissor rows from the bottom of the image.
    glScissor(x0, h - bottom, std::max(0, x1 - x0), std::max(0, bottom - top));
  }
  f.list.SetScissor(true);
  for (const FovWedge& w : f.overlay.fov_wedges) {
    const BodyState* r = f.Robot(w.robot);
    if (r == nullptr || w.range <= 0 || w.fov_deg <= 0) continue;
    const Vec2 apex = ToWorld(r->pose, {w.mount.x, w.mount.y});
    const double heading = r->pose.theta + w.mount.theta;
    const double fov = std::min(w.fov_deg, 360.0) * M_PI / 180.0;
    const int n = std::max(2, static_cast<int>(std::ceil(CircleSegments(w.range * f.view.scale) * fov / (2 * M_PI))));
    std::vector<Vec2> fan;
    fan.reserve(n + 2);
    if (w.fov_deg < 360) fan.push_back(f.Px(apex));
    for (int i = 0; i <= n; ++i) {
      const double a = heading - fov / 2 + fov * i / n;
      fan.push_back(f.Px({apex.x + w.range * std::cos(a), apex.y + w.range * std::sin(a)}));
    }
    if (w.fov_deg >= 360) fan.pop_back();  // the closing point repeats the first
    f.list.FillPolygon(fan, w.color);
    // Measured rays, as the device reports them, darker than the fan.
    const ColorA ray{w.color.r, w.color.g, w.color.b, static_cast<std::uint8_t>(std::min(255, w.color.a * 4 + 60))};
    for (const Vec2& beam : w.beams) {
      const double a = heading + beam.x;
      f.list.Segment(f.Px(apex), f.Px({apex.x + beam.y * std::cos(a), apex.y + beam.y * std::sin(a)}), 1.2, ray);
    }
  }
  f.list.SetScissor(false);
}

void Renderer::DrawBodies(Frame& f) {
  std::set<int> failed(f.overlay.failed_robots.begin(), f.overlay.failed_robots.end());
  for (const BodyState& b : f.bodies) {
    if (b.kind == BodyKind::kWall) continue;
    Color fill = b.color;
    const bool is_failed = b.kind == BodyKind::kRobot && failed.count(b.index) > 0;
    if (b.kind == BodyKind::kRobot) {
      auto it = f.overlay.robot_colors.find(b.index);
      if (it != f.overlay.robot_colors.end()) fill = it->second;
    }
    if (is_failed) fill = {200, 200, 200};  // under the hatch; the failure color is the marking's
    const std::vector<Vec2> outline = f.PxAll(ShapeOutlineWorld(b.shape, b.pose, f.view.scale));
    f.list.FillBordered(outline, Opaque(fill), Opaque(Darker(fill)), 1.5);
    f.obstacles.push_back(BoundsOf(outline));
    if (b.kind != BodyKind::kRobot || is_failed) continue;
    // The heading mark: a wedge from just ahead of the centre to near the
    // front edge, so the centre pixel keeps the robot's color.
    // Inside the body its hard edge is two pixels at most: not worth a fringe.
    const Vec2 half = HalfExtents(b.shape);
    const bool aa = f.list.antialias();
    f.list.SetAntialias(false);
    f.list.FillPolygon({f.Px(ToWorld(b.pose, {0.15 * half.x, -0.55 * half.y})), f.Px(ToWorld(b.pose, {0.85 * half.x, 0})),
                        f.Px(ToWorld(b.pose, {0.15 * half.x, 0.55 * half.y}))},
                       Opaque(Contrasting(fill)));
    f.list.SetAntialias(aa);
  }
}

void Renderer::DrawFailedRobots(Frame& f) {
  const ColorA red = Opaque(palette::kFailed);
  for (int index : f.overlay.failed_robots) {
    const BodyState* b = f.Robot(index);
    if (b == nullptr) continue;
    const std::vector<Vec2> outline = f.PxAll(ShapeOutlineWorld(b->shape, b->pose, f.view.scale));
    const PixelBox box = BoundsOf(outline);
    // A hatch of dark diagonals clipped to the body: "out of service" even
    // in grey-scale print.
    for (int k = -box.Height(); k < box.Width(); k += 5) {
      Vec2 a, c;
      if (ClipToConvex(outline, {static_cast<double>(box.x0 + k), static_cast<double>(box.y0)}, {1, 1}, &a, &c)) {
        f.list.Segment(a, c, 1.2, {60, 60, 60, 220});
      }
    }
    f.list.StrokeLoop(outline, 3.0, red);
    // A cross through the body, corner to corner.
    const Vec2 half = HalfExtents(b->shape);
    const double hx = 0.8 * half.x, hy = 0.8 * half.y;
    f.list.Segment(f.Px(ToWorld(b->pose, {-hx, -hy})), f.Px(ToWorld(b->pose, {hx, hy})), 3.0, red);
    f.list.Segment(f.Px(ToWorld(b->pose, {-hx, hy})), f.Px(ToWorld(b->pose, {hx, -hy})), 3.0, red);
  }
}

void Renderer::DrawLines(Frame& f) {
  for (const SightLine& s : f.overlay.sight_lines) {
    if (s.body_a < 0 || s.body_b < 0 || static_cast<std::size_t>(s.body_a) >= f.bodies.size() ||
        static_cast<std::size_t>(s.body_b) >= f.bodies.size()) {
      continue;
    }
    const Pose2& a = f.bodies[s.body_a].pose;
    const Pose2& b = f.bodies[s.body_b].pose;
    f.list.Segment(f.Px({a.x, a.y}), f.Px({b.x, b.y}), 2.0, s.color);
  }
  for (const PointLine& l : f.overlay.point_lines) {
    const BodyState* r = f.Robot(l.robot);
    if (r == nullptr) continue;
    const Vec2 p = f.Px(l.point);
    f.list.Segment(f.Px({r->pose.x, r->pose.y}), p, 2.0, l.color);
    f.list.Segment({p.x - 5, p.y - 5}, {p.x + 5, p.y + 5}, 2.0, l.color);
    f.list.Segment({p.x - 5, p.y + 5}, {p.x + 5, p.y - 5}, 2.0, l.color);
    if (!l.label.empty()) {
      f.labels.push_back({BoxAround(p, 6), l.label, {l.color.r, l.color.g, l.color.b}, options_.font_px, true, false});
    }
  }
}

namespace {

// The succeeded mark (a tick) or the failed one (a cross) in a white disc,
// centred at `c`, `r` px in radius.
void OutcomeIcon(DrawList& list, Vec2 c, double r, bool succeeded) {
  std::vector<Vec2> disc;
  for (int i = 0; i < 20; ++i) disc.push_back({c.x + r * std::cos(M_PI * i / 10), c.y + r * std::sin(M_PI * i / 10)});
  const ColorA mark = Opaque(succeeded ? palette::kSucceeded : palette::kFailed);
  list.FillPolygon(disc, {255, 255, 255, 235});
  list.StrokeLoop(disc, 1.5, mark);
  const double k = 0.5 * r;
  if (succeeded) {
    list.Segment({c.x - k, c.y}, {c.x - 0.2 * k, c.y + 0.8 * k}, 2.6, mark);
    list.Segment({c.x - 0.2 * k, c.y + 0.8 * k}, {c.x + k, c.y - 0.8 * k}, 2.6, mark);
  } else {
    list.Segment({c.x - k, c.y - k}, {c.x + k, c.y + k}, 2.6, mark);
    list.Segment({c.x - k, c.y + k}, {c.x + k, c.y - k}, 2.6, mark);
  }
}

// A post: a white diamond rimmed in the task's color.
void PostIcon(DrawList& list, Vec2 c, double r, ColorA color) {
  const std::vector<Vec2> d = {{c.x, c.y - r}, {c.x + r, c.y}, {c.x, c.y + r}, {c.x - r, c.y}};
  list.FillPolygon(d, {255, 255, 255, 230});
  list.StrokeLoop(d, 2.0, color);
}

// The reported intruder position: an eight-pointed star.
void DetectionIcon(DrawList& list, Vec2 c, double r) {
  std::vector<Vec2> star;
  for (int i = 0; i < 16; ++i) {
    const double rr = i % 2 == 0 ? r : 0.45 * r;
    star.push_back({c.x + rr * std::cos(M_PI * i / 8), c.y + rr * std::sin(M_PI * i / 8)});
  }
  list.FillStar(c, star, Opaque(palette::kDetection));
  list.StrokeLoop(star, 1.2, {40, 40, 40, 255});
}

}  // namespace

void Renderer::DrawTaskMarks(Frame& f) {
  for (const TaskMark& t : f.overlay.tasks) {
    ColorA color = t.color;
    color.a = 255;
    for (const Vec2& post : t.posts) {
      const Vec2 p = f.Px(post);
      PostIcon(f.list, p, 6, color);
      f.obstacles.push_back(BoxAround(p, 6));
    }
    if (t.detected) {
      const Vec2 p = f.Px(t.detection);
      DetectionIcon(f.list, p, 9);
      f.obstacles.push_back(BoxAround(p, 9));
    }
    Vec2 at = t.has_place ? f.Px(t.place) : (t.posts.empty() ? Vec2{-1e9, -1e9} : f.Px(t.posts[0]));
    if (at.x < -1e8) continue;
    if (t.has_place && t.area == TaskArea::kNone && t.outcome != TaskOutcome::kSucceeded &&
        t.outcome != TaskOutcome::kFailed) {
      // A goal point: a cross in the task's color.
      f.list.Segment({at.x - 5, at.y - 5}, {at.x + 5, at.y + 5}, 2.0, color);
      f.list.Segment({at.x - 5, at.y + 5}, {at.x + 5, at.y - 5}, 2.0, color);
    }
    if (t.outcome == TaskOutcome::kSucceeded || t.outcome == TaskOutcome::kFailed) {
      OutcomeIcon(f.list, at, 8, t.outcome == TaskOutcome::kSucceeded);
    }
    f.obstacles.push_back(BoxAround(at, 8));
    if (!t.label.empty()) {
      const Color ink = t.outcome == TaskOutcome::kSucceeded ? Color{0, 110, 80}
                        : t.outcome == TaskOutcome::kFailed   ? Color{170, 60, 0}
                                                              : Color{color.r, color.g, color.b};
      f.labels.push_back({BoxAround(at, 9), t.label, ink, options_.font_px, true, true});
    }
  }
}

void Renderer::DrawScaleBarAndTime(Frame& f) {
  // Scale bar, bottom-left under the arena: 1 m, or 10 m, 100 m, ... when
  // 1 m would be shorter than 20 px on a large arena.
  const int h = options_.height;
  double metres = 1;
  while (metres * f.view.scale < 20 && metres < 1e6) metres *= 10;
  const double wall = f.def.arena.walls ? f.def.arena.wall_thickness : 0.0;
  const int x0 = std::max(4, static_cast<int>(std::lround(f.view.origin_x - wall * f.view.scale)));
  const int bar = std::max(1, static_cast<int>(std::lround(metres * f.view.scale)));
  char label[32];
  std::snprintf(label, sizeof label, "%.0f m", metres);
  const TextMetrics m = text_->Measure(label, options_.font_px);
  const int text_top = h - 3 - m.Height();
  const int bar_y = text_top + m.Height() / 2 - 1;
  const ColorA ink = Opaque(kInk);
  f.list.FillRect(x0, bar_y, x0 + bar, bar_y + 3, ink);
  f.list.FillRect(x0, bar_y - 4, x0 + 2, bar_y + 7, ink);
  f.list.FillRect(x0 + bar - 2, bar_y - 4, x0 + bar, bar_y + 7, ink);
  f.text.push_back({label, options_.font_px, x0 + bar + 6, text_top, kInk});
  f.obstacles.push_back({x0, bar_y - 4, x0 + bar + 6 + m.width, h});
  DrawTime(f);
}

void Renderer::DrawTime(Frame& f) {
  if (f.overlay.time >= 0) {
    char text[48];
    std::snprintf(text, sizeof text, "t = %.2f s", f.overlay.time);
    const TextMetrics t = text_->Measure(text, options_.font_px);
    f.text.push_back({text, options_.font_px, 4, 3, kInk});
    f.obstacles.push_back({4, 3, 4 + t.width, 3 + t.Height()});
  }
}

namespace {

// The symbol of a legend entry in the box (x, y, 24 x 14 px).
void LegendSymbolAt(DrawList& list, const LegendEntry& e, double x, double y) {
  const Vec2 c{x + 12, y + 7};
  const ColorA solid{e.color.r, e.color.g, e.color.b, 255};
  switch (e.symbol) {
    case LegendSymbol::kRobot: {
      const std::vector<Vec2> box = {{x + 4, y + 1}, {x + 20, y + 1}, {x + 20, y + 13}, {x + 4, y + 13}};
      list.FillPolygon(box, solid);
      list.StrokeLoop(box, 2.0, Opaque(Darker({e.color.r, e.color.g, e.color.b})));
      break;
    }
    case LegendSymbol::kField: {
      // Drawn denser than on the floor so the swatch reads at 24 px.
      const ColorA tint{e.color.r, e.color.g, e.color.b, static_cast<std::uint8_t>(std::min(255, e.color.a * 3))};
      list.FillPolygon({{x + 2, y + 7}, {x + 22, y}, {x + 22, y + 14}}, tint);
      break;
    }
    case LegendSymbol::kLine: list.Segment({x + 2, y + 7}, {x + 22, y + 7}, 2.0, solid); break;
    case LegendSymbol::kGoalArea: {
      std::vector<Vec2> disc;
      for (int i = 0; i < 16; ++i) disc.push_back({c.x + 6 * std::cos(M_PI * i / 8), c.y + 6 * std::sin(M_PI * i / 8)});
      list.FillPolygon(disc, {e.color.r, e.color.g, e.color.b, 40});
      list.StrokeLoop(disc, 2.0, solid);
      break;
    }
    case LegendSymbol::kWatchCircle: list.DashedCircle(c, 6, 2.0, 8, 0.55, solid); break;
    case LegendSymbol::kPost: PostIcon(list, c, 6, solid); break;
    case LegendSymbol::kDetection: DetectionIcon(list, c, 7); break;
    case LegendSymbol::kSucceeded: OutcomeIcon(list, c, 7, true); break;
    case LegendSymbol::kFailed: OutcomeIcon(list, c, 7, false); break;
    case LegendSymbol::kFailedRobot: {
      const std::vector<Vec2> box = {{x + 4, y + 1}, {x + 20, y + 1}, {x + 20, y + 13}, {x + 4, y + 13}};
      list.FillPolygon(box, {200, 200, 200, 255});
      list.StrokeLoop(box, 3.0, solid);
      list.Segment({x + 6, y + 3}, {x + 18, y + 11}, 2.5, solid);
      list.Segment({x + 6, y + 11}, {x + 18, y + 3}, 2.5, solid);
      break;
    }
    case LegendSymbol::kTrail: list.Segment({x + 2, y + 11}, {x + 22, y + 3}, 2.0, solid); break;
  }
}

// `text` cut to fit `width` px at `size`, ending in "..." when cut.
std::string FitText(TextRenderer& tr, const std::string& text, int size, int width) {
  if (tr.Measure(text, size).width <= width) return text;
  std::string s = text;
  while (!s.empty() && tr.Measure(s + "...", size).width > width) s.pop_back();
  return s + "...";
}

}  // namespace

void Renderer::DrawLegend(Frame& f) {
  if (!options_.legend) return;
  std::vector<LegendEntry> entries = f.overlay.legend.empty() ? DefaultLegend(f.def, f.overlay) : f.overlay.legend;
  if (f.camera != nullptr) {
    // The perspective view draws no fields, lines or trails: not in its legend.
    std::erase_if(entries, [](const LegendEntry& e) {
      return e.symbol == LegendSymbol::kField || e.symbol == LegendSymbol::kLine ||
             e.symbol == LegendSymbol::kTrail;
    });
  }
  const PixelBox panel = LegendPanel();
  const int size = std::max(6, options_.font_px - 2);
  const int row = std::max(18, text_->Measure("Ag", size).Height() + 4);
  const int x = panel.x0 + 4, width = panel.Width() - 8;
  int y = options_.margin / 2;
  const int rows = std::min<int>(entries.size(), (options_.height - y - 6) / row - 1);
  f.list.FillRect(x, y, x + width, y + (rows + 1) * row + 6, {255, 255, 255, 255});
  f.list.StrokeLoop({{x + 0.5, y + 0.5}, {x + width - 0.5, y + 0.5}, {x + width - 0.5, y + (rows + 1) * row + 5.5},
                     {x + 0.5, y + (rows + 1) * row + 5.5}},
                    1.0, {120, 120, 120, 255});
  f.text.push_back({"legend", size, x + 6, y + 3, kInk});
  y += row + 2;
  for (int i = 0; i < rows; ++i, y += row) {
    const LegendEntry& e = entries[i];
    LegendSymbolAt(f.list, e, x + 4, y + (row - 14) / 2);
    f.text.push_back({FitText(*text_, e.text, size, width - 36), size, x + 32, y + (row - text_->Measure("Ag", size).Height()) / 2, kInk});
  }
}

void Renderer::PlaceLabels(Frame& f) {
  PixelBox bounds{1, 1, options_.width - 1, options_.height - 1};
  if (options_.legend) bounds.x1 = std::max(bounds.x0 + 1, LegendPanel().x0 - 2);
  LabelLayout layout(bounds);
  for (const PixelBox& o : f.obstacles) layout.AddObstacle(o);
  label_boxes_.clear();
  auto add = [&](const PixelBox& box, const std::string& text, Color color, int size, bool backdrop) {
    if (backdrop) {
      f.list.FillRect(box.x0 - 2, box.y0, box.x1 + 2, box.y1, {255, 255, 255, 190});
    }
    f.text.push_back({text, size, box.x0, box.y0, color});
    label_boxes_.push_back(box);
  };
  for (bool tasks : {true, false}) {
    for (const Frame::PendingLabel& l : f.labels) {
      if (l.task != tasks) continue;
      const TextMetrics m = text_->Measure(l.text, l.size);
      add(layout.Place(l.anchor, m.width + 4, m.Height()), l.text, l.color, l.size, l.backdrop);
      // The text starts 2 px into its (padded) box.
      f.text.back().x += 2;
    }
  }
  for (const TextLabel& l : f.overlay.labels) {
    const Vec2 p = f.Px(l.position);
    const TextMetrics m = text_->Measure(l.text, options_.font_px);
    const PixelBox box = layout.Fix(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)), m.width, m.Height());
    add(box, l.text, {l.color.r, l.color.g, l.color.b}, options_.font_px, false);
  }
  if (!options_.robot_ids) return;
  for (const BodyState& b : f.bodies) {
    if (b.kind != BodyKind::kRobot || b.id.empty()) continue;
    const Vec2 half = HalfExtents(b.shape);
    const int r_px = static_cast<int>(std::lround(std::max(half.x, half.y) * f.view.scale));
    const TextMetrics m = text_->Measure(b.id, options_.id_font_px);
    const PixelBox anchor = f.camera != nullptr ? f.ProjectedBounds(b) : BoxAround(f.Px({b.pose.x, b.pose.y}), r_px);
    if (anchor.Width() <= 0) continue;  // behind the perspective camera
    add(layout.Place(anchor, m.width, m.Height()), b.id, kInk, options_.id_font_px, false);
  }
}

// ---------------------------------------------------------------------------
// GL submission and read-back.

// Uploads the vertices into the context's buffer object and draws them as
// one triangle array per scissor run, blended (fringes and translucent marks
// need the source alpha) with smooth shading (fringe alpha is per vertex).
// The buffer object lives as long as the context and only grows, so a frame
// allocates nothing inside Mesa for its vertices.
void Renderer::Submit() {
  const std::vector<DrawList::Vertex>& v = draw_list_->vertices();
  const std::size_t bytes = v.size() * sizeof(DrawList::Vertex);
  if (bytes == 0) return;
  if (gl_buffer_ == 0) glGenBuffers(1, &gl_buffer_);
  glBindBuffer(GL_ARRAY_BUFFER, gl_buffer_);
  if (bytes > gl_capacity_) {
    gl_capacity_ = std::max<std::size_t>(2 * gl_capacity_, bytes);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(gl_capacity_), nullptr, GL_STREAM_DRAW);
  }
  glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bytes), v.data());
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_COLOR_ARRAY);
  // Offsets into the bound buffer object, passed as pointers (GL 1.5).
  glVertexPointer(2, GL_FLOAT, sizeof(DrawList::Vertex), reinterpret_cast<const void*>(offsetof(DrawList::Vertex, x)));
  glColorPointer(4, GL_UNSIGNED_BYTE, sizeof(DrawList::Vertex),
                 reinterpret_cast<const void*>(offsetof(DrawList::Vertex, rgba)));
  for (const DrawList::Run& run : draw_list_->runs()) {
    run.scissor ? glEnable(GL_SCISSOR_TEST) : glDisable(GL_SCISSOR_TEST);
    run.blend ? glEnable(GL_BLEND) : glDisable(GL_BLEND);
    glDrawArrays(GL_TRIANGLES, static_cast<GLint>(run.first), static_cast<GLsizei>(run.count));
  }
  glDisable(GL_BLEND);
  glDisable(GL_SCISSOR_TEST);
  glDisableClientState(GL_COLOR_ARRAY);
  glDisableClientState(GL_VERTEX_ARRAY);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

Image Renderer::ReadBack(const Frame& f) {
  const int w = options_.width, h = options_.height;
  // OSMesa's buffer is bottom row first; images are top row first.
  Image image(w, h);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* src = buffer_.data() + static_cast<std::size_t>(h - 1 - y) * w * 4;
    std::uint8_t* dst = image.rgb.data() + static_cast<std::size_t>(y) * w * 3;
    for (int x = 0; x < w; ++x) {
      dst[3 * x] = src[4 * x];
      dst[3 * x + 1] = src[4 * x + 1];
      dst[3 * x + 2] = src[4 * x + 2];
    }
  }
  // Text on the CPU, over everything: glyph coverage from FreeType's
  // rasteriser blended in directly, no GL texture round trip.
  for (const TextItem& t : f.text) text_->Draw(&image, t.text, t.size, t.x, t.y, t.color.r, t.color.g, t.color.b);
  return image;
}

// MuJoCo's view of the same states, what lies in the scene drawn as decor
// (task areas, failed robots' markings: MujocoRenderer::RenderPerspective),
// under the 2-D renderer's marks, labels and legend, placed at the pixels
// the camera projects their world points to. The marks are screen-space
// icons, so they read at any depth, and text is FreeType's as from above.
// The model is built from the definition at the first frame (and again for
// another world): rendering needs no MuJoCo physics, so a Box2D run draws
// it too. The scene fills the image left of the legend panel.
Image Renderer::RenderPerspective(const WorldDef& def, const std::vector<BodyState>& bodies,
                                  const RenderOverlay& overlay) {
  const int pw = std::max(1, options_.width - (options_.legend ? options_.legend_width : 0));
  const int h = options_.height;
  if (!perspective_ || perspective_world_ != def.name ||
      perspective_->def().robots.size() != def.robots.size() ||
      perspective_->def().objects.size() != def.objects.size()) {
    perspective_ = std::make_unique<MujocoRenderer>(def, pw, h, options_.perspective_samples,
                                                    options_.perspective_shadow_size);
    perspective_world_ = def.name;
  }
  const Image scene = perspective_->RenderPerspective(bodies, options_.camera, overlay);
  const CameraFrame camera = PerspectiveFrame(def.arena, options_.camera, static_cast<double>(pw) / h);
  DrawList& list = *draw_list_;
  list.Clear();
  list.SetAntialias(options_.antialias);
  Frame f{def, bodies, overlay, ComputeView(def.arena), list, {}, {}, {}, {}};
  f.camera = &camera;
  f.fovy = options_.camera.fovy;
  f.pw = pw;
  f.ph = h;
  f.IndexRobots();
  AddProjectedBodies(f);
  DrawTaskMarks(f);
  DrawTime(f);
  DrawLegend(f);
  PlaceLabels(f);
  MakeCurrent();
  SetUpFrame();
  DrawScenePixels(scene);
  Submit();
  glFinish();
  return ReadBack(f);
}

// Labels keep off every body's projected box.
void Renderer::AddProjectedBodies(Frame& f) {
  for (const BodyState& b : f.bodies) {
    if (b.kind != BodyKind::kWall) f.obstacles.push_back(f.ProjectedBounds(b));
  }
}

// MuJoCo's picture drawn into this context's buffer from the bottom-left
// corner (GL counts rows from the bottom), before the frame's marks.
void Renderer::DrawScenePixels(const Image& scene) {
  scene_rows_.resize(scene.rgb.size());
  const std::size_t row = static_cast<std::size_t>(scene.width) * 3;
  for (int y = 0; y < scene.height; ++y) {
    std::memcpy(scene_rows_.data() + row * (scene.height - 1 - y), scene.rgb.data() + row * y, row);
  }
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glWindowPos2i(0, 0);
  glDrawPixels(scene.width, scene.height, GL_RGB, GL_UNSIGNED_BYTE, scene_rows_.data());
}

// The GL state every frame starts from: pixel coordinates (origin top-left,
// y down), no depth test, blending by source alpha, cleared to the
// background.
void Renderer::SetUpFrame() {
  const int w = options_.width, h = options_.height;
  glViewport(0, 0, w, h);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glOrtho(0, w, h, 0, -1, 1);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_DITHER);
  glShadeModel(GL_SMOOTH);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  const Color bg = options_.background;
  glClearColor(bg.r / 255.0f, bg.g / 255.0f, bg.b / 255.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
}

Image Renderer::Render(const WorldDef& def, const std::vector<BodyState>& bodies, const RenderOverlay& overlay) {
  if (options_.view == RenderView::kPerspective) return RenderPerspective(def, bodies, overlay);
  MakeCurrent();
  SetUpFrame();

  DrawList& list = *draw_list_;
  list.Clear();
  list.SetAntialias(options_.antialias);
  Frame f{def, bodies, overlay, ComputeView(def.arena), list, {}, {}, {}, {}};
  f.IndexRobots();
  // Floor up: areas under trails under fields under bodies, marks and
  // labels on top; the legend in its own panel.
  DrawFloorAndWalls(f);
  DrawTaskAreas(f);
  DrawTrails(f);
  DrawFields(f);
  DrawBodies(f);
  DrawFailedRobots(f);
  DrawLines(f);
  DrawTaskMarks(f);
  DrawScaleBarAndTime(f);
  DrawLegend(f);
  PlaceLabels(f);
  Submit();
  glFinish();
  return ReadBack(f);
}

}  // namespace coalesce::sim
