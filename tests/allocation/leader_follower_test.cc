// Chen, Yan, Chen, Sun: the leader-follower coalition method, step by step,
// and the reproduction of section V (Tables I-II).
#include "allocation/leader_follower.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include "allocation/method.h"
#include "allocation/requirements.h"

namespace coalesce::allocation {
namespace {

double F(double p) { return 1.0 - std::exp(-p); }  // eq. 9, written out for expectations

AttributeSpec Attr(const std::string& name, double max) { return {name, max, Combine::kSum}; }

Device Dev(const std::string& kind, std::map<std::string, double> attributes) {
  Device d;
  d.kind = kind;
  d.name = kind;
  d.attributes = std::move(attributes);
  return d;
}

Robot MakeRobot(const std::string& id, std::vector<Device> devices, double x, double y) {
  Robot r;
  r.id = id;
  r.devices = std::move(devices);
  for (size_t i = 0; i < r.devices.size(); ++i) r.devices[i].name += std::to_string(i);
  r.pose = Position{x, y, 0};
  return r;
}

Need MakeNeed(const std::string& kind, int count, std::map<std::string, double> min, double weight) {
  Need n;
  n.kind = kind;
  n.count = count;
  n.min = std::move(min);
  n.weight = weight;
  return n;
}

// Section V's resource space: s_1 arm (8 kg), s_2 bumper (20 kg), s_3
// container (60 kg), s_4 camera (180 deg, 6 m, 10 frames/s).
ResourceSpace Section5Space() {
  ResourceSpace space;
  space.kinds = {{"arm", 1, {Attr("lift", 8)}},
                 {"bumper", 2, {Attr("push", 20)}},
                 {"container", 3, {Attr("carry", 60)}},
                 {"camera", 4, {Attr("fov", 180), Attr("range", 6), Attr("rate", 10)}}};
  return space;
}

// The instance of section V. scenarios/papers/chen2011_section5.yaml is the
// source of truth (its comments say what was reconstructed and why); this
// mirrors it exactly so the method can be tested without the loader;
// Section5File.MirrorMatchesTheScenarioFile holds the two together (via
// yaml-cpp directly). The integrator adds a loader-based test on the file.
Problem Section5() {
  Problem p;
  p.name = "chen2011_section5";
  p.space = Section5Space();
  auto cam = [](double fov, double range, double rate) {
    return Dev("camera", {{"fov", fov}, {"range", range}, {"rate", rate}});
  };
  p.robots = {
      MakeRobot("r1", {Dev("arm", {{"lift", 3}}), Dev("container", {{"carry", 30}})}, 2.5, 1.2),
      MakeRobot("r2", {Dev("bumper", {{"push", 20}}), cam(45, 1.5, 10)}, -2.0, 0.3),
      MakeRobot("r3", {Dev("container", {{"carry", 60}})}, -1.5, -1.0),
      MakeRobot("r4", {cam(135, 6, 3.3)}, -1.5, 1.5),
      MakeRobot("r5", {Dev("container", {{"carry", 20}}), cam(72, 2.4, 5)}, 3.75, -1.5),
      MakeRobot("r6", {Dev("bumper", {{"push", 12}}), Dev("container", {{"carry", 60}})}, 0.0, 0.0),
      MakeRobot("r7", {cam(108, 3.6, 7)}, 7.0, 0.5),
      MakeRobot("r8", {Dev("arm", {{"lift", 5}}), cam(90, 3, 3.3)}, 5.0, 0.0),
      MakeRobot("r9", {Dev("bumper", {{"push", 6}}), cam(81, 2.4, 4)}, 3.75, -2.5),
      MakeRobot("r10", {Dev("arm", {{"lift", 8}})}, 2.5, 0.0),
  };
  const std::map<std::string, double> cam_t12 = {{"fov", 72}, {"range", 2.4}, {"rate", 3.3}};
  Task t1;
  t1.id = "t1";
  t1.priority = 3;
  t1.value = 1;
  t1.needs = {MakeNeed("arm", 1, {{"lift", 5}}, 1.0), MakeNeed("container", 1, {{"carry", 30}}, 0.9),
              MakeNeed("camera", 2, cam_t12, 0.8)};
  Task t2;
  t2.id = "t2";
  t2.priority = 2;
  t2.value = 1;
  t2.needs = {MakeNeed("camera", 2, cam_t12, 1.0)};
  Task t3;
  t3.id = "t3";
  t3.priority = 1;
  t3.value = 1;
  t3.needs = {MakeNeed("bumper", 1, {{"push", 12}}, 1.0),
              MakeNeed("container", 2, {{"carry", 20}}, 0.9),
              MakeNeed("camera", 2, {{"fov", 36}, {"range", 1.2}, {"rate", 3.3}}, 0.8)};
  p.tasks = {t1, t2, t3};
  return p;
}

int Idx(const Problem& p, const std::string& id) { return p.RobotIndex(id); }

std::vector<int> Ids(const Problem& p, std::vector<std::string> ids) {
  std::vector<int> out;
  for (const auto& id : ids) out.push_back(Idx(p, id));
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<int> All(const Problem& p) {
  std::vector<int> out(p.robots.size());
  for (size_t i = 0; i < out.size(); ++i) out[i] = static_cast<int>(i);
  return out;
}

const Assignment* Find(const Result& r, int task) {
  for (const Assignment& a : r.assignments) {
    if (a.task == task) return &a;
  }
  return nullptr;
}

const PreliminaryCoalition* Led(const std::vector<PreliminaryCoalition>& cs, int leader) {
  for (const auto& c : cs) {
    if (c.leader == leader) return &c;
  }
  return nullptr;
}

// ---------------------------------------------------------------- eq. 9-11

TEST(LeaderFollowerModel, FunctionalElementUtilityIsEq9) {
  EXPECT_DOUBLE_EQ(FunctionalElementUtility(0.0), 0.0);
  EXPECT_DOUBLE_EQ(FunctionalElementUtility(1.0), 1.0 - std::exp(-1.0));
  EXPECT_NEAR(FunctionalElementUtility(0.625), 0.4647386, 1e-7);
  // The remark after eq. 11: saturating, so doubling a large value adds little.
  EXPECT_LT(FunctionalElementUtility(2.0) - FunctionalElementUtility(1.0),
            FunctionalElementUtility(1.0) - FunctionalElementUtility(0.0));
}

TEST(LeaderFollowerModel, ResourceUtilityCountsOnlyDevicesMeetingEq8) {
  Problem p;
  p.space = Section5Space();
  p.tasks.resize(1);
  p.tasks[0].needs = {MakeNeed("camera", 2, {{"fov", 72}, {"range", 2.4}, {"rate", 3.3}}, 0.8)};
  const TaskConstraints c = BuildTaskConstraints(p, 0);
  ASSERT_EQ(c.needs.size(), 1u);
  const Device good = Dev("camera", {{"fov", 72}, {"range", 2.4}, {"rate", 5}});  // 0.4 0.4 0.5
  const Device narrow = Dev("camera", {{"fov", 45}, {"range", 6}, {"rate", 10}});  // fov 0.25 < 0.4
  const double one = (F(0.4) + F(0.4) + F(0.5)) / 3;  // n = 1, L = 3
  EXPECT_TRUE(DeviceIsUseful(p.space, good, c.needs[0]));
  EXPECT_FALSE(DeviceIsUseful(p.space, narrow, c.needs[0]));
  EXPECT_NEAR(ResourceUtility(p.space, MakeRobot("a", {good}, 0, 0), c.needs[0]), one, 1e-15);
  // A failing device adds nothing, however good its other elements (eq. 8 note).
  EXPECT_NEAR(ResourceUtility(p.space, MakeRobot("b", {good, narrow}, 0, 0), c.needs[0]), one, 1e-15);
  EXPECT_EQ(ResourceUtility(p.space, MakeRobot("c", {narrow}, 0, 0), c.needs[0]), 0.0);
  // Two useful cameras: n_{i,k} = 2 (eq. 10).
  const Robot two = MakeRobot("d", {good, good}, 0, 0);
  EXPECT_NEAR(ResourceUtility(p.space, two, c.needs[0]), 2 * one, 1e-15);
  EXPECT_EQ(UsefulDeviceCount(p.space, two, c.needs[0]), 2);
  // Exactly at the minimum is useful (>= in eq. 8), compared in raw units.
  const Device edge = Dev("camera", {{"fov", 72}, {"range", 2.4}, {"rate", 3.3}});
  EXPECT_TRUE(DeviceIsUseful(p.space, edge, c.needs[0]));
  // A missing attribute is 0.
  EXPECT_FALSE(DeviceIsUseful(p.space, Dev("camera", {{"fov", 90}, {"range", 3}}), c.needs[0]));
}

TEST(LeaderFollowerModel, RobotUtilityIsEq11WithWeights) {
  const Problem p = Section5();
  const TaskConstraints c = BuildTaskConstraints(p, 0);  // t1: arm, container, camera
  ASSERT_EQ(c.needs.size(), 3u);
  EXPECT_EQ(p.space.kinds[c.needs[0].kind].name, "arm");
  EXPECT_EQ(p.space.kinds[c.needs[2].kind].name, "camera");
  const Robot& r8 = p.robots[Idx(p, "r8")];
  const double arm = F(5.0 / 8);
  const double camera = (F(90.0 / 180) + F(3.0 / 6) + F(3.3 / 10)) / 3;
  EXPECT_NEAR(RobotUtility(p.space, r8, c), 1.0 * arm + 0.8 * camera, 1e-15);
  // B.3.2: from the camera on, only the camera counts.
  EXPECT_NEAR(RobotUtility(p.space, r8, c, 2), 0.8 * camera, 1e-15);
  // r1's arm (3 kg) misses t1's 5 kg: only its container counts.
  EXPECT_NEAR(RobotUtility(p.space, p.robots[Idx(p, "r1")], c), 0.9 * F(0.5), 1e-15);
  // r6's bumper has lambda = 0 for t1 (t1 needs none).
  EXPECT_NEAR(RobotUtility(p.space, p.robots[Idx(p, "r6")], c), 0.9 * F(1.0), 1e-15);
  const RobotProfile prof = ProfileRobot(p.space, r8, c);
  EXPECT_EQ(prof.useful, (std::vector<int>{1, 0, 1}));
  EXPECT_EQ(prof.suffix[0], RobotUtility(p.space, r8, c));
}

TEST(LeaderFollowerModel, SameKindNeedsMergeConservatively) {
  Problem p;
  p.space = Section5Space();
  p.tasks.resize(1);
  p.tasks[0].needs = {MakeNeed("bumper", 1, {{"push", 10}}, 0.5),
                      MakeNeed("camera", 1, {}, 1.0),
                      MakeNeed("bumper", 1, {{"push", 12}}, 1.0)};
  const TaskConstraints c = BuildTaskConstraints(p, 0);
  ASSERT_EQ(c.needs.size(), 2u);  // bumper (rarity 2) before camera (rarity 4)
  EXPECT_EQ(p.space.kinds[c.needs[0].kind].name, "bumper");
  EXPECT_EQ(c.needs[0].count, 2);
  EXPECT_EQ(c.needs[0].min, (std::vector<double>{12}));
  EXPECT_EQ(c.needs[0].weight, 1.0);
}

TEST(LeaderFollowerModel, BadNeedsAreInputErrorsWithPaths) {
  Problem p;
  p.space = Section5Space();
  p.tasks.resize(1);
  p.tasks[0].needs = {MakeNeed("arm", 1, {}, 1), MakeNeed("laser", 1, {}, 1)};
  try {
    BuildTaskConstraints(p, 0);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "tasks[0].needs[1].kind");
  }
  p.tasks[0].needs = {MakeNeed("arm", 1, {{"grip", 2}}, 1)};
  try {
    BuildTaskConstraints(p, 0);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "tasks[0].needs[0].min.grip");
  }
}

// ---------------------------------------------------------------- A.1, A.2

TEST(LeaderFollowerSteps, NominateLeadersNeedsAUsefulKeyResource) {
  const Problem p = Section5();
  // Section V, t1: r1, r8, r10 have arms, but r1's (0.375) fails eq. 8
  // against 0.625, so only r8 and r10 lead (see the scenario file, note 1).
  const TaskConstraints c1 = BuildTaskConstraints(p, 0);
  EXPECT_EQ(NominateLeaders(ProfileRobots(p, c1), All(p)), Ids(p, {"r8", "r10"}));
  // Section V, t2 with t1's robots gone: "r2, r4, r5 and r9 have cameras, but
  // the camera on r2 does not satisfy the resource constraint".
  const TaskConstraints c2 = BuildTaskConstraints(p, 1);
  const std::vector<int> after_t1 = Ids(p, {"r2", "r3", "r4", "r5", "r6", "r9", "r10"});
  EXPECT_EQ(NominateLeaders(ProfileRobots(p, c2), after_t1), Ids(p, {"r4", "r5", "r9"}));
  // Section V, t3: "r2 and r6 have useful bumpers"; r9's (0.3) is not.
  const TaskConstraints c3 = BuildTaskConstraints(p, 2);
  EXPECT_EQ(NominateLeaders(ProfileRobots(p, c3), All(p)), Ids(p, {"r2", "r6"}));
}

TEST(LeaderFollowerSteps, PreliminaryCoalitionsByMonitoringDistance) {
  Problem p;
  p.space = Section5Space();
  p.robots = {MakeRobot("lead", {}, 0, 0),   MakeRobot("in", {}, 2.9, 0),
              MakeRobot("edge", {}, 0, 3.0), MakeRobot("out", {}, 3.1, 0),
              MakeRobot("diag", {}, 2.1, 2.1), MakeRobot("far", {}, -7, 0),
              MakeRobot("nopose", {}, 0, 0), MakeRobot("lead2", {}, 2.5, 0.5)};
  p.robots[6].pose.reset();
  const auto cs = FormPreliminaryCoalitions(p, {0, 7}, All(p), 3.0);
  ASSERT_EQ(cs.size(), 2u);
  // Strictly less than d (A.2); 2.1*sqrt(2) = 2.97 < 3; no pose, no distance.
  EXPECT_EQ(cs[0].followers, (std::vector<int>{1, 4, 7}));
  // A leader may follow another leader, and a robot several leaders.
  EXPECT_EQ(cs[1].followers, (std::vector<int>{0, 1, 3, 4}));
  // Busy or taken robots are not in `available`.
  const auto c2 = FormPreliminaryCoalitions(p, {0}, {0, 4}, 3.0);
  EXPECT_EQ(c2[0].followers, (std::vector<int>{4}));
  // The grid is only an index: negative coordinates across cell borders.
  Problem q;
  q.robots = {MakeRobot("a", {}, -0.1, -0.1), MakeRobot("b", {}, 0.1, 0.1),
              MakeRobot("c", {}, -2.0, -2.0), MakeRobot("d", {}, 2.2, -2.2)};
  const auto c3 = FormPreliminaryCoalitions(q, {0}, All(q), 3.0);
  EXPECT_EQ(c3[0].followers, (std::vector<int>{1, 2}));
}

TEST(LeaderFollowerSteps, Section5PreliminaryCoalitions) {
  const Problem p = Section5();
  const double d = 3.0;
  // Section V, t1: C_8(t1) and C_10(t1) exactly as printed.
  const TaskConstraints c1 = BuildTaskConstraints(p, 0);
  const auto t1 = FormPreliminaryCoalitions(p, Ids(p, {"r8", "r10"}), All(p), d);
  EXPECT_EQ(Led(t1, Idx(p, "r8"))->followers, Ids(p, {"r7", "r5", "r9", "r1", "r10"}));
  EXPECT_EQ(Led(t1, Idx(p, "r10"))->followers, Ids(p, {"r5", "r8", "r9", "r1", "r6"}));
  // The printed "C_6(t1)" membership, honoured by the positions.
  const auto c6 = FormPreliminaryCoalitions(p, {Idx(p, "r6")}, All(p), d);
  EXPECT_EQ(c6[0].followers, Ids(p, {"r4", "r3", "r1", "r2", "r10"}));
  // Section V, t2: C_4(t2) as printed; C_5 and C_9 also hold r10 (scenario note 3).
  const std::vector<int> after_t1 = Ids(p, {"r2", "r3", "r4", "r5", "r6", "r9", "r10"});
  const auto t2 = FormPreliminaryCoalitions(p, Ids(p, {"r4", "r5", "r9"}), after_t1, d);
  EXPECT_EQ(Led(t2, Idx(p, "r4"))->followers, Ids(p, {"r2", "r3", "r6"}));
  EXPECT_EQ(Led(t2, Idx(p, "r5"))->followers, Ids(p, {"r9", "r10"}));
  EXPECT_EQ(Led(t2, Idx(p, "r9"))->followers, Ids(p, {"r5", "r10"}));
  // Section V, t3: C_6(t3) as printed; C_2(t3) without r10 (scenario note 3).
  const std::vector<int> after_t2 = Ids(p, {"r2", "r3", "r4", "r6", "r10"});
  const auto t3 = FormPreliminaryCoalitions(p, Ids(p, {"r2", "r6"}), after_t2, d);
  EXPECT_EQ(Led(t3, Idx(p, "r6"))->followers, Ids(p, {"r4", "r2", "r3", "r10"}));
  EXPECT_EQ(Led(t3, Idx(p, "r2"))->followers, Ids(p, {"r4", "r3", "r6"}));
}

// ---------------------------------------------------------------- B.1-B.4

// Hand example: need 1 arm, then 1 camera. Followers: "cam" has the best
// camera, "both" has an arm and a weaker camera, "arm" an arm only.
Problem RefinementExample() {
  Problem p;
  p.space = Section5Space();
  auto cam = [](double fov) { return Dev("camera", {{"fov", fov}, {"range", 6}, {"rate", 10}}); };
  p.robots = {MakeRobot("lead", {cam(180)}, 0, 0),  // leader must hold the key: give it a camera
              MakeRobot("cam", {cam(180)}, 1, 0), MakeRobot("both", {Dev("arm", {{"lift", 4}}), cam(90)}, 1, 0),
              MakeRobot("arm", {Dev("arm", {{"lift", 8}})}, 1, 0)};
  Task t;
  t.id = "t";
  t.needs = {MakeNeed("camera", 3, {}, 1.0)};
  p.tasks = {t};
  return p;
}

TEST(LeaderFollowerSteps, RefineTakesBestHolderByRemainingUtility) {
  Problem p = RefinementExample();
  // Task: 1 arm (lambda 1) and 1 camera (lambda 0.5); leader "arm" holds the arm.
  p.tasks[0].needs = {MakeNeed("arm", 1, {}, 1.0), MakeNeed("camera", 1, {}, 0.5)};
  // Leader: the arm robot; arm covered by it, so B.3 goes to the camera.
  const TaskConstraints c = BuildTaskConstraints(p, 0);
  const auto profiles = ProfileRobots(p, c);
  PreliminaryCoalition pc{3, {0, 1, 2}};
  std::vector<TraceEntry> trace;
  SubmittedCoalition sc = RefineCoalition(c, profiles, pc, &trace, 0, &p);
  ASSERT_TRUE(sc.submitted);
  // B.3.2 counts only the camera now: "both"'s arm no longer adds; the best
  // camera belongs to "lead" and "cam" (equal): the lower index, "lead".
  ASSERT_EQ(sc.followers.size(), 1u);
  EXPECT_EQ(sc.followers[0], 0);
  const double cam180 = (F(1) + F(1) + F(1)) / 3;
  EXPECT_NEAR(sc.gains[0], 0.5 * cam180, 1e-15);
  EXPECT_NEAR(sc.utility, 1.0 * F(1.0) + 0.5 * cam180, 1e-15);
  ASSERT_EQ(trace.size(), 2u);
  EXPECT_EQ(trace[0].step, "B.3.3");
  EXPECT_EQ(trace[0].why, "C_arm takes lead for camera (+0.3161)");
  EXPECT_EQ(trace[1].step, "B.4");
}

TEST(LeaderFollowerSteps, RefineSkipsHigherUtilityRobotsWithoutTheResource) {
  Problem p = RefinementExample();
  // 1 arm, 2 cameras; leader "lead" has a camera but no arm... so make the arm
  // the key: leader "arm" (index 3), followers cam, both.
  p.tasks[0].needs = {MakeNeed("arm", 2, {}, 0.1), MakeNeed("camera", 2, {}, 1.0)};
  const TaskConstraints c = BuildTaskConstraints(p, 0);
  const auto profiles = ProfileRobots(p, c);
  // At s_1 (arm) the order by utility over s_1..s_4 is cam (camera 1.0) >
  // both; cam has no arm and is passed over (B.3.3), both is taken, and its
  // camera then counts for s_4, where cam completes the coalition.
  const SubmittedCoalition sc = RefineCoalition(c, profiles, {3, {1, 2}});
  ASSERT_TRUE(sc.submitted);
  EXPECT_EQ(sc.followers, (std::vector<int>{2, 1}));
  EXPECT_GT(profiles[1].suffix[0], profiles[2].suffix[0]);
  const double both_cam = (F(0.5) + F(1) + F(1)) / 3;
  EXPECT_NEAR(sc.gains[0], 0.1 * F(4.0 / 8) + both_cam, 1e-15);
  EXPECT_NEAR(sc.gains[1], F(1.0), 1e-15);  // camera (1, 1, 1), lambda 1; the arm no longer counts
  // B.3.4: without "both" there is one arm short.
  std::vector<TraceEntry> trace;
  const SubmittedCoalition fail = RefineCoalition(c, profiles, {3, {1}}, &trace, 0, &p);
  EXPECT_FALSE(fail.submitted);
  EXPECT_EQ(fail.failed_need, 0);
  EXPECT_EQ(trace.back().step, "B.3.4");
}

// ---------------------------------------------------------------- (15)

TEST(LeaderFollowerSteps, Principle15SmallestThenLargestUtilityThenStableTies) {
  // Smaller wins even when its utility is lower (section V, t1: SC_8 at 1.48
  // beats SC_10 at 1.55).
  EXPECT_EQ(AllocateByPrinciple15({{9, {0, 4, 5, 9}, 1.55}, {7, {0, 6, 7}, 1.48}}), 1);
  // Same size: larger utility.
  EXPECT_EQ(AllocateByPrinciple15({{1, {1, 2}, 0.5}, {3, {3, 4}, 0.7}}), 1);
  // Equal utility (within 1e-9): the lexicographically smaller set ...
  EXPECT_EQ(AllocateByPrinciple15({{3, {3, 4}, 0.7}, {1, {1, 5}, 0.7 + 1e-12}}), 1);
  // ... then, for one set under two leaders (SC_5(t2), SC_9(t2)), the lower leader.
  EXPECT_EQ(AllocateByPrinciple15({{8, {4, 8}, 0.7}, {4, {4, 8}, 0.7}}), 1);
  EXPECT_EQ(AllocateByPrinciple15({{4, {4, 8}, 0.7}, {8, {4, 8}, 0.7}}), 0);
  // A real difference above the tolerance is not a tie.
  EXPECT_EQ(AllocateByPrinciple15({{1, {1, 2}, 0.7}, {3, {3, 4}, 0.7 + 1e-6}}), 1);
  EXPECT_EQ(AllocateByPrinciple15({}), -1);
}

TEST(LeaderFollowerSteps, TasksServedByPriorityThenArrivalThenId) {
  Problem p;
  p.tasks.resize(4);
  p.tasks[0].id = "b"; p.tasks[0].priority = 1; p.tasks[0].arrival = 0;
  p.tasks[1].id = "a"; p.tasks[1].priority = 1; p.tasks[1].arrival = 0;
  p.tasks[2].id = "z"; p.tasks[2].priority = 5; p.tasks[2].arrival = 9;
  p.tasks[3].id = "c"; p.tasks[3].priority = 1; p.tasks[3].arrival = -1;
  EXPECT_EQ(TaskOrder(p), (std::vector<int>{2, 3, 1, 0}));
}

// ---------------------------------------------------------------- section V

class Section5Test : public ::testing::Test {
 protected:
  Problem p_ = Section5();
  // The utilities of section V, by eq. 9-11 on the scenario's values.
  const double cam5_ = (F(0.4) + F(0.4) + F(0.5)) / 3;          // r5: 72 deg, 2.4 m, 5 fps
  const double cam7_ = (F(0.6) + F(0.6) + F(0.7)) / 3;          // r7 (reconstructed)
  const double cam8_ = (F(0.5) + F(0.5) + F(3.3 / 10)) / 3;     // r8 (reconstructed)
  const double cam9_ = (F(81.0 / 180) + F(0.4) + F(0.4)) / 3;   // r9 (reconstructed)
  const double cam2_ = (F(0.25) + F(0.25) + F(1.0)) / 3;        // r2
  const double cam4_ = (F(0.75) + F(1.0) + F(3.3 / 10)) / 3;    // r4
  // t1, SC_8: leader r8 in full (B.2), r1 for the container over s3..s4, r7 for the camera.
  double U8t1() const { return (1.0 * F(0.625) + 0.8 * cam8_) + 0.9 * F(0.5) + 0.8 * cam7_; }
  // t1, SC_10 by B.3: r10, then r6's container (0.9 f(1) beats r1's 0.9 f(0.5)),
  // then the two best cameras r8, r5.
  double U10t1() const { return 1.0 * F(1.0) + 0.9 * F(1.0) + 0.8 * cam8_ + 0.8 * cam5_; }
  // The paper's own SC_10(t1) set {r10; r1, r5, r8}, by the same accounting.
  double U10t1Paper() const { return 1.0 * F(1.0) + 0.9 * F(0.5) + 0.8 * cam5_ + 0.8 * cam8_; }
  double U5t2() const { return 1.0 * cam5_ + 1.0 * cam9_; }
  // t3, SC_2: r2 in full (bumper and camera), r3 and r6 containers, r4 camera.
  double U2t3() const { return (1.0 * F(1.0) + 0.8 * cam2_) + 2 * 0.9 * F(1.0) + 0.8 * cam4_; }
  // t3, SC_6: r6 in full (bumper, container), r3 container, r4 and r2 cameras.
  double U6t3() const { return (1.0 * F(0.6) + 0.9 * F(1.0)) + 0.9 * F(1.0) + 0.8 * cam4_ + 0.8 * cam2_; }
  Tree Params(double d = 3) const {
    Tree t = Tree::Map("allocation.params");
    t.Set("monitoring_distance", Tree::Number(d, "allocation.params.monitoring_distance"));
    return t;
  }
};

TEST_F(Section5Test, PublishedUtilitiesFollowFromTheFormulas) {
  // Section V, SC_8(t1): u = 1.48.
  EXPECT_NEAR(U8t1(), 1.48, 0.005);
  // Section V, SC_10(t1): the paper prints 1.55 for {r10; r1, r5, r8}; its set gives that,
  // B.3 on its C_10(t1) gives 1.7666 (scenario note 2).
  EXPECT_NEAR(U10t1Paper(), 1.55, 0.005);
  EXPECT_NEAR(U10t1(), 1.7666, 0.0001);
  // Section V, SC_5(t2) = SC_9(t2): u = 0.7.
  EXPECT_NEAR(U5t2(), 0.7, 0.01);
  // Section V, SC_2(t3): u = 2.44; SC_6(t3): u = 2.26 (Table I weights, Table II values).
  EXPECT_NEAR(U2t3(), 2.44, 0.005);
  EXPECT_NEAR(U6t3(), 2.26, 0.005);
}

TEST_F(Section5Test, SubmittedCoalitionsOfSection5) {
  const double d = 3.0;
  {  // t1
    const TaskConstraints c = BuildTaskConstraints(p_, 0);
    const auto prof = ProfileRobots(p_, c);
    const auto pcs = FormPreliminaryCoalitions(p_, Ids(p_, {"r8", "r10"}), All(p_), d);
    const SubmittedCoalition sc8 = RefineCoalition(c, prof, *Led(pcs, Idx(p_, "r8")));
    ASSERT_TRUE(sc8.submitted);
    // Section V: F_8^SC(t1) = {r1, r7}, u_8^SC(t1) = 1.48; r1 taken for the container first.
    EXPECT_EQ(sc8.followers, (std::vector<int>{Idx(p_, "r1"), Idx(p_, "r7")}));
    EXPECT_NEAR(sc8.utility, U8t1(), 1e-12);
    const SubmittedCoalition sc10 = RefineCoalition(c, prof, *Led(pcs, Idx(p_, "r10")));
    ASSERT_TRUE(sc10.submitted);
    // Section V prints F_10^SC(t1) = {r1, r5, r8}, u = 1.55; the formulas give {r6, r8, r5}.
    EXPECT_EQ(sc10.followers, (std::vector<int>{Idx(p_, "r6"), Idx(p_, "r8"), Idx(p_, "r5")}));
    EXPECT_NEAR(sc10.utility, U10t1(), 1e-12);
    // The printed "C_6(t1)" members {r6; r4, r3, r1, r2, r10}, led by the arm
    // holder r10, fail for want of cameras (only r4's qualifies), as the paper says.
    const PreliminaryCoalition printed_c6{Idx(p_, "r10"), Ids(p_, {"r1", "r2", "r3", "r4", "r6"})};
    const SubmittedCoalition c6f = RefineCoalition(c, prof, printed_c6);
    EXPECT_FALSE(c6f.submitted);
    EXPECT_EQ(p_.space.kinds[c.needs[c6f.failed_need].kind].name, "camera");
  }
  {  // t2 on the robots t1 left
    const TaskConstraints c = BuildTaskConstraints(p_, 1);
    const auto prof = ProfileRobots(p_, c);
    const std::vector<int> avail = Ids(p_, {"r2", "r3", "r4", "r5", "r6", "r9", "r10"});
    const auto pcs = FormPreliminaryCoalitions(p_, Ids(p_, {"r4", "r5", "r9"}), avail, d);
    // Section V: "C_4(t2) fails ... due to insufficient useful resource s_4".
    const SubmittedCoalition sc4 = RefineCoalition(c, prof, *Led(pcs, Idx(p_, "r4")));
    EXPECT_FALSE(sc4.submitted);
    const SubmittedCoalition sc5 = RefineCoalition(c, prof, *Led(pcs, Idx(p_, "r5")));
    const SubmittedCoalition sc9 = RefineCoalition(c, prof, *Led(pcs, Idx(p_, "r9")));
    // Section V: SC_5(t2) = {r5; r9}, SC_9(t2) = {r9; r5}, both u = 0.7.
    EXPECT_EQ(sc5.followers, (std::vector<int>{Idx(p_, "r9")}));
    EXPECT_EQ(sc9.followers, (std::vector<int>{Idx(p_, "r5")}));
    EXPECT_NEAR(sc5.utility, U5t2(), 1e-12);
    EXPECT_EQ(sc5.utility, sc9.utility);  // an exact tie, settled by (15)'s leader index
  }
  {  // t3 on the robots t1 and t2 left
    const TaskConstraints c = BuildTaskConstraints(p_, 2);
    const auto prof = ProfileRobots(p_, c);
    const std::vector<int> avail = Ids(p_, {"r2", "r3", "r4", "r6", "r10"});
    const auto pcs = FormPreliminaryCoalitions(p_, Ids(p_, {"r2", "r6"}), avail, d);
    const SubmittedCoalition sc2 = RefineCoalition(c, prof, *Led(pcs, Idx(p_, "r2")));
    const SubmittedCoalition sc6 = RefineCoalition(c, prof, *Led(pcs, Idx(p_, "r6")));
    // Section V: F_2^SC(t3) = {r3, r6, r4}, u = 2.44; F_6^SC(t3) = {r3, r4, r2}, u = 2.26.
    EXPECT_EQ(sc2.followers, (std::vector<int>{Idx(p_, "r3"), Idx(p_, "r6"), Idx(p_, "r4")}));
    EXPECT_EQ(sc6.followers, (std::vector<int>{Idx(p_, "r3"), Idx(p_, "r4"), Idx(p_, "r2")}));
    EXPECT_NEAR(sc2.utility, U2t3(), 1e-12);
    EXPECT_NEAR(sc6.utility, U6t3(), 1e-12);
  }
}

TEST_F(Section5Test, LeaderFollowerReproducesThePublishedAllocation) {
  const Result r = RunMethod("leader-follower", p_, Params());
  ASSERT_EQ(r.assignments.size(), 3u);
  // Section V, "The simulation results are summarized as follows".
  const Assignment* t1 = Find(r, 0);
  const Assignment* t2 = Find(r, 1);
  const Assignment* t3 = Find(r, 2);
  ASSERT_TRUE(t1 && t2 && t3);
  EXPECT_EQ(t1->robots, Ids(p_, {"r1", "r7", "r8"}));
  EXPECT_EQ(t1->leader, Idx(p_, "r8"));
  EXPECT_NEAR(t1->score, U8t1(), 1e-12);  // paper 1.48
  EXPECT_EQ(t1->score_name, "utility");
  EXPECT_EQ(t2->robots, Ids(p_, {"r5", "r9"}));
  EXPECT_EQ(t2->leader, Idx(p_, "r5"));
  EXPECT_NEAR(t2->score, U5t2(), 1e-12);  // paper 0.7
  EXPECT_EQ(t3->robots, Ids(p_, {"r2", "r3", "r4", "r6"}));
  EXPECT_EQ(t3->leader, Idx(p_, "r2"));
  EXPECT_NEAR(t3->score, U2t3(), 1e-12);  // paper 2.44
  EXPECT_EQ(r.assignments[0].task, 0);  // served in priority order
  EXPECT_EQ(r.assignments[2].task, 2);
  EXPECT_EQ(r.idle, Ids(p_, {"r10"}));
  // Preliminary coalitions: 2 (t1) + 3 (t2) + 2 (t3); submitted: 2 + 2 + 2.
  EXPECT_EQ(r.stats.generated, 7);
  EXPECT_EQ(r.stats.feasible, 6);
  // The trace names the paper's steps.
  for (const char* step : {"A.1", "A.2", "B.3.3", "B.3.4", "B.4", "(15)"}) {
    EXPECT_TRUE(std::any_of(r.trace.begin(), r.trace.end(),
                            [&](const TraceEntry& e) { return e.step == step; }))
        << step;
  }
  // A.1 for t2 drops r2's camera (eq. 8).
  EXPECT_TRUE(std::any_of(r.trace.begin(), r.trace.end(), [&](const TraceEntry& e) {
    return e.step == "A.1" && e.task == 1 && e.verdict == "dropped" &&
           e.robots == Ids(p_, {"r2"});
  }));
}

TEST_F(Section5Test, Exhaustive15ReproducesThePublishedComparison) {
  const Result r = RunMethod("exhaustive-15", p_, Params());
  ASSERT_EQ(r.assignments.size(), 3u);
  // Section V: "t1 -> {r1, r7, r8}, t2 -> {r5, r9}, t3 -> {r2, r3, r4, r6}".
  EXPECT_EQ(Find(r, 0)->robots, Ids(p_, {"r1", "r7", "r8"}));
  EXPECT_EQ(Find(r, 1)->robots, Ids(p_, {"r5", "r9"}));
  EXPECT_EQ(Find(r, 2)->robots, Ids(p_, {"r2", "r3", "r4", "r6"}));
  EXPECT_NEAR(Find(r, 0)->score, U8t1(), 1e-12);
  EXPECT_NEAR(Find(r, 1)->score, U5t2(), 1e-12);
  EXPECT_EQ(Find(r, 1)->leader, Idx(p_, "r5"));
  EXPECT_NEAR(Find(r, 2)->score, U2t3(), 1e-12);  // the better of the leaders r2, r6
  EXPECT_GT(r.stats.generated, r.stats.feasible);
  EXPECT_GT(r.stats.feasible, 0);
}

TEST_F(Section5Test, Exhaustive15WithoutDistanceIsNotThePublishedResult) {
  Tree params = Params();
  params.Set("scope", Tree::String("all"));
  const Result r = RunMethod("exhaustive-15", p_, params);
  ASSERT_EQ(r.assignments.size(), 3u);
  // r3's container (1.0) and r4's camera beat r1's and r7's when distance is ignored;
  // {r4, r6, r8} ties {r3, r4, r8} exactly and loses on the set order.
  EXPECT_EQ(Find(r, 0)->robots, Ids(p_, {"r3", "r4", "r8"}));
  EXPECT_NEAR(Find(r, 0)->score, 1.0 * F(0.625) + 0.8 * cam8_ + 0.9 * F(1.0) + 0.8 * cam4_, 1e-12);
  EXPECT_EQ(Find(r, 1)->robots, Ids(p_, {"r5", "r7"}));
  EXPECT_EQ(Find(r, 2)->robots, Ids(p_, {"r1", "r2", "r6", "r9"}));
}

TEST_F(Section5Test, BusyRobotsAreNeverUsed) {
  Problem p = p_;
  p.robots[Idx(p, "r7")].busy = true;
  const Result r = RunMethod("leader-follower", p, Params());
  for (const Assignment& a : r.assignments) {
    EXPECT_EQ(std::count(a.robots.begin(), a.robots.end(), Idx(p, "r7")), 0);
  }
  // Without r7, C_8(t1) takes the next camera, r5 (0.351 > r9's 0.341).
  ASSERT_NE(Find(r, 0), nullptr);
  EXPECT_EQ(Find(r, 0)->robots, Ids(p, {"r1", "r5", "r8"}));
}

TEST_F(Section5Test, ParamsAreCheckedWithTheirPaths) {
  try {
    RunMethod("leader-follower", p_, Params(-1));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "allocation.params.monitoring_distance");
  }
  Tree unknown = Params();
  unknown.Set("k", Tree::Number(3, "allocation.params.k"));
  EXPECT_THROW(RunMethod("leader-follower", p_, unknown), InputError);
  Tree scope = Params();
  scope.Set("scope", Tree::String("nearby", "allocation.params.scope"));
  try {
    RunMethod("exhaustive-15", p_, scope);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "allocation.params.scope");
  }
  // Defaults: d = 3 m, null params accepted.
  EXPECT_EQ(RunMethod("leader-follower", p_, Tree()).assignments.size(), 3u);
  const MethodInfo* info = Registry::Global().Find("leader-follower");
  ASSERT_NE(info, nullptr);
  ASSERT_EQ(info->params.size(), 3u);
  EXPECT_EQ(info->params[0].name, "monitoring_distance");
  EXPECT_EQ(info->params[1].name, "trace_coalitions");
  EXPECT_EQ(info->params[2].name, "widen");
  ASSERT_NE(Registry::Global().Find("exhaustive-15"), nullptr);
}

