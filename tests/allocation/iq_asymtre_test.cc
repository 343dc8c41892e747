// IQ-ASyMTRe (Zhang and Parker): one test per reasoning step, then the
// reproductions of section IV. Each reproduction builds the same instance as
// its file in scenarios/papers/ (the file is the source of truth).
#include "allocation/iq_asymtre.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <utility>

#include "allocation/iq_schemas.h"
#include "allocation/method.h"

namespace coalesce::allocation {
namespace {

constexpr double kPi = std::numbers::pi;

// A device as the loaders make it: every attribute the table gives its kind.
Device Dev(const std::string& kind, std::map<std::string, double> attrs = {}) {
  ResolveDeviceDefaults(kind, attrs);
  return Device{kind, kind, std::move(attrs)};
}

// The paper's robots (section IV): every robot has a laser fiducial sensor
// restricted to 4 m and 180 degrees in front; leaders also localize (gps).
Robot Leader(const std::string& id, double x, double y, double theta) {
  Robot r;
  r.id = id;
  r.type = "leader";
  r.devices = {Dev("gps"), Dev("fiducial", {{"fov", 180}, {"range", 4}}), Dev("comm", {{"range", 30}})};
  r.pose = Position{x, y, theta};
  return r;
}
Robot Follower(const std::string& id, double x, double y, double theta) {
  Robot r;
  r.id = id;
  r.type = "follower";
  r.devices = {Dev("fiducial", {{"fov", 180}, {"range", 4}}), Dev("odometry"),
               Dev("comm", {{"range", 30}})};
  r.pose = Position{x, y, theta};
  return r;
}
Task Nav(const std::string& id, const std::string& robot, double value,
         const std::string& type = "navigate") {
  Task t;
  t.id = id;
  t.type = type;
  t.value = value;
  t.params = Tree::Map();
  t.params.Set("robot", Tree::String(robot));
  return t;
}

Tree Params(std::initializer_list<std::pair<std::string, Tree>> entries) {
  Tree t = Tree::Map();
  for (const auto& [k, v] : entries) t.Set(k, v);
  return t;
}

// An explicit sighting table, as a problem file's `visibility:` section.
class Table : public Visibility {
 public:
  void Add(int observer, int device, int target, double quality) {
    Sighting s;
    s.quality = quality;
    rows_[{observer, device, target}] = s;
  }
  std::optional<Sighting> Sees(int o, int d, int t) const override {
    auto it = rows_.find({o, d, t});
    if (it == rows_.end()) return std::nullopt;
    return it->second;
  }

