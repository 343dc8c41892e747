#include "sim/video.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <vector>

extern char** environ;

namespace coalesce::sim {
namespace {

std::string FormatFps(double fps) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", fps);
  return buf;
}

// Writes all of `data` to a pipe without letting a vanished reader kill the
// process with SIGPIPE: the signal is blocked in this thread around the write
// and a pending one is consumed, so EPIPE comes back as an error instead.
bool WriteAll(int fd, const std::uint8_t* data, std::size_t size, std::string* error) {
  sigset_t pipe_set, old_set;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_set, &old_set);
  bool ok = true;
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      *error = std::string("cannot send a frame to ffmpeg: ") + std::strerror(errno);
      ok = false;
      break;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  if (!ok && !sigismember(&old_set, SIGPIPE)) {
    const timespec zero{0, 0};
    sigtimedwait(&pipe_set, nullptr, &zero);
  }
  pthread_sigmask(SIG_SETMASK, &old_set, nullptr);
  return ok;
}

// BT.601 studio swing in 16.16 fixed point, the matrix swscale applies to
// rgb24 -> yuv420p when nothing else is asked: Y' = 16 + (65.481 R +
// 128.553 G + 24.966 B) / 255, Cb = 128 + (-37.797 R - 74.203 G + 112 B) /
// 255, Cr = 128 + (112 R - 93.786 G - 18.214 B) / 255. Each chroma row sums
// to 0, so greys get exactly 128.
constexpr int kYr = 16829, kYg = 33039, kYb = 6416;
constexpr int kUr = -9714, kUg = -19070, kUb = 28784;
constexpr int kVr = 28784, kVg = -24103, kVb = -4681;

inline std::uint8_t Luma(const std::uint8_t* p) {
  return static_cast<std::uint8_t>((kYr * p[0] + kYg * p[1] + kYb * p[2] + (16 << 16) + (1 << 15)) >> 16);
}

// Cb or Cr of the sums r, g, b of four pixels (hence 18 bits of shift).
inline std::uint8_t Chroma(int kr, int kg, int kb, int r, int g, int b) {
  return static_cast<std::uint8_t>((kr * r + kg * g + kb * b + (128 << 18) + (1 << 17)) >> 18);
}

}  // namespace

// One pass over pairs of rows: four lumas and the two chroma samples of
// each 2 x 2 block, the block's colours averaged (rows and columns past
// the frame repeat its last one, the padding of odd sizes).
void RgbToYuv420p(const Image& frame, int out_width, int out_height, std::vector<std::uint8_t>* out) {
  const int w = frame.width, h = frame.height;
  const int cw = out_width / 2, ch = out_height / 2;
  const std::size_t luma = static_cast<std::size_t>(out_width) * out_height;
  out->resize(luma + 2 * static_cast<std::size_t>(cw) * ch);
  std::uint8_t* y_plane = out->data();
  std::uint8_t* u_plane = y_plane + luma;
  std::uint8_t* v_plane = u_plane + static_cast<std::size_t>(cw) * ch;
  const std::size_t stride = static_cast<std::size_t>(w) * 3;
  for (int cy = 0; cy < ch; ++cy) {
    const std::uint8_t* row0 = frame.rgb.data() + stride * std::min(2 * cy, h - 1);
    const std::uint8_t* row1 = frame.rgb.data() + stride * std::min(2 * cy + 1, h - 1);
    std::uint8_t* y0 = y_plane + static_cast<std::size_t>(out_width) * 2 * cy;
    std::uint8_t* y1 = y0 + out_width;
    std::uint8_t* u = u_plane + static_cast<std::size_t>(cw) * cy;
    std::uint8_t* v = v_plane + static_cast<std::size_t>(cw) * cy;
    for (int cx = 0; cx < cw; ++cx) {
      const int a = 3 * (2 * cx), b = 3 * std::min(2 * cx + 1, w - 1);
      const std::uint8_t *p00 = row0 + a, *p01 = row0 + b, *p10 = row1 + a, *p11 = row1 + b;
      y0[2 * cx] = Luma(p00);
      y0[2 * cx + 1] = Luma(p01);
      y1[2 * cx] = Luma(p10);
      y1[2 * cx + 1] = Luma(p11);
      const int r = p00[0] + p01[0] + p10[0] + p11[0];
      const int g = p00[1] + p01[1] + p10[1] + p11[1];
      const int bl = p00[2] + p01[2] + p10[2] + p11[2];
      u[cx] = Chroma(kUr, kUg, kUb, r, g, bl);
      v[cx] = Chroma(kVr, kVg, kVb, r, g, bl);
    }
  }
}

