#include "behaviors/fault_monitor.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "sim/geometry.h"

namespace coalesce::behaviors {
namespace {

constexpr double kSlack = 1e-9;

std::string Fmt(const char* format, double a, double b) {
  char buf[96];
  std::snprintf(buf, sizeof buf, format, a, b);
  return buf;
}

// The pose device the monitor trusts now: odometry while it reports (it
// reads zero motion exactly when the body does not move), else gps.
const sim::DeviceReading* PoseSource(double time, const sim::RobotReadings& r,
                                     double silent_periods) {
  for (sim::DeviceKind kind : {sim::DeviceKind::kOdometry, sim::DeviceKind::kGps}) {
    for (const sim::DeviceReading* d : r.AllOf(kind)) {
      const double rate = d->def->Attr("rate");  // SensorSystem sets def on every reading
      if (d->valid && time - d->stamp <= silent_periods / rate + kSlack) return d;
    }
  }
  return nullptr;
}

}  // namespace

FaultMonitor::FaultMonitor(const sim::WorldDef& def, FaultMonitorOptions options)
    : def_(&def), options_(options), robots_(def.robots.size()) {
  for (size_t r = 0; r < def.robots.size(); ++r) {
    auto it = def.robot_types.find(def.robots[r].type);
    if (it == def.robot_types.end()) continue;
    robots_[r].wheel_base = it->second.wheel_base;
    robots_[r].max_force = it->second.max_force;
  }
}

void FaultMonitor::NoteBodies(const std::vector<sim::BodyState>& bodies) {
  body_drag_.assign(bodies.size(), std::numeric_limits<double>::infinity());
  for (size_t b = 0; b < bodies.size(); ++b) {
    if (bodies[b].kind != sim::BodyKind::kObject) continue;
    if (bodies[b].index < 0 || bodies[b].index >= static_cast<int>(def_->objects.size())) continue;
    const sim::ObjectDef& o = def_->objects[bodies[b].index];
    body_drag_[b] = o.mass * def_->physics.gravity * o.ground_friction;
  }
}

bool FaultMonitor::Blocked(const RobotState& s, const sim::RobotReadings& readings,
                           bool forward) const {
  const sim::BumpSide side = forward ? sim::BumpSide::kFront : sim::BumpSide::kBack;
  for (const sim::DeviceReading* d : readings.AllOf(sim::DeviceKind::kBumper)) {
    if (!d->valid) continue;
    // A reading that lists no contacts (synthetic) blocks by its flags.
    if (d->bumper.contacts.empty() && (forward ? d->bumper.front : d->bumper.back)) return true;
    for (const sim::BumpContact& c : d->bumper.contacts) {
      if (c.side != side) continue;
      const bool known = c.body >= 0 && c.body < static_cast<int>(body_drag_.size());
      if (!known || body_drag_[c.body] >= kShovedFraction * s.max_force) return true;
    }
  }
  return false;
}

bool FaultMonitor::Probing(int robot) const { return robots_.at(robot).probing; }
WheelCommand FaultMonitor::ProbeCommand(int robot) const { return robots_.at(robot).probe; }
const std::vector<std::string>& FaultMonitor::LostDevices(int robot) const {
  return robots_.at(robot).lost;
}
bool FaultMonitor::Stalled(int robot) const { return robots_.at(robot).stalled; }

std::optional<sim::Pose2> FaultMonitor::MeanPose(int robot) const {
  const RobotState& s = robots_.at(robot);
  if (s.poses.empty()) return std::nullopt;
  double x = 0, y = 0, c = 0, n = 0;
  for (const Sample& p : s.poses) {
    x += p.pose.x;
    y += p.pose.y;
    c += std::cos(p.pose.theta);
    n += std::sin(p.pose.theta);
  }
  const double k = 1.0 / static_cast<double>(s.poses.size());
  return sim::Pose2{k * x, k * y, std::atan2(n, c)};
}

void FaultMonitor::ResetMotion(int robot) {
  RobotState& s = robots_.at(robot);
  s.poses.clear();
  s.commands.clear();
  s.probing = false;
  s.probe = {};
}

bool FaultMonitor::Measured(const RobotState& s, double from, double to, double* translation,
                            double* rotation, double* t0, double* t1) const {
  // Means of the first and the last `average` seconds; headings unwrapped
  // sample to sample so that the difference telescopes to the net turn.
  double sx0 = 0, sy0 = 0, st0 = 0, sx1 = 0, sy1 = 0, st1 = 0, tt0 = 0, tt1 = 0;
  int n0 = 0, n1 = 0;
  double unwrapped = 0;
  const Sample* previous = nullptr;
  for (const Sample& p : s.poses) {
    if (p.time < from - kSlack || p.time > to + kSlack) continue;
    if (previous != nullptr) unwrapped += sim::WrapAngle(p.pose.theta - previous->pose.theta);
    previous = &p;
    if (p.time <= from + options_.average + kSlack) {
      sx0 += p.pose.x;
      sy0 += p.pose.y;
      st0 += unwrapped;
      tt0 += p.time;
      ++n0;
    }
    if (p.time >= to - options_.average - kSlack) {
      sx1 += p.pose.x;
      sy1 += p.pose.y;
      st1 += unwrapped;
      tt1 += p.time;
      ++n1;
    }
  }
  if (n0 == 0 || n1 == 0) return false;
  *translation = std::hypot(sx1 / n1 - sx0 / n0, sy1 / n1 - sy0 / n0);
  *rotation = std::abs(st1 / n1 - st0 / n0);
  if (t0 != nullptr) *t0 = tt0 / n0;
  if (t1 != nullptr) *t1 = tt1 / n1;
  return true;
}

void FaultMonitor::CheckDevices(double time, int robot, const sim::RobotReadings& readings,
                                std::vector<FaultDetection>* out) {
  RobotState& s = robots_[robot];
  for (const sim::DeviceReading& d : readings.devices) {
    if (std::find(s.lost.begin(), s.lost.end(), d.name) != s.lost.end()) continue;
    const double rate = d.def->Attr("rate");
    const double silence = time - d.stamp;
    if (silence <= options_.silent_periods / rate + kSlack) continue;
    s.lost.push_back(d.name);
    FaultDetection f;
    f.robot = robot;
    f.how = "silent_device";
    f.device = d.name;
    f.kind = d.def != nullptr ? d.def->kind : sim::DeviceKindName(d.kind);
    f.detail = d.name + " produced no reading for " +
               Fmt("%.2f s (%.0f periods)", silence, silence * rate);
    out->push_back(std::move(f));
  }
}

void FaultMonitor::EndProbe(double time, int robot, std::vector<FaultDetection>* out) {
  RobotState& s = robots_[robot];
  double moved = 0, turned = 0, t0 = 0, t1 = 0;
  const bool ok = Measured(s, s.probe_start, time, &moved, &turned, &t0, &t1);
  // What the probe asked for between the mean times of the averaged ends
  // (0.2 m of a 0.3 m probe with the defaults: measured against the whole
  // probe a healthy robot backing off at 70 % of the probe's speed, wedged
  // on a teammate, fell short and was judged stalled). A turn probe asks
  // for a back-off and a turn at once; a body wedged against a corner may
  // give part of each (a spare pressed on a dead robot's face backed off
  // 40 % while turning 45 %), a dead drive almost nothing of either. Healthy
  // when the two fractions together reach one half and it moved more than
  // gps noise (a dead drive's averaged fixes wander some 5 cm).
  const double span = std::max(t1 - t0, 1e-6);
  const double want_t = s.probe_v * span, want_r = s.probe_w * span;
  double fraction = 0;
  if (want_t > 0) fraction += moved / want_t;
  if (want_r > 0) fraction += turned / want_r;
  const bool beyond_noise = moved >= kMinTranslationThreshold || turned >= kMinRotationThreshold;
  const bool healthy = ok && fraction >= 0.5 && beyond_noise;
  const std::string motion = Fmt("%.3f m, %.3f rad", moved, turned);
  FaultDetection f;
  f.robot = robot;
  if (ok && !healthy) {
    s.stalled = true;
    f.how = "stalled";
    f.detail = s.suspicion + "; a reverse probe moved it " + motion + " of " +
               Fmt("%.3f m, %.3f rad", want_t, want_r) + " (" + s.source + ")";
    out->push_back(std::move(f));
    // Its probe's poses stay: where it stands (MeanPose).
    s.probing = false;
    s.probe = {};
    s.commands.clear();
    return;
  }
  f.how = "probe_cleared";
  f.detail = "a reverse probe moved it " + motion;
  out->push_back(std::move(f));
  // Blocked, not broken (or too few samples to tell): watch afresh.
  ResetMotion(robot);
}

void FaultMonitor::CheckStall(double time, int robot, const WheelCommand& commanded,
                              const sim::RobotReadings& readings,
                              std::vector<FaultDetection>* out) {
  RobotState& s = robots_[robot];
  if (s.stalled) return;
  const sim::DeviceReading* source = PoseSource(time, readings, options_.silent_periods);
  if (source == nullptr) {
    ResetMotion(robot);
    return;
  }
  if (source->name != s.source) {
    // Another pose device: its frame (odometry drifts) is not comparable.
    s.poses.clear();
    s.source = source->name;
    s.last_stamp = -1;
  }
  if (source->stamp > s.last_stamp) {
    s.poses.push_back({source->stamp, source->pose.pose});
    s.last_stamp = source->stamp;
  }

  if (s.probing) {
    if (time - s.probe_start >= options_.probe_time - kSlack) EndProbe(time, robot, out);
    return;
  }

  const double b = std::max(s.wheel_base, 1e-6);
  s.commands.push_back({time, 0.5 * (commanded.left + commanded.right),
                        (commanded.right - commanded.left) / b});
  while (!s.commands.empty() && s.commands.front().time < time - options_.stall_window - kSlack) {
    s.commands.pop_front();
  }
  while (!s.poses.empty() && s.poses.front().time < time - options_.stall_window - kSlack) {
    s.poses.pop_front();
  }
  if (s.commands.size() < 2 ||
      time - s.commands.front().time < options_.stall_window - 0.05 - kSlack) {
    return;
  }
  // A dead drive is commanded on and on (its behavior keeps trying); a robot
  // that was told to move only for part of the window and then stood still
  // is not suspect.
  int commanding = 0, driving = 0;
  for (const CommandSample& c : s.commands) {
    commanding += std::abs(c.v) > 0.02 || std::abs(c.w) > 0.1 ? 1 : 0;
    driving += std::abs(c.v) > 0.02 ? 1 : 0;
  }
  const double steps = static_cast<double>(s.commands.size());
  if (commanding < 0.8 * steps) return;
  double moved = 0, turned = 0, t0 = 0, t1 = 0;
  if (!Measured(s, s.commands.front().time, time, &moved, &turned, &t0, &t1)) return;
  // Commanded motion between the times the averaged ends stand for, each
  // command held over the step it ended.
  double v_int = 0, w_int = 0;
  for (size_t i = 1; i < s.commands.size(); ++i) {
    const double lo = std::max(s.commands[i - 1].time, t0), hi = std::min(s.commands[i].time, t1);
    if (hi <= lo) continue;
    v_int += s.commands[i].v * (hi - lo);
    w_int += s.commands[i].w * (hi - lo);
  }
  const double want_t = std::abs(v_int), want_r = std::abs(w_int);
  // Told to translate only over a window of driving: a pusher that turned
  // on the spot (align) for half of it and then set off had 0.19 m
  // commanded in the rest, of which its drive's start-up lag left 0.12 m,
  // and the probe pulled it off the box as the push began.
  const bool told_t = want_t >= kMinCommandedTranslation && driving >= 0.8 * steps;
  const bool told_r = want_r >= kMinCommandedRotation;
  if (!told_t && !told_r) return;
  // A dead drive moves (almost) not at all, in either sense: a robot that
  // translated or turned clearly, even if not as commanded, is not suspect.
  const bool short_t =
      moved < (told_t ? std::max(kMinTranslationThreshold, kStallFraction * want_t)
                      : kMinTranslationThreshold);
  const bool short_r =
      turned < (told_r ? std::max(kMinRotationThreshold, kStallFraction * want_r)
                       : kMinRotationThreshold);
  if (!short_t || !short_r) return;
  // A robot whose bumper touches something on the side it is driving toward
  // that its drive cannot shove is blocked (pushing a box that does not give
  // yet, against a wall), and a probe would pull it off its work. A puck at
  // its bumper that does not move is no such thing: its drive is dead.
  if (told_t && Blocked(s, readings, v_int > 0)) return;

  // Suspect: probe with the opposite motion.
  s.suspicion = "commanded " + Fmt("%.3f m, %.3f rad", want_t, want_r) + " in " +
                Fmt("%.2f s, moved %.3f m", options_.stall_window, moved) +
                Fmt(", turned %.3f rad", turned, 0.0);
  s.probing = true;
  s.probe_start = time;
  const double speed = options_.probe_speed;
  if (told_t) {
    const double sign = v_int > 0 ? -1 : 1;
    s.probe = {sign * speed, sign * speed};
    s.probe_v = speed;
    s.probe_w = 0;
  } else {
    // Turning left (w > 0) is probed by turning right while backing off: a
    // body that cannot turn is mostly wedged against something it touches
    // (another robot's corner), and may free itself only by backing away.
    // Either half of the motion clears it; a dead drive gives neither.
    const double sign = w_int > 0 ? 1 : -1;
    s.probe = {-speed + sign * 0.5 * speed, -speed - sign * 0.5 * speed};
    s.probe_v = speed;
    s.probe_w = speed / b;
  }
  s.poses.clear();
  s.poses.push_back({source->stamp, source->pose.pose});
  s.commands.clear();
  FaultDetection f;
  f.robot = robot;
  f.how = "probe_started";
  f.detail = s.suspicion;
  out->push_back(std::move(f));
}

bool FaultMonitor::StartProbe(double time, int robot, const sim::RobotReadings& readings) {
  RobotState& s = robots_.at(robot);
  if (s.stalled || s.probing) return false;
  const sim::DeviceReading* source = PoseSource(time, readings, options_.silent_periods);
  if (source == nullptr) return false;
  ResetMotion(robot);
  s.source = source->name;
  s.last_stamp = source->stamp;
  s.poses.push_back({source->stamp, source->pose.pose});
  s.probing = true;
  s.probe_start = time;
  s.probe = {-options_.probe_speed, -options_.probe_speed};
  s.probe_v = options_.probe_speed;
  s.probe_w = 0;
  s.suspicion = "its task's behavior gave up";
  return true;
}

void FaultMonitor::Observe(double time, int robot, const WheelCommand& commanded, bool driven,
                           const sim::RobotReadings& readings, std::vector<FaultDetection>* out) {
  if (robot < 0 || robot >= static_cast<int>(robots_.size())) {
    throw std::out_of_range("FaultMonitor::Observe: no robot " + std::to_string(robot));
  }
  CheckDevices(time, robot, readings, out);
  if (driven) {
    CheckStall(time, robot, commanded, readings, out);
  } else {
    ResetMotion(robot);
  }
}

}  // namespace coalesce::behaviors
