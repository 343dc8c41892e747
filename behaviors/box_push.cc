#include "behaviors/box_push.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "allocation/task_views.h"

namespace coalesce::behaviors {
namespace {

constexpr double kArrive = 0.06;        // m, staging point tolerance
constexpr double kAlignTolerance = 0.03;  // rad
// m behind its staging point (beyond its front reach) a pusher that comes
// along the face goes first, so it passes behind the pushers standing there.
constexpr double kLaneBack = 0.5;
constexpr double kStallAdvance = 0.1;   // m per stall_time
constexpr double kWatcherFresh = 1.0;   // s, a watcher report older than this is ignored
constexpr std::size_t kBoxTrack = 10;  // fiducial fixes averaged for the box's progress (1 s at 10 Hz)
constexpr double kSlotWait = 1.0;       // s, longest wait for every pusher's first pose (gps >= 1 Hz)

constexpr double kTiny = 1e-9;  // "greater than zero" as an inclusive bound
constexpr double kInf = std::numeric_limits<double>::infinity();

double Number(const TaskSpec& t, const char* key) { return TaskNumber(t, BoxPushParams(), key); }

const sim::DeviceReading* PoseDevice(const sim::RobotReadings& r) {
  for (sim::DeviceKind kind : {sim::DeviceKind::kGps, sim::DeviceKind::kOdometry}) {
    for (const sim::DeviceReading* d : r.AllOf(kind)) {
      if (d->valid && d->enabled) return d;
    }
  }
  return nullptr;
}

// The heading among `psi + k pi/2` nearest to `reference` [rad]: a box's
// face normals are its heading turned by multiples of 90 degrees.
double NearestFaceNormal(double psi, double reference) {
  const double k = std::round(sim::WrapAngle(reference - psi) / (M_PI / 2));
  return sim::WrapAngle(psi + k * M_PI / 2);
}

// A body's half extents [m]: x along its heading, y across it.
sim::Vec2 HalfExtents(const sim::RobotTypeDef* type) {
  if (type == nullptr) return {0.2, 0.2};
  switch (type->shape.kind) {
    case sim::ShapeKind::kCircle:
      return {type->shape.radius, type->shape.radius};
    case sim::ShapeKind::kBox:
      return type->shape.half_extents;
    case sim::ShapeKind::kPolygon: {
      sim::Vec2 h;
      for (const sim::Vec2& v : type->shape.vertices) {
        h = {std::max(h.x, std::abs(v.x)), std::max(h.y, std::abs(v.y))};
      }
      return h;
    }
  }
  return {0.2, 0.2};
}

// Backs straight up to a point just behind the robot, steering its rear at it.
WheelCommand BackTo(const sim::Pose2& pose, sim::Vec2 target, double wheel_base) {
  const sim::Vec2 d = target - sim::Vec2{pose.x, pose.y};
  const double error = sim::WrapAngle(std::atan2(-d.y, -d.x) - pose.theta);
  const double v = -std::clamp(sim::Norm(d), 0.05, 0.15);
  const double w = std::clamp(2.0 * error, -0.5, 0.5);
  return {v - 0.5 * w * wheel_base, v + 0.5 * w * wheel_base};
}

std::string Fmt(const char* format, double a, double b = 0, double c = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  return buf;
}

}  // namespace

const std::vector<NumberParam>& BoxPushParams() {
  static const std::vector<NumberParam> params = {
      {.name = "box_length", .default_value = 1.0, .min = kTiny, .max = kInf,
       .help = "the box's extent along the push (default: the target box's own, else 1)", .unit = "m"},
      {.name = "box_width", .default_value = 1.0, .min = kTiny, .max = kInf,
       .help = "the box's extent along its rear face (default: the target box's own, else 1)",
       .unit = "m"},
      {.name = "fiducial", .default_value = -1, .min = -1, .max = kInf,
       .help = "the box's fiducial id, -1: recognise it by color only (default: the target's own)"},
      {.name = "push_speed", .default_value = 0.2, .min = kTiny, .max = kInf,
       .help = "the common pushing speed", .unit = "m/s"},
      {.name = "approach_speed", .default_value = 0.4, .min = kTiny, .max = kInf,
       .help = "driving to the staging point", .unit = "m/s"},
      {.name = "depart", .default_value = 0, .min = 0, .max = kInf,
       .help = "driven straight ahead before turning toward the staging point", .unit = "m"},
      {.name = "stagger", .default_value = 0, .min = 0, .max = kInf,
       .help = "a pusher's approach waits this long per pusher queued ahead of it", .unit = "s"},
      {.name = "standoff", .default_value = 0.3, .min = 0, .max = kInf,
       .help = "gap between bumper and face while waiting", .unit = "m"},
      {.name = "stall_time", .default_value = 3, .min = kTiny, .max = kInf,
       .help = "a pusher advancing less than 0.1 m in this long is stuck", .unit = "s"},
      {.name = "watch_distance", .default_value = 2.5, .min = kTiny, .max = kInf,
       .help = "the watcher's distance from the box", .unit = "m"},
      {.name = "margin", .default_value = 0.05, .min = 0, .max = kInf,
       .help = "pushed beyond `distance`, so the belief's error still leaves the box far enough",
       .unit = "m"},
  };
  return params;
}

bool BoxPushBehavior::MatchesBox(int fiducial_id, const std::string& color_name) const {
  if (fiducial_ >= 0) return fiducial_id == fiducial_;
  return !task_.color.empty() && color_name == task_.color;
}

void BoxPushBehavior::Start(double time, const TaskSpec& task, const std::vector<Member>& members) {
  task_ = task;
  start_ = time;
  status_ = BehaviorStatus{};
  agents_.clear();
  const double n = sim::Norm(task.direction);
  dir_ = n > 1e-9 ? (1.0 / n) * task.direction : sim::Vec2{1, 0};
  perp_ = {-dir_.y, dir_.x};
  half_length_ = 0.5 * Number(task, "box_length");
  half_width_ = 0.5 * Number(task, "box_width");
  fiducial_ = static_cast<int>(Number(task, "fiducial"));
  push_speed_ = Number(task, "push_speed");
  approach_speed_ = Number(task, "approach_speed");
  depart_ = Number(task, "depart");
  stagger_ = Number(task, "stagger");
  standoff_ = Number(task, "standoff");
  stall_time_ = Number(task, "stall_time");
  watch_distance_ = Number(task, "watch_distance");
  margin_ = Number(task, "margin");
  // Not a parameter: the task manager's fact after a repair.
  const auto before = task.numbers.find("moved_before");
  moved_before_ = before == task.numbers.end() ? 0.0 : before->second;
  lane_lo_ = -half_width_;
  lane_hi_ = half_width_;
  column_ = false;
  pushers_ = 0;
  has_watcher_ = false;
  watcher_robot_ = -1;
  watcher_reports_ = 0;

  for (const Member& m : members) {
    Agent a;
    a.member = m;
    if (m.role == allocation::kSpareRole) {
      // Bound to no role (a method added it for its own measure): it stands.
    } else if (m.role == "watcher" ||
        (!HasDevice(m.type, sim::DeviceKind::kBumper) && HasDevice(m.type, sim::DeviceKind::kCamera) &&
         !has_watcher_)) {
      if (!has_watcher_) {
        a.role = Role::kWatcher;
        has_watcher_ = true;
        watcher_robot_ = m.robot;
      }
    } else if (HasDevice(m.type, sim::DeviceKind::kBumper)) {
      a.role = Role::kPusher;
      ++pushers_;
    }
    a.phase = a.role == Role::kIdle ? Phase::kIdle : Phase::kApproach;
    a.phase_since = time;
    a.box = task.goal.value_or(sim::Vec2{});
    a.face_heading = std::atan2(dir_.y, dir_.x);
    agents_.push_back(std::move(a));
  }
  // Provisional slots in member order; the first Step replaces them by
  // geometry (AssignSlotsByGeometry) once every pusher's pose is read.
  int next_slot = 0;
  for (Agent& a : agents_) {
    if (a.role == Role::kPusher) a.slot = next_slot++;
  }
  slots_assigned_ = false;
  if (task.goal && pushers_ > 0) PlanAroundBlocked(task.blocked);

  if (!task.goal) {
    status_ = {BehaviorState::kFailed, "start", "box_push needs the box's expected position (goal)"};
  } else if (pushers_ == 0) {
    status_ = {BehaviorState::kFailed, "start", "box_push has no member with a bumper"};
  } else {
    for (const Agent& a : agents_) {
      if (a.role == Role::kPusher && !HasDevice(a.member.type, sim::DeviceKind::kGps) &&
          !HasDevice(a.member.type, sim::DeviceKind::kOdometry)) {
        status_ = {BehaviorState::kFailed, "start", a.member.id + " has no gps or odometry"};
        return;
      }
    }
    status_.phase = "approach";
  }
}

int BoxPushBehavior::QueueDepth(const Agent& a, int robot, int limit) const {
  if (limit <= 0) return 0;
  const std::vector<double>* mine = nullptr;
  for (const auto& [from, v] : a.starts) {
    if (from == robot) mine = &v;
  }
  if (mine == nullptr) return 0;
  const sim::Vec2 p{(*mine)[0], (*mine)[1]}, way = sim::Vec2{(*mine)[2], (*mine)[3]} - p;
  int depth = 0;
  for (const auto& [from, v] : a.starts) {
    if (from == robot) continue;
    const sim::Vec2 q{v[0], v[1]};
    if (sim::Norm(q - p) >= 1.0 || sim::Dot(q - p, way) <= 0) continue;
    // Two pushers each ahead of the other (head-on): the lower robot index goes first.
    const sim::Vec2 their_way = sim::Vec2{v[2], v[3]} - q;
    if (sim::Dot(p - q, their_way) > 0 && from > robot) continue;
    depth = std::max(depth, 1 + QueueDepth(a, from, limit - 1));
  }
  return depth;
}

void BoxPushBehavior::PlanAroundBlocked(const std::vector<sim::Vec2>& blocked) {
  sim::Vec2 half;  // the largest pusher's half extents
  for (const Agent& a : agents_) {
    if (a.role != Role::kPusher) continue;
    const sim::Vec2 h = HalfExtents(a.member.type);
    half = {std::max(half.x, h.x), std::max(half.y, h.y)};
  }
  constexpr double kClearance = 0.05;  // m, between a pusher and the dead robot
  // The depth behind the face where a pusher at the face stands: a failed
  // member farther back (one that died on its way) blocks no part of the
  // face, and the plan for the whole face stands (fault_box_push).
  const double depth = 2 * half.x + standoff_;
  const sim::Vec2 box = task_.goal.value_or(sim::Vec2{});
  // Spans of the face taken by failed members standing behind it. A member
  // that died pushing stands square to the face, its own half width across.
  std::vector<std::pair<double, double>> taken;
  for (const sim::Vec2& b : blocked) {
    const double along = sim::Dot(b - box, dir_), across = sim::Dot(b - box, perp_);
    const double r = half.y + kClearance;
    if (along > -half_length_ || along < -half_length_ - depth) continue;
    if (std::abs(across) > half_width_ + r) continue;
    taken.push_back({across - r, across + r});
  }
  if (taken.empty()) return;
  std::sort(taken.begin(), taken.end());
  // The widest free span of [-half_width_, half_width_].
  double best_lo = 0, best_hi = 0, from = -half_width_;
  for (std::size_t i = 0; i <= taken.size(); ++i) {
    const double to = i < taken.size() ? std::min(taken[i].first, half_width_) : half_width_;
    if (to - from > best_hi - best_lo) best_lo = from, best_hi = to;
    if (i < taken.size()) from = std::max(from, taken[i].second);
  }
  const double lane = 2 * half.y + 0.02;  // a pusher's width with 1 cm either side
  if (best_hi - best_lo >= pushers_ * lane) {
    lane_lo_ = best_lo;
    lane_hi_ = best_hi;
  } else if (best_hi - best_lo >= lane) {
    // One pusher wide: a column at the point of the span nearest the middle.
    const double c = std::clamp(0.0, best_lo + 0.5 * lane, best_hi - 0.5 * lane);
    lane_lo_ = c - 0.5 * lane;
    lane_hi_ = c + 0.5 * lane;
    column_ = pushers_ > 1;
    // Close behind: with the standoff between them the rear pusher caught
    // up only after the front one had stood at the crate (which one robot
    // cannot move) long enough to be judged stalled.
    column_step_ = 2 * half.x + 0.1;
  }
  // Narrower than one pusher: nothing fits beside it; push as planned.
}

sim::Vec2 BoxPushBehavior::StagingPointFor(const Agent& a, int slot) const {
  const sim::Vec2 n{std::cos(a.face_heading), std::sin(a.face_heading)};
  const sim::Vec2 side{-n.y, n.x};
  double back = half_length_ + standoff_ + FrontReach(a.member.type);
  double offset = 0.5 * (lane_lo_ + lane_hi_);
  if (column_) {
    back += slot * column_step_;  // slot 0 at the face, the others behind it
  } else {
    // Slot 0 on the right (negative side) when looking along the push.
    const double spacing = (lane_hi_ - lane_lo_) / pushers_;
    offset += (slot - 0.5 * (pushers_ - 1)) * spacing;
  }
  return a.box - back * n + offset * side;
}

bool BoxPushBehavior::PassesSlot(const Agent& a, sim::Vec2 p, int slot) const {
  // Within the slot's front reach plus its own bounding radius and 15 cm of
  // that slot's staging point, where its straight way from `p` to its own
  // staging point crosses the slot's offset across the push.
  const sim::Vec2 n{std::cos(a.face_heading), std::sin(a.face_heading)};
  const sim::Vec2 side{-n.y, n.x};
  const sim::Vec2 target = StagingPoint(a);
  const double u = sim::Dot(p - target, n), v = sim::Dot(p - target, side);
  const double w = sim::Dot(StagingPointFor(a, slot) - target, side);
  if (std::abs(v) < 1e-9 || w / v <= 0 || w / v >= 1) return false;
  const double reach = FrontReach(a.member.type);
  return std::abs(u * w / v) < reach + std::hypot(reach, SideReach(a.member.type)) + 0.15;
}

void BoxPushBehavior::PlanLaneBacks(const std::vector<sim::Vec2>& at) {
  // Slots go to pushers in their order across the push, which keeps the ways
  // of pushers that come from behind the face apart. Pushers that come along
  // the face from one side (beside it, in a row at one offset) can have a
  // slot on their way that its own pusher, nearer to it, reaches first:
  // driving straight, the later one shoves it off its place and the two
  // wedge against the box. That one goes first to a point behind its own
  // slot and passes behind the row.
  if (column_) return;
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    Agent& a = agents_[i];
    if (a.role != Role::kPusher) continue;
    for (std::size_t j = 0; j < agents_.size(); ++j) {
      const Agent& b = agents_[j];
      if (j == i || b.role != Role::kPusher || !PassesSlot(a, at[i], b.slot)) continue;
      const sim::Vec2 there = StagingPointFor(a, b.slot);
      if (sim::Norm(at[j] - there) < sim::Norm(at[i] - there)) a.lane_back = true;
    }
  }
}

