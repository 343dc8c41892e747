// Motion statistics of robots and objects over a run, from successive body
// states: what `expect:` criteria and summary.json measure. Shared by the
// recorder and the run library, so a run measures the same with or without
// writing anything.
#ifndef COALESCE_SIM_MOTION_H_
#define COALESCE_SIM_MOTION_H_

#include <cstddef>
#include <string>
#include <vector>

#include "sim/world.h"

namespace coalesce::sim {

// What was measured for one robot or object. distance: path length of the
// origin [m]; displacement: straight distance from the first to the last
// position [m]; rotation: net signed heading change, unwrapped [rad] (a full
// turn counts 2 pi).
struct BodyMotion {
  BodyKind kind = BodyKind::kRobot;
  int index = 0;
  std::string id;
  Pose2 first;
  Pose2 last;
  double distance = 0;
  double displacement = 0;
  double rotation = 0;
};

class MotionTracker {
 public:
  // Feeds the body states as World::Bodies() lists them. The first call
  // picks the robots and objects; later calls must pass the same number of
  // bodies in the same order (std::logic_error otherwise).
  void Track(const std::vector<BodyState>& bodies);

  bool started() const { return started_; }
  // Robots and objects in the order of the bodies.
  const std::vector<BodyMotion>& motions() const { return motions_; }
  // Body index (into the states passed to Track) of each motions() entry.
  const std::vector<int>& tracked() const { return tracked_; }

 private:
  bool started_ = false;
  std::size_t body_count_ = 0;
  std::vector<int> tracked_;
  std::vector<BodyMotion> motions_;
};

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_MOTION_H_
