#include "sim/text.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>

namespace coalesce::sim {
namespace {

// ---------------------------------------------------------------------------
// The fallback font: 5x7 cells per glyph, '#' lit, scaled by whole pixels.
// Our own design; unknown characters draw as '?'. Used only when the
// TrueType face cannot be loaded.
struct CellGlyph {
  char c;
  const char* rows[7];
};

constexpr CellGlyph kCellGlyphs[] = {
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

constexpr int kCellColumns = 5;
constexpr int kCellRows = 7;
constexpr int kCellAdvance = 6;  // one empty column between glyphs

const CellGlyph& FindCellGlyph(char32_t c) {
  for (const CellGlyph& g : kCellGlyphs) {
    if (static_cast<char32_t>(static_cast<unsigned char>(g.c)) == c) return g;
  }
  for (const CellGlyph& g : kCellGlyphs) {
    if (g.c == '?') return g;
  }
  return kCellGlyphs[0];
}

// Whole pixels per cell for a requested em size: 7 rows fill ~3/4 of the em.
int CellScale(int size_px) { return std::max(1, static_cast<int>(std::lround(size_px * 0.75 / kCellRows))); }

}  // namespace

std::u32string DecodeUtf8(const std::string& text) {
  std::u32string out;
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    int extra = c < 0x80 ? 0 : (c >> 5) == 0x6 ? 1 : (c >> 4) == 0xe ? 2 : (c >> 3) == 0x1e ? 3 : -1;
    if (extra < 0 || i + extra >= text.size() + (extra == 0 ? 1 : 0)) {
      out.push_back(0xfffd);
      ++i;
      continue;
    }
    char32_t cp = extra == 0 ? c : c & (0x3f >> extra);
    bool ok = true;
    for (int k = 1; k <= extra; ++k) {
      const unsigned char cc = static_cast<unsigned char>(text[i + k]);
      if ((cc & 0xc0) != 0x80) ok = false;
      cp = (cp << 6) | (cc & 0x3f);
    }
    out.push_back(ok ? cp : 0xfffd);
    i += ok ? extra + 1 : 1;
  }
  return out;
}

TextRenderer::TextRenderer(const std::string& font_path) {
  FT_Library library = nullptr;
  if (FT_Init_FreeType(&library) != 0) {
    error_ = "FreeType could not be initialised; using the built-in bitmap font";
    return;
  }
  library_ = library;
  FT_Face face = nullptr;
  const FT_Error e = FT_New_Face(library, font_path.c_str(), 0, &face);
  if (e != 0) {
    const char* why = FT_Error_String(e);
    error_ = "font " + font_path + ": cannot be loaded (" + (why != nullptr ? why : "FreeType error " + std::to_string(e)) +
             "; install fonts-dejavu-core); using the built-in bitmap font";
    return;
  }
  face_ = face;
}

TextRenderer::~TextRenderer() {
  if (face_ != nullptr) FT_Done_Face(static_cast<FT_Face>(face_));
  if (library_ != nullptr) FT_Done_FreeType(static_cast<FT_Library>(library_));
}

TextRenderer::Size& TextRenderer::SizeOf(int size_px) {
  auto it = sizes_.find(size_px);
  if (it != sizes_.end()) return it->second;
  Size size;
  if (face_ != nullptr) {
    FT_Face face = static_cast<FT_Face>(face_);
    FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(size_px));
    // 26.6 fixed point, rounded outwards so the line box holds every glyph.
    size.ascent = static_cast<int>((face->size->metrics.ascender + 63) >> 6);
    size.descent = static_cast<int>((-face->size->metrics.descender + 63) >> 6);
  } else {
    size.ascent = kCellRows * CellScale(size_px);
    size.descent = CellScale(size_px);
  }
  return sizes_.emplace(size_px, std::move(size)).first->second;
}

