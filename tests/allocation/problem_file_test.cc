// The problem file reader on trees built in code: no YAML, no file. What a
// parser would hand over (paths, source ids, scalar text, duplicate keys) is
// stamped on by Stamp(), so the tests check the reader alone.
#include "allocation/problem_file.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "allocation/tree_reader.h"

namespace coalesce::allocation {
namespace {

// A copy of `t` with every node's key path and a source id in pre-order, as
// a file loader builds it.
Tree Stamp(const Tree& t, const std::string& path, int& next) {
  Tree out;
  switch (t.kind()) {
    case Tree::Kind::kNull:
      out = Tree::Null(path);
      break;
    case Tree::Kind::kBool:
      out = Tree::Bool(t.AsBool(), path);
      break;
    case Tree::Kind::kNumber:
      out = Tree::Number(t.raw_number(), path).set_text(t.text());
      break;
    case Tree::Kind::kString:
      out = Tree::String(t.AsString(), path);
      break;
    case Tree::Kind::kList: {
      out = Tree::List(path);
      for (const Tree& item : t.AsList()) {
        out.Add(Stamp(item, path + "[" + std::to_string(out.size()) + "]", next));
      }
      break;
    }
    case Tree::Kind::kMap:
      out = Tree::Map(path);
      for (const auto& [k, v] : t.AsMap()) out.Append(k, Stamp(v, read::JoinPath(path, k), next));
      break;
  }
  out.set_source(next++);
  return out;
}
Tree Stamp(const Tree& t) {
  int next = 0;
  return Stamp(t, "", next);
}

Tree Str(const std::string& s) { return Tree::String(s); }
Tree Num(double v) { return Tree::Number(v); }
Tree List(std::initializer_list<Tree> items) {
  Tree t = Tree::List();
  for (const Tree& i : items) t.Add(i);
  return t;
}
Tree Map(std::initializer_list<std::pair<std::string, Tree>> entries) {
  Tree t = Tree::Map();
  for (const auto& [k, v] : entries) t.Append(k, v);
  return t;
}

// `t` without the entries `keys`.
Tree Without(const Tree& t, const std::vector<std::string>& keys) {
  Tree out = Tree::Map();
  for (const auto& [k, v] : t.AsMap()) {
    if (std::find(keys.begin(), keys.end(), k) == keys.end()) out.Append(k, v);
  }
  return out;
}

// Two robots with a bumper each, one task that needs two bumpers.
Tree DeviceFile() {
  const Tree bumper = Map({{"kind", Str("bumper")}, {"push", Num(5)}});
  return Map({
      {"resource_space",
       Map({{"bumper", Map({{"rarity", Num(1)},
                            {"attributes", Map({{"push", Map({{"max", Num(10)}})}})}})}})},
      {"robots", List({Map({{"id", Str("r1")}, {"devices", List({bumper})}}),
                       Map({{"id", Num(2)}, {"devices", List({bumper})}})})},
      {"tasks",
       List({Map({{"id", Str("box")},
                  {"value", Num(3)},
                  {"needs", List({Map({{"kind", Str("bumper")}, {"count", Num(2)}})})}})})},
      {"allocation", Map({{"method", Str("optimal")}})},
      {"expect", List({Map({{"task", Str("box")}, {"robots", List({Str("r1"), Str("2")})}})})},
  });
}

// What the reader throws for `root`, or a failure when it accepts it.
InputError ErrorOf(const Tree& root) {
  try {
    ReadProblemFile(root);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted";
  return InputError("", "", "");
}

TEST(ProblemFileTest, ReadsTheDeviceForm) {
  const ProblemFile f = ReadProblemFile(Stamp(DeviceFile()));
  EXPECT_FALSE(f.is_explicit);
  ASSERT_EQ(f.problem.robots.size(), 2u);
  // A number where a string is read reads as written.
  EXPECT_EQ(f.problem.robots[1].id, "2");
  EXPECT_EQ(f.problem.robots[0].devices[0].name, "bumper");
  const int push = f.problem.space.DimensionIndex("bumper.push");
  ASSERT_GE(push, 0);
  EXPECT_EQ(f.problem.robots[0].resources[push], 5);
  ASSERT_EQ(f.problem.tasks.size(), 1u);
  EXPECT_EQ(f.problem.tasks[0].needs[0].count, 2);
  EXPECT_EQ(f.method, "optimal");
  ASSERT_EQ(f.expectations.size(), 1u);
  EXPECT_EQ(f.expectations[0].check.path(), "expect[0]");
  EXPECT_GE(f.expectations[0].source, 0);
}

TEST(ProblemFileTest, ReadsThePlainAndExplicitForms) {
  const ProblemFile plain = ReadProblemFile(Stamp(Map({
      {"resources", Map({{"lift", Map({})}})},
      {"robots", List({Map({{"id", Str("a")}, {"resources", Map({{"lift", Num(2)}})}})})},
  })));
  EXPECT_EQ(plain.problem.robots[0].resources, std::vector<double>{2});

  const ProblemFile ex = ReadProblemFile(Stamp(Map({
      {"n_agents", Num(1)},
      {"n_tasks", Num(1)},
      {"values", List({List({Num(0)}), List({Num(4)})})},
  })));
  EXPECT_TRUE(ex.is_explicit);
  EXPECT_EQ(ex.explicit_problem.values[1][0], 4);
  EXPECT_EQ(ex.method, "optimal");
}

TEST(ProblemFileTest, ABadValueNamesItsPathAndNode) {
  Tree file = DeviceFile();
  file.Set("tasks", List({Map({{"id", Str("box")}, {"value", Str("high")}})}));
  const Tree root = Stamp(file);
  const InputError e = ErrorOf(root);
  EXPECT_EQ(e.path(), "tasks[0].value");
  EXPECT_EQ(e.expected(), "a number");
  EXPECT_EQ(e.got(), "the string \"high\"");
  EXPECT_EQ(e.source(), root.At("tasks").AsList()[0].At("value").source());
  EXPECT_FALSE(e.at_key());
}

TEST(ProblemFileTest, AnUnknownKeyPointsAtTheKey) {
  Tree file = DeviceFile();
  file.Set("tasks", List({Map({{"id", Str("box")}, {"bogus", Num(1)}})}));
  const InputError e = ErrorOf(Stamp(file));
  EXPECT_EQ(e.path(), "tasks[0].bogus");
  EXPECT_EQ(e.got(), "unknown key 'bogus'");
  EXPECT_TRUE(e.at_key());
}

TEST(ProblemFileTest, AMissingKeyPointsAtItsMap) {
  Tree file = DeviceFile();
  file.Set("robots", List({Map({{"devices", List({})}})}));
  const Tree root = Stamp(file);
  const InputError e = ErrorOf(root);
  EXPECT_EQ(e.path(), "robots[0].id");
  EXPECT_EQ(e.what(), std::string("robots[0].id: expected a value (required key), got nothing"));
  EXPECT_EQ(e.source(), root.At("robots").AsList()[0].source());
}

TEST(ProblemFileTest, TheSecondOfTwoEqualKeysIsTheOneReported) {
  const Tree file = Map({{"resources", Map({{"lift", Map({})}, {"lift", Map({})}})}});
  const Tree root = Stamp(file);
  const InputError e = ErrorOf(root);
  EXPECT_EQ(e.path(), "resources.lift");
  EXPECT_EQ(e.got(), "a duplicate key");
  EXPECT_EQ(e.source(), root.At("resources").AsMap()[1].second.source());
}

TEST(ProblemFileTest, NumbersAreDescribedAsTheReaderPrintsThem) {
  Tree file = DeviceFile();
  file.Set("allocation", Map({{"method", Tree::Bool(true)}}));
  EXPECT_EQ(ErrorOf(Stamp(file)).got(), "true");
  file.Set("allocation", Map({{"reannounce", Num(-1e308)}}));
  EXPECT_EQ(ErrorOf(Stamp(file)).got(), "the number -1e+308");
}

TEST(ProblemFileTest, AScenarioTeamComesFromItsWorldTree) {
  Tree file = Without(DeviceFile(), {"robots", "expect"});
  file.Set("world", Str("worlds/two.yaml"));
  const Tree world = Stamp(Map({{"robots", List({Map({{"id", Str("w1")}})})}}));
  std::string asked;
  const ProblemFile f = ReadProblemFile(Stamp(file), [&](const std::string& name) {
    asked = name;
    return &world;
  });
  EXPECT_EQ(asked, "worlds/two.yaml");
  ASSERT_EQ(f.problem.robots.size(), 1u);
  EXPECT_EQ(f.problem.robots[0].id, "w1");
}

TEST(ProblemFileTest, AModelErrorKnowsItsPathOnly) {
  Tree file = DeviceFile();
  file = Without(file, {"expect"});
  file.Set("tasks", List({Map({{"id", Str("box")}, {"value", Num(-1)}})}));
  const InputError e = ErrorOf(Stamp(file));
  EXPECT_EQ(e.path(), "tasks[0].value");
  EXPECT_EQ(e.source(), -1);
}

}  // namespace
}  // namespace coalesce::allocation
