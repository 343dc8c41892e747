// An RGB8 image buffer and PNG input/output (libpng).
#ifndef COALESCE_SIM_IMAGE_H_
#define COALESCE_SIM_IMAGE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "sim/geometry.h"

namespace coalesce::sim {

// Pixels in rows, top row first, each pixel three bytes r, g, b; `rgb` holds
// exactly width * height * 3 bytes.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3, 0) {}

  // The pixel in column x (from the left) and row y (from the top); the
  // caller keeps 0 <= x < width and 0 <= y < height.
  Color At(int x, int y) const {
    const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

// Writes `image` as an 8-bit RGB PNG. compression_level is zlib's 0..9
// (1: fast, what snapshots use). Throws std::runtime_error naming the path
// and libpng's message when the file cannot be written.
void WritePng(const std::string& path, const Image& image, int compression_level = 1);

// Reads any PNG libpng understands, converted to 8-bit RGB (alpha dropped
// over black). Throws std::runtime_error naming the path on failure.
Image ReadPng(const std::string& path);

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_IMAGE_H_
