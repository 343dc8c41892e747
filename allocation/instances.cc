#include "allocation/instances.h"

#include "allocation/task_views.h"

#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <string>

#include "allocation/visibility.h"

namespace coalesce::allocation {
namespace {

// SplitMix64: tiny, seedable, identical everywhere.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed * 0x9E3779B97F4A7C15ULL + 0x632BE59BD9B4E019ULL) {}
  std::uint64_t Next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  // Uniform in [lo, hi].
  int Int(int lo, int hi) { return lo + static_cast<int>(Next() % static_cast<std::uint64_t>(hi - lo + 1)); }
  // Uniform in [0, 1), 53 bits.
  double Unit() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  double Real(double lo, double hi) { return lo + (hi - lo) * Unit(); }
  bool Chance(double p) { return Unit() < p; }

 private:
  std::uint64_t state_;
};

struct KindSpec {
  const char* kind;
  int rarity;
  std::vector<std::pair<const char*, Combine>> attrs;
  std::vector<std::pair<double, double>> ranges;  // per attribute
};

const std::vector<KindSpec>& Kinds() {
  static const std::vector<KindSpec> kinds = {
      {"arm", 1, {{"lift", Combine::kSum}}, {{1, 8}}},
      {"laser", 2, {{"range", Combine::kMax}, {"fov", Combine::kMax}}, {{2, 8}, {90, 270}}},
      {"bumper", 3, {{"push", Combine::kSum}}, {{4, 20}}},
      {"fiducial", 3, {{"range", Combine::kMax}, {"fov", Combine::kMax}}, {{2, 4}, {90, 180}}},
      {"camera", 4, {{"range", Combine::kMax}, {"fov", Combine::kMax}}, {{2, 6}, {40, 120}}},
      {"gps", 5, {{"accuracy", Combine::kMin}}, {{0.5, 3}}},
  };
  return kinds;
}

double Round1(double v) { return std::round(v * 10) / 10; }

void AssignGroups(const InstanceOptions& o, Rng& rng, std::vector<Robot>& robots) {
  if (o.group_depth <= 0) return;
  // Bottom-layer groups of random sizes; each higher layer joins 2-4 groups.
  std::vector<int> bottom(robots.size());
  int g = 0, left = 0;
  for (size_t i = 0; i < robots.size(); ++i) {
    if (left == 0) {
      left = rng.Int(o.group_min, std::max(o.group_min, o.group_max));
      if (i > 0) ++g;
    }
    bottom[i] = g;
    --left;
  }
  for (size_t i = 0; i < robots.size(); ++i) {
    std::vector<int> ids(o.group_depth);
    int id = bottom[i];
    for (int layer = o.group_depth - 1; layer >= 0; --layer) {
      ids[layer] = id;
      id /= 3;
    }
    robots[i].group.clear();
    for (int layer = 0; layer < o.group_depth; ++layer) {
      robots[i].group.push_back("m" + std::to_string(layer + 1) + "_" + std::to_string(ids[layer]));
    }
  }
}

// `via`: a teammate's fiducial, camera or laser may supply it.
InfoNeed Info(const char* what, std::vector<std::string> sources, bool via = false) {
  return InfoNeed{what, std::move(sources),
                  via ? std::vector<std::string>{"fiducial", "camera", "laser"} : std::vector<std::string>{}};
}

// One task of a built-in type, with the role counts drawn: the role tables
// of behaviors/ (box_push pushers, navigate leader and followers, forage
// foragers, sentry guards, find_entity seeker).
void DrawRoles(Rng& rng, Task& t) {
  const std::vector<std::string> sees = {"fiducial", "camera", "laser"};
  const std::vector<std::string> pose = {"gps", "odometry"};
  switch (rng.Int(0, 4)) {
    case 0: {
      t.type = "box_push";
      Role pusher{"pusher", rng.Int(1, 3), {Need{"", "bumper", 1, {}, 1}}, {}};
      if (rng.Chance(0.5)) pusher.needs[0].min["push"] = Round1(rng.Real(4, 10));
      pusher.info = {Info("target_pose", sees), Info("own_pose", pose)};
      t.roles = {pusher};
      break;
    }
    case 1:
      t.type = "navigate";
      t.roles = {Role{"leader", 1, {}, {Info("own_pose", pose)}},
                 Role{"follower", rng.Int(0, 2), {}, {Info("own_pose", pose, true)}}};
      if (t.roles[1].count == 0) t.roles.pop_back();
      break;
    case 2:
      t.type = "forage";
      t.roles = {Role{"forager", rng.Int(1, 2), {}, {Info("entity_pose", {"camera"}),
                                                      Info("own_pose", pose)}}};
      break;
    case 3:
      t.type = "sentry";
      t.roles = {Role{"guard", rng.Int(1, 2), {}, {Info("entity_pose", {"laser", "camera", "fiducial"}),
                                                    Info("own_pose", pose)}}};
      break;
    default:
      t.type = "find_entity";
      t.roles = {Role{"seeker", 1, {}, {Info("entity_pose", sees), Info("own_pose", pose)}}};
  }
}

// The needs DeriveNeedsFromRoles gives (task_views.h): every kind they name
// is declared in the roles' resource space.
void NeedsFromRoles(Task& t) { RoleNeeds(t, &t.needs, &t.constraints); }

int RoleInstances(const Task& t) {
  int n = 0;
  for (const Role& r : t.roles) n += r.count;
  return n;
}

}  // namespace

