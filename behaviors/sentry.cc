#include "behaviors/sentry.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace coalesce::behaviors {
namespace {

constexpr double kArrive = 0.1;        // m
constexpr double kFaceTolerance = 0.04;  // rad
constexpr double kMateRadius = 0.7;    // m: changes this near a teammate are the coalition
constexpr double kPosePeriod = 0.5;    // s between "pose" posts
// m: a post this near a failed former member (TaskSpec::blocked), who may
// still stand on it, moves this far from that robot.
constexpr double kBlockedClear = 0.6;
// m: a newcomer's straight drive to such a post passes that robot's centre
// at least this far off (two 0.2 m sentries and 0.1 m to spare).
constexpr double kPassClear = 0.5;

// Distance from `q` to the segment from `a` to `b`.
double SegmentDistance(sim::Vec2 a, sim::Vec2 b, sim::Vec2 q) {
  const sim::Vec2 ab = b - a;
  const double l2 = sim::Dot(ab, ab);
  const double u = l2 > 1e-12 ? std::clamp(sim::Dot(q - a, ab) / l2, 0.0, 1.0) : 0.0;
  return sim::Norm(q - (a + u * ab));
}

}  // namespace

const std::vector<NumberParam>& SentryParams() {
  constexpr double kTiny = 1e-9, kInf = std::numeric_limits<double>::infinity();
  static const std::vector<NumberParam> params = {
      {.name = "motion_threshold", .default_value = 0.2, .min = kTiny, .max = kInf,
       .help = "a laser range change that counts as motion", .unit = "m"},
      {.name = "settle", .default_value = 0.5, .min = 0, .max = kInf,
       .help = "standing still before the first reference scan", .unit = "s"},
      {.name = "heading", .min = -kInf, .max = kInf, .help = "watch heading, world frame "
       "(default: toward the watched area, centre_x/centre_y, the arena centre)", .unit = "rad",
       .has_default = false},
      {.name = "centre_x", .help = "x of the point watched when there is no `place`", .unit = "m",
       .has_default = false},
      {.name = "centre_y", .help = "y of the point watched when there is no `place`", .unit = "m",
       .has_default = false},
      {.name = "detect_within", .default_value = 1.0, .min = 0, .max = kInf,
       .help = "the judge's tolerance between the reported and the true intruder position",
       .unit = "m"},
  };
  return params;
}

void SentryBehavior::Start(double time, const TaskSpec& task, const std::vector<Member>& members) {
  task_ = task;
  start_ = time;
  status_ = BehaviorStatus{};
  status_.phase = "go";
  estimate_.reset();
  detection_time_ = -1;
  threshold_ = TaskNumber(task, SentryParams(), "motion_threshold");
  settle_ = TaskNumber(task, SentryParams(), "settle");
  heading_.reset();
  centre_.reset();
  area_ = task.goal;
  area_radius_ = task.goal_radius;
  if (task.numbers.count("heading") != 0) {
    heading_ = task.numbers.at("heading");
  } else if (area_) {
    centre_ = area_;
  } else if (task.numbers.count("centre_x") != 0 && task.numbers.count("centre_y") != 0) {
    centre_ = sim::Vec2{task.numbers.at("centre_x"), task.numbers.at("centre_y")};
  } else if (task.numbers.count("arena_width") != 0 && task.numbers.count("arena_height") != 0) {
    centre_ = sim::Vec2{0.5 * task.numbers.at("arena_width"), 0.5 * task.numbers.at("arena_height")};
  } else if (task.posts.size() >= 2) {
    sim::Vec2 c;
    for (const sim::Vec2& p : task.posts) c = c + p;
    centre_ = (1.0 / task.posts.size()) * c;
  }
  agents_.clear();
  for (std::size_t i = 0; i < members.size(); ++i) {
    Agent a;
    a.member = members[i];
    a.phase_since = time;
    if (i < task.posts.size()) {
      a.has_post = true;
      a.post = task.posts[i];
    }
    if (!HasDevice(members[i].type, sim::DeviceKind::kLaser)) {
      status_ = {BehaviorState::kFailed, "start", members[i].id + " has no laser to watch with"};
    }
    agents_.push_back(std::move(a));
  }
}

