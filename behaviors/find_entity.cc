#include "behaviors/find_entity.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace coalesce::behaviors {
namespace {

constexpr double kFacingTolerance = 0.1;  // rad
constexpr double kWaypointReached = 0.5;  // m
constexpr double kNoProgressTime = 5.0;   // s
constexpr double kScanTurnRate = 1.0;     // rad/s
constexpr double kForgetTarget = 2.0;     // s out of sight before searching again

std::string Format(const char* fmt, double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, value);
  return buf;
}

}  // namespace

const std::vector<NumberParam>& FindEntityParams() {
  constexpr double kTiny = 1e-9, kInf = std::numeric_limits<double>::infinity();
  static const std::vector<NumberParam> params = {
      {.name = "target_fiducial", .default_value = -1, .min = -1, .max = kInf,
       .help = "the fiducial id the target's body carries, -1: any fiducial not a member's"},
      {.name = "lane_spacing", .default_value = 0, .min = 0, .max = kInf,
       .help = "between sweep lanes or spiral rings, 0: from the fiducial range", .unit = "m"},
      {.name = "speed", .default_value = 0.4, .min = kTiny, .max = kInf, .help = "cruise speed",
       .unit = "m/s"},
  };
  return params;
}

void FindEntityBehavior::Start(double time, const TaskSpec& task, const std::vector<Member>& members) {
  task_ = task;
  start_time_ = time;
  target_fiducial_ = static_cast<int>(TaskNumber(task, FindEntityParams(), "target_fiducial"));
  lane_spacing_ = TaskNumber(task, FindEntityParams(), "lane_spacing");
  speed_ = TaskNumber(task, FindEntityParams(), "speed");
  members_.clear();
  member_fiducials_.clear();
  finder_ = -1;
  last_seen_ = -1e18;
  status_ = {};
  status_.phase = "start";
  for (size_t i = 0; i < members.size(); ++i) {
    MemberState m;
    m.member = members[i];
    m.limits = LimitsOf(members[i].type, speed_);
    if (members[i].type != nullptr) {
      for (const sim::DeviceDef& d : members[i].type->devices) {
        const sim::DeviceKind kind = sim::ParseDeviceKind(d.kind);
        if (kind == sim::DeviceKind::kGps) m.gps = true;
        if (kind == sim::DeviceKind::kFiducial)
          m.fiducial_range = d.Attr("range");
      }
    }
    member_fiducials_[members[i].fiducial_id >= 0 ? members[i].fiducial_id : members[i].robot + 1] =
        static_cast<int>(i);
    members_.push_back(m);
  }
  if (members_.empty()) {
    status_.state = BehaviorState::kFailed;
    status_.reason = "find_entity needs at least one member";
  }
}

void FindEntityBehavior::UpdatePose(MemberState& m, const sim::RobotReadings& r) {
  if (const sim::DeviceReading* od = r.FirstOf(sim::DeviceKind::kOdometry);
      od != nullptr && od->valid && od->stamp > m.odom_stamp) {
    if (m.odom_started) {
      const sim::Pose2 delta = Between(m.last_odom, od->pose.pose);
      m.est = Compose(m.est, delta);
      if (!m.scanned) m.turned += std::abs(delta.theta);
    }
    if (!m.gps) m.has_pose = true;  // start-relative frame: the origin is the start
    m.last_odom = od->pose.pose;
    m.odom_stamp = od->stamp;
    m.odom_started = true;
  }
  if (const sim::DeviceReading* gps = r.FirstOf(sim::DeviceKind::kGps);
      gps != nullptr && gps->valid && gps->stamp > m.gps_stamp) {
    const sim::Pose2& g = gps->pose.pose;
    if (m.has_pose) {
      // Light complementary filter against the gps noise.
      m.est = {m.est.x + 0.4 * (g.x - m.est.x), m.est.y + 0.4 * (g.y - m.est.y),
               sim::WrapAngle(m.est.theta + 0.4 * sim::WrapAngle(g.theta - m.est.theta))};
    } else {
      m.est = g;
    }
    m.has_pose = true;
    m.gps_stamp = gps->stamp;
  }
}

