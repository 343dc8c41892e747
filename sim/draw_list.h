// The shapes of one rendered frame, collected on the CPU as coloured
// triangles in pixel coordinates (origin top-left, y down) and sent to GL in
// a few draw calls (render.cc owns the context). Anti-aliasing is
// coverage-based geometry, not multisampling (which OSMesa's legacy contexts
// do not offer): every filled edge gets a 1 px fringe whose alpha falls from
// the shape's to 0 across the edge, so an edge pixel is blended by roughly
// the fraction of it the shape covers.
#ifndef COALESCE_SIM_DRAW_LIST_H_
#define COALESCE_SIM_DRAW_LIST_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/geometry.h"

namespace coalesce::sim {

struct ColorA;

class DrawList {
 public:
  struct Vertex {
    float x, y;
    std::uint8_t rgba[4];
  };
  // Consecutive triangles drawn with the same scissor state.
  struct Run {
    bool scissor = false;
    bool blend = true;      // off only for opaque shapes drawn first (floor, walls)
    std::size_t first = 0;  // index of the first vertex
    std::size_t count = 0;  // vertices
  };

  void Clear();
  // Off: shapes ignore the coverage fringe (hard edges, exact colors).
  void SetAntialias(bool on) { antialias_ = on; }
  bool antialias() const { return antialias_; }
  // Clips what follows to the scissor box render.cc set (the floor).
  void SetScissor(bool on) { scissor_ = on; }
  // Off: what follows is opaque and drawn without reading the frame back
  // (llvmpipe blends at a quarter of the speed it fills); on by default.
  void SetBlend(bool on) { blend_ = on; }

  // An axis-aligned rectangle with hard edges, e.g. on whole pixels.
  void FillRect(double x0, double y0, double x1, double y1, ColorA c);
  // A convex polygon, or one star-shaped around its first point (a sensor
  // wedge), filled, with an anti-aliased edge.
  void FillPolygon(const std::vector<Vec2>& px, ColorA c);
  // A polygon star-shaped around `centre` (a detection star).
  void FillStar(Vec2 centre, const std::vector<Vec2>& px, ColorA c);
  // A body: `fill` inside a border of `edge` color `width` px wide just
  // inside the outline, the outline's outside edge anti-aliased.
  void FillBordered(const std::vector<Vec2>& px, ColorA fill, ColorA edge, double width);
  // The outline of a closed polygon, `width` px wide centred on its edges.
  void StrokeLoop(const std::vector<Vec2>& px, double width, ColorA c);
  // A segment `width` px wide (a quad, independent of GL line widths).
  void Segment(Vec2 a, Vec2 b, double width, ColorA c);
  // A dashed circle of radius `r` px: `dashes` dashes, each `on` (0..1) of
  // its period.
  void DashedCircle(Vec2 centre, double r, double width, int dashes, double on, ColorA c);

  const std::vector<Vertex>& vertices() const { return vertices_; }
  const std::vector<Run>& runs() const { return runs_; }

 private:
  void Triangle(Vec2 a, Vec2 b, Vec2 c, const std::uint8_t* ca, const std::uint8_t* cb,
                const std::uint8_t* cc);
  void Push(Vec2 p, const std::uint8_t* rgba);
  // The fan (centre, q[i], q[i + 1]), i in 1..n-2, in fat triangles (draw_list.cc).
  void FillFanBody(Vec2 centre, const std::vector<Vec2>& q, const std::uint8_t* c);
  void FillArcSegment(const std::vector<Vec2>& q, std::size_t a, std::size_t b, const std::uint8_t* c);
  // The fringe ring between `inner` and `outer` (same length, closed).
  void Ring(const std::vector<Vec2>& inner, const std::vector<Vec2>& outer, const std::uint8_t* c_in,
            const std::uint8_t* c_out);

  std::vector<Vertex> vertices_;
  std::vector<Run> runs_;
  bool scissor_ = false;
  bool blend_ = true;
  bool antialias_ = true;
};

// The points of closed polygon `px` moved `d` px along the outward miter of
// each corner (negative: inward); miters longer than 4 d are clipped so that
// sharp corners do not spike.
std::vector<Vec2> OffsetPolygon(const std::vector<Vec2>& px, double d);

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_DRAW_LIST_H_
