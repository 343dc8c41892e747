#include "behaviors/navigate.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>

#include "allocation/task_views.h"

namespace coalesce::behaviors {
namespace {

// Blend weight of a gps fix against the dead-reckoned prediction: a light
// complementary filter that smooths gps noise. Its estimate's variance in
// steady state is kGpsBlend / (2 - kGpsBlend) of the gps's (an exponential
// smoother over white noise), the covariance a gps member broadcasts.
constexpr double kGpsBlend = 0.4;
constexpr double kGpsVarianceFactor = kGpsBlend / (2.0 - kGpsBlend);
// A localizer's pose older than this [s] is not used for a fix.
constexpr double kMaxPoseAge = 0.5;
// A pose whose own last fix is older than this [s] is too stale to localize
// through (unless the poster has arrived and stands still).
constexpr double kMaxFixAge = 1.0;
// Without a fix for this long [s] a follower turns to reacquire its localizer.
constexpr double kReacquireAfter = 0.6;
// A tracker's report older than this [s] means it has lost its localizer.
constexpr double kTrackFresh = 0.6;
// Angular margin [rad] inside the fiducial's half field of view that the
// localizer must stay within; beyond kTurnMargin the follower turns first.
constexpr double kViewMargin = 25.0 * M_PI / 180.0;
constexpr double kTurnMargin = 12.0 * M_PI / 180.0;
// Spacing [m] of the points kept of a localizer's path, how many are kept,
// and how near [m] a follower must come to one to drop it.
constexpr double kTrailStep = 0.3;
constexpr size_t kTrailLength = 60;
constexpr double kTrailReached = 0.45;
// Distance [m] to the goal within which a follower drives straight there.
constexpr double kFinalApproach = 0.8;
// Seconds of pursuit without closing in by 0.2 m before following the path.
constexpr double kReacquireHeadway = 3.0;
// Global plan: how far ahead along the path [m] a member steers (far enough
// to cut the grid's staircase, near enough not to cut a wall's corner), the
// progress along it [m] that counts as getting nearer, and the extra cost
// [m] of a cell next to a robot or object the member saw blocking it when
// it replanned (a detour up to that much longer is taken instead).
constexpr double kPlanLookahead = 1.2;
constexpr double kPlanProgress = 0.25;
constexpr double kBlockedCost = 4.0;
// Scan points within this range [m] count as blocking when replanning.
constexpr double kBlockerRange = 1.2;
// The line's direction comes from the anchor's fixes within this distance
// [m] of its first one (LineOrigin).
constexpr double kLineOriginRadius = 0.3;

sim::Pose2 Blend(const sim::Pose2& prior, const sim::Pose2& fix, double alpha) {
  return {prior.x + alpha * (fix.x - prior.x), prior.y + alpha * (fix.y - prior.y),
          sim::WrapAngle(prior.theta + alpha * sim::WrapAngle(fix.theta - prior.theta))};
}

// Moves a pose forward by dt [s] at forward speed v and turn rate w, along
// the midpoint-heading chord of the arc.
sim::Pose2 Extrapolate(const sim::Pose2& p, double v, double w, double dt) {
  const double mid = p.theta + 0.5 * w * dt;
  return {p.x + v * dt * std::cos(mid), p.y + v * dt * std::sin(mid),
          sim::WrapAngle(p.theta + w * dt)};
}

double Distance(const sim::Pose2& p, sim::Vec2 q) { return std::hypot(q.x - p.x, q.y - p.y); }

// Whether the static map leaves the straight way a-b open, not counting the
// last kEndSlack m at either end: a goal or a robot right next to an arena
// wall has that wall in its own cell, which hides nothing.
constexpr double kEndSlack = 0.3;
bool ClearView(const GridMap& map, sim::Vec2 a, sim::Vec2 b) {
  const double len = sim::Norm(b - a);
  if (len <= 2 * kEndSlack) return true;
  const sim::Vec2 u = (1.0 / len) * (b - a);
  return map.LineOfSight(a + kEndSlack * u, b - kEndSlack * u);
}

std::string Format(const char* fmt, double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, value);
  return buf;
}

// A device attribute, or `fallback` for a definition built in code without
// its defaults resolved.
double AttrOr(const sim::DeviceDef& d, const char* key, double fallback) {
  const auto it = d.attributes.find(key);
  return it == d.attributes.end() ? fallback : it->second;
}

// The localization filter's noise from the member's own devices
// (worlds/README.md's attributes): the first odometry and fiducial device.
LocalizationFilter FilterFor(const sim::RobotTypeDef* type) {
  OdometryNoise odometry;
  FiducialNoise fiducial;
  bool have_odometry = false, have_fiducial = false;
  for (const sim::DeviceDef& d : type != nullptr ? type->devices : std::vector<sim::DeviceDef>{}) {
    const sim::DeviceKind kind = sim::ParseDeviceKind(d.kind);
    if (kind == sim::DeviceKind::kOdometry && !have_odometry) {
      odometry = {AttrOr(d, "noise_v", odometry.v), AttrOr(d, "noise_w", odometry.w)};
      have_odometry = true;
    } else if (kind == sim::DeviceKind::kFiducial && !have_fiducial) {
      fiducial = {AttrOr(d, "noise_range", fiducial.range), AttrOr(d, "noise_bearing", fiducial.bearing),
                  AttrOr(d, "noise_heading", fiducial.heading)};
      have_fiducial = true;
    }
  }
  return LocalizationFilter(odometry, fiducial);
}

// What a gps member broadcasts as its estimate's covariance: the blend's
// steady state over the gps's noise (noise_xy, noise_theta).
Matrix3 GpsCovariance(const sim::RobotTypeDef* type) {
  double xy = 0.05, theta = 0.02;
  for (const sim::DeviceDef& d : type != nullptr ? type->devices : std::vector<sim::DeviceDef>{}) {
    if (sim::ParseDeviceKind(d.kind) != sim::DeviceKind::kGps) continue;
    xy = AttrOr(d, "noise_xy", xy);
    theta = AttrOr(d, "noise_theta", theta);
    break;
  }
  return kGpsVarianceFactor * Vector3(xy * xy, xy * xy, theta * theta).asDiagonal().toDenseMatrix();
}

// The covariance of a teammate's pose moved forward by dt [s] at (v, w): its
// broadcast covariance grown as the filter's prediction would (P2-P3), the
// teammate's odometry noise taken as the observer's own.
Matrix3 ExtrapolatedCovariance(const sim::Pose2& pose, const Matrix3& covariance, double v, double w,
                               double dt, const OdometryNoise& noise) {
  if (!(dt > 0)) return covariance;
  LocalizationFilter f(noise, FiducialNoise{});
  f.Reset(pose, covariance);
  f.Predict({v * dt, 0, w * dt}, dt);
  return f.Covariance();
}

}  // namespace

