#include "behaviors/forage.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "behaviors/grid_planner.h"
#include "behaviors/local_planner.h"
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
constexpr double kViewEvery = 0.2;    // s between marking its own view (camera at 10 Hz)
constexpr double kViewPost = 0.5;     // s between "view" posts: a teammate's grid lags by this
constexpr double kPlanEvery = 1.0;    // s between search replans (goals seen meanwhile, teammates moved)
constexpr double kSpread = 2.0;       // m: a cell this near a teammate's search goal is theirs
constexpr double kSpreadCost = 4.0;   // m added to such a cell's path length
constexpr double kStuckTime = 4.0;    // s searching with less than kStuckAdvance: give the goal up
constexpr double kStuckAdvance = 0.2; // m
constexpr double kReportLife = 10.0;  // s: a reported puck nobody claimed is gone by then
constexpr double kWedgedTime = 3.0;   // s after a puck without moving kStuckAdvance or turning kWedgedTurn
constexpr double kWedgedTurn = 0.5;   // rad
constexpr double kIgnoreBase = 3.0;   // s a wedged member leaves its puck alone, plus...
constexpr double kIgnorePerIndex = 2.0;  // s per place in the coalition: the first returns first
constexpr double kEscapeReverse = 1.0;   // s a stuck searcher reverses before its random walk
constexpr double kOwnPuck = 0.2;      // m round its own puck's estimate: range hits there are that puck
constexpr double kStraightIn = 0.6;   // m from a drive's end: straight in, no avoidance
constexpr double kReachFraction = 0.85;  // of camera range counted as seen: noise and occlusion at the rim
// Sliding a puck off a dead robot's face (Phase::kClear).
constexpr double kPinMargin = 0.03;   // m between the pusher's path and a dead robot: that push is pinned
constexpr double kPuckRadius = 0.05;  // m, the pucks' (a larger one only starts the slide farther out)
constexpr double kClearLead = 0.3;    // m of run-up along the face before the bumper meets the puck
constexpr double kClearHeight = 0.06; // m the pusher's side starts above the face: its pose is a gps fix
constexpr double kClearTilt = 0.14;   // rad toward the face while not rubbing it: 4 cm lower per 0.3 m
constexpr double kRubOut = 0.03;      // rad away from the face while rubbing it
constexpr double kHintView = 0.8;     // m in front of a dead member's puck: where to look from
constexpr double kRoundOut = 0.6;     // m out from the face, level with a puck just slid free...
constexpr double kRoundAlong = 0.6;   // ...then this far beyond it along the face, level with it
constexpr double kLookAt = 2.0;       // m from a dead member's puck: turn the camera to it
constexpr double kClearRoom = 1.2;    // m of free map a slide wants ahead of the puck
// m its rear is past the face's end when the slide stops: the turn out from
// the face swings the rear corner toward it, and the pose is a gps fix (5 cm).
constexpr double kClearPast = 0.1;
constexpr double kRoundClear = 0.12;   // m round the puck and a dead robot the loop to behind the puck keeps
constexpr double kRoundKeepOut = 50.0; // m a kept-out cell costs: a path crosses one only to leave it
constexpr double kRoundLookahead = 0.6; // m along that loop's path: steered smoothly, no turns in place
constexpr double kRoundDone = 0.2;     // m from the point behind the puck: the approach takes over
constexpr double kOnFace = 0.3;       // m: a pushed puck lies this near the front face (body frame)
constexpr double kLookRange = 1.5;    // m: a puck lost this near is looked for by turning on the spot
constexpr double kLookWheel = 0.15;   // m/s of each wheel, opposite ways, while doing so
constexpr double kFreshFix = 0.5;     // s without sight of its puck: the next fix starts the mean afresh

// The loader's and the run's facts, not parameters: 0 when absent.
double Fact(const TaskSpec& t, const char* key) {
  auto it = t.numbers.find(key);
  return it == t.numbers.end() ? 0 : it->second;
}

}  // namespace

const std::vector<NumberParam>& ForageParams() {
  constexpr double kTiny = 1e-9, kInf = std::numeric_limits<double>::infinity();
  static const std::vector<NumberParam> params = {
      {.name = "push_speed", .default_value = 0.25, .min = kTiny, .max = kInf,
       .help = "while pushing a puck", .unit = "m/s"},
      {.name = "speed", .default_value = 0.35, .min = kTiny, .max = kInf,
       .help = "cruising in the random walk", .unit = "m/s"},
  };
  return params;
}

