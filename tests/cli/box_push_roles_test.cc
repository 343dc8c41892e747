// Roles reach behaviors by role: a leader-follower coalition (Chen et al.
// name a leader, not push slots) pushes the crate like a slotted one. Run on
// seeds 1-10 of scenarios/box_push_leader_follower.yaml, each judged by the
// crate's measured displacement.
#include <gtest/gtest.h>

#include <string>

#include "tests/cli/cli_test.h"

namespace coalesce::cli {
namespace {

using BoxPushRolesTest = CliTest;

TEST_F(BoxPushRolesTest, LeaderFollowerCoalitionMovesTheCrateOnSeedsOneToTen) {
  const std::string file = std::string(COALESCE_SOURCE_DIR) + "/scenarios/box_push_leader_follower.yaml";
  for (int seed = 1; seed <= 10; ++seed) {
    const std::string out = (dir_ / ("s" + std::to_string(seed))).string();
    // Exit 0: every expectation held, among them crate1's displacement >= 1 m.
    EXPECT_EQ(Run({file, "--seed", std::to_string(seed), "--quiet", "--no-video", "--out", out}), 0)
        << "seed " << seed << ": " << out_.str() << err_.str();
    const std::string summary = ReadText(dir_ / ("s" + std::to_string(seed)) / "summary.json");
    EXPECT_NE(summary.find("\"criterion\": \"crate1 displacement >= 1 m\""), std::string::npos)
        << summary;
  }
}

}  // namespace
}  // namespace coalesce::cli