const std::vector<NumberParam>& NavigateParams() {
  constexpr double kTiny = 1e-9, kInf = std::numeric_limits<double>::infinity();
  static const std::vector<NumberParam> params = {
      {.name = "lost_timeout", .default_value = 10, .min = kTiny, .max = kInf,
       .help = "a follower may go this long without its first fix", .unit = "s"},
      {.name = "lost_trace", .default_value = 0.0625, .min = kTiny, .max = kInf,
       .help = "a follower whose position covariance trace grew this much since its last fix is lost",
       .unit = "m^2"},
      {.name = "spacing", .default_value = 1.2, .min = kTiny, .max = kInf,
       .help = "between line slots behind the goal (the judge measures the slots with it)", .unit = "m"},
      {.name = "speed", .default_value = 0.5, .min = kTiny, .max = kInf, .help = "cruise speed",
       .unit = "m/s"},
      {.name = "replan_after", .default_value = 3, .min = kTiny, .max = kInf,
       .help = "without getting 0.25 m nearer the goal before replanning around what is seen",
       .unit = "s"},
  };
  return params;
}

void NavigateBehavior::Start(double time, const TaskSpec& task, const std::vector<Member>& members) {
  task_ = task;
  start_time_ = time;
  lost_timeout_ = TaskNumber(task, NavigateParams(), "lost_timeout");
  lost_trace_ = TaskNumber(task, NavigateParams(), "lost_trace");
  spacing_ = TaskNumber(task, NavigateParams(), "spacing");
  speed_ = TaskNumber(task, NavigateParams(), "speed");
  replan_after_ = TaskNumber(task, NavigateParams(), "replan_after");
  members_.clear();
  line_anchor_ = -1;
  line_fixed_ = false;
  line_stamp_ = -1;
  line_first_ = line_sum_ = {};
  line_samples_ = 0;
  member_of_fiducial_.clear();
  member_of_robot_.clear();
  status_ = {};
  status_.phase = "start";
  for (size_t i = 0; i < members.size(); ++i) {
    MemberState m;
    m.member = members[i];
    m.fiducial_id = members[i].fiducial_id >= 0 ? members[i].fiducial_id : members[i].robot + 1;
    m.limits = LimitsOf(members[i].type, speed_);
    m.filter = FilterFor(members[i].type);
    m.gps_covariance = GpsCovariance(members[i].type);
    if (members[i].type != nullptr) {
      for (const sim::DeviceDef& d : members[i].type->devices) {
        if (sim::ParseDeviceKind(d.kind) == sim::DeviceKind::kGps) m.gps = true;
      }
    }
    // A member bound to no role (one a method added for its own measure)
    // stands where it is: it neither drives nor needs to localize.
    m.spare = members[i].role == allocation::kSpareRole;
    member_of_fiducial_[m.fiducial_id] = static_cast<int>(i);
    member_of_robot_[m.member.robot] = static_cast<int>(i);
    members_.push_back(m);
  }
  if (members_.empty()) {
    status_.state = BehaviorState::kFailed;
    status_.reason = "navigate needs at least one member";
  } else if (!task.goal.has_value() && task.posts.size() < members_.size()) {
    status_.state = BehaviorState::kFailed;
    status_.reason = "navigate needs a goal or one post per member";
  }
}