sim::Vec2 SentryBehavior::ClearOfBlocked(sim::Vec2 post, sim::Vec2 from) const {
  for (const sim::Vec2& b : task_.blocked) {
    if (sim::Norm(post - b) >= kBlockedClear) continue;
    // Beside it, across the watch direction and on the side the newcomer
    // comes from: it does not drive through that robot (shoving it, which
    // the one already watching takes for an intruder), and the robot stands
    // at the edge of its laser's field, not in the middle of its view.
    // (Toward the centre, reached round the robot, kept the range but took
    // so long that the intruder had stopped on most seeds; straight across,
    // the intruder was at the edge of the laser's range on 28 of 100.)
    sim::Vec2 away = from - b;
    if (centre_ && sim::Norm(*centre_ - b) > 1e-6) {
      const sim::Vec2 look = (1.0 / sim::Norm(*centre_ - b)) * (*centre_ - b);
      const sim::Vec2 across{-look.y, look.x};
      away = sim::Dot(from - b, across) >= 0 ? across : -1.0 * across;
      // As far toward the watched area as the straight drive from `from`
      // still passes the robot with kPassClear to spare: the range the
      // post had is kept where the way allows.
      for (int k = 1; k <= 8; ++k) {
        const double a = k * M_PI / 16;
        const sim::Vec2 d = std::cos(a) * away + std::sin(a) * look;
        if (SegmentDistance(from, b + kBlockedClear * d, b) < kPassClear) break;
        away = d;
      }
    }
    if (sim::Norm(away) < 1e-6) away = {1, 0};
    post = b + (kBlockedClear / sim::Norm(away)) * away;
  }
  return post;
}

int SentryBehavior::Watching() const {
  int n = 0;
  for (const Agent& a : agents_) n += a.phase == Phase::kWatch ? 1 : 0;
  return n;
}

