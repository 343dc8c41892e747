#include "sim/render_bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <vector>

#include "sim/image.h"
#include "sim/mujoco_render.h"
#include "sim/mujoco_world.h"
#include "sim/render.h"
#include "sim/video.h"

namespace coalesce::sim {
namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// CPU time of the whole process (all of llvmpipe's threads) [ms]: less
// sensitive than wall time to other processes sharing the cores.
double ProcessCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

RenderBenchResult BenchRender(int robots, int width, int height, int frames,
                              const std::string& scratch_dir, const std::string& preset) {
  RenderBenchResult result;
  result.frames = frames;
  result.robots = robots;
  result.width = width;
  result.height = height;

  WorldDef def;
  def.name = "render_bench";
  RobotTypeDef type;
  type.name = "bench";
  type.shape.kind = ShapeKind::kBox;
  type.shape.half_extents = {0.225, 0.19};
  type.color = {200, 40, 40};
  def.robot_types[type.name] = type;
  const int side = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(robots)))));
  std::vector<BodyState> bodies;
  for (int i = 0; i < robots; ++i) {
    BodyState b;
    b.kind = BodyKind::kRobot;
    b.index = i;
    b.id = "r" + std::to_string(i + 1);
    b.shape = type.shape;
    b.color = {static_cast<std::uint8_t>(60 + (i * 37) % 180), 80, static_cast<std::uint8_t>(200 - (i * 53) % 150)};
    b.pose = {0.5 + 9.0 * (i % side) / side, 0.5 + 9.0 * (i / side) / side, 0.1 * i};
    bodies.push_back(b);
  }
  RenderOverlay overlay;
  for (int i = 0; i < robots; i += 4) {
    overlay.fov_wedges.push_back({i, {0.2, 0, 0}, 60, 1.5, FieldColor(FieldKind::kCamera), FieldKind::kCamera});
  }

  RenderOptions options;
  options.width = width;
  options.height = height;
  options.legend = true;  // as runs draw it
  Renderer renderer(options);
  result.gl_info = renderer.GlInfo();
  // Draw and PNG first, with no ffmpeg running: its encoder threads would
  // compete for the same cores and inflate the drawing figures.
  std::vector<double> draw, png, both, vid, period, draw_cpu, png_cpu;
  // A new file per frame, as the recorder writes snapshots. Rewriting one
  // file, open(O_TRUNC) took up to 5 ms under strace here: ext4 starts
  // writeback when a file replaced by truncation is closed (auto_da_alloc)
  // and the next truncation waits for that I/O, a cost snapshots never pay.
  std::vector<std::string> png_paths;
  for (int f = 0; f < frames; ++f) {
    png_paths.push_back((std::filesystem::path(scratch_dir) / ("bench_" + std::to_string(f) + ".png")).string());
  }
  for (int f = 0; f < frames; ++f) {
    const std::string& png_path = png_paths[f];
    for (BodyState& b : bodies) b.pose.theta += 0.05;
    overlay.time = f / 30.0;
    const double c0 = ProcessCpuMs();
    auto t0 = std::chrono::steady_clock::now();
    const Image image = renderer.Render(def, bodies, overlay);
    draw.push_back(MsSince(t0));
    const double c1 = ProcessCpuMs();
    const auto t1 = std::chrono::steady_clock::now();
    WritePng(png_path, image, 1);
    png.push_back(MsSince(t1));
    both.push_back(MsSince(t0));
    png_cpu.push_back(ProcessCpuMs() - c1);
    draw_cpu.push_back(c1 - c0);
  }

  std::unique_ptr<VideoWriter> video;
  VideoOptions video_options;
  video_options.preset = preset;
  result.video_preset = video_options.preset;
  const std::string video_path = (std::filesystem::path(scratch_dir) / "bench.mp4").string();
  try {
    video = std::make_unique<VideoWriter>(video_path, width, height, video_options);
  } catch (const std::runtime_error& e) {
    result.video_error = e.what();
  }
  for (int f = 0; f < frames && video; ++f) {
    for (BodyState& b : bodies) b.pose.theta += 0.05;
    overlay.time = f / 30.0;
    const auto start = std::chrono::steady_clock::now();
    const Image image = renderer.Render(def, bodies, overlay);
    const auto t0 = std::chrono::steady_clock::now();
    if (video->WriteFrame(image)) {
      vid.push_back(MsSince(t0));
      period.push_back(MsSince(start));
    } else {
      result.video_error = video->error();
      video.reset();
    }
  }
  if (video && video->Close() != 0) result.video_error = video->error();
  result.draw_png_ms = Median(both);
  result.draw_cpu_ms = Median(draw_cpu);
  result.png_cpu_ms = Median(png_cpu);
  result.draw_ms = Median(draw);
  result.png_ms = Median(png);
  result.video_frame_ms = result.video_error.empty() ? Median(vid) : -1;
  result.video_period_ms = result.video_error.empty() ? Median(period) : -1;
  std::error_code ec;
  for (const std::string& path : png_paths) std::filesystem::remove(path, ec);
  std::filesystem::remove(video_path, ec);
  return result;
}

PerspectiveBenchResult BenchPerspective(int robots, int width, int height, int frames, int samples,
                                        int shadow_size) {
  PerspectiveBenchResult result{frames, robots, width, height, samples, shadow_size, 0, 0};
  WorldDef def;
  def.name = "perspective_bench";
  RobotTypeDef type;
  type.name = "bench";
  type.color = {200, 40, 40};
  def.robot_types[type.name] = type;
  const int side = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(robots)))));
  for (int i = 0; i < robots; ++i) {
    RobotDef r;
    r.id = "r" + std::to_string(i + 1);
    r.type = type.name;
    r.pose = {0.5 + 9.0 * (i % side) / side, 0.5 + 9.0 * (i / side) / side, 0.1 * i};
    def.robots.push_back(r);
  }
  MujocoWorld world(def);
  std::vector<BodyState> bodies = world.Bodies();
  MujocoRenderer renderer(def, width, height, samples, shadow_size);
  PerspectiveCamera camera;
  renderer.RenderPerspective(bodies, camera);  // warm-up: shaders, shadow map, buffers
  std::vector<double> wall, cpu;
  for (int f = 0; f < frames; ++f) {
    for (BodyState& b : bodies) {
      if (b.kind == BodyKind::kRobot) b.pose.theta += 0.05;
    }
    const double c0 = ProcessCpuMs();
    const auto t0 = std::chrono::steady_clock::now();
    const Image image = renderer.RenderPerspective(bodies, camera);
    wall.push_back(MsSince(t0));
    cpu.push_back(ProcessCpuMs() - c0);
  }
  result.frame_ms = Median(wall);
  result.frame_cpu_ms = Median(cpu);
  return result;
}

}  // namespace coalesce::sim