bool NavigateBehavior::PoseEstimate(int member, sim::Pose2* pose, double* stamp) const {
  if (member < 0 || member >= static_cast<int>(members_.size()) || !members_[member].has_pose)
    return false;
  *pose = members_[member].est;
  if (stamp != nullptr) *stamp = members_[member].estimate_time;
  return true;
}

bool NavigateBehavior::Filtered(int member, Matrix3* covariance) const {
  if (member < 0 || member >= static_cast<int>(members_.size())) return false;
  const MemberState& m = members_[member];
  if (!m.has_pose || m.leader_now || !m.filter.Initialized()) return false;
  if (covariance != nullptr) *covariance = m.filter.Covariance();
  return true;
}

int NavigateBehavior::Localizer(int member) const {
  if (member < 0 || member >= static_cast<int>(members_.size())) return -1;
  return members_[member].localizer;
}

int NavigateBehavior::Plans(int member) const {
  if (member < 0 || member >= static_cast<int>(members_.size())) return 0;
  return members_[member].plans;
}

void NavigateBehavior::Replan(double time, MemberState& m, const ObstacleScan* scan) {
  const GridMap& map = *task_.map;
  // What the range sensors see that the static map does not explain (a
  // robot, a box, a dead teammate) is kept clear of unless there is no
  // other way; a hit on a wall or obstacle is not a blocker.
  std::vector<char> avoid(map.Cells(), 0);
  bool any = false;
  if (scan != nullptr) {
    const int nx = map.Width(), ny = map.Height();
    const int reach = static_cast<int>(std::ceil((m.limits.radius + 0.2) / map.CellSize()));
    for (const sim::Vec2& body : scan->points) {
      if (sim::Norm(body) > kBlockerRange) continue;
      const sim::Vec2 p = sim::ToWorld(m.est, body);
      const int c = map.CellOf(p);
      bool static_hit = false;
      for (int dy = -1; dy <= 1 && !static_hit; ++dy) {
        for (int dx = -1; dx <= 1 && !static_hit; ++dx) {
          const int x = c % nx + dx, y = c / nx + dy;
          static_hit = x >= 0 && y >= 0 && x < nx && y < ny && map.Solid(y * nx + x);
        }
      }
      if (static_hit) continue;
      for (int dy = -reach; dy <= reach; ++dy) {
        for (int dx = -reach; dx <= reach; ++dx) {
          const int x = c % nx + dx, y = c / nx + dy;
          if (x < 0 || y < 0 || x >= nx || y >= ny) continue;
          if (sim::Norm(map.Center(y * nx + x) - p) > m.limits.radius + 0.2) continue;
          avoid[y * nx + x] = 1;
          any = true;
        }
      }
    }
  }
  m.plan = std::make_shared<const DistanceField>(map, m.goal, any ? &avoid : nullptr, kBlockedCost);
  ++m.plans;
  const int here = map.NearestFree(map.CellOf({m.est.x, m.est.y}));
  m.plan_best = here >= 0 ? m.plan->Distance(here) : 0;
  m.plan_progress_time = time;
}

sim::Vec2 NavigateBehavior::PlannedTarget(double time, MemberState& m, const ObstacleScan& scan) {
  const sim::Vec2 at{m.est.x, m.est.y};
  // With the goal in plain sight past the static map the local planner alone
  // drives there (what it always did in an open arena).
  if (task_.map == nullptr || ClearView(*task_.map, at, m.goal)) return m.goal;
  const GridMap& map = *task_.map;
  if (m.plan == nullptr) Replan(time, m, nullptr);
  int here = map.NearestFree(map.CellOf(at));
  if (here < 0 || !m.plan->Reachable(here)) return m.goal;
  const double along = m.plan->Distance(here);
  if (along < m.plan_best - kPlanProgress) {
    m.plan_best = along;
    m.plan_progress_time = time;
  } else if (time - m.plan_progress_time > replan_after_) {
    // No headway along the plan: something the map does not know is in the
    // way; plan around what the sensors see now.
    Replan(time, m, &scan);
    if (!m.plan->Reachable(here)) return m.goal;
  }
  // The field is rooted at the goal: the path read back from here runs goal
  // first; the member wants it from its own end.
  std::vector<sim::Vec2> path = m.plan->PathTo(here);
  std::reverse(path.begin(), path.end());
  path.push_back(m.goal);
  return Lookahead(map, path, at, kPlanLookahead);
}