void FindEntityBehavior::PlanSweep(MemberState& m) {
  const bool lawn_mower = m.gps && task_.numbers.count("arena_width") > 0 &&
                          task_.numbers.count("arena_height") > 0;
  const double spacing = lane_spacing_ > 0 ? lane_spacing_
                         : lawn_mower      ? 1.6 * m.fiducial_range
                                           : std::min(3.0, 0.75 * m.fiducial_range);
  m.waypoints.clear();
  auto w = task_.numbers.find("arena_width");
  auto h = task_.numbers.find("arena_height");
  if (lawn_mower) {
    // Lawn-mower: lanes along x, one spacing apart, starting with the lane
    // nearest the member and heading first for the far end.
    // The fiducial sees to both sides of a lane, so lanes are two sensing
    // widths apart: the first half a spacing in from the edge.
    const double margin = m.limits.radius + 0.5;
    const double x0 = margin, x1 = w->second - margin;
    std::vector<double> lanes;
    for (double y = 0.5 * spacing; y < h->second + 0.5 * spacing - 1e-9; y += spacing)
      lanes.push_back(std::clamp(y, std::min(margin, 0.5 * h->second),
                                 std::max(h->second - margin, 0.5 * h->second)));
    if (m.est.y > 0.5 * h->second) std::reverse(lanes.begin(), lanes.end());
    bool east = std::abs(m.est.x - x0) < std::abs(m.est.x - x1);
    for (double y : lanes) {
      m.waypoints.push_back({east ? x0 : x1, y});
      m.waypoints.push_back({east ? x1 : x0, y});
      east = !east;
    }
    // The first corner may lie behind the member; start on the lane itself.
    m.waypoints.erase(m.waypoints.begin());
  } else {
    // Square spiral out from the start: legs of 1, 1, 2, 2, 3, 3, ... spacings,
    // turning left, in the frame of the start pose.
    sim::Vec2 p{m.est.x, m.est.y};
    double heading = m.est.theta;
    for (int leg = 0; leg < 12; ++leg) {
      const double length = spacing * static_cast<double>(leg / 2 + 1);
      p = p + length * sim::Vec2{std::cos(heading), std::sin(heading)};
      m.waypoints.push_back(p);
      heading += M_PI / 2;
    }
  }
  m.next = 0;
  m.best_distance = 1e18;
}

const sim::FiducialDetection* FindEntityBehavior::SeeTarget(const sim::RobotReadings& r,
                                                             double* bearing_body) const {
  for (const sim::DeviceReading* fid : r.AllOf(sim::DeviceKind::kFiducial)) {
    if (!fid->valid) continue;
    for (const sim::FiducialDetection& det : fid->fiducial.detections) {
      const bool match = target_fiducial_ >= 0 ? det.fiducial_id == target_fiducial_
                                               : member_fiducials_.count(det.fiducial_id) == 0;
      if (!match) continue;
      const double mount = fid->def != nullptr ? fid->def->mount.theta : 0.0;
      *bearing_body = sim::WrapAngle(mount + det.bearing);
      return &det;
    }
  }
  return nullptr;
}