// A locational constraint is outside eq. 8: the task is no longer refused
// (issue 9); its coalitions go through the common check, so what is
// allocated meets it. A task without device needs still has no key resource.
TEST(LeaderFollowerMethod, ConstrainedTasksGoThroughTheCommonCheck) {
  Problem p = Section5();
  Need a = p.tasks[1].needs[0];
  a.count = 1;
  a.slot = "a";
  Need b = a;
  b.slot = "b";
  p.tasks[1].needs = {a, b};
  p.tasks[1].constraints = {{Constraint::Kind::kDifferent, {"a", "b"}}};
  p.tasks[2].needs.clear();
  const Result r = AllocateLeaderFollower(p, {});
  ASSERT_EQ(r.unassigned.size(), 1u);
  EXPECT_EQ(r.unassigned[0].task, 2);
  EXPECT_NE(r.unassigned[0].reason.find("no device needs"), std::string::npos);
  bool served = false;
  for (const Assignment& x : r.assignments) {
    std::string why;
    EXPECT_TRUE(MeetsTask(p, x.task, x.robots, &why)) << why;
    served |= x.task == 1;
  }
  EXPECT_TRUE(served);
}

// ---------------------------------------------------------------- issue 9: every task the team can serve

// Two robots with one camera each, `gap` metres apart, and a task for two
// cameras: Chen et al.'s A.2 with d = 3 m puts neither within d of the other.
Problem SpreadPair(double gap, int cameras_needed) {
  Problem p;
  p.space.kinds = {{"camera", 1, {Attr("range", 10)}}};
  p.robots = {MakeRobot("f1", {Dev("camera", {{"range", 6}})}, 0, 0),
              MakeRobot("f2", {Dev("camera", {{"range", 6}})}, gap, 0)};
  Task t;
  t.id = "gather";
  t.needs = {MakeNeed("camera", cameras_needed, {}, 1.0)};
  p.tasks = {t};
  return p;
}

