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

// Each glyph as a few rectangles of lit cells instead of one quad per cell:
// runs along a row, merged with identical runs in the rows below. The union
// is the same cells and the rectangles do not overlap, so every pixel is
// covered exactly once as before (the same colors even for translucent
// text), with 378 rectangles for the font's 926 lit cells.
struct CellRect {
  int col, row, width, height;  // [cells]
};

std::vector<CellRect> GlyphRects(const Glyph& g) {
  struct Run {
    int col, width;
    bool used;
  };
  std::vector<Run> runs[kGlyphHeight];
  for (int row = 0; row < kGlyphHeight; ++row) {
    for (int col = 0; col < kGlyphWidth;) {
      if (g.rows[row][col] != '#') {
        ++col;
        continue;
      }
      int end = col;
      while (end < kGlyphWidth && g.rows[row][end] == '#') ++end;
      runs[row].push_back({col, end - col, false});
      col = end;
    }
  }
  std::vector<CellRect> rects;
  for (int row = 0; row < kGlyphHeight; ++row) {
    for (Run& run : runs[row]) {
      if (run.used) continue;
      int height = 1;
      for (int below = row + 1; below < kGlyphHeight; ++below) {
        auto same = std::find_if(runs[below].begin(), runs[below].end(), [&run](const Run& r) {
          return !r.used && r.col == run.col && r.width == run.width;
        });
        if (same == runs[below].end()) break;
        same->used = true;
        ++height;
      }
      rects.push_back({run.col, row, run.width, height});
    }
  }
  return rects;
}

// The rectangles of every glyph in kGlyphs, same order; built once.
const std::vector<std::vector<CellRect>>& AllGlyphRects() {
  static const std::vector<std::vector<CellRect>> rects = [] {
    std::vector<std::vector<CellRect>> out;
    for (const Glyph& g : kGlyphs) out.push_back(GlyphRects(g));
    return out;
  }();
  return rects;
}

const std::vector<CellRect>& FindGlyphRects(char c) {
  return AllGlyphRects()[&FindGlyph(c) - kGlyphs];
}

// Window depth step between layers: 2^-20, exactly representable through the
// projection and distinct in a 24-bit depth buffer.
constexpr int kLayerBits = 20;
// Eye z of layer k is 1 - k * 2^-19 (glOrtho near -1, far 1 maps it to
// window z = k * 2^-20), inside the clip volume while k <= 2^20.
constexpr int kMaxLayers = 1 << kLayerBits;
constexpr float kLayerStep = 1.0f / (1 << (kLayerBits - 1));  // 2^-19 in eye z

}  // namespace

// ---------------------------------------------------------------------------
// Drawing. Shapes are not sent to GL one glBegin/glEnd at a time but
// collected into vertex arrays with per-vertex colors and drawn with one
// glDrawArrays per run of shapes sharing primitive type and state: a 100-robot
// frame is 5 draws. Fans, quads and loops become the same triangles and
// segments GL_TRIANGLE_FAN, GL_QUADS and GL_LINE_LOOP draw, so the pixels do
// not change. All coordinates are pixels with the origin at the top-left
// corner of the image (the projection flips y), so text and lines land on
// whole pixels.

// Shapes in drawing order. Runs are drawn in the order they were opened;
// consecutive shapes with the same state share a run. Layered shapes (the
// depth-tested body pass) may join the open run of their primitive type
// although a run of the other type was opened after it: each layered shape
// carries its own depth, later layers nearer, so the depth test keeps the
// painter's order between triangles and lines exactly.
class DrawList {
 public:
  struct Vertex {
    float x, y, z;
    std::uint8_t rgba[4];
  };

  // The GL state a run is drawn with.
  struct RunState {
    GLenum mode = GL_TRIANGLES;  // GL_TRIANGLES or GL_LINES
    bool blend = false;          // source alpha over what is there
    bool scissor = false;        // clipped to the floor rectangle
    bool depth = false;          // depth-tested (the layered bodies)
    bool operator==(const RunState& o) const {
      return mode == o.mode && blend == o.blend && scissor == o.scissor && depth == o.depth;
    }
  };

