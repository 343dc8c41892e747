#include "allocation/iq_schemas.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace coalesce::allocation {

namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
}  // namespace

std::string InformationInstance::ToString() const {
  std::string s = type + "(";
  for (size_t i = 0; i < referents.size(); ++i) s += (i ? "," : "") + referents[i];
  return s + ")@" + location;
}

const std::vector<InformationType>& NavigationInformationTypes() {
  static const std::vector<InformationType> types = {{"F_G", 1}, {"F_R", 2}};
  return types;
}

const char* SchemaKindName(SchemaKind kind) {
  switch (kind) {
    case SchemaKind::kEnvironmentalSensor: return "ES";
    case SchemaKind::kPerceptual: return "PS";
    case SchemaKind::kReduction: return "RPS";
    case SchemaKind::kCommunication: return "CS";
    case SchemaKind::kMotor: return "MS";
  }
  return "?";
}

const Schema* SchemaLibrary::FindMotor(const std::string& name) const {
  for (const Schema& s : schemas) {
    if (s.kind == SchemaKind::kMotor && s.name == name) return &s;
  }
  return nullptr;
}

SchemaLibrary SchemaLibrary::Navigation(const SchemaCosts& c) {
  auto fg = [](std::string x, std::string at) { return InformationInstance{"F_G", {x}, at}; };
  auto fr = [](std::string y, std::string x, std::string at) {
    return InformationInstance{"F_R", {y, x}, at};
  };
  SchemaLibrary lib;
  // Perceptual schemas on environmental sensors; each activation also
  // activates its ES, so the ES cost is folded in.
  lib.schemas.push_back({"PS:gps-localization", SchemaKind::kPerceptual, "gps", {}, fg("s", "s"),
                         "", c.sensor + c.perceptual});
  lib.schemas.push_back({"EPS:fiducial", SchemaKind::kPerceptual, "fiducial", {},
                         fr("X", "s", "s"), "X", c.sensor + c.perceptual});
  lib.schemas.push_back({"EPS:camera", SchemaKind::kPerceptual, "camera", {}, fr("X", "s", "s"),
                         "X", c.sensor + c.perceptual});
  // Table I.
  lib.schemas.push_back({"RPS:global+relative=>global", SchemaKind::kReduction, "",
                         {fg("X", "s"), fr("s", "X", "s")}, fg("s", "s"), "", c.reduction});
  lib.schemas.push_back({"RPS:relative=>relative", SchemaKind::kReduction, "", {fr("Y", "X", "s")},
                         fr("X", "Y", "s"), "", c.reduction});
  // Communication: information travels from a robot it is about.
  lib.schemas.push_back({"CS:F_G", SchemaKind::kCommunication, "comm", {fg("X", "X")},
                         fg("X", "s"), "", c.communication});
  lib.schemas.push_back({"CS:F_R-from-observed", SchemaKind::kCommunication, "comm",
                         {fr("Y", "X", "Y")}, fr("Y", "X", "s"), "", c.communication});
  lib.schemas.push_back({"CS:F_R-from-observer", SchemaKind::kCommunication, "comm",
                         {fr("Y", "X", "X")}, fr("Y", "X", "s"), "", c.communication});
  // Motor schemas: the task behaviors. Both need the robot's own global position.
  lib.schemas.push_back({"go_to_goal", SchemaKind::kMotor, "", {fg("s", "s")}, std::nullopt, "",
                         c.motor});
  lib.schemas.push_back({"localize", SchemaKind::kMotor, "", {fg("s", "s")}, std::nullopt, "",
                         c.motor});
  return lib;
}

int SolutionSpace::CountKind(SolutionNode::Kind kind) const {
  int n = 0;
  for (const SolutionNode& node : nodes) n += node.kind == kind ? 1 : 0;
  return n;
}