bool Widened(const Result& r) {
  return std::any_of(r.trace.begin(), r.trace.end(),
                     [](const TraceEntry& e) { return e.step == "A.2" && e.verdict == "widened"; });
}

// fault_forage's re-announced gather (f2 and f3 4.7 m apart, two cameras):
// every preliminary coalition failed B.3.4 although the team could serve it.
TEST(LeaderFollowerWidening, DoublesDWhenTheTeamCanServeTheTask) {
  const Problem p = SpreadPair(4.7, 2);
  for (const Result& r : {AllocateLeaderFollower(p, {}), AllocateExhaustive15(p, {})}) {
    ASSERT_EQ(r.assignments.size(), 1u);
    EXPECT_EQ(r.assignments[0].robots, (std::vector<int>{0, 1}));
    EXPECT_TRUE(Widened(r));
  }
  // Within d nothing changes: no widening entry.
  EXPECT_FALSE(Widened(AllocateLeaderFollower(SpreadPair(2.0, 2), {})));
}

TEST(LeaderFollowerWidening, OffOrTeamTooSmallLeavesTheTaskUnassigned) {
  LeaderFollowerParams off;
  off.widen = false;
  const Result r = AllocateLeaderFollower(SpreadPair(4.7, 2), off);
  ASSERT_EQ(r.unassigned.size(), 1u);
  EXPECT_EQ(r.unassigned[0].reason, "no preliminary coalition submitted (B.3.4): 2 lacked useful camera");
  Exhaustive15Params ex_off;
  ex_off.widen = false;
  EXPECT_EQ(AllocateExhaustive15(SpreadPair(4.7, 2), ex_off).unassigned.size(), 1u);
  // Three cameras from a team of two: no d serves it, and none is tried.
  const Result three = AllocateLeaderFollower(SpreadPair(4.7, 3), {});
  ASSERT_EQ(three.unassigned.size(), 1u);
  EXPECT_FALSE(Widened(three));
  EXPECT_FALSE(Widened(AllocateExhaustive15(SpreadPair(4.7, 3), {})));
}