TextRenderer::Glyph TextRenderer::BitmapGlyph(int size_px, char32_t c) const {
  const int s = CellScale(size_px);
  const CellGlyph& cell = FindCellGlyph(c);
  Glyph g;
  g.width = kCellColumns * s;
  g.height = kCellRows * s;
  g.left = 0;
  g.top = kCellRows * s;
  g.advance = kCellAdvance * s;
  g.coverage.assign(static_cast<std::size_t>(g.width) * g.height, 0);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      if (cell.rows[y / s][x / s] == '#') g.coverage[static_cast<std::size_t>(y) * g.width + x] = 255;
    }
  }
  return g;
}

TextRenderer::Glyph TextRenderer::Rasterise(int size_px, char32_t c) {
  if (face_ == nullptr) return BitmapGlyph(size_px, c);
  FT_Face face = static_cast<FT_Face>(face_);
  FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(size_px));
  FT_UInt index = FT_Get_Char_Index(face, c);
  if (index == 0) index = FT_Get_Char_Index(face, U'?');
  Glyph g;
  // Hinted outlines rendered to 8-bit coverage (FT_RENDER_MODE_NORMAL).
  if (FT_Load_Glyph(face, index, FT_LOAD_DEFAULT) != 0 || FT_Render_Glyph(face->glyph, FT_RENDER_MODE_NORMAL) != 0) {
    return BitmapGlyph(size_px, c);
  }
  const FT_GlyphSlot slot = face->glyph;
  const FT_Bitmap& bm = slot->bitmap;
  g.width = static_cast<int>(bm.width);
  g.height = static_cast<int>(bm.rows);
  g.left = slot->bitmap_left;
  g.top = slot->bitmap_top;
  g.advance = static_cast<int>((slot->advance.x + 32) >> 6);
  g.coverage.resize(static_cast<std::size_t>(g.width) * g.height);
  for (int y = 0; y < g.height; ++y) {
    const unsigned char* row = bm.buffer + static_cast<std::ptrdiff_t>(y) * bm.pitch;
    std::copy(row, row + g.width, g.coverage.begin() + static_cast<std::ptrdiff_t>(y) * g.width);
  }
  return g;
}

const TextRenderer::Glyph& TextRenderer::GlyphOf(Size& size, int size_px, char32_t c) {
  auto it = size.glyphs.find(c);
  if (it != size.glyphs.end()) return it->second;
  return size.glyphs.emplace(c, Rasterise(size_px, c)).first->second;
}

TextMetrics TextRenderer::Measure(const std::string& text, int size_px) {
  Size& size = SizeOf(size_px);
  TextMetrics m;
  m.ascent = size.ascent;
  m.descent = size.descent;
  for (char32_t c : DecodeUtf8(text)) m.width += GlyphOf(size, size_px, c).advance;
  return m;
}

void TextRenderer::Draw(Image* image, const std::string& text, int size_px, int x, int y, std::uint8_t r,
                        std::uint8_t g, std::uint8_t b, std::uint8_t alpha) {
  Size& size = SizeOf(size_px);
  const int baseline = y + size.ascent;
  int pen = x;
  for (char32_t c : DecodeUtf8(text)) {
    const Glyph& glyph = GlyphOf(size, size_px, c);
    const int gx = pen + glyph.left, gy = baseline - glyph.top;
    const int x0 = std::max(0, gx), x1 = std::min(image->width, gx + glyph.width);
    const int y0 = std::max(0, gy), y1 = std::min(image->height, gy + glyph.height);
    for (int py = y0; py < y1; ++py) {
      const std::uint8_t* cov = glyph.coverage.data() + static_cast<std::size_t>(py - gy) * glyph.width - gx;
      std::uint8_t* p = image->rgb.data() + (static_cast<std::size_t>(py) * image->width + x0) * 3;
      for (int px = x0; px < x1; ++px, p += 3) {
        const int a = cov[px] * alpha / 255;
        if (a == 0) continue;
        // Integer "over" with rounding: a = 255 writes the color exactly.
        p[0] = static_cast<std::uint8_t>((r * a + p[0] * (255 - a) + 127) / 255);
        p[1] = static_cast<std::uint8_t>((g * a + p[1] * (255 - a) + 127) / 255);
        p[2] = static_cast<std::uint8_t>((b * a + p[2] * (255 - a) + 127) / 255);
      }
    }
    pen += glyph.advance;
  }
}

}  // namespace coalesce::sim
