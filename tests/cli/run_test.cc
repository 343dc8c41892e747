// `coalesce run` end to end through the library entry point: the outputs a
// user gets, what they show, bit-for-bit reproducibility, exit codes, and
// that bad input leaves nothing behind.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "behaviors/live/overlay.h"
#include "behaviors/live/problem_loader.h"
#include "behaviors/live/scenario_file.h"
#include "behaviors/live/task_roles_check.h"
#include "sim/image.h"
#include "sim/render.h"
#include "tests/cli/bad_files.h"
#include "tests/cli/cli_test.h"
#include "tools/cli/app.h"

namespace coalesce::cli {
namespace {

// The run library under test (behaviors/live).
using live::LoadScenario;
using live::MakeRenderOptions;
using live::ParseProblemText;
using live::ParseScenario;
using live::Scenario;

namespace fs = std::filesystem;

using RunTest = CliTest;

// One scripted robot drives east at 0.3 m/s for 2 s, then stops; a
// wanderer with a laser roams. Inline world, no world file.
constexpr const char* kScenario = R"(name: drive_east
seed: 11
duration: 3
world:
  arena: {width: 6, height: 4}
  objects:
    - {id: box1, kind: box, shape: box, size: [0.4, 0.4], pose: [4.5, 3.0, 0], mass: 2, color: yellow}
robot_types:
  bot:
    body: {shape: box, size: [0.45, 0.38], mass: 9, wheel_base: 0.33, max_wheel_speed: 0.7, max_force: 25}
    color: red
    devices: [{kind: bumper}, {kind: laser, fov: 180, range: 3, beams: 16}, {kind: fiducial, fov: 180, range: 4}]
robots:
  - {id: a, type: bot, pose: [1.0, 1.0, 0.0]}
  - {id: b, type: bot, pose: [3.0, 2.5, 1.0]}
controllers: {default: {behavior: wander, speed: 0.3}}
script:
  - {robot: a, at: 0, left: 0.3, right: 0.3}
  - {robot: a, at: 2, left: 0, right: 0}
render: {width: 320, height: 240, snapshot_every: 1}
expect:
  - {robot: a, position: [1.6, 1.0], within: 0.1}
  - {robot: a, distance: {min: 0.55, max: 0.65}}
  - {object: box1, displacement: {max: 0.01}}
)";

TEST_F(RunTest, WritesEveryOutputAndTheSnapshotShowsTheRobotWhereItIs) {
  const fs::path scenario = Write("s.yaml", kScenario);
  const fs::path out = dir_ / "out";
  ASSERT_EQ(Run({scenario.string(), "--out", out.string(), "--quiet"}), kExitOk) << err_.str();
  for (const char* f : {"summary.json", "events.jsonl", "trajectories.csv"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  // Snapshots at 0, 1, 2 and 3 s.
  for (const char* f : {"t0000.00.png", "t0001.00.png", "t0002.00.png", "t0003.00.png"}) {
    EXPECT_TRUE(fs::exists(out / "snapshots" / f)) << f;
  }
  EXPECT_FALSE(fs::exists(out / "video.mp4"));
  const std::string summary = ReadText(out / "summary.json");
  EXPECT_NE(summary.find("\"seed\": 11"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"passed\": true"), std::string::npos) << summary;
  EXPECT_EQ(ReadText(out / "trajectories.csv").rfind("t,id,x,y,theta\n", 0), 0u);

  // The last snapshot has robot a, red, where the script left it (1.6, 1.0),
  // and the floor where it started.
  // The renderer the run drew with (its legend panel shifts the arena).
  sim::Renderer renderer(MakeRenderOptions(LoadScenario(scenario.string())));
  sim::ArenaDef arena;
  arena.width = 6;
  arena.height = 4;
  const sim::Image image = sim::ReadPng((out / "snapshots/t0003.00.png").string());
  ASSERT_EQ(image.width, 320);
  // Sample beside the heading mark (which runs along the robot's axis).
  const sim::Vec2 at = renderer.WorldToPixel(arena, {1.6 - 0.12, 1.0 + 0.12});
  const sim::Color robot = image.At(static_cast<int>(at.x), static_cast<int>(at.y));
  EXPECT_GT(robot.r, 150);
  EXPECT_LT(robot.g, 100);
  EXPECT_LT(robot.b, 100);
  const sim::Vec2 start = renderer.WorldToPixel(arena, {1.0 - 0.12, 1.0 + 0.12});
  const sim::Color floor = image.At(static_cast<int>(start.x), static_cast<int>(start.y));
  EXPECT_FALSE(floor.r > 150 && floor.g < 100 && floor.b < 100) << "robot still drawn at its start";
}

TEST_F(RunTest, SameSeedSameBitsDifferentSeedDifferentWalk) {
  const fs::path scenario = Write("s.yaml", kScenario);
  ASSERT_EQ(Run({scenario.string(), "--out", (dir_ / "a").string(), "--quiet"}), kExitOk);
  ASSERT_EQ(Run({scenario.string(), "--out", (dir_ / "b").string(), "--quiet"}), kExitOk);
  ASSERT_EQ(Run({scenario.string(), "--out", (dir_ / "c").string(), "--quiet", "--seed", "12"}),
            kExitOk);
  EXPECT_EQ(ReadText(dir_ / "a/trajectories.csv"), ReadText(dir_ / "b/trajectories.csv"));
  EXPECT_EQ(ReadText(dir_ / "a/events.jsonl"), ReadText(dir_ / "b/events.jsonl"));
  EXPECT_NE(ReadText(dir_ / "a/trajectories.csv"), ReadText(dir_ / "c/trajectories.csv"));
  EXPECT_NE(ReadText(dir_ / "c/summary.json").find("\"seed\": 12"), std::string::npos);
}

TEST_F(RunTest, FailedExpectationExitsOneAndStillWritesTheRecord) {
  std::string text = kScenario;
  text.replace(text.find("within: 0.1"), 11, "within: 0.01");
  text.replace(text.find("[1.6, 1.0]"), 10, "[2.6, 1.0]");
  const fs::path scenario = Write("s.yaml", text);
  const fs::path out = dir_ / "out";
  EXPECT_EQ(Run({scenario.string(), "--out", out.string()}), kExitExpectFailed);
  EXPECT_NE(out_.str().find("FAIL a ends within"), std::string::npos) << out_.str();
  EXPECT_NE(ReadText(out / "summary.json").find("\"passed\": false"), std::string::npos);
}

// Issue 9: a task whose own needs a robot type fills while it can play none
// of the task's roles is said at load, with its position, on stderr and in
// summary.json `warnings`; the run still goes on.
TEST_F(RunTest, NeedsARobotTypeFillsWithoutPlayingARoleAreAWarning) {
  const fs::path scenario = Write("w.yaml", R"(world: {arena: {width: 8, height: 6}, objects: [{id: crate, shape: box, size: [0.6, 0.6], mass: 3, pose: [4, 3]}]}
robot_types:
  seeing: {body: {shape: box, size: [0.4, 0.3], mass: 8, wheel_base: 0.3, max_wheel_speed: 0.5, max_force: 20}, devices: [{kind: bumper}, {kind: fiducial}, {kind: gps}]}
  blind: {body: {shape: box, size: [0.4, 0.3], mass: 8, wheel_base: 0.3, max_wheel_speed: 0.5, max_force: 20}, devices: [{kind: bumper}, {kind: gps}]}
robots: [{id: a, type: seeing, pose: [2, 2.5]}, {id: b, type: blind, pose: [2, 3.5]}]
resource_space: {bumper: {rarity: 1}}
tasks:
  - {id: push, type: box_push, value: 10, target: crate, needs: [{kind: bumper}]}
)");
  const fs::path out = dir_ / "out";
  EXPECT_EQ(Run({scenario.string(), "--duration", "0.5", "--quiet", "--no-video", "--out", out.string()}), 0)
      << err_.str();
  const std::string warning = scenario.string() +
                              ":8:5: tasks[0]: robot type blind fills the task's needs but can play none of "
                              "box_push's roles (behaviors/task_roles.h); a coalition with it is refused";
  EXPECT_NE(ReadText(out / "summary.json").find(warning), std::string::npos) << ReadText(out / "summary.json");
  EXPECT_NE(err_.str().find("warning: " + warning), std::string::npos) << err_.str();
}

TEST_F(RunTest, BadInputExitsTwoWithPositionAndLeavesNoOutputFolder) {
  std::string text = kScenario;
  text.replace(text.find("mass: 9"), 7, "mass: -9");
  const fs::path scenario = Write("bad.yaml", text);
  const fs::path out = dir_ / "out";
  EXPECT_EQ(Run({scenario.string(), "--out", out.string()}), kExitBadInput);
  EXPECT_NE(err_.str().find("bad.yaml:10:"), std::string::npos) << err_.str();
  EXPECT_NE(err_.str().find("robot_types.bot.body.mass: expected a positive number"),
            std::string::npos)
      << err_.str();
  EXPECT_FALSE(fs::exists(out));
  for (const auto& entry : fs::directory_iterator(dir_)) {
    EXPECT_EQ(entry.path().filename().string().find("out.partial"), std::string::npos);
  }
}

TEST_F(RunTest, FlagsAreCheckedAndDocumented) {
  EXPECT_EQ(Run({"--help"}), kExitOk);
  for (const char* flag : {"--out", "--seed", "--duration", "--snapshot-every", "--video", "--quiet",
                           "--realtime-factor"}) {
    EXPECT_NE(out_.str().find(flag), std::string::npos) << flag;
  }
  const fs::path scenario = Write("s.yaml", kScenario);
  EXPECT_EQ(Run({scenario.string(), "--duration", "-1"}), kExitBadInput);
  EXPECT_NE(err_.str().find("--duration: expected a number"), std::string::npos);
  EXPECT_EQ(Run({scenario.string(), "--frobnicate"}), kExitBadInput);
  EXPECT_EQ(Run({}), kExitBadInput);
}

TEST_F(RunTest, DurationOverrideAndRealtimePacing) {
  const fs::path scenario = Write("s.yaml", kScenario);
  const auto start = std::chrono::steady_clock::now();
  // 0.5 s simulated at 2x real time takes at least 0.25 s of wall time.
  ASSERT_EQ(Run({scenario.string(), "--out", (dir_ / "o").string(), "--quiet", "--duration", "0.5",
                 "--realtime-factor", "2"}),
            kExitExpectFailed);  // the script's end point is not reached in 0.5 s
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GE(wall, 0.24);
  EXPECT_NE(ReadText(dir_ / "o/summary.json").find("\"duration\": 0.5"), std::string::npos);
}

// A navigate task in the live loop: criteria on what the task manager
// measured (`measured:`) and on the coalition it formed (`robots:`).
constexpr const char* kLiveScenario = R"(name: live_go
seed: 2
duration: 12
world:
  arena: {width: 6, height: 4}
resource_space: {gps: {rarity: 1}}
robot_types:
  bot:
    body: {shape: circle, radius: 0.2, mass: 5, wheel_base: 0.3, max_wheel_speed: 0.5, max_force: 10}
    devices: [{kind: gps, rate: 10}, {kind: laser, fov: 270, range: 3, beams: 16, rate: 10}]
robots:
  - {id: a, type: bot, pose: [1, 1, 0]}
  - {id: b, type: bot, pose: [1, 3, 0]}
tasks:
  - {id: go, type: navigate, arrives: 0.5, value: 5, needs: [{kind: gps}], goal: [4, 1], deadline: 10}
allocation: {method: optimal}
expect:
  - {task: go, robots: [a]}
  - {task: go, outcome: succeeded}
  - {task: go, measured: {farthest_from_goal: {max: 0.3}}}
)";

TEST_F(RunTest, MeasuredAndLiveAllocationCriteria) {
  const fs::path scenario = Write("live.yaml", kLiveScenario);
  ASSERT_EQ(Run({scenario.string(), "--out", (dir_ / "ok").string()}), kExitOk)
      << out_.str() << err_.str();
  EXPECT_NE(out_.str().find("PASS live allocation: task go robots [a]"), std::string::npos)
      << out_.str();
  EXPECT_NE(out_.str().find("PASS task go farthest_from_goal <= 0.3"), std::string::npos)
      << out_.str();

  // A value the task manager did not measure, and a coalition it did not form.
  std::string text = kLiveScenario;
  text.replace(text.find("robots: [a]}"), 12, "robots: [b]}");
  text += "  - {task: go, measured: {delivered: {min: 1}}}\n";
  const fs::path bad = Write("bad.yaml", text);
  EXPECT_EQ(Run({bad.string(), "--out", (dir_ / "bad").string()}), kExitExpectFailed);
  EXPECT_NE(
      out_.str().find("FAIL live allocation: task go robots [b] (measured task go robots [a])"),
      std::string::npos)
      << out_.str();
  EXPECT_NE(out_.str().find("FAIL task go delivered >= 1 (measured not measured (succeeded))"),
            std::string::npos)
      << out_.str();

  // A coalition naming a robot the team lacks is bad input, found before the run.
  text = kLiveScenario;
  text.replace(text.find("robots: [a]}"), 12, "robots: [a, zz]}");
  const fs::path unknown = Write("unknown.yaml", text);
  EXPECT_EQ(Run({unknown.string(), "--out", (dir_ / "unknown").string()}), kExitBadInput);
  EXPECT_NE(err_.str().find(
                "expect[0].robots[1]: expected the id of a robot in robots, got the string \"zz\""),
            std::string::npos)
      << err_.str();
  EXPECT_FALSE(fs::exists(dir_ / "unknown"));
}

TEST(ScenarioLoaderTest, EveryBadScenarioFailsWithItsExpectedMessage) {
  // Parsed with their real paths, so `world:` includes resolve as for a user.
  ExpectEveryBadFileFails(fs::path(COALESCE_SOURCE_DIR) / "tests/cli/bad_scenarios", 15,
                          [](const std::string& text, const std::string& path) {
                            const Scenario s = ParseScenario(text, path);
                            // `coalesce run` reads a scenario's tasks with the problem loader,
                            // then checks the tasks' roles (LoadRunScenario).
                            if (!s.doc->Root().Find("tasks")) return;
                            live::ProblemFile problem = ParseProblemText(text, path);
                            live::AttachRoles(s.tasks, problem.problem, s.doc.get());
                          });
}

TEST(ScenarioLoaderTest, DemoScenarioLoads) {
  const Scenario s = LoadScenario(std::string(COALESCE_SOURCE_DIR) + "/scenarios/demo.yaml");
  EXPECT_EQ(s.name, "demo");
  EXPECT_EQ(s.world.robots.size(), 6u);
  EXPECT_EQ(s.controllers[0].behavior, "script");  // r1 is scripted despite the default
  EXPECT_EQ(s.controllers[3].behavior, "wander");
  EXPECT_EQ(s.expect.size(), 4u);
}

}  // namespace
}  // namespace coalesce::cli