void NavigateBehavior::UpdateOdometry(MemberState& m, const sim::RobotReadings& r) {
  const sim::DeviceReading* od = r.FirstOf(sim::DeviceKind::kOdometry);
  if (od == nullptr || !od->valid || od->stamp <= m.odom_stamp) return;
  // Only the odometry's increments are used: its absolute value is a drifting
  // integral the member could not know without a fix.
  if (m.odom_started) {
    const sim::Pose2 delta = Between(m.last_odom, od->pose.pose);
    const double dt = od->stamp - m.odom_stamp;
    if (dt > 0) {
      m.v = (delta.x >= 0 ? 1 : -1) * std::hypot(delta.x, delta.y) / dt;
      m.w = delta.theta / dt;
    }
    if (m.has_pose) {
      if (m.filter.Initialized()) {
        m.filter.Predict(delta, dt);  // P1-P3
        m.est = m.filter.Pose();
      } else {
        m.est = Compose(m.est, delta);
      }
      m.estimate_time = od->stamp;
      m.updated = true;
    }
  }
  m.last_odom = od->pose.pose;
  m.odom_stamp = od->stamp;
  m.odom_started = true;
}

void NavigateBehavior::UpdateGps(MemberState& m, const sim::RobotReadings& r) {
  const sim::DeviceReading* gps = r.FirstOf(sim::DeviceKind::kGps);
  if (gps == nullptr || !gps->valid || gps->stamp <= m.gps_stamp) return;
  m.gps_stamp = gps->stamp;
  m.gps_fix = {gps->pose.pose.x, gps->pose.pose.y};
  m.est = m.has_pose ? Blend(m.est, gps->pose.pose, kGpsBlend) : gps->pose.pose;
  m.has_pose = true;
  m.estimate_time = gps->stamp;
  m.fix_time = gps->stamp;
  m.depth = 0;
  m.localizer = -1;
  m.updated = true;
  m.filter.Clear();  // gps leads; the filter starts again if it dies
}

NavigateBehavior::PoseMessage NavigateBehavior::LatestPose(const Channel& channel, int robot,
                                                           int from) const {
  PoseMessage p;
  // The newest pose of `from` that reached `robot` (a malformed one is none).
  if (const Message* it = channel.Latest(robot, "pose", from); it != nullptr && it->values.size() >= 9) {
    p.ok = true;
    p.time = it->time;
    p.pose = {it->values[0], it->values[1], it->values[2]};
    p.v = it->values[3];
    p.w = it->values[4];
    p.depth = static_cast<int>(it->values[5]);
    p.fix_time = it->values[6];
    p.arrived = it->values[7] != 0;
    p.estimate_time = it->values[8];
    if (it->values.size() >= 15) {
      const std::vector<double>& c = it->values;
      p.covariance << c[9], c[10], c[11], c[10], c[12], c[13], c[11], c[13], c[14];
    }
  }
  return p;
}

NavigateBehavior::FixResult NavigateBehavior::TryFiducialFix(double time, int i,
                                                             const sim::RobotReadings& r,
                                                             Channel& channel, bool final_pass) {
  MemberState& m = members_[i];
  const sim::DeviceReading* fid = r.FirstOf(sim::DeviceKind::kFiducial);
  if (fid == nullptr || !fid->valid) return FixResult::kNone;
  if (m.localizer >= 0) {
    const PoseMessage p = LatestPose(channel, m.member.robot, members_[m.localizer].member.robot);
    if (p.ok) {
      m.localizer_pose = p;
      const sim::Vec2 at{p.pose.x, p.pose.y};
      if (m.trail.empty() || sim::Norm(at - m.trail.back()) >= kTrailStep) m.trail.push_back(at);
      if (m.trail.size() > kTrailLength) m.trail.pop_front();
    }
  }
  // Among the teammates seen whose pose is fresh, localize through the one
  // nearest a gps member (fewest hops, least accumulated error), keeping the
  // current localizer on a tie, then the best information quality.
  int best = -1;
  const sim::FiducialDetection* best_detection = nullptr;
  PoseMessage best_pose;
  const int n = static_cast<int>(members_.size());
  for (const sim::FiducialDetection& det : fid->fiducial.detections) {
    auto it = member_of_fiducial_.find(det.fiducial_id);
    if (it == member_of_fiducial_.end() || it->second == i) continue;
    const PoseMessage p = LatestPose(channel, m.member.robot, members_[it->second].member.robot);
    // A depth of n or more can only come from a cycle of followers.
    if (!p.ok || time - p.time > kMaxPoseAge || p.depth >= n) continue;
    if (!p.arrived && p.time - p.fix_time > kMaxFixAge) continue;
    bool better = best < 0;
    if (!better) {
      if (p.depth != best_pose.depth) {
        better = p.depth < best_pose.depth;
      } else if ((it->second == m.localizer) != (best == m.localizer)) {
        better = it->second == m.localizer;
      } else {
        better = det.quality > best_detection->quality;
      }
    }
    if (better) {
      best = it->second;
      best_detection = &det;
      best_pose = p;
    }
  }
  if (best < 0) return FixResult::kNone;
  // A teammate that will post a fresher pose later in this step is waited
  // for, so a chain resolves front to back within one step.
  if (!final_pass && members_[best].fid_pending && best_pose.time < time) return FixResult::kDefer;
  const sim::Pose2 mount = fid->def != nullptr ? fid->def->mount : sim::Pose2{};
  FilterFix(m, *best_detection, mount, best_pose, fid->stamp);
  if (m.localizer != best) m.trail.clear();
  m.has_pose = true;
  m.estimate_time = fid->stamp;
  m.fix_time = fid->stamp;
  m.depth = best_pose.depth + 1;
  m.localizer = best;
  m.localizer_pose = best_pose;
  m.updated = true;
  if (fid->def != nullptr) {
    m.range_limit = fid->def->Attr("range");
    m.half_fov = 0.5 * fid->def->Attr("fov") * M_PI / 180.0;
  }
  const double bearing_body = sim::WrapAngle(mount.theta + best_detection->bearing);
  Message track;
  track.from = m.member.robot;
  track.time = time;
  track.topic = "track";
  track.values = {static_cast<double>(members_[best].member.robot), best_detection->range,
                  bearing_body, m.range_limit, m.half_fov, m.arrived ? 1.0 : 0.0};
  channel.Post(track);
  return FixResult::kFixed;
}