namespace {

// Renames symbols by order of first appearance (referents, then location), so
// that F_G(X1)@X1 and F_G(self)@self compare equal.
InformationInstance Canonical(const InformationInstance& info) {
  std::map<std::string, std::string> names;
  auto rename = [&](const std::string& s) {
    auto it = names.find(s);
    if (it != names.end()) return it->second;
    std::string n = "v" + std::to_string(names.size());
    names[s] = n;
    return n;
  };
  InformationInstance out{info.type, {}, ""};
  for (const std::string& r : info.referents) out.referents.push_back(rename(r));
  out.location = rename(info.location);
  return out;
}

// Unifies a schema's output pattern with a tree instance: each schema symbol
// binds one tree symbol, distinct symbols bind distinct ones.
bool Unify(const InformationInstance& pattern, const InformationInstance& target,
           std::map<std::string, std::string>& binding) {
  if (pattern.type != target.type || pattern.referents.size() != target.referents.size()) {
    return false;
  }
  auto bind = [&](const std::string& p, const std::string& t, bool distinct) {
    auto it = binding.find(p);
    if (it != binding.end()) return it->second == t;
    if (distinct) {
      for (const auto& [k, v] : binding) {
        if (v == t) return false;
      }
    }
    binding[p] = t;
    return true;
  };
  for (size_t i = 0; i < pattern.referents.size(); ++i) {
    if (!bind(pattern.referents[i], target.referents[i], true)) return false;
  }
  // The holder of an instance may be one of its referents.
  return bind(pattern.location, target.location, false);
}

InformationInstance Apply(const InformationInstance& pattern,
                          const std::map<std::string, std::string>& binding) {
  InformationInstance out{pattern.type, {}, binding.at(pattern.location)};
  for (const std::string& r : pattern.referents) out.referents.push_back(binding.at(r));
  return out;
}

class SpaceBuilder {
 public:
  SpaceBuilder(const SchemaLibrary& library, SolutionSpace& space)
      : library_(library), space_(space) {}

  // Returns the OR node for `info`, or -1 when the branch is cut.
  int ExpandOr(const InformationInstance& info, std::vector<int>& path) {
    for (int a : path) {
      if (space_.nodes[a].info == info) return -1;  // a cycle
    }
    const InformationInstance canon = Canonical(info);
    for (int a : path) {
      if (Canonical(space_.nodes[a].info) == canon) {
        // Only the required instance of the root may recur, on a fresh robot:
        // that is the chain of section IV-A. Any other repeat is a mirrored
        // duplicate of an alternative listed already.
        if (a != root_required_) return -1;
        SolutionNode rec;
        rec.kind = SolutionNode::Kind::kRecursion;
        rec.info = info;
        rec.repeats = a;
        space_.nodes.push_back(rec);
        return static_cast<int>(space_.nodes.size()) - 1;
      }
    }
    SolutionNode node;
    node.kind = SolutionNode::Kind::kOr;
    node.info = info;
    space_.nodes.push_back(node);
    const int id = static_cast<int>(space_.nodes.size()) - 1;
    if (path.empty()) root_required_ = id;
    path.push_back(id);
    for (int si = 0; si < static_cast<int>(library_.schemas.size()); ++si) {
      const Schema& schema = library_.schemas[si];
      if (schema.kind == SchemaKind::kMotor || !schema.output) continue;
      std::map<std::string, std::string> binding;
      if (!Unify(*schema.output, info, binding)) continue;
      // Symbols only the inputs mention are new referents: fresh robots.
      for (const InformationInstance& in : schema.inputs) {
        for (const std::string& r : in.referents) {
          if (!binding.count(r)) binding[r] = "X" + std::to_string(++fresh_);
        }
        if (!binding.count(in.location)) binding[in.location] = "X" + std::to_string(++fresh_);
      }
      if (!schema.observes.empty() && !binding.count(schema.observes)) continue;
      // A CS sends to another robot.
      if (schema.kind == SchemaKind::kCommunication &&
          binding.at(schema.inputs[0].location) == binding.at("s")) {
        continue;
      }
      SolutionNode and_node;
      and_node.kind = SolutionNode::Kind::kAnd;
      and_node.schema = si;
      and_node.binding = binding;
      space_.nodes.push_back(and_node);
      const int and_id = static_cast<int>(space_.nodes.size()) - 1;
      bool complete = true;
      std::vector<int> children;
      for (const InformationInstance& in : schema.inputs) {
        const int child = ExpandOr(Apply(in, binding), path);
        if (child < 0) {
          complete = false;
          break;
        }
        children.push_back(child);
      }
      if (!complete) {
        // Drop the AND node and everything below it: an input has no producer.
        space_.nodes.resize(and_id);
        continue;
      }
      space_.nodes[and_id].children = children;
      space_.nodes[id].children.push_back(and_id);
    }
    path.pop_back();
    if (space_.nodes[id].children.empty()) {
      space_.nodes.resize(id);
      return -1;
    }
    return id;
  }

