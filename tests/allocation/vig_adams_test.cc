// Vig and Adams (IEEE T-RO 2006): unit tests per step of the method and the
// reproductions of section V. The reproduction instances are built here in
// C++ and mirror scenarios/papers/vig_adams_*.yaml exactly; the YAML files
// are the source of truth (their comments say what was reconstructed).
#include "allocation/vig_adams.h"

#include "allocation/instances.h"

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <set>

#include "allocation/csp.h"
#include "allocation/method.h"

namespace coalesce::allocation {
namespace {

// ------------------------------------------------------------- builders

Device Dev(const std::string& kind, std::map<std::string, double> attrs = {}) {
  Device d;
  d.kind = kind;
  d.name = kind;
  d.attributes = std::move(attrs);
  return d;
}

Robot MakeRobot(const std::string& id, const std::string& type, std::vector<Device> devices) {
  Robot r;
  r.id = id;
  r.type = type;
  r.devices = std::move(devices);
  for (size_t i = 0; i < r.devices.size(); ++i) r.devices[i].name += std::to_string(i);
  return r;
}

// Plain numeric form with one summed dimension `capability` (Table I).
Problem TableOneReading(double r1, double r2, double r3, double t1, double t2) {
  Problem p;
  p.name = "vig_adams_table1";
  p.space.dimensions = {{"capability", Combine::kSum, 0}};
  const double caps[3] = {r1, r2, r3};
  for (int i = 0; i < 3; ++i) {
    Robot r;
    r.id = "robot" + std::to_string(i + 1);
    r.resources = {caps[i]};
    p.robots.push_back(r);
  }
  const double values[2] = {t1, t2};
  for (int j = 0; j < 2; ++j) {
    Task t;
    t.id = "task" + std::to_string(j + 1);
    t.value = values[j];
    t.coalition_requires = {values[j]};
    p.tasks.push_back(t);
  }
  return p;
}

VigAdamsOptions TableOneOptions(bool with_bc) {
  VigAdamsOptions o;
  o.k = 2;
  o.window = 0.3;
  o.balance = with_bc ? 1 : 0;
  return o;
}

// The 40-robot, 55-unit box-pushing instance of section V-A (device form).
Problem FtcForty() {
  Problem p;
  p.name = "vig_adams_ftc40";
  p.space.kinds = {
      {"laser", 1, {}}, {"bumper", 2, {{"force", 25, Combine::kSum}}}, {"comm", 3, {}}};
  p.space.dimensions = VigAdams::Dimensions(p.space);
  for (int i = 1; i <= 40; ++i) {
    const double force = i <= 20 ? 5 : (i <= 33 ? 15 : 25);
    const std::string type = i <= 20 ? "small" : (i <= 33 ? "medium" : "large");
    p.robots.push_back(MakeRobot("r" + std::to_string(i), type,
                                 {Dev("bumper", {{"force", force}}), Dev("laser"), Dev("comm")}));
  }
  Task t;
  t.id = "push_box";
  t.type = "box_push";
  t.value = 55;
  t.coalition_requires.assign(p.space.dimensions.size(), 0.0);
  t.robot_requires.assign(p.space.dimensions.size(), 0.0);
  t.coalition_requires[p.space.DimensionIndex("bumper.force")] = 55;
  t.robot_requires[p.space.DimensionIndex("laser")] = 1;
  t.robot_requires[p.space.DimensionIndex("comm")] = 1;
  p.tasks.push_back(t);
  // As the loader does (ValidateProblem checks every robot's vector).
  for (Robot& r : p.robots) DeriveRobotResources(p.space, r);
  return p;
}

VigAdamsOptions FtcOptions(char variant) {
  VigAdamsOptions o;
  o.k = 15;
  o.window = 0.05;
  o.class_reduction = true;
  if (variant == 'a') {
    o.balance = 0;
  } else {
    o.ftc = true;
    o.w_balance = 0.5;
    o.lambda = 0.5;
    o.size_function =
        variant == 'b' ? SizeFunctionKind::kDecreasing : SizeFunctionKind::kIncreasing;
  }
  return o;
}

std::vector<std::string> Ids(const Problem& p, const std::vector<int>& robots) {
  std::vector<std::string> out;
  for (int r : robots) out.push_back(p.robots[r].id);
  return out;
}

// The pusher-watcher box-pushing task of Fig. 1: two pushers (bumper and
// camera each) and a watcher (laser and camera); the laser and the watcher's
// camera on one robot, the bumpers on different robots, neither bumper on the
// laser's robot.
Problem PusherWatcher() {
  Problem p;
  p.space.kinds = {{"bumper", 1, {}}, {"laser", 2, {}}, {"camera", 3, {}}};
  p.space.dimensions = VigAdams::Dimensions(p.space);
  p.robots.push_back(MakeRobot("p1", "pusher", {Dev("bumper"), Dev("camera")}));
  p.robots.push_back(MakeRobot("p2", "pusher", {Dev("bumper"), Dev("camera")}));
  p.robots.push_back(MakeRobot("w", "watcher", {Dev("laser"), Dev("camera")}));
  p.robots.push_back(MakeRobot("x", "spotter", {Dev("camera")}));
  Task t;
  t.id = "push";
  t.value = 100;
  for (const auto& [slot, kind] :
       std::vector<std::pair<std::string, std::string>>{{"bumper_1", "bumper"},
                                                        {"bumper_2", "bumper"},
                                                        {"laser", "laser"},
                                                        {"camera_1", "camera"},
                                                        {"camera_2", "camera"},
                                                        {"camera_3", "camera"}}) {
    Need n;
    n.slot = slot;
    n.kind = kind;
    t.needs.push_back(n);
  }
  using K = Constraint::Kind;
  t.constraints = {
      {K::kSame, {"laser", "camera_3"}},      {K::kSame, {"bumper_1", "camera_1"}},
      {K::kSame, {"bumper_2", "camera_2"}},   {K::kDifferent, {"bumper_1", "bumper_2"}},
      {K::kDifferent, {"bumper_1", "laser"}}, {K::kDifferent, {"bumper_2", "laser"}}};
  p.tasks.push_back(t);
  return p;
}

std::vector<int> DomainRobots(const CspVariable& v) {
  std::vector<int> robots;
  for (const CspValue& x : v.domain) robots.push_back(x.robot);
  return robots;
}

const CspVariable& Var(const LocationalCsp& csp, const std::string& name) {
  for (const CspVariable& v : csp.variables) {
    if (v.name == name) return v;
  }
  ADD_FAILURE() << "no variable " << name;
  return csp.variables.front();
}

// ------------------------------------------------------------- the CSP (IV-B)

TEST(VigAdamsCsp, ArcConsistencyPrunesTheSpotterFromEverySlot) {
  const Problem p = PusherWatcher();
  LocationalCsp csp = BuildLocationalCsp(p, 0, {0, 1, 2, 3});
  ASSERT_EQ(csp.variables.size(), 6u);
  // Before: every camera slot may take any of the four cameras.
  EXPECT_EQ(DomainRobots(Var(csp, "camera_3")), (std::vector<int>{0, 1, 2, 3}));
  ASSERT_TRUE(EnforceArcConsistency(csp));
  // camera_3 is bound to the laser's robot, camera_1/2 to a bumper's robot.
  EXPECT_EQ(DomainRobots(Var(csp, "camera_3")), (std::vector<int>{2}));
  EXPECT_EQ(DomainRobots(Var(csp, "camera_1")), (std::vector<int>{0, 1}));
  EXPECT_EQ(DomainRobots(Var(csp, "camera_2")), (std::vector<int>{0, 1}));
  EXPECT_EQ(DomainRobots(Var(csp, "laser")), (std::vector<int>{2}));
}

TEST(VigAdamsCsp, FullSolveAssignsPushersAndWatcher) {
  const Problem p = PusherWatcher();
  const LocationalCsp csp = BuildLocationalCsp(p, 0, {0, 1, 2});
  const auto solution = SolveLocationalCsp(csp);
  ASSERT_TRUE(solution.has_value());
  std::map<std::string, int> by_slot;
  for (size_t v = 0; v < csp.variables.size(); ++v)
    by_slot[csp.variables[v].name] = (*solution)[v].robot;
  EXPECT_EQ(by_slot["laser"], 2);
  EXPECT_EQ(by_slot["camera_3"], 2);
  EXPECT_NE(by_slot["bumper_1"], by_slot["bumper_2"]);
  EXPECT_EQ(by_slot["camera_1"], by_slot["bumper_1"]);
  EXPECT_EQ(by_slot["camera_2"], by_slot["bumper_2"]);
}

TEST(VigAdamsCsp, OneBumperCannotFillBothBumperSlots) {
  const Problem p = PusherWatcher();
  LocationalCsp csp = BuildLocationalCsp(p, 0, {0, 2});  // p1 and the watcher only
  EXPECT_FALSE(EnforceArcConsistency(csp));
}

TEST(VigAdamsMethod, PusherWatcherCoalitionAndSlots) {
  const Problem p = PusherWatcher();
  VigAdamsOptions o;
  o.k = 4;
  const Result r = VigAdams().Allocate(p, o);
  ASSERT_EQ(r.assignments.size(), 1u);
  // x adds an unutilised camera (cost 1), so {p1, p2, w} is best: e = 100.
  EXPECT_EQ(Ids(p, r.assignments[0].robots), (std::vector<std::string>{"p1", "p2", "w"}));
  EXPECT_DOUBLE_EQ(r.assignments[0].score, 100);
  EXPECT_EQ(r.assignments[0].slots.at("laser"), 2);
  EXPECT_EQ(r.assignments[0].slots.at("camera_3"), 2);
  EXPECT_EQ(r.assignments[0].slots.at("bumper_1"), 0);
  EXPECT_EQ(r.assignments[0].slots.at("bumper_2"), 1);
}

TEST(VigAdamsMethod, OfInterchangeableRobotsTheNearestTheTaskGo) {
  // Four robots of one class (section IV-D): any two give the same value.
  // The nearest the task's place go (a leader of a far group went to a
  // follower that could not see it, zhang_parker_fig6_live), and with
  // nearest_members: false the lowest indices, as the papers' Fig. 4 lists.
  Problem p;
  p.space.kinds = {{"bumper", 1, {}}};
  p.space.dimensions = VigAdams::Dimensions(p.space);
  for (int i = 0; i < 4; ++i) {
    p.robots.push_back(MakeRobot("r" + std::to_string(i), "pusher", {Dev("bumper")}));
    p.robots.back().pose = Position{1.0 * i, 0, 0};
  }
  Task t;
  t.id = "push";
  t.value = 10;
  t.place = Position{3.5, 0, 0};
  for (const char* slot : {"a", "b"}) {
    Need n;
    n.slot = slot;
    n.kind = "bumper";
    t.needs.push_back(n);
  }
  t.constraints = {{Constraint::Kind::kDifferent, {"a", "b"}}};
  p.tasks.push_back(t);
  VigAdamsOptions o;
  o.k = 2;
  Result r = VigAdams().Allocate(p, o);
  ASSERT_EQ(r.assignments.size(), 1u);
  EXPECT_EQ(Ids(p, r.assignments[0].robots), (std::vector<std::string>{"r2", "r3"}));
  o.nearest_members = false;
  r = VigAdams().Allocate(p, o);
  ASSERT_EQ(r.assignments.size(), 1u);
  EXPECT_EQ(Ids(p, r.assignments[0].robots), (std::vector<std::string>{"r0", "r1"}));
}

// Three lasers that must sit on three different robots: a and b carry three
// lasers each, c one. Arc consistency passes {a,c}, {b,c} and {a,b} (every
// value has a supporting value on another robot), but only {a,b,c} can be
// assigned: the method falls back three times.
Problem ThreeDifferentLasers() {
  Problem p;
  p.space.kinds = {{"laser", 1, {}}};
  p.space.dimensions = VigAdams::Dimensions(p.space);
  p.robots.push_back(MakeRobot("a", "tri", {Dev("laser"), Dev("laser"), Dev("laser")}));
  p.robots.push_back(MakeRobot("b", "tri", {Dev("laser"), Dev("laser"), Dev("laser")}));
  p.robots.push_back(MakeRobot("c", "mono", {Dev("laser")}));
  Task t;
  t.id = "triangulate";
  t.value = 10;
  for (const char* s : {"l1", "l2", "l3"}) {
    Need n;
    n.slot = s;
    n.kind = "laser";
    t.needs.push_back(n);
  }
  t.constraints = {{Constraint::Kind::kDifferent, {"l1", "l2", "l3"}}};
  p.tasks.push_back(t);
  return p;
}

TEST(VigAdamsCsp, ArcConsistencyFalsePositive) {
  const Problem p = ThreeDifferentLasers();
  LocationalCsp csp = BuildLocationalCsp(p, 0, {0, 2});
  EXPECT_TRUE(EnforceArcConsistency(csp));
  EXPECT_FALSE(SolveLocationalCsp(csp).has_value());
}

TEST(VigAdamsMethod, FalsePositiveFallsBackToNextBestCoalition) {
  const Problem p = ThreeDifferentLasers();
  VigAdamsOptions o;
  o.k = 3;
  o.balance = 0;
  o.class_reduction = false;
  const Result r = VigAdams().Allocate(p, o);
  ASSERT_EQ(r.assignments.size(), 1u);
  EXPECT_EQ(Ids(p, r.assignments[0].robots), (std::vector<std::string>{"a", "b", "c"}));
  // 7 lasers for 3 slots: 4 unutilised at cost 1.
  EXPECT_DOUBLE_EQ(r.assignments[0].score, 6);
  EXPECT_EQ(r.stats.extra.at("csp.false_positives"), 3);
  int dropped = 0;
  for (const TraceEntry& e : r.trace) dropped += e.step == "csp" && e.verdict == "dropped";
  EXPECT_EQ(dropped, 3);
}

// ---------------------------------------------- values, BC and FTC (eq. 3, 18-21)

TEST(VigAdamsValues, ExpectedNetOutcomeSubtractsUnutilisedCost) {
  const std::vector<ResourceSpace::Dimension> dims = {{"force", Combine::kSum, 0},
                                                      {"laser", Combine::kSum, 0}};
  UnusedCost scalar;  // 1 per unit on required dimensions only
  EXPECT_DOUBLE_EQ(VigAdams::ExpectedNetOutcome(55, dims, {65, 3}, {55, 0}, scalar), 45);
  UnusedCost map;
  map.by_dimension = true;
  map.per_dimension = {{"laser", 2}};
  EXPECT_DOUBLE_EQ(VigAdams::ExpectedNetOutcome(55, dims, {65, 3}, {55, 0}, map), 49);
  map.per_dimension = {{"sonar", 2}};
  EXPECT_THROW(VigAdams::ExpectedNetOutcome(55, dims, {65, 3}, {55, 0}, map), InputError);
}

TEST(VigAdamsValues, TaskParamsOverrideTheUnusedCost) {
  // Fig. 4's instance with tasks[0].params.cost_unused = {bumper.force: 0.1}.
  Problem p = FtcForty();
  Tree cost = Tree::Map("tasks[0].params.cost_unused");
  cost.Set("bumper.force", Tree::Number(0.1, "tasks[0].params.cost_unused.bumper.force"));
  p.tasks[0].params = Tree::Map("tasks[0].params");
  p.tasks[0].params.Set("cost_unused", cost);
  VigAdamsOptions o = FtcOptions('a');
  // By value alone the exact coalitions (e = 55) still win.
  Result r = VigAdams().Allocate(p, o);
  ASSERT_EQ(r.assignments.size(), 1u);
  EXPECT_DOUBLE_EQ(r.assignments[0].score, 55);
  // With the FTC (increasing) the 5% window (e >= 52.25) now admits up to
  // 27.5 unused units: 15 small robots (75 units, e = 55 - 0.1 * 20 = 53,
  // BC 1, f(15) the largest size) beat the 11 of Fig. 4(c).
  o = FtcOptions('c');
  r = VigAdams().Allocate(p, o);
  ASSERT_EQ(r.assignments.size(), 1u);
  EXPECT_DOUBLE_EQ(r.assignments[0].score, 53);
  std::vector<std::string> fifteen;
  for (int i = 1; i <= 15; ++i) fifteen.push_back("r" + std::to_string(i));
  EXPECT_EQ(Ids(p, r.assignments[0].robots), fifteen);
  // A dimension the space does not declare is bad input, with the task's path.
  cost.Set("wheels", Tree::Number(1, "tasks[0].params.cost_unused.wheels"));
  p.tasks[0].params.Set("cost_unused", cost);
  try {
    VigAdams().Allocate(p, o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "tasks[0].params.cost_unused.wheels");
  }
}

TEST(VigAdamsValues, BalanceCoefficientByHand) {
  // Eq. 3 with taskvalue 55: 25*25*5 / (55/3)^3 = 84375 / 166375 = 0.5071375.
  EXPECT_NEAR(VigAdams::BalanceCoefficient({25, 25, 5}, 55), 0.5071375, 1e-6);
  // 15*15*25 / (55/3)^3 = 151875 / 166375 = 0.9128475.
  EXPECT_NEAR(VigAdams::BalanceCoefficient({15, 15, 25}, 55), 0.9128475, 1e-6);
  EXPECT_NEAR(VigAdams::BalanceCoefficient(std::vector<double>(11, 5.0), 55), 1.0, 1e-12);
  // Table I reading 1: 40*60 / 50^2 = 0.96; reading 3: 45*25 / 35^2 = 0.918367.
  EXPECT_NEAR(VigAdams::BalanceCoefficient({40, 60}, 100), 0.96, 1e-12);
  EXPECT_NEAR(VigAdams::BalanceCoefficient({45, 25}, 70), 0.918367, 1e-6);
}

TEST(VigAdamsValues, NetContributionsSumToTaskValue) {
  // An over-supplied coalition (25+25+15 = 65 for 55): shares scale to 55,
  // so the BC stays below 1 (the corollary of eq. 17).
  const auto r = VigAdams::NetContributions(55, {{25}, {25}, {15}}, {65}, {55});
  ASSERT_EQ(r.size(), 3u);
  EXPECT_NEAR(r[0] + r[1] + r[2], 55, 1e-12);
  EXPECT_NEAR(r[0], 55.0 * 25 / 65, 1e-12);
  const double bc = VigAdams::BalanceCoefficient(r, 55);
  EXPECT_NEAR(bc, 27.0 * (25.0 / 65) * (25.0 / 65) * (15.0 / 65), 1e-12);
  EXPECT_LT(bc, 1.0);
}

TEST(VigAdamsValues, FaultToleranceCoefficientByHand) {
  // Eq. 19 with lambda 0.5: f(3) = 1 - e^-1.5 = 0.776870, f(11) = 1 - e^-5.5 = 0.995913.
  EXPECT_NEAR(VigAdams::SizeFunction(3, 0.5, SizeFunctionKind::kIncreasing), 0.776870, 1e-6);
  EXPECT_NEAR(VigAdams::SizeFunction(11, 0.5, SizeFunctionKind::kIncreasing), 0.995913, 1e-6);
  EXPECT_NEAR(VigAdams::SizeFunction(3, 0.5, SizeFunctionKind::kDecreasing), -0.776870, 1e-6);
  // Eq. 20: 0.5 * 0.5071375 + 0.5 * 0.776870 = 0.6420036.
  EXPECT_NEAR(
      VigAdams::FaultToleranceCoefficient(0.5071375, 3, 0.5, 0.5, SizeFunctionKind::kIncreasing),
      0.6420036, 1e-6);
  // Decreasing: 0.5 * 0.9128475 - 0.5 * 0.776870 = 0.0679888.
  EXPECT_NEAR(
      VigAdams::FaultToleranceCoefficient(0.9128475, 3, 0.5, 0.5, SizeFunctionKind::kDecreasing),
      0.0679888, 1e-6);
  // Fig. 4(c): 0.5 * 1 + 0.5 * 0.995913 = 0.997957.
  EXPECT_NEAR(VigAdams::FaultToleranceCoefficient(1.0, 11, 0.5, 0.5, SizeFunctionKind::kIncreasing),
              0.997957, 1e-6);
}

TEST(VigAdamsValues, CapabilityVectorFromDevices) {
  ResourceSpace space;
  space.kinds = {{"bumper", 1, {{"force", 25, Combine::kSum}}},
                 {"camera", 2, {{"range", 6, Combine::kMax}}}};
  const auto dims = VigAdams::Dimensions(space);
  ASSERT_EQ(dims.size(), 4u);
  EXPECT_EQ(dims[1].name, "bumper.force");
  const Robot r = MakeRobot("r", "t",
                            {Dev("bumper", {{"force", 5}}), Dev("bumper", {{"force", 7}}),
                             Dev("camera", {{"range", 3}}), Dev("camera", {{"range", 4}})});
  EXPECT_EQ(VigAdams::CapabilityVector(space, dims, r), (std::vector<double>{2, 12, 2, 4}));
}

Problem TableThree(int boxes, int foraging, int sentries);

TEST(VigAdamsValues, CapabilityVectorMirrorsDeriveRobotResources) {
  // The method's own dimensions and capability vectors equal the model's
  // FinishResourceSpace and DeriveRobotResources (device form).
  for (const Problem& base : {FtcForty(), PusherWatcher(), TableThree(1, 1, 1)}) {
    Problem p = base;
    ResourceSpace bare = p.space;
    bare.dimensions.clear();
    const auto mine = VigAdams::Dimensions(bare);
    FinishResourceSpace(p.space);
    ASSERT_EQ(mine.size(), p.space.dimensions.size());
    for (size_t u = 0; u < mine.size(); ++u) {
      EXPECT_EQ(mine[u].name, p.space.dimensions[u].name);
      EXPECT_EQ(mine[u].combine, p.space.dimensions[u].combine);
    }
    for (Robot& r : p.robots) {
      DeriveRobotResources(p.space, r);
      EXPECT_EQ(VigAdams::CapabilityVector(p.space, p.space.dimensions, r), r.resources) << r.id;
    }
  }
}

// ------------------------------------------------ window and class reduction

TEST(VigAdamsStage2, WindowDecidesWhetherTheBcCanActOnTableOneReadingOne) {
  const Problem p = TableOneReading(40, 40, 60, 80, 100);
  VigAdamsOptions o = TableOneOptions(true);
  o.window = 0.05;  // task 1's 80 lies 20% below e_max = 100: outside the window
  Result r = VigAdams().Allocate(p, o);
  ASSERT_EQ(r.assignments.size(), 1u);
  EXPECT_EQ(Ids(p, r.assignments[0].robots), (std::vector<std::string>{"robot1", "robot3"}));
  o.window = 0.2;  // the smallest window that holds task 1
  r = VigAdams().Allocate(p, o);
  ASSERT_EQ(r.assignments.size(), 1u);
  EXPECT_EQ(Ids(p, r.assignments[0].robots), (std::vector<std::string>{"robot1", "robot2"}));
}

Problem MixedTeam() {
  Problem p;
  p.space.kinds = {
      {"laser", 1, {}}, {"bumper", 2, {{"force", 25, Combine::kSum}}}, {"camera", 3, {}}};
  p.space.dimensions = VigAdams::Dimensions(p.space);
  for (int i = 0; i < 12; ++i) {
    const int kind = i % 3;
    std::vector<Device> d = {Dev("bumper", {{"force", 5.0 + 10 * kind}})};
    if (kind == 1) d.push_back(Dev("laser"));
    if (kind == 2) d.push_back(Dev("camera"));
    p.robots.push_back(MakeRobot("m" + std::to_string(i), "type" + std::to_string(kind), d));
  }
  const int force = p.space.DimensionIndex("bumper.force");
  Task a;
  a.id = "push_heavy";
  a.value = 40;
  a.coalition_requires.assign(p.space.dimensions.size(), 0.0);
  a.coalition_requires[force] = 40;
  Need watch;
  watch.slot = "watch";
  watch.kind = "laser";
  a.needs = {watch};
  Task b = a;
  b.id = "push_light";
  b.value = 20;
  b.coalition_requires[force] = 20;
  b.needs[0].kind = "camera";
  p.tasks = {a, b};
  return p;
}

TEST(VigAdamsStage1, ClassReductionKeepsTheResultWithFewerCandidates) {
  const Problem p = MixedTeam();
  for (const bool ftc : {false, true}) {
    VigAdamsOptions o;
    o.k = 3;
    o.ftc = ftc;
    o.class_reduction = false;
    const Result plain = VigAdams().Allocate(p, o);
    o.class_reduction = true;
    const Result reduced = VigAdams().Allocate(p, o);
    ASSERT_EQ(plain.assignments.size(), 2u);
    ASSERT_EQ(reduced.assignments.size(), plain.assignments.size());
    for (size_t i = 0; i < plain.assignments.size(); ++i) {
      EXPECT_EQ(reduced.assignments[i].task, plain.assignments[i].task);
      EXPECT_EQ(reduced.assignments[i].robots, plain.assignments[i].robots);
      EXPECT_DOUBLE_EQ(reduced.assignments[i].score, plain.assignments[i].score);
      EXPECT_EQ(reduced.assignments[i].slots, plain.assignments[i].slots);
    }
    // 12 robots, k = 3: C(12,1)+C(12,2)+C(12,3) = 12+66+220 = 298 subsets;
    // 3 classes of 4 (capped at 3): the multisets of size 1-3 number 3+6+10 = 19.
    EXPECT_EQ(plain.stats.generated, 298);
    EXPECT_EQ(reduced.stats.generated, 19);
  }
}

TEST(VigAdamsStage1, ClassReductionEqualsSubsetsOnRandomTypedTeams) {
  // Teams from a catalogue of 3-5 robot types (InstanceOptions::robot_types),
  // so classes hold several robots: the reduced enumeration must choose the
  // same coalitions, slots and figures as the one over robot subsets, with
  // every ranking of stage 2.
  int with_classes = 0;
  for (int i = 0; i < 30; ++i) {
    SCOPED_TRACE("instance " + std::to_string(i));
    InstanceOptions io;
    io.robots = 8 + i % 7;
    io.tasks = 2 + i % 4;
    io.robot_types = 3 + i % 3;
    const Problem p = RandomInstance(io, 900 + i);
    for (int variant = 0; variant < 3; ++variant) {
      VigAdamsOptions o;
      o.k = 3;
      o.ftc = variant == 1;
      o.balance = variant == 2 ? 0.0 : 1.0;
      o.class_reduction = false;
      const Result plain = VigAdams().Allocate(p, o);
      o.class_reduction = true;
      const Result reduced = VigAdams().Allocate(p, o);
      ASSERT_EQ(reduced.assignments.size(), plain.assignments.size());
      for (size_t k = 0; k < plain.assignments.size(); ++k) {
        EXPECT_EQ(reduced.assignments[k].task, plain.assignments[k].task);
        EXPECT_EQ(reduced.assignments[k].robots, plain.assignments[k].robots);
        EXPECT_DOUBLE_EQ(reduced.assignments[k].score, plain.assignments[k].score);
        EXPECT_EQ(reduced.assignments[k].slots, plain.assignments[k].slots);
        EXPECT_DOUBLE_EQ(reduced.assignments[k].details.at("balance"),
                         plain.assignments[k].details.at("balance"));
      }
      if (reduced.stats.generated < plain.stats.generated) ++with_classes;
    }
  }
  EXPECT_GE(with_classes, 60);  // the reduction did reduce, on most instances
}

// The pruned search must reproduce the reference search (every multiset
// against every task, the whole window sorted) to the last bit: assignments,
// figures, unassigned reasons, stats and trace.
void ExpectSameResult(const Result& pruned, const Result& reference) {
  ASSERT_EQ(pruned.assignments.size(), reference.assignments.size());
  for (size_t i = 0; i < reference.assignments.size(); ++i) {
    const Assignment& a = pruned.assignments[i];
    const Assignment& b = reference.assignments[i];
    EXPECT_EQ(a.task, b.task);
    EXPECT_EQ(a.robots, b.robots);
    EXPECT_EQ(a.score, b.score);
    EXPECT_EQ(a.slots, b.slots);
    EXPECT_EQ(a.details, b.details);
  }
  ASSERT_EQ(pruned.unassigned.size(), reference.unassigned.size());
  for (size_t i = 0; i < reference.unassigned.size(); ++i) {
    EXPECT_EQ(pruned.unassigned[i].task, reference.unassigned[i].task);
    EXPECT_EQ(pruned.unassigned[i].reason, reference.unassigned[i].reason);
  }
  EXPECT_EQ(pruned.idle, reference.idle);
  EXPECT_EQ(pruned.stats.generated, reference.stats.generated);
  EXPECT_EQ(pruned.stats.evaluated, reference.stats.evaluated);
  EXPECT_EQ(pruned.stats.feasible, reference.stats.feasible);
  EXPECT_EQ(pruned.stats.messages, reference.stats.messages);
  EXPECT_EQ(pruned.stats.message_bytes, reference.stats.message_bytes);
  EXPECT_EQ(pruned.stats.extra, reference.stats.extra);
  ASSERT_EQ(pruned.trace.size(), reference.trace.size());
  for (size_t i = 0; i < reference.trace.size(); ++i) {
    SCOPED_TRACE("trace entry " + std::to_string(i));
    EXPECT_EQ(pruned.trace[i].step, reference.trace[i].step);
    EXPECT_EQ(pruned.trace[i].task, reference.trace[i].task);
    EXPECT_EQ(pruned.trace[i].robots, reference.trace[i].robots);
    EXPECT_EQ(pruned.trace[i].verdict, reference.trace[i].verdict);
    EXPECT_EQ(pruned.trace[i].why, reference.trace[i].why);
    EXPECT_EQ(pruned.trace[i].score, reference.trace[i].score);
  }
}

TEST(VigAdamsStage1, PrunedSearchEqualsTheReferenceOnRandomTeams) {
  // Unique robots (robot_types = 0) and catalogue teams, device and plain
  // forms, k from 1 to 4 and every stage-2 ranking, with and without the
  // class reduction. Over the range, coalitions are formed on most instances
  // and some tasks are left unassigned, so both outcomes are compared.
  int formed = 0, left = 0;
  for (int i = 0; i < 48; ++i) {
    SCOPED_TRACE("instance " + std::to_string(i));
    InstanceOptions io;
    io.robots = 6 + (i * 7) % 30;
    io.tasks = 2 + i % 6;
    io.robot_types = i % 3 == 0 ? 0 : 2 + i % 5;
    io.device_form = i % 8 != 7;
    if (!io.device_form) io.robot_types = 0;
    const Problem p = RandomInstance(io, 4100 + i);
    VigAdamsOptions o;
    o.k = 1 + i % 4;
    o.ftc = i % 3 == 1;
    o.balance = i % 3 == 2 ? 0.0 : 1.0;
    o.window = i % 2 == 0 ? 0.05 : 0.3;
    for (const bool classes : {true, false}) {
      o.class_reduction = classes;
      o.reference_search = true;
      const Result reference = VigAdams().Allocate(p, o);
      o.reference_search = false;
      const Result pruned = VigAdams().Allocate(p, o);
      ExpectSameResult(pruned, reference);
      if (!reference.assignments.empty()) ++formed;
      if (!reference.unassigned.empty()) ++left;
    }
  }
  EXPECT_GE(formed, 48);
  EXPECT_GE(left, 24);
}

TEST(VigAdamsStage1, RefusesAnEnumerationBeyondTheGuard) {
  VigAdamsOptions o = FtcOptions('a');
  o.class_reduction = false;  // sum_{w<=15} C(40, w) = 84,585,398,827 subsets
  try {
    VigAdams().Allocate(FtcForty(), o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "allocation.params.k");
  }
}

TEST(VigAdamsStage1, HundredIdenticalRobotsGiveTenCandidates) {
  // Section IV-D: 100 robots with one camera and one laser each, k = 10:
  // "the number of candidate coalitions drops from ~100^10 to 10".
  Problem p;
  p.space.kinds = {{"laser", 1, {}}, {"camera", 2, {}}};
  p.space.dimensions = VigAdams::Dimensions(p.space);
  for (int i = 1; i <= 100; ++i) {
    p.robots.push_back(MakeRobot("u" + std::to_string(i), "scout", {Dev("camera"), Dev("laser")}));
  }
  Task t;
  t.id = "survey";
  t.value = 100;
  t.coalition_requires.assign(p.space.dimensions.size(), 0.0);
  t.coalition_requires[p.space.DimensionIndex("camera")] = 6;
  p.tasks.push_back(t);
  VigAdamsOptions o;
  o.k = 10;
  const Result r = VigAdams().Allocate(p, o);
  EXPECT_EQ(r.stats.generated, 10);
  ASSERT_EQ(r.assignments.size(), 1u);
  EXPECT_EQ(r.assignments[0].robots, (std::vector<int>{0, 1, 2, 3, 4, 5}));
}

TEST(VigAdamsStage1, PerAgentLoadMatchesEquationTwo) {
  // Section IV-A, n = 40, k = 3: eq. 2 = C(39,0) + C(39,1) + C(39,2) = 781
  // coalitions per agent; eq. 1 = (40 + 780 + 9880) / 40 = 267.5.
  VigAdamsOptions o;
  o.k = 3;
  o.class_reduction = false;
  const Result r = VigAdams().Allocate(FtcForty(), o);
  EXPECT_EQ(r.stats.generated, 10700);
  EXPECT_EQ(r.stats.extra.at("eq2.coalitions_per_agent_member"), 781);
  EXPECT_EQ(r.stats.extra.at("eq1.coalitions_per_agent_split"), 267.5);
  EXPECT_EQ(r.stats.extra.at("stage1.max_coalitions_per_agent"), 781);
  EXPECT_EQ(r.stats.extra.at("stage1.member_evaluations"), 40 * 781);
  // Of the exact three-robot coalitions (25+25+5 and 15+15+25), the BC (on
  // by default) prefers the balanced one, as Fig. 4(b) does with k = 15.
  ASSERT_EQ(r.assignments.size(), 1u);
  EXPECT_EQ(Ids(FtcForty(), r.assignments[0].robots),
            (std::vector<std::string>{"r21", "r22", "r34"}));
}

// ------------------------------------------------ params

TEST(VigAdamsParams, BadParamsNameTheirPath) {
  Tree params = Tree::Map("allocation.params");
  params.Set("k", Tree::Number(0, "allocation.params.k"));
  try {
    VigAdams().Allocate(FtcForty(), params);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "allocation.params.k");
  }
  Tree ftc = Tree::Map("allocation.params.ftc");
  ftc.Set("lambda", Tree::Number(0, "allocation.params.ftc.lambda"));
  Tree p2 = Tree::Map("allocation.params");
  p2.Set("ftc", ftc);
  try {
    VigAdamsOptions::FromParams(p2);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "allocation.params.ftc.lambda");
  }
  Tree p3 = Tree::Map("allocation.params");
  p3.Set("windwo", Tree::Number(0.1, "allocation.params.windwo"));
  EXPECT_THROW(VigAdamsOptions::FromParams(p3), InputError);
  Tree p4 = Tree::Map("allocation.params");
  Tree f4 = Tree::Map("allocation.params.ftc");
  f4.Set("size_function", Tree::String("sideways", "allocation.params.ftc.size_function"));
  p4.Set("ftc", f4);
  try {
    VigAdamsOptions::FromParams(p4);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "allocation.params.ftc.size_function");
  }
}