Problem RandomInstance(const InstanceOptions& o, std::uint64_t seed) {
  Rng rng(seed);
  Problem p;
  p.name = std::string(o.device_form ? "random_device_" : "random_plain_") + std::to_string(seed);
  if (o.device_form) {
    for (const KindSpec& k : Kinds()) {
      ResourceKind kind{k.kind, k.rarity, {}};
      for (size_t a = 0; a < k.attrs.size(); ++a) {
        kind.attributes.push_back({k.attrs[a].first, k.ranges[a].second, k.attrs[a].second});
      }
      p.space.kinds.push_back(kind);
    }
    if (o.roles) {
      p.space.kinds.push_back({"odometry", 6, {}});
      p.space.kinds.push_back({"comm", 6, {{"range", 20, Combine::kMax}}});
    }
  } else {
    p.space.dimensions = {{"lift", Combine::kSum, 10},
                          {"push", Combine::kSum, 20},
                          {"range", Combine::kMax, 8},
                          {"accuracy", Combine::kMin, 3}};
  }
  FinishResourceSpace(p.space);

  // The catalogue, drawn from its own stream so that the default
  // (robot_types = 0) draws exactly what it always did.
  std::vector<std::vector<Device>> catalogue;
  if (o.device_form && o.robot_types > 0) {
    Rng types_rng(seed ^ 0x7E57C0DEULL);
    for (int k = 0; k < o.robot_types; ++k) {
      std::vector<Device> devices;
      const int n_devices = types_rng.Int(1, 3);
      for (int d = 0; d < n_devices; ++d) {
        const KindSpec& ks = Kinds()[types_rng.Int(0, static_cast<int>(Kinds().size()) - 1)];
        Device dev;
        dev.kind = ks.kind;
        dev.name = ks.kind + std::string("_") + std::to_string(d + 1);
        for (size_t a = 0; a < ks.attrs.size(); ++a) {
          dev.attributes[ks.attrs[a].first] =
              Round1(types_rng.Real(ks.ranges[a].first, ks.ranges[a].second));
        }
        devices.push_back(dev);
      }
      catalogue.push_back(devices);
    }
  }
  for (int i = 0; i < o.robots; ++i) {
    Robot r;
    r.id = "r" + std::to_string(i + 1);
    r.busy = rng.Chance(o.busy_fraction);
    r.pose = Position{Round1(rng.Real(0, o.arena)), Round1(rng.Real(0, o.arena)),
                      Round1(rng.Real(-std::numbers::pi, std::numbers::pi))};
    if (o.device_form) {
      const int n_devices = rng.Int(1, 3);
      r.type = "type" + std::to_string(rng.Int(1, 4));
      for (int d = 0; d < n_devices; ++d) {
        const KindSpec& k = Kinds()[rng.Int(0, static_cast<int>(Kinds().size()) - 1)];
        Device dev;
        dev.kind = k.kind;
        dev.name = k.kind + std::string("_") + std::to_string(d + 1);
        for (size_t a = 0; a < k.attrs.size(); ++a) {
          dev.attributes[k.attrs[a].first] = Round1(rng.Real(k.ranges[a].first, k.ranges[a].second));
        }
        r.devices.push_back(dev);
      }
      if (!catalogue.empty()) {
        // The robot's own draws above keep the stream aligned; the type replaces them.
        const int k = static_cast<int>(rng.Next() % catalogue.size());
        r.type = "type" + std::to_string(k + 1);
        r.devices = catalogue[k];
      }
      if (o.roles) {
        // Their own stream, so the device draws stay those of roles = false.
        Rng extras(seed ^ (0x0D0E7ULL + 977ULL * static_cast<std::uint64_t>(i)));
        if (extras.Chance(0.6)) r.devices.push_back({"odometry", "odometry_1", {}});
        if (extras.Chance(0.5)) r.devices.push_back({"comm", "comm_1", {{"range", 10}}});
      }
      DeriveRobotResources(p.space, r);
    } else {
      r.type = "plain";
      r.resources = {Round1(rng.Real(0, 5)), Round1(rng.Real(0, 10)), Round1(rng.Real(1, 8)),
                     Round1(rng.Real(0.5, 3))};
    }
    p.robots.push_back(r);
  }
  AssignGroups(o, rng, p.robots);

  const size_t dims = p.space.dimensions.size();
  for (int j = 0; j < o.tasks; ++j) {
    Task t;
    t.id = "t" + std::to_string(j + 1);
    t.value = rng.Int(1, 10) * 10;
    t.priority = rng.Int(0, 2);
    t.place = Position{Round1(rng.Real(0, o.arena)), Round1(rng.Real(0, o.arena)), 0};
    if (o.device_form && o.roles) {
      DrawRoles(rng, t);
      NeedsFromRoles(t);
    } else if (o.device_form) {
      const int n_needs = rng.Int(1, 3);
      std::vector<std::string> slot_names;
      for (int k = 0; k < n_needs; ++k) {
        const KindSpec& ks = Kinds()[rng.Int(1, static_cast<int>(Kinds().size()) - 1)];
        Need need;
        need.kind = ks.kind;
        need.weight = Round1(rng.Real(0.2, 1.0));
        if (rng.Chance(0.5)) {
          need.slot = "s" + std::to_string(k + 1);
          slot_names.push_back(need.slot);
        } else {
          need.count = rng.Int(1, 2);
        }
        if (rng.Chance(0.5)) {
          const size_t a = static_cast<size_t>(rng.Int(0, static_cast<int>(ks.attrs.size()) - 1));
          need.min[ks.attrs[a].first] =
              Round1(ks.ranges[a].first + 0.4 * (ks.ranges[a].second - ks.ranges[a].first) *
                                              rng.Unit());
        }
        t.needs.push_back(need);
      }
      if (o.constraints && slot_names.size() >= 2 && rng.Chance(0.6)) {
        Constraint c;
        c.kind = rng.Chance(0.3) ? Constraint::Kind::kSame : Constraint::Kind::kDifferent;
        c.slots = {slot_names[0], slot_names[1]};
        t.constraints.push_back(c);
      }
    }
    if (o.vectors && rng.Chance(o.device_form ? 0.3 : 1.0)) {
      t.coalition_requires.assign(dims, 0);
      // One to two summed dimensions: what a coalition of a few robots can meet.
      const int n_req = rng.Int(1, 2);
      for (int k = 0; k < n_req; ++k) {
        const int d = rng.Int(0, static_cast<int>(dims) - 1);
        if (p.space.dimensions[d].combine != Combine::kSum) continue;
        t.coalition_requires[d] = Round1(rng.Real(1, o.device_form ? 3 : 12));
      }
    }
    if (o.vectors && rng.Chance(0.2)) {
      t.robot_requires.assign(dims, 0);
      const int d = rng.Int(0, static_cast<int>(dims) - 1);
      if (p.space.dimensions[d].combine == Combine::kMax) t.robot_requires[d] = 1;
    }
    if (rng.Chance(0.3)) t.max_size = rng.Int(2, 4);
    if (t.max_size > 0 && t.max_size < RoleInstances(t)) t.max_size = RoleInstances(t);
    p.tasks.push_back(t);
  }
  p.visibility = std::make_shared<GeometricVisibility>(p.robots);
  ValidateProblem(p);
  return p;
}

ExplicitProblem RandomExplicitInstance(int n_agents, int n_tasks, bool partition,
                                       std::uint64_t seed, double lo, double hi,
                                       bool superadditive) {
  Rng rng(seed);
  ExplicitProblem p;
  p.n_agents = n_agents;
  p.n_tasks = n_tasks;
  p.partition = partition;
  const size_t rows = size_t{1} << n_agents;
  p.values.assign(rows, std::vector<double>(n_tasks, 0.0));
  for (size_t c = 0; c < rows; ++c) {
    const int size = __builtin_popcountll(c);
    for (int t = 0; t < n_tasks; ++t) {
      double v = rng.Real(lo, hi);
      if (superadditive && c != 0) v += size * (hi - lo);
      p.values[c][t] = v;
    }
  }
  return p;
}

}  // namespace coalesce::allocation
