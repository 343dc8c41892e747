// Visibility answers for allocation-only problems: from poses (no occlusion)
// or from an explicit table. The live loop supplies its own Visibility from
// the simulated sensors (occlusion-aware).
#ifndef COALESCE_ALLOCATION_VISIBILITY_H_
#define COALESCE_ALLOCATION_VISIBILITY_H_

#include <optional>
#include <vector>

#include "allocation/model.h"

namespace coalesce::allocation {

// Sees from poses, without occlusion. A device with attributes `fov` [deg]
// and `range` [m] of a robot with a pose sees a robot with a pose when the
// distance d <= range and the bearing b (from the observer's heading, in
// (-pi, pi]; devices are taken as mounted facing forward at the robot's centre)
// satisfies |b| <= fov/2. Quality:
//   q = (1 - (d / range)^a) * (1 - (|b| / (fov / 2))^b_exp),
// with a = quality_a and b_exp = quality_b from the device's attributes
// (defaults 2 and 2), clamped to [0, 1]: best straight ahead and close, 0 at
// the edge of range or field of view. A device without fov or range, a
// robot without a pose, and a robot looking at itself see nothing.
// Keeps a copy of the robots' devices and poses: the problem may move.
class GeometricVisibility : public Visibility {
 public:
  explicit GeometricVisibility(const std::vector<Robot>& robots);
  std::optional<Sighting> Sees(int observer, int device, int target) const override;
  // Within range, whatever the bearing.
  bool SeesAfterTurning(int observer, int device, int target) const override;

 private:
  // Sees, the field of view taken as 360 degrees when `turning`.
  std::optional<Sighting> SeesWithin(int observer, int device, int target, bool turning) const;
  std::vector<Robot> robots_;
};

// An explicit list of sightings; anything not listed is not seen.
class TableVisibility : public Visibility {
 public:
  struct Entry {
    int observer = -1;
    int device = -1;  // index into the observer's devices
    int target = -1;
    Sighting sighting;
  };
  explicit TableVisibility(std::vector<Entry> entries) : entries_(std::move(entries)) {}
  std::optional<Sighting> Sees(int observer, int device, int target) const override;
  const std::vector<Entry>& entries() const { return entries_; }

 private:
  std::vector<Entry> entries_;
};

}  // namespace coalesce::allocation

#endif  // COALESCE_ALLOCATION_VISIBILITY_H_
