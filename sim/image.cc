#include "sim/image.h"

#include <png.h>
#include <zlib.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace coalesce::sim {
namespace {

// ---------------------------------------------------------------------------
// PNG writing: our own chunk writer over zlib instead of libpng's, for speed
// on rendered frames (see WritePng in image.h). The format is PNG 1.2 (ISO/IEC
// 15948): signature, IHDR, PLTE (indexed images only), one IDAT, IEND, each
// chunk length + type + data + CRC-32 over type and data.

constexpr std::array<std::uint8_t, 8> kPngSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
constexpr int kPngColorRgb = 2;
constexpr int kPngColorIndexed = 3;
constexpr std::uint8_t kFilterNone = 0;
constexpr std::uint8_t kFilterUp = 2;
constexpr int kMaxPalette = 256;

// The zlib stream and buffers of one thread, kept between calls: a fresh
// deflate state is ~270 kB of allocations per file (libpng's writer makes
// one per file, ~40 page faults each here); kept, a frame allocates nothing.
struct EncoderState {
  z_stream zs{};
  bool initialised = false;
  int level = -1;
  int strategy = Z_DEFAULT_STRATEGY;
  std::vector<std::uint8_t> filtered;  // filter byte + row, per row
  std::vector<std::uint8_t> palette;   // r, g, b per entry of an indexed image
  std::vector<std::uint8_t> file;      // the whole PNG file

  EncoderState() = default;
  EncoderState(const EncoderState&) = delete;
  EncoderState& operator=(const EncoderState&) = delete;
  ~EncoderState() {
    if (initialised) deflateEnd(&zs);
  }

