#include "sim/video.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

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

}  // namespace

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
                                   "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", size,
                                   "-r", fps, "-i", "-", "-c:v", "libx264",
                                   "-pix_fmt", "yuv420p", "-crf", crf,
                                   "-preset", options.preset, path};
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
  ::fcntl(fd_, F_SETPIPE_SZ, static_cast<int>(static_cast<std::size_t>(out_width_) * out_height_ * 3));
  writer_ = std::thread(&VideoWriter::WriteQueued, this);
}

void VideoWriter::WriteQueued() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    changed_.wait(lock, [this] { return stop_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stopped, and everything written
    std::vector<std::uint8_t> frame = std::move(queue_.front());
    queue_.pop_front();
    lock.unlock();
    std::string why;
    const bool ok = WriteAll(fd_, frame.data(), frame.size(), &why);
    lock.lock();
    if (!ok && write_error_.empty()) write_error_ = why;
    if (!ok) queue_.clear();  // ffmpeg is gone: nothing more can be sent
    spare_.push_back(std::move(frame));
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
  std::vector<std::uint8_t> buffer;
  if (!spare_.empty()) {
    buffer = std::move(spare_.back());
    spare_.pop_back();
  }
  lock.unlock();
  CopyPadded(frame, &buffer);
  lock.lock();
  queue_.push_back(std::move(buffer));
  changed_.notify_all();
  ++frames_;
  return true;
}

// The frame as ffmpeg reads it: padded to even sizes with the edge pixels.
void VideoWriter::CopyPadded(const Image& frame, std::vector<std::uint8_t>* out) const {
  if (out_width_ == width_ && out_height_ == height_) {
    out->assign(frame.rgb.begin(), frame.rgb.end());
    return;
  }
  out->resize(static_cast<std::size_t>(out_width_) * out_height_ * 3);
  const std::size_t in_stride = static_cast<std::size_t>(width_) * 3;
  const std::size_t out_stride = static_cast<std::size_t>(out_width_) * 3;
  for (int y = 0; y < out_height_; ++y) {
    const std::uint8_t* src = frame.rgb.data() + in_stride * std::min(y, height_ - 1);
    std::uint8_t* dst = out->data() + out_stride * y;
    std::memcpy(dst, src, in_stride);
    if (out_width_ != width_) std::memcpy(dst + in_stride, src + in_stride - 3, 3);
  }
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
