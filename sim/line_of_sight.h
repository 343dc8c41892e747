// Line-of-sight queries with the fiducial and camera models of sensors.h,
// asked on demand instead of at a device's rate and without noise: the live
// allocation rounds ask "does this robot's device see that robot now?" of the
// same rule the sensors use, so an allocation never counts on a sighting the
// robot's sensor would not deliver. Engine-neutral: bodies and a SpatialIndex
// built from them only.
//
// Frames and units: world frame, metres, radians (device `fov` attributes are
// degrees, as in world files).
#ifndef COALESCE_SIM_LINE_OF_SIGHT_H_
#define COALESCE_SIM_LINE_OF_SIGHT_H_

#include <optional>
#include <vector>

#include "sim/geometry.h"
#include "sim/spatial_index.h"
#include "sim/world.h"
#include "sim/world_def.h"

namespace coalesce::sim {

// The two extreme points of `target`'s silhouette seen from `origin` (world
// frame), as the sensors define them (sensors.h: tangent points of a circle,
// the extreme vertices of a box or polygon by angle from the centre
// direction), and its angular width [rad] unless `angular_width` is null
// (a line of sight needs only the points, and a box's width costs two
// atan2). False when the origin is at the centre or inside a circle target
// (no silhouette: the centre ray decides).
// `heading`, when given, is {cos, sin} of target.pose.theta as std::cos and
// std::sin give them (SpatialIndex::HeadingOf), saving their computation.
bool SilhouetteExtremes(Vec2 origin, const BodyState& target, Vec2* left, Vec2* right,
                        double* angular_width, const Vec2* heading = nullptr);

// The sensors' occlusion rule on the caller's segment test: `target` is in
// sight from `origin` when the segment to its centre, or to one of its two
// silhouette extremes, is not blocked (`occluded(point)` tells whether the
// segment from `origin` to `point` meets a body other than the observer and
// the target). Without a silhouette (the origin inside the target) the
// centre segment alone decides. `heading` as for SilhouetteExtremes.
template <typename Occluded>
bool SightRule(Vec2 origin, const BodyState& target, const Vec2* heading, Occluded occluded) {
  if (!occluded(Vec2{target.pose.x, target.pose.y})) return true;
  Vec2 left, right;
  if (!SilhouetteExtremes(origin, target, &left, &right, nullptr, heading)) return false;
  return !occluded(left) || !occluded(right);
}

// SightRule against the whole index: body `target_index` (index into the
// bodies `index` was built from) is in sight from `origin` when the segments
// meet no body other than `self` and the target (walls, obstacles, objects
// and robots all block).
bool InLineOfSight(const SpatialIndex& index, Vec2 origin, int self, const BodyState& target,
                   int target_index);

// What a device perceives of a body, noise-free.
struct DeviceSight {
  double range = 0;             // m, sensor origin to the target's centre
  double bearing = 0;           // rad, in the sensor frame (mount included), (-pi, pi]
  double relative_heading = 0;  // rad, target heading minus sensor heading
  double quality = 0;           // FiducialQuality of the true range and bearing, [0, 1]
};

// Whether device `device` (kind fiducial or camera) on body `observer` sees
// body `target` now, by the model of sensors.h: the sensor pose is the body
// pose composed with the device's mount; the target's centre must be within
// `range` and within half the field of view `fov` (the device's attributes,
// resolved at load from allocation/device_attributes.h); a fiducial reads only bodies carrying a
// fiducial (BodyState::fiducial_id >= 0), a camera those with a fiducial or
// that are objects (the sensor reports only objects with a colour name,
// which a BodyState does not carry: ask about robots, or about objects known
// to be coloured); and InLineOfSight must hold. Quality uses the device's
// quality_a / quality_b for both kinds. Any other kind, a body looking
// at itself or an index out of range sees nothing. `index` must have been
// built from `bodies`.
std::optional<DeviceSight> DeviceSees(const SpatialIndex& index,
                                      const std::vector<BodyState>& bodies, int observer,
                                      const DeviceDef& device, int target);

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_LINE_OF_SIGHT_H_
