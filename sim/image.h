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

// Writes `image` as a PNG that decodes to exactly its pixels: 8-bit indexed
// color (palette in order of first appearance) when it has at most 256
// colors, as rendered frames do, else 8-bit RGB; rows filtered Up. Indexing
// makes deflate's input a third as long: a 100-robot 640x480 frame encodes
// in ~1.3 ms to 21 kB instead of ~3 ms to 36 kB.
// compression_level is zlib's 0..9 (1: fast, what snapshots use). Keeps a
// zlib stream and ~2 MB of buffers per calling thread between calls (freed
// at thread exit); same input, same bytes. Throws std::runtime_error naming
// the path and the reason when the file cannot be written.
void WritePng(const std::string& path, const Image& image, int compression_level = 1);

// Reads any PNG libpng understands, converted to 8-bit RGB (alpha dropped
// over black). Throws std::runtime_error naming the path on failure.
Image ReadPng(const std::string& path);

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_IMAGE_H_