TEST(VigAdamsParams, ParsesTheFtcMap) {
  Tree ftc = Tree::Map();
  ftc.Set("w_balance", Tree::Number(0.25));
  ftc.Set("lambda", Tree::Number(0.2));
  ftc.Set("size_function", Tree::String("decreasing"));
  Tree params = Tree::Map();
  params.Set("ftc", ftc);
  params.Set("k", Tree::Number(5));
  params.Set("balance", Tree::Bool(false));
  params.Set("class_reduction", Tree::Bool(false));
  const VigAdamsOptions o = VigAdamsOptions::FromParams(params);
  EXPECT_TRUE(o.ftc);  // an ftc map enables it unless it says enabled: false
  EXPECT_EQ(o.k, 5);
  EXPECT_DOUBLE_EQ(o.w_balance, 0.25);
  EXPECT_DOUBLE_EQ(o.lambda, 0.2);
  EXPECT_EQ(o.size_function, SizeFunctionKind::kDecreasing);
  EXPECT_DOUBLE_EQ(o.balance, 0);
  EXPECT_FALSE(o.class_reduction);
}

TEST(VigAdamsRegistry, RegisteredWithParamSpecs) {
  const MethodInfo* info = Registry::Global().Find("vig-adams");
  ASSERT_NE(info, nullptr);
  bool has_lambda = false;
  for (const ParamSpec& s : info->params)
    has_lambda |= s.name == "ftc.lambda" && s.range == "(0, 1]";
  EXPECT_TRUE(has_lambda);
  const Result r = RunMethod("vig-adams", FtcForty(), Tree());
  EXPECT_EQ(r.method, "vig-adams");
  EXPECT_EQ(r.assignments.size(), 1u);
}