VideoWriter::VideoWriter(const std::string& path, int width, int height, const VideoOptions& options)
    : path_(path), width_(width), height_(height) {
  if (width <= 0 || height <= 0) {
    throw std::runtime_error(path + ": video size must be positive, got " + std::to_string(width) +
                             "x" + std::to_string(height));
  }
  if (!(options.fps > 0)) {
    throw std::runtime_error(path + ": video fps must be positive, got " + FormatFps(options.fps));
  }
  out_width_ = width + (width & 1);
  out_height_ = height + (height & 1);
  const std::string size = std::to_string(out_width_) + "x" + std::to_string(out_height_);
  const std::string fps = FormatFps(options.fps);
  const std::string crf = std::to_string(options.crf);
  std::vector<std::string> args = {options.ffmpeg, "-loglevel", "error", "-y",
                                   "-f", "rawvideo", "-pix_fmt", "yuv420p", "-s", size,
                                   "-r", fps, "-i", "-", "-c:v", "libx264",
                                   "-crf", crf, "-preset", options.preset, path};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    throw std::runtime_error(path + ": cannot create a pipe for ffmpeg: " + std::strerror(errno));
  }
  // ffmpeg's messages go to an unlinked temporary file, so a failure can be
  // reported with ffmpeg's own reason instead of interleaving with ours.
  char log_name[] = "/tmp/coalesce-ffmpeg-XXXXXX";
  log_fd_ = ::mkostemp(log_name, O_CLOEXEC);
  if (log_fd_ >= 0) ::unlink(log_name);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  // dup2 clears close-on-exec on the child's copies; our ends close on exec.
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  if (log_fd_ >= 0) posix_spawn_file_actions_adddup2(&actions, log_fd_, STDERR_FILENO);
  const int rc = posix_spawnp(&pid_, options.ffmpeg.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[0]);
  if (rc != 0) {
    ::close(fds[1]);
    pid_ = -1;
    if (rc == ENOENT) {
      throw std::runtime_error(path + ": cannot write video: '" + options.ffmpeg +
                               "' not found (install ffmpeg with libx264, or disable video)");
    }
    throw std::runtime_error(path + ": cannot start '" + options.ffmpeg + "': " + std::strerror(rc));
  }
  fd_ = fds[1];
  // A pipe a frame deep (Linux allows up to 1 MiB unprivileged; a failure
  // leaves the default 64 kB, which only costs waiting).
  ::fcntl(fd_, F_SETPIPE_SZ, static_cast<int>(static_cast<std::size_t>(out_width_) * out_height_ * 3 / 2));
  writer_ = std::thread(&VideoWriter::WriteQueued, this);
}

void VideoWriter::WriteQueued() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    changed_.wait(lock, [this] { return stop_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stopped, and everything written
    Image frame = std::move(queue_.front());
    queue_.pop_front();
    lock.unlock();
    RgbToYuv420p(frame, out_width_, out_height_, &yuv_);
    lock.lock();
    spare_.push_back(std::move(frame));
    changed_.notify_all();
    lock.unlock();
    std::string why;
    const bool ok = WriteAll(fd_, yuv_.data(), yuv_.size(), &why);
    lock.lock();
    if (!ok && write_error_.empty()) write_error_ = why;
    if (!ok) queue_.clear();  // ffmpeg is gone: nothing more can be sent
    changed_.notify_all();
  }
}

// Lets the writer finish the queue, then ends it; its error becomes ours.
void VideoWriter::StopWriter() {
  if (!writer_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  writer_.join();
  if (!write_error_.empty() && !failed_) {
    error_ = path_ + ": " + write_error_;
    failed_ = true;
  }
}

VideoWriter::~VideoWriter() {
  Close();
  if (log_fd_ >= 0) ::close(log_fd_);
}

std::string VideoWriter::FfmpegLog() const {
  if (log_fd_ < 0) return "";
  // The last 2 kB hold the reason; earlier lines are usually repeats.
  const off_t end = ::lseek(log_fd_, 0, SEEK_END);
  if (end <= 0) return "";
  const off_t start = end > 2048 ? end - 2048 : 0;
  std::string text(static_cast<std::size_t>(end - start), '\0');
  const ssize_t n = ::pread(log_fd_, text.data(), text.size(), start);
  text.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

bool VideoWriter::WriteFrame(const Image& frame) {
  if (closed_ || failed_) return false;
  if (frame.width != width_ || frame.height != height_ ||
      frame.rgb.size() != static_cast<std::size_t>(width_) * height_ * 3) {
    error_ = path_ + ": video frame is " + std::to_string(frame.width) + "x" +
             std::to_string(frame.height) + ", expected " + std::to_string(width_) + "x" +
             std::to_string(height_);
    failed_ = true;
    return false;
  }
  std::unique_lock<std::mutex> lock(mutex_);
  // Back pressure: at most kQueued frames wait for ffmpeg.
  changed_.wait(lock, [this] { return queue_.size() < kQueued || !write_error_.empty(); });
  if (!write_error_.empty()) {
    error_ = path_ + ": " + write_error_;
    failed_ = true;
    return false;
  }
  Image buffer;
  if (!spare_.empty()) {
    buffer = std::move(spare_.back());
    spare_.pop_back();
  }
  lock.unlock();
  buffer.width = frame.width;
  buffer.height = frame.height;
  buffer.rgb.assign(frame.rgb.begin(), frame.rgb.end());
  lock.lock();
  queue_.push_back(std::move(buffer));
  changed_.notify_all();
  ++frames_;
  return true;
}

int VideoWriter::Close() {
  if (closed_) return status_;
  closed_ = true;
  StopWriter();
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (pid_ <= 0) return status_ = -1;
  int wstatus = 0;
  pid_t r;
  do {
    r = ::waitpid(pid_, &wstatus, 0);
  } while (r < 0 && errno == EINTR);
  pid_ = -1;
  if (r < 0) {
    error_ = path_ + ": cannot wait for ffmpeg: " + std::strerror(errno);
    return status_ = -1;
  }
  const std::string said = FfmpegLog();
  const std::string because = said.empty() ? "" : ": ffmpeg said: " + said;
  if (WIFEXITED(wstatus)) {
    status_ = WEXITSTATUS(wstatus);
    if (status_ != 0) {
      error_ = (error_.empty() ? path_ : error_) + "; ffmpeg exited with status " +
               std::to_string(status_) + (status_ == 127 ? " (could not run it)" : "") + because;
    }
  } else {
    status_ = -1;
    error_ = (error_.empty() ? path_ : error_) + "; ffmpeg was killed by a signal" + because;
  }
  if (failed_ && status_ == 0) status_ = -1;
  return status_;
}

}  // namespace coalesce::sim