// One fiducial detection of a teammate into the member's filter: the
// teammate's broadcast pose and covariance moved forward to the detection's
// stamp, then U1-U5 (or the first fix).
void NavigateBehavior::FilterFix(MemberState& m, const sim::FiducialDetection& detection,
                                 const sim::Pose2& mount, const PoseMessage& seen_pose, double stamp) {
  const double v = seen_pose.arrived ? 0 : seen_pose.v, w = seen_pose.arrived ? 0 : seen_pose.w;
  const double dt = stamp - seen_pose.estimate_time;
  const sim::Pose2 seen = Extrapolate(seen_pose.pose, v, w, dt);
  const Matrix3 seen_covariance =
      ExtrapolatedCovariance(seen_pose.pose, seen_pose.covariance, v, w, dt, m.filter.Odometry());
  // A member that had a pose (its gps just died) carries it into the filter
  // with the covariance it broadcast; one without starts from the detection.
  // The odometry prediction may lag the fiducial stamp slightly: the
  // filter's slip terms absorb it.
  if (!m.filter.Initialized() && m.has_pose) m.filter.Reset(m.est, m.gps_covariance);
  if (m.filter.Initialized()) {
    m.filter.Update(detection, mount, seen, seen_covariance);
  } else {
    m.filter.Initialize(detection, mount, seen, seen_covariance);
  }
  m.est = m.filter.Pose();
  m.fix_trace = m.filter.PositionTrace();
}

void NavigateBehavior::PostPose(double time, MemberState& m, Channel& channel) {
  if (!m.has_pose || m.posted) return;
  Message msg;
  msg.from = m.member.robot;
  msg.time = time;
  msg.topic = "pose";
  const Matrix3& c = m.filter.Initialized() ? m.filter.Covariance() : m.gps_covariance;
  msg.values = {m.est.x, m.est.y, m.est.theta, m.arrived ? 0.0 : m.v, m.arrived ? 0.0 : m.w,
                static_cast<double>(m.depth), m.fix_time, m.arrived ? 1.0 : 0.0, m.estimate_time,
                c(0, 0), c(0, 1), c(0, 2), c(1, 1), c(1, 2), c(2, 2)};
  channel.Post(msg);
  m.posted = true;
}

void NavigateBehavior::ReadTracks(double time, MemberState& m, Channel& channel) {
  // Only what arrived since the last read, oldest first: of several reports
  // from one tracker the last posted wins.
  for (const Message& msg : channel.ReceivedSince(m.member.robot, &m.inbox_cursor)) {
    const Message* it = &msg;
    if (time - it->time > lost_timeout_) continue;
    if (it->topic != "track" || it->values.size() < 6 ||
        static_cast<int>(it->values[0]) != m.member.robot)
      continue;
    Tracker& t = m.trackers[it->from];
    if (it->time < t.time) continue;
    t.time = it->time;
    t.range = it->values[1];
    t.bearing = it->values[2];
    t.range_limit = it->values[3];
    t.half_fov = it->values[4];
    t.arrived = it->values[5] != 0;
  }
}

void NavigateBehavior::AssignGoals() {
  const size_t n = members_.size();
  if (task_.posts.size() >= n) {
    for (size_t i = 0; i < n; ++i) {
      members_[i].goal = task_.posts[i];
      members_[i].goal_set = true;
    }
    return;
  }
  if (line_fixed_ || !task_.goal.has_value()) return;
  if (line_anchor_ < 0) {
    // The first member that knows where it is, preferring one with gps.
    for (size_t i = 0; i < n; ++i) {
      const MemberState& m = members_[i];
      if (m.has_pose && (line_anchor_ < 0 || (m.gps && !members_[line_anchor_].gps))) {
        line_anchor_ = static_cast<int>(i);
      }
    }
    if (line_anchor_ < 0) return;
  }
  sim::Vec2 origin;
  if (!LineOrigin(&origin)) return;
  const sim::Vec2 goal = *task_.goal;
  sim::Vec2 back = origin - goal;
  const double len = sim::Norm(back);
  back = len > 1e-6 ? (1.0 / len) * back : sim::Vec2{-1, 0};
  for (size_t i = 0; i < n; ++i) {
    members_[i].goal = goal + (spacing_ * static_cast<double>(i)) * back;
    members_[i].goal_set = true;
  }
}