TEST(LeaderFollowerWidening, ParamIsReadAndChecked) {
  EXPECT_TRUE(ParseLeaderFollowerParams(Tree()).widen);
  Tree off = Tree::Map("allocation.params");
  off.Set("widen", Tree::Bool(false, "allocation.params.widen"));
  EXPECT_FALSE(ParseLeaderFollowerParams(off).widen);
  EXPECT_FALSE(ParseExhaustive15Params(off).widen);
  Tree bad = Tree::Map("allocation.params");
  bad.Set("widen", Tree::Number(3, "allocation.params.widen"));
  EXPECT_THROW(ParseLeaderFollowerParams(bad), InputError);
}

// A team of one type ties everywhere on Chen et al.'s utility: the lowest
// indices sent the pushers farthest from warehouse_30's crate. Equal
// utilities now go to the robots nearer the task's place.
TEST(LeaderFollowerTies, EqualUtilitiesGoToTheCoalitionNearestThePlace) {
  Problem p;
  p.space.kinds = {{"bumper", 1, {Attr("push", 20)}}};
  for (int i = 0; i < 4; ++i) {
    p.robots.push_back(MakeRobot("p" + std::to_string(i), {Dev("bumper", {{"push", 12}})}, 0.5 * i, 0));
  }
  Task t;
  t.id = "push";
  t.needs = {MakeNeed("bumper", 2, {}, 1.0)};
  t.place = Position{3.0, 0, 0};
  p.tasks = {t};
  // Each leader's B.3.3 takes its lowest-index follower, p0; (15) then takes
  // the submitted pair nearest the place. exhaustive-15 sees every pair.
  const Result lf = AllocateLeaderFollower(p, {});
  ASSERT_EQ(lf.assignments.size(), 1u);
  EXPECT_EQ(lf.assignments[0].robots, (std::vector<int>{0, 3}));
  const Result ex = AllocateExhaustive15(p, {});
  ASSERT_EQ(ex.assignments.size(), 1u);
  EXPECT_EQ(ex.assignments[0].robots, (std::vector<int>{2, 3}));
  // (15) itself: equal size and utility, the smaller summed distance.
  EXPECT_EQ(AllocateByPrinciple15({{0, {0, 1}, 0.7, 5.0}, {2, {2, 3}, 0.7, 1.5}}), 1);
  // Without a place every distance is 0: the lower set, as before.
  p.tasks[0].place.reset();
  EXPECT_EQ(AllocateLeaderFollower(p, {}).assignments[0].robots, (std::vector<int>{0, 1}));
}

