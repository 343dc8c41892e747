// Faults through `coalesce run`: injection is physical (a stopped drive
// gives no force whatever it is commanded; a killed device goes silent), and
// a fault scenario's outputs carry the events and the tally.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "behaviors/live/scenario_file.h"
#include "tests/cli/bad_files.h"
#include "tests/cli/cli_test.h"
#include "tools/cli/app.h"

namespace coalesce::cli {
namespace {

// The run library under test (behaviors/live).
using live::LoadScenario;
using live::Scenario;

namespace fs = std::filesystem;

using FaultsRunTest = CliTest;

// Robot a is scripted east at 0.3 m/s for the whole run; its drive dies at
// t = 1 s. Robot b's laser dies at t = 0.5 s.
std::string ScenarioText(bool with_fault) {
  std::string s = R"(name: stop_east
seed: 2
duration: 3
world: {arena: {width: 6, height: 4}}
robot_types:
  bot:
    body: {shape: box, size: [0.45, 0.38], mass: 9, wheel_base: 0.33, max_wheel_speed: 0.7, max_force: 25}
    devices: [{kind: bumper}, {kind: laser, fov: 180, range: 3, beams: 16}]
robots:
  - {id: a, type: bot, pose: [1.0, 1.0, 0.0]}
  - {id: b, type: bot, pose: [1.0, 3.0, 0.0]}
script:
  - {robot: a, at: 0, left: 0.3, right: 0.3}
)";
  if (with_fault) {
    s += "faults:\n  - {at: 1, robot: a, stop: true}\n  - {at: 0.5, robot: b, device: \"laser#1\", kill: true}\n";
  }
  return s;
}

double FinalX(const fs::path& csv, const std::string& id) {
  std::istringstream in(ReadText(csv));
  std::string line;
  double x = -1;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string t, who, xs;
    std::getline(row, t, ',');
    std::getline(row, who, ',');
    std::getline(row, xs, ',');
    if (who == id) x = std::stod(xs);
  }
  return x;
}

TEST_F(FaultsRunTest, AStoppedDriveGivesNoForceWhateverItIsCommanded) {
  const fs::path healthy = Write("healthy.yaml", ScenarioText(false));
  const fs::path faulty = Write("faulty.yaml", ScenarioText(true));
  ASSERT_EQ(Run({healthy.string(), "--quiet", "--out", (dir_ / "h").string()}), 0) << err_.str();
  ASSERT_EQ(Run({faulty.string(), "--quiet", "--out", (dir_ / "f").string()}), 0) << err_.str();
  // Healthy: about 0.3 m/s for 3 s. Stopped at 1 s: about 0.3 m, and it
  // stays (it coasts only briefly against ground friction).
  EXPECT_NEAR(FinalX(dir_ / "h/trajectories.csv", "a"), 1.9, 0.05);
  EXPECT_NEAR(FinalX(dir_ / "f/trajectories.csv", "a"), 1.3, 0.05);
  const std::string events = ReadText(dir_ / "f/events.jsonl");
  EXPECT_NE(events.find("\"type\":\"fault_injected\",\"robot\":\"a\",\"fault\":\"stop\""),
            std::string::npos)
      << events;
  EXPECT_NE(events.find("\"type\":\"fault_injected\",\"robot\":\"b\",\"fault\":\"kill\",\"device\":\"laser\""),
            std::string::npos)
      << events;
}

TEST_F(FaultsRunTest, AFaultScenarioWritesDetectionRepairAndTheTally) {
  const std::string file = std::string(COALESCE_SOURCE_DIR) + "/scenarios/fault_navigate.yaml";
  ASSERT_EQ(Run({file, "--quiet", "--out", (dir_ / "o").string()}), 0) << out_.str() << err_.str();
  const std::string events = ReadText(dir_ / "o/events.jsonl");
  for (const char* type : {"fault_injected", "fault_detected", "task_repaired", "task_succeeded"}) {
    EXPECT_NE(events.find(std::string("\"type\":\"") + type + "\""), std::string::npos) << type;
  }
  const std::string summary = ReadText(dir_ / "o/summary.json");
  EXPECT_NE(summary.find("\"completed_despite_faults\": 1"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"faults_detected\": 1"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"repairs\": 1"), std::string::npos) << summary;
}

TEST_F(FaultsRunTest, AFaultScenarioIsReproducibleBitForBit) {
  const std::string file = std::string(COALESCE_SOURCE_DIR) + "/scenarios/fault_box_push.yaml";
  ASSERT_EQ(Run({file, "--quiet", "--out", (dir_ / "a").string()}), 0) << out_.str();
  ASSERT_EQ(Run({file, "--quiet", "--out", (dir_ / "b").string()}), 0) << out_.str();
  EXPECT_EQ(ReadText(dir_ / "a/trajectories.csv"), ReadText(dir_ / "b/trajectories.csv"));
  EXPECT_EQ(ReadText(dir_ / "a/events.jsonl"), ReadText(dir_ / "b/events.jsonl"));
  const std::string summary = ReadText(dir_ / "a/summary.json");
  const size_t dropped = summary.find("\"failed_members\": [");
  ASSERT_NE(dropped, std::string::npos) << summary;
  const std::string list = summary.substr(dropped, summary.find(']', dropped) - dropped);
  EXPECT_NE(list.find("\"p1\""), std::string::npos) << list;
  EXPECT_EQ(list.find("\"p2\""), std::string::npos) << list;
}

TEST_F(FaultsRunTest, FaultScenariosLoadWithTheirFaultsResolved) {
  const Scenario s =
      LoadScenario(std::string(COALESCE_SOURCE_DIR) + "/scenarios/fault_sentry.yaml");
  ASSERT_EQ(s.faults.size(), 1u);
  EXPECT_TRUE(s.has_faults);
  EXPECT_FALSE(s.faults[0].stop);
  EXPECT_EQ(s.faults[0].device, "laser");
  EXPECT_EQ(s.world.robots[s.faults[0].robot].id, "s1");
  EXPECT_DOUBLE_EQ(s.faults[0].at, 1.5);
}

}  // namespace
}  // namespace coalesce::cli
