#include "behaviors/forage.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/rng.h"

namespace coalesce::behaviors {
namespace {

constexpr double kClaimRadius = 0.4;  // m: a puck this near another's claim is theirs
constexpr double kClaimLife = 3.0;    // s: a claim not renewed for this long lapses
constexpr double kLost = 1.5;         // s without seeing the pushed puck: give it up
constexpr double kLostApproach = 8.0; // s, the same while going round it (it faces away)
constexpr double kGoalMargin = 0.25;  // m inside the goal area's rim: surely in despite camera lag
constexpr double kSweep = 0.4;        // m ahead of the bumper a pusher's body sweeps on its way in
constexpr double kTouch = 0.15;       // m ahead of the bumper: about to touch

double Number(const TaskSpec& t, const char* key, double fallback) {
  auto it = t.numbers.find(key);
  return it == t.numbers.end() ? fallback : it->second;
}

}  // namespace

void ForageBehavior::Start(double time, const TaskSpec& task, const std::vector<Member>& members) {
  task_ = task;
  start_ = time;
  status_ = BehaviorStatus{};
  status_.phase = "search";
  delivered_ = 0;
  push_speed_ = Number(task, "push_speed", 0.25);
  speed_ = Number(task, "speed", 0.35);
  arena_w_ = Number(task, "arena_width", 0);
  arena_h_ = Number(task, "arena_height", 0);
  const auto seed = static_cast<std::uint64_t>(Number(task, "seed", 0));
  agents_.clear();
  for (const Member& m : members) {
    Agent a;
    a.member = m;
    a.phase_since = time;
    WanderParams wp;
    wp.speed = speed_;
    wp.avoid_distance = 0.5;
    a.wander = std::make_unique<WanderController>(wp, sim::DeriveStream(seed, task.id + "/" + m.id));
    agents_.push_back(std::move(a));
  }
  if (cleanup_ && !(arena_w_ > 0 && arena_h_ > 0)) {
    status_ = {BehaviorState::kFailed, "start",
               "cleanup needs numbers.arena_width and numbers.arena_height (m)"};
  } else if (!cleanup_ && !task.goal) {
    status_ = {BehaviorState::kFailed, "start", "forage needs a goal area (goal, goal_radius)"};
  } else if (task.count <= 0) {
    status_ = {BehaviorState::kFailed, "start", "forage/cleanup needs count >= 1"};
  }
}

sim::Vec2 ForageBehavior::Destination(sim::Vec2 p) const {
  if (!cleanup_) return *task_.goal;
  // The nearest of the four walls, straight across.
  const double west = p.x, east = arena_w_ - p.x, south = p.y, north = arena_h_ - p.y;
  const double m = std::min({west, east, south, north});
  if (m == west) return {0, p.y};
  if (m == east) return {arena_w_, p.y};
  if (m == south) return {p.x, 0};
  return {p.x, arena_h_};
}

bool ForageBehavior::InPlace(sim::Vec2 p) const {
  // Within half the radius of the goal centre (forage) or of the wall
  // (cleanup), the puck itself lies well inside the area despite the camera
  // estimate's error; the live loop judges the true position against the
  // whole radius.
  const double gap = cleanup_ ? sim::Norm(Destination(p) - p) : sim::Norm(*task_.goal - p);
  return gap < 0.5 * task_.goal_radius;
}

bool ForageBehavior::InGoalArea(sim::Vec2 p) const {
  return sim::Norm(*task_.goal - p) < task_.goal_radius - kGoalMargin;
}

bool ForageBehavior::DeliveredAhead(const Agent& a, const sim::Pose2& pose, double sweep) const {
  const double reach = FrontReach(a.member.type);
  const double half_width = SideReach(a.member.type);
  const sim::Vec2 fwd{std::cos(pose.theta), std::sin(pose.theta)};
  const sim::Vec2 left{-fwd.y, fwd.x};
  for (const sim::Vec2& q : a.delivered_at) {
    const sim::Vec2 d = q - sim::Vec2{pose.x, pose.y};
    const double along = sim::Dot(d, fwd), across = sim::Dot(d, left);
    if (along > 0 && along < reach + sweep && std::abs(across) < half_width + 0.1) return true;
  }
  return false;
}

bool ForageBehavior::FindPuck(double time, Agent& a, const sim::RobotReadings& r,
                              const sim::Pose2& pose, bool tracking) {
  double best = 1e9;
  sim::Vec2 best_p, best_local;
  for (const sim::DeviceReading* d : r.AllOf(sim::DeviceKind::kCamera)) {
    if (!d->valid) continue;
    for (const sim::CameraBlob& b : d->camera.blobs) {
      if (b.color_name.empty() || (!task_.color.empty() && b.color_name != task_.color)) continue;
      const sim::Vec2 p = SensedPoint(pose, *d, b.distance, b.bearing);
      if (tracking) {
        // Only the puck being tracked: the blob nearest the estimate.
        const double gap = sim::Norm(p - a.puck);
        if (gap < 0.35 && gap < best) {
          best = gap;
          best_p = p;
          best_local = SensedPoint(sim::Pose2{}, *d, b.distance, b.bearing);
        }
        continue;
      }
      if (InPlace(p)) continue;
      bool claimed = false;
      for (const sim::Vec2& q : a.delivered_at) claimed = claimed || sim::Norm(q - p) < kClaimRadius;
      for (const Claim& c : a.claims) {
        claimed = claimed || (c.robot != a.member.robot && time - c.time < kClaimLife &&
                              sim::Norm(c.at - p) < kClaimRadius);
      }
      if (claimed) continue;
      if (b.distance < best) {
        best = b.distance;
        best_p = p;
        best_local = SensedPoint(sim::Pose2{}, *d, b.distance, b.bearing);
      }
    }
  }
  if (best >= 1e9) return false;
  if (tracking) {
    // Running mean over the last few fixes: the camera's range noise (5 cm)
    // is large next to a puck.
    a.puck_fixes = std::min(a.puck_fixes + 1, 4);
    a.puck = a.puck + (1.0 / a.puck_fixes) * (best_p - a.puck);
  } else {
    a.puck = best_p;
    a.puck_fixes = 1;
  }
  a.puck_local = best_local;
  a.puck_seen = time;
  return true;
}

WheelCommand ForageBehavior::StepAgent(double time, Agent& a, const sim::RobotReadings& r,
                                       Channel& channel) {
  for (const Message& m : NewMessages(channel, a.member.robot, &a.cursor)) {
    if (m.topic == "delivered") {
      ++a.deliveries;
      if (m.values.size() >= 2) a.delivered_at.push_back({m.values[0], m.values[1]});
    } else if (m.topic == "claim" && m.values.size() >= 2) {
      auto it = std::find_if(a.claims.begin(), a.claims.end(),
                             [&](const Claim& c) { return c.robot == m.from; });
      if (it == a.claims.end()) it = a.claims.insert(a.claims.end(), Claim{m.from, {}, 0});
      it->at = {m.values[0], m.values[1]};
      it->time = m.time;
    }
  }
  const std::optional<sim::Pose2> pose_opt = OwnPose(r);
  if (!pose_opt) return {};
  const sim::Pose2 pose = *pose_opt;
  const sim::Vec2 p{pose.x, pose.y};
  const double wheel_base = a.member.type != nullptr ? a.member.type->wheel_base : 0.33;
  const double reach = FrontReach(a.member.type);
  auto set_phase = [&](Phase ph) {
    a.phase = ph;
    a.phase_since = time;
  };
  auto claim = [&] {
    if (time - a.last_claim >= 1.0) {
      channel.Post({a.member.robot, time, "claim", {a.puck.x, a.puck.y}});
      a.last_claim = time;
    }
  };

  if (a.phase != Phase::kSearch && a.phase != Phase::kBackOff) {
    FindPuck(time, a, r, pose, true);
    if (time - a.puck_seen > (a.phase == Phase::kPush ? kLost : kLostApproach)) {
      set_phase(Phase::kSearch);
      return {};
    }
  }
  switch (a.phase) {
    case Phase::kSearch: {
      if (FindPuck(time, a, r, pose, false)) {
        set_phase(Phase::kApproach);
        a.detour = false;
        a.last_claim = -1;
        claim();
        return {};
      }
      return a.wander->Update(time, r);
    }
    case Phase::kApproach: {
      claim();
      const sim::Vec2 dest = Destination(a.puck);
      const sim::Vec2 to_dest = dest - a.puck;
      const double nd = sim::Norm(to_dest);
      const sim::Vec2 u = nd > 1e-6 ? (1.0 / nd) * to_dest : sim::Vec2{1, 0};
      const sim::Vec2 behind = a.puck - (reach + 0.25) * u;
      // On the destination's side of the puck a straight line to the point
      // behind it would shove the puck the wrong way: go round its side.
      if (sim::Dot(p - a.puck, u) > -0.15 && sim::Norm(p - a.puck) < 1.5) a.detour = true;
      if (a.detour) {
        const double s = sim::Cross(u, p - a.puck) >= 0 ? 1.0 : -1.0;
        const sim::Vec2 side = a.puck + (reach + 0.35) * s * sim::Vec2{-u.y, u.x} - 0.2 * u;
        if (sim::Norm(side - p) < 0.15 || sim::Dot(p - a.puck, u) < -0.3) a.detour = false;
        return DriveTo(pose, side, speed_, wheel_base);
      }
      if (sim::Norm(behind - p) < 0.1) {
        set_phase(Phase::kAlign);
        return {};
      }
      return DriveTo(pose, behind, speed_, wheel_base);
    }
    case Phase::kAlign: {
      claim();
      const double heading = std::atan2(a.puck.y - pose.y, a.puck.x - pose.x);
      if (std::abs(sim::WrapAngle(heading - pose.theta)) < 0.08) {
        set_phase(Phase::kPush);
        return {};
      }
      if (time - a.phase_since > 4.0) set_phase(Phase::kApproach);
      return TurnTo(pose, heading, 0.2);
    }
    case Phase::kPush: {
      claim();
      if (InPlace(a.puck) || (!cleanup_ && InGoalArea(a.puck) && DeliveredAhead(a, pose, kSweep))) {
        channel.Post({a.member.robot, time, "delivered", {a.puck.x, a.puck.y}});
        set_phase(Phase::kBackOff);
        a.turn_sign = a.turn_sign > 0 ? -1 : 1;
        return {};
      }
      // Contact is judged in the body frame from the camera alone: the gps
      // fix's noise (5 cm) is as large as the margin.
      const sim::Vec2 local = a.puck_local;
      if (local.x > reach + 0.3 || std::abs(local.y) > 0.25) {
        // The puck slipped off the front: get behind it again.
        set_phase(Phase::kApproach);
        return {};
      }
      // Head for the destination from the puck, turning toward the side the
      // puck drifts to so it stays on the front face.
      const sim::Vec2 dest = Destination(a.puck);
      const double heading = std::atan2(dest.y - a.puck.y, dest.x - a.puck.x) +
                             std::clamp(3.0 * local.y, -0.6, 0.6);
      const double error = sim::WrapAngle(heading - pose.theta);
      const double w = std::clamp(2.5 * error, -1.2, 1.2);
      const double v = push_speed_ * std::max(0.2, std::cos(error));
      return {v - 0.5 * w * wheel_base, v + 0.5 * w * wheel_base};
    }
    case Phase::kBackOff: {
      // Reverse off the delivered puck, then turn away before walking on.
      const double t = time - a.phase_since;
      if (t < 1.2) {
        // Not backwards into a delivered puck: turn at once instead.
        if (!cleanup_ && DeliveredAhead(a, sim::Pose2{pose.x, pose.y, pose.theta + M_PI}, kTouch)) {
          a.phase_since = time - 1.2;
          return {};
        }
        return {-0.25, -0.25};
      }
      if (t < 2.7) return {-a.turn_sign * 0.25, a.turn_sign * 0.25};
      set_phase(Phase::kSearch);
      return {};
    }
    case Phase::kIdle:
      return {};
  }
  return {};
}

std::vector<WheelCommand> ForageBehavior::Step(double time,
                                               const std::vector<const sim::RobotReadings*>& readings,
                                               Channel& channel) {
  std::vector<WheelCommand> out(agents_.size());
  if (status_.state != BehaviorState::kRunning) return out;
  for (std::size_t i = 0; i < agents_.size() && i < readings.size(); ++i) {
    if (readings[i] != nullptr) out[i] = StepAgent(time, agents_[i], *readings[i], channel);
  }
  // Messages posted this step are heard from the next one on.
  for (const Agent& a : agents_) delivered_ = std::max(delivered_, a.deliveries);
  char buf[160];
  if (delivered_ >= task_.count) {
    std::snprintf(buf, sizeof buf, "%d of %d pucks delivered at t=%.2f s", delivered_, task_.count,
                  time);
    status_ = {BehaviorState::kDone, "done", buf};
    std::fill(out.begin(), out.end(), WheelCommand{});
    return out;
  }
  if (task_.time_limit > 0 && time - start_ >= task_.time_limit) {
    std::snprintf(buf, sizeof buf, "time limit %.1f s reached with %d of %d pucks delivered",
                  task_.time_limit, delivered_, task_.count);
    status_ = {BehaviorState::kFailed, "timeout", buf};
    std::fill(out.begin(), out.end(), WheelCommand{});
    return out;
  }
  static const char* kNames[] = {"search", "approach", "align", "push", "back_off", "idle"};
  status_.phase = agents_.empty() ? "idle" : kNames[static_cast<int>(agents_[0].phase)];
  return out;
}

}  // namespace coalesce::behaviors
