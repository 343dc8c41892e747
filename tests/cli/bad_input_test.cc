// The bad-input contract end to end (issue 13): every bad file is exit 2
// with file:line:col and its exact message, through the command a user
// runs, with nothing written; echoed values are shortened; a file cut short
// is reported where it ends; alias expansion is bounded.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "behaviors/live/problem_loader.h"
#include "behaviors/live/scenario_file.h"
#include "sim/world_file.h"
#include "sim/yaml_file.h"
#include "tests/cli/bad_files.h"
#include "tests/cli/cli_test.h"
#include "tools/cli/app.h"

namespace coalesce::cli {
namespace {

// The run library under test (behaviors/live).
using live::ParseScenario;
using sim::Document;

namespace fs = std::filesystem;

class BadInputTest : public CliTest {
 protected:
  // `coalesce run FILE` on a committed bad file: exit 2, its exact message,
  // no output folder and nothing on stdout.
  void ExpectRunRejects(const fs::path& file) {
    SCOPED_TRACE(file.string());
    fs::path expected_file = file;
    expected_file.replace_extension(".expected");
    const fs::path out = dir_ / "out";
    EXPECT_EQ(Run({file.string(), "--duration", "2", "--quiet", "--no-video", "--out",
                   out.string()}),
              kExitBadInput);
    std::string err = err_.str();
    const std::string strip = file.parent_path().parent_path().string() + "/";
    if (err.rfind(strip, 0) == 0) err = err.substr(strip.size());
    EXPECT_EQ(TrimEnd(err), TrimEnd(ReadText(expected_file)));
    EXPECT_EQ(out_.str(), "");
    EXPECT_FALSE(fs::exists(out));
  }
};

// Each of these was accepted, crashed or failed at run time (exit 3) before
// it was checked at load.
TEST_F(BadInputTest, RunRejectsEveryBadScenarioAtLoadAndWritesNothing) {
  const fs::path dir = fs::path(COALESCE_SOURCE_DIR) / "tests/cli/bad_scenarios";
  int n = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    // The run says which keys a scenario takes, a wider list than the
    // scenario loader's own message for an unknown top-level key.
    if (entry.path().filename() == "unknown_top_key.yaml") continue;
    ExpectRunRejects(entry.path());
    ++n;
  }
  EXPECT_GE(n, 30);
}

TEST_F(BadInputTest, RunRejectsWorldsOutsideTheEnginesRangeAtLoad) {
  // Box2D aborted (b2IsValid) on the first three; the masses, forces and
  // wheel speeds made every pose NaN; the time step ran zero steps; the
  // device attributes failed when the run built its sensors.
  const fs::path dir = fs::path(COALESCE_SOURCE_DIR) / "tests/cli/bad_worlds";
  for (const char* name :
       {"huge_pose_angle", "huge_arena", "huge_polygon_vertex", "huge_object_mass",
        "huge_robot_mass", "huge_max_force", "huge_max_wheel_speed", "tiny_time_step",
        "laser_beams_out_of_range", "fov_out_of_range", "alias_bomb", "camera_model_unknown",
        "model_on_laser"}) {
    ExpectRunRejects(dir / (std::string(name) + ".yaml"));
  }
}

TEST_F(BadInputTest, AllocateRejectsBadParametersWithTheirPosition) {
  // nan_cost_unused ended in std::terminate.
  const fs::path dir = fs::path(COALESCE_SOURCE_DIR) / "tests/cli/bad_problems";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"nan_cost_unused.yaml",
       "10:25: allocation.params.cost_unused: expected a finite number, got the number nan"},
  };
  for (const auto& [name, message] : cases) {
    const fs::path file = dir / name;
    EXPECT_EQ(Main({"allocate", file.string()}), kExitBadInput);
    EXPECT_EQ(err_.str(), file.string() + ":" + message + "\n");
    EXPECT_EQ(out_.str(), "");
  }
}

TEST_F(BadInputTest, EchoedValuesAreShortened) {
  // A 1 MB string was echoed whole: a 1 MB line.
  const std::string long_id(1 << 20, 'x');
  const fs::path file =
      Write("long.yaml", "robot_types: {bot: {}}\nrobots:\n  - {id: r1, type: " + long_id +
                             ", pose: [1, 1]}\n");
  EXPECT_EQ(Run({file.string(), "--quiet", "--no-video", "--out", (dir_ / "out").string()}),
            kExitBadInput);
  EXPECT_EQ(err_.str(), file.string() +
                            ":3:20: robots[0].type: expected a robot type defined in robot_types "
                            "(bot), got \"" +
                            std::string(119, 'x') + "... (1048578 characters)\n");
  // A string node itself, as a wrong type.
  const fs::path wrong = Write("wrong.yaml", "robot_types: {bot: {}}\nrobots: [{id: r1, type: bot, pose: [1, 1]}]\nduration: " + long_id + "\n");
  EXPECT_EQ(Run({wrong.string(), "--quiet", "--no-video", "--out", (dir_ / "out").string()}),
            kExitBadInput);
  EXPECT_EQ(err_.str(), wrong.string() + ":3:11: duration: expected a number, got the string \"" +
                            std::string(120, 'x') + "...\" (1048576 characters)\n");
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST(BadInputLoadTest, AFileCutShortIsReportedWhereItEnds) {
  // Reported at 1:1, the start of the whole file, before.
  try {
    ParseScenario("name: cut\nrobots:\n  - {id: r1, type: bot, pose: [1,", "cut.yaml");
    ADD_FAILURE() << "a truncated file loaded";
  } catch (const LoadError& e) {
    EXPECT_GT(e.mark().line, 1) << e.what();
  }
  // An empty document is wrong as a whole: at its start, not 0:0.
  try {
    ParseScenario("# only a comment\n", "empty.yaml");
    ADD_FAILURE() << "an empty file loaded";
  } catch (const LoadError& e) {
    EXPECT_EQ(std::string(e.what()), "empty.yaml:1:1: (top): expected a scenario map, got nothing");
  }
}

TEST(BadInputLoadTest, AliasExpansionIsBounded) {
  // Anchors nested 6 deep, 10 wide: a million nodes from 300 bytes. The
  // loader walked every one (it hung at 8 and 9 levels). a4 alone expands
  // to 111,111 nodes.
  std::string text = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 6; ++i) {
    const std::string prev = "*a" + std::to_string(i - 1);
    text += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int j = 0; j < 10; ++j) text += (j ? ", " : "") + prev;
    text += "]\n";
  }
  try {
    Document::Parse(text, "bomb.yaml");
    ADD_FAILURE() << "an alias bomb loaded";
  } catch (const LoadError& e) {
    EXPECT_EQ(std::string(e.what()),
              "bomb.yaml:5:5: a4: expected a document of at most 100000 nodes with aliases "
              "expanded, got more (aliases nested too deep)");
  }
  // Aliases within the bound still work.
  const auto doc = Document::Parse("a: &a [1, 2]\nb: *a\n", "ok.yaml");
  EXPECT_EQ(doc->Root().Get("b").Numbers(2)[1], 2);
}

}  // namespace
}  // namespace coalesce::cli