  struct Run {
    RunState state;
    std::size_t first = 0;  // index into the vertex array of its mode
    std::size_t count = 0;
  };

  void Clear() {
    soft_rects_.clear();
    software_ = false;
    triangles_.clear();
    lines_.clear();
    runs_.clear();
    layered_ = false;
    z_ = 0.0f;
  }

  void SetColor(Color c) { color_ = {c.r, c.g, c.b, 255}; }
  void SetColor(ColorA c) { color_ = c; }
  void SetBlend(bool on) { state_.blend = on; }
  void SetScissor(bool on) { state_.scissor = on; }
  // Starts or ends the layered pass; NextLayer puts what follows above
  // everything before it in the pass.
  void SetLayered(bool on) {
    layered_ = on;
    z_ = on ? 1.0f : 0.0f;
  }
  void NextLayer() {
    // Exact in float: every multiple of 2^-19 in [-1, 1] is representable.
    if (layered_) z_ -= kLayerStep;
  }

  void FillRect(double x0, double y0, double x1, double y1) {
    Triangle({x0, y0}, {x1, y0}, {x1, y1});
    Triangle({x0, y0}, {x1, y1}, {x0, y1});
  }

  // The triangle fan (p0, pi, pi+1) that GL_TRIANGLE_FAN would draw.
  void FillConvex(const std::vector<Vec2>& px) {
    for (std::size_t i = 1; i + 1 < px.size(); ++i) Triangle(px[0], px[i], px[i + 1]);
  }

  // The closed outline as separate segments (what GL_LINE_LOOP draws).
  void StrokeLoop(const std::vector<Vec2>& px) {
    if (px.size() < 2) return;
    std::vector<Vertex>& v = Open(GL_LINES, 2 * px.size());
    for (std::size_t i = 0; i < px.size(); ++i) {
      v.push_back(MakeVertex(px[i]));
      v.push_back(MakeVertex(px[(i + 1) % px.size()]));
    }
  }

  // A segment `width` pixels wide, drawn as a quad so its width does not
  // depend on the GL implementation's line width limits.
  void FillSegment(Vec2 a, Vec2 b, double width) {
    const Vec2 d = b - a;
    const double len = Norm(d);
    if (len <= 0) return;
    const Vec2 n{-d.y / len * width * 0.5, d.x / len * width * 0.5};
    FillConvex({a + n, b + n, b - n, a - n});
  }

  // A rectangle on whole pixels: columns x0..x1-1, rows y0..y1-1 (GL fills
  // exactly the pixels whose centres lie inside).
  void FillPixelRect(int x0, int y0, int x1, int y1) {
    if (software_) {
      soft_rects_.push_back({std::min(x0, x1), std::min(y0, y1), std::max(x0, x1), std::max(y0, y1),
                             {color_.r, color_.g, color_.b}});
    } else {
      FillRect(x0, y0, x1, y1);
    }
  }

  void DrawText(const std::string& text, int x, int y, int scale) {
    int pen = x;
    for (char c : text) {
      for (const CellRect& r : FindGlyphRects(c)) {
        const int x0 = pen + r.col * scale, y0 = y + r.row * scale;
        FillPixelRect(x0, y0, x0 + r.width * scale, y0 + r.height * scale);
      }
      pen += kGlyphAdvance * scale;
    }
  }

  // From here to the end of the frame, FillPixelRect (and so DrawText) with
  // an opaque color paints on the CPU after the read-back instead of in GL:
  // the same pixels (whole-pixel rectangles overwrite, nothing is blended),
  // without llvmpipe's per-triangle setup: the ids of 100 robots are 3486
  // triangles even with merged glyph cells (7318 with one quad per cell).
  // Nothing may be drawn in GL afterwards.
  void BeginSoftwareLayer() { software_ = true; }

