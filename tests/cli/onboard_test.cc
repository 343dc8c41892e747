// Onboard images on request (render.onboard, `coalesce run --onboard`):
// what a robot's camera sees is written into the run's output folder, and a
// red box to the robot's left shows red at the image column of its bearing.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "sim/image.h"
#include "tests/cli/bad_files.h"
#include "tests/cli/cli_test.h"

namespace coalesce::cli {
namespace {

namespace fs = std::filesystem;

using OnboardTest = CliTest;

// r1 at (1, 3) heading east, its camera 60 deg wide and 160 px at the body
// centre; a red 0.4 m box at (3, 3.5): 2 m ahead, 0.5 m to the left.
constexpr const char* kScenario = R"(name: onboard
duration: 0.5
world:
  arena: {width: 6, height: 6}
  objects:
    - {id: crate, kind: box, shape: box, size: [0.4, 0.4], pose: [3, 3.5, 0], mass: 2, color: red}
robot_types:
  scout:
    color: [0, 114, 178]
    devices: [{kind: camera, fov: 60, range: 5, resolution_x: 160}]
  blind:
    devices: [{kind: bumper}]
robots:
  - {id: r1, type: scout, pose: [1, 3, 0]}
  - {id: r2, type: blind, pose: [1, 1, 0]}
render: {onboard: {robots: [r1], every: 0.25}}
)";

bool Reddish(sim::Color c) { return c.r > 2 * c.g + 20 && c.r > 2 * c.b + 20; }

// The mean column of the red pixels of the middle row, -1 when none.
double RedColumn(const sim::Image& image) {
  double sum = 0;
  int n = 0;
  for (int x = 0; x < image.width; ++x) {
    if (Reddish(image.At(x, image.height / 2))) sum += x + 0.5, ++n;
  }
  return n > 0 ? sum / n : -1;
}

TEST_F(OnboardTest, TheScenarioAsksAndTheRedBoxIsRedAtTheColumnOfItsBearing) {
  const fs::path scenario = Write("s.yaml", kScenario);
  const fs::path out = dir_ / "out";
  ASSERT_EQ(Run({scenario.string(), "--out", out.string(), "--quiet"}), kExitOk) << err_.str();
  // The first instant, every 0.25 s, the last.
  for (const char* f : {"t0000.00.png", "t0000.25.png", "t0000.50.png"}) {
    EXPECT_TRUE(fs::exists(out / "onboard/r1.camera" / f)) << f;
  }
  const sim::Image image = sim::ReadPng((out / "onboard/r1.camera/t0000.00.png").string());
  ASSERT_EQ(image.width, 160);
  ASSERT_EQ(image.height, 120);
  // Column = w/2 - f tan(bearing), f = (w/2) / tan(fov/2).
  const double expected = 80 - 80 / std::tan(M_PI / 6) * (0.5 / 2.0);
  EXPECT_NEAR(RedColumn(image), expected, 3.0);
  EXPECT_FALSE(Reddish(image.At(80, image.height / 2))) << "the centre is the floor and sky";
  const std::string summary = ReadText(out / "summary.json");
  EXPECT_NE(summary.find("\"onboard/r1.camera/t0000.25.png\""), std::string::npos) << summary;
}

TEST_F(OnboardTest, TheFlagReplacesTheScenariosListAndNamesTheRobotsWithACamera) {
  std::string text = kScenario;
  text.replace(text.find("render:"), std::string::npos, "");
  const fs::path scenario = Write("s.yaml", text);
  const fs::path out = dir_ / "out";
  ASSERT_EQ(Run({scenario.string(), "--out", out.string(), "--quiet"}), kExitOk) << err_.str();
  EXPECT_FALSE(fs::exists(out / "onboard"));  // nothing asked, nothing written
  ASSERT_EQ(Run({scenario.string(), "--out", out.string(), "--quiet", "--onboard", "r1"}), kExitOk)
      << err_.str();
  EXPECT_TRUE(fs::exists(out / "onboard/r1.camera/t0000.00.png"));
  EXPECT_EQ(Run({scenario.string(), "--out", out.string(), "--quiet", "--onboard", "r2"}), kExitBadInput);
  EXPECT_EQ(err_.str(), "coalesce run: --onboard: expected the id of a robot with a camera (r1), got \"r2\"\n");
}

TEST_F(OnboardTest, AScenarioNamingARobotWithoutACameraIsBadInputAtItsId) {
  std::string text = kScenario;
  text.replace(text.find("robots: [r1]"), 12, "robots: [r2]");
  const fs::path scenario = Write("s.yaml", text);
  EXPECT_EQ(Run({scenario.string(), "--out", (dir_ / "out").string(), "--quiet"}), kExitBadInput);
  EXPECT_EQ(err_.str(), scenario.string() +
                            ":16:29: render.onboard.robots[0]: expected a robot with a camera device, "
                            "got the string \"r2\"\n");
}

}  // namespace
}  // namespace coalesce::cli
