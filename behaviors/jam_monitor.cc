#include "behaviors/jam_monitor.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <tuple>
#include <utility>

namespace coalesce::behaviors {
namespace {

// Within this distance [m] of its retreat point a yielding member holds.
constexpr double kAtRetreat = 0.15;
// How far [m] a yielding member steps aside of the line from the jam place
// once backed off: more than a body and its clearance (0.2 + 0.15 m) each
// side of a robot coming through.
constexpr double kAside = 1.0;
// An idle robot stepping aside stops at least this far [m] from any other body.
constexpr double kAsideClearance = 0.1;
// How far [m] a blocked robot backs off while an idle robot steps aside.
constexpr double kMakeRoom = 0.4;

sim::Vec2 At(const sim::Pose2& p) { return {p.x, p.y}; }

int Find(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// The robots in square cells of a side no pair can be close across: a
// pair's gap counts as close up to max(proximity, a planner's standoff),
// and the gap is the centre distance less both radii, so robots in cells
// that are not neighbours are never close. Cells are laid out densely over
// the robots' bounding box (doubled in side while they would outnumber the
// robots four times), robots listed by cell in ascending index.
class NeighbourGrid {
 public:
  NeighbourGrid(const std::vector<JamRobot>& robots, double proximity) {
    const MotionLimits planner;
    double radius = 0;
    for (const JamRobot& r : robots) radius = std::max(radius, r.radius);
    const double reach = std::max(proximity, planner.clearance + planner.min_free) + 2 * radius;
    // A margin over the reach: a cell index off by rounding stays safe.
    side_ = std::isfinite(reach) && reach > 0 ? 1.01 * reach + 1e-6 : 0;
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    for (size_t r = 0; r < robots.size(); ++r) {
      const sim::Pose2& p = robots[r].pose;
      // One cell for all when a position is not finite: every pair is then
      // a candidate, as without the grid.
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) side_ = 0;
      x0 = r == 0 ? p.x : std::min(x0, p.x), x1 = r == 0 ? p.x : std::max(x1, p.x);
      y0 = r == 0 ? p.y : std::min(y0, p.y), y1 = r == 0 ? p.y : std::max(y1, p.y);
    }
    origin_ = {x0, y0};
    const double most = std::max(4.0 * static_cast<double>(robots.size()), 4096.0);
    while (side_ > 0 && Span(x1 - x0) * Span(y1 - y0) > most) side_ *= 2;
    width_ = side_ > 0 ? static_cast<int>(Span(x1 - x0)) : 1;
    height_ = side_ > 0 ? static_cast<int>(Span(y1 - y0)) : 1;
    // Counting sort by cell: each cell's robots stay in ascending order.
    std::vector<int> cell(robots.size());
    start_.assign(static_cast<size_t>(width_) * height_ + 1, 0);
    for (size_t r = 0; r < robots.size(); ++r) {
      cell[r] = Index(Column(robots[r].pose.x, origin_.x, width_), Column(robots[r].pose.y, origin_.y, height_));
      ++start_[cell[r] + 1];
    }
    for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    order_.resize(robots.size());
    std::vector<int> next(start_.begin(), start_.end() - 1);
    for (size_t r = 0; r < robots.size(); ++r) order_[next[cell[r]]++] = static_cast<int>(r);
  }

  // Every robot k > i in i's cell and the eight around it, ascending.
  void After(int i, const std::vector<JamRobot>& robots, std::vector<int>* out) const {
    out->clear();
    const int cx = Column(robots[i].pose.x, origin_.x, width_);
    const int cy = Column(robots[i].pose.y, origin_.y, height_);
    for (int y = std::max(0, cy - 1); y <= std::min(height_ - 1, cy + 1); ++y) {
      for (int x = std::max(0, cx - 1); x <= std::min(width_ - 1, cx + 1); ++x) {
        const int c = Index(x, y);
        for (int j = start_[c]; j < start_[c + 1]; ++j) {
          if (order_[j] > i) out->push_back(order_[j]);
        }
      }
    }
    std::sort(out->begin(), out->end());
  }

 private:
  // Cells along an extent [m].
  double Span(double extent) const { return std::floor(extent / side_) + 1; }
  int Column(double v, double origin, int cells) const {
    if (side_ <= 0) return 0;
    return std::clamp(static_cast<int>(std::floor((v - origin) / side_)), 0, cells - 1);
  }
  int Index(int x, int y) const { return x + y * width_; }

  double side_ = 0;
  sim::Vec2 origin_;
  int width_ = 1, height_ = 1;
  std::vector<int> start_;  // per cell, its first entry in order_ (one past the last: start_[c + 1])
  std::vector<int> order_;  // robots by cell, ascending within each
};

// Toward `point` [world frame] from `pose`, with local avoidance from the
// robot's own range readings; stops within kAtRetreat of it.
WheelCommand SteerToward(const sim::Pose2& pose, sim::Vec2 point, const sim::RobotReadings& readings,
                         const MotionLimits& limits) {
  const sim::Vec2 rel = sim::ToBody(pose, point);
  const double distance = sim::Norm(rel);
  if (distance < kAtRetreat) return {};
  const ObstacleScan scan = CollectObstacles(readings);
  const SteerChoice choice = ChooseSector(scan, std::atan2(rel.y, rel.x), limits, 0);
  return SteerCommand(choice, distance, limits);
}

}  // namespace

bool JamMonitor::Stuck(int robot) const {
  const std::deque<Sample>& s = samples_[robot];
  if (s.empty() || s.back().time - s.front().time < options_.window - 1e-9) return false;
  for (const Sample& x : s) {
    if (sim::Norm(x.position - s.back().position) >= options_.progress) return false;
  }
  return true;
}

bool JamMonitor::MostlyTrying(int robot) const {
  const std::deque<Sample>& s = samples_[robot];
  const auto trying = std::count_if(s.begin(), s.end(), [](const Sample& x) { return x.trying; });
  return !s.empty() && 2 * trying >= static_cast<long>(s.size());
}

bool JamMonitor::Yielding(int robot) const {
  if (robot < 0 || robot >= static_cast<int>(now_.size())) return false;
  const auto it = yields_.find(now_[robot].task);
  return it != yields_.end() && it->second.retreat.count(robot) > 0;
}

bool JamMonitor::BlockedByDead(int robot) const {
  for (int j : open_) {
    const JamRecord& jam = jams_[j];
    if (jam.cause == "dead_robot" && !now_[robot].failed &&
        std::find(jam.robots.begin(), jam.robots.end(), robot) != jam.robots.end())
      return true;
  }
  return false;
}

WheelCommand JamMonitor::YieldCommand(int robot, const sim::RobotReadings& readings,
                                      const MotionLimits& limits) const {
  return SteerToward(now_[robot].pose, yields_.at(now_[robot].task).retreat.at(robot), readings, limits);
}

WheelCommand JamMonitor::StepAsideCommand(int robot, const sim::RobotReadings& readings,
                                          const MotionLimits& limits) const {
  return SteerToward(now_[robot].pose, asides_.at(robot).point, readings, limits);
}

sim::Vec2 JamMonitor::AsidePoint(int r, int blocked, const std::vector<JamRobot>& robots) const {
  // Off the blocked robot's line of travel: first to the side it already
  // stands on, then the other; a full step, else half of one, where it stays
  // 10 cm clear of every other robot and the walls (packed spares leave less
  // than a step).
  const sim::Vec2 at = At(robots[r].pose), from = At(robots[blocked].pose);
  const sim::Vec2 heading{std::cos(robots[blocked].pose.theta), std::sin(robots[blocked].pose.theta)};
  const double own_side = sim::Cross(heading, at - from) >= 0 ? 1.0 : -1.0;
  auto clearance = [&](sim::Vec2 p) {
    const double rr = robots[r].radius;
    double c = 1e9;
    if (arena_) c = std::min({p.x - rr, arena_->x - p.x - rr, p.y - rr, arena_->y - p.y - rr});
    for (std::size_t k = 0; k < robots.size(); ++k) {
      if (static_cast<int>(k) == r) continue;
      c = std::min(c, sim::Norm(At(robots[k].pose) - p) - robots[k].radius - robots[r].radius);
    }
    return c;
  };
  for (double side : {own_side, -own_side}) {
    for (double step : {options_.aside, 0.5 * options_.aside}) {
      const sim::Vec2 p = at + (side * step) * sim::Vec2{-heading.y, heading.x};
      if (clearance(p) >= kAsideClearance) return p;
    }
  }
  return at + (own_side * 0.5 * options_.aside) * sim::Vec2{-heading.y, heading.x};
}

void JamMonitor::StartStepAside(double time, int jam, const std::vector<JamRobot>& robots) {
  JamRecord& record = jams_[jam];
  for (int r : record.robots) {
    if (robots[r].task >= 0 || robots[r].failed || !robots[r].can_step_aside) continue;
    // The driven robot it stands in the way of: the nearest in the jam.
    const sim::Vec2 at = At(robots[r].pose);
    int blocked = -1;
    for (int d : record.robots) {
      if (robots[d].task < 0 || robots[d].failed) continue;
      if (blocked < 0 || sim::Norm(At(robots[d].pose) - at) < sim::Norm(At(robots[blocked].pose) - at))
        blocked = d;
    }
    if (blocked < 0) continue;
    asides_[r] = {time, AsidePoint(r, blocked, robots)};
    record.aside.push_back(r);
    // A blocked robot that may yield (navigate) backs off a little and waits:
    // pressed against the idle robot it would keep it from turning away.
    const int task = robots[blocked].task;
    if (!robots[blocked].can_yield || yields_.count(task)) continue;
    const sim::Vec2 from = At(robots[blocked].pose);
    const double d = sim::Norm(from - at);
    Yield y;
    y.jam = jam;
    y.since = time;
    y.retreat[blocked] = d > 1e-6 ? from + (kMakeRoom / d) * (from - at) : from;
    yields_[task] = y;
    record.yielding.push_back(task);
  }
}

bool JamMonitor::SteppedAside(const JamRecord& jam, double time) const {
  for (int r : jam.aside) {
    const auto it = asides_.find(r);
    if (it == asides_.end() || time - it->second.since > options_.timeout) continue;
    if (sim::Norm(At(now_[r].pose) - it->second.point) >= kAtRetreat) return false;
  }
  return true;
}

void JamMonitor::UpdateOpenJams(double time, const std::vector<JamRobot>& robots) {
  auto running = [&](int task) {
    return std::any_of(robots.begin(), robots.end(), [&](const JamRobot& r) { return r.task == task; });
  };
  for (auto it = open_.begin(); it != open_.end();) {
    JamRecord& jam = jams_[*it];
    bool ended = false;
    if (jam.goes_on >= 0) {
      // A yield ends when the coalition that goes on is through (all its
      // members clear of the jam place), gone, or the yield timed out.
      bool through = true;
      for (size_t r = 0; r < robots.size(); ++r) {
        if (robots[r].task == jam.goes_on && sim::Norm(At(robots[r].pose) - jam.place) < options_.clear)
          through = false;
      }
      const double since = yields_.count(jam.yielding.front()) ? yields_[jam.yielding.front()].since : time;
      // Every yielding task ended: its robots are free (idle ones in the way
      // are then a jam of their own, and step aside).
      const bool yielders_gone = std::none_of(jam.yielding.begin(), jam.yielding.end(), running);
      ended = through || !running(jam.goes_on) || yielders_gone || time - since > options_.timeout;
      if (ended) {
        jam.resolution = yielders_gone && !through ? "dissolved" : "yield";
        for (int t : jam.yielding) yields_.erase(t);
      }
    } else if (jam.cause == "dead_robot" && !jam.yielding.empty()) {
      ended = BackedOff(jam, time) || !running(jam.yielding.front());
      if (ended) {
        jam.resolution = "backed_off";
        for (int t : jam.yielding) yields_.erase(t);
      }
    } else if (!jam.aside.empty()) {
      ended = SteppedAside(jam, time);
      if (ended) {
        jam.resolution = "stepped_aside";
        for (int r : jam.aside) asides_.erase(r);
        for (int t : jam.yielding) yields_.erase(t);
      }
    } else {
      // Without a rule it lasts while a driven robot of it still stands.
      ended = std::none_of(jam.robots.begin(), jam.robots.end(), [&](int r) {
        return robots[r].task >= 0 && !robots[r].failed && Stuck(r);
      });
      if (ended) jam.resolution = "dissolved";
    }
    if (ended) {
      jam.end = time;
      it = open_.erase(it);
    } else {
      ++it;
    }
  }
  // A yielding coalition whose task ended yields no more.
  for (auto it = yields_.begin(); it != yields_.end();) {
    it = running(it->first) ? std::next(it) : yields_.erase(it);
  }
}

void JamMonitor::StartYield(double time, int jam, const std::vector<JamRobot>& robots) {
  const JamRecord& record = jams_[jam];
  for (int task : record.yielding) {
    Yield y;
    y.jam = jam;
    y.since = time;
    // Members nearest the jam place first: each backs off straight away from
    // it and then steps aside, alternately left and right of that line, so
    // the waiting members leave the way through free instead of standing
    // in a row across it.
    std::vector<std::pair<double, int>> near;
    for (size_t r = 0; r < robots.size(); ++r) {
      if (robots[r].task == task) near.push_back({sim::Norm(At(robots[r].pose) - record.place), static_cast<int>(r)});
    }
    std::sort(near.begin(), near.end());
    for (size_t k = 0; k < near.size(); ++k) {
      const int r = near[k].second;
      const sim::Vec2 at = At(robots[r].pose);
      const double d = near[k].first;
      if (d >= options_.backoff + kAside) {
        y.retreat[r] = at;  // far enough already: waits where it is
        continue;
      }
      // A member on the place itself backs up.
      const sim::Vec2 dir = d > 1e-6 ? (1.0 / d) * (at - record.place)
                                     : sim::Vec2{-std::cos(robots[r].pose.theta), -std::sin(robots[r].pose.theta)};
      const sim::Vec2 side = (k % 2 == 0 ? kAside : -kAside) * sim::Vec2{-dir.y, dir.x};
      y.retreat[r] = record.place + options_.backoff * dir + side;
    }
    yields_[task] = y;
  }
}

void JamMonitor::StartBackOff(double time, int jam, const std::vector<JamRobot>& robots) {
  const JamRecord& record = jams_[jam];
  sim::Vec2 dead;
  int count = 0;
  for (int r : record.robots) {
    if (robots[r].failed) dead = dead + At(robots[r].pose), ++count;
  }
  dead = (1.0 / count) * dead;
  for (int task : record.yielding) {
    Yield& y = yields_[task];
    y.jam = jam;
    y.since = time;
    for (int r : record.robots) {
      if (robots[r].task != task || robots[r].failed) continue;
      const sim::Vec2 at = At(robots[r].pose);
      const double d = sim::Norm(at - dead);
      const sim::Vec2 dir = d > 1e-6 ? (1.0 / d) * (at - dead)
                                     : sim::Vec2{-std::cos(robots[r].pose.theta), -std::sin(robots[r].pose.theta)};
      y.retreat[r] = at + options_.dead_backoff * dir;
    }
  }
}

bool JamMonitor::BackedOff(const JamRecord& jam, double time) const {
  for (int task : jam.yielding) {
    const auto it = yields_.find(task);
    if (it == yields_.end()) continue;
    if (time - it->second.since > options_.timeout) return true;
    for (const auto& [r, point] : it->second.retreat) {
      if (sim::Norm(At(now_[r].pose) - point) >= kAtRetreat) return false;
    }
  }
  return true;
}

std::vector<JamRecord> JamMonitor::Observe(double time, const std::vector<JamRobot>& robots) {
  std::vector<JamRecord> detected;
  if (!options_.enabled) return detected;
  const int n = static_cast<int>(robots.size());
  samples_.resize(n);
  now_ = robots;
  for (int r = 0; r < n; ++r) {
    std::deque<Sample>& s = samples_[r];
    s.push_back({time, At(robots[r].pose), robots[r].trying});
    // Keep one sample at or before the window's start, so a full window spans it.
    while (s.size() > 1 && s[1].time <= time - options_.window + 1e-9) s.pop_front();
  }
  UpdateOpenJams(time, robots);
  std::vector<char> busy(n, 0);  // in an open jam, or yielding: not jammed again
  for (int j : open_) {
    for (int r : jams_[j].robots) busy[r] = 1;
  }
  for (int r = 0; r < n; ++r) {
    if (yields_.count(robots[r].task) || asides_.count(r)) busy[r] = 1;
  }
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<char> jammed(n, 0);
  auto driven = [&](int r) { return robots[r].task >= 0 && !robots[r].failed; };
  const NeighbourGrid grid(robots, options_.proximity);
  std::vector<int> near;
  for (int i = 0; i < n; ++i) {
    // The robots after i close enough to matter, in ascending order: the
    // same pairs, in the same order, as every k > i (unions in the same
    // order give the same clusters and roots), without the pairs too far
    // apart that the gap test below would skip (10,000 robots: 50 million
    // pairs a step).
    grid.After(i, robots, &near);
    for (int k : near) {
      if (busy[i] || busy[k]) continue;
      if (robots[i].task >= 0 && robots[i].task == robots[k].task) continue;
      const double gap = sim::Norm(At(robots[i].pose) - At(robots[k].pose)) -
                         robots[i].radius - robots[k].radius;
      // A healthy robot's local planner stops it short of a body it cannot
      // pass (the clearance plus the free path a sector needs), farther than
      // `proximity`: against a dead robot that standoff counts as close.
      const MotionLimits planner;
      const double close = robots[i].failed || robots[k].failed
                               ? std::max(options_.proximity, planner.clearance + planner.min_free)
                               : options_.proximity;
      if (gap > close || !Stuck(i) || !Stuck(k)) continue;
      if (!(driven(i) && MostlyTrying(i)) && !(driven(k) && MostlyTrying(k))) continue;
      parent[Find(parent, i)] = Find(parent, k);
      jammed[i] = jammed[k] = 1;
    }
  }
  std::map<int, std::vector<int>> clusters;  // root -> robots, ascending
  for (int r = 0; r < n; ++r) {
    if (jammed[r]) clusters[Find(parent, r)].push_back(r);
  }
  for (const auto& [root, members] : clusters) {
    JamRecord jam;
    jam.id = static_cast<int>(jams_.size()) + 1;
    jam.detected_at = time;
    jam.start = time - options_.window;
    jam.robots = members;
    for (int r : members) jam.place = jam.place + (1.0 / members.size()) * At(robots[r].pose);
    const bool dead = std::any_of(members.begin(), members.end(), [&](int r) { return robots[r].failed; });
    const bool idle = std::any_of(members.begin(), members.end(), [&](int r) { return robots[r].task < 0; });
    jam.cause = dead ? "dead_robot" : idle ? "idle_robot" : "robots";
    if (jam.cause == "robots") {
      // The yield rule: a coalition that cannot yield (it holds or pushes
      // objects) first, since one that can would otherwise wait on it for
      // nothing; then task priority (higher first), then robot id.
      std::vector<int> order = members;
      std::sort(order.begin(), order.end(), [&](int a, int b) {
        return std::make_tuple(robots[a].can_yield, -robots[a].priority, robots[a].id) <
               std::make_tuple(robots[b].can_yield, -robots[b].priority, robots[b].id);
      });
      jam.goes_on = robots[order.front()].task;
      std::set<int> yielding;
      for (int r : order) {
        if (robots[r].task != jam.goes_on && robots[r].can_yield) yielding.insert(robots[r].task);
      }
      jam.yielding.assign(yielding.begin(), yielding.end());
      if (jam.yielding.empty()) jam.goes_on = -1;
    } else if (dead) {
      // Nobody goes on past a dead robot: its healthy navigate neighbours back away.
      std::set<int> backing;
      for (int r : members) {
        if (!robots[r].failed && robots[r].can_yield) backing.insert(robots[r].task);
      }
      jam.yielding.assign(backing.begin(), backing.end());
    }
    jams_.push_back(jam);
    const int index = static_cast<int>(jams_.size()) - 1;
    open_.push_back(index);
    if (jam.cause == "robots" && !jam.yielding.empty()) StartYield(time, index, robots);
    if (jam.cause == "dead_robot" && !jam.yielding.empty()) StartBackOff(time, index, robots);
    if (jam.cause == "idle_robot") StartStepAside(time, index, robots);
    detected.push_back(jams_[index]);
  }
  return detected;
}

}  // namespace coalesce::behaviors