 private:
  const SchemaLibrary& library_;
  SolutionSpace& space_;
  int root_required_ = -1;
  int fresh_ = 0;
};

}  // namespace

SolutionSpace BuildSolutionSpace(const SchemaLibrary& library,
                                 const std::vector<std::string>& motor_schemas) {
  SolutionSpace space;
  space.nodes.push_back(SolutionNode{SolutionNode::Kind::kAnd, {}, -1, {}, {}, -1});
  std::vector<InformationInstance> required;
  for (const std::string& name : motor_schemas) {
    int index = -1;
    for (int i = 0; i < static_cast<int>(library.schemas.size()); ++i) {
      if (library.schemas[i].kind == SchemaKind::kMotor && library.schemas[i].name == name) {
        index = i;
      }
    }
    if (index < 0) throw std::invalid_argument("unknown motor schema '" + name + "'");
    space.motor_schemas.push_back(index);
    std::map<std::string, std::string> self{{"s", "self"}};
    for (const InformationInstance& in : library.schemas[index].inputs) {
      const InformationInstance bound = Apply(in, self);
      if (std::find(required.begin(), required.end(), bound) == required.end()) {
        required.push_back(bound);
      }
    }
  }
  for (const InformationInstance& info : required) {
    SpaceBuilder builder(library, space);
    std::vector<int> path;
    const int child = builder.ExpandOr(info, path);
    // An unsatisfiable input stays as an OR node without children, so that
    // extraction reports it.
    if (child < 0) {
      SolutionNode empty;
      empty.info = info;
      space.nodes.push_back(empty);
      space.nodes[0].children.push_back(static_cast<int>(space.nodes.size()) - 1);
    } else {
      space.nodes[0].children.push_back(child);
    }
  }
  return space;
}

std::string SolutionFragment::Describe(const SchemaLibrary& library) const {
  std::string s;
  for (const SchemaUse& u : uses) {
    if (!s.empty()) s += " + ";
    s += library.schemas[u.schema].name + "@" + u.host;
    if (!u.source.empty()) s += "<-" + u.source;
    if (!u.observed.empty()) s += "(sees " + u.observed + ")";
  }
  if (!next.empty()) s += " + [F_G on " + next + "]";
  return s;
}

namespace {

// All ways to satisfy node `id` (one decision per OR node), as fragments.
std::vector<SolutionFragment> Enumerate(const SchemaLibrary& library, const SolutionSpace& space,
                                        int id) {
  const SolutionNode& node = space.nodes[id];
  std::vector<SolutionFragment> out;
  if (node.kind == SolutionNode::Kind::kRecursion) {
    SolutionFragment f;
    f.next = node.info.location;
    out.push_back(f);
    return out;
  }
  if (node.kind == SolutionNode::Kind::kOr) {
    for (int child : node.children) {
      std::vector<SolutionFragment> sub = Enumerate(library, space, child);
      out.insert(out.end(), sub.begin(), sub.end());
    }
    return out;
  }
  const Schema& schema = library.schemas[node.schema];
  SchemaUse use;
  use.schema = node.schema;
  use.host = node.binding.at("s");
  use.sensor = schema.sensor;
  if (!schema.observes.empty()) use.observed = node.binding.at(schema.observes);
  if (schema.kind == SchemaKind::kCommunication) use.source = node.binding.at(schema.inputs[0].location);
  std::vector<SolutionFragment> partial(1);
  partial[0].uses.push_back(use);
  for (int child : node.children) {
    std::vector<SolutionFragment> options = Enumerate(library, space, child);
    std::vector<SolutionFragment> next;
    for (const SolutionFragment& p : partial) {
      for (const SolutionFragment& o : options) {
        SolutionFragment f = p;
        f.uses.insert(f.uses.end(), o.uses.begin(), o.uses.end());
        if (!o.next.empty()) {
          if (!f.next.empty()) {
            throw std::invalid_argument("a solution fragment relies on two recursive instances");
          }
          f.next = o.next;
        }
        next.push_back(std::move(f));
      }
    }
    partial = std::move(next);
  }
  return partial;
}

}  // namespace