WheelCommand FindEntityBehavior::Search(double time, MemberState& m, const sim::RobotReadings& r) {
  const MotionLimits& lim = m.limits;
  if (const sim::DeviceReading* bumper = r.FirstOf(sim::DeviceKind::kBumper);
      bumper != nullptr && bumper->valid && bumper->bumper.contact && bumper->bumper.front &&
      time >= m.backing_until) {
    m.backing_until = time + 0.5;
    m.turn_sign = bumper->bumper.left ? -1 : 1;
  }
  if (time < m.backing_until) {
    m.phase = "back off";
    return Wheels(-0.25, 0.8 * m.turn_sign, lim);
  }
  if (!m.scanned) {
    // One turn on the spot: the fiducial sees half the circle at a time.
    if (m.scan_started < 0) m.scan_started = time;
    const bool by_odometry = m.odom_started;
    const bool done = by_odometry ? m.turned >= 2 * M_PI - 0.3
                                  : time - m.scan_started >= 2 * M_PI / kScanTurnRate;
    if (!done) {
      m.phase = "scan";
      return Wheels(0, kScanTurnRate, lim);
    }
    m.scanned = true;
  }
  if (!m.has_pose) {
    m.phase = "no pose";
    return {};
  }
  if (m.waypoints.empty()) PlanSweep(m);
  if (m.next >= m.waypoints.size()) PlanSweep(m);  // swept it all: once more
  const sim::Vec2 wp = m.waypoints[m.next];
  const sim::Vec2 rel = sim::ToBody(m.est, wp);
  const double distance = sim::Norm(rel);
  if (distance < m.best_distance - 0.2) {
    m.best_distance = distance;
    m.progress_time = time;
  }
  if (distance < kWaypointReached || time - m.progress_time > kNoProgressTime) {
    ++m.next;
    m.best_distance = 1e18;
    m.progress_time = time;
    m.phase = "sweep";
    return {};
  }
  m.phase = "sweep";
  const ObstacleScan scan = CollectObstacles(r);
  const SteerChoice choice =
      ChooseSector(scan, std::atan2(rel.y, rel.x), lim, m.previous_direction);
  m.previous_direction = choice.direction;
  return SteerCommand(choice, distance + 1.0, lim);
}

std::vector<WheelCommand> FindEntityBehavior::Step(
    double time, const std::vector<const sim::RobotReadings*>& readings, Channel& channel) {
  (void)channel;
  const int n = static_cast<int>(members_.size());
  std::vector<WheelCommand> commands(n);
  if (status_.state == BehaviorState::kFailed) return commands;
  if (static_cast<int>(readings.size()) != n) {
    status_.state = BehaviorState::kFailed;
    status_.reason = "find_entity got readings for a different number of members";
    return commands;
  }
  for (int i = 0; i < n; ++i) UpdatePose(members_[i], *readings[i]);
  // The first member (in order) that sees the target becomes the finder;
  // a finder keeps the role while the target stays in sight.
  double bearing = 0;
  const sim::FiducialDetection* seen = nullptr;
  if (finder_ >= 0) seen = SeeTarget(*readings[finder_], &bearing);
  if (seen == nullptr) {
    for (int i = 0; i < n && seen == nullptr; ++i) {
      seen = SeeTarget(*readings[i], &bearing);
      if (seen != nullptr) finder_ = i;
    }
  }
  if (seen != nullptr) last_seen_ = time;
  if (finder_ >= 0 && time - last_seen_ > kForgetTarget && status_.state != BehaviorState::kDone)
    finder_ = -1;  // lost it before facing it: search on

  std::string phase;
  for (int i = 0; i < n; ++i) {
    MemberState& m = members_[i];
    if (finder_ >= 0) {
      if (i == finder_ && seen != nullptr) {
        m.phase = "face";
        // Turn toward it on the spot, gently enough not to overshoot.
        commands[i] = std::abs(bearing) < 0.5 * kFacingTolerance
                          ? WheelCommand{}
                          : Wheels(0, std::clamp(2.0 * bearing, -1.2, 1.2), m.limits);
        if (std::abs(bearing) < kFacingTolerance && status_.state == BehaviorState::kRunning) {
          status_.state = BehaviorState::kDone;
          status_.reason = m.member.id + " sees " +
                           (task_.target.empty() ? std::string("the target") : task_.target) +
                           " at " + Format("%.2f", seen->range) + " m and faces it";
        }
      } else {
        m.phase = i == finder_ ? "hold" : "stop";
      }
    } else if (status_.state == BehaviorState::kRunning) {
      commands[i] = Search(time, m, *readings[i]);
    }
    phase += (phase.empty() ? "" : " ") + m.member.id + ":" + m.phase;
  }
  status_.phase = phase;
  if (status_.state == BehaviorState::kRunning && task_.time_limit > 0 &&
      time - start_time_ >= task_.time_limit) {
    status_.state = BehaviorState::kFailed;
    status_.reason = "time limit " + Format("%.1f", task_.time_limit) + " s passed without seeing " +
                     (task_.target.empty() ? std::string("the target") : task_.target);
    return std::vector<WheelCommand>(n);
  }
  return commands;
}

}  // namespace coalesce::behaviors