// ------------------------------------------------ messages (Fig. 13 model)

TEST(VigAdamsMessages, CountedPerRound) {
  const Problem p = TableOneReading(40, 40, 60, 80, 100);
  const Result r = VigAdams().Allocate(p, TableOneOptions(true));
  // Iteration 1: 3 agents, two rounds of 3*2 messages; round 1 carries 12+8
  // bytes, round 2 12+4+1+8+8 = 33 (a 1-byte bitmask for 3 robots).
  // Iteration 2: one agent left, nothing to send, no beneficial coalition.
  EXPECT_EQ(r.stats.messages, 12);
  EXPECT_EQ(r.stats.message_bytes, 6 * 20 + 6 * 33);
  EXPECT_EQ(r.stats.extra.at("stage2.iteration1.messages"), 12);
  // Eq. 2 for n = 3, k = 2: C(2,0) + C(2,1) = 3 coalitions per agent; eq. 1:
  // (C(3,1) + C(3,2)) / 3 = 2.
  EXPECT_EQ(r.stats.extra.at("eq2.coalitions_per_agent_member"), 3);
  EXPECT_EQ(r.stats.extra.at("eq1.coalitions_per_agent_split"), 2);
  // Robots 1 and 2 (40 each) are one class A, robot 3 is B: the multisets
  // {A}, {B}, {A,A}, {A,B} carry 1 + 1 + 2 + 2 = 6 member evaluations, and A
  // is in 3 of them.
  EXPECT_EQ(r.stats.extra.at("stage1.member_evaluations"), 6);
  EXPECT_EQ(r.stats.extra.at("stage1.max_coalitions_per_agent"), 3);
  VigAdamsOptions plain = TableOneOptions(true);
  plain.class_reduction = false;
  const Result q = VigAdams().Allocate(p, plain);
  // Without classes: 3 singletons and 3 pairs, 3 + 6 = 9 member evaluations,
  // and each agent's list holds eq. 2's 3 coalitions.
  EXPECT_EQ(q.stats.extra.at("stage1.member_evaluations"), 9);
  EXPECT_EQ(q.stats.extra.at("stage1.max_coalitions_per_agent"), 3);
}