PotentialSolutions ExtractPotentialSolutions(const SchemaLibrary& library,
                                             const SolutionSpace& space) {
  PotentialSolutions out;
  out.motor_schemas = space.motor_schemas;
  const SolutionNode& root = space.nodes.at(0);
  if (root.children.size() != 1) {
    throw std::invalid_argument("the motor schemas must need exactly one information instance");
  }
  const SolutionNode& required = space.nodes[root.children[0]];
  if (!(Canonical(required.info) == InformationInstance{"F_G", {"v0"}, "v0"}) ||
      required.info.location != "self") {
    throw std::invalid_argument("the motor schemas must need F_G(self)@self, not " +
                                required.info.ToString());
  }
  for (SolutionFragment& f : Enumerate(library, space, root.children[0])) {
    for (const SchemaUse& u : f.uses) {
      for (const std::string* s : {&u.host, &u.source, &u.observed}) {
        if (!s->empty() && *s != "self" && *s != f.next) {
          throw std::invalid_argument("a solution fragment binds a third robot");
        }
      }
    }
    (f.next.empty() ? out.terminals : out.steps).push_back(std::move(f));
  }
  return out;
}

bool HasDeviceKind(const Robot& robot, const std::string& kind) {
  for (const Device& d : robot.devices) {
    if (d.kind == kind) return true;
  }
  return false;
}

bool CanCommunicate(const Problem& problem, int a, int b) {
  const Robot& ra = problem.robots[a];
  const Robot& rb = problem.robots[b];
  auto reach = [](const Robot& r) {
    double best = -1;
    for (const Device& d : r.devices) {
      if (d.kind == "comm") best = std::max(best, d.Attr("range"));
    }
    return best;
  };
  const double range_a = reach(ra);
  const double range_b = reach(rb);
  if (range_a < 0 || range_b < 0) return false;
  if (!ra.pose || !rb.pose) return true;
  const double d = std::hypot(ra.pose->x - rb.pose->x, ra.pose->y - rb.pose->y);
  return d <= range_a && d <= range_b;
}

double InformationQuality(const Sighting& sighting, int communications, double reliability) {
  double q = std::clamp(sighting.quality, 0.0, 1.0);
  for (int i = 0; i < communications; ++i) q *= reliability;
  return q;
}

double CoalitionQuality(const std::vector<double>& information_qualities) {
  double q = 1;
  for (double x : information_qualities) q *= x;
  return q;
}

double SuccessRatio(double quality, double gamma) {
  if (gamma == 0) return 1;
  return std::pow(std::clamp(quality, 0.0, 1.0), gamma);
}

double ExpectedCost(double cost, double quality, double gamma) {
  const double f = SuccessRatio(quality, gamma);
  if (f <= 0) return std::numeric_limits<double>::infinity();
  return cost / f;
}