void ForageBehavior::Start(double time, const TaskSpec& task, const std::vector<Member>& members) {
  task_ = task;
  start_ = time;
  status_ = BehaviorStatus{};
  status_.phase = "search";
  delivered_ = 0;
  push_speed_ = TaskNumber(task, ForageParams(), "push_speed");
  speed_ = TaskNumber(task, ForageParams(), "speed");
  arena_w_ = Fact(task, "arena_width");
  arena_h_ = Fact(task, "arena_height");
  const auto seed = static_cast<std::uint64_t>(Fact(task, "seed"));
  agents_.clear();
  for (const Member& m : members) {
    Agent a;
    a.member = m;
    a.phase_since = time;
    WanderParams wp;
    wp.speed = speed_;
    wp.avoid_distance = 0.5;
    a.wander = std::make_unique<WanderController>(wp, sim::DeriveStream(seed, task.id + "/" + m.id));
    if (m.type != nullptr) {
      for (const sim::DeviceDef& d : m.type->devices) {
        if (sim::ParseDeviceKind(d.kind) != sim::DeviceKind::kCamera) continue;
        a.cam_mount = d.mount;
        a.cam_half_fov = 0.5 * d.Attr("fov") * M_PI / 180;
        a.cam_reach = kReachFraction * d.Attr("range");
        break;
      }
    }
    if (task.map) a.seen.assign(task.map->Cells(), 0);
    // A member that died carrying a puck left it at its bumper: in front of
    // each failed former member is where to look first (a report of no
    // one's, robot -1, that does not lapse; dropped once in view).
    for (std::size_t i = 0; i < task.blocked.size() && i < task.blocked_heading.size(); ++i) {
      const double ahead = FrontReach(m.type) + 0.1, th = task.blocked_heading[i];
      a.reported.push_back({-1 - static_cast<int>(i),
                            task.blocked[i] + ahead * sim::Vec2{std::cos(th), std::sin(th)}, time});
    }
    a.progress_since = time;
    a.index = static_cast<int>(agents_.size());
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

bool ForageBehavior::TakenElsewhere(double time, const Agent& a, sim::Vec2 p) const {
  // A blob at a teammate's claim or at a reported delivery, while the
  // estimate is not there, is that other puck: within the tracking gate it
  // drew the estimate over in a few steps (a pusher going for a puck beside
  // the goal took up the one delivered there and delivered it again).
  auto elsewhere = [&](sim::Vec2 q) {
    return sim::Norm(q - p) < kClaimRadius && sim::Norm(q - a.puck) >= kClaimRadius;
  };
  for (const sim::Vec2& q : a.delivered_at) {
    if (elsewhere(q)) return true;
  }
  for (const Claim& c : a.claims) {
    if (c.robot != a.member.robot && time - c.time < kClaimLife && elsewhere(c.at)) return true;
  }
  return false;
}

bool ForageBehavior::FindPuck(double time, Agent& a, const sim::RobotReadings& r,
                              const sim::Pose2& pose, bool tracking) {
  const double reach = FrontReach(a.member.type);
  double best = 1e9;
  sim::Vec2 best_p, best_local;
  for (const sim::DeviceReading* d : r.AllOf(sim::DeviceKind::kCamera)) {
    if (!d->valid) continue;
    for (const sim::CameraBlob& b : d->camera.blobs) {
      if (b.color_name.empty() || (!task_.color.empty() && b.color_name != task_.color)) continue;
      const sim::Vec2 p = SensedPoint(pose, *d, b.distance, b.bearing);
      if (tracking) {
        // Only the puck being tracked: the blob nearest the estimate. One
        // being pushed rides on the front face: a blob off it is another
        // puck (a delivered one beside the goal drew the estimate to itself,
        // and the pusher stopped, believing its own puck in place).
        const double gap = sim::Norm(p - a.puck);
        const sim::Vec2 local = SensedPoint(sim::Pose2{}, *d, b.distance, b.bearing);
        if (a.phase == Phase::kPush && (local.x > reach + kOnFace || std::abs(local.y) > kOnFace))
          continue;
        if (a.phase != Phase::kPush && a.phase != Phase::kClear && TakenElsewhere(time, a, p))
          continue;
        if (gap < 0.35 && gap < best) {
          best = gap;
          best_p = p;
          best_local = local;
        }
        continue;
      }
      if (InPlace(p)) continue;
      if (!tracking && time < a.ignore_until && sim::Norm(p - a.ignore_at) < kClaimRadius) continue;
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
    // is large next to a puck. Fixes from before a gap in sight are not
    // among them: the puck may have moved meanwhile (slid along a dead
    // robot's face out of view, then 16 cm from the mean).
    if (time - a.puck_seen > kFreshFix) a.puck_fixes = 0;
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

void ForageBehavior::ReadMessages(Agent& a, const Channel& channel) {
  // The latest message per robot (claims, search goals).
  auto keep_latest = [](std::vector<Claim>* list, const Message& m) {
    auto it = std::find_if(list->begin(), list->end(), [&](const Claim& c) { return c.robot == m.from; });
    if (it == list->end()) it = list->insert(list->end(), Claim{m.from, {}, 0});
    it->at = {m.values[0], m.values[1]};
    it->time = m.time;
  };
  for (const Message& m : NewMessages(channel, a.member.robot, &a.cursor)) {
    if (m.topic == "delivered") {
      ++a.deliveries;
      if (m.values.size() >= 2) a.delivered_at.push_back({m.values[0], m.values[1]});
    } else if (m.topic == "claim" && m.values.size() >= 2) {
      keep_latest(&a.claims, m);
    } else if (m.topic == "search" && m.values.size() >= 2) {
      keep_latest(&a.goals, m);
    } else if (m.topic == "puck" && m.values.size() >= 2) {
      a.reported.push_back({m.from, {m.values[0], m.values[1]}, m.time});
    } else if (m.topic == "view" && m.values.size() >= 5 && m.from != a.member.robot) {
      MarkView(a, {m.values[0], m.values[1], m.values[2]}, m.values[3], m.values[4]);
    }
  }
}

WheelCommand ForageBehavior::StepAgent(double time, Agent& a, const sim::RobotReadings& r,
                                       Channel& channel) {
  ReadMessages(a, channel);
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

  const bool after_puck = a.phase != Phase::kSearch && a.phase != Phase::kBackOff;
  if (!after_puck) {
    a.moved_at = pose;
    a.moved_since = time;
    a.moved_phase = a.phase;
  } else if (Wedged(time, a, pose)) {
    // Head on with a teammate (both pushing toward the goal along one lane)
    // or wedged beside one: neither gets through by pressing on. Back off and
    // leave that puck for a while (the coalition's first members return to
    // theirs first, so two wedged members do not meet again).
    a.ignore_at = a.puck;
    a.ignore_until = time + kIgnoreBase + kIgnorePerIndex * a.index;
    // A teammate may take it meanwhile, and the search returns to it after.
    channel.Post({a.member.robot, time, "puck", {a.puck.x, a.puck.y}});
    // Sliding off a dead robot's face failed this way: try the other next.
    if (a.phase == Phase::kClear) a.clear_flip = !a.clear_flip;
    a.turn_sign = a.turn_sign > 0 ? -1 : 1;
    set_phase(Phase::kBackOff);
    return {};
  }
  if (after_puck) {
    if (task_.map) ReportPucks(time, a, r, pose, channel);
    const bool at_bumper = a.puck_local.x < FrontReach(a.member.type) + 0.15 &&
                           std::abs(a.puck_local.y) < SideReach(a.member.type) + 0.05;
    if (!FindPuck(time, a, r, pose, true) && a.phase == Phase::kClear && a.clear_stage == 2) {
      // At the bumper's corner the puck is at the camera's edge: it rides
      // on the bumper where the camera last saw it. A bumper that has
      // passed the estimate (a fix off by a few cm, the puck seen last from
      // afar) has the pinned puck at its corner on the face's side.
      if (at_bumper) {
        a.puck = sim::ToWorld(pose, a.puck_local);
      } else if (sim::ToBody(pose, a.puck).x < FrontReach(a.member.type) + kPuckRadius) {
        a.puck_local = SlideCorner(a);
        a.puck = sim::ToWorld(pose, a.puck_local);
      }
    }
    // A puck against a dead robot's face does not move off by itself, and
    // that robot hides it from most sides while the pusher gets to the face.
    // Nor does one it is turning to face (Phase::kAlign, which has its own
    // time limit): the approach may end with the puck behind its camera.
    const bool pinned_still = a.phase == Phase::kClear && a.clear_stage != 2;
    if (!pinned_still && a.phase != Phase::kAlign &&
        time - a.puck_seen > (a.phase == Phase::kPush ? kLost : kLostApproach)) {
      // The puck is likely still about where it was last seen, in cells the
      // search counts as seen: a report sends the search (its own and its
      // teammates') back to look there first.
      channel.Post({a.member.robot, time, "puck", {a.puck.x, a.puck.y}});
      // Lost from close by (it slid off the bumper's side, out of the
      // camera's view): turn round on the spot, toward where it was last
      // seen first; the search's FindPuck takes it up when in view.
      if (sim::Norm(a.puck - p) < kLookRange) {
        a.look_sign = a.puck_local.y >= 0 ? 1.0 : -1.0;
        a.look_until = time + 2 * M_PI * wheel_base / (2 * kLookWheel);
      }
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
      return Search(time, a, r, pose, channel);
    }
    case Phase::kApproach: {
      claim();
      if (std::optional<PinFace> pin = PinnedBy(a, a.puck, kPinMargin)) {
        // Against a dead robot's face: the point behind the puck is inside
        // that robot. Slide the puck along the face, from the side it is on.
        const sim::Vec2 axis = pin->t;
        // Away from the side it is on, unless a wall is nearer that way.
        bool away = sim::Dot(p - a.puck, axis) > 0;
        if (Room(a.puck, away ? -1.0 * axis : axis) < kClearRoom &&
            Room(a.puck, away ? axis : -1.0 * axis) > Room(a.puck, away ? -1.0 * axis : axis)) {
          away = !away;
        }
        pin->t = away != a.clear_flip ? -1.0 * axis : axis;
        pin->end = pin->end_base + sim::Dot(pin->centre, pin->t);
        a.pin = *pin;
        // Back on the face it was just sliding along (the puck's estimate
        // crossed the edge of the check): slide on.
        if (a.clear_stage != 2 || time - a.clear_left > 1.0) a.clear_stage = 0;
        set_phase(Phase::kClear);
        return {};
      }
      const sim::Vec2 dest = Destination(a.puck);
      const sim::Vec2 to_dest = dest - a.puck;
      const double nd = sim::Norm(to_dest);
      const sim::Vec2 u = nd > 1e-6 ? (1.0 / nd) * to_dest : sim::Vec2{1, 0};
      const sim::Vec2 behind = a.puck - (reach + 0.25) * u;
      // On the destination's side of the puck a straight line to the point
      // behind it would shove the puck the wrong way: go round its side.
      if (sim::Dot(p - a.puck, u) > -0.15 && sim::Norm(p - a.puck) < 1.5) a.detour = true;
      if (a.detour) {
        double s = sim::Cross(u, p - a.puck) >= 0 ? 1.0 : -1.0;
        sim::Vec2 side = a.puck + (reach + 0.35) * s * sim::Vec2{-u.y, u.x} - 0.2 * u;
        if (NearBlocked(a, side, kPinMargin)) {
          // That side is a dead robot's (the puck just slid off its face): the other.
          s = -s;
          side = a.puck + (reach + 0.35) * s * sim::Vec2{-u.y, u.x} - 0.2 * u;
        }
        if (sim::Norm(side - p) < 0.15 || sim::Dot(p - a.puck, u) < -0.3) a.detour = false;
        return DriveAround(a, r, pose, side);
      }
      // Within 0.2 m DriveTo closes in along its heading only, so a point
      // that lies beside it is never reached: there it is behind enough.
      const sim::Vec2 gap = behind - p;
      const double ahead = sim::Dot(gap, sim::Vec2{std::cos(pose.theta), std::sin(pose.theta)});
      if (sim::Norm(gap) < 0.1 || (sim::Norm(gap) < 0.2 && std::abs(ahead) < 0.05)) {
        set_phase(Phase::kAlign);
        return {};
      }
      return DriveAround(a, r, pose, behind);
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
      if (local.x > reach + kOnFace || std::abs(local.y) > kOnFace - 0.05) {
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
    case Phase::kClear:
      claim();
      return ClearPuck(time, a, r, pose);
  }
  return {};
}

sim::Vec2 ForageBehavior::SlideCorner(const Agent& a) const {
  const PinFace& f = a.pin;
  const double in = sim::Cross(f.t, -1.0 * f.n) >= 0 ? 1.0 : -1.0;  // the face's side: + is left
  return {FrontReach(a.member.type) + kPuckRadius, in * (SideReach(a.member.type) - kPuckRadius)};
}

sim::Vec2 ForageBehavior::HintAhead(const Claim& hint) const {
  const double th = task_.blocked_heading.at(static_cast<std::size_t>(-1 - hint.robot));
  return {std::cos(th), std::sin(th)};
}

bool ForageBehavior::NearBlocked(const Agent& a, sim::Vec2 q, double margin) const {
  const double reach = FrontReach(a.member.type), half = SideReach(a.member.type);
  for (std::size_t i = 0; i < task_.blocked.size() && i < task_.blocked_heading.size(); ++i) {
    const sim::Vec2 l = sim::ToBody({task_.blocked[i].x, task_.blocked[i].y, task_.blocked_heading[i]}, q);
    if (std::hypot(std::max(std::abs(l.x) - reach, 0.0), std::max(std::abs(l.y) - half, 0.0)) <
        half + margin) {
      return true;
    }
  }
  return false;
}

double ForageBehavior::Room(sim::Vec2 from, sim::Vec2 dir) const {
  if (!task_.map) return kClearRoom;
  double s = 0;
  while (s < kClearRoom && task_.map->Free(task_.map->CellOf(from + (s + 0.05) * dir))) s += 0.05;
  return s;
}

std::optional<ForageBehavior::PinFace> ForageBehavior::PinnedBy(const Agent& a, sim::Vec2 puck,
                                                               double margin) const {
  if (task_.blocked.size() != task_.blocked_heading.size()) return std::nullopt;
  // The dead robot's extent is taken as the member's own: TaskSpec does not
  // carry its type, and a coalition's foragers are of one kind.
  const double reach = FrontReach(a.member.type), half = SideReach(a.member.type);
  const sim::Vec2 to = Destination(puck) - puck;
  const sim::Vec2 u = sim::Norm(to) > 1e-6 ? (1.0 / sim::Norm(to)) * to : sim::Vec2{1, 0};
  for (std::size_t i = 0; i < task_.blocked.size(); ++i) {
    const sim::Pose2 b{task_.blocked[i].x, task_.blocked[i].y, task_.blocked_heading[i]};
    // The pusher's body along its way in and its push: discs of its half
    // width on its axis, from its bumper at the puck back to the point behind.
    bool hit = false;
    for (double s = 0.1; s <= 2 * reach + 0.25 && !hit; s += 0.05) {
      const sim::Vec2 l = sim::ToBody(b, puck - s * u);
      hit = std::hypot(std::max(std::abs(l.x) - reach, 0.0), std::max(std::abs(l.y) - half, 0.0)) <
            half + margin;
    }
    if (!hit) continue;
    // The face the puck lies against: the nearest in units of the half extents.
    const sim::Vec2 l = sim::ToBody(b, puck);
    const bool front = std::abs(l.x) / reach >= std::abs(l.y) / half;
    const sim::Vec2 nl = front ? sim::Vec2{l.x >= 0 ? 1.0 : -1.0, 0} : sim::Vec2{0, l.y >= 0 ? 1.0 : -1.0};
    PinFace f;
    f.n = {std::cos(b.theta) * nl.x - std::sin(b.theta) * nl.y,
           std::sin(b.theta) * nl.x + std::cos(b.theta) * nl.y};
    f.t = {-f.n.y, f.n.x};
    f.centre = {b.x, b.y};
    f.face = sim::Dot(f.centre, f.n) + (front ? reach : half);
    f.end_base = front ? half : reach;
    f.end = f.end_base + sim::Dot(f.centre, f.t);
    return f;
  }
  return std::nullopt;
}

WheelCommand ForageBehavior::ClearPuck(double time, Agent& a, const sim::RobotReadings& r,
                                       const sim::Pose2& pose) {
  // Done once the straight push is free, by more margin than the check that
  // started the slide (no dithering at the edge).
  const double reach = FrontReach(a.member.type), half = SideReach(a.member.type);
  const double wheel_base = a.member.type != nullptr ? a.member.type->wheel_base : 0.33;
  const PinFace& f = a.pin;
  const sim::Vec2 p{pose.x, pose.y};
  if (a.clear_stage == 2 && !PinnedBy(a, a.puck, kPinMargin + 0.05) &&
      sim::Dot(p, f.t) - reach > f.end + kClearPast) {
    // The puck is free and the pusher's own body past the face's end, so
    // it can turn without its rear corner catching the dead robot. The puck
    // lies between it and the way round to the point behind the puck: out
    // from the face first, then past the puck's top to beside it, on the
    // side away from the dead robot, from where the approach has a clear
    // way to the point behind it.
    a.clear_stage = 4;
    a.clear_out = p + (kRoundOut - sim::Dot(p - a.puck, f.n)) * f.n;
    a.clear_round = a.puck + kRoundAlong * f.t;
  }
  if (a.clear_stage == 4) {
    if (sim::Norm(a.clear_out - p) < 0.15) {
      a.clear_stage = 5;
      a.path.clear();
    }
    return DriveTo(pose, a.clear_out, speed_, wheel_base);
  }
  if (a.clear_stage == 5 && task_.map) return RoundPuck(time, a, pose);
  if (a.clear_stage == 5) {
    if (sim::Norm(a.clear_round - p) < 0.15) {
      a.clear_left = time;
      a.puck_seen = time;  // where it left the puck: the approach's lost clock starts now
      a.phase = Phase::kApproach;
      a.phase_since = time;
      a.detour = false;
      return {};
    }
    return DriveAround(a, r, pose, a.clear_round, true);
  }
  const double in = sim::Cross(f.t, -1.0 * f.n) >= 0 ? 1.0 : -1.0;  // toward the face: + turns left
  const double along = std::atan2(f.t.y, f.t.x);
  if (a.clear_stage == 0) {
    // Beside the face's line, its side just above the face, a run-up short of the puck.
    const sim::Vec2 start = a.puck - (kPuckRadius + reach + kClearLead) * f.t +
                            (f.face + kClearHeight + half - sim::Dot(a.puck, f.n)) * f.n;
    if (sim::Norm(start - sim::Vec2{pose.x, pose.y}) < 0.1) {
      a.clear_stage = 1;
      a.phase_since = time;
      return {};
    }
    return DriveAround(a, r, pose, start);
  }
  if (a.clear_stage == 1) {
    const double heading = along + in * kClearTilt;
    if (std::abs(sim::WrapAngle(heading - pose.theta)) < 0.08) a.clear_stage = 2;
    if (time - a.phase_since > 4.0) a.clear_stage = 0;
    return TurnTo(pose, heading, 0.2);
  }
  // Sliding: the side rubbing the face keeps the puck at the bumper's lower
  // corner (its centre a puck radius above the face); the gps fix alone is
  // as coarse as that.
  bool rub = false;
  for (const sim::DeviceReading* d : r.AllOf(sim::DeviceKind::kBumper)) {
    if (!d->valid) continue;
    for (const sim::BumpContact& c : d->bumper.contacts) {
      rub = rub || c.side == (in > 0 ? sim::BumpSide::kLeft : sim::BumpSide::kRight);
    }
  }
  // Not rubbing: steer for the line 2 cm into the face (so it comes to rub),
  // at most kClearTilt off the face's line.
  const double above = sim::Dot(sim::Vec2{pose.x, pose.y}, f.n) - half - f.face + 0.02;
  const double heading = along + (rub ? -in * kRubOut : in * std::clamp(3.0 * above, -kRubOut, kClearTilt));
  const double error = sim::WrapAngle(heading - pose.theta);
  const double w = std::clamp(2.5 * error, -1.2, 1.2);
  const double v = push_speed_ * std::max(0.2, std::cos(error));
  return {v - 0.5 * w * wheel_base, v + 0.5 * w * wheel_base};
}

WheelCommand ForageBehavior::RoundPuck(double time, Agent& a, const sim::Pose2& pose) {
  const double reach = FrontReach(a.member.type), half = SideReach(a.member.type);
  const double wheel_base = a.member.type != nullptr ? a.member.type->wheel_base : 0.33;
  const sim::Vec2 p{pose.x, pose.y};
  const sim::Vec2 to = Destination(a.puck) - a.puck;
  const sim::Vec2 u = sim::Norm(to) > 1e-6 ? (1.0 / sim::Norm(to)) * to : sim::Vec2{1, 0};
  const sim::Vec2 behind = a.puck - (reach + 0.25) * u;
  if (sim::Norm(behind - p) < kRoundDone) {
    a.clear_left = time;
    a.puck_seen = time;  // where it left the puck: the approach's lost clock starts now
    a.phase = Phase::kApproach;
    a.phase_since = time;
    a.detour = false;
    a.last_plan = -1e9;  // the search plans afresh from here if it comes to that
    return {};
  }
  if (a.path.empty() || time - a.last_plan >= kPlanEvery) {
    // The puck and the dead robots as cells to keep out of (the body's half
    // width and a margin round each): the only way left to the point behind
    // the puck is the loop past its far side.
    const GridMap& map = *task_.map;
    std::vector<char> keep_out(map.Cells(), 0);
    for (int c = 0; c < map.Cells(); ++c) {
      const sim::Vec2 q = map.Center(c);
      keep_out[c] = sim::Norm(q - a.puck) < kPuckRadius + half + kRoundClear || NearBlocked(a, q, kRoundClear);
    }
    const DistanceField field(map, p, &keep_out, kRoundKeepOut);
    a.path = field.PathTo(map.NearestFree(map.CellOf(behind)));
    a.path.push_back(behind);
    a.last_plan = time;
  }
  return DriveTo(pose, Lookahead(*task_.map, a.path, p, kRoundLookahead), speed_, wheel_base);
}

bool ForageBehavior::Wedged(double time, Agent& a, const sim::Pose2& pose) const {
  // Pushing, progress is the puck's toward where it belongs (a pusher
  // shoving a puck against a teammate still wiggles); otherwise its own
  // motion or turn.
  const bool moved =
      a.phase == Phase::kPush
          ? sim::Norm(Destination(a.puck) - a.puck) < a.moved_gap - kStuckAdvance
          : sim::Norm(sim::Vec2{pose.x - a.moved_at.x, pose.y - a.moved_at.y}) > kStuckAdvance ||
                std::abs(sim::WrapAngle(pose.theta - a.moved_at.theta)) > kWedgedTurn;
  if (a.phase != a.moved_phase && (a.phase == Phase::kPush || a.moved_phase == Phase::kPush)) {
    // Into or out of the push: the measure changes, so does the anchor.
    a.moved_phase = a.phase;
    a.moved_at = pose;
    a.moved_since = time;
    a.moved_gap = sim::Norm(Destination(a.puck) - a.puck);
    return false;
  }
  a.moved_phase = a.phase;
  if (moved || time - a.moved_since >= kWedgedTime) {
    a.moved_at = pose;
    a.moved_since = time;
    a.moved_gap = sim::Norm(Destination(a.puck) - a.puck);
    return !moved;
  }
  return false;
}

void ForageBehavior::MarkView(Agent& a, const sim::Pose2& cam, double half_fov, double reach) const {
  if (!task_.map || reach <= 0) return;
  const GridMap& map = *task_.map;
  const sim::Vec2 o{cam.x, cam.y};
  const int lo = map.CellOf(o - sim::Vec2{reach, reach}), hi = map.CellOf(o + sim::Vec2{reach, reach});
  const int w = map.Width();
  for (int y = lo / w; y <= hi / w; ++y) {
    for (int x = lo % w; x <= hi % w; ++x) {
      const int c = y * w + x;
      if (a.seen[c]) continue;
      const sim::Vec2 d = map.Center(c) - o;
      const double r = sim::Norm(d);
      // The cells under and right beside the robot count as seen: a puck
      // there would be against its bumper or sonar, not somewhere to search.
      const bool beside = r < 0.3;
      if (!beside && (r > reach || std::abs(sim::WrapAngle(std::atan2(d.y, d.x) - cam.theta)) > half_fov)) {
        continue;
      }
      if (beside || map.LineOfSight(o, map.Center(c))) a.seen[c] = 1;
    }
  }
}

std::vector<char> ForageBehavior::AvoidCells(const Agent& a) const {
  const GridMap& map = *task_.map;
  std::vector<char> avoid(map.Cells(), 0);
  // The body's half width beyond the area: its side must not sweep the rim.
  const double rim = task_.goal_radius + SideReach(a.member.type);
  for (int c = 0; c < map.Cells(); ++c) {
    const sim::Vec2 q = map.Center(c);
    const double gap = cleanup_ ? sim::Norm(Destination(q) - q) : sim::Norm(*task_.goal - q);
    bool near = gap < rim;
    for (const sim::Vec2& d : a.delivered_at) near = near || sim::Norm(d - q) < kClaimRadius + 0.2;
    avoid[c] = near ? 1 : 0;
  }
  return avoid;
}

int ForageBehavior::PlanSearch(double time, Agent& a, const sim::Pose2& pose) const {
  const GridMap& map = *task_.map;
  const std::vector<char> avoid = AvoidCells(a);
  // Entering an avoided cell costs 5 m: any detour round the area is cheaper.
  const DistanceField field(map, {pose.x, pose.y}, &avoid, 5.0);
  auto taken = [&](sim::Vec2 q) {
    for (const sim::Vec2& d : a.delivered_at) {
      if (sim::Norm(d - q) < kClaimRadius) return true;
    }
    for (const Claim& c : a.claims) {
      if (c.robot != a.member.robot && time - c.time < kClaimLife && sim::Norm(c.at - q) < kClaimRadius) {
        return true;
      }
    }
    return InPlace(q);
  };
  int best = -1;
  double best_cost = 1e18;
  // A puck a teammate saw and nobody went for comes before the unseen.
  a.goal_is_report = false;
  a.goal_is_hint = false;
  for (const Claim& rep : a.reported) {
    if ((rep.robot >= 0 && time - rep.time > kReportLife) || taken(rep.at)) continue;
    // Not the puck it is wedged on and leaving alone for now (its own report).
    if (time < a.ignore_until && sim::Norm(rep.at - a.ignore_at) < kClaimRadius) continue;
    // A dead member's puck is looked for from in front of it: from beside
    // or behind, its body hides what lies at its bumper.
    const int c = map.NearestFree(map.CellOf(rep.robot >= 0 ? rep.at : rep.at + kHintView * HintAhead(rep)));
    if (c < 0 || !field.Reachable(c) || field.Distance(c) >= best_cost) continue;
    best = c;
    best_cost = field.Distance(c);
    a.goal_is_report = true;
    a.goal_is_hint = rep.robot < 0;
    a.hint = rep;
  }
  if (best < 0) {
    for (int c = 0; c < map.Cells(); ++c) {
      if (!map.Free(c) || a.seen[c] || !field.Reachable(c)) continue;
      double cost = field.Distance(c);
      for (const Claim& g : a.goals) {
        if (g.robot != a.member.robot && time - g.time < 2 * kPlanEvery + kViewPost &&
            sim::Norm(map.Center(c) - g.at) < kSpread) {
          cost += kSpreadCost;
        }
      }
      if (cost < best_cost) {
        best_cost = cost;
        best = c;
      }
    }
  }
  a.goal_cell = best;
  a.path = best >= 0 ? field.PathTo(best) : std::vector<sim::Vec2>{};
  return best;
}

void ForageBehavior::ReportPucks(double time, Agent& a, const sim::RobotReadings& r,
                                 const sim::Pose2& pose, Channel& channel) {
  if (time - a.last_report < 1.0) return;
  for (const sim::DeviceReading* d : r.AllOf(sim::DeviceKind::kCamera)) {
    if (!d->valid) continue;
    for (const sim::CameraBlob& b : d->camera.blobs) {
      if (b.color_name.empty() || (!task_.color.empty() && b.color_name != task_.color)) continue;
      const sim::Vec2 q = SensedPoint(pose, *d, b.distance, b.bearing);
      if (sim::Norm(q - a.puck) < kClaimRadius || InPlace(q)) continue;
      bool known = false;
      for (const sim::Vec2& dq : a.delivered_at) known = known || sim::Norm(dq - q) < kClaimRadius;
      if (known) continue;
      channel.Post({a.member.robot, time, "puck", {q.x, q.y}});
      a.last_report = time;
      return;
    }
  }
}

WheelCommand ForageBehavior::Search(double time, Agent& a, const sim::RobotReadings& r,
                                    const sim::Pose2& pose, Channel& channel) {
  if (!task_.map || a.cam_reach <= 0) return a.wander->Update(time, r);
  const sim::Pose2 cam = Compose(pose, a.cam_mount);
  const sim::Vec2 p{pose.x, pose.y};
  if (time - a.last_view >= kViewEvery) {
    MarkView(a, cam, a.cam_half_fov, a.cam_reach);
    a.last_view = time;
    // A report inside its own view now is stale: the camera would have
    // found the puck this step (FindPuck runs first).
    std::erase_if(a.reported, [&](const Claim& rep) {
      const sim::Vec2 d = rep.at - sim::Vec2{cam.x, cam.y};
      // A dead member's puck may be hidden behind it: that hint goes only
      // when the camera has it close.
      if (rep.robot < 0 && sim::Norm(d) > 1.0) return false;
      return sim::Norm(d) < 0.6 * a.cam_reach &&
             std::abs(sim::WrapAngle(std::atan2(d.y, d.x) - cam.theta)) < 0.8 * a.cam_half_fov;
    });
  }
  if (time - a.last_view_post >= kViewPost) {
    channel.Post({a.member.robot, time, "view", {cam.x, cam.y, cam.theta, a.cam_half_fov, a.cam_reach}});
    a.last_view_post = time;
  }
  if (time < a.look_until) {
    a.progress_since = time;  // turning on the spot on purpose, not stuck
    return {-a.look_sign * kLookWheel, a.look_sign * kLookWheel};
  }
  if (time < a.wander_until) {
    // Wedged bodies do not turn free: reverse out first.
    if (time < a.wander_until - 2.0) return {-0.25, -0.25};
    return a.wander->Update(time, r);
  }
  // No progress for a while (wedged against a robot or an unmapped puck
  // pile): give that goal up and random-walk out for a moment.
  if (sim::Norm(p - a.progress_at) > kStuckAdvance) {
    a.progress_at = p;
    a.progress_since = time;
  } else if (time - a.progress_since > kStuckTime) {
    if (a.goal_cell >= 0 && !a.goal_is_report) a.seen[a.goal_cell] = 1;
    a.goal_cell = -1;
    a.progress_since = time;
    a.wander_until = time + 2.0 + kEscapeReverse;
    return {-0.25, -0.25};
  }
  const bool goal_gone = a.goal_cell < 0 || (!a.goal_is_report && a.seen[a.goal_cell]);
  if (goal_gone || time - a.last_plan >= kPlanEvery) {
    a.last_plan = time;
    if (PlanSearch(time, a, pose) < 0) {
      // Everything reachable was seen and pucks are still missing: sweep again.
      std::fill(a.seen.begin(), a.seen.end(), 0);
      MarkView(a, cam, a.cam_half_fov, a.cam_reach);
      PlanSearch(time, a, pose);
    }
    if (a.goal_cell >= 0) {
      const sim::Vec2 g = task_.map->Center(a.goal_cell);
      channel.Post({a.member.robot, time, "search", {g.x, g.y}});
    }
  }
  if (a.goal_cell < 0) return a.wander->Update(time, r);
  if (a.goal_is_hint) {
    // Near a dead member's puck, look at it: the path round that robot
    // passes it with the camera turned away.
    const sim::Vec2 g = a.hint.at, ahead = HintAhead(a.hint);
    const double look = std::atan2(g.y - cam.y, g.x - cam.x);
    if (sim::Norm(g - p) < kLookAt && sim::Dot(sim::Vec2{cam.x, cam.y} - g, ahead) > 0 &&
        std::abs(sim::WrapAngle(look - cam.theta)) > 0.7 * a.cam_half_fov) {
      return TurnTo(pose, look - a.cam_mount.theta, 0.3);
    }
  }
  return FollowPath(a, r, pose);
}

ObstacleScan ForageBehavior::ScanWithPucks(const sim::RobotReadings& r, const sim::Vec2* own) const {
  ObstacleScan scan = CollectObstacles(r);
  // Pucks slip between the beams of a sparse laser: the ones its camera sees
  // (a teammate's claim it must not shove away) are obstacles too.
  for (const sim::DeviceReading* d : r.AllOf(sim::DeviceKind::kCamera)) {
    if (!d->valid) continue;
    for (const sim::CameraBlob& b : d->camera.blobs) {
      if (b.color_name.empty() || (!task_.color.empty() && b.color_name != task_.color)) continue;
      scan.points.push_back(SensedPoint(sim::Pose2{}, *d, b.distance, b.bearing));
    }
  }
  // Its own puck (body frame) is where it is going, not in the way.
  if (own != nullptr) {
    std::erase_if(scan.points, [&](const sim::Vec2& q) { return sim::Norm(q - *own) < kOwnPuck; });
  }
  return scan;
}

WheelCommand ForageBehavior::DriveAround(Agent& a, const sim::RobotReadings& r, const sim::Pose2& pose,
                                         sim::Vec2 target, bool round_own) {
  // A straight drive to the point behind its puck crosses the others' pucks
  // and shoves them off; near the point it drives straight to stop on it.
  const double wheel_base = a.member.type != nullptr ? a.member.type->wheel_base : 0.33;
  const sim::Vec2 p{pose.x, pose.y};
  const double distance = sim::Norm(target - p);
  const sim::Vec2 own = sim::ToBody(pose, a.puck);
  const ObstacleScan scan = ScanWithPucks(r, round_own ? nullptr : &own);
  if (!scan.any_sensor || distance < kStraightIn) return DriveTo(pose, target, speed_, wheel_base);
  const MotionLimits limits = LimitsOf(a.member.type, speed_);
  const double bearing = sim::WrapAngle(std::atan2(target.y - p.y, target.x - p.x) - pose.theta);
  const SteerChoice choice = ChooseSector(scan, bearing, limits, a.steer);
  a.steer = choice.direction;
  return SteerCommand(choice, distance, limits);
}

WheelCommand ForageBehavior::FollowPath(Agent& a, const sim::RobotReadings& r, const sim::Pose2& pose) {
  // The map plans around walls; the range sensors steer round robots and
  // pucks the map does not hold.
  const sim::Vec2 p{pose.x, pose.y};
  const sim::Vec2 target = Lookahead(*task_.map, a.path, p, 1.0);
  const double wheel_base = a.member.type != nullptr ? a.member.type->wheel_base : 0.33;
  const ObstacleScan scan = ScanWithPucks(r, nullptr);
  if (!scan.any_sensor) return DriveTo(pose, target, speed_, wheel_base);
  const MotionLimits limits = LimitsOf(a.member.type, speed_);
  const double bearing = sim::WrapAngle(std::atan2(target.y - p.y, target.x - p.x) - pose.theta);
  const SteerChoice choice = ChooseSector(scan, bearing, limits, a.steer);
  a.steer = choice.direction;
  // The goal is a cell to look at, not a place to stop on.
  return SteerCommand(choice, 10.0, limits);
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
  static const char* kNames[] = {"search", "approach", "align", "push", "back_off", "idle", "clear"};
  status_.phase = agents_.empty() ? "idle" : kNames[static_cast<int>(agents_[0].phase)];
  return out;
}

}  // namespace coalesce::behaviors