// ------------------------------------------------ section V-B, Table I

struct Reading {
  int number;
  double r1, r2, r3, t1, t2;
  std::vector<std::string> with_bc;  // members, empty: no coalition
  std::vector<std::string> without_bc;
  double bc_with, bc_without;  // the BC our formulas give
};

TEST(VigAdamsReproduction, TableOneRealBoxPushing) {
  // Table I of section V-B: robot capabilities, task values, the coalitions
  // formed with and without the BC (k = 2, window 0.3; see the YAML).
  const std::vector<Reading> readings = {
      {1, 40, 40, 60, 80, 100, {"robot1", "robot2"}, {"robot1", "robot3"}, 1.0, 0.96},
      {2, 20, 20, 30, 40, 50, {"robot1", "robot2"}, {"robot1", "robot3"}, 1.0, 0.96},
      // Table I prints BC 0.968 without the BC; eq. 3 gives 45*25/35^2 = 0.918.
      {3, 45, 25, 25, 50, 70, {"robot2", "robot3"}, {"robot1", "robot2"}, 1.0, 0.918367},
      {4, 25, 20, 20, 50, 70, {}, {}, 0, 0},
      {5, 15, 20, 10, 50, 60, {}, {}, 0, 0},
      {6, 35, 35, 40, 100, 80, {}, {}, 0, 0},
      {7, 10, 15, 15, 20, 30, {"robot2", "robot3"}, {"robot2", "robot3"}, 1.0, 1.0},
      {8, 20, 25, 25, 70, 50, {"robot2", "robot3"}, {"robot2", "robot3"}, 1.0, 1.0},
      {9, 30, 30, 30, 50, 60, {"robot1", "robot2"}, {"robot1", "robot2"}, 1.0, 1.0},
  };
  for (const Reading& x : readings) {
    SCOPED_TRACE("Table I reading " + std::to_string(x.number));
    const Problem p = TableOneReading(x.r1, x.r2, x.r3, x.t1, x.t2);
    for (const bool with_bc : {true, false}) {
      const Result r = VigAdams().Allocate(p, TableOneOptions(with_bc));
      const auto& expected = with_bc ? x.with_bc : x.without_bc;
      if (expected.empty()) {
        EXPECT_TRUE(r.assignments.empty());
        continue;
      }
      ASSERT_EQ(r.assignments.size(), 1u) << (with_bc ? "with BC" : "without BC");
      EXPECT_EQ(Ids(p, r.assignments[0].robots), expected) << (with_bc ? "with BC" : "without BC");
      EXPECT_NEAR(r.assignments[0].details.at("balance"), with_bc ? x.bc_with : x.bc_without, 1e-6);
    }
  }
}