// Ren et al.'s tasks are requirement vectors only (the plain numeric form):
// no device need, so no key resource (A.1), and both methods refused every
// one. Each asked dimension is now a device kind of one functional element;
// the key resource the dimension the fewest robots meet.
Problem VectorTeam() {
  Problem p;
  p.space.dimensions = {{"speed", Combine::kMax, 0}, {"payload", Combine::kSum, 0}};
  const double speed[] = {0.4, 0.5, 0.7, 0.5};
  const double payload[] = {5, 4, 2, 5};
  for (int i = 0; i < 4; ++i) {
    Robot r = MakeRobot("R" + std::to_string(i + 1), {}, i, 0);
    r.resources = {speed[i], payload[i]};
    p.robots.push_back(r);
  }
  Task t;
  t.id = "T";
  t.coalition_requires = {0.6, 9};
  p.tasks = {t};
  return p;
}

TEST(LeaderFollowerVectors, VectorOnlyTaskHasADimensionAsKeyResource) {
  const Problem p = VectorTeam();
  for (const char* method : {"leader-follower", "exhaustive-15"}) {
    SCOPED_TRACE(method);
    const Result r = RunMethod(method, p, Tree());
    ASSERT_EQ(r.assignments.size(), 1u) << (r.unassigned.empty() ? "" : r.unassigned[0].reason);
    std::string why;
    EXPECT_TRUE(MeetsTask(p, 0, r.assignments[0].robots, &why)) << why;
    // speed >= 0.6: only R3 (index 2) meets it, so it is the key resource and R3 leads.
    EXPECT_EQ(r.assignments[0].leader, 2);
  }
}