bool NavigateBehavior::LineOrigin(sim::Vec2* origin) {
  // Slots run back from the goal toward where the anchor started. One fix
  // of it (gps: 5 cm per axis) 4 m from the goal turned the line of the
  // Fig. 4 scenarios by 0.7 degrees, 0.2 m at the ninth slot 18 m back; the
  // mean of its fixes while it is still near its first one is steadier.
  const MemberState& a = members_[line_anchor_];
  const bool by_gps = a.leader_now && a.gps_stamp >= 0;
  const double stamp = by_gps ? a.gps_stamp : a.estimate_time;
  if (stamp <= line_stamp_) return false;
  line_stamp_ = stamp;
  const sim::Vec2 p = by_gps ? a.gps_fix : sim::Vec2{a.est.x, a.est.y};
  if (line_samples_ == 0) line_first_ = p;
  if (sim::Norm(p - line_first_) > kLineOriginRadius) {
    line_fixed_ = true;
    return false;
  }
  line_sum_ = line_sum_ + p;
  ++line_samples_;
  *origin = (1.0 / line_samples_) * line_sum_;
  return true;
}

bool NavigateBehavior::MustWait(double time, const MemberState& m) const {
  for (const auto& [robot, t] : m.trackers) {
    if (t.arrived) continue;
    const double age = time - t.time;
    if (age > lost_timeout_) continue;
    // A tracker that lost sight of this member: hold still so it can find it.
    if (age > kTrackFresh) return true;
    // A tracker falling behind, or turning to keep this member in view.
    if (t.range > 0.65 * t.range_limit || std::abs(t.bearing) > t.half_fov - kViewMargin)
      return true;
  }
  return false;
}