TEST(VigAdamsReproduction, TableOneNeedsTheWiderWindow) {
  // With the 5% window of section IV-C, readings 1-3 "with BC" give the
  // "without BC" coalitions: the paper's real-robot runs cannot have used it.
  for (const auto& [r, expected] :
       std::vector<std::pair<std::vector<double>, std::vector<std::string>>>{
           {{40, 40, 60, 80, 100}, {"robot1", "robot3"}},
           {{20, 20, 30, 40, 50}, {"robot1", "robot3"}},
           {{45, 25, 25, 50, 70}, {"robot1", "robot2"}}}) {
    const Problem p = TableOneReading(r[0], r[1], r[2], r[3], r[4]);
    VigAdamsOptions o = TableOneOptions(true);
    o.window = 0.05;
    const Result res = VigAdams().Allocate(p, o);
    ASSERT_EQ(res.assignments.size(), 1u);
    EXPECT_EQ(Ids(p, res.assignments[0].robots), expected);
  }
}

TEST(VigAdamsReproduction, TableOneFtcEqualsBcWhenSizeIsConstant) {
  // Section V-B: "Since the size is constant ..., the FTC is equivalent to the BC."
  const Problem p = TableOneReading(45, 25, 25, 50, 70);
  VigAdamsOptions o = TableOneOptions(true);
  o.ftc = true;
  const Result r = VigAdams().Allocate(p, o);
  ASSERT_EQ(r.assignments.size(), 1u);
  EXPECT_EQ(Ids(p, r.assignments[0].robots), (std::vector<std::string>{"robot2", "robot3"}));
}

