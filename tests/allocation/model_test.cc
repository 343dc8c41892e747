#include "allocation/model.h"

#include <gtest/gtest.h>

#include "tests/allocation/test_util.h"

namespace coalesce::allocation {
namespace {

using testing::Dev;
using testing::DeviceRobot;
using testing::PusherSpace;

TEST(DeviceTableTest, EveryDefaultIsInItsRangeAndNamesAreUnique) {
  for (const DeviceKindSpec& k : DeviceTable()) {
    EXPECT_EQ(FindDeviceKind(k.kind), &k);
    for (const DeviceAttribute& a : k.attributes) {
      EXPECT_TRUE(InRange(a, a.default_value)) << k.kind << "." << a.name;
      EXPECT_EQ(FindDeviceAttribute(k.kind, a.name), &a) << k.kind << "." << a.name;
    }
  }
  EXPECT_EQ(FindDeviceKind("gripper"), nullptr);
  ASSERT_NE(FindDeviceAttribute("gripper", "rate"), nullptr);  // common to every kind
  EXPECT_EQ(FindDeviceAttribute("gripper", "grip"), nullptr);
}

TEST(DeviceTableTest, CheckNamesUnknownKeysAndRanges) {
  EXPECT_FALSE(CheckDeviceAttribute("camera", "fov", 360));
  EXPECT_EQ(CheckDeviceAttribute("camera", "fov", 0)->expected, "a number in (0, 360]");
  EXPECT_EQ(CheckDeviceAttribute("laser", "beams", 2.5)->expected, "a whole number in [1, 4096]");
  EXPECT_EQ(CheckDeviceAttribute("bumper", "push", -1)->got, "the number -1");
  EXPECT_EQ(CheckDeviceAttribute("gps", "range", 3)->got, "\"range\"");  // a gps has no range
  EXPECT_FALSE(CheckDeviceAttribute("gripper", "grip", -7));  // a declared kind's amount
}

TEST(DeviceTableTest, ResolvedDeviceCarriesDefaultsAndAMissingOneThrows) {
  Device d{"comm", "radio", {}};
  EXPECT_THROW(d.Attr("range"), std::logic_error);
  EXPECT_EQ(d.Amount("range"), 0);
  ResolveDeviceDefaults(d.kind, d.attributes);
  EXPECT_EQ(d.Attr("range"), 10);
  EXPECT_EQ(d.Attr("rate"), 10);
  d.attributes["range"] = 25;
  ResolveDeviceDefaults(d.kind, d.attributes);  // idempotent, keeps stated values
  EXPECT_EQ(d.Attr("range"), 25);
}

TEST(ResourceSpaceTest, DeviceFormOrdersKindsByRarityThenName) {
  const ResourceSpace s = PusherSpace();
  std::vector<std::string> names;
  for (const auto& d : s.dimensions) names.push_back(d.name);
  EXPECT_EQ(names, (std::vector<std::string>{"arm", "arm.lift", "bumper", "bumper.push", "camera",
                                             "camera.fov", "camera.range", "laser", "laser.range",
                                             "gps", "gps.accuracy"}));
  EXPECT_EQ(s.dimensions[0].combine, Combine::kSum);
  EXPECT_EQ(s.dimensions[0].max, 0);
  EXPECT_EQ(s.dimensions[s.DimensionIndex("camera.fov")].combine, Combine::kMax);
  EXPECT_EQ(s.dimensions[s.DimensionIndex("camera.fov")].max, 180);
  EXPECT_EQ(s.DimensionIndex("sonar"), -1);
  EXPECT_EQ(s.KindIndex("arm"), 0);
}

TEST(ResourceSpaceTest, PlainFormKeepsDeclaredDimensions) {
  ResourceSpace s;
  s.dimensions = {{"range", Combine::kMax, 10}, {"lift", Combine::kSum, 0}};
  FinishResourceSpace(s);
  ASSERT_EQ(s.dimensions.size(), 2u);
  EXPECT_EQ(s.dimensions[0].name, "range");
  EXPECT_EQ(s.dimensions[1].name, "lift");
}

TEST(DeriveRobotResourcesTest, CountsAddAndAttributesCombineByRule) {
  const ResourceSpace s = PusherSpace();
  const Robot r = DeviceRobot(s, "r1",
                              {Dev("arm", {{"lift", 3}}), Dev("arm", {{"lift", 4.5}}),
                               Dev("camera", {{"fov", 60}, {"range", 6}}),
                               Dev("camera", {{"fov", 90}, {"range", 4}}),
                               Dev("gps", {{"accuracy", 2}}), Dev("gps", {{"accuracy", 0.5}}),
                               Dev("sonar", {{"range", 3}})});
  const auto at = [&](const std::string& d) { return r.resources[s.DimensionIndex(d)]; };
  EXPECT_EQ(at("arm"), 2);
  EXPECT_DOUBLE_EQ(at("arm.lift"), 7.5);
  EXPECT_EQ(at("camera"), 2);
  EXPECT_EQ(at("camera.fov"), 90);
  EXPECT_EQ(at("camera.range"), 6);
  EXPECT_EQ(at("gps.accuracy"), 0.5);
  EXPECT_EQ(at("bumper"), 0);
  EXPECT_EQ(at("laser.range"), 0);
}

TEST(TotalValueTest, SumsAssignedTaskValues) {
  Problem p;
  p.tasks.resize(3);
  p.tasks[0].value = 10;
  p.tasks[1].value = 25;
  p.tasks[2].value = 40;
  Result r;
  r.assignments = {Assignment{}, Assignment{}};
  r.assignments[0].task = 0;
  r.assignments[1].task = 2;
  EXPECT_EQ(TotalValue(p, r), 50);
}

Problem SmallValid() {
  Problem p;
  p.space = PusherSpace();
  p.robots = {DeviceRobot(p.space, "r1", {Dev("bumper", {{"push", 12}})}),
              DeviceRobot(p.space, "r2", {Dev("laser", {{"range", 8}}), Dev("camera")})};
  p.robots[0].group = {"m1", "m2_1"};
  p.robots[1].group = {"m1", "m2_2"};
  Task t;
  t.id = "t1";
  t.value = 10;
  t.needs = {Need{"a", "bumper", 1, {}, 1}, Need{"b", "laser", 1, {}, 1}};
  t.constraints = {Constraint{Constraint::Kind::kDifferent, {"a", "b"}}};
  p.tasks.push_back(t);
  return p;
}

void ExpectInputError(const Problem& p, const std::string& path, const std::string& message) {
  try {
    ValidateProblem(p);
    FAIL() << "accepted; expected an error at " << path;
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_STREQ(e.what(), message.c_str());
  }
}

TEST(ValidateProblemTest, AcceptsAValidProblem) { EXPECT_NO_THROW(ValidateProblem(SmallValid())); }

TEST(ValidateProblemTest, RejectsBadInputWithTheKeyPath) {
  Problem p = SmallValid();
  p.tasks[0].value = -3;
  ExpectInputError(p, "tasks[0].value", "tasks[0].value: expected a number >= 0, got the number -3");

  p = SmallValid();
  p.robots[1].id = "r1";
  ExpectInputError(p, "robots[1].id",
                   "robots[1].id: expected a unique robot id, got \"r1\" (also robots[0])");

  p = SmallValid();
  p.robots[1].group = {"m1", "m2_2", "m3_1"};
  ExpectInputError(p, "robots[1].group",
                   "robots[1].group: expected a group path of depth 2 like robots[0], got a path "
                   "of depth 3");

  p = SmallValid();
  p.tasks[0].constraints[0].slots = {"a", "c"};
  ExpectInputError(p, "tasks[0].constraints[0].different[1]",
                   "tasks[0].constraints[0].different[1]: expected a slot named in tasks[0].needs "
                   "(a, b), got \"c\"");

  p = SmallValid();
  p.tasks[0].max_size = -1;
  ExpectInputError(p, "tasks[0].max_size",
                   "tasks[0].max_size: expected a whole number >= 0 (0: unbounded), got the "
                   "number -1");

  p = SmallValid();
  p.tasks[0].needs[0].count = 2;
  ExpectInputError(p, "tasks[0].needs[0].count",
                   "tasks[0].needs[0].count: expected 1 (a need with a slot name is one device), "
                   "got the number 2");

  p = SmallValid();
  p.tasks[0].needs[1].kind = "sonar";
  ExpectInputError(p, "tasks[0].needs[1].kind",
                   "tasks[0].needs[1].kind: expected a device kind declared in resource_space "
                   "(arm, bumper, camera, laser, gps), got \"sonar\"");

  p = SmallValid();
  p.robots[0].resources[1] = -2;
  ExpectInputError(p, "robots[0].resources.arm.lift",
                   "robots[0].resources.arm.lift: expected a number >= 0, got the number -2");

  p = SmallValid();
  p.tasks[0].coalition_requires.assign(p.space.dimensions.size(), 0);
  p.tasks[0].coalition_requires[3] = -1;
  ExpectInputError(p, "tasks[0].requires.bumper.push",
                   "tasks[0].requires.bumper.push: expected a number >= 0, got the number -1");

  p = SmallValid();
  p.tasks.push_back(p.tasks[0]);
  ExpectInputError(p, "tasks[1].id",
                   "tasks[1].id: expected a unique task id, got \"t1\" (also tasks[0])");
}

TEST(ValidateProblemTest, NeedsInThePlainFormAreRejected) {
  Problem p;
  p.space.dimensions = {{"lift", Combine::kSum, 0}};
  Task t;
  t.id = "t";
  t.needs = {Need{"", "arm", 1, {}, 1}};
  p.tasks.push_back(t);
  ExpectInputError(p, "tasks[0].needs[0].kind",
                   "tasks[0].needs[0].kind: expected a device kind declared in resource_space "
                   "(none declared), got \"arm\"");
}

}  // namespace
}  // namespace coalesce::allocation
