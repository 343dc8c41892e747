#include "sim/image.h"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace coalesce::sim {
namespace {

struct PngErrorState {
  char message[256] = {0};
};

void OnPngError(png_structp png, png_const_charp msg) {
  auto* state = static_cast<PngErrorState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof state->message, "%s", msg);
  png_longjmp(png, 1);
}

void OnPngWarning(png_structp, png_const_charp) {}

// Everything libpng may longjmp over is set up before setjmp and not changed
// after it, so no local needs to be volatile and no destructor is skipped.
bool WritePngRows(std::FILE* file, const Image& image, int level, png_bytep* rows,
                  PngErrorState* error) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, error, OnPngError, OnPngWarning);
  if (png == nullptr) {
    std::snprintf(error->message, sizeof error->message, "out of memory");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    std::snprintf(error->message, sizeof error->message, "out of memory");
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, file);
  png_set_compression_level(png, level);
  // Rendered frames are large flat areas: the Up filter alone makes files as
  // small as adaptive filtering (10 kB for a 640x480 scene) in under half its
  // time (2 ms against 5.5 ms at level 1).
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

void WritePng(const std::string& path, const Image& image, int compression_level) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3) {
    throw std::runtime_error(path + ": cannot write PNG: image buffer does not match " +
                             std::to_string(image.width) + "x" + std::to_string(image.height));
  }
  if (compression_level < 0 || compression_level > 9) {
    throw std::runtime_error(path + ": PNG compression level must be 0..9, got " +
                             std::to_string(compression_level));
  }
  std::FILE* file = std::fopen(path.c_str(), "wbe");  // close-on-exec
  if (file == nullptr) {
    throw std::runtime_error(path + ": cannot open for writing: " + std::strerror(errno));
  }
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
  const std::size_t stride = static_cast<std::size_t>(image.width) * 3;
  for (int y = 0; y < image.height; ++y) {
    // libpng only reads the rows; its API is not const-correct.
    rows[y] = const_cast<png_bytep>(image.rgb.data() + stride * y);
  }
  PngErrorState error;
  const bool ok = WritePngRows(file, image, compression_level, rows.data(), &error);
  const bool closed = std::fclose(file) == 0;
  if (!ok) throw std::runtime_error(path + ": cannot write PNG: " + error.message);
  if (!closed) throw std::runtime_error(path + ": cannot write PNG: " + std::strerror(errno));
}

Image ReadPng(const std::string& path) {
  png_image header;
  std::memset(&header, 0, sizeof header);
  header.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&header, path.c_str())) {
    const std::string message = header.message;
    png_image_free(&header);
    throw std::runtime_error(path + ": cannot read PNG: " + message);
  }
  header.format = PNG_FORMAT_RGB;
  Image image(static_cast<int>(header.width), static_cast<int>(header.height));
  if (!png_image_finish_read(&header, nullptr, image.rgb.data(), 0, nullptr)) {
    const std::string message = header.message;
    png_image_free(&header);
    throw std::runtime_error(path + ": cannot read PNG: " + message);
  }
  return image;
}

}  // namespace coalesce::sim