// ------------------------------------------------ section V-A, Fig. 4

TEST(VigAdamsReproduction, Fig4aWithoutFtc) {
  const Problem p = FtcForty();
  const Result r = VigAdams().Allocate(p, FtcOptions('a'));
  ASSERT_EQ(r.assignments.size(), 1u);
  // Fig. 4(a): R1, R34, R35; BC 0.51 (paper), 0.5071375 by eq. 3.
  EXPECT_EQ(Ids(p, r.assignments[0].robots), (std::vector<std::string>{"r1", "r34", "r35"}));
  EXPECT_NEAR(r.assignments[0].details.at("balance"), 0.5071375, 1e-6);
  EXPECT_DOUBLE_EQ(r.assignments[0].score, 55);
  // Section IV-D: classes of 20, 13 and 7 robots capped at k = 15 give 691
  // multisets of size 1-15.
  EXPECT_EQ(r.stats.generated, 691);
  // Paper's FTC for this coalition: 0.60; eq. 20-21 give 0.6420036.
  EXPECT_NEAR(VigAdams::FaultToleranceCoefficient(r.assignments[0].details.at("balance"), 3, 0.5,
                                                  0.5, SizeFunctionKind::kIncreasing),
              0.6420036, 1e-6);
}

TEST(VigAdamsReproduction, Fig4bFtcDecreasingSize) {
  const Problem p = FtcForty();
  const Result r = VigAdams().Allocate(p, FtcOptions('b'));
  ASSERT_EQ(r.assignments.size(), 1u);
  // Fig. 4(b): R21, R22, R34; BC 0.91 (paper), 0.9128475 by eq. 3. The paper
  // prints FTC 0.80; eq. 20 with -f(n) gives 0.0679888 (with +f(n): 0.8448587).
  EXPECT_EQ(Ids(p, r.assignments[0].robots), (std::vector<std::string>{"r21", "r22", "r34"}));
  EXPECT_NEAR(r.assignments[0].details.at("balance"), 0.9128475, 1e-6);
  EXPECT_NEAR(r.assignments[0].details.at("ftc"), 0.0679888, 1e-6);
}

