#include "sim/motion.h"

#include <stdexcept>

#include "sim/geometry.h"

namespace coalesce::sim {

void MotionTracker::Track(const std::vector<BodyState>& bodies) {
  if (!started_) {
    started_ = true;
    body_count_ = bodies.size();
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const BodyState& b = bodies[i];
      if (b.kind != BodyKind::kRobot && b.kind != BodyKind::kObject) continue;
      tracked_.push_back(static_cast<int>(i));
      BodyMotion m;
      m.kind = b.kind;
      m.index = b.index;
      m.id = b.id;
      m.first = m.last = b.pose;
      motions_.push_back(m);
    }
    return;
  }
  if (bodies.size() != body_count_) {
    throw std::logic_error("MotionTracker::Track: " + std::to_string(bodies.size()) +
                           " bodies, the run started with " + std::to_string(body_count_));
  }
  for (std::size_t k = 0; k < tracked_.size(); ++k) {
    BodyMotion& m = motions_[k];
    const Pose2& p = bodies[tracked_[k]].pose;
    m.distance += Norm(Vec2{p.x - m.last.x, p.y - m.last.y});
    m.rotation += WrapAngle(p.theta - m.last.theta);
    m.last = p;
    m.displacement = Norm(Vec2{p.x - m.first.x, p.y - m.first.y});
  }
}

}  // namespace coalesce::sim