// The scenario file and the C++ mirror above describe the same instance, and
// every expectation the file states holds. yaml-cpp is read directly here so
// this check does not wait for the problem loader.
constexpr const char* kSection5File = "scenarios/papers/chen2011_section5.yaml";

TEST(Section5File, MirrorMatchesTheScenarioFile) {
  const YAML::Node file = YAML::LoadFile(kSection5File);
  const Problem p = Section5();
  EXPECT_EQ(file["name"].as<std::string>(), p.name);
  const YAML::Node space = file["resource_space"];
  ASSERT_EQ(space.size(), p.space.kinds.size());
  for (const ResourceKind& k : p.space.kinds) {
    SCOPED_TRACE(k.name);
    ASSERT_TRUE(space[k.name]);
    EXPECT_EQ(space[k.name]["rarity"].as<int>(), k.rarity);
    ASSERT_EQ(space[k.name]["attributes"].size(), k.attributes.size());
    for (const AttributeSpec& a : k.attributes) {
      EXPECT_EQ(space[k.name]["attributes"][a.name]["max"].as<double>(), a.max);
    }
  }
  const YAML::Node robots = file["robots"];
  ASSERT_EQ(robots.size(), p.robots.size());
  for (size_t i = 0; i < p.robots.size(); ++i) {
    const Robot& r = p.robots[i];
    SCOPED_TRACE(r.id);
    EXPECT_EQ(robots[i]["id"].as<std::string>(), r.id);
    const std::vector<double> pose = robots[i]["pose"].as<std::vector<double>>();
    ASSERT_EQ(pose.size(), 3u);
    EXPECT_EQ(pose[0], r.pose->x);
    EXPECT_EQ(pose[1], r.pose->y);
    const YAML::Node devices = robots[i]["devices"];
    ASSERT_EQ(devices.size(), r.devices.size());
    for (size_t d = 0; d < r.devices.size(); ++d) {
      std::map<std::string, double> attributes;
      for (const auto& kv : devices[d]) {
        const std::string key = kv.first.as<std::string>();
        if (key == "kind") {
          EXPECT_EQ(kv.second.as<std::string>(), r.devices[d].kind);
        } else {
          attributes[key] = kv.second.as<double>();
        }
      }
      EXPECT_EQ(attributes, r.devices[d].attributes);
    }
  }
  const YAML::Node tasks = file["tasks"];
  ASSERT_EQ(tasks.size(), p.tasks.size());
  for (size_t j = 0; j < p.tasks.size(); ++j) {
    const Task& t = p.tasks[j];
    SCOPED_TRACE(t.id);
    EXPECT_EQ(tasks[j]["id"].as<std::string>(), t.id);
    EXPECT_EQ(tasks[j]["priority"].as<double>(), t.priority);
    EXPECT_EQ(tasks[j]["value"].as<double>(), t.value);
    const YAML::Node needs = tasks[j]["needs"];
    ASSERT_EQ(needs.size(), t.needs.size());
    for (size_t n = 0; n < t.needs.size(); ++n) {
      EXPECT_EQ(needs[n]["kind"].as<std::string>(), t.needs[n].kind);
      EXPECT_EQ(needs[n]["count"].as<int>(), t.needs[n].count);
      EXPECT_EQ(needs[n]["weight"].as<double>(), t.needs[n].weight);
      EXPECT_EQ((needs[n]["min"].as<std::map<std::string, double>>()), t.needs[n].min);
    }
  }
  EXPECT_EQ(file["allocation"]["method"].as<std::string>(), "leader-follower");
  EXPECT_EQ(file["allocation"]["params"]["monitoring_distance"].as<double>(), 3.0);
}