bool BoxPushBehavior::SenseBox(Agent& a, const sim::RobotReadings& r, const sim::Pose2& pose) {
  bool seen = false;
  const double reference = std::atan2(dir_.y, dir_.x);
  auto add_fix = [&](sim::Vec2 p) {
    // Running mean over the last ten fixes: the sensors' noise averages out
    // while the box is still.
    ++a.box_fixes;
    a.box = a.box + (1.0 / std::min(a.box_fixes, 10)) * (p - a.box);
    seen = true;
  };
  // Each reading once: the devices report at 10 Hz, the behavior steps at the
  // physics rate, and a reading taken six times over made the mean of "ten
  // fixes" a mean of two.
  const SensedStamps before = a.sensed;
  bool heading_from_laser = false;
  std::optional<double> fit;  // a face heading measured this step
  for (const sim::DeviceReading* d : r.AllOf(sim::DeviceKind::kLaser)) {
    if (!d->valid || a.box_fixes == 0) continue;
    if (d->stamp <= before.laser) {
      heading_from_laser = heading_from_laser || a.laser_fit;  // its fit still holds
      continue;
    }
    a.sensed.laser = std::max(a.sensed.laser, d->stamp);
    a.laser_fit = false;
    // Fit a line to the beam hits on the box (near the estimate): the face's
    // direction is the principal axis of those points.
    std::vector<sim::Vec2> pts;
    for (std::size_t i = 0; i < d->scan.ranges.size() && i < d->scan.bearings.size(); ++i) {
      if (d->scan.ranges[i] >= d->scan.max_range) continue;
      const sim::Vec2 p = SensedPoint(pose, *d, d->scan.ranges[i], d->scan.bearings[i]);
      if (std::abs(sim::Dot(p - a.box, dir_)) < half_length_ + 0.1 &&
          std::abs(sim::Dot(p - a.box, perp_)) < half_width_ + 0.1 &&
          sim::Dot(p - a.box, dir_) < -0.5 * half_length_) {
        pts.push_back(p);
      }
    }
    if (pts.size() < 3) continue;
    sim::Vec2 mean;
    for (const sim::Vec2& p : pts) mean = mean + p;
    mean = (1.0 / pts.size()) * mean;
    double sxx = 0, sxy = 0, syy = 0;
    for (const sim::Vec2& p : pts) {
      const sim::Vec2 q = p - mean;
      sxx += q.x * q.x;
      sxy += q.x * q.y;
      syy += q.y * q.y;
    }
    const double face_angle = 0.5 * std::atan2(2 * sxy, sxx - syy);
    fit = NearestFaceNormal(face_angle, reference);
    heading_from_laser = true;
    a.laser_fit = true;
  }
  for (const sim::DeviceReading* d : r.AllOf(sim::DeviceKind::kFiducial)) {
    if (!d->valid || d->stamp <= before.fiducial) continue;
    a.sensed.fiducial = std::max(a.sensed.fiducial, d->stamp);
    for (const sim::FiducialDetection& det : d->fiducial.detections) {
      if (!MatchesBox(det.fiducial_id, "")) continue;
      add_fix(SensedPoint(pose, *d, det.range, det.bearing));
      if (!heading_from_laser) {
        const double mount = d->def != nullptr ? d->def->mount.theta : 0.0;
        fit = NearestFaceNormal(pose.theta + mount + det.heading, reference);
      }
    }
  }
  for (const sim::DeviceReading* d : r.AllOf(sim::DeviceKind::kCamera)) {
    if (!d->valid || d->stamp <= before.camera) continue;
    a.sensed.camera = std::max(a.sensed.camera, d->stamp);
    for (const sim::CameraBlob& b : d->camera.blobs) {
      if (MatchesBox(b.fiducial_id, b.color_name)) add_fix(SensedPoint(pose, *d, b.distance, b.bearing));
    }
  }
  if (fit) {
    // A face more than 30 degrees off the requested direction is not the rear
    // face; keep the requested direction.
    if (std::abs(sim::WrapAngle(*fit - reference)) > M_PI / 6) fit = reference;
    // The face heading is the running mean of the last ten fits: one fit was
    // off by up to 0.05 rad (the beams' noise, and the one gps heading, 0.02
    // rad of noise, that placed its points), and the pusher aligned on it,
    // pushing the box that far off its face normal; a staging point 2 m from
    // the centre moved 4 cm with each 0.02 rad.
    ++a.face_fixes;
    const sim::Vec2 u{std::cos(*fit), std::sin(*fit)};
    a.face_mean = a.face_mean + (1.0 / std::min(a.face_fixes, 10)) * (u - a.face_mean);
    a.face_heading = std::atan2(a.face_mean.y, a.face_mean.x);
  }
  if (seen) a.box_seen = true;
  return seen;
}