WheelCommand NavigateBehavior::Command(double time, MemberState& m, const sim::RobotReadings& r) {
  const MotionLimits& lim = m.limits;
  const std::string previous_phase = m.phase;
  if (const sim::DeviceReading* bumper = r.FirstOf(sim::DeviceKind::kBumper);
      bumper != nullptr && bumper->valid && bumper->bumper.contact && time >= m.backing_until &&
      bumper->bumper.front) {
    m.backing_until = time + 0.5;
    m.turn_sign = bumper->bumper.left ? -1 : 1;
  }
  if (time < m.backing_until) {
    m.phase = "back off";
    return Wheels(-0.25, 0.8 * m.turn_sign, lim);
  }
  if (!m.has_pose) {
    // Never localized: turn on the spot so the fiducial sweeps for a teammate.
    m.phase = "search localizer";
    return m.leader_now ? WheelCommand{} : Wheels(0, 0.6, lim);
  }
  if (!m.goal_set) {
    m.phase = "wait for goal";
    return {};
  }
  const double to_goal = Distance(m.est, m.goal);
  const double arrive = 0.5 * task_.goal_radius;
  if (m.arrived && to_goal > task_.goal_radius) m.arrived = false;
  if (!m.arrived && to_goal < arrive) m.arrived = true;
  if (m.arrived) {
    m.phase = "arrived";
    return {};
  }
  ObstacleScan scan = CollectObstacles(r);
  // Failed former members (TaskSpec::blocked, after a repair) stand where
  // they died, a dead leader right ahead of its follower: obstacles the
  // coalition knows of, whatever its own sensors see (a follower has none).
  for (const sim::Vec2& b : task_.blocked) {
    for (int k = 0; k < 8; ++k) {
      const sim::Vec2 rim = b + 0.25 * sim::Vec2{std::cos(k * M_PI / 4), std::sin(k * M_PI / 4)};
      scan.points.push_back(sim::ToBody(m.est, rim));
    }
  }
  sim::Vec2 target = m.goal;
  double allowed_min = -M_PI, allowed_max = M_PI;
  double stop_short = 0;
  bool toward_goal = true;  // false while chasing a localizer or its path
  m.phase = "drive";
  // The last stretch to the goal may take the localizer out of view for a
  // moment: odometry alone carries the estimate that far.
  const bool final_approach = to_goal < kFinalApproach;
  if (final_approach && !m.leader_now) m.phase = "final approach";
  if (!m.leader_now && m.localizer >= 0 && !final_approach) {
    while (!m.trail.empty() && Distance(m.est, m.trail.front()) < kTrailReached) m.trail.pop_front();
    const PoseMessage& lp = m.localizer_pose;
    const sim::Pose2 loc = Extrapolate(lp.pose, lp.arrived ? 0 : lp.v, lp.arrived ? 0 : lp.w,
                                       time - lp.estimate_time);
    const sim::Vec2 rel = sim::ToBody(m.est, {loc.x, loc.y});
    const double bearing = std::atan2(rel.y, rel.x);
    const double range = sim::Norm(rel);
    const double keep = m.half_fov - kViewMargin;
    if (time - m.fix_time > kReacquireAfter) {
      // Lost sight: face where the localizer should be, then go toward it
      // until it is seen again. When that makes no headway (a wall between
      // them), follow the localizer's own path from the point of it nearest
      // this member instead: the localizer went around whatever hides it.
      if (previous_phase != "reacquire" && previous_phase != "follow path") {
        m.reacquire_best = range;
        m.reacquire_progress_time = time;
      }
      if (range < m.reacquire_best - 0.2) {
        m.reacquire_best = range;
        m.reacquire_progress_time = time;
      }
      const bool follow_path = previous_phase == "follow path" ||
                               time - m.reacquire_progress_time > kReacquireHeadway;
      if (follow_path) {
        size_t nearest = 0;
        for (size_t k = 1; k < m.trail.size(); ++k) {
          if (Distance(m.est, m.trail[k]) < Distance(m.est, m.trail[nearest])) nearest = k;
        }
        if (previous_phase != "follow path" && !m.trail.empty())
          m.trail.erase(m.trail.begin(), m.trail.begin() + static_cast<std::ptrdiff_t>(nearest));
        while (!m.trail.empty() && Distance(m.est, m.trail.front()) < kTrailReached) m.trail.pop_front();
      }
      if (follow_path && !m.trail.empty()) {
        m.phase = "follow path";
        target = m.trail.front();
        toward_goal = false;
      } else {
        m.phase = "reacquire";
        if (std::abs(bearing) > std::max(0.2, keep - kTurnMargin)) return Wheels(0, 2.0 * bearing, lim);
        target = {loc.x, loc.y};
        stop_short = 1.0;
        toward_goal = false;
      }
    } else {
      if (std::abs(bearing) > m.half_fov - kTurnMargin) {
        m.phase = "keep in view";
        return Wheels(0, 2.0 * bearing, lim);
      }
      allowed_min = bearing - keep;
      allowed_max = bearing + keep;
      const sim::Vec2 to_goal_body = sim::ToBody(m.est, m.goal);
      const double goal_bearing = std::atan2(to_goal_body.y, to_goal_body.x);
      if (std::abs(sim::WrapAngle(goal_bearing - bearing)) > keep + kTurnMargin &&
          range <= m.range_limit - 1.0) {
        // The goal lies beyond the localizer's side of the view: going there
        // would lose it (the fiducial looks ahead only). Face it and let it
        // lead on instead of overtaking it.
        m.phase = "wait for localizer";
        return std::abs(bearing) > 0.15 ? Wheels(0, 2.0 * bearing, lim) : WheelCommand{};
      }
      if (range > m.range_limit - 1.0) {
        m.phase = "close up";
        target = {loc.x, loc.y};
        stop_short = 1.0;
        toward_goal = false;
      } else {
        m.phase = "follow";
      }
    }
  }
  if (MustWait(time, m)) {
    m.phase = "wait for follower";
    return {};
  }
  // Toward the goal itself: along the global plan when a wall hides it, the
  // speed still set by the distance left to the goal.
  double remaining = -1;
  if (toward_goal && !final_approach) {
    const sim::Vec2 planned = PlannedTarget(time, m, scan);
    if (planned.x != target.x || planned.y != target.y) {
      target = planned;
      remaining = to_goal;
    }
  }
  const sim::Vec2 rel = sim::ToBody(m.est, target);
  const double distance =
      remaining >= 0 ? remaining : std::max(0.0, sim::Norm(rel) - stop_short);
  if (stop_short > 0 && distance <= 0) return {};
  SteerChoice choice = ChooseSector(scan, std::atan2(rel.y, rel.x), lim, m.previous_direction,
                                    allowed_min, allowed_max);
  m.previous_direction = choice.direction;
  return SteerCommand(choice, distance, lim);
}

// Why a member without gps is lost, after its id; empty while it is not. A
// member that never localized is lost after lost_timeout; one with an
// estimate when the position uncertainty it gained since its last fix
// passes lost_trace (a gps member whose gps died counts from the covariance
// it broadcast).
std::string NavigateBehavior::LostReason(double time, const MemberState& m) const {
  if (!m.has_pose) {
    const double since = time - start_time_;
    if (since <= lost_timeout_) return "";
    return " has not localized through a teammate for " + Format("%.1f", since) + " s";
  }
  if (!m.filter.Initialized()) return "";
  const double gained = m.filter.PositionTrace() - m.fix_trace;
  if (gained <= lost_trace_) return "";
  return "'s position uncertainty grew by " + Format("%.4f", gained) + " m^2 (covariance trace) in " +
         Format("%.1f", time - m.fix_time) + " s without a fix, past " + Format("%.4f", lost_trace_) +
         " m^2";
}