Tree ToParams(const YAML::Node& node) {
  Tree t = Tree::Map("allocation.params");
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    double v = 0;
    if (YAML::convert<double>::decode(kv.second, v)) {
      t.Set(key, Tree::Number(v, "allocation.params." + key));
    } else {
      t.Set(key, Tree::String(kv.second.as<std::string>(), "allocation.params." + key));
    }
  }
  return t;
}

TEST(Section5File, EveryExpectationOfTheFileHolds) {
  const YAML::Node file = YAML::LoadFile(kSection5File);
  const Problem p = Section5();
  const YAML::Node expect = file["expect"];
  ASSERT_GE(expect.size(), 10u);
  for (size_t e = 0; e < expect.size(); ++e) {
    const YAML::Node x = expect[e];
    SCOPED_TRACE("expect[" + std::to_string(e) + "]");
    const std::string method =
        x["method"] ? x["method"].as<std::string>() : file["allocation"]["method"].as<std::string>();
    Tree params = ToParams(file["allocation"]["params"]);
    if (x["params"]) params = ToParams(x["params"]);
    const Result r = RunMethod(method, p, params);
    const Assignment* a = Find(r, p.TaskIndex(x["task"].as<std::string>()));
    ASSERT_NE(a, nullptr);
    if (x["robots"]) {
      EXPECT_EQ(a->robots, Ids(p, x["robots"].as<std::vector<std::string>>()));
    }
    if (x["leader"]) {
      EXPECT_EQ(a->leader, Idx(p, x["leader"].as<std::string>()));
    }
    if (x["score"]) {
      EXPECT_NEAR(a->score, x["score"]["approx"].as<double>(), x["score"]["tol"].as<double>());
    }
  }
}

// ---------------------------------------------------------------- properties

// An independent check of a coalition against a task's needs: counts devices
// meeting every minimum, straight from the Problem (merged per kind the way
// BuildTaskConstraints documents).
bool IndependentlyFeasible(const Problem& p, int task, const std::vector<int>& robots) {
  std::map<std::string, std::pair<int, std::map<std::string, double>>> need;
  for (const Need& n : p.tasks[task].needs) {
    auto& [count, min] = need[n.kind];
    count += n.count;
    for (const auto& [a, v] : n.min) min[a] = std::max(min[a], v);
  }
  for (const auto& [kind, req] : need) {
    int have = 0;
    for (int r : robots) {
      for (const Device& d : p.robots[r].devices) {
        if (d.kind != kind) continue;
        bool ok = true;
        for (const auto& [a, v] : req.second) ok = ok && d.Amount(a) >= v;
        have += ok;
      }
    }
    if (have < req.first) return false;
  }
  return true;
}

Problem RandomProblem(std::mt19937& rng, int robots, int tasks) {
  Problem p;
  p.space.kinds = {{"arm", 1, {Attr("lift", 8)}},
                   {"bumper", 2, {Attr("push", 20)}},
                   {"camera", 3, {Attr("fov", 180), Attr("range", 6)}}};
  std::uniform_real_distribution<double> pos(0, 6), unit(0, 1);
  for (int i = 0; i < robots; ++i) {
    std::vector<Device> devs;
    if (unit(rng) < 0.35) devs.push_back(Dev("arm", {{"lift", 8 * unit(rng)}}));
    if (unit(rng) < 0.5) devs.push_back(Dev("bumper", {{"push", 20 * unit(rng)}}));
    if (unit(rng) < 0.6) devs.push_back(Dev("camera", {{"fov", 180 * unit(rng)}, {"range", 6 * unit(rng)}}));
    if (unit(rng) < 0.15) devs.push_back(Dev("camera", {{"fov", 180 * unit(rng)}, {"range", 6 * unit(rng)}}));
    p.robots.push_back(MakeRobot("r" + std::to_string(i), devs, pos(rng), pos(rng)));
  }
  for (int j = 0; j < tasks; ++j) {
    Task t;
    t.id = "t" + std::to_string(j);
    t.priority = tasks - j;
    const char* kinds[] = {"arm", "bumper", "camera"};
    for (const char* k : kinds) {
      if (unit(rng) < 0.6 || (std::string(k) == "camera" && t.needs.empty())) {
        std::map<std::string, double> min;
        if (std::string(k) == "arm") min["lift"] = 4 * unit(rng);
        if (std::string(k) == "bumper") min["push"] = 10 * unit(rng);
        if (std::string(k) == "camera") min = {{"fov", 90 * unit(rng)}, {"range", 3 * unit(rng)}};
        t.needs.push_back(MakeNeed(k, 1 + static_cast<int>(unit(rng) * 3), min, 0.2 + 0.8 * unit(rng)));
      }
    }
    p.tasks.push_back(t);
  }
  return p;
}

bool Structured(const Problem& p, const std::vector<RobotProfile>& prof,
                const std::vector<int>& robots, int leader, double d, bool monitoring) {
  if (prof[leader].useful[0] <= 0) return false;
  if (!monitoring) return true;
  for (int r : robots) {
    if (r == leader) continue;
    const double dx = p.robots[r].pose->x - p.robots[leader].pose->x;
    const double dy = p.robots[r].pose->y - p.robots[leader].pose->y;
    if (!(dx * dx + dy * dy < d * d)) return false;
  }
  return true;
}

// Replays exhaustive-15's online choices against a brute force over every
// subset (bit masks) of the robots still free: the chosen coalition is
// feasible, of the smallest feasible size, and of the largest utility there.
void CheckAgainstBruteForce(const Problem& p, const Result& r, double d, bool monitoring) {
  std::vector<bool> taken(p.robots.size(), false);
  for (int t : TaskOrder(p)) {
    const TaskConstraints c = BuildTaskConstraints(p, t);
    const auto prof = ProfileRobots(p, c);
    std::vector<int> avail;
    for (int i = 0; i < static_cast<int>(p.robots.size()); ++i) {
      if (!taken[i]) avail.push_back(i);
    }
    size_t best_size = 99;
    double best_u = -1;
    for (unsigned mask = 1; mask < (1u << avail.size()); ++mask) {
      std::vector<int> s;
      for (size_t b = 0; b < avail.size(); ++b) {
        if (mask & (1u << b)) s.push_back(avail[b]);
      }
      if (!IndependentlyFeasible(p, t, s)) continue;
      double u = -1;
      for (int l : s) {
        if (Structured(p, prof, s, l, d, monitoring)) u = std::max(u, CoalitionUtility(c, prof, l, s));
      }
      if (u < 0) continue;
      if (s.size() < best_size || (s.size() == best_size && u > best_u)) {
        best_size = s.size();
        best_u = u;
      }
    }
    const Assignment* a = Find(r, t);
    if (best_size == 99) {
      EXPECT_EQ(a, nullptr) << "task " << t;
      continue;
    }
    ASSERT_NE(a, nullptr) << "task " << t;
    EXPECT_TRUE(IndependentlyFeasible(p, t, a->robots));
    EXPECT_EQ(a->robots.size(), best_size);
    EXPECT_NEAR(a->score, best_u, 1e-9);
    EXPECT_TRUE(Structured(p, prof, a->robots, a->leader, d, monitoring));
    for (int x : a->robots) taken[x] = true;
  }
}