void BoxPushBehavior::ReadMessages(double time, Agent& a, const Channel& channel) {
  (void)time;
  for (const Message& m : NewMessages(channel, a.member.robot, &a.cursor)) {
    if (m.topic == "ready") {
      if (std::find(a.ready_from.begin(), a.ready_from.end(), m.from) == a.ready_from.end()) {
        a.ready_from.push_back(m.from);
      }
    } else if (m.topic == "start" && m.values.size() >= 4) {
      a.starts.push_back({m.from, m.values});
    } else if (m.topic == "push") {
      a.push_go = true;
    } else if (m.topic == "box_progress" && !m.values.empty()) {
      a.watcher_progress = m.values[0];
      a.watcher_stamp = m.time;
    } else if (m.topic == "done") {
      a.peer_done = true;
    } else if (m.topic == "stall") {
      a.peer_stalled = true;
    }
  }
}

WheelCommand BoxPushBehavior::StepPusher(double time, Agent& a, const sim::RobotReadings& r,
                                         Channel& channel) {
  ReadMessages(time, a, channel);
  const sim::DeviceReading* pose_dev = PoseDevice(r);
  if (pose_dev == nullptr) return {};
  const sim::Pose2 pose = pose_dev->pose.pose;
  a.filter.Add(pose_dev->stamp, {pose.x, pose.y});
  const double wheel_base = a.member.type != nullptr ? a.member.type->wheel_base : 0.33;
  auto set_phase = [&](Phase p) {
    a.phase = p;
    a.phase_since = time;
  };
  if (a.peer_stalled && a.phase != Phase::kDone) set_phase(Phase::kStalled);
  if (a.peer_done && a.phase != Phase::kStalled) set_phase(Phase::kDone);

  switch (a.phase) {
    case Phase::kApproach: {
      if (!a.box_frozen) SenseBox(a, r, pose);
      const sim::Vec2 p{pose.x, pose.y};
      const sim::Vec2 n{std::cos(a.face_heading), std::sin(a.face_heading)};
      // In front of the rear face, a straight line to the staging point
      // would run through the box: go round by its side first.
      if (!a.started) {
        a.started = true;
        a.detour = sim::Dot(p - a.box, n) > -(half_length_ + 0.2);
        a.departing = depart_ > 0;
        a.depart_point = p + depart_ * sim::Vec2{std::cos(pose.theta), std::sin(pose.theta)};
      }
      if (stagger_ > 0) {
        // Queue up: announce where it starts and where it goes, then wait
        // its turn once every pusher's start is known.
        if (!a.start_posted) {
          a.start_posted = true;
          a.start_at = p;
          const sim::Vec2 goal = StagingPoint(a);
          channel.Post({a.member.robot, time, "start", {p.x, p.y, goal.x, goal.y}});
        }
        if (a.go_at < 0) {
          if (static_cast<int>(a.starts.size()) < pushers_) return {};
          a.go_at = time + stagger_ * QueueDepth(a, a.member.robot, pushers_);
        }
        if (time < a.go_at) return {};
      }
      if (a.departing) {
        // Straight ahead on equal wheels: steering on a noisy heading would
        // swing its corners into the neighbours a few centimetres away.
        if (sim::Dot(a.depart_point - p, {std::cos(pose.theta), std::sin(pose.theta)}) < 0.05) {
          a.departing = false;
        } else {
          return {approach_speed_, approach_speed_};
        }
      }
      if (a.detour) {
        const double s = sim::Cross(n, p - a.box) >= 0 ? 1.0 : -1.0;
        const sim::Vec2 side_point =
            a.box + s * (half_width_ + FrontReach(a.member.type) + 0.6) * sim::Vec2{-n.y, n.x} -
            (half_length_ + 0.3) * n;
        if (sim::Norm(side_point - p) < 0.2) a.detour = false;
        return DriveTo(pose, side_point, approach_speed_, wheel_base);
      }
      const sim::Vec2 target = StagingPoint(a);
      if (a.lane_back) {
        // Behind the row by more than a body length, then straight up to it.
        const sim::Vec2 behind = target - (FrontReach(a.member.type) + kLaneBack) * n;
        if (sim::Norm(behind - p) < 0.2) a.lane_back = false;
        return DriveTo(pose, behind, approach_speed_, wheel_base);
      }
      if (sim::Norm(target - p) < kArrive) {
        set_phase(Phase::kAlign);
        return {};
      }
      const sim::Vec2 to = target - p;
      if (!task_.blocked.empty() && sim::Norm(to) < 0.6 &&
          sim::Dot(to, {std::cos(pose.theta), std::sin(pose.theta)}) < -0.8 * sim::Norm(to)) {
        return BackTo(pose, target, wheel_base);
      }
      return DriveTo(pose, target, approach_speed_, wheel_base);
    }
    case Phase::kAlign: {
      if (!a.box_frozen) SenseBox(a, r, pose);
      // Both the fix and the filtered position must be off: a single gps
      // fix is off by 5 cm (1 sigma per axis) and the staging point moves
      // with every fix of the box, so raw fixes alone sent a pusher that
      // stood still back to approach (the outer pushers of the 40-robot
      // push, for 43 s); the filter alone lags a pusher that has just
      // arrived.
      const sim::Vec2 staging = StagingPoint(a);
      if (std::min(sim::Norm(staging - sim::Vec2{pose.x, pose.y}),
                   sim::Norm(staging - a.filter.value())) > 2 * kArrive) {
        // The estimate moved the staging point: go there again.
        set_phase(Phase::kApproach);
        return {};
      }
      const double error = sim::WrapAngle(a.face_heading - pose.theta);
      if (std::abs(error) < kAlignTolerance && time - a.phase_since > 0.5 && a.box_seen) {
        a.box_frozen = true;
        set_phase(Phase::kWait);
        channel.Post({a.member.robot, time, "ready", {static_cast<double>(a.slot)}});
        a.ready_posted = true;
        return {};
      }
      if (!a.box_seen && time - a.phase_since > 8.0) {
        status_ = {BehaviorState::kFailed, "align",
                   a.member.id + " did not find the box near its expected position"};
      }
      return TurnTo(pose, a.face_heading, 0.15);
    }
    case Phase::kWait: {
      if (a.slot == 0 && !a.push_posted) {
        int ready_pushers = 0;
        bool watcher_ready = !has_watcher_;
        for (int robot : a.ready_from) {
          if (robot == watcher_robot_) watcher_ready = true;
          else ++ready_pushers;
        }
        if (ready_pushers >= pushers_ && watcher_ready) {
          // The synchronizing message: everybody starts on it.
          channel.Post({a.member.robot, time, "push", {time}});
          a.push_posted = true;
        }
      }
      if (a.push_go) {
        set_phase(Phase::kPush);
        a.progress_log.clear();
      }
      return {};
    }
    case Phase::kPush: {
      const sim::Vec2 n{std::cos(a.face_heading), std::sin(a.face_heading)};
      const double s = sim::Dot(a.filter.value(), n);
      const sim::DeviceReading* bumper = r.FirstOf(sim::DeviceKind::kBumper);
      if (!a.in_contact && bumper != nullptr && bumper->valid && bumper->bumper.front) {
        a.in_contact = true;
        a.contact_s = s;
      }
      a.own_progress = a.in_contact ? std::max(0.0, s - a.contact_s) : 0.0;
      TrackBox(a, r, pose);
      const bool watcher_fresh =
          has_watcher_ && a.watcher_stamp >= 0 && time - a.watcher_stamp < kWatcherFresh;
      // Closing the loop on the box: the smaller of what the pusher drove
      // and what the box measurably moved, so neither one's error ends the
      // push short. The window's lag (0.5 s) only makes it push a little on.
      const double measured =
          a.box_progress >= 0 ? std::min(a.own_progress, a.box_progress) : a.own_progress;
      a.belief = watcher_fresh ? a.watcher_progress : measured;
      // In a column only the pusher at the face sees the box past nobody:
      // the ones behind it stop on its "done", not on how far they drove.
      const bool judges = !column_ || a.slot == 0;
      if (judges && a.belief >= task_.distance + margin_) {
        channel.Post({a.member.robot, time, "done", {a.belief}});
        set_phase(Phase::kDone);
        return {};
      }
      // Stuck: less than kStallAdvance along the push axis in stall_time.
      a.progress_log.push_back({time, s});
      while (a.progress_log.size() > 1 && a.progress_log.front().first < time - stall_time_) {
        a.progress_log.pop_front();
      }
      if (time - a.phase_since > stall_time_ + 0.5 &&
          s - a.progress_log.front().second < kStallAdvance) {
        channel.Post({a.member.robot, time, "stall", {a.own_progress}});
        set_phase(Phase::kStalled);
        return {};
      }
      const double error = sim::WrapAngle(a.face_heading - pose.theta);
      const double w = std::clamp(2.0 * error, -0.5, 0.5);
      return {push_speed_ - 0.5 * w * wheel_base, push_speed_ + 0.5 * w * wheel_base};
    }
    case Phase::kDone:
    case Phase::kStalled:
    case Phase::kIdle:
      return {};
  }
  return {};
}