TEST(VigAdamsReproduction, Fig4cFtcIncreasingSize) {
  const Problem p = FtcForty();
  const Result r = VigAdams().Allocate(p, FtcOptions('c'));
  ASSERT_EQ(r.assignments.size(), 1u);
  // Fig. 4(c): R1..R11, perfectly balanced; FTC 0.996 (paper), 0.997957 by eq. 20.
  std::vector<std::string> expected;
  for (int i = 1; i <= 11; ++i) expected.push_back("r" + std::to_string(i));
  EXPECT_EQ(Ids(p, r.assignments[0].robots), expected);
  EXPECT_NEAR(r.assignments[0].details.at("balance"), 1.0, 1e-9);
  EXPECT_NEAR(r.assignments[0].details.at("ftc"), 0.997957, 1e-6);
}

// ------------------------------------------------ section V-C.2, Table IV

// The box-pushing, cleanup/foraging and sentry-duty tasks of section V-C.2,
// as in scenarios/papers/vig_adams_table{3,4}_reading*.yaml.
void AddMultipleTasks(Problem& p, int boxes, const std::string& cleanup_name, int cleanups,
                      int sentries) {
  const auto slots = [](const std::string& kind, std::vector<std::string> names) {
    std::vector<Need> needs;
    for (const auto& n : names) {
      Need need;
      need.slot = n;
      need.kind = kind;
      needs.push_back(need);
    }
    return needs;
  };
  const size_t dims = p.space.dimensions.size();
  for (int i = 1; i <= boxes; ++i) {
    Task t;
    t.id = "box" + std::to_string(i);
    t.value = 20;
    t.max_size = 2;
    t.needs = slots("laser", {"left", "right"});
    t.constraints = {{Constraint::Kind::kDifferent, {"left", "right"}}};
    t.robot_requires.assign(dims, 0.0);
    t.robot_requires[p.space.DimensionIndex("comm")] = 1;
    p.tasks.push_back(t);
  }
  for (int i = 1; i <= cleanups; ++i) {
    Task t;
    t.id = cleanup_name + std::to_string(i);
    t.value = 40;
    t.max_size = 4;
    t.needs = slots("camera", {"eye1", "eye2", "eye3", "eye4"});
    t.constraints = {{Constraint::Kind::kDifferent, {"eye1", "eye2", "eye3", "eye4"}}};
    t.robot_requires.assign(dims, 0.0);
    t.robot_requires[p.space.DimensionIndex("sonar")] = 1;
    p.tasks.push_back(t);
  }
  for (int i = 1; i <= sentries; ++i) {
    Task t;
    t.id = "sentry" + std::to_string(i);
    t.value = 20;
    t.max_size = 2;
    t.needs = slots("laser", {"post_a", "post_b"});
    t.constraints = {{Constraint::Kind::kDifferent, {"post_a", "post_b"}}};
    p.tasks.push_back(t);
  }
}

// Laser robots l1.. and camera robots c1.., all with sonar and a radio
// (Table II's reconstructed teams; Table IV's 8 + 5 Pioneers).
Problem LaserCameraTeam(int lasers, int cameras, const std::string& laser_type = "laser_bot",
                        const std::string& camera_type = "camera_bot") {
  Problem p;
  p.space.kinds = {{"laser", 1, {}}, {"camera", 2, {}}, {"sonar", 3, {}}, {"comm", 4, {}}};
  p.space.dimensions = VigAdams::Dimensions(p.space);
  for (int i = 1; i <= lasers; ++i) {
    p.robots.push_back(
        MakeRobot("l" + std::to_string(i), laser_type, {Dev("laser"), Dev("sonar"), Dev("comm")}));
  }
  for (int i = 1; i <= cameras; ++i) {
    p.robots.push_back(MakeRobot("c" + std::to_string(i), camera_type,
                                 {Dev("camera"), Dev("sonar"), Dev("comm")}));
  }
  return p;
}

// Table IV: 13 Pioneers, 8 with lasers and 5 with cameras.
Problem TableFour(int boxes, int cleanups, int sentries) {
  Problem p = LaserCameraTeam(8, 5, "laser_pioneer", "camera_pioneer");
  AddMultipleTasks(p, boxes, "cleanup", cleanups, sentries);
  return p;
}

// Table III: 40 simulated robots of four types (reconstructed).
Problem TableThree(int boxes, int foraging, int sentries) {
  Problem p;
  p.space.kinds = {
      {"laser", 1, {}}, {"camera", 2, {}}, {"bumper", 3, {}}, {"sonar", 4, {}}, {"comm", 5, {}}};
  p.space.dimensions = VigAdams::Dimensions(p.space);
  for (int i = 1; i <= 40; ++i) {
    const std::string id = "r" + std::to_string(i);
    if (i <= 14) {
      p.robots.push_back(MakeRobot(id, "laser_bot", {Dev("laser"), Dev("sonar"), Dev("comm")}));
    } else if (i <= 20) {
      p.robots.push_back(MakeRobot(id, "laser_camera_bot",
                                   {Dev("laser"), Dev("camera"), Dev("sonar"), Dev("comm")}));
    } else if (i <= 32) {
      p.robots.push_back(MakeRobot(id, "camera_bot", {Dev("camera"), Dev("sonar"), Dev("comm")}));
    } else {
      p.robots.push_back(MakeRobot(id, "bumper_bot", {Dev("bumper"), Dev("sonar"), Dev("comm")}));
    }
  }
  AddMultipleTasks(p, boxes, "forage", foraging, sentries);
  return p;
}