  // Ready to compress a new stream at `level` with zlib `strategy`; false
  // when zlib is out of memory.
  bool Reset(int new_level, int new_strategy) {
    if (initialised && level == new_level && strategy == new_strategy) return deflateReset(&zs) == Z_OK;
    if (initialised) deflateEnd(&zs);
    zs = z_stream{};
    // memLevel 6 (hash table of 16 k entries, half of zlib's default) keeps
    // the state in cache; measured as fast or faster and within 1% in size
    // on rendered frames.
    initialised = deflateInit2(&zs, new_level, Z_DEFLATED, 15, 6, new_strategy) == Z_OK;
    level = initialised ? new_level : -1;
    strategy = new_strategy;
    return initialised;
  }
};

EncoderState& ThreadEncoder() {
  thread_local EncoderState state;
  return state;
}

void PutU32(std::vector<std::uint8_t>* out, std::uint32_t v) {
  out->push_back(static_cast<std::uint8_t>(v >> 24));
  out->push_back(static_cast<std::uint8_t>(v >> 16));
  out->push_back(static_cast<std::uint8_t>(v >> 8));
  out->push_back(static_cast<std::uint8_t>(v));
}

// Appends the chunk header (length, type) and returns where the type starts,
// for FinishChunk's CRC.
std::size_t BeginChunk(std::vector<std::uint8_t>* out, std::uint32_t length, const char* type) {
  PutU32(out, length);
  const std::size_t start = out->size();
  out->insert(out->end(), type, type + 4);
  return start;
}

void FinishChunk(std::vector<std::uint8_t>* out, std::size_t type_start) {
  const uLong crc = crc32(0L, out->data() + type_start,
                          static_cast<uInt>(out->size() - type_start));
  PutU32(out, static_cast<std::uint32_t>(crc));
}

// Builds the indexed form of `image` into `filtered`, each row filtered Up
// (filter byte, then each palette index minus the one above it), and the
// palette (r, g, b per entry, in order of first appearance, so the same image
// gives the same file). False when the image has more than 256 colors.
bool IndexImage(const Image& image, std::vector<std::uint8_t>* filtered,
                std::vector<std::uint8_t>* palette) {
  // Open addressing over 24-bit colors; 1024 slots for at most 256 entries.
  constexpr std::uint32_t kSlots = 1024;
  constexpr std::uint32_t kEmpty = 0xffffffffu;
  std::array<std::uint32_t, kSlots> keys;
  std::array<std::uint8_t, kSlots> values{};
  keys.fill(kEmpty);
  int colors = 0;
  palette->clear();
  const int w = image.width;
  const std::size_t row_bytes = static_cast<std::size_t>(w) + 1;
  filtered->resize(row_bytes * image.height);
  // Rendered frames are runs of one color: the previous pixel's answer is
  // reused until the color changes.
  std::uint32_t last = kEmpty;
  std::uint8_t last_index = 0;
  for (int y = 0; y < image.height; ++y) {
    const std::uint8_t* src = image.rgb.data() + static_cast<std::size_t>(y) * w * 3;
    std::uint8_t* dst = filtered->data() + row_bytes * y;
    *dst++ = y == 0 ? kFilterNone : kFilterUp;
    for (int x = 0; x < w; ++x, src += 3) {
      const std::uint32_t c = src[0] | (src[1] << 8) | (static_cast<std::uint32_t>(src[2]) << 16);
      if (c != last) {
        std::uint32_t slot = (c * 2654435761u) >> 22;  // Fibonacci hashing, top 10 bits
        while (keys[slot] != kEmpty && keys[slot] != c) slot = (slot + 1) & (kSlots - 1);
        if (keys[slot] == kEmpty) {
          if (colors == kMaxPalette) return false;
          keys[slot] = c;
          values[slot] = static_cast<std::uint8_t>(colors++);
          palette->insert(palette->end(), src, src + 3);
        }
        last = c;
        last_index = values[slot];
      }
      dst[x] = last_index;
    }
  }
  // Up from the bottom row upwards, so each row above is still unfiltered.
  for (int y = image.height - 1; y > 0; --y) {
    std::uint8_t* row = filtered->data() + row_bytes * y + 1;
    const std::uint8_t* above = row - row_bytes;
    for (int x = 0; x < w; ++x) row[x] = static_cast<std::uint8_t>(row[x] - above[x]);
  }
  return true;
}

// Each row as filter Up (the byte difference to the row above; the first row
// unfiltered): on flat areas it leaves zeros that deflate codes as long runs.
void FilterRgbUp(const Image& image, std::vector<std::uint8_t>* filtered) {
  const std::size_t stride = static_cast<std::size_t>(image.width) * 3;
  filtered->resize((stride + 1) * image.height);
  for (int y = 0; y < image.height; ++y) {
    const std::uint8_t* src = image.rgb.data() + stride * y;
    std::uint8_t* dst = filtered->data() + (stride + 1) * y;
    if (y == 0) {
      dst[0] = kFilterNone;
      std::memcpy(dst + 1, src, stride);
      continue;
    }
    dst[0] = kFilterUp;
    const std::uint8_t* above = src - stride;
    for (std::size_t i = 0; i < stride; ++i) dst[1 + i] = static_cast<std::uint8_t>(src[i] - above[i]);
  }
}

// Encodes `image` into state->file; returns an error message or "".
std::string EncodePng(const Image& image, int level, EncoderState* state) {
  const std::vector<std::uint8_t>& palette = state->palette;
  const bool indexed = IndexImage(image, &state->filtered, &state->palette);
  if (!indexed) FilterRgbUp(image, &state->filtered);
  // At level 1 indexed rows go through zlib's run-length strategy: filtered
  // Up, a rendered frame's index rows are mostly runs of zeros and of one
  // value, which it finds faster than the hash chains and codes smaller
  // (bench frame 21 kB instead of 24 kB, ~7% faster). RGB rows repeat with a
  // period of 3 bytes that run-length coding cannot use (60 kB instead of
  // 36 kB), and higher levels ask for the smaller file.
  const int strategy = indexed && level == 1 ? Z_RLE : Z_DEFAULT_STRATEGY;
  if (!state->Reset(level, strategy)) return "zlib: out of memory";

  std::vector<std::uint8_t>& out = state->file;
  // assign, not clear() + insert(): GCC 12 at -O3 inlines insert into an
  // emptied vector and warns of a bogus out-of-bounds memmove (-Warray-bounds).
  out.assign(kPngSignature.begin(), kPngSignature.end());
  std::size_t chunk = BeginChunk(&out, 13, "IHDR");
  PutU32(&out, static_cast<std::uint32_t>(image.width));
  PutU32(&out, static_cast<std::uint32_t>(image.height));
  out.push_back(8);  // bit depth
  out.push_back(static_cast<std::uint8_t>(indexed ? kPngColorIndexed : kPngColorRgb));
  out.push_back(0);  // compression: deflate
  out.push_back(0);  // filter method: adaptive (per-row filter byte)
  out.push_back(0);  // no interlace
  FinishChunk(&out, chunk);
  if (indexed) {
    chunk = BeginChunk(&out, static_cast<std::uint32_t>(palette.size()), "PLTE");
    out.insert(out.end(), palette.begin(), palette.end());
    FinishChunk(&out, chunk);
  }

  // One IDAT holding the whole zlib stream, compressed straight into the file
  // buffer; its length is patched in afterwards.
  z_stream& zs = state->zs;
  const uLong bound = deflateBound(&zs, static_cast<uLong>(state->filtered.size()));
  const std::size_t length_at = out.size();
  chunk = BeginChunk(&out, 0, "IDAT");
  const std::size_t data_at = out.size();
  out.resize(data_at + bound);
  zs.next_in = state->filtered.data();
  zs.avail_in = static_cast<uInt>(state->filtered.size());
  zs.next_out = out.data() + data_at;
  zs.avail_out = static_cast<uInt>(bound);
  if (deflate(&zs, Z_FINISH) != Z_STREAM_END) {
    return std::string("zlib: ") + (zs.msg != nullptr ? zs.msg : "deflate did not finish");
  }
  const std::uint32_t idat_length = static_cast<std::uint32_t>(zs.total_out);
  out.resize(data_at + idat_length);
  for (int i = 0; i < 4; ++i) out[length_at + i] = static_cast<std::uint8_t>(idat_length >> (24 - 8 * i));
  FinishChunk(&out, chunk);

  chunk = BeginChunk(&out, 0, "IEND");
  FinishChunk(&out, chunk);
  return "";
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
  // zlib takes at most 4 GiB per call and a PNG chunk at most 2^31 - 1 bytes.
  if (static_cast<std::uint64_t>(image.width + 1) * image.height * 3 > 0x7fff0000u) {
    throw std::runtime_error(path + ": cannot write PNG: image too large (" +
                             std::to_string(image.width) + "x" + std::to_string(image.height) + ")");
  }
  EncoderState& state = ThreadEncoder();
  const std::string error = EncodePng(image, compression_level, &state);
  if (!error.empty()) throw std::runtime_error(path + ": cannot write PNG: " + error);
  std::FILE* file = std::fopen(path.c_str(), "wbe");  // close-on-exec
  if (file == nullptr) {
    throw std::runtime_error(path + ": cannot open for writing: " + std::strerror(errno));
  }
  const bool wrote = std::fwrite(state.file.data(), 1, state.file.size(), file) == state.file.size();
  const int write_errno = errno;
  const bool closed = std::fclose(file) == 0;
  if (!wrote) throw std::runtime_error(path + ": cannot write PNG: " + std::strerror(write_errno));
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
