// Writes one run's outputs atomically: everything goes into a staging folder
// `<out>.partial-<pid>` and Commit() renames it to `<out>`, so a failed run
// never leaves a half-written output folder.
//
// Layout of a committed folder:
//   summary.json       pretty JSON: run info, motion statistics, warnings,
//                      output paths and the sections other code adds
//   events.jsonl       one JSON object per line, {"t":1.25,"type":"...",...},
//                      in non-decreasing time
//   trajectories.csv   t,id,x,y,theta for every robot and object at the
//                      trajectory rate
//   snapshots/tSSSS.SS.png, video.mp4   when written
#ifndef COALESCE_SIM_RECORDER_H_
#define COALESCE_SIM_RECORDER_H_

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "sim/image.h"
#include "sim/json_value.h"
#include "sim/motion.h"
#include "sim/video.h"
#include "sim/world.h"

namespace coalesce::sim {

struct RunInfo {
  std::string scenario;
  std::uint64_t seed = 0;
  std::string engine;
};

struct RecorderOptions {
  // Trajectory rows per simulated second; <= 0 writes a row set at every
  // Record call. Sample k is written at the first Record with
  // time >= k / rate (minus 1e-9 s for round-off).
  double trajectory_rate = 10;
  int png_compression = 1;   // zlib level for snapshots
  VideoOptions video;        // used by AddVideoFrame
};

class Recorder {
 public:
  // Creates `<out_dir>.partial-<pid>` (replacing a stale one of that name,
  // creating parent folders) and opens events.jsonl and trajectories.csv in
  // it. Throws std::runtime_error naming the path when it cannot.
  Recorder(const std::string& out_dir, const RunInfo& info, const RecorderOptions& options = {});
  // Aborts unless committed.
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Feeds the body states at simulated time `time` [s], as World::Bodies()
  // lists them; the list must keep its length and order for the whole run
  // (std::logic_error otherwise). Updates the motion statistics of robots and
  // objects and writes trajectory rows when a sample is due.
  void Record(double time, const std::vector<BodyState>& bodies);

  // Appends {"t": time, "type": type, <fields...>} to events.jsonl. `fields`
  // is an object (or null) and must not use the keys "t" and "type"
  // (std::invalid_argument). Times must not decrease (std::logic_error).
  void Event(double time, const std::string& type, const JsonValue& fields = JsonValue());

  void AddWarning(const std::string& warning);
  // Adds or replaces a top-level section of summary.json ("tasks",
  // "allocations", "expectations", ...). Built-in keys cannot be replaced
  // (std::invalid_argument).
  void SetSection(const std::string& name, JsonValue value);
  // Overrides the duration [s] and step count written in summary.json; by
  // default they are the last Record time and the number of Record calls
  // after the first.
  void SetRunTotals(double duration, std::int64_t steps);

  // Writes `image` as snapshots/tSSSS.SS.png (SnapshotName) in the staging
  // folder and lists it in summary.json. Returns the path relative to the
  // output folder.
  std::string WriteSnapshot(double time, const Image& image);
  static std::string SnapshotName(double time);

  // Sends one frame to video.mp4, starting ffmpeg at the first frame with its
  // size (VideoWriter throws std::runtime_error when ffmpeg is missing).
  // Returns false when ffmpeg has failed; the reason becomes a warning.
  bool AddVideoFrame(const Image& frame);

  // Closes the files and the video (a failed video becomes a warning and is
  // not listed), writes summary.json, then renames the staging folder to the
  // output folder, replacing an existing one only now. Throws
  // std::runtime_error when a file cannot be completed; the staging folder is
  // then removed by the destructor.
  void Commit();
  // Removes the staging folder; nothing is left. Safe to call twice.
  void Abort();
  // Closes the files and leaves the staging folder as it is, uncommitted
  // (a stopped run kept for inspection); nothing is written after.
  void Keep();

  bool committed() const { return committed_; }
  const std::string& out_dir() const { return out_dir_; }
  const std::string& staging_dir() const { return staging_dir_; }
  // Robots and objects in the order of the bodies passed to Record.
  const std::vector<BodyMotion>& motions() const { return motion_.motions(); }
  // The summary.json text Commit writes (also usable before Commit).
  std::string SummaryJson() const;

 private:
  void CloseFiles();

  std::string out_dir_;
  std::string staging_dir_;
  RunInfo info_;
  RecorderOptions options_;
  std::FILE* events_ = nullptr;
  std::FILE* trajectories_ = nullptr;
  bool committed_ = false;
  bool aborted_ = false;
  bool kept_ = false;

  std::size_t body_count_ = 0;
  MotionTracker motion_;
  std::int64_t record_calls_ = 0;
  double last_record_time_ = 0;
  std::int64_t next_sample_ = 0;
  double last_event_time_ = -1e300;
  bool totals_set_ = false;
  double duration_ = 0;
  std::int64_t steps_ = 0;

  std::vector<std::string> warnings_;
  std::vector<std::string> section_names_;
  std::vector<JsonValue> sections_;
  std::vector<std::string> snapshots_;
  std::unique_ptr<VideoWriter> video_;
  bool video_ok_ = false;
};

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_RECORDER_H_
