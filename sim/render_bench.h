// Timing of the snapshot and video path, for `coalesce bench sim`.
#ifndef COALESCE_SIM_RENDER_BENCH_H_
#define COALESCE_SIM_RENDER_BENCH_H_

#include <string>

namespace coalesce::sim {

struct RenderBenchResult {
  int frames = 0;
  int robots = 0;
  int width = 0;
  int height = 0;
  double draw_ms = 0;         // median Renderer::Render, including the read-back
  double png_ms = 0;          // median WritePng at level 1
  double draw_png_ms = 0;     // median of draw + PNG per frame (the snapshot cost)
  double draw_cpu_ms = 0;     // median process CPU time of a draw (all threads)
  double png_cpu_ms = 0;      // median process CPU time of a PNG encode
  double video_frame_ms = 0;  // median VideoWriter::WriteFrame; < 0: ffmpeg unavailable
  // Median draw + WriteFrame per frame of the video loop [ms]: once drawing
  // is faster than ffmpeg encodes, the pipe is full and this is ffmpeg's
  // time per frame, the write taking up the difference.
  double video_period_ms = 0;
  std::string gl_info;        // GL_VERSION / GL_RENDERER
  std::string video_error;    // why video_frame_ms < 0
  std::string video_preset;   // the x264 preset of the video loop
};

// Renders `frames` frames of a 10 m x 10 m arena with `robots` robots on a
// grid turning a little each frame (a field-of-view wedge on every fourth)
// and writes each as a PNG of its own into `scratch_dir` (which must exist;
// the files are removed), as the recorder writes snapshots; then renders
// `frames` more and pipes each into ffmpeg, timing the pipe write (which
// blocks while ffmpeg is behind) and the whole frame.
// Wall-clock timing; the numbers are for reports, never results.
// `preset` is the x264 preset of the video loop.
RenderBenchResult BenchRender(int robots, int width, int height, int frames,
                              const std::string& scratch_dir, const std::string& preset = "ultrafast");

// MuJoCo's perspective view (sim/mujoco_render.h) of the same kind of
// scene: `robots` robots on a grid in a 10 m x 10 m arena, turning a little
// each frame, `frames` frames from the default camera, `samples`
// multisamples. Medians [ms] of wall time and process CPU time per frame,
// read-back included.
struct PerspectiveBenchResult {
  int frames = 0;
  int robots = 0;
  int width = 0;
  int height = 0;
  int samples = 0;
  int shadow_size = 0;
  double frame_ms = 0;
  double frame_cpu_ms = 0;
};
PerspectiveBenchResult BenchPerspective(int robots, int width, int height, int frames, int samples,
                                        int shadow_size = 1024);

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_RENDER_BENCH_H_
