// Text for the off-screen renderer: FreeType glyphs of a TrueType face
// (DejaVu Sans from Debian's fonts-dejavu-core by default), rasterised once per
// character and size and kept, painted on the CPU into an RGB8 image with
// their anti-aliased coverage. When the font file cannot be loaded a
// built-in 5x7 bitmap font stands in, and error() says why.
#ifndef COALESCE_SIM_TEXT_H_
#define COALESCE_SIM_TEXT_H_

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "sim/image.h"

namespace coalesce::sim {

// Where Debian's fonts-dejavu-core puts the face the renderer uses.
inline constexpr const char* kDefaultFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

// A pixel rectangle, x1 and y1 exclusive.
struct PixelBox {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int Width() const { return x1 - x0; }
  int Height() const { return y1 - y0; }
};

// The metrics of one line of text at one size [px].
struct TextMetrics {
  int width = 0;    // advance of the whole string
  int ascent = 0;   // above the baseline
  int descent = 0;  // below the baseline (positive)
  int Height() const { return ascent + descent; }
};

// One face at any number of pixel sizes. Not thread-safe (the glyph cache
// grows as characters are first drawn). Not copyable.
class TextRenderer {
 public:
  // Loads the TrueType/OpenType face at `font_path`. Never throws for a
  // missing or unreadable font: the bitmap font is used instead and error()
  // names the path, FreeType's reason and the package to install.
  explicit TextRenderer(const std::string& font_path = kDefaultFontPath);
  ~TextRenderer();
  TextRenderer(const TextRenderer&) = delete;
  TextRenderer& operator=(const TextRenderer&) = delete;

  // True when glyphs come from FreeType, false on the bitmap fallback.
  bool freetype() const { return face_ != nullptr; }
  // Why the font could not be loaded ("" when it was).
  const std::string& error() const { return error_; }

  // Metrics of `text` (UTF-8) at `size_px` (the em size in pixels).
  TextMetrics Measure(const std::string& text, int size_px);
  // The box `text` covers with its top-left corner at (x, y): its width by
  // ascent + descent.
  PixelBox Box(const std::string& text, int size_px, int x, int y) {
    const TextMetrics m = Measure(text, size_px);
    return {x, y, x + m.width, y + m.Height()};
  }

  // Paints `text` with the top of its line box at row `y` and its pen
  // starting at column `x`, blending `color` over the image by each pixel's
  // coverage times alpha / 255. Pixels outside the image are skipped.
  void Draw(Image* image, const std::string& text, int size_px, int x, int y, std::uint8_t r,
            std::uint8_t g, std::uint8_t b, std::uint8_t alpha = 255);

 private:
  struct Glyph {
    int width = 0, height = 0;  // of the coverage bitmap [px]
    int left = 0, top = 0;      // bitmap origin relative to the pen and the baseline (top: up)
    int advance = 0;            // [px]
    std::vector<std::uint8_t> coverage;  // width * height, 0..255
  };
  struct Size {
    int ascent = 0, descent = 0;
    std::map<char32_t, Glyph> glyphs;
  };
  Size& SizeOf(int size_px);
  const Glyph& GlyphOf(Size& size, int size_px, char32_t c);
  Glyph Rasterise(int size_px, char32_t c);
  Glyph BitmapGlyph(int size_px, char32_t c) const;

  void* library_ = nullptr;  // FT_Library
  void* face_ = nullptr;     // FT_Face
  std::string error_;
  std::map<int, Size> sizes_;
};

// Decodes UTF-8 into code points; a malformed byte decodes as U+FFFD.
std::u32string DecodeUtf8(const std::string& text);

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_TEXT_H_