  // Paints the software layer into `image` (top row first), in order.
  void PaintSoftwareLayer(Image* image) const {
    for (const SoftRect& r : soft_rects_) {
      const int x0 = std::max(r.x0, 0), x1 = std::min(r.x1, image->width);
      const int y0 = std::max(r.y0, 0), y1 = std::min(r.y1, image->height);
      for (int y = y0; y < y1; ++y) {
        std::uint8_t* p = image->rgb.data() + (static_cast<std::size_t>(y) * image->width + x0) * 3;
        for (int x = x0; x < x1; ++x, p += 3) {
          p[0] = r.color.r;
          p[1] = r.color.g;
          p[2] = r.color.b;
        }
      }
    }
  }

  // Uploads the vertices into the context's buffer object and issues every
  // run; the caller has set the projection, the scissor box and the blend
  // function. The buffer object lives as long as the context and only grows,
  // so a frame allocates nothing inside Mesa for its vertices (client-side
  // arrays would be copied into upload buffers that Mesa allocates as they
  // fill up; measured no slower or faster per frame here).
  void Submit() {
    const std::size_t tri_bytes = triangles_.size() * sizeof(Vertex);
    const std::size_t line_bytes = lines_.size() * sizeof(Vertex);
    if (tri_bytes + line_bytes == 0) return;
    if (buffer_ == 0) glGenBuffers(1, &buffer_);
    glBindBuffer(GL_ARRAY_BUFFER, buffer_);
    if (tri_bytes + line_bytes > capacity_) {
      capacity_ = std::max<std::size_t>(2 * capacity_, tri_bytes + line_bytes);
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(capacity_), nullptr, GL_STREAM_DRAW);
    }
    if (tri_bytes > 0) glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(tri_bytes), triangles_.data());
    if (line_bytes > 0) {
      glBufferSubData(GL_ARRAY_BUFFER, static_cast<GLintptr>(tri_bytes), static_cast<GLsizeiptr>(line_bytes),
                      lines_.data());
    }
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_COLOR_ARRAY);
    int bound = -1;  // 0: triangles, 1: lines
    RunState current;
    bool first = true;
    for (const Run& run : runs_) {
      const int which = run.state.mode == GL_LINES ? 1 : 0;
      if (which != bound) {
        // Offsets into the bound buffer object, passed as pointers (GL 1.5).
        const std::size_t base = which == 1 ? tri_bytes : 0;
        glVertexPointer(3, GL_FLOAT, sizeof(Vertex), reinterpret_cast<const void*>(base + offsetof(Vertex, x)));
        glColorPointer(4, GL_UNSIGNED_BYTE, sizeof(Vertex),
                       reinterpret_cast<const void*>(base + offsetof(Vertex, rgba)));
        bound = which;
      }
      auto apply = [](GLenum cap, bool on) { on ? glEnable(cap) : glDisable(cap); };
      if (first || run.state.blend != current.blend) apply(GL_BLEND, run.state.blend);
      if (first || run.state.scissor != current.scissor) apply(GL_SCISSOR_TEST, run.state.scissor);
      if (first || run.state.depth != current.depth) apply(GL_DEPTH_TEST, run.state.depth);
      current = run.state;
      first = false;
      glDrawArrays(run.state.mode, static_cast<GLint>(run.first), static_cast<GLsizei>(run.count));
    }
    glDisable(GL_BLEND);
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_DEPTH_TEST);
    glDisableClientState(GL_COLOR_ARRAY);
    glDisableClientState(GL_VERTEX_ARRAY);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
  }

 private:
  Vertex MakeVertex(Vec2 p) const {
    return {static_cast<float>(p.x), static_cast<float>(p.y), z_, {color_.r, color_.g, color_.b, color_.a}};
  }

  void Triangle(Vec2 a, Vec2 b, Vec2 c) {
    std::vector<Vertex>& v = Open(GL_TRIANGLES, 3);
    v.push_back(MakeVertex(a));
    v.push_back(MakeVertex(b));
    v.push_back(MakeVertex(c));
  }

  // The vertex array to append `n` vertices of `mode` to, with the run that
  // will draw them extended or opened.
  std::vector<Vertex>& Open(GLenum mode, std::size_t n) {
    RunState want = state_;
    want.mode = mode;
    want.depth = layered_;
    std::vector<Vertex>& v = mode == GL_LINES ? lines_ : triangles_;
    Run* run = runs_.empty() ? nullptr : &runs_.back();
    if (layered_ && run != nullptr && !(run->state == want) && runs_.size() >= 2 &&
        runs_[runs_.size() - 2].state == want) {
      // The run of this type before the last one, still at the end of its
      // vertex array: the last run is of the other type.
      run = &runs_[runs_.size() - 2];
    }
    if (run == nullptr || !(run->state == want) || run->first + run->count != v.size()) {
      runs_.push_back({want, v.size(), 0});
      run = &runs_.back();
    }
    run->count += n;
    return v;
  }

  struct SoftRect {
    int x0, y0, x1, y1;  // [px], x1 and y1 exclusive
    Color color;
  };

  std::vector<Vertex> triangles_;
  std::vector<Vertex> lines_;
  std::vector<SoftRect> soft_rects_;
  bool software_ = false;
  std::vector<Run> runs_;
  RunState state_;
  ColorA color_;
  bool layered_ = false;
  float z_ = 0.0f;  // eye z of the current layer, 1 - k * kLayerStep; 0 outside the layered pass
  GLuint buffer_ = 0;         // owned by the renderer's context, freed with it
  std::size_t capacity_ = 0;  // [bytes] allocated in buffer_
};