std::map<std::string, int> AllocatedByKind(const Problem& p, const Result& r) {
  std::map<std::string, int> out;
  for (const Assignment& a : r.assignments) {
    const std::string& id = p.tasks[a.task].id;
    out[id.substr(0, id.find_first_of("0123456789"))] += 1;
  }
  return out;
}

TEST(VigAdamsReproduction, TableTwoSingleTaskTypes) {
  VigAdamsOptions o;
  o.k = 4;
  o.ftc = true;
  struct Row {
    std::string what;
    int lasers, cameras, boxes, foraging, sentries;
    std::string forage_name;
  };
  // Table II: N_Robots and N_Tasks per reading, simulation and real robots;
  // every task allocated (teams reconstructed, see the YAML files).
  const std::vector<Row> rows = {
      {"reading 1 simulation", 8, 2, 4, 0, 0, "forage"},
      {"reading 1 real", 8, 4, 2, 0, 0, "cleanup"},
      {"reading 2 simulation", 6, 6, 0, 1, 0, "forage"},
      {"reading 2 real", 8, 4, 0, 1, 0, "cleanup"},
      {"reading 3 simulation", 5, 4, 0, 0, 2, "forage"},
      {"reading 3 real", 8, 4, 0, 0, 2, "cleanup"},
  };
  for (const Row& row : rows) {
    SCOPED_TRACE("Table II " + row.what);
    Problem p = LaserCameraTeam(row.lasers, row.cameras);
    AddMultipleTasks(p, row.boxes, row.forage_name, row.foraging, row.sentries);
    const Result r = VigAdams().Allocate(p, o);
    EXPECT_EQ(r.assignments.size(), p.tasks.size());
    EXPECT_TRUE(r.unassigned.empty());
    for (const Assignment& a : r.assignments) {
      EXPECT_EQ(a.robots.size(), p.tasks[a.task].needs.size());
    }
  }
}

TEST(VigAdamsReproduction, TableFourRealRobotsMultipleTasks) {
  VigAdamsOptions o;
  o.k = 4;
  o.ftc = true;
  // Table IV reading 1: 2/2 box pushing, 1/1 cleanup, 2/2 sentry duty allocated.
  {
    const Problem p = TableFour(2, 1, 2);
    const Result r = VigAdams().Allocate(p, o);
    EXPECT_EQ(AllocatedByKind(p, r),
              (std::map<std::string, int>{{"box", 2}, {"cleanup", 1}, {"sentry", 2}}));
    EXPECT_TRUE(r.unassigned.empty());
  }
  // Table IV reading 2: the paper allocates 2 box, 1 cleanup, 4 sentry; with
  // eight laser robots at most four two-laser coalitions exist: 2 box + 2 sentry.
  {
    const Problem p = TableFour(2, 4, 10);
    const Result r = VigAdams().Allocate(p, o);
    EXPECT_EQ(AllocatedByKind(p, r),
              (std::map<std::string, int>{{"box", 2}, {"cleanup", 1}, {"sentry", 2}}));
  }
  // Table IV reading 3: 1/1, 1/1, 2/2.
  {
    const Problem p = TableFour(1, 1, 2);
    const Result r = VigAdams().Allocate(p, o);
    EXPECT_EQ(AllocatedByKind(p, r),
              (std::map<std::string, int>{{"box", 1}, {"cleanup", 1}, {"sentry", 2}}));
    EXPECT_TRUE(r.unassigned.empty());
    for (const Assignment& a : r.assignments) {
      // Every slot is filled by a coalition member, each on its own robot.
      std::set<int> fillers;
      for (const auto& [slot, robot] : a.slots) fillers.insert(robot);
      EXPECT_EQ(fillers.size(), a.robots.size());
    }
  }
}

TEST(VigAdamsReproduction, TableThreeSimulatedMultipleTasks) {
  VigAdamsOptions o;
  o.k = 4;
  o.ftc = true;
  // Table III readings 1-3: every task allocated, (4,1,2), (3,2,2), (4,2,2).
  const std::vector<std::array<int, 3>> readings = {{4, 1, 2}, {3, 2, 2}, {4, 2, 2}};
  for (size_t i = 0; i < readings.size(); ++i) {
    SCOPED_TRACE("Table III reading " + std::to_string(i + 1));
    const auto [b, f, s] = readings[i];
    const Problem p = TableThree(b, f, s);
    const Result r = VigAdams().Allocate(p, o);
    EXPECT_EQ(AllocatedByKind(p, r),
              (std::map<std::string, int>{{"box", b}, {"forage", f}, {"sentry", s}}));
    EXPECT_TRUE(r.unassigned.empty());
    if (i == 0) {
      const int forage = p.TaskIndex("forage1");
      for (const Assignment& a : r.assignments) {
        if (a.task == forage) {
          EXPECT_EQ(Ids(p, a.robots), (std::vector<std::string>{"r15", "r16", "r17", "r18"}));
        }
      }
    }
  }
}

TEST(VigAdamsMessages, TrafficFallsAsRobotsLeave) {
  // Fig. 13: "as more tasks are allocated, fewer robots remain, and the
  // number of transmitted messages decreases with each iteration". Table III
  // reading 3 (40 robots, 8 tasks): iteration 1 sends 2 rounds x 40*39.
  VigAdamsOptions o;
  o.k = 4;
  o.ftc = true;
  const Result r = VigAdams().Allocate(TableThree(4, 2, 2), o);
  ASSERT_EQ(r.assignments.size(), 8u);
  EXPECT_EQ(r.stats.extra.at("stage2.iteration1.messages"), 2 * 40 * 39);
  double previous = 1e18;
  for (int i = 1; i <= 8; ++i) {
    const double m = r.stats.extra.at("stage2.iteration" + std::to_string(i) + ".messages");
    EXPECT_LT(m, previous) << "iteration " << i;
    previous = m;
  }
}

// ------------------------------------------------ balance as a weight

TEST(VigAdamsStage2, BalanceWeightBlendsBcWithValue) {
  // Reading 1 of Table I, window 0.3. Key = w*BC + (1-w)*e/e_max:
  // w = 0.5: {1,2}/task1 0.5*1 + 0.5*0.8 = 0.90 < {1,3}/task2 0.5*0.96 + 0.5 = 0.98.
  const Problem p = TableOneReading(40, 40, 60, 80, 100);
  VigAdamsOptions o = TableOneOptions(true);
  o.balance = 0.5;
  Result r = VigAdams().Allocate(p, o);
  ASSERT_EQ(r.assignments.size(), 1u);
  EXPECT_EQ(Ids(p, r.assignments[0].robots), (std::vector<std::string>{"robot1", "robot3"}));
  EXPECT_NEAR(r.assignments[0].details.at("key"), 0.98, 1e-12);
  // w = 0.9: 0.9 + 0.08 = 0.98 > 0.864 + 0.1 = 0.964.
  o.balance = 0.9;
  r = VigAdams().Allocate(p, o);
  ASSERT_EQ(r.assignments.size(), 1u);
  EXPECT_EQ(Ids(p, r.assignments[0].robots), (std::vector<std::string>{"robot1", "robot2"}));
}

// ------------------------------------------------ benchmark (disabled)

}  // namespace
}  // namespace coalesce::allocation