WheelCommand BoxPushBehavior::StepWatcher(double time, Agent& a, const sim::RobotReadings& r,
                                          Channel& channel) {
  ReadMessages(time, a, channel);
  const std::optional<sim::Pose2> pose = OwnPose(r);
  const double wheel_base = a.member.type != nullptr ? a.member.type->wheel_base : 0.3;
  auto set_phase = [&](Phase p) {
    a.phase = p;
    a.phase_since = time;
  };
  if (a.peer_done || a.peer_stalled) set_phase(Phase::kDone);

  // The box as the camera sees it now: in the world frame with a pose, else
  // in the watcher's own body frame (it keeps still while watching).
  bool fresh = false;
  const sim::CameraBlob* blob = nullptr;
  sim::Vec2 sample;
  for (const sim::DeviceReading* d : r.AllOf(sim::DeviceKind::kCamera)) {
    if (!d->valid) continue;
    for (const sim::CameraBlob& b : d->camera.blobs) {
      if (!MatchesBox(b.fiducial_id, b.color_name)) continue;
      blob = &b;
      sample = SensedPoint(pose.value_or(sim::Pose2{}), *d, b.distance, b.bearing);
      if (d->stamp > a.last_camera_stamp) {
        fresh = true;
        a.last_camera_stamp = d->stamp;
      }
      break;
    }
    if (blob != nullptr) break;
  }

  switch (a.phase) {
    case Phase::kApproach: {
      if (pose) {
        const sim::Vec2 p{pose->x, pose->y};
        if (!a.started) {
          // Watch from the side it is on, clear of the pushers behind.
          a.started = true;
          a.slot = sim::Dot(p - a.box, perp_) >= 0 ? 1 : -1;
        }
        const sim::Vec2 target = a.box + (a.slot * watch_distance_) * perp_;
        if (sim::Norm(target - p) < 0.1) {
          set_phase(Phase::kAlign);
          return {};
        }
        return DriveTo(*pose, target, approach_speed_, wheel_base);
      }
      // No pose: find the box by turning, then close in on its bearing.
      if (blob == nullptr) return {-0.15, 0.15};
      const double range_error = blob->distance - watch_distance_;
      if (range_error < 0.05) {
        set_phase(Phase::kAlign);
        return {};
      }
      const double v = 0.3 * std::clamp(range_error / 0.5, 0.2, 1.0);
      const double w = std::clamp(2.0 * blob->bearing, -1.0, 1.0);
      return {v - 0.5 * w * wheel_base, v + 0.5 * w * wheel_base};
    }
    case Phase::kAlign: {
      double error;
      if (pose) {
        error = sim::WrapAngle(std::atan2(a.box.y - pose->y, a.box.x - pose->x) - pose->theta);
      } else if (blob != nullptr) {
        error = blob->bearing;
      } else {
        return {-0.1, 0.1};
      }
      if (std::abs(error) < 0.05) {
        set_phase(Phase::kWait);
        a.samples.clear();
        return {};
      }
      const double w = std::clamp(error / 0.35, -1.0, 1.0) * 0.12;
      return {-w, w};
    }
    case Phase::kWait:
    case Phase::kPush: {
      if (fresh && time - a.phase_since > 0.3) {
        a.samples.push_back(sample);
        if (a.samples.size() > 5) a.samples.pop_front();
      }
      sim::Vec2 mean;
      for (const sim::Vec2& s : a.samples) mean = mean + s;
      if (!a.samples.empty()) mean = (1.0 / a.samples.size()) * mean;
      if (a.phase == Phase::kWait) {
        if (a.samples.size() >= 5) {
          a.baseline = mean;
          a.has_baseline = true;
          if (!a.ready_posted) {
            channel.Post({a.member.robot, time, "ready", {-1.0}});
            a.ready_posted = true;
          }
        }
        if (a.push_go && a.has_baseline) {
          set_phase(Phase::kPush);
          a.samples.clear();
        }
        return {};
      }
      if (fresh && a.samples.size() >= 3) {
        // Progress from the mean of the last few fixes against the
        // baseline: along the push direction with a world pose, else the
        // size of the displacement in the watcher's still frame.
        const sim::Vec2 moved = mean - a.baseline;
        const double progress = pose ? sim::Dot(moved, dir_) : sim::Norm(moved);
        a.belief = progress;
        channel.Post({a.member.robot, time, "box_progress", {progress}});
        ++watcher_reports_;
      }
      return {};
    }
    case Phase::kDone:
    case Phase::kStalled:
    case Phase::kIdle:
      return {};
  }
  return {};
}