TEST(LeaderFollowerProperty, Exhaustive15IsPrinciple15OverTheBruteForce) {
  std::mt19937 rng(20110509);
  int assigned = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Problem p = RandomProblem(rng, 4 + trial % 6, 1 + trial % 3);  // 4..9 robots
    for (bool monitoring : {true, false}) {
      Exhaustive15Params params;
      params.scope = monitoring ? Exhaustive15Params::Scope::kMonitoring
                                : Exhaustive15Params::Scope::kAll;
      params.widen = false;  // the brute force keeps every member within d
      const Result r = AllocateExhaustive15(p, params);
      assigned += static_cast<int>(r.assignments.size());
      SCOPED_TRACE("trial " + std::to_string(trial) + (monitoring ? " monitoring" : " all"));
      CheckAgainstBruteForce(p, r, params.monitoring_distance, monitoring);
    }
  }
  EXPECT_GT(assigned, 40);  // the instances are not all infeasible
}

// The brief asked for "leader-follower's coalition is never larger than
// exhaustive-15's". The true relation runs the other way: every submitted
// coalition of leader-follower is one of exhaustive-15's candidates (a leader
// with the key resource and members within d), and (15) takes the smallest,
// so exhaustive-15's coalition is never larger than leader-follower's, and at
// equal size its utility is never lower. Checked on single-task instances so
// both see the same free robots.
TEST(LeaderFollowerProperty, LeaderFollowerNeverBeatsExhaustive15) {
  std::mt19937 rng(851708);
  int compared = 0, equal_size = 0, larger = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Problem p = RandomProblem(rng, 3 + trial % 7, 1);  // 3..9 robots
    const Result lf = AllocateLeaderFollower(p, {});
    const Result ex = AllocateExhaustive15(p, {});
    const Assignment* a = Find(lf, 0);
    const Assignment* b = Find(ex, 0);
    if (a == nullptr) continue;
    ASSERT_NE(b, nullptr) << "trial " << trial;  // anything leader-follower finds, the search finds
    EXPECT_TRUE(IndependentlyFeasible(p, 0, a->robots));
    EXPECT_LE(b->robots.size(), a->robots.size()) << "trial " << trial;
    if (a->robots.size() == b->robots.size()) {
      EXPECT_GE(b->score, a->score - 1e-9) << "trial " << trial;
      ++equal_size;
    } else {
      ++larger;
    }
    ++compared;
  }
  EXPECT_GT(compared, 100);
  std::printf("leader-follower vs exhaustive-15: %d compared, %d same size, %d larger\n", compared,
              equal_size, larger);
}

// The greedy order of B.3.3 can cost a robot: only L holds the key arm; at
// the container stage the big container of "A" (utility 0.57) beats "B"'s
// small container plus camera (0.13), so the camera needs a third robot,
// while {L, B} already meets the task. exhaustive-15 finds the pair;
// leader-follower, as the paper describes it, does not.
TEST(LeaderFollowerProperty, GreedyRefinementCanBeLargerThanTheSearch) {
  Problem p;
  p.space = Section5Space();
  auto cam = [] { return Dev("camera", {{"fov", 90}, {"range", 3}, {"rate", 5}}); };
  p.robots = {MakeRobot("L", {Dev("arm", {{"lift", 4}})}, 0, 0),
              MakeRobot("A", {Dev("container", {{"carry", 60}})}, 1, 0),
              MakeRobot("B", {Dev("container", {{"carry", 6}}), cam()}, 0, 1),
              MakeRobot("C", {cam()}, 1, 1)};
  Task t;
  t.id = "t";
  t.needs = {MakeNeed("arm", 1, {}, 1.0), MakeNeed("container", 1, {}, 0.9),
             MakeNeed("camera", 1, {}, 0.1)};
  p.tasks = {t};
  const Result lf = AllocateLeaderFollower(p, {});
  const Result ex = AllocateExhaustive15(p, {});
  ASSERT_EQ(lf.assignments.size(), 1u);
  ASSERT_EQ(ex.assignments.size(), 1u);
  EXPECT_EQ(ex.assignments[0].robots, (std::vector<int>{0, 2}));
  EXPECT_EQ(lf.assignments[0].robots, (std::vector<int>{0, 1, 2}));
}

// ---------------------------------------------------------------- scale

// trace_coalitions caps the trace, never the search: the same assignments,
// unassigned reasons and statistics; per task at most `limit` A.2 entries
// of their own plus one summary when more coalitions were refined, and the
// same (15) selection entry.
TEST(LeaderFollowerScale, TraceLimitLeavesTheAllocationAlone) {
  std::mt19937 rng(20261220);
  int summarised = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Problem p = RandomProblem(rng, 10 + trial % 20, 4);
    // One monitoring distance: a widened d traces its own A.2 entries.
    LeaderFollowerParams base;
    base.widen = false;
    LeaderFollowerParams limited = base;
    limited.trace_coalitions = 1;
    const Result full = AllocateLeaderFollower(p, base);
    const Result cut = AllocateLeaderFollower(p, limited);
    ASSERT_EQ(full.assignments.size(), cut.assignments.size()) << "trial " << trial;
    for (size_t i = 0; i < full.assignments.size(); ++i) {
      EXPECT_EQ(full.assignments[i].task, cut.assignments[i].task);
      EXPECT_EQ(full.assignments[i].robots, cut.assignments[i].robots);
      EXPECT_EQ(full.assignments[i].score, cut.assignments[i].score);
      EXPECT_EQ(full.assignments[i].leader, cut.assignments[i].leader);
    }
    ASSERT_EQ(full.unassigned.size(), cut.unassigned.size());
    for (size_t i = 0; i < full.unassigned.size(); ++i) {
      EXPECT_EQ(full.unassigned[i].reason, cut.unassigned[i].reason);
    }
    EXPECT_EQ(full.stats.generated, cut.stats.generated);
    EXPECT_EQ(full.stats.feasible, cut.stats.feasible);
    EXPECT_EQ(full.stats.messages, cut.stats.messages);
    for (int t = 0; t < static_cast<int>(p.tasks.size()); ++t) {
      int full_a2 = 0, cut_a2 = 0, cut_summary = 0;
      std::vector<std::string> full_selected, cut_selected;
      for (const TraceEntry& e : full.trace) {
        if (e.task != t) continue;
        if (e.step == "A.2") ++full_a2;
        if (e.step == "(15)" && e.verdict == "selected") full_selected.push_back(e.why);
      }
      for (const TraceEntry& e : cut.trace) {
        if (e.task != t) continue;
        if (e.step == "A.2") (e.robots.empty() ? cut_summary : cut_a2) += 1;
        if (e.step == "(15)" && e.verdict == "selected") cut_selected.push_back(e.why);
      }
      EXPECT_EQ(cut_a2, std::min(full_a2, 1)) << "trial " << trial << " task " << t;
      EXPECT_EQ(cut_summary, full_a2 > 1 ? 1 : 0) << "trial " << trial << " task " << t;
      EXPECT_EQ(cut_selected, full_selected) << "trial " << trial << " task " << t;
      summarised += cut_summary;
    }
    EXPECT_LE(cut.trace.size(), full.trace.size());
  }
  EXPECT_GT(summarised, 50);  // the cap did bite
}

}  // namespace
}  // namespace coalesce::allocation
