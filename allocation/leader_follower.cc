// Chen, Yan, Chen and Sun's leader-follower coalition method and the
// exhaustive comparison of their section V. See leader_follower.h.
#include "allocation/leader_follower.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <charconv>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "allocation/method.h"
#include "allocation/requirements.h"
#include "allocation/task_views.h"

namespace coalesce::allocation {
namespace {

// Four significant digits for trace texts; to_chars, because the trace of a
// 1000-robot round formats tens of thousands of numbers.
std::string Num(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 4);
  return std::string(buf, res.ptr);
}

std::string RobotName(const Problem* problem, int r) {
  if (problem != nullptr && r >= 0 && r < static_cast<int>(problem->robots.size())) {
    return problem->robots[r].id;
  }
  return "#" + std::to_string(r);
}

// Appends RobotName(problem, r) to `out` without a temporary: a
// 10,000-robot round writes a few million names into its trace.
void AppendRobotName(std::string& out, const Problem* problem, int r) {
  if (problem != nullptr && r >= 0 && r < static_cast<int>(problem->robots.size())) {
    out += problem->robots[r].id;
  } else {
    out += '#';
    out += std::to_string(r);
  }
}

std::string KindName(const Problem* problem, const ResourceConstraint& c) {
  if (problem != nullptr && c.kind >= 0 && c.kind < static_cast<int>(problem->space.kinds.size())) {
    return problem->space.kinds[c.kind].name;
  }
  return "kind " + std::to_string(c.kind);
}

// Rarity order of the declared kinds (rarity, then name), computed here rather
// than trusted from the loader, so the method does not depend on who sorted.
std::vector<int> RarityOrder(const ResourceSpace& space) {
  std::vector<int> order(space.kinds.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const ResourceKind& ka = space.kinds[a];
    const ResourceKind& kb = space.kinds[b];
    if (ka.rarity != kb.rarity) return ka.rarity < kb.rarity;
    return ka.name < kb.name;
  });
  return order;
}

// Whether the task asks for more than Chen et al.'s model expresses (device
// counts and attribute minimums, eq. 8): locational constraints (Vig and
// Adams) or a coalition resource vector. Such a task's candidate coalitions
// also go through the common check (requirements.h), which refines or drops
// them; robot-level requirements are applied before A.1 (RobotLevelUnfit).
bool NeedsCommonCheck(const Task& task) {
  if (!task.constraints.empty()) return true;
  for (double v : task.coalition_requires) {
    if (v != 0) return true;
  }
  return false;
}

// Robots below the task's robot-level requirement (Ren et al.'s F~_T(R)),
// which no coalition of the task may contain: outside Chen et al.'s model, so
// they are taken out of the pool before A.1 and traced.
std::vector<int> RobotLevelUnfit(const Problem& problem, const Task& task,
                                 const std::vector<int>& available) {
  std::vector<int> unfit;
  for (int r : available) {
    const std::vector<double>& have = problem.robots[r].resources;
    for (size_t d = 0; d < task.robot_requires.size(); ++d) {
      const double need = task.robot_requires[d];
      if (need > 0 && (d >= have.size() || have[d] < need)) {
        unfit.push_back(r);
        break;
      }
    }
  }
  return unfit;
}

// `available` without `dropped` (both ascending).
void Drop(std::vector<int>& available, const std::vector<int>& dropped) {
  std::vector<int> kept;
  std::set_difference(available.begin(), available.end(), dropped.begin(), dropped.end(), std::back_inserter(kept));
  available = std::move(kept);
}

std::vector<int> AvailableRobots(const Problem& problem, const std::vector<bool>& taken) {
  std::vector<int> available;
  for (int r = 0; r < static_cast<int>(problem.robots.size()); ++r) {
    if (!taken[r] && !problem.robots[r].busy) available.push_back(r);
  }
  return available;
}

// A.2's neighbour search: a uniform grid of cell d, so every robot within d
// of a leader lies in the leader's cell or one of its eight neighbours. Poses
// are copied into the grid so that the scan stays in one compact array. The
// grid is built once per round over the robots available at its start and
// robots taken by earlier tasks are skipped (`taken`), because rebuilding and
// sorting it for each of 200 tasks of a 10,000-robot team costs more than
// the whole search. Cells are indexed densely when the occupied bounding box
// is small (the usual arena), else found by binary search.
class MonitoringGrid {
 public:
  MonitoringGrid(const Problem& problem, const std::vector<int>& robots, double d)
      : d_(d), d2_(d * d) {
    constexpr double kMaxCell = 1e15;  // beyond this the cell index would overflow
    entries_.reserve(robots.size());
    for (int r : robots) {
      const auto& pose = problem.robots[r].pose;
      if (!pose) continue;
      const double fx = std::floor(pose->x / d);
      const double fy = std::floor(pose->y / d);
      if (!(std::fabs(fx) < kMaxCell && std::fabs(fy) < kMaxCell)) grid_ok_ = false;
      entries_.push_back({grid_ok_ ? static_cast<long long>(fx) : 0,
                          grid_ok_ ? static_cast<long long>(fy) : 0, r, pose->x, pose->y});
    }
    if (!grid_ok_) return;
    std::sort(entries_.begin(), entries_.end(), Less);
    if (entries_.empty()) return;
    min_x_ = max_x_ = entries_[0].cx;
    min_y_ = max_y_ = entries_[0].cy;
    for (const Entry& e : entries_) {
      min_x_ = std::min(min_x_, e.cx);
      max_x_ = std::max(max_x_, e.cx);
      min_y_ = std::min(min_y_, e.cy);
      max_y_ = std::max(max_y_, e.cy);
    }
    const double cells = (static_cast<double>(max_x_ - min_x_) + 1) *
                         (static_cast<double>(max_y_ - min_y_) + 1);
    if (cells > 4.0 * static_cast<double>(entries_.size()) + 1024) return;
    // Sorted by (cx, cy): cell (cx, cy) is the run starting at
    // start_[(cx - min_x) * height + (cy - min_y)].
    height_ = max_y_ - min_y_ + 1;
    start_.assign(static_cast<size_t>(cells) + 1, 0);
    for (const Entry& e : entries_) ++start_[CellIndex(e.cx, e.cy) + 1];
    for (size_t i = 1; i < start_.size(); ++i) start_[i] += start_[i - 1];
  }

  // The robots (ascending) within distance < d of `leader`, the leader
  // itself and robots with taken[r] excluded (taken may be null).
  void Followers(const Problem& problem, int leader, const std::vector<char>* taken,
                 std::vector<int>& out) const {
    out.clear();
    const auto& lpose = problem.robots[leader].pose;
    if (!lpose) return;
    const double lx = lpose->x;
    const double ly = lpose->y;
    auto consider = [&](const Entry& e) {
      if (e.robot == leader || (taken != nullptr && (*taken)[e.robot])) return;
      const double dx = e.x - lx;
      const double dy = e.y - ly;
      if (dx * dx + dy * dy < d2_) out.push_back(e.robot);
    };
    if (!grid_ok_) {
      for (const Entry& e : entries_) consider(e);
    } else {
      const long long cx = static_cast<long long>(std::floor(lx / d_));
      const long long cy = static_cast<long long>(std::floor(ly / d_));
      for (long long dx = -1; dx <= 1; ++dx) {
        for (long long dy = -1; dy <= 1; ++dy) {
          const long long x = cx + dx, y = cy + dy;
          if (!start_.empty()) {
            if (x < min_x_ || x > max_x_ || y < min_y_ || y > max_y_) continue;
            const size_t c = CellIndex(x, y);
            for (int i = start_[c]; i < start_[c + 1]; ++i) consider(entries_[i]);
            continue;
          }
          const Entry lo{x, y, std::numeric_limits<int>::min(), 0, 0};
          auto it = std::lower_bound(entries_.begin(), entries_.end(), lo, Less);
          for (; it != entries_.end() && it->cx == x && it->cy == y; ++it) consider(*it);
        }
      }
    }
    std::sort(out.begin(), out.end());
  }