namespace {

// Keeps the labels no other label beats on both cost and quality; ties keep
// the first (deterministic: the input order).
void ParetoPrune(std::vector<Label>& labels) {
  std::vector<Label> kept;
  for (size_t i = 0; i < labels.size(); ++i) {
    bool dominated = false;
    for (size_t j = 0; j < labels.size() && !dominated; ++j) {
      if (i == j) continue;
      const Label& a = labels[j];
      const Label& b = labels[i];
      const bool no_worse = a.cost <= b.cost && a.quality >= b.quality;
      const bool better = a.cost < b.cost || a.quality > b.quality;
      dominated = no_worse && (better || j < i);
    }
    if (!dominated) kept.push_back(labels[i]);
  }
  labels = std::move(kept);
}

// The best quality of any of `observer`'s devices of `kind` seeing `target`;
// nullopt when none does with quality above the threshold.
std::optional<double> BestSighting(const Problem& problem, const Visibility& visibility,
                                   const InstantiationModel& model, int observer,
                                   const std::string& kind, int target) {
  const Robot& r = problem.robots[observer];
  std::optional<double> best;
  for (int d = 0; d < static_cast<int>(r.devices.size()); ++d) {
    if (r.devices[d].kind != kind) continue;
    if (model.ignore_configuration) return 1.0;
    const std::optional<Sighting> s = visibility.Sees(observer, d, target);
    if (!s) continue;
    const double q = InformationQuality(*s, 0, model.reliability);
    if (q > model.min_quality && (!best || q > *best)) best = q;
  }
  return best;
}

// Instantiates one fragment with symbols bound to robots; nullopt when some
// schema cannot run now.
std::optional<Label> InstantiateFragment(const SchemaLibrary& library, const SolutionFragment& f,
                                         const Problem& problem, const Visibility& visibility,
                                         const InstantiationModel& model,
                                         const std::map<std::string, int>& robots) {
  Label label;
  for (const SchemaUse& u : f.uses) {
    const Schema& schema = library.schemas[u.schema];
    const int host = robots.at(u.host);
    label.cost += schema.cost;
    switch (schema.kind) {
      case SchemaKind::kPerceptual: {
        if (u.observed.empty()) {
          if (!HasDeviceKind(problem.robots[host], schema.sensor)) return std::nullopt;
          // A gps PS: its quality is the sensor's (Fig. 2 takes it as 1).
          if (schema.sensor == "gps") label.quality *= model.gps_quality;
        } else {
          const std::optional<double> q = BestSighting(problem, visibility, model, host,
                                                       schema.sensor, robots.at(u.observed));
          if (!q) return std::nullopt;
          label.quality *= *q;
        }
        break;
      }
      case SchemaKind::kCommunication: {
        const int source = robots.at(u.source);
        if (model.require_comm) {
          if (model.ignore_configuration) {
            if (!HasDeviceKind(problem.robots[host], "comm") ||
                !HasDeviceKind(problem.robots[source], "comm")) {
              return std::nullopt;
            }
          } else if (!CanCommunicate(problem, source, host)) {
            return std::nullopt;
          }
        }
        label.quality *= model.reliability;
        break;
      }
      default:
        break;
    }
  }
  return label;
}

}  // namespace

std::vector<Label> InstantiateStep(const SchemaLibrary& library, const PotentialSolutions& solutions,
                                   const Problem& problem, const Visibility& visibility,
                                   const InstantiationModel& model, int self, int next) {
  std::vector<Label> labels;
  if (self == next) return labels;
  for (int i = 0; i < static_cast<int>(solutions.steps.size()); ++i) {
    const SolutionFragment& f = solutions.steps[i];
    std::optional<Label> l = InstantiateFragment(library, f, problem, visibility, model,
                                                 {{"self", self}, {f.next, next}});
    if (!l) continue;
    l->fragment = i;
    labels.push_back(*l);
  }
  ParetoPrune(labels);
  return labels;
}

std::vector<Label> InstantiateTerminal(const SchemaLibrary& library,
                                       const PotentialSolutions& solutions, const Problem& problem,
                                       const InstantiationModel& model, int self) {
  // Terminal fragments bind no other robot, so no sighting is asked for.
  struct NoSight : Visibility {
    std::optional<Sighting> Sees(int, int, int) const override { return std::nullopt; }
  } none;
  std::vector<Label> labels;
  for (int i = 0; i < static_cast<int>(solutions.terminals.size()); ++i) {
    std::optional<Label> l = InstantiateFragment(library, solutions.terminals[i], problem, none,
                                                 model, {{"self", self}});
    if (!l) continue;
    l->fragment = i;
    labels.push_back(*l);
  }
  ParetoPrune(labels);
  return labels;
}

