// H.264 MP4 output by piping raw frames into an ffmpeg child process.
#ifndef COALESCE_SIM_VIDEO_H_
#define COALESCE_SIM_VIDEO_H_

#include <sys/types.h>

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "sim/image.h"

namespace coalesce::sim {

struct VideoOptions {
  double fps = 30;                  // frames per simulated-and-played second
  int crf = 23;                     // x264 constant rate factor
  // x264 preset: ultrafast keeps a 640x480 frame near 1 ms of encoding
  // (veryfast: ~5 ms, the pace of a whole video run); flat rendered frames
  // lose little at crf 23.
  std::string preset = "ultrafast";
  std::string ffmpeg = "ffmpeg";    // executable, searched on PATH when it has no '/'
};

// `frame` as yuv420p planes (Y, then Cb, then Cr) of out_width x out_height
// (even, at most one more than the frame's), in `out`: BT.601 studio
// swing, the matrix ffmpeg's swscale used on our rgb24 frames (a decoder
// given no colour tags assumes it below 720 lines), each chroma sample the
// mean of its 2 x 2 pixels; a padding column or row repeats the edge.
void RgbToYuv420p(const Image& frame, int out_width, int out_height, std::vector<std::uint8_t>* out);

// Runs `ffmpeg -loglevel error -y -f rawvideo -pix_fmt yuv420p -s WxH -r FPS
// -i - -c:v libx264 -crf CRF -preset PRESET OUT` with its stdin a pipe.
// yuv420p needs even sizes: an odd width or height is padded by one column
// or row repeating the edge pixels. Not copyable; the destructor closes.
//
// Frames are copied into a queue of kQueued; a thread of the writer's own
// converts each to yuv420p (RgbToYuv420p) and writes it into the pipe (made
// a frame deep), so drawing the next frame overlaps the conversion and
// ffmpeg's encoding of the last: the caller pays the copy, not the wait for
// the encoder, unless ffmpeg falls kQueued frames behind. Converting here
// rather than in ffmpeg (swscale, ~1.1 ms of its 2.9 ms a 640x480 frame)
// halves the bytes through the pipe; our conversion costs ~0.4 ms
// (tools/bench/results/render.txt).
class VideoWriter {
 public:
  // Starts ffmpeg for frames of width x height pixels. Throws
  // std::runtime_error with a clear message when ffmpeg cannot be found or
  // started or the size is not positive.
  VideoWriter(const std::string& path, int width, int height, const VideoOptions& options = {});
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Frames held between WriteFrame and the pipe at most.
  static constexpr std::size_t kQueued = 4;

  // Queues one frame; it must be width x height. Returns false (and keeps
  // the reason in error()) when the size is wrong or ffmpeg has gone away
  // (noticed by the writer thread: up to kQueued frames after it went);
  // later frames are then ignored.
  bool WriteFrame(const Image& frame);

  // Closes the pipe and waits for ffmpeg. Returns ffmpeg's exit status (0:
  // the file is complete), or -1 when it died from a signal or a frame could
  // not be sent; error() says why, quoting what ffmpeg wrote to its stderr
  // (which is captured, not shown). Calling it again returns the same value.
  int Close();

  const std::string& error() const { return error_; }
  const std::string& path() const { return path_; }
  int frames() const { return frames_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  std::string path_;
  int width_ = 0;
  int height_ = 0;
  int out_width_ = 0;   // padded to even
  int out_height_ = 0;
  std::string FfmpegLog() const;

  int fd_ = -1;         // write end of ffmpeg's stdin
  int log_fd_ = -1;     // ffmpeg's stderr, an unlinked temporary file
  pid_t pid_ = -1;
  int frames_ = 0;
  bool failed_ = false;
  bool closed_ = false;
  int status_ = 0;
  std::string error_;

  // The writer thread: takes frames from queue_ in order, converts them
  // into yuv_ and writes that into the pipe; buffers go back to spare_.
  void WriteQueued();
  void StopWriter();
  std::vector<std::uint8_t> yuv_;  // the writer thread's only
  std::thread writer_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Image> queue_;                       // guarded by mutex_
  std::vector<Image> spare_;                      // guarded by mutex_
  bool stop_ = false;                             // guarded by mutex_
  std::string write_error_;                       // guarded by mutex_; "" while writes succeed
};

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_VIDEO_H_