namespace {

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
  // A 24-bit depth buffer for the layered body pass (see Render).
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (ctx == nullptr) throw std::runtime_error("renderer: OSMesaCreateContextExt failed");
  context_ = ctx;
  draw_list_ = std::make_unique<DrawList>();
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
  glDepthFunc(GL_GREATER);  // later layers have larger window z
  glDepthMask(GL_TRUE);
  glClearDepth(0.0);
  glDisable(GL_CULL_FACE);
  glDisable(GL_LINE_SMOOTH);
  glDisable(GL_POLYGON_SMOOTH);
  glDisable(GL_DITHER);
  glShadeModel(GL_FLAT);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDisable(GL_BLEND);

  const Color bg = options_.background;
  glClearColor(bg.r / 255.0f, bg.g / 255.0f, bg.b / 255.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

  DrawList& list = *draw_list_;
  list.Clear();

  // Floor.
  list.SetColor(options_.floor);
  {
    const Vec2 a = px({0, 0}), b = px({def.arena.width, def.arena.height});
    list.FillRect(a.x, b.y, b.x, a.y);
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
  list.SetColor(options_.wall);
  if (have_walls) {
    for (const BodyState& b : bodies) {
      if (b.kind == BodyKind::kWall) list.FillConvex(px_all(ShapeOutlineWorld(b.shape, b.pose, view.scale)));
    }
  } else if (def.arena.walls) {
    const double t = def.arena.wall_thickness, aw = def.arena.width, ah = def.arena.height;
    auto rect = [&](double x0, double y0, double x1, double y1) {
      const Vec2 a = px({x0, y0}), b = px({x1, y1});
      list.FillRect(a.x, b.y, b.x, a.y);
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
  }
  list.SetBlend(true);
  list.SetScissor(true);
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
    list.SetColor(f.color);
    list.FillConvex(fan);
  }
  list.SetBlend(false);
  list.SetScissor(false);

  // Obstacles, objects, robots in the order Bodies() lists them, each fill,
  // outline and heading mark a layer of its own so that fills and marks (one
  // triangle run) and outlines (one line run) keep this order where they
  // overlap. A frame with more layers than the depth buffer tells apart
  // (over 300000 bodies) is drawn unlayered, in order, one run per shape.
  list.SetLayered(3 * bodies.size() + 3 < static_cast<std::size_t>(kMaxLayers));
  for (const BodyState& b : bodies) {
    if (b.kind == BodyKind::kWall) continue;
    Color fill = b.color;
    if (b.kind == BodyKind::kRobot) {
      auto it = overlay.robot_colors.find(b.index);
      if (it != overlay.robot_colors.end()) fill = it->second;
    }
    const std::vector<Vec2> outline = px_all(ShapeOutlineWorld(b.shape, b.pose, view.scale));
    list.NextLayer();
    list.SetColor(fill);
    list.FillConvex(outline);
    list.NextLayer();
    list.SetColor(Darker(fill));
    list.StrokeLoop(outline);
    if (b.kind == BodyKind::kRobot) {
      // The heading mark: a wedge from just ahead of the centre to near the
      // front edge, so the centre pixel keeps the robot's color.
      const Vec2 half = HalfExtents(b.shape);
      list.NextLayer();
      list.SetColor(Contrasting(fill));
      list.FillConvex({px(ToWorld(b.pose, {0.15 * half.x, -0.55 * half.y})),
                       px(ToWorld(b.pose, {0.85 * half.x, 0})),
                       px(ToWorld(b.pose, {0.15 * half.x, 0.55 * half.y}))});
    }
  }
  list.SetLayered(false);

  // Sight lines and task lines.
  list.SetBlend(true);
  for (const SightLine& s : overlay.sight_lines) {
    if (s.body_a < 0 || s.body_b < 0 || static_cast<std::size_t>(s.body_a) >= bodies.size() ||
        static_cast<std::size_t>(s.body_b) >= bodies.size()) {
      continue;
    }
    const Pose2& a = bodies[s.body_a].pose;
    const Pose2& b = bodies[s.body_b].pose;
    list.SetColor(s.color);
    list.FillSegment(px({a.x, a.y}), px({b.x, b.y}), 2.0);
  }
  const int label_scale = options_.text_scale;
  for (const PointLine& l : overlay.point_lines) {
    const BodyState* r = find_robot(l.robot);
    if (r == nullptr) continue;
    const Vec2 p = px(l.point);
    list.SetColor(l.color);
    list.FillSegment(px({r->pose.x, r->pose.y}), p, 2.0);
    list.FillSegment({p.x - 5, p.y - 5}, {p.x + 5, p.y + 5}, 2.0);
    list.FillSegment({p.x - 5, p.y + 5}, {p.x + 5, p.y - 5}, 2.0);
    if (!l.label.empty()) {
      // A label that would run off the right edge is moved left just enough
      // to stay in the picture.
      int x = static_cast<int>(std::lround(p.x)) + 7;
      const int width = TextWidth(l.label, label_scale);
      if (x + width > options_.width - 2) x = std::max(0, options_.width - 2 - width);
      list.DrawText(l.label, x, static_cast<int>(std::lround(p.y)) - kGlyphHeight * label_scale - 3,
                    label_scale);
    }
  }
  for (const TextLabel& l : overlay.labels) {
    const Vec2 p = px(l.position);
    list.SetColor(l.color);
    list.DrawText(l.text, static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)), label_scale);
  }
  list.SetBlend(false);

