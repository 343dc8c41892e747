#include "sim/render.h"

#include <GL/osmesa.h>
#include <GL/gl.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#if defined(__SANITIZE_ADDRESS__)
// Mesa's OSMesa keeps each framebuffer it creates on a global list and never
// frees it (a few hundred bytes per context, owned by the library, not us);
// LeakSanitizer in the ASan build would otherwise fail every program that
// renders. Only allocations made inside libOSMesa are exempted.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }
#endif

namespace coalesce::sim {
namespace {

// ---------------------------------------------------------------------------
// The built-in font: 5x7 cells per glyph, '#' lit, drawn as one quad per lit
// cell. Our own design; unknown characters draw as '?'.
struct Glyph {
  char c;
  const char* rows[7];
};

constexpr Glyph kGlyphs[] = {
    {'0', {".###.", "#...#", "#..##", "#.#.#", "##..#", "#...#", ".###."}},
    {'1', {"..#..", ".##..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {'2', {".###.", "#...#", "....#", "...#.", "..#..", ".#...", "#####"}},
    {'3', {"#####", "...#.", "..#..", "...#.", "....#", "#...#", ".###."}},
    {'4', {"...#.", "..##.", ".#.#.", "#..#.", "#####", "...#.", "...#."}},
    {'5', {"#####", "#....", "####.", "....#", "....#", "#...#", ".###."}},
    {'6', {"..##.", ".#...", "#....", "####.", "#...#", "#...#", ".###."}},
    {'7', {"#####", "....#", "...#.", "..#..", ".#...", ".#...", ".#..."}},
    {'8', {".###.", "#...#", "#...#", ".###.", "#...#", "#...#", ".###."}},
    {'9', {".###.", "#...#", "#...#", ".####", "....#", "...#.", ".##.."}},
    {'A', {".###.", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"}},
    {'B', {"####.", "#...#", "#...#", "####.", "#...#", "#...#", "####."}},
    {'C', {".###.", "#...#", "#....", "#....", "#....", "#...#", ".###."}},
    {'D', {"###..", "#..#.", "#...#", "#...#", "#...#", "#..#.", "###.."}},
    {'E', {"#####", "#....", "#....", "####.", "#....", "#....", "#####"}},
    {'F', {"#####", "#....", "#....", "####.", "#....", "#....", "#...."}},
    {'G', {".###.", "#...#", "#....", "#.###", "#...#", "#...#", ".####"}},
    {'H', {"#...#", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"}},
    {'I', {".###.", "..#..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {'J', {"..###", "...#.", "...#.", "...#.", "...#.", "#..#.", ".##.."}},
    {'K', {"#...#", "#..#.", "#.#..", "##...", "#.#..", "#..#.", "#...#"}},
    {'L', {"#....", "#....", "#....", "#....", "#....", "#....", "#####"}},
    {'M', {"#...#", "##.##", "#.#.#", "#.#.#", "#...#", "#...#", "#...#"}},
    {'N', {"#...#", "#...#", "##..#", "#.#.#", "#..##", "#...#", "#...#"}},
    {'O', {".###.", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."}},
    {'P', {"####.", "#...#", "#...#", "####.", "#....", "#....", "#...."}},
    {'Q', {".###.", "#...#", "#...#", "#...#", "#.#.#", "#..#.", ".##.#"}},
    {'R', {"####.", "#...#", "#...#", "####.", "#.#..", "#..#.", "#...#"}},
    {'S', {".####", "#....", "#....", ".###.", "....#", "....#", "####."}},
    {'T', {"#####", "..#..", "..#..", "..#..", "..#..", "..#..", "..#.."}},
    {'U', {"#...#", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."}},
    {'V', {"#...#", "#...#", "#...#", "#...#", "#...#", ".#.#.", "..#.."}},
    {'W', {"#...#", "#...#", "#...#", "#.#.#", "#.#.#", "#.#.#", ".#.#."}},
    {'X', {"#...#", "#...#", ".#.#.", "..#..", ".#.#.", "#...#", "#...#"}},
    {'Y', {"#...#", "#...#", ".#.#.", "..#..", "..#..", "..#..", "..#.."}},
    {'Z', {"#####", "....#", "...#.", "..#..", ".#...", "#....", "#####"}},
    {'a', {".....", ".....", ".###.", "....#", ".####", "#...#", ".####"}},
    {'b', {"#....", "#....", "#.##.", "##..#", "#...#", "#...#", "####."}},
    {'c', {".....", ".....", ".###.", "#....", "#....", "#...#", ".###."}},
    {'d', {"....#", "....#", ".##.#", "#..##", "#...#", "#...#", ".####"}},
    {'e', {".....", ".....", ".###.", "#...#", "#####", "#....", ".###."}},
    {'f', {"..##.", ".#..#", ".#...", "###..", ".#...", ".#...", ".#..."}},
    {'g', {".....", ".####", "#...#", "#...#", ".####", "....#", ".###."}},
    {'h', {"#....", "#....", "#.##.", "##..#", "#...#", "#...#", "#...#"}},
    {'i', {"..#..", ".....", ".##..", "..#..", "..#..", "..#..", ".###."}},
    {'j', {"...#.", ".....", "..##.", "...#.", "...#.", "#..#.", ".##.."}},
    {'k', {"#....", "#....", "#..#.", "#.#..", "##...", "#.#..", "#..#."}},
    {'l', {".##..", "..#..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {'m', {".....", ".....", "##.#.", "#.#.#", "#.#.#", "#...#", "#...#"}},
    {'n', {".....", ".....", "#.##.", "##..#", "#...#", "#...#", "#...#"}},
    {'o', {".....", ".....", ".###.", "#...#", "#...#", "#...#", ".###."}},
    {'p', {".....", ".....", "####.", "#...#", "####.", "#....", "#...."}},
    {'q', {".....", ".....", ".####", "#...#", ".####", "....#", "....#"}},
    {'r', {".....", ".....", "#.##.", "##..#", "#....", "#....", "#...."}},
    {'s', {".....", ".....", ".####", "#....", ".###.", "....#", "####."}},
    {'t', {".#...", ".#...", "###..", ".#...", ".#...", ".#..#", "..##."}},
    {'u', {".....", ".....", "#...#", "#...#", "#...#", "#..##", ".##.#"}},
    {'v', {".....", ".....", "#...#", "#...#", "#...#", ".#.#.", "..#.."}},
    {'w', {".....", ".....", "#...#", "#...#", "#.#.#", "#.#.#", ".#.#."}},
    {'x', {".....", ".....", "#...#", ".#.#.", "..#..", ".#.#.", "#...#"}},
    {'y', {".....", "#...#", "#...#", ".####", "....#", "#...#", ".###."}},
    {'z', {".....", ".....", "#####", "...#.", "..#..", ".#...", "#####"}},
    {'.', {".....", ".....", ".....", ".....", ".....", ".##..", ".##.."}},
    {',', {".....", ".....", ".....", ".....", ".##..", "..#..", ".#..."}},
    {':', {".....", ".##..", ".##..", ".....", ".##..", ".##..", "....."}},
    {'-', {".....", ".....", ".....", "#####", ".....", ".....", "....."}},
    {'_', {".....", ".....", ".....", ".....", ".....", ".....", "#####"}},
    {'=', {".....", ".....", "#####", ".....", "#####", ".....", "....."}},
    {'+', {".....", "..#..", "..#..", "#####", "..#..", "..#..", "....."}},
    {'/', {"....#", "....#", "...#.", "..#..", ".#...", "#....", "#...."}},
    {'(', {"...#.", "..#..", ".#...", ".#...", ".#...", "..#..", "...#."}},
    {')', {".#...", "..#..", "...#.", "...#.", "...#.", "..#..", ".#..."}},
    {'?', {".###.", "#...#", "....#", "...#.", "..#..", ".....", "..#.."}},
    {' ', {".....", ".....", ".....", ".....", ".....", ".....", "....."}},
};

// Mesa's software rasterisers accept 16384 x 16384; larger is a mistake here.
constexpr int kMaxSize = 16384;

constexpr int kGlyphWidth = 5;
constexpr int kGlyphHeight = 7;
constexpr int kGlyphAdvance = 6;  // one empty column between glyphs

const Glyph& FindGlyph(char c) {
  for (const Glyph& g : kGlyphs) {
    if (g.c == c) return g;
  }
  for (const Glyph& g : kGlyphs) {
    if (g.c == '?') return g;
  }
  return kGlyphs[0];
}

// ---------------------------------------------------------------------------
// Drawing helpers. All coordinates reaching GL are pixels with the origin at
// the top-left corner of the image (the projection flips y), so text and
// lines land on whole pixels.

void SetColor(Color c) { glColor4ub(c.r, c.g, c.b, 255); }
void SetColor(ColorA c) { glColor4ub(c.r, c.g, c.b, c.a); }

void FillRect(double x0, double y0, double x1, double y1) {
  glBegin(GL_QUADS);
  glVertex2d(x0, y0);
  glVertex2d(x1, y0);
  glVertex2d(x1, y1);
  glVertex2d(x0, y1);
  glEnd();
}

void FillConvex(const std::vector<Vec2>& px) {
  glBegin(GL_TRIANGLE_FAN);
  for (const Vec2& p : px) glVertex2d(p.x, p.y);
  glEnd();
}

void StrokeLoop(const std::vector<Vec2>& px) {
  glBegin(GL_LINE_LOOP);
  for (const Vec2& p : px) glVertex2d(p.x, p.y);
  glEnd();
}

// A segment `width` pixels wide, drawn as a quad so its width does not depend
// on the GL implementation's line width limits.
void FillSegment(Vec2 a, Vec2 b, double width) {
  const Vec2 d = b - a;
  const double len = Norm(d);
  if (len <= 0) return;
  const Vec2 n{-d.y / len * width * 0.5, d.x / len * width * 0.5};
  FillConvex({a + n, b + n, b - n, a - n});
}

void DrawText(const std::string& text, int x, int y, int scale) {
  glBegin(GL_QUADS);
  int pen = x;
  for (char c : text) {
    const Glyph& g = FindGlyph(c);
    for (int row = 0; row < kGlyphHeight; ++row) {
      for (int col = 0; col < kGlyphWidth; ++col) {
        if (g.rows[row][col] != '#') continue;
        const int x0 = pen + col * scale, y0 = y + row * scale;
        glVertex2i(x0, y0);
        glVertex2i(x0 + scale, y0);
        glVertex2i(x0 + scale, y0 + scale);
        glVertex2i(x0, y0 + scale);
      }
    }
    pen += kGlyphAdvance * scale;
  }
  glEnd();
}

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

// The outline of `shape` at `pose` in body-frame points (world frame, m).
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

}  // namespace

int TextWidth(const std::string& text, int scale) {
  if (text.empty()) return 0;
  return (static_cast<int>(text.size()) * kGlyphAdvance - 1) * scale;
}

Renderer::Renderer(const RenderOptions& options) : options_(options) {
  if (options_.width <= 0 || options_.height <= 0 || options_.width > kMaxSize ||
      options_.height > kMaxSize) {
    throw std::runtime_error("renderer: image size must be within 1.." +
                             std::to_string(kMaxSize) + ", got " +
                             std::to_string(options_.width) + "x" + std::to_string(options_.height));
  }
  if (options_.text_scale < 1) options_.text_scale = 1;
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
  if (ctx == nullptr) throw std::runtime_error("renderer: OSMesaCreateContextExt failed");
  context_ = ctx;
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

Renderer::View Renderer::ComputeView(const ArenaDef& arena) const {
  const double wall = arena.walls ? arena.wall_thickness : 0.0;
  const double span_x = std::max(arena.width + 2 * wall, 1e-6);
  const double span_y = std::max(arena.height + 2 * wall, 1e-6);
  const double free_x = std::max(options_.width - 2.0 * options_.margin, 1.0);
  const double free_y = std::max(options_.height - 2.0 * options_.margin, 1.0);
  View v;
  v.scale = std::min(free_x / span_x, free_y / span_y);
  v.origin_x = 0.5 * options_.width - v.scale * 0.5 * arena.width;
  v.origin_y = 0.5 * options_.height + v.scale * 0.5 * arena.height;
  return v;
}

Vec2 Renderer::WorldToPixel(const ArenaDef& arena, Vec2 p) const {
  const View v = ComputeView(arena);
  return {v.origin_x + v.scale * p.x, v.origin_y - v.scale * p.y};
}

double Renderer::PixelsPerMetre(const ArenaDef& arena) const { return ComputeView(arena).scale; }

Image Renderer::Render(const WorldDef& def, const std::vector<BodyState>& bodies,
                       const RenderOverlay& overlay) {
  MakeCurrent();
  const int w = options_.width, h = options_.height;
  const View view = ComputeView(def.arena);
  auto px = [&view](Vec2 p) { return Vec2{view.origin_x + view.scale * p.x, view.origin_y - view.scale * p.y}; };
  auto px_all = [&px](std::vector<Vec2> pts) {
    for (Vec2& p : pts) p = px(p);
    return pts;
  };

  glViewport(0, 0, w, h);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glOrtho(0, w, h, 0, -1, 1);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_LINE_SMOOTH);
  glDisable(GL_POLYGON_SMOOTH);
  glDisable(GL_DITHER);
  glShadeModel(GL_FLAT);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDisable(GL_BLEND);

  const Color bg = options_.background;
  glClearColor(bg.r / 255.0f, bg.g / 255.0f, bg.b / 255.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);

  // Floor.
  SetColor(options_.floor);
  {
    const Vec2 a = px({0, 0}), b = px({def.arena.width, def.arena.height});
    FillRect(a.x, b.y, b.x, a.y);
  }

  // Where each robot is, by its index in def.robots.
  std::vector<const BodyState*> robot_body;
  bool have_walls = false;
  for (const BodyState& b : bodies) {
    if (b.kind == BodyKind::kWall) have_walls = true;
    if (b.kind != BodyKind::kRobot || b.index < 0) continue;
    if (static_cast<std::size_t>(b.index) >= robot_body.size()) robot_body.resize(b.index + 1, nullptr);
    robot_body[b.index] = &b;
  }
  auto find_robot = [&robot_body](int i) -> const BodyState* {
    return i >= 0 && static_cast<std::size_t>(i) < robot_body.size() ? robot_body[i] : nullptr;
  };

  // Walls: the backend's wall bodies when it lists them, else the frame the
  // definition describes (walls lie outside the arena rectangle).
  SetColor(options_.wall);
  if (have_walls) {
    for (const BodyState& b : bodies) {
      if (b.kind == BodyKind::kWall) FillConvex(px_all(ShapeOutlineWorld(b.shape, b.pose, view.scale)));
    }
  } else if (def.arena.walls) {
    const double t = def.arena.wall_thickness, aw = def.arena.width, ah = def.arena.height;
    auto rect = [&](double x0, double y0, double x1, double y1) {
      const Vec2 a = px({x0, y0}), b = px({x1, y1});
      FillRect(a.x, b.y, b.x, a.y);
    };
    rect(-t, -t, aw + t, 0);
    rect(-t, ah, aw + t, ah + t);
    rect(-t, 0, 0, ah);
    rect(aw, 0, aw + t, ah);
  }

  // Fields of view under the bodies, so bodies keep their own colors, and
  // clipped to the floor: the walls stop every sensor.
  {
    const Vec2 a = px({0, 0}), b = px({def.arena.width, def.arena.height});
    const int x0 = static_cast<int>(std::lround(a.x)), x1 = static_cast<int>(std::lround(b.x));
    const int top = static_cast<int>(std::lround(b.y)), bottom = static_cast<int>(std::lround(a.y));
    // GL counts scissor rows from the bottom of the image.
    glScissor(x0, h - bottom, std::max(0, x1 - x0), std::max(0, bottom - top));
    glEnable(GL_SCISSOR_TEST);
  }
  glEnable(GL_BLEND);
  for (const FovWedge& f : overlay.fov_wedges) {
    const BodyState* r = find_robot(f.robot);
    if (r == nullptr || f.range <= 0 || f.fov_deg <= 0) continue;
    const Vec2 apex = ToWorld(r->pose, {f.mount.x, f.mount.y});
    const double heading = r->pose.theta + f.mount.theta;
    const double fov = std::min(f.fov_deg, 360.0) * M_PI / 180.0;
    const int n = std::max(2, static_cast<int>(std::ceil(CircleSegments(f.range * view.scale) * fov / (2 * M_PI))));
    std::vector<Vec2> fan;
    fan.reserve(n + 2);
    if (f.fov_deg < 360) fan.push_back(px(apex));
    for (int i = 0; i <= n; ++i) {
      const double a = heading - fov / 2 + fov * i / n;
      fan.push_back(px({apex.x + f.range * std::cos(a), apex.y + f.range * std::sin(a)}));
    }
    if (f.fov_deg >= 360) fan.pop_back();  // the closing point repeats the first
    SetColor(f.color);
    FillConvex(fan);
  }
  glDisable(GL_BLEND);
  glDisable(GL_SCISSOR_TEST);

  // Obstacles, objects, robots in the order Bodies() lists them.
  for (const BodyState& b : bodies) {
    if (b.kind == BodyKind::kWall) continue;
    Color fill = b.color;
    if (b.kind == BodyKind::kRobot) {
      auto it = overlay.robot_colors.find(b.index);
      if (it != overlay.robot_colors.end()) fill = it->second;
    }
    const std::vector<Vec2> outline = px_all(ShapeOutlineWorld(b.shape, b.pose, view.scale));
    SetColor(fill);
    FillConvex(outline);
    SetColor(Darker(fill));
    StrokeLoop(outline);
    if (b.kind == BodyKind::kRobot) {
      // The heading mark: a wedge from just ahead of the centre to near the
      // front edge, so the centre pixel keeps the robot's color.
      const Vec2 half = HalfExtents(b.shape);
      SetColor(Contrasting(fill));
      FillConvex({px(ToWorld(b.pose, {0.15 * half.x, -0.55 * half.y})),
                  px(ToWorld(b.pose, {0.85 * half.x, 0})),
                  px(ToWorld(b.pose, {0.15 * half.x, 0.55 * half.y}))});
    }
  }

  // Sight lines and task lines.
  glEnable(GL_BLEND);
  for (const SightLine& s : overlay.sight_lines) {
    if (s.body_a < 0 || s.body_b < 0 || static_cast<std::size_t>(s.body_a) >= bodies.size() ||
        static_cast<std::size_t>(s.body_b) >= bodies.size()) {
      continue;
    }
    const Pose2& a = bodies[s.body_a].pose;
    const Pose2& b = bodies[s.body_b].pose;
    SetColor(s.color);
    FillSegment(px({a.x, a.y}), px({b.x, b.y}), 2.0);
  }
  const int label_scale = options_.text_scale;
  for (const PointLine& l : overlay.point_lines) {
    const BodyState* r = find_robot(l.robot);
    if (r == nullptr) continue;
    const Vec2 p = px(l.point);
    SetColor(l.color);
    FillSegment(px({r->pose.x, r->pose.y}), p, 2.0);
    FillSegment({p.x - 5, p.y - 5}, {p.x + 5, p.y + 5}, 2.0);
    FillSegment({p.x - 5, p.y + 5}, {p.x + 5, p.y - 5}, 2.0);
    if (!l.label.empty()) {
      // A label that would run off the right edge is moved left just enough
      // to stay in the picture.
      int x = static_cast<int>(std::lround(p.x)) + 7;
      const int width = TextWidth(l.label, label_scale);
      if (x + width > options_.width - 2) x = std::max(0, options_.width - 2 - width);
      DrawText(l.label, x, static_cast<int>(std::lround(p.y)) - kGlyphHeight * label_scale - 3,
               label_scale);
    }
  }
  for (const TextLabel& l : overlay.labels) {
    const Vec2 p = px(l.position);
    SetColor(l.color);
    DrawText(l.text, static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)), label_scale);
  }
  glDisable(GL_BLEND);

  if (options_.robot_ids) {
    const int id_scale = std::max(1, options_.text_scale - 1);
    SetColor(Color{20, 20, 20});
    for (const BodyState& b : bodies) {
      if (b.kind != BodyKind::kRobot || b.id.empty()) continue;
      const Vec2 half = HalfExtents(b.shape);
      const double r_px = std::max(half.x, half.y) * view.scale;
      const Vec2 c = px({b.pose.x, b.pose.y});
      DrawText(b.id, static_cast<int>(std::lround(c.x + r_px)) + 1,
               static_cast<int>(std::lround(c.y - r_px)) - kGlyphHeight * id_scale, id_scale);
    }
  }

  // Scale bar, bottom-left under the arena: 1 m, or 10 m, 100 m, ... when
  // 1 m would be shorter than 20 px on a large arena.
  {
    const int s = options_.text_scale;
    double metres = 1;
    while (metres * view.scale < 20 && metres < 1e6) metres *= 10;
    const double wall = def.arena.walls ? def.arena.wall_thickness : 0.0;
    const int x0 = std::max(4, static_cast<int>(std::lround(view.origin_x - wall * view.scale)));
    const int bar = std::max(1, static_cast<int>(std::lround(metres * view.scale)));
    const int text_top = h - 4 - kGlyphHeight * s;
    const int bar_y = text_top + (kGlyphHeight * s) / 2 - 1;
    char label[32];
    std::snprintf(label, sizeof label, "%.0f m", metres);
    SetColor(Color{20, 20, 20});
    FillRect(x0, bar_y, x0 + bar, bar_y + 3);
    FillRect(x0, bar_y - 4, x0 + 2, bar_y + 7);
    FillRect(x0 + bar - 2, bar_y - 4, x0 + bar, bar_y + 7);
    DrawText(label, x0 + bar + 6, text_top, s);
  }

  if (overlay.time >= 0) {
    char text[48];
    std::snprintf(text, sizeof text, "t = %.2f s", overlay.time);
    SetColor(Color{20, 20, 20});
    DrawText(text, 4, 4, options_.text_scale);
  }

  glFinish();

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
  return image;
}

}  // namespace coalesce::sim
