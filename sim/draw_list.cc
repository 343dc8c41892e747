#include "sim/draw_list.h"

#include <algorithm>
#include <cmath>

#include "sim/render.h"

namespace coalesce::sim {
namespace {

// Half the fringe: the fringe runs from 0.5 px inside an edge (full alpha)
// to 0.5 px outside it (alpha 0), so a pixel centred on the edge gets half.
constexpr double kHalfFringe = 0.5;

double SignedArea(const std::vector<Vec2>& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2& u = p[i];
    const Vec2& v = p[(i + 1) % p.size()];
    a += u.x * v.y - v.x * u.y;
  }
  return 0.5 * a;
}

// Unit normal of edge a->b pointing out of a polygon of orientation `sign`.
Vec2 OutwardNormal(Vec2 a, Vec2 b, double sign) {
  const Vec2 d = b - a;
  const double len = Norm(d);
  if (len <= 1e-12) return {0, 0};
  return {sign * d.y / len, -sign * d.x / len};
}

// Drops points within 1e-3 px of their predecessor: a zero-length edge has
// no normal.
std::vector<Vec2> Dedup(const std::vector<Vec2>& px) {
  std::vector<Vec2> out;
  out.reserve(px.size());
  for (const Vec2& p : px) {
    if (out.empty() || Norm(p - out.back()) > 1e-3) out.push_back(p);
  }
  while (out.size() > 1 && Norm(out.front() - out.back()) <= 1e-3) out.pop_back();
  return out;
}

void Rgba(ColorA c, std::uint8_t a, std::uint8_t* out) {
  out[0] = c.r;
  out[1] = c.g;
  out[2] = c.b;
  out[3] = a;
}

}  // namespace

std::vector<Vec2> OffsetPolygon(const std::vector<Vec2>& px, double d) {
  const std::size_t n = px.size();
  std::vector<Vec2> out(px);
  if (n < 3) return out;
  const double sign = SignedArea(px) >= 0 ? 1.0 : -1.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 n1 = OutwardNormal(px[(i + n - 1) % n], px[i], sign);
    const Vec2 n2 = OutwardNormal(px[i], px[(i + 1) % n], sign);
    const double denom = 1 + n1.x * n2.x + n1.y * n2.y;
    // The miter (n1 + n2) / (1 + n1.n2) moves both edges by exactly 1.
    Vec2 m = denom > 1e-6 ? Vec2{(n1.x + n2.x) / denom, (n1.y + n2.y) / denom} : n1;
    const double len = Norm(m);
    if (len > 4) m = Vec2{m.x * 4 / len, m.y * 4 / len};
    out[i] = {px[i].x + d * m.x, px[i].y + d * m.y};
  }
  return out;
}

void DrawList::Clear() {
  vertices_.clear();
  runs_.clear();
  scissor_ = false;
  blend_ = true;
}

void DrawList::Push(Vec2 p, const std::uint8_t* rgba) {
  vertices_.push_back({static_cast<float>(p.x), static_cast<float>(p.y), {rgba[0], rgba[1], rgba[2], rgba[3]}});
}

void DrawList::Triangle(Vec2 a, Vec2 b, Vec2 c, const std::uint8_t* ca, const std::uint8_t* cb,
                        const std::uint8_t* cc) {
  if (runs_.empty() || runs_.back().scissor != scissor_ || runs_.back().blend != blend_) {
    runs_.push_back({scissor_, blend_, vertices_.size(), 0});
  }
  Push(a, ca);
  Push(b, cb);
  Push(c, cc);
  runs_.back().count += 3;
}

void DrawList::FillRect(double x0, double y0, double x1, double y1, ColorA c) {
  std::uint8_t k[4];
  Rgba(c, c.a, k);
  Triangle({x0, y0}, {x1, y0}, {x1, y1}, k, k, k);
  Triangle({x0, y0}, {x1, y1}, {x0, y1}, k, k, k);
}

void DrawList::Ring(const std::vector<Vec2>& inner, const std::vector<Vec2>& outer, const std::uint8_t* c_in,
                    const std::uint8_t* c_out) {
  const std::size_t n = inner.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    Triangle(inner[i], inner[j], outer[j], c_in, c_in, c_out);
    Triangle(inner[i], outer[j], outer[i], c_in, c_out, c_out);
  }
}

void DrawList::FillPolygon(const std::vector<Vec2>& px, ColorA c) {
  const std::vector<Vec2> p = Dedup(px);
  if (p.size() < 3) return;
  FillStar(p[0], p, c);
}

void DrawList::FillStar(Vec2 centre, const std::vector<Vec2>& px, ColorA c) {
  const std::vector<Vec2> p = Dedup(px);
  if (p.size() < 3) return;
  std::uint8_t solid[4], clear[4];
  Rgba(c, c.a, solid);
  Rgba(c, 0, clear);
  if (!antialias_) {
    for (std::size_t i = 0; i < p.size(); ++i) Triangle(centre, p[i], p[(i + 1) % p.size()], solid, solid, solid);
    return;
  }
  // The fill stops half a pixel inside the edge; the fringe covers the
  // pixel across it.
  const std::vector<Vec2> inner = OffsetPolygon(p, -kHalfFringe);
  const std::vector<Vec2> outer = OffsetPolygon(p, kHalfFringe);
  const std::size_t n = inner.size();
  // The fan's two triangles at inner[0] as they are (around a wedge's
  // apex they overlap, and blended overlap shows); the rest in fat pieces.
  Triangle(centre, inner[n - 1], inner[0], solid, solid, solid);
  Triangle(centre, inner[0], inner[1], solid, solid, solid);
  FillFanBody(centre, inner, solid);
  Ring(inner, outer, solid, clear);
}

