#include "sim/yaml_file.h"

#include <gtest/gtest.h>

namespace coalesce::sim {
namespace {

TEST(YamlReaderTest, ErrorNamesFileLineColumnPathAndBothSides) {
  auto doc = Document::Parse("robots:\n  - {id: r1, mass: -3}\n", "team.yaml");
  Node robot = doc->Root().Get("robots").Items()[0];
  try {
    robot.Get("mass").PositiveNumber();
    FAIL() << "a negative mass was accepted";
  } catch (const LoadError& e) {
    EXPECT_STREQ(e.what(), "team.yaml:2:20: robots[0].mass: expected a positive number, got the number -3");
  }
}

TEST(YamlReaderTest, UnknownKeyIsReportedAtTheKey) {
  auto doc = Document::Parse("seed: 3\nsede: 4\n", "s.yaml");
  try {
    doc->Root().CheckKeys({"seed"});
    FAIL();
  } catch (const LoadError& e) {
    EXPECT_EQ(e.mark().line, 2);
    EXPECT_EQ(e.mark().col, 1);
    EXPECT_EQ(e.path(), "sede");
    EXPECT_EQ(e.got(), "unknown key 'sede'");
  }
}

TEST(YamlReaderTest, NumbersAreNeverGuessed) {
  auto doc = Document::Parse("a: 3m\nb: .inf\nc: true\nd: '4'\ne: 2.5e1\n", "n.yaml");
  Node root = doc->Root();
  EXPECT_THROW(root.Get("a").Number(), LoadError);
  EXPECT_THROW(root.Get("b").Number(), LoadError);
  EXPECT_THROW(root.Get("c").Number(), LoadError);
  EXPECT_THROW(root.Get("d").Number(), LoadError);
  EXPECT_DOUBLE_EQ(root.Get("e").Number(), 25.0);
}

TEST(YamlReaderTest, PathErrorsFromOtherLayersGetPositions) {
  auto doc = Document::Parse("tasks:\n  - id: t1\n    requires: {lift: 3}\n", "p.yaml");
  LoadError e = doc->ErrorAt("tasks[0].requires.lift", "a declared resource", "\"lift\"");
  EXPECT_EQ(e.mark().line, 3);
  EXPECT_EQ(e.mark().col, 22);
  // An unknown deeper path falls back to its longest known prefix.
  EXPECT_EQ(doc->MarkOf("tasks[0].requires.lift.extra").line, 3);
}

TEST(YamlReaderTest, SyntaxErrorHasPosition) {
  try {
    Document::Parse("a: [1, 2\n", "bad.yaml");
    FAIL();
  } catch (const LoadError& e) {
    EXPECT_EQ(e.mark().file, "bad.yaml");
    EXPECT_GT(e.mark().line, 0);
  }
}

TEST(YamlReaderTest, ToTreeKeepsPaths) {
  auto doc = Document::Parse("params: {k: 3, ftc: {lambda: 0.5}}\n", "t.yaml");
  allocation::Tree t = doc->Root().Get("params").ToTree();
  EXPECT_EQ(t.At("ftc").At("lambda").path(), "params.ftc.lambda");
  EXPECT_DOUBLE_EQ(t.At("k").AsNumber(), 3.0);
  EXPECT_THROW(t.At("ftc").CheckKeys({"w_balance"}), allocation::InputError);
}

}  // namespace
}  // namespace coalesce::sim