WheelCommand SentryBehavior::StepAgent(double time, Agent& a, const sim::RobotReadings& r,
                                       Channel& channel) {
  for (const Message& m : NewMessages(channel, a.member.robot, &a.cursor)) {
    if (m.topic != "pose" || m.from == a.member.robot || m.values.size() < 2) continue;
    auto it = std::find_if(a.mates.begin(), a.mates.end(),
                           [&](const Teammate& t) { return t.robot == m.from; });
    if (it == a.mates.end()) it = a.mates.insert(a.mates.end(), Teammate{m.from, {}});
    it->at = {m.values[0], m.values[1]};
  }
  const std::optional<sim::Pose2> pose_opt = OwnPose(r);
  if (!pose_opt) return {};
  const sim::Pose2 pose = *pose_opt;
  if (const sim::DeviceReading* d = r.FirstOf(sim::DeviceKind::kGps); d != nullptr && d->valid) {
    a.filter.Add(d->stamp, {pose.x, pose.y});
  } else {
    a.filter.Add(time, {pose.x, pose.y});
  }
  if (time - a.last_pose_post >= kPosePeriod) {
    channel.Post({a.member.robot, time, "pose", {pose.x, pose.y, pose.theta}});
    a.last_pose_post = time;
  }
  const double wheel_base = a.member.type != nullptr ? a.member.type->wheel_base : 0.3;
  auto set_phase = [&](Phase p) {
    a.phase = p;
    a.phase_since = time;
  };
  switch (a.phase) {
    case Phase::kGo: {
      if (!a.has_post) {
        a.has_post = true;
        a.post = {pose.x, pose.y};
      }
      if (!a.post_cleared) {
        a.post_cleared = true;
        a.post = ClearOfBlocked(a.post, {pose.x, pose.y});
      }

      // Arrival on the filtered fix: one noisy gps fix near the post is not
      // arrival.
      if (sim::Norm(a.post - a.filter.value()) < kArrive) {
        set_phase(Phase::kFace);
        return {};
      }
      const sim::Vec2 f = a.filter.value();
      return DriveTo({f.x, f.y, pose.theta}, a.post, 0.4, wheel_base);
    }
    case Phase::kFace: {
      if (!a.heading_set) {
        a.heading_set = true;
        if (heading_) {
          a.heading = *heading_;
        } else if (centre_ && sim::Norm(*centre_ - a.post) > 0.2) {
          a.heading = std::atan2(centre_->y - a.post.y, centre_->x - a.post.x);
        } else {
          a.heading = pose.theta;
        }
      }
      if (std::abs(sim::WrapAngle(a.heading - pose.theta)) < kFaceTolerance) {
        set_phase(Phase::kSettle);
        return {};
      }
      return TurnTo(pose, a.heading, 0.2);
    }
    case Phase::kSettle:
      if (time - a.phase_since >= settle_) {
        set_phase(Phase::kWatch);
        a.previous_stamp = -1;
      }
      return {};
    case Phase::kWatch: {
      const sim::DeviceReading* laser = r.FirstOf(sim::DeviceKind::kLaser);
      if (laser == nullptr || !laser->valid || laser->stamp <= a.previous_stamp) return {};
      if (laser->stamp < a.phase_since) return {};  // taken before it stood still
      if (a.previous_stamp < 0) {
        a.previous = laser->scan;
        a.previous_stamp = laser->stamp;
        return {};
      }
      const std::vector<sim::MotionBeam> moved = sim::DetectMotion(a.previous, laser->scan, threshold_);
      a.previous = laser->scan;
      a.previous_stamp = laser->stamp;
      sim::Vec2 sum;
      int n = 0;
      for (const sim::MotionBeam& b : moved) {
        // The moving thing is at the nearer end: it appeared in front of the
        // background (current nearer) or left it (previous nearer).
        const double range = std::min(b.previous, b.current);
        if (range >= laser->scan.max_range) continue;
        const sim::Vec2 p = SensedPoint(pose, *laser, range, b.bearing);
        bool mate = false;
        for (const Teammate& t : a.mates) mate = mate || sim::Norm(t.at - p) < kMateRadius;
        // A failed former member is still the coalition's, not an intruder,
        // if a newcomer nudges it.
        for (const sim::Vec2& b : task_.blocked) mate = mate || sim::Norm(b - p) < kMateRadius;
        if (mate) continue;
        // Outside the watched area: another task's robots, not an intruder.
        if (area_ && sim::Norm(p - *area_) > area_radius_) continue;
        sum = sum + p;
        ++n;
      }
      if (n > 0 && !estimate_) {
        estimate_ = (1.0 / n) * sum;
        detection_time_ = time;
        channel.Post({a.member.robot, time, "intruder", {estimate_->x, estimate_->y, time}});
        char buf[200];
        std::snprintf(buf, sizeof buf, " saw an intruder at t=%.2f s near (%.2f, %.2f) m on %d beams",
                      time, estimate_->x, estimate_->y, n);
        status_ = {BehaviorState::kDone, "detected", a.member.id + buf};
      }
      return {};
    }
    case Phase::kIdle:
      return {};
  }
  return {};
}

std::vector<WheelCommand> SentryBehavior::Step(double time,
                                               const std::vector<const sim::RobotReadings*>& readings,
                                               Channel& channel) {
  std::vector<WheelCommand> out(agents_.size());
  if (status_.state != BehaviorState::kRunning) return out;
  for (std::size_t i = 0; i < agents_.size() && i < readings.size(); ++i) {
    if (readings[i] != nullptr) out[i] = StepAgent(time, agents_[i], *readings[i], channel);
    if (status_.state != BehaviorState::kRunning) break;
  }
  if (status_.state != BehaviorState::kRunning) {
    std::fill(out.begin(), out.end(), WheelCommand{});
    return out;
  }
  if (task_.time_limit > 0 && time - start_ >= task_.time_limit) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "time limit %.1f s reached: no intruder (%d of %zu watching)",
                  task_.time_limit, Watching(), agents_.size());
    status_ = {BehaviorState::kFailed, "timeout", buf};
    std::fill(out.begin(), out.end(), WheelCommand{});
    return out;
  }
  static const char* kNames[] = {"go", "face", "settle", "watch", "idle"};
  status_.phase = agents_.empty() ? "idle" : kNames[static_cast<int>(agents_[0].phase)];
  return out;
}

}  // namespace coalesce::behaviors