namespace {

// The robots a chain from `executor` can reach, in breadth-first order
// (executor first), with the link labels between them; at most 64 robots so
// that a coalition is a 64-bit mask over this local order.
struct LinkGraph {
  std::vector<int> robots;                          // local index -> robot index
  std::vector<std::vector<std::vector<Label>>> links;  // [from][to] labels
  std::vector<std::vector<Label>> terminals;        // [local] labels
  bool truncated = false;
};

LinkGraph BuildLinkGraph(const SchemaLibrary& library, const PotentialSolutions& solutions,
                         const Problem& problem, const Visibility& visibility,
                         const InstantiationModel& model, int executor,
                         const std::vector<bool>& excluded, bool need_labels) {
  LinkGraph g;
  const int n = static_cast<int>(problem.robots.size());
  std::vector<int> local(n, -1);
  // Link labels for every ordered pair reached, filled as the search widens.
  std::map<std::pair<int, int>, std::vector<Label>> pair_labels;
  g.robots.push_back(executor);
  local[executor] = 0;
  for (size_t head = 0; head < g.robots.size(); ++head) {
    const int a = g.robots[head];
    for (int b = 0; b < n; ++b) {
      if (b == a || excluded[b]) continue;
      std::vector<Label> ab =
          InstantiateStep(library, solutions, problem, visibility, model, a, b);
      if (ab.empty()) continue;
      pair_labels[{a, b}] = std::move(ab);
      if (local[b] < 0) {
        if (g.robots.size() >= 64) {
          g.truncated = true;
          continue;
        }
        local[b] = static_cast<int>(g.robots.size());
        g.robots.push_back(b);
      }
    }
  }
  const int m = static_cast<int>(g.robots.size());
  g.links.assign(m, std::vector<std::vector<Label>>(m));
  for (auto& [key, labels] : pair_labels) {
    const int la = local[key.first];
    const int lb = local[key.second];
    if (la < 0 || lb < 0) continue;
    g.links[la][lb] = need_labels ? labels : std::vector<Label>{labels.front()};
  }
  g.terminals.resize(m);
  for (int i = 0; i < m; ++i) {
    g.terminals[i] = InstantiateTerminal(library, solutions, problem, model, g.robots[i]);
  }
  return g;
}

}  // namespace