 private:
  std::map<std::tuple<int, int, int>, Sighting> rows_;
};

// Poses with occlusion: a disc obstacle, or any robot body (radius 0.25 m)
// between observer and target, blocks the line of sight.
class Occluding : public Visibility {
 public:
  Occluding(const std::vector<Robot>& robots, std::vector<std::array<double, 3>> discs)
      : robots_(robots), pose_(robots, 2, 2), discs_(std::move(discs)) {
    for (const Robot& r : robots) discs_.push_back({r.pose->x, r.pose->y, 0.25});
  }
  std::optional<Sighting> Sees(int o, int d, int t) const override {
    std::optional<Sighting> s = pose_.Sees(o, d, t);
    if (!s) return s;
    const Position a = *robots_[o].pose, b = *robots_[t].pose;
    for (size_t i = 0; i < discs_.size(); ++i) {
      if (i >= discs_.size() - robots_.size()) {
        const size_t r = i - (discs_.size() - robots_.size());
        if (static_cast<int>(r) == o || static_cast<int>(r) == t) continue;
      }
      const auto [cx, cy, rad] = discs_[i];
      const double dx = b.x - a.x, dy = b.y - a.y;
      const double u = std::clamp(((cx - a.x) * dx + (cy - a.y) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
      if (std::hypot(a.x + u * dx - cx, a.y + u * dy - cy) < rad) return std::nullopt;
    }
    return s;
  }

 private:
  std::vector<Robot> robots_;
  IqPoseVisibility pose_;
  std::vector<std::array<double, 3>> discs_;
};

const Assignment* Find(const Result& r, const Problem& p, const std::string& task) {
  for (const Assignment& a : r.assignments) {
    if (p.tasks[a.task].id == task) return &a;
  }
  return nullptr;
}
std::vector<std::string> Ids(const Problem& p, const std::vector<int>& robots) {
  std::vector<std::string> out;
  for (int r : robots) out.push_back(p.robots[r].id);
  return out;
}

// ---------------------------------------------------------------- the steps

TEST(IqSolutionSpace, NavigateTaskHasTheShapeOfFig1) {
  const SchemaLibrary lib = SchemaLibrary::Navigation({});
  const SolutionSpace space = BuildSolutionSpace(lib, {"go_to_goal"});
  // Root: the required MS; its one input F_G(self)@self is a tOR with two
  // options: the gps PS, or the RPS global + relative => global.
  ASSERT_EQ(space.nodes[0].children.size(), 1u);
  const SolutionNode& need = space.nodes[space.nodes[0].children[0]];
  EXPECT_EQ(need.kind, SolutionNode::Kind::kOr);
  EXPECT_EQ(need.info.ToString(), "F_G(self)@self");
  ASSERT_EQ(need.children.size(), 2u);
  EXPECT_EQ(lib.schemas[space.nodes[need.children[0]].schema].name, "PS:gps-localization");
  const SolutionNode& rps = space.nodes[need.children[1]];
  EXPECT_EQ(lib.schemas[rps.schema].name, "RPS:global+relative=>global");
  ASSERT_EQ(rps.children.size(), 2u);
  // F_G(X1) arrives by CS from X1, whose own F_G problem is the recursion.
  const SolutionNode& fg = space.nodes[rps.children[0]];
  EXPECT_EQ(fg.info.ToString(), "F_G(X1)@self");
  ASSERT_EQ(fg.children.size(), 1u);
  EXPECT_EQ(lib.schemas[space.nodes[fg.children[0]].schema].name, "CS:F_G");
  EXPECT_EQ(space.CountKind(SolutionNode::Kind::kRecursion), 1);
  // F_R(self, X1): the self-sensing route (EPS then RPS relative => relative)
  // or X1 senses self and sends it (Fig. 1's two solutions).
  const SolutionNode& fr = space.nodes[rps.children[1]];
  EXPECT_EQ(fr.info.ToString(), "F_R(self,X1)@self");
  EXPECT_EQ(fr.children.size(), 2u);

  const PotentialSolutions sol = ExtractPotentialSolutions(lib, space);
  EXPECT_EQ(sol.terminals.size(), 1u);
  // Fig. 1's two solutions per sensor kind (fiducial, camera): self senses
  // X1 and inverts (RPS relative => relative); or X1 senses self and sends
  // F_R. (Sending X1's reading and inverting it is the mirror of the second
  // and is cut as a repeat.)
  EXPECT_EQ(sol.steps.size(), 4u);
  EXPECT_EQ(sol.steps[0].Describe(lib),
            "RPS:global+relative=>global@self + CS:F_G@self<-X1 + RPS:relative=>relative@self + "
            "EPS:fiducial@self(sees X1) + [F_G on X1]");
  EXPECT_EQ(sol.steps[2].Describe(lib),
            "RPS:global+relative=>global@self + CS:F_G@self<-X1 + CS:F_R-from-observer@self<-X1 + "
            "EPS:fiducial@X1(sees self) + [F_G on X1]");
  for (const SolutionFragment& f : sol.steps) EXPECT_EQ(f.next, "X1");
  EXPECT_THROW(BuildSolutionSpace(lib, {"fly"}), std::invalid_argument);
}

TEST(IqInstantiation, Fig2CoalitionQualityIsTheProduct) {
  // Fig. 2: R1 has only a camera; R2 localizes with gps (quality 1) and sends
  // F_G(R2) over a CS (reliability 0.8); R1's camera sees R2 with quality 0.7.
  Problem p;
  Robot r1 = Follower("R1", 0, 0, 0);
  r1.devices = {Dev("camera", {{"fov", 60}, {"range", 6}}), Dev("comm")};
  Robot r2 = Leader("R2", 2, 0, kPi);
  r2.devices = {Dev("gps"), Dev("comm")};
  p.robots = {r1, r2};
  Table table;
  table.Add(0, 0, 1, 0.7);
  const SchemaLibrary lib = SchemaLibrary::Navigation({});
  const PotentialSolutions sol = ExtractPotentialSolutions(lib, BuildSolutionSpace(lib, {"localize"}));
  InstantiationModel model;
  model.reliability = 0.8;
  const Instantiation inst =
      InstantiateOnRobots(lib, sol, p, table, model, 0, {false, false}, 1, {});
  ASSERT_EQ(inst.solutions.size(), 1u);
  EXPECT_EQ(inst.solutions[0].robots, (std::vector<int>{0, 1}));
  EXPECT_NEAR(inst.solutions[0].quality, 0.56, 1e-12);  // Fig. 2: 0.56
  EXPECT_NEAR(CoalitionQuality({1.0, 0.7, 0.8}), 0.56, 1e-12);
}

TEST(IqInstantiation, FailsWhenLeaderOccludedOutOfFovOrRange) {
  const SchemaLibrary lib = SchemaLibrary::Navigation({});
  const PotentialSolutions sol = ExtractPotentialSolutions(lib, BuildSolutionSpace(lib, {"go_to_goal"}));
  InstantiationModel model;
  auto coalitions = [&](const Problem& p, const Visibility& v) {
    return InstantiateOnRobots(lib, sol, p, v, model, 0, std::vector<bool>(p.robots.size()), 1, {})
        .solutions.size();
  };
  Problem p;
  // The leader faces away, so only the follower's sensor can make the link.
  p.robots = {Follower("F", 0, 0, 0), Leader("L", 2, 0, 0)};
  EXPECT_EQ(coalitions(p, IqPoseVisibility(p.robots, 2, 2)), 1u);
  EXPECT_EQ(coalitions(p, Occluding(p.robots, {{1.0, 0.05, 0.3}})), 0u);  // a pillar between
  EXPECT_EQ(coalitions(p, Occluding(p.robots, {{1.0, 2.0, 0.3}})), 1u);   // a pillar aside
  p.robots[0].pose->theta = kPi;  // the follower turns away: out of its 180 deg fov
  EXPECT_EQ(coalitions(p, IqPoseVisibility(p.robots, 2, 2)), 0u);
  p.robots[0].pose->theta = 0;
  p.robots[1].pose->x = 4.5;  // beyond the 4 m range
  EXPECT_EQ(coalitions(p, IqPoseVisibility(p.robots, 2, 2)), 0u);
  p.robots[1].pose->x = 4.0;  // at the edge: quality 0, not usable
  EXPECT_EQ(coalitions(p, IqPoseVisibility(p.robots, 2, 2)), 0u);
}

TEST(IqInstantiation, QualityFallsWithDistance) {
  const SchemaLibrary lib = SchemaLibrary::Navigation({});
  const PotentialSolutions sol = ExtractPotentialSolutions(lib, BuildSolutionSpace(lib, {"go_to_goal"}));
  InstantiationModel model;
  model.reliability = 1;
  double last = 2;
  for (double d : {1.0, 2.0, 3.0, 3.9}) {
    Problem p;
    p.robots = {Follower("F", 0, 0, 0), Leader("L", d, 0, 0)};
    const IqPoseVisibility v(p.robots, 2, 2);
    const Instantiation inst = InstantiateOnRobots(lib, sol, p, v, model, 0, {false, false}, 1, {});
    ASSERT_EQ(inst.solutions.size(), 1u) << d;
    // q = 1 - (d / 4)^2 straight ahead.
    EXPECT_NEAR(inst.solutions[0].quality, 1 - (d / 4) * (d / 4), 1e-12) << d;
    EXPECT_LT(inst.solutions[0].quality, last);
    last = inst.solutions[0].quality;
  }
  // Off axis the bearing term multiplies in: 2 m away at 45 degrees.
  Problem p;
  p.robots = {Follower("F", 0, 0, 0), Leader("L", std::sqrt(2.0), std::sqrt(2.0), 0)};
  const IqPoseVisibility v(p.robots, 2, 2);
  const Instantiation inst = InstantiateOnRobots(lib, sol, p, v, model, 0, {false, false}, 1, {});
  ASSERT_EQ(inst.solutions.size(), 1u);
  EXPECT_NEAR(inst.solutions[0].quality, 0.75 * 0.75, 1e-9);
}

TEST(IqCost, ExpectedCostAgainstReward) {
  // Cost of {F, L} with F sensing L: MS 1 + (ES 1 + EPS 1 + RPS 0.5 + CS 1 +
  // RPS 0.5) + (ES 1 + PS 1) = 7; quality 0.75 (reliability 1); navigate
  // gamma 0.5: expected cost 7 / sqrt(0.75) = 8.0829.
  EXPECT_NEAR(ExpectedCost(7, 0.75, 0.5), 7 / std::sqrt(0.75), 1e-12);
  EXPECT_NEAR(ExpectedCost(7, 0.75, 0), 7, 1e-12);
  EXPECT_TRUE(std::isinf(ExpectedCost(7, 0, 1)));
  Problem p;
  p.robots = {Follower("F", 0, 0, 0), Leader("L", 2, 0, 0)};
  const Tree params = Params({{"reliability", Tree::Number(1)}, {"ims", Tree::Bool(false)}});
  p.tasks = {Nav("nav", "F", 8.1)};
  Result r = IqAsymtre().Allocate(p, params);
  ASSERT_EQ(r.assignments.size(), 1u);
  EXPECT_NEAR(r.assignments[0].details.at("cost"), 7, 1e-12);
  EXPECT_NEAR(r.assignments[0].details.at("expected_cost"), 7 / std::sqrt(0.75), 1e-12);
  EXPECT_NEAR(r.assignments[0].score, 0.75, 1e-12);
  p.tasks = {Nav("nav", "F", 8.0)};  // the reward no longer covers the expected cost
  r = IqAsymtre().Allocate(p, params);
  EXPECT_TRUE(r.assignments.empty());
  ASSERT_EQ(r.unassigned.size(), 1u);
  EXPECT_NE(r.unassigned[0].reason.find("no beneficial bid"), std::string::npos);
  // A tracking task (gamma 2) weighs quality harder: 7 / 0.75^2 = 12.44.
  p.tasks = {Nav("trk", "F", 12.5, "track")};
  p.tasks[0].params.Set("motor_schemas", [] {
    Tree l = Tree::List();
    l.Add(Tree::String("localize"));
    return l;
  }());
  r = IqAsymtre().Allocate(p, params);
  ASSERT_EQ(r.assignments.size(), 1u);
  EXPECT_NEAR(r.assignments[0].details.at("expected_cost"), 7 / 0.5625, 1e-9);
}

TEST(IqCost, AValueBelowEveryCoalitionsCostIsReadAsAnotherMethods) {
  // F's navigate task: the least expected cost of any coalition is MS 1 +
  // gps (ES 1 + PS 1) = 3 (F has no gps, so its own is 7 / sqrt(0.75)). A
  // value of 3 is a reward in the schemas' units and 8.08 exceeds it; a
  // value below 3 (Chen et al.'s and Ren et al.'s files state 1, a task
  // without one has 0) can be no such reward, and the task is served.
  Problem p;
  p.robots = {Follower("F", 0, 0, 0), Leader("L", 2, 0, 0)};
  const Tree params = Params({{"reliability", Tree::Number(1)}, {"ims", Tree::Bool(false)}});
  p.tasks = {Nav("nav", "F", 3)};
  Result r = IqAsymtre().Allocate(p, params);
  ASSERT_EQ(r.unassigned.size(), 1u);
  EXPECT_NE(r.unassigned[0].reason.find("no beneficial bid"), std::string::npos) << r.unassigned[0].reason;
  for (const double value : {2.9, 1.0, 0.0}) {
    p.tasks = {Nav("nav", "F", value)};
    r = IqAsymtre().Allocate(p, params);
    ASSERT_EQ(r.assignments.size(), 1u) << value;
    EXPECT_EQ(Ids(p, r.assignments[0].robots), (std::vector<std::string>{"F", "L"}));
    EXPECT_NEAR(r.assignments[0].details.at("expected_cost"), 7 / std::sqrt(0.75), 1e-12);
    EXPECT_FALSE(r.assignments[0].details.contains("reward"));
    bool unbounded = false;
    for (const TraceEntry& e : r.trace) unbounded |= e.why.find("reward unbounded") != std::string::npos;
    EXPECT_TRUE(unbounded) << value;
  }
}

TEST(IqCounts, FeasibleVersusExecutableOnAHandCheckedTeam) {
  // L1 and L2 lead; F1 sees L1 at 2 m; F2 sees F1 at 2 m (and not L1, 4 m:
  // the edge of range); L2 is far away.
  Problem p;
  p.robots = {Leader("L1", 4, 0, kPi / 2), Follower("F1", 2, 0, 0), Follower("F2", 0, 0, 0),
              Leader("L2", 20, 20, 0)};
  p.tasks = {Nav("nav_F1", "F1", 100), Nav("nav_F2", "F2", 100)};
  IqAsymtreConfig c;
  const IqPoseVisibility v(p.robots, 2, 2);
  // Feasible: any set with a leader and a follower: (2^2 - 1)(2^2 - 1) = 9.
  // Executable: {F1, L1} and the chain {F2, F1, L1}.
  CoalitionCounts n = CountCoalitions(p, v, c);
  EXPECT_EQ(n.feasible, 9);
  EXPECT_EQ(n.executable, 2);
  EXPECT_EQ(n.tasks_enabled, 2);
  c.k = 2;  // pairs only: 2 x 2 feasible, {F1, L1} executable
  n = CountCoalitions(p, v, c);
  EXPECT_EQ(n.feasible, 4);
  EXPECT_EQ(n.executable, 1);
  EXPECT_EQ(n.tasks_enabled, 1);
  // A busy robot is in no coalition.
  p.robots[0].busy = true;
  c.k = 0;
  n = CountCoalitions(p, IqPoseVisibility(p.robots, 2, 2), c);
  EXPECT_EQ(n.feasible, 3);  // {F1,L2}, {F2,L2}, {F1,F2,L2}
  EXPECT_EQ(n.executable, 0);
}

TEST(IqEasyAuction, PicksTheCheapestExecutableCoalition) {
  // Two leaders in view, at 1.5 m and 3 m; they see each other too, so
  // {F, near, far} is executable as a chain but costs more.
  Problem p;
  p.robots = {Follower("F", 0, 0, 0), Leader("near", 1.5, 0.5, -kPi / 2),
              Leader("far", 3, 0, kPi), Follower("G", 10, 10, 0)};
  p.tasks = {Nav("nav_F", "F", 50)};
  const Result r = IqAsymtre().Allocate(p, Tree());
  ASSERT_EQ(r.assignments.size(), 1u);
  EXPECT_EQ(Ids(p, r.assignments[0].robots), (std::vector<std::string>{"F", "near"}));
  EXPECT_EQ(p.robots[r.assignments[0].leader].id, "near");
  EXPECT_EQ(r.stats.executable, 3);  // {F,near}, {F,far}, {F,near,far}
  // Every bid was costed, and the award is the lowest expected cost.
  double best = 1e9;
  for (const TraceEntry& e : r.trace) {
    if (e.step == "Algorithm 2: Easy Auction bid") best = std::min(best, e.score);
  }
  EXPECT_DOUBLE_EQ(r.assignments[0].details.at("expected_cost"), best);
  // Conflicts: a second follower who sees only `near` gets it when the first
  // can take `far` at little extra expected cost (greedy by net value).
  p.robots[3] = Follower("G", 1.5, 2.5, -kPi / 2);  // 2 m above near, looking down
  p.tasks.push_back(Nav("nav_G", "G", 50));
  const Result two = IqAsymtre().Allocate(p, Tree());
  EXPECT_EQ(two.assignments.size(), 2u);
}

TEST(IqImsAuction, CreatesFindEntityRequestWithPrecondition) {
  // F faces away from L and L faces away from F: no executable coalition.
  Problem p;
  p.robots = {Follower("F", 0, 0, kPi), Leader("L", 2, 0, 0)};
  p.tasks = {Nav("nav_F", "F", 40)};
  const Result r = IqAsymtre().Allocate(p, Tree());
  EXPECT_TRUE(r.assignments.empty());
  ASSERT_EQ(r.plan.size(), 1u);
  const PlanStep& s = r.plan[0];
  EXPECT_EQ(s.type, "find-entity");
  EXPECT_EQ(s.id, "find-entity:F->L");
  EXPECT_EQ(s.robots, (std::vector<int>{0}));  // the follower searches (cheaper than L: one CS fewer)
  EXPECT_EQ(s.target, 1);
  EXPECT_EQ(s.enables, 0);
  // find-entity 2 + 0.5 * 2 m, then {F, L} at cost 7 and quality 0.75 * 0.8.
  EXPECT_NEAR(s.score, 3, 1e-12);
  EXPECT_NEAR(s.details.at("enabled_expected_cost"), 7 / std::sqrt(0.6), 1e-9);
  ASSERT_EQ(r.unassigned.size(), 1u);
  EXPECT_NE(r.unassigned[0].reason.find("waits on find-entity:F->L"), std::string::npos);
  // Both F and L bid for the information task (Fig. 8(c)).
  int requests = 0;
  for (const TraceEntry& e : r.trace) {
    requests += e.step == "Algorithm 2: IMS Auction information task request";
  }
  EXPECT_EQ(requests, 2);
  // Without the IMS phase, no plan.
  EXPECT_TRUE(IqAsymtre().Allocate(p, Params({{"ims", Tree::Bool(false)}})).plan.empty());
  // A leader out of comm range cannot help: no request.
  p.robots[1].pose->x = 40;
  EXPECT_TRUE(IqAsymtre().Allocate(p, Tree()).plan.empty());
}

TEST(IqParams, BadParamsThrowWithTheirPath) {
  Problem p;
  p.robots = {Follower("F", 0, 0, 0), Leader("L", 2, 0, 0)};
  p.tasks = {Nav("nav", "F", 10)};
  try {
    IqAsymtre().Allocate(p, Params({{"bogus", Tree::Number(1)}}));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "allocation.params.bogus");
  }
  try {
    IqAsymtre().Allocate(p, Params({{"reliability", Tree::Number(1.5, "allocation.params.reliability")}}));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "allocation.params.reliability");
  }
  p.tasks[0].params.Set("speed", Tree::Number(1));
  try {
    IqAsymtre().Allocate(p, Tree());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "tasks[0].params.speed");
  }
  p.tasks[0].params = Tree::Map();
  p.tasks[0].params.Set("robot", Tree::String("nobody"));
  EXPECT_THROW(IqAsymtre().Allocate(p, Tree()), InputError);
  // A task type without motor schemas is reported, not thrown.
  p.tasks[0] = Task{};
  p.tasks[0].id = "push";
  p.tasks[0].type = "box_push";
  const Result r = IqAsymtre().Allocate(p, Tree());
  ASSERT_EQ(r.unassigned.size(), 1u);
  EXPECT_NE(r.unassigned[0].reason.find("names no motor schemas"), std::string::npos);
  EXPECT_NE(Registry::Global().Find("iq-asymtre"), nullptr);
}

// ---------------------------------------------------------- reproductions

// scenarios/papers/zhang_parker_fig6_table2.yaml: four groups 15 m apart,
// each one follower (facing +x) and two leaders 2 m ahead, 1 m to either side;
// the upper leader faces the lower one.
Problem Fig6() {
  Problem p;
  p.name = "zhang_parker_fig6_table2";
  const double corners[4][2] = {{0, 0}, {15, 0}, {0, 15}, {15, 15}};
  for (int g = 0; g < 4; ++g) {
    const double x = corners[g][0], y = corners[g][1];
    const std::string n = std::to_string(g + 1);
    p.robots.push_back(Follower("F" + n, x, y, 0));
    p.robots.push_back(Leader("L" + n + "a", x + 2, y + 1, -kPi / 2));
    p.robots.push_back(Leader("L" + n + "b", x + 2, y - 1, 0));
  }
  for (int g = 1; g <= 4; ++g) {
    p.tasks.push_back(Nav("loc_F" + std::to_string(g), "F" + std::to_string(g), 100, "localize"));
  }
  return p;
}

TEST(IqReproduction, Fig6Table2ExecutableVersusFeasible) {
  const Problem p = Fig6();
  Result r = RunMethod("iq-asymtre", p, Tree());
  // Table II, row "Fig. 6": Feas. 3824 in the paper; (2^8 - 1)(2^4 - 1) =
  // 3825 sets hold a leader and a follower (the paper's 2^12 - 2^8 - 2^4
  // forgets to add back the empty set).
  EXPECT_EQ(r.stats.feasible, 3825);
  EXPECT_EQ(r.stats.executable, 12);                  // Table II, Fig. 6: Exec. 12
  EXPECT_EQ(r.stats.extra.at("tasks_enabled"), 4);    // Table II, Fig. 6: Foll. Enab. 4/4
  Result k3 = RunMethod("iq-asymtre", p, Params({{"k", Tree::Number(3)}}));
  EXPECT_EQ(k3.stats.feasible, 192);                  // Table II, Fig. 6: Feas. n.s.a 192
  EXPECT_EQ(k3.stats.executable, 12);                 // Table II, Fig. 6: Exec. n.s.a 12
  // Every follower localizes through a leader of its own group (both are
  // equally good; the tie goes to the first listed).
  ASSERT_EQ(r.assignments.size(), 4u);
  for (int g = 1; g <= 4; ++g) {
    const std::string n = std::to_string(g);
    const Assignment* a = Find(r, p, "loc_F" + n);
    ASSERT_NE(a, nullptr);
    EXPECT_EQ(Ids(p, a->robots), (std::vector<std::string>{"F" + n, "L" + n + "a"}));
  }
}

TEST(IqReproduction, Section1FifteenRobotsSizeThree) {
  // Section I: with 15 robots and coalitions of at most 3 there are 575
  // possible coalitions: with every robot a leader-capable follower, every
  // such set is feasible for some robot's task.
  Problem p;
  for (int i = 0; i < 15; ++i) {
    Robot r = Leader("R" + std::to_string(i), 5.0 * i, 0, 0);
    p.robots.push_back(r);
    p.tasks.push_back(Nav("t" + std::to_string(i), r.id, 100));
  }
  IqAsymtreConfig c;
  c.k = 3;
  // Feasible needs a chain over exactly the set ending at a gps robot: every
  // nonempty set of leaders qualifies.
  EXPECT_EQ(CountCoalitions(p, IqPoseVisibility(p.robots, 2, 2), c).feasible, 575);
}

// scenarios/papers/zhang_parker_fig5_line.yaml: rows of 1..9 followers 2 m
// apart, all facing the leader at the front (+x), rows 6 m apart.
Problem Line() {
  Problem p;
  p.name = "zhang_parker_fig5_line";
  for (int n = 1; n <= 9; ++n) {
    const double y = 6.0 * (n - 1);
    const std::string row = std::to_string(n);
    for (int i = n; i >= 1; --i) {
      // F<row>_<i>: i = 1 is the last follower (the one that needs to localize).
      p.robots.push_back(Follower("F" + row + "_" + std::to_string(i), 2.0 * (i - 1), y, 0));
    }
    p.robots.push_back(Leader("L" + row, 2.0 * n, y, 0));
    p.tasks.push_back(Nav("nav_line" + row, "F" + row + "_1", 1000));
  }
  return p;
}

TEST(IqReproduction, Fig5CoalitionQualityOfALineOfFollowers) {
  const Problem p = Line();
  const Tree params = Params({{"reliability", Tree::Number(1)}, {"max_states", Tree::Number(20000)}});
  const Result r = RunMethod("iq-asymtre", p, params);
  ASSERT_EQ(r.assignments.size(), 9u);
  for (int n = 1; n <= 9; ++n) {
    const Assignment* a = Find(r, p, "nav_line" + std::to_string(n));
    ASSERT_NE(a, nullptr) << n;
    // Fig. 4: the only coalition is the grand coalition of the row.
    EXPECT_EQ(static_cast<int>(a->robots.size()), n + 1) << n;
    // Section IV-A / Fig. 5: 0.75 per fiducial link (2 m straight ahead,
    // 1 - (2/4)^2), leader localization 1, no scaling of transferred
    // information: 0.75^N.
    EXPECT_NEAR(a->score, std::pow(0.75, n), 1e-12) << n;
    EXPECT_EQ(a->details.at("cost"), 4.0 * n + 3) << n;
  }
  EXPECT_NEAR(Find(r, p, "nav_line1")->score, 0.75, 1e-12);
  EXPECT_NEAR(Find(r, p, "nav_line9")->score, 0.0750847, 1e-6);
  // Section IV-A: long chains lose to the reward once expected cost counts:
  // with reward 30 and gamma 0.5 only lines of 1-3 followers are worth it
  // ((4N + 3) / 0.75^(N/2): 8.08, 14.67, 23.09, 33.78, ...).
  Problem cheap = p;
  for (Task& t : cheap.tasks) t.value = 30;
  const Result c = RunMethod("iq-asymtre", cheap, Params({{"reliability", Tree::Number(1)},
                                                          {"max_states", Tree::Number(20000)},
                                                          {"ims", Tree::Bool(false)}}));
  EXPECT_EQ(c.assignments.size(), 3u);
  for (int n = 1; n <= 9; ++n) {
    EXPECT_EQ(Find(c, cheap, "nav_line" + std::to_string(n)) != nullptr, n <= 3) << n;
  }
}

TEST(IqReproduction, Fig5LineWithOcclusion) {
  // Fig. 4: each robot blocks the view of the robot behind it. With 5 m
  // sensors the second robot ahead (4 m) is in range, so only occlusion
  // keeps the grand coalition the only one.
  Problem p;
  for (int i = 3; i >= 1; --i) p.robots.push_back(Follower("F" + std::to_string(i), 2.0 * (i - 1), 0, 0));
  p.robots.push_back(Leader("L", 6, 0, 0));
  for (Robot& r : p.robots) r.devices[r.type == "leader" ? 1 : 0].attributes["range"] = 5;
  p.tasks = {Nav("nav", "F1", 1000)};
  IqAsymtreConfig c;
  EXPECT_EQ(CountCoalitions(p, Occluding(p.robots, {}), c).executable, 1);
  EXPECT_GT(CountCoalitions(p, IqPoseVisibility(p.robots, 2, 2), c).executable, 1);
}

// scenarios/papers/zhang_parker_table2_conf<N>.yaml: configurations with the
// counts of Table II's rows (random ones drawn until they matched, row 4
// built by hand; rows 1 and 7 below, as sighting graphs). Robots
// L1..L8 then F1..F4: {leader, x, y, theta}.
struct PlacedRobot {
  bool leader;
  double x, y, theta;
};
struct TableRow {
  int row, enabled, executable, executable_nsa;
  PlacedRobot robots[12];
};
const TableRow kTable2[] = {
    {2, 3, 13, 9, {{true, 6.0, 1.85, -0.15}, {true, 2.83, 8.27, 1.84}, {true, 10.48, 9.76, -2.6}, {true, 2.57, 6.53, 2.01}, {true, 11.7, 3.72, -0.73}, {true, 2.94, 6.01, -1.8}, {true, 8.68, 4.42, -2.76}, {true, 2.5, 10.01, -2.05}, {false, 8.05, 7.9, 3.1}, {false, 10.56, 0.32, 2.3}, {false, 10.15, 11.37, 0.6}, {false, 9.74, 1.13, -0.32}}},
    {3, 2, 3, 3, {{true, 0.44, 10.2, -2.42}, {true, 4.29, 6.4, -0.0}, {true, 6.94, 6.21, 0.72}, {true, 8.97, 10.79, -0.07}, {true, 10.76, 8.2, -2.43}, {true, 5.96, 6.59, -0.56}, {true, 8.0, 8.19, -2.54}, {true, 11.9, 1.26, 0.45}, {false, 10.51, 2.38, 2.25}, {false, 0.25, 6.97, -0.03}, {false, 5.01, 0.43, 1.17}, {false, 1.63, 10.07, -2.68}}},
    {4, 2, 5, 3, {{true, 2.2, 0.0, 0.0}, {true, 4.4, 0.0, 0.0}, {true, 6.6, 0.0, 0.0}, {true, 8.8, 0.0, 0.0}, {true, 2.2, 10.0, 0.0}, {true, 30.0, 0.0, 0.0}, {true, 30.0, 10.0, 0.0}, {true, 30.0, 20.0, 0.0}, {false, 0.0, 0.0, 0.0}, {false, 0.0, 10.0, 0.0}, {false, 20.0, 0.0, 0.0}, {false, 20.0, 10.0, 0.0}}},
    {5, 2, 6, 5, {{true, 8.02, 9.48, -0.5}, {true, 2.72, 8.19, 3.11}, {true, 9.99, 1.3, -0.29}, {true, 2.4, 8.9, 1.87}, {true, 4.35, 0.93, 0.78}, {true, 1.01, 6.79, 2.54}, {true, 1.15, 8.86, -2.62}, {true, 8.5, 4.59, -1.68}, {false, 0.04, 0.57, -2.13}, {false, 10.4, 4.64, 1.73}, {false, 7.27, 6.43, -2.87}, {false, 1.54, 2.04, -2.24}}},
    {6, 1, 3, 3, {{true, 7.83, 9.28, -2.7}, {true, 2.89, 6.26, 1.88}, {true, 4.9, 0.76, -1.12}, {true, 1.81, 10.81, -2.72}, {true, 3.19, 3.46, 1.73}, {true, 4.85, 1.69, 1.6}, {true, 0.08, 10.83, -2.54}, {true, 8.45, 1.33, -2.25}, {false, 11.03, 11.77, -0.69}, {false, 11.22, 11.24, 2.06}, {false, 0.35, 11.39, -2.86}, {false, 11.64, 7.09, -1.53}}},
    {8, 4, 4, 4, {{true, 10.24, 4.65, 2.51}, {true, 2.08, 10.88, -0.49}, {true, 7.28, 6.36, -2.95}, {true, 8.22, 11.14, 1.2}, {true, 9.82, 2.89, 3.11}, {true, 10.52, 6.45, 2.07}, {true, 10.79, 8.47, 2.18}, {true, 5.0, 1.46, -3.06}, {false, 3.22, 4.16, -2.68}, {false, 5.78, 0.75, -2.48}, {false, 6.51, 1.21, -0.58}, {false, 0.58, 3.83, -2.67}}},
    {9, 4, 11, 9, {{true, 2.69, 0.14, -3.03}, {true, 8.02, 4.18, 0.68}, {true, 3.78, 9.97, 1.01}, {true, 11.68, 9.95, -1.48}, {true, 11.26, 1.56, -1.1}, {true, 6.55, 6.86, 2.79}, {true, 10.06, 2.79, 0.23}, {true, 2.95, 4.22, -0.62}, {false, 8.49, 6.12, -0.61}, {false, 1.38, 9.38, -0.98}, {false, 5.07, 2.64, -2.34}, {false, 9.03, 8.35, 1.93}}},
    {10, 4, 12, 11, {{true, 6.5, 9.83, -0.19}, {true, 1.43, 11.77, 1.37}, {true, 11.77, 3.16, 0.78}, {true, 10.21, 2.6, 0.44}, {true, 2.6, 5.61, -0.24}, {true, 10.2, 3.59, 0.61}, {true, 6.47, 1.57, -1.95}, {true, 10.08, 9.31, -0.24}, {false, 5.16, 10.07, -1.24}, {false, 6.4, 3.39, 0.76}, {false, 10.31, 8.15, 0.31}, {false, 3.82, 1.97, 2.13}}},
};

TEST(IqReproduction, Table2RowsFromReconstructedConfigurations) {
  for (const TableRow& row : kTable2) {
    Problem p;
    int leaders = 0, followers = 0;
    for (const auto& [leader, x, y, theta] : row.robots) {  // NOLINT
      p.robots.push_back(leader ? Leader("L" + std::to_string(++leaders), x, y, theta)
                                : Follower("F" + std::to_string(++followers), x, y, theta));
    }
    for (int f = 1; f <= 4; ++f) {
      p.tasks.push_back(Nav("loc_F" + std::to_string(f), "F" + std::to_string(f), 100, "localize"));
    }
    const Result any = RunMethod("iq-asymtre", p, Tree());
    EXPECT_EQ(any.stats.extra.at("tasks_enabled"), row.enabled) << row.row;  // Table II: Foll. Enab.
    EXPECT_EQ(any.stats.executable, row.executable) << row.row;             // Table II: Exec.
    EXPECT_EQ(any.stats.feasible, 3825) << row.row;                         // Table II: Feas. (3824)
    const Result nsa = RunMethod("iq-asymtre", p, Params({{"k", Tree::Number(3)}}));
    EXPECT_EQ(nsa.stats.executable, row.executable_nsa) << row.row;         // Table II: Exec. n.s.a
    EXPECT_EQ(nsa.stats.feasible, 192) << row.row;                          // Table II: Feas. n.s.a
    // Only enabled followers' tasks are assigned, each robot at most once
    // (followers that share their only leader cannot all be served at once).
    EXPECT_GE(static_cast<int>(any.assignments.size()), 1) << row.row;
    EXPECT_LE(static_cast<int>(any.assignments.size()), row.enabled) << row.row;
    std::vector<int> used;
    for (const Assignment& a : any.assignments) used.insert(used.end(), a.robots.begin(), a.robots.end());
    std::sort(used.begin(), used.end());
    EXPECT_EQ(std::adjacent_find(used.begin(), used.end()), used.end()) << row.row;
  }
}

// scenarios/papers/zhang_parker_table2_conf{1,7}.yaml: Table II rows 1 and 7
// as explicit sighting graphs (random graphs drawn until they matched; no
// random placement matched within our budget). {observer, target} indices,
// L1..L8 = 0..7, F1..F4 = 8..11; every sighting by fiducial, quality 0.6.
struct GraphRow {
  int row, enabled, executable, executable_nsa;
  std::vector<std::pair<int, int>> sightings;
};

TEST(IqReproduction, Table2Rows1And7FromSightingGraphs) {
  const GraphRow rows[] = {
    {1, 4, 33, 17, {{1, 3}, {2, 7}, {3, 5}, {3, 6}, {8, 3}, {9, 3}, {11, 3}, {4, 6}, {8, 4}, {11, 5}, {10, 7}}},
    {7, 2, 15, 9, {{1, 3}, {3, 4}, {9, 3}, {6, 7}, {9, 7}, {10, 7}, {10, 9}}},
  };
  for (const GraphRow& row : rows) {
    Problem p;
    for (int i = 1; i <= 8; ++i) p.robots.push_back(Leader("L" + std::to_string(i), 0, 0, 0));
    for (int i = 1; i <= 4; ++i) p.robots.push_back(Follower("F" + std::to_string(i), 0, 0, 0));
    for (Robot& r : p.robots) r.pose.reset();
    auto table = std::make_shared<Table>();
    for (const auto& [o, t] : row.sightings) table->Add(o, o < 8 ? 1 : 0, t, 0.6);
    p.visibility = table;
    for (int f = 1; f <= 4; ++f) {
      p.tasks.push_back(Nav("loc_F" + std::to_string(f), "F" + std::to_string(f), 100, "localize"));
    }
    const Result any = RunMethod("iq-asymtre", p, Tree());
    EXPECT_EQ(any.stats.extra.at("tasks_enabled"), row.enabled) << row.row;  // Table II: Foll. Enab.
    EXPECT_EQ(any.stats.executable, row.executable) << row.row;             // Table II: Exec.
    EXPECT_EQ(any.stats.feasible, 3825) << row.row;                         // Table II: Feas. (3824)
    const Result nsa = RunMethod("iq-asymtre", p, Params({{"k", Tree::Number(3)}}));
    EXPECT_EQ(nsa.stats.executable, row.executable_nsa) << row.row;         // Table II: Exec. n.s.a
    EXPECT_EQ(nsa.stats.feasible, 192) << row.row;                          // Table II: Feas. n.s.a
  }
}

// scenarios/papers/zhang_parker_fig8.yaml.
Problem Fig8() {
  Problem p;
  p.name = "zhang_parker_fig8";
  p.robots = {Follower("F1", 0, 8, 0), Leader("L1", 2, 8, 0), Follower("F2", 0, 4, 0),
              Leader("L2", 2, 4, 0), Follower("F3", 0, 0, kPi), Leader("L3", 2, 0, 0)};
  for (int i = 1; i <= 3; ++i) {
    p.tasks.push_back(Nav("nav_F" + std::to_string(i), "F" + std::to_string(i), 40));
  }
  return p;
}

TEST(IqReproduction, Fig8TaskWithNoExecutableCoalition) {
  const Problem p = Fig8();
  const Result r = RunMethod("iq-asymtre", p, Tree());
  // Fig. 8(a)-(b): two assignments in the Easy Auction.
  ASSERT_EQ(r.assignments.size(), 2u);
  EXPECT_EQ(Ids(p, Find(r, p, "nav_F1")->robots), (std::vector<std::string>{"F1", "L1"}));
  EXPECT_EQ(Ids(p, Find(r, p, "nav_F2")->robots), (std::vector<std::string>{"F2", "L2"}));
  EXPECT_EQ(Find(r, p, "nav_F3"), nullptr);
  EXPECT_EQ(r.stats.extra.at("tasks_enabled"), 2);
  EXPECT_EQ(r.stats.executable, 2);
  // Fig. 8(b)-(c): the IMS Auction yields a find-entity task for the bottom
  // follower, a precondition of nav_F3.
  ASSERT_EQ(r.plan.size(), 1u);
  EXPECT_EQ(r.plan[0].id, "find-entity:F3->L3");
  EXPECT_EQ(Ids(p, r.plan[0].robots), (std::vector<std::string>{"F3"}));
  EXPECT_EQ(p.robots[r.plan[0].target].id, "L3");
  EXPECT_EQ(p.tasks[r.plan[0].enables].id, "nav_F3");
  ASSERT_EQ(r.unassigned.size(), 1u);
  EXPECT_EQ(p.tasks[r.unassigned[0].task].id, "nav_F3");
  // Fig. 8(d): once F3 has found L3 (it turns to face it), nav_F3 has an
  // executable coalition and is assigned in the Easy Auction.
  Problem after = p;
  after.robots[4].pose->theta = 0;
  const Result done = RunMethod("iq-asymtre", after, Tree());
  EXPECT_EQ(done.assignments.size(), 3u);
  EXPECT_EQ(Ids(after, Find(done, after, "nav_F3")->robots), (std::vector<std::string>{"F3", "L3"}));
  EXPECT_TRUE(done.plan.empty());
}

}  // namespace
}  // namespace coalesce::allocation
