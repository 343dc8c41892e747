// The run loop's phase timers (summary.json `timing.phases`) and `coalesce
// bench scenarios`: which files it runs, what it prints, and that it leaves
// no output behind. (The live coalition criterion is run_test's.)
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>

#include "sim/yaml_file.h"
#include "tests/cli/cli_test.h"
#include "tools/cli/app.h"

namespace coalesce::cli {
namespace {

// The run library under test (behaviors/live).
using sim::Document;
using sim::Node;

namespace fs = std::filesystem;

// A navigate task arrives at 0.5 s; `optimal` gives it to robot a (ties go
// to the first choice), which drives 2 m east to the goal.
constexpr const char* kLiveNav = R"(name: live_nav
seed: 3
duration: 6
world: {arena: {width: 4, height: 3}}
resource_space:
  gps: {rarity: 1}
robot_types:
  bot: {devices: [{kind: gps, rate: 10}]}
robots:
  - {id: a, type: bot, pose: [1.0, 1.0, 0.0]}
  - {id: b, type: bot, pose: [1.0, 2.0, 0.0]}
tasks:
  - {id: go, type: navigate, arrives: 0.5, value: 1, goal: [3.0, 1.0], radius: 0.3, needs: [{kind: gps}]}
allocation: {method: optimal}
render: {width: 160, height: 120}
expect:
  - {task: go, outcome: succeeded}
  - {task: go, robots: COALITION}
)";

// WriteLiveNav writes kLiveNav with its expected coalition filled in.
class BenchScenariosTest : public CliTest {
 protected:
  fs::path WriteLiveNav(const fs::path& name, const std::string& coalition) {
    std::string text = kLiveNav;
    text.replace(text.find("COALITION"), 9, coalition);
    return Write(name, text);
  }
};

TEST_F(BenchScenariosTest, SummaryTimingHasEveryPhaseWithinTheLoopsWallTime) {
  const fs::path file = WriteLiveNav("live_nav.yaml", "[a]");
  ASSERT_EQ(Main({"run", file.string(), "--out", (dir_ / "out").string(), "--quiet"}), kExitOk) << err_.str();
  const std::unique_ptr<Document> doc = Document::Load((dir_ / "out" / "summary.json").string());
  const Node timing = doc->Root().Get("timing");
  const double wall = timing.Get("wall_seconds").Number();
  const Node phases = timing.Get("phases");
  double sum = 0;
  for (const char* phase : {"allocation", "sensing", "physics", "behaviors", "recording", "other"}) {
    const double v = phases.Get(phase).Number();
    EXPECT_GE(v, 0.0) << phase;
    sum += v;
  }
  // The laps cover the loop from its first contact query to its last step,
  // a part of what wall_seconds spans (it starts a little earlier).
  EXPECT_GT(phases.Get("physics").Number(), 0.0);
  EXPECT_GT(phases.Get("allocation").Number(), 0.0);
  EXPECT_LE(sum, wall * 1.0001 + 1e-6);
  EXPECT_GE(sum, 0.5 * wall);
}

TEST_F(BenchScenariosTest, RunsThePhysicsFilesOfTheFolderAndLeavesNothingBehind) {
  WriteLiveNav("papers/b_live.yaml", "[a]");
  WriteLiveNav("papers/a_wrong.yaml", "[b]");
  // An allocation-only problem file: no world, so not a physics scenario.
  Write("papers/c_problem.yaml",
        "resource_space: {gps: {rarity: 1}}\nrobots: [{id: a, devices: [{kind: gps}]}]\n"
        "tasks: [{id: go, needs: [{kind: gps}]}]\n");
  const fs::path scratch = fs::temp_directory_path() / ("coalesce-bench-scenarios-" + std::to_string(getpid()));
  EXPECT_EQ(Main({"bench", "scenarios", "--dir", (dir_ / "papers").string()}), kExitExpectFailed) << err_.str();
  const std::string table = out_.str();
  const size_t a = table.find("a_wrong"), b = table.find("b_live");
  ASSERT_NE(a, std::string::npos) << table;
  ASSERT_NE(b, std::string::npos) << table;
  EXPECT_LT(a, b);  // sorted by name
  EXPECT_EQ(table.find("c_problem"), std::string::npos) << table;
  EXPECT_NE(table.find("FAIL"), std::string::npos) << table;
  EXPECT_NE(table.find("all (2)"), std::string::npos) << table;
  // The row of b_live: simulated 6.00 s, and it passed.
  const std::string row = table.substr(b, table.find('\n', b) - b);
  EXPECT_NE(row.find(" 6.00 "), std::string::npos) << row;
  EXPECT_NE(row.find("pass"), std::string::npos) << row;
  EXPECT_FALSE(fs::exists(scratch));
  // Nothing was written beside the scenarios either.
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "papers")) entries += e.is_directory() ? 100 : 1;
  EXPECT_EQ(entries, 3);

  // Explicit files, bad files and flags.
  EXPECT_EQ(Main({"bench", "scenarios", (dir_ / "papers" / "b_live.yaml").string()}), kExitOk) << err_.str();
  EXPECT_EQ(out_.str().find("a_wrong"), std::string::npos);
  EXPECT_EQ(Main({"bench", "scenarios", (dir_ / "missing.yaml").string()}), kExitBadInput);
  EXPECT_EQ(Main({"bench", "scenarios", "--frobnicate"}), kExitBadInput);
  EXPECT_EQ(Main({"bench", "scenarios", "--help"}), kExitOk);
  EXPECT_NE(out_.str().find("usage: coalesce bench scenarios"), std::string::npos);
}

}  // namespace
}  // namespace coalesce::cli