Instantiation InstantiateOnRobots(const SchemaLibrary& library, const PotentialSolutions& solutions,
                                  const Problem& problem, const Visibility& visibility,
                                  const InstantiationModel& model, int executor,
                                  const std::vector<bool>& excluded, double gamma,
                                  const InstantiationLimits& limits) {
  Instantiation out;
  if (excluded[executor]) return out;
  const LinkGraph g = BuildLinkGraph(library, solutions, problem, visibility, model, executor,
                                     excluded, /*need_labels=*/true);
  out.truncated = g.truncated;
  double motor_cost = 0;
  for (int ms : solutions.motor_schemas) motor_cost += library.schemas[ms].cost;
  const int m = static_cast<int>(g.robots.size());
  const int max_size = limits.max_size > 0 ? std::min(limits.max_size, m) : m;
  double cheapest_terminal = kInfinity;
  for (const std::vector<Label>& t : g.terminals) {
    for (const Label& l : t) cheapest_terminal = std::min(cheapest_terminal, l.cost);
  }
  // A lower bound on the expected cost of any completion of a chain label.
  auto hopeless = [&](const Label& l) {
    return ExpectedCost(motor_cost + l.cost + cheapest_terminal, l.quality, gamma) >
           limits.max_expected_cost;
  };

  // The search keeps every label it made, so a chain can be read back.
  struct Stored {
    Label label;
    int robot = -1;      // local index of the chain robot this label reaches
    bool extend = true;  // false: kept only to report its own solutions
  };
  std::vector<Stored> store;
  struct State {
    uint64_t mask = 0;
    int end = 0;
    std::vector<int> labels;  // indices into store
  };
  std::vector<State> layer(1);
  layer[0].mask = 1;
  store.push_back({Label{0, 1, -1, -1}, 0, true});
  layer[0].labels = {0};

  struct Best {
    uint64_t mask;
    double expected;
    double cost;
    double quality;
    int label;
    int terminal;
    int end;
  };
  for (int size = 1; size <= max_size && !layer.empty(); ++size) {
    out.states += static_cast<long long>(layer.size());
    std::vector<Best> found;
    for (const State& st : layer) {
      for (const Label& t : g.terminals[st.end]) {
        for (int li : st.labels) {
          const Label& l = store[li].label;
          const double cost = motor_cost + l.cost + t.cost;
          const double quality = l.quality * t.quality;
          const double expected = ExpectedCost(cost, quality, gamma);
          found.push_back({st.mask, expected, cost, quality, li, t.fragment, st.end});
        }
      }
    }
    // One solution per coalition: the lowest expected cost, then the lowest
    // cost, then the earliest found.
    std::stable_sort(found.begin(), found.end(), [](const Best& a, const Best& b) {
      if (a.mask != b.mask) return a.mask < b.mask;
      if (a.expected != b.expected) return a.expected < b.expected;
      return a.cost < b.cost;
    });
    for (size_t i = 0; i < found.size(); ++i) {
      if (i > 0 && found[i].mask == found[i - 1].mask) continue;
      const Best& b = found[i];
      InstantiatedSolution sol;
      for (int j = 0; j < m; ++j) {
        if (b.mask >> j & 1) sol.robots.push_back(g.robots[j]);
      }
      std::sort(sol.robots.begin(), sol.robots.end());
      std::vector<int> chain, frags;
      for (int li = b.label; li >= 0; li = store[li].label.parent) {
        chain.push_back(g.robots[store[li].robot]);
        if (store[li].label.fragment >= 0) frags.push_back(store[li].label.fragment);
      }
      std::reverse(chain.begin(), chain.end());
      std::reverse(frags.begin(), frags.end());
      frags.push_back(b.terminal);
      sol.chain = std::move(chain);
      sol.fragments = std::move(frags);
      sol.cost = b.cost;
      sol.quality = b.quality;
      out.solutions.push_back(std::move(sol));
    }
    if (size == max_size) break;
    // Extend every chain end by one robot not yet in the coalition.
    struct Next {
      uint64_t mask;
      int end;
      int label;
    };
    std::vector<Next> next;
    for (const State& st : layer) {
      for (int b = 0; b < m; ++b) {
        if (st.mask >> b & 1) continue;
        const std::vector<Label>& link = g.links[st.end][b];
        for (const Label& l : link) {
          for (int li : st.labels) {
            if (!store[li].extend) continue;
            Label combined{store[li].label.cost + l.cost, store[li].label.quality * l.quality,
                           l.fragment, li};
            // A hopeless chain still reports the coalition it closes (so the
            // auctioneer learns why there is no beneficial bid), but grows no further.
            const bool grow = !hopeless(combined);
            if (!grow && g.terminals[b].empty()) continue;
            store.push_back({combined, b, grow});
            next.push_back({st.mask | (uint64_t{1} << b), b, static_cast<int>(store.size()) - 1});
          }
        }
      }
      if (out.states + static_cast<long long>(next.size()) > limits.max_states) {
        out.truncated = true;
        break;
      }
    }
    std::stable_sort(next.begin(), next.end(), [](const Next& a, const Next& b) {
      return a.mask != b.mask ? a.mask < b.mask : a.end < b.end;
    });
    std::vector<State> merged;
    for (size_t i = 0; i < next.size();) {
      State st;
      st.mask = next[i].mask;
      st.end = next[i].end;
      std::vector<Label> labels;
      std::vector<int> ids;
      for (; i < next.size() && next[i].mask == st.mask && next[i].end == st.end; ++i) {
        Label l = store[next[i].label].label;
        l.parent = next[i].label;  // remember the store id through pruning
        labels.push_back(l);
      }
      ParetoPrune(labels);
      for (const Label& l : labels) st.labels.push_back(l.parent);
      merged.push_back(std::move(st));
    }
    layer = std::move(merged);
    if (out.truncated) break;
  }
  // Deterministic order: by size, then robots.
  std::stable_sort(out.solutions.begin(), out.solutions.end(),
                   [](const InstantiatedSolution& a, const InstantiatedSolution& b) {
                     if (a.robots.size() != b.robots.size()) return a.robots.size() < b.robots.size();
                     return a.robots < b.robots;
                   });
  return out;
}