void BoxPushBehavior::TrackBox(Agent& a, const sim::RobotReadings& r, const sim::Pose2& pose) const {
  for (const sim::DeviceReading* d : r.AllOf(sim::DeviceKind::kFiducial)) {
    if (!d->valid || d->stamp <= a.last_fiducial_stamp) continue;
    for (const sim::FiducialDetection& det : d->fiducial.detections) {
      if (!MatchesBox(det.fiducial_id, "")) continue;
      a.last_fiducial_stamp = d->stamp;
      a.box_track.push_back(SensedPoint(pose, *d, det.range, det.bearing));
      if (a.box_track.size() > kBoxTrack) a.box_track.pop_front();
      break;
    }
  }
  if (a.box_track.size() < kBoxTrack) return;
  sim::Vec2 mean;
  for (const sim::Vec2& p : a.box_track) mean = mean + p;
  mean = (1.0 / a.box_track.size()) * mean;
  const sim::Vec2 n{std::cos(a.face_heading), std::sin(a.face_heading)};
  a.box_progress = std::max(0.0, sim::Dot(mean - a.box, n));
}

bool BoxPushBehavior::AssignSlotsByGeometry(const std::vector<const sim::RobotReadings*>& readings) {
  // Slots are places along the face, so they go by where the pushers stand,
  // never by role names (a leader-follower coalition names only its leader):
  // sorted by their offset along the face, the right-most pusher takes the
  // right-most slot. Sorted matching of points on a line to slots on a
  // parallel line never crosses two paths, so pushers do not swap sides and
  // meet head-on behind the box. Returns false (and assigns nothing) while
  // some pusher has no pose reading yet.
  // In a column the pusher nearest the front place takes it, the next the
  // place behind, and so on: nobody passes anybody.
  std::vector<std::pair<double, std::size_t>> offsets;
  std::vector<sim::Vec2> at(agents_.size());
  const sim::Vec2 box = task_.goal.value_or(sim::Vec2{});
  const sim::Vec2 front =
      box - (half_length_ + standoff_) * dir_ + (0.5 * (lane_lo_ + lane_hi_)) * perp_;
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    if (agents_[i].role != Role::kPusher) continue;
    const sim::DeviceReading* d =
        i < readings.size() && readings[i] != nullptr ? PoseDevice(*readings[i]) : nullptr;
    if (d == nullptr) return false;
    const sim::Vec2 p{d->pose.pose.x, d->pose.pose.y};
    at[i] = p;
    offsets.push_back({column_ ? sim::Norm(p - front) : sim::Dot(p - box, perp_), i});
  }
  std::stable_sort(offsets.begin(), offsets.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  for (std::size_t s = 0; s < offsets.size(); ++s) {
    Agent& a = agents_[offsets[s].second];
    a.slot = static_cast<int>(s);
    // Behind the first pusher of a column the box is hidden by it, and a
    // part-hidden box's fixes lean aside (toward the dead robot): line up on
    // where the box was given instead.
    if (column_ && s > 0) a.box_frozen = a.box_seen = true;
  }
  PlanLaneBacks(at);
  slots_assigned_ = true;
  return true;
}