namespace {

// Twice the signed area of triangle a, b, c.
double Cross(Vec2 a, Vec2 b, Vec2 c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }

}  // namespace

// The fan triangles (centre, q[i], q[i + 1]) for i in 1..n-2 cover the
// polygon centre, q[1], ..., q[n-1] once when they turn one way. A fan of
// a wide wedge is slivers meeting at the apex: llvmpipe shades every 4 x 4
// block a sliver's edge crosses for each sliver touching it, so a laser's
// 270 degree fan cost twice its pixels. The same polygon cut into convex
// pieces (each of centre and consecutive q's), each triangulated by
// halving its arc, covers exactly the same pixels once (the fill rule
// gives a pixel on an inner edge to one side only, and the colour is
// constant), in triangles as fat as the outline allows.
void DrawList::FillFanBody(Vec2 centre, const std::vector<Vec2>& q, const std::uint8_t* c) {
  const std::size_t n = q.size();
  if (n < 3) return;
  const double sign = Cross(centre, q[1], q[2]) >= 0 ? 1.0 : -1.0;
  std::size_t first = 1;
  while (first + 1 < n) {
    // Extend the piece centre, q[first..last] while it stays strictly convex.
    std::size_t last = first + 1;
    if (sign * Cross(centre, q[first], q[last]) <= 0) {
      Triangle(centre, q[first], q[last], c, c, c);  // not a fan that turns one way: as it was
      first = last;
      continue;
    }
    while (last + 1 < n && sign * Cross(q[last - 1], q[last], q[last + 1]) > 0 &&
           sign * Cross(q[last], q[last + 1], centre) > 0 && sign * Cross(q[last + 1], centre, q[first]) > 0) {
      ++last;
    }
    Triangle(centre, q[first], q[last], c, c, c);
    FillArcSegment(q, first, last, c);
    first = last;
  }
}

// The convex polygon q[a..b] (its chord q[a], q[b] closing it), halved at
// its middle point until only triangles are left.
void DrawList::FillArcSegment(const std::vector<Vec2>& q, std::size_t a, std::size_t b, const std::uint8_t* c) {
  if (b - a < 2) return;
  const std::size_t m = a + (b - a) / 2;
  Triangle(q[a], q[m], q[b], c, c, c);
  FillArcSegment(q, a, m, c);
  FillArcSegment(q, m, b, c);
}

void DrawList::FillBordered(const std::vector<Vec2>& px, ColorA fill, ColorA edge, double width) {
  const std::vector<Vec2> p = Dedup(px);
  if (p.size() < 3) return;
  std::uint8_t inside[4], solid[4], clear[4];
  Rgba(fill, fill.a, inside);
  Rgba(edge, edge.a, solid);
  Rgba(edge, 0, clear);
  // Fill, border and fringe as three concentric bands: no pixel is drawn
  // twice except along the band seams, and the border hides the fill's edge.
  const double fringe = antialias_ ? kHalfFringe : 0.0;
  const std::vector<Vec2> in = OffsetPolygon(p, -std::max(width, 1.0));
  const std::vector<Vec2> mid = OffsetPolygon(p, -fringe);
  for (std::size_t i = 1; i + 1 < in.size(); ++i) Triangle(in[0], in[i], in[i + 1], inside, inside, inside);
  Ring(in, mid, solid, solid);
  if (antialias_) Ring(mid, OffsetPolygon(p, fringe), solid, clear);
}

void DrawList::StrokeLoop(const std::vector<Vec2>& px, double width, ColorA c) {
  const std::vector<Vec2> p = Dedup(px);
  if (p.size() < 3) return;
  std::uint8_t solid[4], clear[4];
  Rgba(c, c.a, solid);
  Rgba(c, 0, clear);
  const double half = 0.5 * std::max(width, 1.0);
  const double fringe = antialias_ ? kHalfFringe : 0.0;
  const std::vector<Vec2> core_in = OffsetPolygon(p, -(half - fringe));
  const std::vector<Vec2> core_out = OffsetPolygon(p, half - fringe);
  Ring(core_in, core_out, solid, solid);
  if (!antialias_) return;
  Ring(core_out, OffsetPolygon(p, half + fringe), solid, clear);
  Ring(core_in, OffsetPolygon(p, -(half + fringe)), solid, clear);
}

void DrawList::Segment(Vec2 a, Vec2 b, double width, ColorA c) {
  const Vec2 d = b - a;
  const double len = Norm(d);
  if (len <= 1e-9) return;
  const Vec2 n{-d.y / len * width * 0.5, d.x / len * width * 0.5};
  FillPolygon({a + n, b + n, b - n, a - n}, c);
}

void DrawList::DashedCircle(Vec2 centre, double r, double width, int dashes, double on, ColorA c) {
  if (r <= 0 || dashes < 1) return;
  const double period = 2 * M_PI / dashes;
  for (int k = 0; k < dashes; ++k) {
    const double a0 = k * period, a1 = a0 + on * period;
    // Each dash as one quad per chord of at most ~4 px, so it follows the arc.
    const int pieces = std::max(1, static_cast<int>(std::ceil((a1 - a0) * r / 4)));
    for (int i = 0; i < pieces; ++i) {
      const double u = a0 + (a1 - a0) * i / pieces, v = a0 + (a1 - a0) * (i + 1) / pieces;
      Segment({centre.x + r * std::cos(u), centre.y + r * std::sin(u)},
              {centre.x + r * std::cos(v), centre.y + r * std::sin(v)}, width, c);
    }
  }
}

}  // namespace coalesce::sim