std::vector<WheelCommand> NavigateBehavior::Step(double time,
                                                 const std::vector<const sim::RobotReadings*>& readings,
                                                 Channel& channel) {
  const int n = static_cast<int>(members_.size());
  std::vector<WheelCommand> commands(n);
  if (status_.state != BehaviorState::kRunning || static_cast<int>(readings.size()) != n) {
    if (status_.state == BehaviorState::kRunning) {
      status_.state = BehaviorState::kFailed;
      status_.reason = "navigate got readings for a different number of members";
    }
    return commands;
  }
  // Own sensors first: odometry increments, then gps fixes.
  for (int i = 0; i < n; ++i) {
    MemberState& m = members_[i];
    m.updated = m.posted = m.fid_pending = false;
    UpdateOdometry(m, *readings[i]);
    // A member leads while its gps reports; with the gps dead it falls back
    // to localizing through a teammate like any follower.
    const sim::DeviceReading* gps = m.gps ? readings[i]->FirstOf(sim::DeviceKind::kGps) : nullptr;
    m.leader_now = gps != nullptr && gps->enabled && gps->valid;
    if (m.leader_now) UpdateGps(m, *readings[i]);
    // A gps that died leaves its last estimate to the filter, with the
    // covariance the member broadcast, so its uncertainty grows from there.
    if (!m.leader_now && m.has_pose && !m.filter.Initialized()) {
      m.filter.Reset(m.est, m.gps_covariance);
      m.fix_trace = m.filter.PositionTrace();
    }
    if (m.updated && m.leader_now) PostPose(time, m, channel);
    const sim::DeviceReading* fid = readings[i]->FirstOf(sim::DeviceKind::kFiducial);
    if (!m.leader_now && fid != nullptr && fid->valid && fid->stamp > m.fid_stamp) {
      m.fid_stamp = fid->stamp;
      m.fid_pending = true;
    }
  }
  // Fiducial fixes, in passes so each follower uses its localizer's pose of
  // this very step; a final pass accepts older poses (a cycle of followers).
  for (int pass = 0; pass <= n; ++pass) {
    bool progress = false, pending = false;
    const bool final_pass = pass == n;
    for (int i = 0; i < n; ++i) {
      MemberState& m = members_[i];
      if (!m.fid_pending) continue;
      const FixResult result = TryFiducialFix(time, i, *readings[i], channel, final_pass);
      if (result == FixResult::kDefer) {
        pending = true;
        continue;
      }
      m.fid_pending = false;
      progress = true;
      if (result == FixResult::kFixed) PostPose(time, m, channel);
    }
    if (!pending) break;
    if (!progress) pass = n - 1;  // only deferrals left: go straight to the final pass
  }
  for (int i = 0; i < n; ++i) {
    MemberState& m = members_[i];
    if (m.updated) {
      PostPose(time, m, channel);  // dead-reckoned pose
      ReadTracks(time, m, channel);
    }
  }
  AssignGoals();
  int arrived = 0;
  for (int i = 0; i < n; ++i) {
    MemberState& m = members_[i];
    if (m.spare) {
      m.arrived = true;
      m.phase = "spare";
      ++arrived;
      continue;
    }
    commands[i] = Command(time, m, *readings[i]);
    if (m.arrived) ++arrived;
    // An arrived follower tells its localizer not to wait for it, seen or not.
    if (m.arrived && !m.leader_now && m.localizer >= 0 && m.updated) {
      const sim::Vec2 rel = sim::ToBody(m.est, {m.localizer_pose.pose.x, m.localizer_pose.pose.y});
      Message track;
      track.from = m.member.robot;
      track.time = time;
      track.topic = "track";
      track.values = {static_cast<double>(members_[m.localizer].member.robot), sim::Norm(rel),
                      std::atan2(rel.y, rel.x), m.range_limit, m.half_fov, 1.0};
      channel.Post(track);
    }
  }
  std::string phase;
  for (const MemberState& m : members_) phase += (phase.empty() ? "" : " ") + m.member.id + ":" + m.phase;
  status_.phase = phase;
  if (arrived == n) {
    status_.state = BehaviorState::kDone;
    status_.reason = "every member is within " + Format("%.2f", task_.goal_radius) + " m of its goal";
    return std::vector<WheelCommand>(n);
  }
  for (const MemberState& m : members_) {
    if (m.leader_now || m.arrived) continue;
    if (const std::string lost = LostReason(time, m); !lost.empty()) {
      status_.state = BehaviorState::kFailed;
      status_.reason = "lost localizer: " + m.member.id + lost;
      return std::vector<WheelCommand>(n);
    }
  }
  if (task_.time_limit > 0 && time - start_time_ >= task_.time_limit) {
    status_.state = BehaviorState::kFailed;
    status_.reason = "time limit " + Format("%.1f", task_.time_limit) + " s passed with " +
                     std::to_string(arrived) + " of " + std::to_string(n) + " members at their goals";
    return std::vector<WheelCommand>(n);
  }
  return commands;
}

}  // namespace coalesce::behaviors