 private:
  struct Entry {
    long long cx, cy;
    int robot;
    double x, y;
  };
  static bool Less(const Entry& a, const Entry& b) {
    if (a.cx != b.cx) return a.cx < b.cx;
    if (a.cy != b.cy) return a.cy < b.cy;
    return a.robot < b.robot;
  }
  size_t CellIndex(long long x, long long y) const {
    return static_cast<size_t>((x - min_x_) * height_ + (y - min_y_));
  }

  double d_, d2_;
  bool grid_ok_ = true;
  std::vector<Entry> entries_;
  long long min_x_ = 0, max_x_ = 0, min_y_ = 0, max_y_ = 0, height_ = 0;
  std::vector<int> start_;  // empty: binary search
};

const Tree* ParamNode(const Tree& params, const std::string& key) {
  return params.is_null() ? nullptr : params.Find(key);
}

std::string ParamPath(const Tree& node, const std::string& key) {
  return node.path().empty() ? "allocation.params." + key : node.path();
}

double ReadMonitoringDistance(const Tree& params, double fallback) {
  const Tree* node = ParamNode(params, "monitoring_distance");
  if (node == nullptr) return fallback;
  if (node->kind() != Tree::Kind::kNumber) {
    throw InputError(ParamPath(*node, "monitoring_distance"), "a number of metres > 0",
                     node->Describe());
  }
  const double d = node->AsNumber();
  if (!(d > 0)) {
    throw InputError(ParamPath(*node, "monitoring_distance"), "a number of metres > 0",
                     node->Describe());
  }
  return d;
}

}  // namespace

double FunctionalElementUtility(double normalised_value) {
  return 1.0 - std::exp(-normalised_value);
}

TaskConstraints BuildTaskConstraints(const Problem& problem, int task) {
  const ResourceSpace& space = problem.space;
  const Task& t = problem.tasks[task];
  const std::string task_path = "tasks[" + std::to_string(task) + "]";
  std::vector<int> rank(space.kinds.size());
  {
    const std::vector<int> order = RarityOrder(space);
    for (int i = 0; i < static_cast<int>(order.size()); ++i) rank[order[i]] = i;
  }
  // Keyed by rarity rank so the result comes out in rarity order.
  std::map<int, ResourceConstraint> by_rank;
  for (int n = 0; n < static_cast<int>(t.needs.size()); ++n) {
    const Need& need = t.needs[n];
    const std::string need_path = task_path + ".needs[" + std::to_string(n) + "]";
    const int k = space.KindIndex(need.kind);
    if (k < 0) {
      throw InputError(need_path + ".kind", "a device kind declared in resource_space",
                       "\"" + need.kind + "\"");
    }
    const ResourceKind& kind = space.kinds[k];
    for (const AttributeSpec& a : kind.attributes) {
      if (!(a.max > 0)) {
        throw InputError("resource_space." + kind.name + ".attributes." + a.name + ".max",
                         "a maximum > 0 (eq. 1 normalises by it)", Num(a.max));
      }
    }
    if (need.count <= 0) continue;
    auto [it, fresh] = by_rank.try_emplace(rank[k]);
    ResourceConstraint& c = it->second;
    if (fresh) {
      c.kind = k;
      c.min.assign(kind.attributes.size(), 0.0);
      c.weight = need.weight;
    }
    c.count += need.count;
    c.weight = std::max(c.weight, need.weight);
    for (const auto& [attr, value] : need.min) {
      int l = -1;
      for (int i = 0; i < static_cast<int>(kind.attributes.size()); ++i) {
        if (kind.attributes[i].name == attr) l = i;
      }
      if (l < 0) {
        throw InputError(need_path + ".min." + attr,
                         "an attribute declared for kind '" + kind.name + "'", "\"" + attr + "\"");
      }
      c.min[l] = std::max(c.min[l], value);
    }
  }
  TaskConstraints out;
  for (auto& [r, c] : by_rank) out.needs.push_back(std::move(c));
  return out;
}

bool DeviceIsUseful(const ResourceSpace& space, const Device& device,
                    const ResourceConstraint& constraint) {
  const ResourceKind& kind = space.kinds[constraint.kind];
  if (device.kind != kind.name) return false;
  for (int l = 0; l < static_cast<int>(kind.attributes.size()); ++l) {
    if (device.Amount(kind.attributes[l].name) < constraint.min[l]) return false;
  }
  return true;
}

int UsefulDeviceCount(const ResourceSpace& space, const Robot& robot,
                      const ResourceConstraint& constraint) {
  int n = 0;
  for (const Device& d : robot.devices) {
    if (DeviceIsUseful(space, d, constraint)) ++n;
  }
  return n;
}

// One useful device's share of eq. 10: (1 / L_k) * sum_l f((p_l)_{i,k}),
// each element normalised by its maximum (p_l)_k of eq. 1 (values above the
// declared maximum are not clipped: the paper assumes they do not occur, and
// f stays monotone either way). A kind without elements counts 1 a device.
static double DeviceUtility(const ResourceKind& kind, const Device& device) {
  if (kind.attributes.empty()) return 1.0;
  double sum = 0;
  for (const AttributeSpec& a : kind.attributes) {
    sum += FunctionalElementUtility(device.Amount(a.name) / a.max);
  }
  return sum / static_cast<double>(kind.attributes.size());
}

double ResourceUtility(const ResourceSpace& space, const Robot& robot,
                       const ResourceConstraint& constraint) {
  const ResourceKind& kind = space.kinds[constraint.kind];
  double u = 0;
  for (const Device& d : robot.devices) {
    if (DeviceIsUseful(space, d, constraint)) u += DeviceUtility(kind, d);
  }
  return u;
}

double RobotUtility(const ResourceSpace& space, const Robot& robot,
                    const TaskConstraints& constraints, int from_need) {
  double u = 0;
  for (int q = std::max(0, from_need); q < static_cast<int>(constraints.needs.size()); ++q) {
    const ResourceConstraint& c = constraints.needs[q];
    u += c.weight * ResourceUtility(space, robot, c);
  }
  return u;
}

RobotProfile ProfileRobot(const ResourceSpace& space, const Robot& robot,
                          const TaskConstraints& constraints) {
  const int q_count = static_cast<int>(constraints.needs.size());
  RobotProfile p;
  p.useful.assign(q_count, 0);
  p.held.assign(q_count, 0);
  p.utility.assign(q_count, 0.0);
  p.suffix.assign(q_count + 1, 0.0);
  // One pass over the devices (the same sums as UsefulDeviceCount and
  // ResourceUtility, in the same order): this runs for every robot and task.
  for (int q = 0; q < q_count; ++q) {
    const ResourceConstraint& c = constraints.needs[q];
    const ResourceKind& kind = space.kinds[c.kind];
    double u = 0;
    for (const Device& d : robot.devices) {
      if (d.kind != kind.name) continue;
      p.held[q] += 1;
      if (!DeviceIsUseful(space, d, c)) continue;
      p.useful[q] += 1;
      u += DeviceUtility(kind, d);
    }
    p.utility[q] = c.weight * u;
  }
  // Each suffix summed rarest kind first, in eq. 11's order, so that the full
  // utility suffix[0] is bit-identical to RobotUtility(..., 0).
  for (int q = q_count - 1; q >= 0; --q) {
    double s = 0;
    for (int qq = q; qq < q_count; ++qq) s += p.utility[qq];
    p.suffix[q] = s;
  }
  return p;
}