bool CollectCoalitionMasks(const SchemaLibrary& library, const PotentialSolutions& solutions,
                           const Problem& problem, const Visibility& visibility,
                           const InstantiationModel& model, int executor,
                           const std::vector<bool>& excluded, const InstantiationLimits& limits,
                           std::vector<int>& robots, std::vector<uint64_t>& out) {
  if (excluded[executor]) return true;
  if (model.ignore_configuration) {
    // Whatever the configuration, nearly every robot links to every other: a
    // count over more than a table of 2^20 would only run into the budget.
    // Bound the layered search's states first and give up early.
    const long long candidates = std::count(excluded.begin(), excluded.end(), false);
    if (candidates > 20) {
      const int top = limits.max_size > 0 ? std::min<long long>(limits.max_size, candidates)
                                          : static_cast<int>(candidates);
      double states = 0, choose = 1;  // C(candidates - 1, size - 1)
      for (int size = 1; size <= top; ++size) {
        states += choose;
        choose = choose * static_cast<double>(candidates - size) / size;
      }
      if (states > static_cast<double>(limits.max_states)) return false;
    }
  }
  const LinkGraph g = BuildLinkGraph(library, solutions, problem, visibility, model, executor,
                                     excluded, /*need_labels=*/false);
  const int m = static_cast<int>(g.robots.size());
  const int max_size = limits.max_size > 0 ? std::min(limits.max_size, m) : m;
  uint64_t terminal_bits = 0;
  std::vector<uint64_t> adjacency(m, 0);
  for (int a = 0; a < m; ++a) {
    if (!g.terminals[a].empty()) terminal_bits |= uint64_t{1} << a;
    for (int b = 0; b < m; ++b) {
      if (!g.links[a][b].empty()) adjacency[a] |= uint64_t{1} << b;
    }
  }
  robots = g.robots;
  auto emit = [&](uint64_t mask) { out.push_back(mask); };
  // Reachability only: for each coalition, the set of robots a chain over
  // exactly it can end at. A coalition counts when a chain over it ends at a
  // robot with a terminal solution.
  if (m <= 20) {
    // Dense table over every coalition that holds the executor (bit 0):
    // masks only grow, so increasing order visits each after its sources.
    std::vector<uint32_t> ends_of(size_t{1} << m, 0);
    ends_of[1] = 1;
    for (uint64_t mask = 1; mask < (uint64_t{1} << m); mask += 2) {
      const uint32_t ends = ends_of[mask];
      if (ends == 0) continue;
      if (ends & terminal_bits) emit(mask);
      if (__builtin_popcountll(mask) >= max_size) continue;
      for (uint32_t e = ends; e; e &= e - 1) {
        uint64_t options = adjacency[__builtin_ctz(e)] & ~mask;
        for (; options; options &= options - 1) {
          const int b = __builtin_ctzll(options);
          ends_of[mask | (uint64_t{1} << b)] |= uint32_t{1} << b;
        }
      }
    }
    return !g.truncated;
  }
  std::vector<std::pair<uint64_t, uint64_t>> layer{{1, 1}};
  long long states = 0;
  bool complete = !g.truncated;
  for (int size = 1; size <= max_size && !layer.empty(); ++size) {
    states += static_cast<long long>(layer.size());
    for (const auto& [mask, ends] : layer) {
      if (ends & terminal_bits) emit(mask);
    }
    if (size == max_size) break;
    std::vector<std::pair<uint64_t, uint64_t>> next;
    for (const auto& [mask, ends] : layer) {
      for (int e = 0; e < m; ++e) {
        if (!(ends >> e & 1)) continue;
        uint64_t options = adjacency[e] & ~mask;
        while (options) {
          const int b = __builtin_ctzll(options);
          options &= options - 1;
          next.push_back({mask | (uint64_t{1} << b), uint64_t{1} << b});
        }
      }
      if (states + static_cast<long long>(next.size()) > limits.max_states) {
        complete = false;
        break;
      }
    }
    std::sort(next.begin(), next.end());
    std::vector<std::pair<uint64_t, uint64_t>> merged;
    for (const auto& [mask, ends] : next) {
      if (!merged.empty() && merged.back().first == mask) {
        merged.back().second |= ends;
      } else {
        merged.push_back({mask, ends});
      }
    }
    layer = std::move(merged);
    if (!complete) break;
  }
  return complete;
}

bool CollectCoalitions(const SchemaLibrary& library, const PotentialSolutions& solutions,
                       const Problem& problem, const Visibility& visibility,
                       const InstantiationModel& model, int executor,
                       const std::vector<bool>& excluded, const InstantiationLimits& limits,
                       std::vector<std::vector<int>>& out) {
  std::vector<int> robots;
  std::vector<uint64_t> masks;
  const bool complete = CollectCoalitionMasks(library, solutions, problem, visibility, model,
                                              executor, excluded, limits, robots, masks);
  for (uint64_t mask : masks) {
    std::vector<int> c;
    for (int j = 0; j < static_cast<int>(robots.size()); ++j) {
      if (mask >> j & 1) c.push_back(robots[j]);
    }
    std::sort(c.begin(), c.end());
    out.push_back(std::move(c));
  }
  return complete;
}

}  // namespace coalesce::allocation
