// `coalesce run --method M --param k=v`: the method and its parameters from
// the command line, checked against the registry and each ParamSpec.
#include "behaviors/live/method_params.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "tests/cli/cli_test.h"

namespace coalesce::cli {
namespace {

// The run library under test (behaviors/live).
using live::CheckParam;
using live::ParseParamScalar;
using live::SetParamPath;

using allocation::Tree;

const allocation::MethodInfo& Method(const std::string& name) {
  return *allocation::Registry::Global().Find(name);
}

TEST(MethodParamsTest, ChecksNameTypeAndRangeOfEachParameter) {
  EXPECT_FALSE(CheckParam(Method("vig-adams"), "k", Tree::Number(3)));
  EXPECT_FALSE(CheckParam(Method("vig-adams"), "ftc.lambda", Tree::Number(1)));
  EXPECT_FALSE(CheckParam(Method("vig-adams"), "ftc.size_function", Tree::String("decreasing")));
  EXPECT_FALSE(CheckParam(Method("optimal"), "max_coalition_size", Tree::Number(0)));
  // (0, 1]: the open end is out.
  EXPECT_TRUE(CheckParam(Method("vig-adams"), "ftc.lambda", Tree::Number(0)));
  EXPECT_TRUE(CheckParam(Method("vig-adams"), "k", Tree::Number(65)));
  EXPECT_TRUE(CheckParam(Method("vig-adams"), "k", Tree::Number(2.5)));
  EXPECT_TRUE(CheckParam(Method("vig-adams"), "k", Tree::String("three")));
  EXPECT_TRUE(CheckParam(Method("vig-adams"), "ftc.size_function", Tree::String("up")));
  EXPECT_TRUE(CheckParam(Method("leader-follower"), "monitoring_distance", Tree::Number(0)));
  const auto unknown = CheckParam(Method("leader-follower"), "kk", Tree::Number(1));
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->expected, "a parameter of leader-follower (monitoring_distance, trace_coalitions, widen)");
}

TEST(MethodParamsTest, ScalarsReadAsInAFileAndDottedKeysNest) {
  EXPECT_EQ(ParseParamScalar("1e-3", "p").kind(), Tree::Kind::kNumber);
  EXPECT_EQ(ParseParamScalar("true", "p").kind(), Tree::Kind::kBool);
  EXPECT_EQ(ParseParamScalar("decreasing", "p").AsString(), "decreasing");
  Tree params;
  SetParamPath(params, "k", Tree::Number(3));
  SetParamPath(params, "ftc.lambda", Tree::Number(0.25));
  SetParamPath(params, "ftc.w_balance", Tree::Number(0.75));
  SetParamPath(params, "k", Tree::Number(4));
  EXPECT_EQ(params.At("k").AsNumber(), 4);
  EXPECT_EQ(params.At("ftc").At("lambda").AsNumber(), 0.25);
  EXPECT_EQ(params.At("ftc").At("w_balance").AsNumber(), 0.75);
}

class RunMethodFlagTest : public CliTest {};

TEST_F(RunMethodFlagTest, MethodFlagRunsThatMethodAndBadValuesExitTwoWritingNothing) {
  const std::string scenario = "scenarios/box_push_live.yaml";
  const std::string out = (dir_ / "out").string();
  EXPECT_EQ(Run({scenario, "--quiet", "--no-video", "--out", out, "--method", "nope"}), kExitBadInput);
  EXPECT_NE(err_.str().find("--method: expected one of {exhaustive-15"), std::string::npos) << err_.str();
  EXPECT_EQ(Run({scenario, "--quiet", "--no-video", "--out", out, "--param", "k=0"}), kExitBadInput);
  EXPECT_NE(err_.str().find("--param k: expected a integer in [1, 64], got 0"), std::string::npos)
      << err_.str();
  EXPECT_EQ(Run({scenario, "--quiet", "--no-video", "--out", out, "--method", "leader-follower",
                 "--param", "k=2"}),
            kExitBadInput);
  EXPECT_FALSE(std::filesystem::exists(out));

  ASSERT_NE(Run({scenario, "--quiet", "--no-video", "--out", out, "--method", "leader-follower",
                 "--param", "monitoring_distance=5"}),
            kExitBadInput)
      << err_.str();
  std::ifstream in(out + "/summary.json");
  std::stringstream summary;
  summary << in.rdbuf();
  EXPECT_NE(summary.str().find("\"method\": \"leader-follower\""), std::string::npos);
}

}  // namespace
}  // namespace coalesce::cli