std::vector<WheelCommand> BoxPushBehavior::Step(double time,
                                                const std::vector<const sim::RobotReadings*>& readings,
                                                Channel& channel) {
  std::vector<WheelCommand> out(agents_.size());
  if (status_.state != BehaviorState::kRunning) return out;
  // Pushers wait (at most kSlotWait) for every pusher's first pose, so that
  // slots go by where they all stand; after that the member-order slots stand.
  if (!slots_assigned_ && !AssignSlotsByGeometry(readings) && time - start_ < kSlotWait) {
    return out;
  }
  slots_assigned_ = true;
  for (std::size_t i = 0; i < agents_.size() && i < readings.size(); ++i) {
    Agent& a = agents_[i];
    if (readings[i] == nullptr) continue;
    if (a.role == Role::kPusher) {
      out[i] = StepPusher(time, a, *readings[i], channel);
    } else if (a.role == Role::kWatcher) {
      out[i] = StepWatcher(time, a, *readings[i], channel);
    }
  }
  if (status_.state != BehaviorState::kRunning) {
    std::fill(out.begin(), out.end(), WheelCommand{});
    return out;
  }

  // The coalition's state: stalled if any pusher is, done when every pusher
  // believes the box went far enough.
  int done = 0;
  const Agent* lead = nullptr;
  for (const Agent& a : agents_) {
    if (a.role != Role::kPusher) continue;
    if (lead == nullptr || a.slot < lead->slot) lead = &a;
    if (a.phase == Phase::kStalled) {
      status_ = {BehaviorState::kFailed, "stalled",
                 a.member.id + Fmt(" stalled at t=%.2f s: the box moved %.2f m of %.2f m", time,
                                   moved_before_ + a.own_progress,
                                   moved_before_ + task_.distance)};
      std::fill(out.begin(), out.end(), WheelCommand{});
      return out;
    }
    if (a.phase == Phase::kDone) ++done;
  }
  if (done == pushers_) {
    const bool watched = has_watcher_ && lead->watcher_stamp >= 0;
    status_ = {BehaviorState::kDone, "done", ""};
    // The pusher that measured the most: one that stopped on a teammate's
    // "done" (in a column, the rear one often ends first) measured less.
    double measured = lead->belief;
    for (const Agent& a : agents_) {
      if (a.role == Role::kPusher) measured = std::max(measured, a.belief);
    }
    status_.reason = Fmt("the box moved %.2f m", moved_before_ + measured) +
                     (watched ? " (watcher's estimate)" : " (pushers' own progress)") +
                     Fmt(" at t=%.2f s", time);
    return out;
  }
  if (task_.time_limit > 0 && time - start_ >= task_.time_limit) {
    status_ = {BehaviorState::kFailed, "timeout",
               Fmt("time limit %.1f s reached; the box moved %.2f m", task_.time_limit,
                   moved_before_ + lead->belief)};
    std::fill(out.begin(), out.end(), WheelCommand{});
    return out;
  }
  static const char* kNames[] = {"approach", "align", "wait", "push", "done", "stalled", "idle"};
  status_.phase = kNames[static_cast<int>(lead->phase)];
  return out;
}

}  // namespace coalesce::behaviors
