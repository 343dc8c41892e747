// Regression tests in users' projects: task-type and controller registries
// (a user's own names, rejected unknown names, `coalesce list`), the
// reference comparison (`--compare-to`, the expect: entry) and the JUnit
// report's content (tests/cli/junit_test.py parses it with a real XML
// parser).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "behaviors/controller_registry.h"
#include "behaviors/live/junit.h"
#include "behaviors/live/reference.h"
#include "behaviors/live/run.h"
#include "behaviors/task_registry.h"
#include "tests/cli/cli_test.h"

namespace coalesce::cli {
namespace {

// The run library under test (behaviors/live).
using live::Divergence;
using live::LoadReferenceRun;
using live::LoadRunScenario;
using live::LoadedScenario;
using live::ReferenceCheck;
using live::RunResult;
using live::XmlEscape;
using sim::Mark;

namespace fs = std::filesystem;

using RegressTest = CliTest;

// A user's controller: turns in place at `rate` (wheel speed, m/s).
class Spin : public behaviors::Controller {
 public:
  explicit Spin(double rate) : rate_(rate) {}
  behaviors::WheelCommand Update(double, const sim::RobotReadings&) override { return {-rate_, rate_}; }
  void Reset() override {}

 private:
  double rate_;
};

// A user's task type: its behavior reports done at once.
class DoneAtOnce : public behaviors::TaskBehavior {
 public:
  void Start(double, const behaviors::TaskSpec&, const std::vector<behaviors::Member>& members) override {
    members_ = members.size();
  }
  std::vector<behaviors::WheelCommand> Step(double, const std::vector<const sim::RobotReadings*>&,
                                            behaviors::Channel&) override {
    return std::vector<behaviors::WheelCommand>(members_);
  }
  behaviors::BehaviorStatus Status() const override {
    return {behaviors::BehaviorState::kDone, "done", "nothing to do"};
  }

 private:
  size_t members_ = 0;
};

// Once per process: gtest runs these tests in one process or in many.
void RegisterUserEntries() {
  static const bool done = [] {
    behaviors::ControllerRegistry::Global().Register(
        {"spin", "turn in place", {{"rate", 0.2, 0, 1, "wheel speed [m/s]"}},
         [](const behaviors::ControllerContext& c) { return std::make_unique<Spin>(c.params.at("rate")); }});
    behaviors::TaskRegistry::Global().Register(
        {"noop", "done as soon as it starts", [] { return std::make_unique<DoneAtOnce>(); }});
    return true;
  }();
  (void)done;
}

// Robot a drives east at `speed` on its script; b stands 1.2 m ahead. From
// t = 1 s a's left wheel turns at `left`: `speed` keeps it straight,
// anything else is a changed controller.
std::string Scripted(double left, const std::string& expect = "", double speed = 0.3,
                     int duration = 2) {
  return "name: scripted\nseed: 5\nduration: " + std::to_string(duration) + R"(
world: {arena: {width: 6, height: 4}}
robot_types:
  bot:
    body: {shape: box, size: [0.45, 0.38], mass: 9, wheel_base: 0.33, max_wheel_speed: 0.7, max_force: 25}
    devices: [{kind: bumper}]
robots:
  - {id: a, type: bot, pose: [1.0, 1.0, 0.0]}
  - {id: b, type: bot, pose: [2.2, 1.0, 0.0]}
script:
  - {robot: a, at: 0, left: )" + std::to_string(speed) + ", right: " + std::to_string(speed) + R"(}
  - {robot: a, at: 1, left: )" + std::to_string(left) + ", right: " + std::to_string(speed) + "}\n" + expect;
}

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST_F(RegressTest, AUserControllerRunsWithItsParameter) {
  RegisterUserEntries();
  const auto file = Write("spin.yaml", R"(name: spin
duration: 2
world: {arena: {width: 6, height: 4}}
robot_types:
  bot: {body: {shape: circle, radius: 0.2, mass: 5, wheel_base: 0.3, max_wheel_speed: 0.5, max_force: 10}, devices: [{kind: bumper}]}
robots: [{id: a, type: bot, pose: [2, 2, 0]}, {id: b, type: bot, pose: [4, 2, 0]}]
controllers: {a: {behavior: spin, rate: 0.15}}
)");
  const LoadedScenario scenario = LoadRunScenario(file.string());
  const RunResult r = live::Run(scenario).RunToEnd();
  auto motion = [&](const std::string& id) {
    for (const sim::BodyMotion& m : r.motions) {
      if (m.id == id) return m;
    }
    ADD_FAILURE() << id << " not recorded";
    return sim::BodyMotion{};
  };
  // a turned about its centre (2 * 0.15 / 0.3 = 1 rad/s, less spin-up); b, idle, did not.
  EXPECT_NEAR(std::abs(motion("a").rotation), 2.0, 0.3) << "rate 0.2 (the default) turns 2.7 rad";
  EXPECT_LT(motion("a").displacement, 0.05);
  EXPECT_LT(std::abs(motion("b").rotation), 1e-6);
}

TEST_F(RegressTest, AControllerParameterOutOfRangeOrUnknownIsBadInput) {
  RegisterUserEntries();
  const std::string head = R"(world: {arena: {width: 6, height: 4}}
robot_types:
  bot: {body: {shape: circle, radius: 0.2, mass: 5, wheel_base: 0.3, max_wheel_speed: 0.5, max_force: 10}, devices: [{kind: bumper}]}
robots: [{id: a, type: bot, pose: [2, 2, 0]}]
)";
  const auto range = Write("range.yaml", head + "controllers: {a: {behavior: spin, rate: 3}}\n");
  EXPECT_EQ(this->Run({range.string()}), kExitBadInput);
  EXPECT_NE(err_.str().find("range.yaml:5:41: controllers.a.rate: expected a number in [0, 1], got"),
            std::string::npos)
      << err_.str();
  const auto other = Write("other.yaml", head + "controllers: {a: {behavior: spin, speed: 0.3}}\n");
  EXPECT_EQ(this->Run({other.string()}), kExitBadInput);
  EXPECT_NE(err_.str().find("controllers.a.speed"), std::string::npos) << err_.str();
}

