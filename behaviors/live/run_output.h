// The observer that writes a run's output folder: summary.json,
// events.jsonl, trajectories.csv, PNG snapshots and video.mp4, staged and
// committed atomically by sim::Recorder (nothing appears unless the run
// finishes).
#ifndef COALESCE_BEHAVIORS_LIVE_RUN_OUTPUT_H_
#define COALESCE_BEHAVIORS_LIVE_RUN_OUTPUT_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "behaviors/live/overlay.h"
#include "behaviors/live/run.h"
#include "sim/recorder.h"
#include "sim/render.h"
#include "sim/rendered_camera.h"

namespace coalesce::live {

struct OutputOptions {
  std::string out_dir;
  std::optional<double> snapshot_every;  // s; unset: the scenario's render.snapshot_every
  std::optional<bool> video;             // unset: the scenario's render.video
  // Robot ids whose cameras' onboard images are saved; unset: the scenario's
  // render.onboard (every render.onboard.every seconds either way).
  std::optional<std::vector<std::string>> onboard;
};

class RunOutput : public RunObserver {
 public:
  // Creates the staging folder (std::runtime_error when it cannot).
  RunOutput(const Run& run, OutputOptions options);
  ~RunOutput() override;

  void OnEvent(const Run& run, const RunEvent& event) override;
  void OnStep(const Run& run) override;
  // Writes summary.json's sections and commits the folder.
  void OnFinish(const Run& run, const RunResult& result) override;

  // A run stopped before its end: remove the staging folder, or keep it
  // uncommitted for inspection.
  void Abort() { recorder_.Abort(); }
  void Keep() { recorder_.Keep(); }
  const std::string& staging_dir() const { return recorder_.staging_dir(); }

 private:
  bool SnapshotDue(double t) const;
  bool FrameDue(double t) const;
  // Onboard images: each listed robot's camera devices, rendered and written
  // as onboard/ROBOT.DEVICE/tSSSS.SS.png, listed in summary.json `onboard`.
  void SetUpOnboard(const Run& run);
  void WriteOnboard(const Run& run, double t);

  OutputOptions options_;
  double snapshot_every_ = 0;
  bool video_ = false;
  double video_fps_ = 30;
  sim::Recorder recorder_;
  sim::Renderer renderer_;
  OverlayMemory memory_;  // trails and detection marks between frames
  // Snapshots: the instants of render.snapshots_at (sorted, consumed in
  // order) and the next multiple of snapshot_every, both computed as the run
  // goes so nothing is precomputed per snapshot.
  std::vector<double> snapshots_at_;
  size_t next_at_ = 0;
  std::int64_t next_every_ = 0;
  std::int64_t next_frame_ = 0;
  struct OnboardCamera {
    int robot = 0;  // index into the world's robots
    std::string robot_id;
    sim::DeviceDef camera;
  };
  std::vector<OnboardCamera> onboard_cameras_;
  std::unique_ptr<sim::RenderedCameras> onboard_;  // null without onboard images
  double onboard_every_ = 1;
  std::int64_t next_onboard_ = 0;
  std::vector<std::string> onboard_files_;
};

// summary.json's `tasks` list entry of one task record.
sim::JsonValue TaskRecordJson(const behaviors::TaskRecord& t);

}  // namespace coalesce::live

#endif  // COALESCE_BEHAVIORS_LIVE_RUN_OUTPUT_H_