std::vector<RobotProfile> ProfileRobots(const Problem& problem,
                                        const TaskConstraints& constraints) {
  std::vector<RobotProfile> profiles;
  profiles.reserve(problem.robots.size());
  for (const Robot& r : problem.robots) profiles.push_back(ProfileRobot(problem.space, r, constraints));
  return profiles;
}

std::vector<int> NominateLeaders(const std::vector<RobotProfile>& profiles,
                                 const std::vector<int>& available) {
  std::vector<int> leaders;
  for (int r : available) {
    if (!profiles[r].useful.empty() && profiles[r].useful[0] > 0) leaders.push_back(r);
  }
  std::sort(leaders.begin(), leaders.end());
  return leaders;
}

std::vector<PreliminaryCoalition> FormPreliminaryCoalitions(
    const Problem& problem, const std::vector<int>& leaders, const std::vector<int>& available,
    double monitoring_distance) {
  const MonitoringGrid grid(problem, available, monitoring_distance);
  std::vector<PreliminaryCoalition> out;
  out.reserve(leaders.size());
  for (int leader : leaders) {
    PreliminaryCoalition c;
    c.leader = leader;
    grid.Followers(problem, leader, nullptr, c.followers);
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<int> SubmittedCoalition::Robots() const {
  std::vector<int> robots = followers;
  if (leader >= 0) robots.push_back(leader);
  std::sort(robots.begin(), robots.end());
  return robots;
}

SubmittedCoalition RefineCoalition(const TaskConstraints& constraints,
                                   const std::vector<RobotProfile>& profiles,
                                   const PreliminaryCoalition& coalition,
                                   std::vector<TraceEntry>* trace, int task,
                                   const Problem* problem) {
  const int q_count = static_cast<int>(constraints.needs.size());
  SubmittedCoalition sc;
  sc.leader = coalition.leader;
  // B.1 is the profiles (useful devices and utilities per robot, computed
  // once per task). B.2: the leader comes in with its full eq. 11 utility.
  const RobotProfile& lp = profiles[coalition.leader];
  std::vector<int> covered(lp.useful.begin(), lp.useful.end());
  sc.leader_utility = lp.suffix[0];
  sc.utility = sc.leader_utility;
  std::vector<char> remaining(coalition.followers.size(), 1);
  std::string picks;
  for (int q = 0; q < q_count; ++q) {
    const ResourceConstraint& need = constraints.needs[q];
    // B.3.1: enough useful s_k already? Otherwise B.3.2-B.3.3.
    while (covered[q] < need.count) {
      // B.3.2: utilities over s_k..s_K only; B.3.3: in decreasing order,
      // the first robot holding a useful s_k, which is the best holder.
      int best = -1;
      for (int f = 0; f < static_cast<int>(coalition.followers.size()); ++f) {
        if (!remaining[f]) continue;
        const RobotProfile& p = profiles[coalition.followers[f]];
        if (p.useful[q] <= 0) continue;
        if (best < 0) {
          best = f;
          continue;
        }
        // Equal utilities (the paper's r3 and r6 for t3's containers) go to
        // the lower robot index, whatever order the followers come in.
        const int b = coalition.followers[best];
        const double ub = profiles[b].suffix[q];
        if (p.suffix[q] > ub || (p.suffix[q] == ub && coalition.followers[f] < b)) best = f;
      }
      if (best < 0) {
        // B.3.4: the coalition cannot provide s_k.
        sc.failed_need = q;
        if (trace != nullptr) {
          trace->push_back({"B.3.4", task, sc.Robots(), "dropped",
                            "C_" + RobotName(problem, coalition.leader) +
                                " has insufficient useful " + KindName(problem, need) + " (" +
                                std::to_string(covered[q]) + " of " + std::to_string(need.count) +
                                ")",
                            sc.utility});
        }
        return sc;
      }
      remaining[best] = 0;
      const int robot = coalition.followers[best];
      const RobotProfile& p = profiles[robot];
      const double gain = p.suffix[q];
      sc.followers.push_back(robot);
      sc.gains.push_back(gain);
      sc.utility += gain;
      for (int qq = 0; qq < q_count; ++qq) covered[qq] += p.useful[qq];
      if (trace != nullptr) {
        if (!picks.empty()) picks += ", ";
        AppendRobotName(picks, problem, robot);
        picks += " for ";
        picks += KindName(problem, need);
        picks += " (+";
        picks += Num(gain);
        picks += ')';
      }
    }
  }
  sc.submitted = true;
  if (trace != nullptr) {
    if (!sc.followers.empty()) {
      std::string why = "C_";
      AppendRobotName(why, problem, coalition.leader);
      why += " takes ";
      why += picks;
      trace->push_back({"B.3.3", task, sc.followers, "selected", std::move(why), sc.utility});
    }
    // B.2's leader utility is reported here rather than in an entry of its own.
    std::string why = "SC_";
    AppendRobotName(why, problem, coalition.leader);
    why += " u^SC = ";
    why += Num(sc.utility);
    why += " (B.2 leader ";
    why += Num(sc.leader_utility);
    why += ')';
    trace->push_back({"B.4", task, sc.Robots(), "submitted", std::move(why), sc.utility});
  }
  return sc;
}

int AllocateByPrinciple15(const std::vector<CoalitionCandidate>& candidates) {
  int best = -1;
  for (int i = 0; i < static_cast<int>(candidates.size()); ++i) {
    if (best < 0) {
      best = i;
      continue;
    }
    const CoalitionCandidate& a = candidates[i];
    const CoalitionCandidate& b = candidates[best];
    // (15): minimise I(t_j) first ...
    if (a.robots.size() != b.robots.size()) {
      if (a.robots.size() < b.robots.size()) best = i;
      continue;
    }
    // ... then maximise u(t_j); a tie goes to the smaller robot set, then the
    // lower leader index, so the choice never depends on candidate order.
    if (a.utility > b.utility + kUtilityTieTolerance) {
      best = i;
      continue;
    }
    if (a.utility < b.utility - kUtilityTieTolerance) continue;
    // Equal utility: the coalition nearer the task's place (not in the paper).
    if (a.distance < b.distance - kUtilityTieTolerance) {
      best = i;
      continue;
    }
    if (a.distance > b.distance + kUtilityTieTolerance) continue;
    if (a.robots != b.robots) {
      if (a.robots < b.robots) best = i;
      continue;
    }
    if (a.leader < b.leader) best = i;
  }
  return best;
}

bool MeetsConstraints(const TaskConstraints& constraints,
                      const std::vector<RobotProfile>& profiles, const std::vector<int>& robots) {
  for (int q = 0; q < static_cast<int>(constraints.needs.size()); ++q) {
    int n = 0;
    for (int r : robots) n += profiles[r].useful[q];
    if (n < constraints.needs[q].count) return false;
  }
  return true;
}

double CoalitionUtility(const TaskConstraints& constraints,
                        const std::vector<RobotProfile>& profiles, int leader,
                        const std::vector<int>& robots) {
  PreliminaryCoalition c;
  c.leader = leader;
  for (int r : robots) {
    if (r != leader) c.followers.push_back(r);
  }
  const SubmittedCoalition sc = RefineCoalition(constraints, profiles, c);
  return sc.submitted ? sc.utility : -1.0;
}

std::vector<int> TaskOrder(const Problem& problem) {
  std::vector<int> order(problem.tasks.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const Task& ta = problem.tasks[a];
    const Task& tb = problem.tasks[b];
    if (ta.priority != tb.priority) return ta.priority > tb.priority;
    if (ta.arrival != tb.arrival) return ta.arrival < tb.arrival;
    if (ta.id != tb.id) return ta.id < tb.id;
    return a < b;
  });
  return order;
}

LeaderFollowerParams ParseLeaderFollowerParams(const Tree& params) {
  LeaderFollowerParams p;
  if (params.is_null()) return p;
  params.CheckKeys({"monitoring_distance", "trace_coalitions", "widen"});
  p.monitoring_distance = ReadMonitoringDistance(params, p.monitoring_distance);
  if (const Tree* node = ParamNode(params, "widen")) p.widen = node->AsBool();
  if (const Tree* node = ParamNode(params, "trace_coalitions")) {
    p.trace_coalitions = node->AsInt(0, 1LL << 40);
  }
  return p;
}

Exhaustive15Params ParseExhaustive15Params(const Tree& params) {
  Exhaustive15Params p;
  if (params.is_null()) return p;
  params.CheckKeys({"monitoring_distance", "scope", "max_pool", "widen"});
  p.monitoring_distance = ReadMonitoringDistance(params, p.monitoring_distance);
  if (const Tree* node = ParamNode(params, "widen")) p.widen = node->AsBool();
  if (const Tree* node = ParamNode(params, "scope")) {
    const std::string scope = node->kind() == Tree::Kind::kString ? node->AsString() : "";
    if (scope == "monitoring") {
      p.scope = Exhaustive15Params::Scope::kMonitoring;
    } else if (scope == "all") {
      p.scope = Exhaustive15Params::Scope::kAll;
    } else {
      throw InputError(ParamPath(*node, "scope"), "monitoring|all", node->Describe());
    }
  }
  if (const Tree* node = ParamNode(params, "max_pool")) {
    p.max_pool = static_cast<int>(node->AsInt(1, 30));
  }
  return p;
}

namespace {

// Every device of every robot grouped by kind, with its attributes in the
// kind's order (Device::Attr, 0 when missing) and its eq. 10 share: built once
// per round, so that B.1 for each task visits only the devices of the kinds
// the task needs, with no kind-name comparisons or attribute look-ups.
class DeviceTable {
 public:
  struct Entry {
    int robot;
    int attr_begin;  // into attrs_
    double utility;  // DeviceUtility(kind, device)
  };

  DeviceTable(const ResourceSpace& space, const std::vector<Robot>& robots)
      : by_kind_(space.kinds.size()) {
    for (int r = 0; r < static_cast<int>(robots.size()); ++r) {
      for (const Device& d : robots[r].devices) {
        const int k = space.KindIndex(d.kind);
        if (k < 0) continue;
        const ResourceKind& kind = space.kinds[k];
        by_kind_[k].push_back({r, static_cast<int>(attrs_.size()), DeviceUtility(kind, d)});
        for (const AttributeSpec& a : kind.attributes) attrs_.push_back(d.Amount(a.name));
      }
    }
  }

  // B.1 for one task into `profiles` (one per robot, reused across tasks so
  // that a 10,000-robot round allocates nothing per task): the same counts,
  // sums and summation order as ProfileRobot, so the figures are identical.
  void Profile(const ResourceSpace& space, const TaskConstraints& constraints,
               std::vector<RobotProfile>& profiles) const {
    const int q_count = static_cast<int>(constraints.needs.size());
    for (RobotProfile& p : profiles) {
      p.useful.assign(q_count, 0);
      p.held.assign(q_count, 0);
      p.utility.assign(q_count, 0.0);
      p.suffix.assign(q_count + 1, 0.0);
    }
    touched_.clear();
    for (int q = 0; q < q_count; ++q) {
      const ResourceConstraint& c = constraints.needs[q];
      const size_t n_attr = space.kinds[c.kind].attributes.size();
      const std::vector<Entry>& entries = by_kind_[c.kind];
      // Entries are in robot order, then device order: u sums a robot's
      // useful devices in the order ProfileRobot does.
      for (size_t i = 0; i < entries.size();) {
        const int r = entries[i].robot;
        RobotProfile& p = profiles[r];
        double u = 0;
        for (; i < entries.size() && entries[i].robot == r; ++i) {
          const Entry& e = entries[i];
          p.held[q] += 1;
          bool useful = true;
          for (size_t l = 0; l < n_attr && useful; ++l) {
            useful = !(attrs_[e.attr_begin + l] < c.min[l]);
          }
          if (!useful) continue;
          p.useful[q] += 1;
          u += e.utility;
        }
        p.utility[q] = c.weight * u;
        touched_.push_back(r);
      }
    }
    // Robots holding none of the needed kinds keep suffix 0, as ProfileRobot's
    // sums of zeros give.
    for (int r : touched_) {
      RobotProfile& p = profiles[r];
      for (int q = q_count - 1; q >= 0; --q) {
        double s = 0;
        for (int qq = q; qq < q_count; ++qq) s += p.utility[qq];
        p.suffix[q] = s;
      }
    }
  }

 private:
  std::vector<std::vector<Entry>> by_kind_;
  std::vector<double> attrs_;
  mutable std::vector<int> touched_;
};

// RobotProfile::to_place for every robot: its distance to the task's place,
// 0 without a pose or a place (the tie rule then changes nothing).
void SetDistancesToPlace(const Problem& problem, const Task& task,
                         std::vector<RobotProfile>& profiles) {
  for (size_t r = 0; r < profiles.size(); ++r) {
    const auto& pose = problem.robots[r].pose;
    profiles[r].to_place =
        task.place && pose ? std::hypot(pose->x - task.place->x, pose->y - task.place->y) : 0.0;
  }
}

// The members' summed distance to the task's place (principle 15's tie rule).
double DistanceToPlace(const std::vector<RobotProfile>& profiles, const std::vector<int>& robots) {
  double sum = 0;
  for (int r : robots) sum += profiles[r].to_place;
  return sum;
}

// The parts both online loops share: serve tasks in TaskOrder, skip what the
// model cannot express, and take the chosen robots out of the pool.
template <typename ServeTask>
Result OnlineLoop(const Problem& problem, ServeTask serve) {
  Result result;
  std::vector<bool> taken(problem.robots.size(), false);
  const DeviceTable devices(problem.space, problem.robots);
  std::vector<RobotProfile> profiles(problem.robots.size());
  for (int t : TaskOrder(problem)) {
    const Task& task = problem.tasks[t];
    const TaskConstraints constraints = BuildTaskConstraints(problem, t);
    if (constraints.needs.empty()) {
      result.unassigned.push_back({t, "task has no device needs, so no key resource (A.1)"});
      continue;
    }
    std::vector<int> available = AvailableRobots(problem, taken);
    std::vector<int> cut_off;
    std::set_intersection(available.begin(), available.end(), task.out_of_reach.begin(),
                          task.out_of_reach.end(), std::back_inserter(cut_off));
    if (!cut_off.empty()) {
      result.trace.push_back({"reach", t, cut_off, "dropped", "no way to the task's place (common check)", 0});
      Drop(available, cut_off);
    }
    const std::vector<int> unfit = RobotLevelUnfit(problem, task, available);
    if (!unfit.empty()) {
      result.trace.push_back({"robot_requires", t, unfit, "dropped",
                              "below the task's robot-level requirement (outside eq. 8; "
                              "common check)", 0});
      Drop(available, unfit);
    }
    std::optional<TaskChecker> checker;
    if (NeedsCommonCheck(task)) checker.emplace(problem, t);
    devices.Profile(problem.space, constraints, profiles);
    SetDistancesToPlace(problem, task, profiles);
    std::optional<Assignment> a =
        serve(t, constraints, available, profiles, checker ? &*checker : nullptr, result);
    if (!a) continue;
    for (int r : a->robots) taken[r] = true;
    result.assignments.push_back(std::move(*a));
  }
  return result;
}

std::string KeyKindName(const Problem& problem, const TaskConstraints& constraints) {
  return KindName(&problem, constraints.needs[0]);
}

// A.1's trace: the leaders, and the robots holding the key kind whose device
// fails eq. 8 (the paper's r_2 for t_2).
void TraceNomination(const Problem& problem, int t, const TaskConstraints& constraints,
                     const std::vector<RobotProfile>& profiles, const std::vector<int>& available,
                     const std::vector<int>& leaders, Result& result) {
  const std::string key = KeyKindName(problem, constraints);
  std::vector<int> unfit;
  for (int r : available) {
    if (profiles[r].held[0] > 0 && profiles[r].useful[0] == 0) unfit.push_back(r);
  }
  if (!leaders.empty()) {
    result.trace.push_back(
        {"A.1", t, leaders, "kept", "leaders: hold a useful " + key + " (key resource)", 0});
  }
  if (!unfit.empty()) {
    result.trace.push_back(
        {"A.1", t, unfit, "dropped", "their " + key + " does not meet the task's minimum (eq. 8)", 0});
  }
}

// The common check (requirements.h) on a submitted coalition of a task that
// asks for more than eq. 8 (NeedsCommonCheck). A coalition that fails it is
// refined: the other members of its preliminary coalition join in
// decreasing eq. 11 utility (lower index on ties) until it passes, within
// max_size; then each one that joined is taken out again if the coalition
// passes without it. False: dropped, with MeetsTask's reason in `why`; true
// with a non-empty `why`: refined, `why` names who joined.
bool RefineForCommonCheck(const Problem& problem, int t, const TaskChecker& checker,
                          const PreliminaryCoalition& c, const std::vector<RobotProfile>& profiles,
                          SubmittedCoalition& sc, std::string& why) {
  why.clear();
  std::vector<int> robots = sc.Robots();
  if (checker.Meets(robots)) return true;
  std::vector<int> pool;
  for (int f : c.followers) {
    if (!std::binary_search(robots.begin(), robots.end(), f)) pool.push_back(f);
  }
  std::sort(pool.begin(), pool.end());
  std::stable_sort(pool.begin(), pool.end(),
                   [&](int a, int b) { return profiles[a].suffix[0] > profiles[b].suffix[0]; });
  const int max_size = problem.tasks[t].max_size;
  std::vector<int> added;
  bool ok = false;
  for (int r : pool) {
    if (max_size > 0 && static_cast<int>(robots.size()) >= max_size) break;
    robots.insert(std::upper_bound(robots.begin(), robots.end(), r), r);
    added.push_back(r);
    if (checker.Meets(robots)) {
      ok = true;
      break;
    }
  }
  if (!ok) {
    MeetsTask(problem, t, sc.Robots(), &why);
    why = "fails the task's common check (" + why + ") and its preliminary coalition cannot mend it";
    return false;
  }
  std::vector<int> kept;
  for (int r : added) {
    std::vector<int> without;
    std::remove_copy(robots.begin(), robots.end(), std::back_inserter(without), r);
    if (checker.Meets(without)) {
      robots = std::move(without);
    } else {
      kept.push_back(r);
    }
  }
  why = "common check: joined";
  for (int r : kept) {
    sc.followers.push_back(r);
    sc.gains.push_back(profiles[r].suffix[0]);
    sc.utility += profiles[r].suffix[0];
    why += " " + problem.robots[r].id;
  }
  return true;
}

// What B.1-B.4 and the common check gave one task's preliminary coalitions
// at one monitoring distance.
struct Submissions {
  std::vector<SubmittedCoalition> submitted;
  std::vector<CoalitionCandidate> candidates;
  std::vector<char> traced;     // by candidate: its coalition within trace_coalitions
  std::map<int, int> failures;  // need index -> preliminary coalitions that lacked it; -1: common check
  size_t preliminary = 0;
};

// B.1-B.4 on each preliminary coalition of task `t` (A.2 at distance `d`),
// then max_size and the common check; the first `trace_coalitions` of them
// traced.
void SubmitCoalitions(const Problem& problem, int t, const TaskConstraints& constraints,
                      const std::vector<RobotProfile>& profiles, const TaskChecker* checker,
                      const std::vector<PreliminaryCoalition>& preliminary, double d,
                      long long trace_coalitions, Result& result, Submissions& out) {
  const Task& task = problem.tasks[t];
  std::vector<SubmittedCoalition>& submitted = out.submitted;
  std::vector<CoalitionCandidate>& candidates = out.candidates;
  submitted.reserve(preliminary.size());
  candidates.reserve(preliminary.size());
  std::map<int, int>& failures = out.failures;
  out.preliminary = preliminary.size();
  // Up to four trace entries per preliminary coalition: reserved, and the
  // texts appended in place, since at 10,000 robots the trace is most of
  // the round's time.
  const long long limit = trace_coalitions;
  const size_t traced_count = std::min(preliminary.size(), static_cast<size_t>(limit));
  const size_t needed = result.trace.size() + 4 * traced_count + 3;
  if (result.trace.capacity() < needed) {
    result.trace.reserve(std::max(needed, 2 * result.trace.capacity()));
  }
  const std::string within = " followers within d = " + Num(d) + " m";
  std::vector<char>& candidate_traced = out.traced;
  candidate_traced.reserve(preliminary.size());
  for (size_t i = 0; i < preliminary.size(); ++i) {
    const PreliminaryCoalition& c = preliminary[i];
    const bool traced = i < traced_count;
    std::vector<TraceEntry>* trace = traced ? &result.trace : nullptr;
    result.stats.generated += 1;
    result.stats.evaluated += 1;
    if (!traced) {
      SubmittedCoalition sc = RefineCoalition(constraints, profiles, c, nullptr, t, &problem);
      if (!sc.submitted) {
        failures[sc.failed_need] += 1;
        continue;
      }
      if (task.max_size > 0 && static_cast<int>(sc.Robots().size()) > task.max_size) continue;
      std::string why;
      if (checker != nullptr && !RefineForCommonCheck(problem, t, *checker, c, profiles, sc, why)) {
        failures[-1] += 1;
        continue;
      }
      std::vector<int> robots = sc.Robots();
      result.stats.feasible += 1;
      result.stats.messages += 1;  // the leader's bid to the server
      const double distance = DistanceToPlace(profiles, robots);
      candidates.push_back({sc.leader, std::move(robots), sc.utility, distance});
      candidate_traced.push_back(0);
      submitted.push_back(std::move(sc));
      continue;
    }
    std::vector<int> members;
    members.reserve(c.followers.size() + 1);
    members.push_back(c.leader);
    members.insert(members.end(), c.followers.begin(), c.followers.end());
    std::string why = "C_";
    why += problem.robots[c.leader].id;
    why += ": ";
    why += std::to_string(c.followers.size());
    why += within;
    result.trace.push_back({"A.2", t, std::move(members), "kept", std::move(why), 0});
    SubmittedCoalition sc = RefineCoalition(constraints, profiles, c, trace, t, &problem);
    if (!sc.submitted) {
      failures[sc.failed_need] += 1;
      continue;
    }
    if (task.max_size > 0 && static_cast<int>(sc.Robots().size()) > task.max_size) {
      result.trace.push_back({"B.4", t, sc.Robots(), "dropped",
                              "larger than the task's max_size " + std::to_string(task.max_size),
                              sc.utility});
      continue;
    }
    if (checker != nullptr) {
      std::string why;
      const bool ok = RefineForCommonCheck(problem, t, *checker, c, profiles, sc, why);
      if (!ok || !why.empty()) {
        result.trace.push_back({"common check", t, sc.Robots(), ok ? "refined" : "dropped",
                                "SC_" + problem.robots[c.leader].id + " " + why, sc.utility});
      }
      if (!ok) {
        failures[-1] += 1;
        continue;
      }
    }
    const std::vector<int> robots = sc.Robots();
    result.stats.feasible += 1;
    result.stats.messages += 1;  // the leader's bid to the server
    candidates.push_back({sc.leader, robots, sc.utility, DistanceToPlace(profiles, robots)});
    candidate_traced.push_back(1);
    submitted.push_back(std::move(sc));
  }
  if (traced_count < preliminary.size()) {
    result.trace.push_back(
        {"A.2", t, {}, "kept",
         std::to_string(preliminary.size() - traced_count) + " more preliminary coalitions (of " +
             std::to_string(preliminary.size()) + ") refined but not traced: trace_coalitions = " +
             std::to_string(limit),
         0});
  }
}

// The diagonal of the bounding box of the robots' poses: a monitoring
// distance beyond it puts every robot with a pose within d of every leader.
double PoseSpan(const Problem& problem, const std::vector<int>& robots) {
  double min_x = std::numeric_limits<double>::infinity(), max_x = -min_x;
  double min_y = min_x, max_y = -min_x;
  for (int r : robots) {
    const auto& pose = problem.robots[r].pose;
    if (!pose) continue;
    min_x = std::min(min_x, pose->x);
    max_x = std::max(max_x, pose->x);
    min_y = std::min(min_y, pose->y);
    max_y = std::max(max_y, pose->y);
  }
  if (!(max_x >= min_x)) return 0;
  return std::hypot(max_x - min_x, max_y - min_y);
}

// Whether a wider monitoring distance may serve task `t` (not in the paper:
// section III forms coalitions within d only and says nothing of a task no
// leader's neighbourhood can serve). Only when the available robots together
// meet every eq. 8 count, so a task the team cannot serve is refused at d as
// before; and only while d does not yet cover every robot of the pool.
bool MayWiden(const TaskConstraints& constraints, const std::vector<RobotProfile>& profiles,
              const std::vector<int>& available, double d, double span) {
  return d <= span && MeetsConstraints(constraints, profiles, available);
}

// A.2's trace entry when d doubles.
TraceEntry WideningEntry(int t, double from, double to) {
  return {"A.2", t, {}, "widened",
          "no coalition formed with members within d = " + Num(from) +
              " m of a leader, and the available robots together meet the constraints: d "
              "doubled to " + Num(to) + " m (not in the paper, which gives no d)",
          0};
}

// The unassigned reason after every preliminary coalition failed.
std::string SubmissionFailure(const Problem& problem, const TaskConstraints& constraints,
                              const std::map<int, int>& failures) {
  std::string reason = "no preliminary coalition submitted (B.3.4):";
  for (const auto& [q, n] : failures) {
    if (q < 0) continue;
    reason += " " + std::to_string(n) + " lacked useful " + KindName(&problem, constraints.needs[q]);
  }
  if (failures.count(-1) > 0) {
    reason += (failures.size() > 1 ? ";" : "") + std::string(" ") +
              std::to_string(failures.at(-1)) +
              " failed the task's common check (locational constraints, requires)";
  }
  if (failures.empty()) reason = "no submitted coalition within the task's max_size";
  return reason;
}

}  // namespace

Result AllocateLeaderFollower(const Problem& problem, const LeaderFollowerParams& params) {
  const double d = params.monitoring_distance;
  // Built over the robots available to the first task that reaches A.2;
  // later tasks see a subset of them.
  std::optional<MonitoringGrid> grid;
  return OnlineLoop(problem, [&](int t, const TaskConstraints& constraints,
                                 const std::vector<int>& available,
                                 const std::vector<RobotProfile>& profiles,
                                 const TaskChecker* checker,
                                 Result& result) -> std::optional<Assignment> {
    // The server announces the task to every available robot.
    result.stats.messages += static_cast<long long>(available.size());
    const std::vector<int> leaders = NominateLeaders(profiles, available);
    TraceNomination(problem, t, constraints, profiles, available, leaders, result);
    if (leaders.empty()) {
      result.unassigned.push_back(
          {t, "no available robot holds a useful " + KeyKindName(problem, constraints) + " (A.1)"});
      return std::nullopt;
    }
    // A.2 on the grid of the round (robots taken by earlier tasks skipped).
    if (!grid) grid.emplace(problem, available, d);
    std::vector<char> taken(problem.robots.size(), 1);
    for (int r : available) taken[r] = 0;
    std::vector<PreliminaryCoalition> preliminary(leaders.size());
    for (size_t i = 0; i < leaders.size(); ++i) {
      preliminary[i].leader = leaders[i];
      grid->Followers(problem, leaders[i], &taken, preliminary[i].followers);
    }
    Submissions s;
    SubmitCoalitions(problem, t, constraints, profiles, checker, preliminary, d,
                     params.trace_coalitions, result, s);
    // No coalition at d: d doubles while the team could serve the task and d
    // does not cover the whole pool yet.
    double used = d;
    if (s.candidates.empty() && params.widen) {
      const double span = PoseSpan(problem, available);
      while (s.candidates.empty() && MayWiden(constraints, profiles, available, used, span)) {
        result.trace.push_back(WideningEntry(t, used, 2 * used));
        used *= 2;
        s = Submissions{};
        SubmitCoalitions(problem, t, constraints, profiles, checker,
                         FormPreliminaryCoalitions(problem, leaders, available, used), used,
                         params.trace_coalitions, result, s);
      }
    }
    const std::vector<SubmittedCoalition>& submitted = s.submitted;
    const std::vector<CoalitionCandidate>& candidates = s.candidates;
    const std::vector<char>& candidate_traced = s.traced;
    const int win = AllocateByPrinciple15(candidates);
    if (win < 0) {
      std::string reason = SubmissionFailure(problem, constraints, s.failures);
      if (used > d) reason += " (d widened to " + Num(used) + " m)";
      result.unassigned.push_back({t, reason});
      return std::nullopt;
    }
    for (int i = 0; i < static_cast<int>(candidates.size()); ++i) {
      const CoalitionCandidate& c = candidates[i];
      if (i != win && !candidate_traced[i]) continue;
      std::string why;
      if (i == win) {
        why = "smallest (" + std::to_string(c.robots.size()) + " robots), then largest utility";
      } else if (c.robots.size() > candidates[win].robots.size()) {
        why = "larger (" + std::to_string(c.robots.size()) + " robots)";
      } else if (c.utility < candidates[win].utility - kUtilityTieTolerance) {
        why = "same size, lower utility";
      } else if (c.distance > candidates[win].distance + kUtilityTieTolerance) {
        why = "tie on size and utility: farther from the task's place";
      } else {
        why = "tie on size and utility: lower robot set / leader index wins";
      }
      std::string text = "SC_";
      text += problem.robots[c.leader].id;
      text += ": ";
      text += why;
      result.trace.push_back({"(15)", t, c.robots, i == win ? "selected" : "dropped",
                              std::move(text), c.utility});
    }
    const SubmittedCoalition& sc = submitted[win];
    Assignment a;
    a.task = t;
    a.robots = candidates[win].robots;
    a.score = sc.utility;
    a.score_name = "utility";
    a.leader = sc.leader;
    a.details["leader_utility"] = sc.leader_utility;
    a.details["preliminary_coalitions"] = static_cast<double>(s.preliminary);
    a.details["submitted_coalitions"] = static_cast<double>(candidates.size());
    return a;
  });
}

namespace {

// Calls visit(combo) for every ascending combination of `size` elements of
// `pool`, in lexicographic order.
template <typename Visit>
void ForEachCombination(const std::vector<int>& pool, int size, Visit visit) {
  const int n = static_cast<int>(pool.size());
  if (size < 0 || size > n) return;
  std::vector<int> idx(size);
  std::iota(idx.begin(), idx.end(), 0);
  std::vector<int> combo(size);
  while (true) {
    for (int i = 0; i < size; ++i) combo[i] = pool[idx[i]];
    visit(combo);
    int i = size - 1;
    while (i >= 0 && idx[i] == n - size + i) --i;
    if (i < 0) return;
    ++idx[i];
    for (int j = i + 1; j < size; ++j) idx[j] = idx[j - 1] + 1;
  }
}

// The members a coalition led by each leader may draw on: within d of it
// (the eq. 12-13 structure) or, for scope all, every other available robot.
std::vector<PreliminaryCoalition> MemberPools(const Problem& problem, const std::vector<int>& leaders,
                                              const std::vector<int>& available, bool monitoring,
                                              double d) {
  if (monitoring) return FormPreliminaryCoalitions(problem, leaders, available, d);
  std::vector<PreliminaryCoalition> pools;
  for (int l : leaders) {
    PreliminaryCoalition c;
    c.leader = l;
    for (int r : available) {
      if (r != l) c.followers.push_back(r);
    }
    pools.push_back(std::move(c));
  }
  return pools;
}

// exhaustive-15's search for task t over `pools`: sizes upwards, and (15)
// among the feasible coalitions of the first size that has one. Without one,
// nullopt and `reason`; `too_large` when a pool exceeds max_pool.
std::optional<Assignment> SmallestFeasible(const Problem& problem, int t,
                                           const TaskConstraints& constraints,
                                           const std::vector<RobotProfile>& profiles,
                                           const TaskChecker* checker,
                                           const std::vector<PreliminaryCoalition>& pools,
                                           const Exhaustive15Params& params, Result& result,
                                           std::string& reason, bool& too_large) {
  const Task& task = problem.tasks[t];
  const bool monitoring = params.scope == Exhaustive15Params::Scope::kMonitoring;
  int largest_pool = 0;
  for (const PreliminaryCoalition& c : pools) {
    largest_pool = std::max(largest_pool, static_cast<int>(c.followers.size()));
  }
  if (largest_pool > params.max_pool) {
    too_large = true;
    reason = "a leader has " + std::to_string(largest_pool) + " candidate members, more than max_pool " +
             std::to_string(params.max_pool);
    return std::nullopt;
  }
  int max_size = largest_pool + 1;
  if (task.max_size > 0) max_size = std::min(max_size, task.max_size);
  struct Best {
    double utility = -1;
    int leader = -1;
    bool feasible = false;
  };
  long long checked_out = 0;  // met eq. 8 but failed the common check
  auto trace_checked_out = [&] {
    if (checked_out == 0) return;
    result.trace.push_back({"common check", t, {}, "dropped",
                            std::to_string(checked_out) +
                                " coalitions met eq. 8 but failed the task's common check "
                                "(locational constraints, requires)",
                            0});
  };
  for (int size = 1; size <= max_size; ++size) {
    // Every coalition of this size once, with its best leader: a map keyed
    // by the sorted robot set, so the outcome is independent of which
    // leader's pool produced it first.
    std::map<std::vector<int>, Best> seen;
    for (const PreliminaryCoalition& pool : pools) {
      ForEachCombination(pool.followers, size - 1, [&](const std::vector<int>& combo) {
        std::vector<int> robots = combo;
        robots.insert(std::upper_bound(robots.begin(), robots.end(), pool.leader), pool.leader);
        auto [it, fresh] = seen.try_emplace(robots);
        Best& b = it->second;
        if (fresh) {
          result.stats.generated += 1;
          b.feasible = MeetsConstraints(constraints, profiles, robots);
          // Beyond eq. 8: the common check drops the coalition.
          if (b.feasible && checker != nullptr && !checker->Meets(robots)) {
            b.feasible = false;
            ++checked_out;
          }
          if (b.feasible) result.stats.feasible += 1;
        }
        if (!b.feasible) return;
        result.stats.evaluated += 1;
        const double u = CoalitionUtility(constraints, profiles, pool.leader, robots);
        // Leaders are visited in ascending order: equal utility keeps the lower one.
        if (u > b.utility + kUtilityTieTolerance) {
          b.utility = u;
          b.leader = pool.leader;
        }
      });
    }
    std::vector<CoalitionCandidate> candidates;
    for (const auto& [robots, b] : seen) {
      if (b.feasible) {
        candidates.push_back({b.leader, robots, b.utility, DistanceToPlace(profiles, robots)});
      }
    }
    if (candidates.empty()) continue;
    trace_checked_out();
    const int win = AllocateByPrinciple15(candidates);
    const CoalitionCandidate& c = candidates[win];
    result.trace.push_back({"(15)", t, c.robots, "selected",
                            "best of " + std::to_string(candidates.size()) +
                                " feasible coalitions of the smallest size " +
                                std::to_string(size) + " (leader " +
                                problem.robots[c.leader].id + ")",
                            c.utility});
    Assignment a;
    a.task = t;
    a.robots = c.robots;
    a.score = c.utility;
    a.score_name = "utility";
    a.leader = c.leader;
    a.details["smallest_feasible"] = static_cast<double>(candidates.size());
    return a;
  }
  trace_checked_out();
  reason = std::string("no coalition of the available robots meets the constraints") +
           (monitoring ? " with every member within d of a leader" : "") +
           (checked_out > 0
                ? " (" + std::to_string(checked_out) + " met eq. 8 but failed the common check)"
                : "");
  return std::nullopt;
}

}  // namespace

Result AllocateExhaustive15(const Problem& problem, const Exhaustive15Params& params) {
  const bool monitoring = params.scope == Exhaustive15Params::Scope::kMonitoring;
  return OnlineLoop(problem, [&](int t, const TaskConstraints& constraints,
                                 const std::vector<int>& available,
                                 const std::vector<RobotProfile>& profiles,
                                 const TaskChecker* checker,
                                 Result& result) -> std::optional<Assignment> {
    const std::vector<int> leaders = NominateLeaders(profiles, available);
    TraceNomination(problem, t, constraints, profiles, available, leaders, result);
    if (leaders.empty()) {
      result.unassigned.push_back(
          {t, "no available robot holds a useful " + KeyKindName(problem, constraints) + " (A.1)"});
      return std::nullopt;
    }
    double d = params.monitoring_distance;
    std::string reason;
    bool too_large = false;
    std::optional<Assignment> a =
        SmallestFeasible(problem, t, constraints, profiles, checker,
                         MemberPools(problem, leaders, available, monitoring, d), params, result,
                         reason, too_large);
    // As leader-follower's: d doubles while the team could serve the task.
    if (!a && monitoring && params.widen && !too_large) {
      const double span = PoseSpan(problem, available);
      while (!a && !too_large && MayWiden(constraints, profiles, available, d, span)) {
        result.trace.push_back(WideningEntry(t, d, 2 * d));
        d *= 2;
        a = SmallestFeasible(problem, t, constraints, profiles, checker,
                             MemberPools(problem, leaders, available, monitoring, d), params,
                             result, reason, too_large);
      }
      if (!a && d > params.monitoring_distance) reason += " (d widened to " + Num(d) + " m)";
    }
    if (!a) result.unassigned.push_back({t, reason});
    return a;
  });
}

namespace {

// A task Chen et al.'s model reads with no device need but which states a
// requirement vector (Ren et al.'s tasks: allocation/README.md, "One task,
// every method").
bool VectorOnly(const Task& task) {
  if (!task.needs.empty()) return false;
  const auto positive = [](double v) { return v > 0; };
  return std::any_of(task.coalition_requires.begin(), task.coalition_requires.end(), positive) ||
         std::any_of(task.robot_requires.begin(), task.robot_requires.end(), positive);
}

// What a vector-only task asks of dimension d: its coalition value, else its
// robot-level one (0: nothing).
double Asked(const Task& task, size_t d) {
  if (d < task.coalition_requires.size() && task.coalition_requires[d] > 0) {
    return task.coalition_requires[d];
  }
  return d < task.robot_requires.size() ? task.robot_requires[d] : 0.0;
}

// Whether the task's coalition requirement on dimension d is a sum.
bool Summed(const ResourceSpace& space, const Task& task, size_t d) {
  return space.dimensions[d].combine == Combine::kSum && d < task.coalition_requires.size() &&
         task.coalition_requires[d] > 0;
}

double Value(const Robot& robot, size_t d) {
  return d < robot.resources.size() ? robot.resources[d] : 0.0;
}

// The fewest robots of the team whose values of dimension d sum to `need`
// (at least 1): a lower bound on the members of any coalition that meets a
// summed requirement, as the roles' counts are (allocation/README.md).
int FewestToSum(const Problem& problem, size_t d, double need) {
  std::vector<double> values;
  for (const Robot& r : problem.robots) values.push_back(Value(r, d));
  std::sort(values.rbegin(), values.rend());
  double sum = 0;
  int n = 0;
  for (double v : values) {
    if (sum >= need || v <= 0) break;
    sum += v;
    ++n;
  }
  return std::max(n, 1);
}

// One dimension as a device kind of one functional element of the same name
// (eq. 1-4), held once by every robot with a positive value. Its maximum
// (p_l)_k is the dimension's declared max, else the team's largest value;
// its rarity the number of robots meeting `strictest`, the strictest minimum
// any task asks of it (fewer: rarer; A.1's key resource is the rarest
// dimension the vector asks for). Returns the kind's index.
int AddVectorKind(Problem& view, size_t d, double strictest) {
  const ResourceSpace::Dimension& dim = view.space.dimensions[d];
  double largest = 0;
  int meeting = 0;
  for (const Robot& r : view.robots) {
    largest = std::max(largest, Value(r, d));
    if (Value(r, d) > 0 && Value(r, d) >= strictest) ++meeting;
  }
  ResourceKind kind;
  // A name a declared kind has already (a count dimension of the device form).
  kind.name = view.space.KindIndex(dim.name) < 0 ? dim.name : dim.name + " (vector)";
  kind.rarity = meeting;
  kind.attributes.push_back({kind.name, dim.max > 0 ? dim.max : (largest > 0 ? largest : 1.0), dim.combine});
  for (Robot& r : view.robots) {
    if (Value(r, d) > 0) r.devices.push_back({kind.name, "vector." + dim.name, {{kind.name, Value(r, d)}}});
  }
  view.space.kinds.push_back(std::move(kind));
  return static_cast<int>(view.space.kinds.size()) - 1;
}

// The kind index per dimension some vector-only task asks for (-1: none).
std::vector<int> AddVectorKinds(Problem& view) {
  const size_t dims = view.space.dimensions.size();
  std::vector<double> strictest(dims, -1);  // -1: not asked
  for (const Task& t : view.tasks) {
    if (!VectorOnly(t)) continue;
    for (size_t d = 0; d < dims; ++d) {
      const double v = Asked(t, d);
      if (v > 0) strictest[d] = std::max(strictest[d], Summed(view.space, t, d) ? 0.0 : v);
    }
  }
  std::vector<int> kind_of(dims, -1);
  for (size_t d = 0; d < dims; ++d) {
    if (strictest[d] >= 0) kind_of[d] = AddVectorKind(view, d, strictest[d]);
  }
  return kind_of;
}

// `problem` with every vector-only task given device needs of the kinds
// AddVectorKinds makes, one per asked dimension: a device of at least the
// asked value (a max or min dimension: some member, resp. every member,
// reaches it; the common check judges every member), or, for a summed
// coalition requirement, FewestToSum devices of any value (the common check
// judges the sum). lambda = 1 for each: the vector gives no weights.
Problem WithVectorViews(const Problem& problem) {
  Problem view = problem;
  const std::vector<int> kind_of = AddVectorKinds(view);
  for (Task& t : view.tasks) {
    if (!VectorOnly(t)) continue;
    for (size_t d = 0; d < kind_of.size(); ++d) {
      const double v = Asked(t, d);
      if (v <= 0 || kind_of[d] < 0) continue;
      Need need;
      need.kind = view.space.kinds[kind_of[d]].name;
      need.slot = need.kind;
      if (Summed(view.space, t, d)) {
        need.count = FewestToSum(problem, d, v);
      } else {
        need.min[need.kind] = v;
      }
      t.needs.push_back(std::move(need));
    }
  }
  return view;
}

// The problem as Chen et al.'s model reads it: tasks with roles in their
// device form, vector-only tasks through their dimensions. No copy when
// neither applies (a 10,000-robot round).
template <typename Allocate>
Result ChenView(const Problem& problem, Allocate allocate) {
  const Problem* p = &problem;
  std::optional<Problem> devices;
  if (HasRoleTasks(problem)) p = &devices.emplace(WithDeviceViews(problem));
  if (std::any_of(p->tasks.begin(), p->tasks.end(), VectorOnly)) {
    return allocate(WithVectorViews(*p));
  }
  return allocate(*p);
}

class LeaderFollowerMethod : public Method {
 public:
  Result Allocate(const Problem& problem, const Tree& params) const override {
    const LeaderFollowerParams p = ParseLeaderFollowerParams(params);
    return ChenView(problem, [&](const Problem& view) { return AllocateLeaderFollower(view, p); });
  }
};

class Exhaustive15Method : public Method {
 public:
  Result Allocate(const Problem& problem, const Tree& params) const override {
    const Exhaustive15Params p = ParseExhaustive15Params(params);
    return ChenView(problem, [&](const Problem& view) { return AllocateExhaustive15(view, p); });
  }
};

}  // namespace

void RegisterLeaderFollower(Registry& registry) {
  registry.Register(
      {"leader-follower",
       "Chen et al. 2011: leaders hold the key resource, followers within the monitoring "
       "distance, refinement B.1-B.4, smallest coalition then largest utility (15)",
       {{"monitoring_distance", "number", "3", "d > 0",
         "A.2 monitoring distance d [m]: followers lie closer than d to their leader"},
        {"trace_coalitions", "integer", "200", ">= 0",
         "per task, how many preliminary coalitions get their own A.2-B.4 and (15) trace "
         "entries (the rest are counted in one entry; the selection is always traced)"},
        {"widen", "bool", "true", "true|false",
         "no coalition within d although the available robots meet the task: d doubles until "
         "one forms or d covers them all (not in the paper)"}},
       [] { return std::make_unique<LeaderFollowerMethod>(); },
       [](const Problem&, const Tree& params) { ParseLeaderFollowerParams(params); }});
  registry.Register(
      {"exhaustive-15",
       "Chen et al. 2011 section V comparison: every feasible coalition, allocated by "
       "principle (15)",
       {{"monitoring_distance", "number", "3", "d > 0",
         "with scope monitoring: members lie closer than d [m] to a leader"},
        {"scope", "enum", "monitoring", "monitoring|all",
         "monitoring: leader-follower coalitions only (the paper's comparison); all: every subset"},
        {"max_pool", "integer", "20", "[1, 30]",
         "a leader with more candidate members leaves the task unassigned (2^n search)"},
        {"widen", "bool", "true", "true|false",
         "scope monitoring: no feasible coalition within d although the available robots meet "
         "the task: d doubles until one is found or d covers them all (not in the paper)"}},
       [] { return std::make_unique<Exhaustive15Method>(); },
       [](const Problem&, const Tree& params) { ParseExhaustive15Params(params); }});
}

}  // namespace coalesce::allocation
