// The visibility query of a live allocation round (allocation/model.h,
// Visibility), answered by the simulated sensors' fiducial and camera models
// (sim/line_of_sight.h) from the world as it is at the round's instant:
// range, field of view and mount of the observer's device, occlusion by any
// body (walls, obstacles, objects, other robots). A device the sensors report
// as disabled (a fault) sees nothing. The allocation methods never see sim/;
// this adapter is the only bridge.
#ifndef COALESCE_BEHAVIORS_LIVE_VISIBILITY_H_
#define COALESCE_BEHAVIORS_LIVE_VISIBILITY_H_

#include <optional>
#include <vector>

#include "allocation/model.h"
#include "sim/sensors.h"
#include "sim/spatial_index.h"
#include "sim/world.h"
#include "sim/world_def.h"

namespace coalesce::behaviors {

class LiveVisibility final : public allocation::Visibility {
 public:
  // `robots` are the problem's robots in WorldDef::robots order; device d of
  // robot r is matched to the k-th device of the same kind on its robot type
  // in `def` (where k counts the robot's allocation devices of that kind
  // before d), which is how the loader derives them. `bodies` is
  // World::Bodies() at the round's instant (copied, with an index built over
  // it), `robot_body[r]` robot r's index into it. `sensors` (may be null)
  // supplies the devices' enabled flags. Keeps no reference to its arguments.
  LiveVisibility(const sim::WorldDef& def, const std::vector<allocation::Robot>& robots,
                 std::vector<sim::BodyState> bodies, const std::vector<int>& robot_body,
                 const sim::RobotSensors* sensors);

  // observer, target: robot indices; device: index into the observer's
  // allocation devices. Range [m], bearing [rad, sensor frame], relative
  // heading [rad] and quality (sim::FiducialQuality) of the noise-free
  // sighting, or nullopt.
  std::optional<allocation::Sighting> Sees(int observer, int device, int target) const override;
  // Sees with the device's field of view widened to 360 degrees (its mount
  // as it is: the robot turns about its centre).
  bool SeesAfterTurning(int observer, int device, int target) const override;

  // Whether any fiducial device of robot `observer` sees robot `target` now.
  bool FiducialSees(int observer, int target) const;

 private:
  struct DeviceRef {
    sim::DeviceDef copy;   // the matched device's definition
    bool usable = false;   // matched, a fiducial or camera, enabled
  };
  std::vector<std::vector<DeviceRef>> devices_;  // per robot, per allocation device
  std::vector<sim::BodyState> bodies_;
  std::vector<int> robot_body_;
  sim::SpatialIndex index_;
};

}  // namespace coalesce::behaviors

#endif  // COALESCE_BEHAVIORS_LIVE_VISIBILITY_H_