TEST_F(RegressTest, AUserTaskTypeCarriesOutItsTask) {
  RegisterUserEntries();
  const auto file = Write("noop.yaml", R"(name: noop
duration: 1
world: {arena: {width: 6, height: 4}}
resource_space: {gps: {rarity: 1, attributes: {}}}
robot_types:
  bot: {body: {shape: circle, radius: 0.2, mass: 5, wheel_base: 0.3, max_wheel_speed: 0.5, max_force: 10}, devices: [{kind: gps}]}
robots: [{id: a, type: bot, pose: [2, 2, 0]}]
tasks:
  - {id: t, type: noop, arrives: 0.2, value: 1, needs: [{kind: gps}]}
expect:
  - {task: t, outcome: succeeded}
)");
  EXPECT_EQ(this->Run({file.string(), "--out", (dir_ / "out").string()}), kExitOk) << out_.str() << err_.str();
}

TEST_F(RegressTest, AnUnknownTaskTypeIsBadInputListingTheKnownOnes) {
  const auto file = Write("juggle.yaml", R"(world: {arena: {width: 6, height: 4}}
resource_space: {gps: {rarity: 1, attributes: {}}}
robot_types:
  bot: {body: {shape: circle, radius: 0.2, mass: 5, wheel_base: 0.3, max_wheel_speed: 0.5, max_force: 10}, devices: [{kind: gps}]}
robots: [{id: a, type: bot, pose: [2, 2, 0]}]
tasks:
  - {id: t, type: juggle, needs: [{kind: gps}]}
)");
  EXPECT_EQ(this->Run({file.string(), "--out", (dir_ / "out").string()}), kExitBadInput);
  EXPECT_NE(err_.str().find("juggle.yaml:7:19: tasks[0].type: expected box_push|forage|cleanup|sentry|"
                            "navigate|find_entity"),
            std::string::npos)
      << err_.str();
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(RegressTest, ListShowsTheRegistriesWithUserEntries) {
  RegisterUserEntries();
  ASSERT_EQ(Main({"list"}), kExitOk);
  const std::string out = out_.str();
  for (const char* want : {"methods:", "optimal", "tasks:", "box_push", "noop", "controllers:", "wander",
                           "avoid_distance", "spin", "rate", "devices:", "quality_a",
                           "the forage behavior assumed 5"}) {
    EXPECT_NE(out.find(want), std::string::npos) << want << "\n" << out;
  }
  ASSERT_EQ(Main({"list", "controllers"}), kExitOk);
  EXPECT_EQ(out_.str().find("tasks:"), std::string::npos);
  EXPECT_EQ(Main({"list", "robots"}), kExitBadInput);
}

TEST_F(RegressTest, AnIdenticalRerunMatchesItsReference) {
  const auto file = Write("s.yaml", Scripted(0.3));
  ASSERT_EQ(this->Run({file.string(), "--quiet", "--out", (dir_ / "ref").string()}), kExitOk) << err_.str();
  ASSERT_EQ(this->Run({file.string(), "--out", (dir_ / "again").string(), "--compare-to",
                       (dir_ / "ref").string()}),
            kExitOk)
      << out_.str() << err_.str();
  EXPECT_NE(out_.str().find("PASS matches the reference run"), std::string::npos) << out_.str();
  EXPECT_NE(out_.str().find("no divergence in 21 frames"), std::string::npos) << out_.str();
}

TEST_F(RegressTest, AChangedControllerDivergesAtItsRobotWhenItChanged) {
  ASSERT_EQ(this->Run({Write("s.yaml", Scripted(0.3)).string(), "--quiet", "--out", (dir_ / "ref").string()}),
            kExitOk);
  const auto changed = Write("changed.yaml", Scripted(0.25));
  const LoadedScenario scenario = LoadRunScenario(changed.string());
  ReferenceCheck check(LoadReferenceRun((dir_ / "ref").string()), {}, Mark{"test", 0, 0});
  live::Run run(scenario);
  run.AddObserver(&check);
  const RunResult r = run.RunToEnd();
  EXPECT_FALSE(r.passed);
  const std::optional<Divergence> d = check.First(run);
  ASSERT_TRUE(d.has_value());
  // The first frame after the change at t = 1 s (frames every 0.1 s).
  EXPECT_NEAR(d->time, 1.1, 1e-6);
  EXPECT_EQ(d->body, "a");
  EXPECT_TRUE(d->quantity == "heading" || d->quantity == "x" || d->quantity == "y") << d->quantity;
  // The command prints it, even quiet, and exits 1.
  EXPECT_EQ(this->Run({changed.string(), "--quiet", "--out", (dir_ / "c").string(), "--compare-to",
                       (dir_ / "ref").string()}),
            kExitExpectFailed);
  EXPECT_NE(err_.str().find("first divergence at t = 1.100000 s, body a, "), std::string::npos) << err_.str();
}

TEST_F(RegressTest, ADifferentSeedOfAWandererDiverges) {
  std::string s = Scripted(0.3);
  s.replace(s.find("script:"), 0, "controllers: {b: {behavior: wander}}\n");
  const auto file = Write("w.yaml", s);
  ASSERT_EQ(this->Run({file.string(), "--quiet", "--out", (dir_ / "ref").string()}), kExitOk);
  EXPECT_EQ(this->Run({file.string(), "--quiet", "--seed", "6", "--out", (dir_ / "s6").string(),
                       "--compare-to", (dir_ / "ref").string()}),
            kExitExpectFailed);
  EXPECT_NE(err_.str().find("body b, "), std::string::npos) << err_.str();
}

TEST_F(RegressTest, AnEventThePosesToleratedStillDiverges) {
  // Reference: a stands. Changed: a drives into b (at about 2.5 s); the
  // poses may differ by 100 m, the contact may not.
  const std::string still = Scripted(0, "", 0, 4), moving = Scripted(0.3, "", 0.3, 4);
  ASSERT_EQ(this->Run({Write("still.yaml", still).string(), "--quiet", "--out", (dir_ / "ref").string()}),
            kExitOk);
  EXPECT_EQ(this->Run({Write("moving.yaml", moving).string(), "--quiet", "--out", (dir_ / "m").string(),
                       "--compare-to", (dir_ / "ref").string(), "--pose-tolerance", "100"}),
            kExitExpectFailed);
  EXPECT_NE(err_.str().find(", body a, event: reference no further event, actual {\"type\":\"contact_began\""),
            std::string::npos)
      << err_.str();
}

TEST_F(RegressTest, AnEventLaterThanTheReferenceDivergesInTime) {
  // Both runs: a drives into b; in the reference faster, so the contact
  // begins earlier there. Poses may differ by 100 m, the event time may not.
  ASSERT_EQ(this->Run({Write("fast.yaml", Scripted(0.4, "", 0.4, 4)).string(), "--quiet", "--out",
                       (dir_ / "ref").string()}),
            kExitOk);
  EXPECT_EQ(this->Run({Write("slow.yaml", Scripted(0.3, "", 0.3, 4)).string(), "--quiet", "--out",
                       (dir_ / "m").string(), "--compare-to", (dir_ / "ref").string(), "--pose-tolerance",
                       "100", "--time-tolerance", "0.05"}),
            kExitExpectFailed);
  EXPECT_NE(err_.str().find(", body a, event: reference {\"type\":\"contact_began\""), std::string::npos)
      << err_.str();
  EXPECT_NE(err_.str().find("actual none by "), std::string::npos) << err_.str();
  // The other way round the run's contact comes early: the same event, at another time.
  EXPECT_EQ(this->Run({(dir_ / "fast.yaml").string(), "--quiet", "--out", (dir_ / "f").string(),
                       "--compare-to", (dir_ / "m").string(), "--pose-tolerance", "100",
                       "--time-tolerance", "0.05"}),
            kExitExpectFailed);
  EXPECT_NE(err_.str().find(", body a, event time: reference 2."), std::string::npos) << err_.str();
  // Within a tolerance wider than the difference, the same runs match.
  EXPECT_EQ(this->Run({(dir_ / "slow.yaml").string(), "--quiet", "--out", (dir_ / "m2").string(),
                       "--compare-to", (dir_ / "ref").string(), "--pose-tolerance", "100",
                       "--time-tolerance", "2"}),
            kExitOk)
      << err_.str();
}

TEST_F(RegressTest, AReferenceExpectationIsCheckedByEveryRun) {
  ASSERT_EQ(this->Run({Write("s.yaml", Scripted(0.3)).string(), "--quiet", "--out", (dir_ / "ref").string()}),
            kExitOk);
  const std::string entry = "expect:\n  - reference: {dir: ref, pose_tolerance: 0.001}\n";
  const LoadedScenario same = LoadRunScenario(Write("same.yaml", Scripted(0.3, entry)).string());
  EXPECT_TRUE(live::Run(same).RunToEnd().passed);
  const LoadedScenario changed = LoadRunScenario(Write("changed.yaml", Scripted(0.25, entry)).string());
  const RunResult r = live::Run(changed).RunToEnd();
  ASSERT_FALSE(r.passed);
  ASSERT_EQ(r.criteria.size(), 1u);
  EXPECT_EQ(r.criteria[0].mark.line, 16);
  EXPECT_NE(r.criteria[0].measured.find("first divergence at t = 1."), std::string::npos) << r.criteria[0].measured;
  EXPECT_NE(r.criteria[0].measured.find("body a"), std::string::npos);
  // A missing folder is bad input at its key.
  const auto missing = Write("missing.yaml", Scripted(0.3, "expect:\n  - reference: {dir: nowhere}\n"));
  EXPECT_EQ(this->Run({missing.string()}), kExitBadInput);
  EXPECT_NE(err_.str().find("missing.yaml:16:22: expect[0].reference.dir: expected a run's output folder"),
            std::string::npos)
      << err_.str();
  EXPECT_EQ(this->Run({Write("s2.yaml", Scripted(0.3)).string(), "--compare-to", (dir_ / "nowhere").string()}),
            kExitBadInput);
}

TEST_F(RegressTest, JunitHasOneTestcasePerCriterionWithTheFailure) {
  const auto file = Write("j.yaml", Scripted(0.3, R"(expect:
  - {robot: b, distance: {max: 0.01}}
  - {robot: a, position: [9.0, 9.0], within: 0.1}
)"));
  ASSERT_EQ(this->Run({file.string(), "--quiet", "--out", (dir_ / "o").string(), "--junit",
                       (dir_ / "r" / "j.xml").string()}),
            kExitExpectFailed);
  const std::string xml = Read(dir_ / "r" / "j.xml");
  EXPECT_NE(xml.find("<testsuite name=\"scripted\" tests=\"2\" failures=\"1\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<property name=\"measured\" value=\""), std::string::npos);
  EXPECT_NE(xml.find("<failure message=\"expected a ends within "), std::string::npos)
      << xml;
  EXPECT_EQ(xml.find("<failure", xml.find("<failure") + 1), std::string::npos);  // one failure only
  EXPECT_EQ(XmlEscape("a<b & \"c\"\x01"), "a&lt;b &amp; &quot;c&quot;");
  // Bad input writes no report.
  EXPECT_EQ(this->Run({Write("bad.yaml", "world: 3\n").string(), "--junit", (dir_ / "bad.xml").string()}),
            kExitBadInput);
  EXPECT_FALSE(fs::exists(dir_ / "bad.xml"));
}

}  // namespace
}  // namespace coalesce::cli