  // Everything from here on is opaque text and whole-pixel rectangles on
  // top of the picture.
  list.BeginSoftwareLayer();
  if (options_.robot_ids) {
    const int id_scale = std::max(1, options_.text_scale - 1);
    list.SetColor(Color{20, 20, 20});
    for (const BodyState& b : bodies) {
      if (b.kind != BodyKind::kRobot || b.id.empty()) continue;
      const Vec2 half = HalfExtents(b.shape);
      const double r_px = std::max(half.x, half.y) * view.scale;
      const Vec2 c = px({b.pose.x, b.pose.y});
      list.DrawText(b.id, static_cast<int>(std::lround(c.x + r_px)) + 1,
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
    list.SetColor(Color{20, 20, 20});
    list.FillPixelRect(x0, bar_y, x0 + bar, bar_y + 3);
    list.FillPixelRect(x0, bar_y - 4, x0 + 2, bar_y + 7);
    list.FillPixelRect(x0 + bar - 2, bar_y - 4, x0 + bar, bar_y + 7);
    list.DrawText(label, x0 + bar + 6, text_top, s);
  }

  if (overlay.time >= 0) {
    char text[48];
    std::snprintf(text, sizeof text, "t = %.2f s", overlay.time);
    list.SetColor(Color{20, 20, 20});
    list.DrawText(text, 4, 4, options_.text_scale);
  }

  list.Submit();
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
  list.PaintSoftwareLayer(&image);
  return image;
}

}  // namespace coalesce::sim
