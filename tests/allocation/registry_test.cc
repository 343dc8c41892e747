// A method of the user's own joins through the registry and runs through the
// same command line as the built-in ones.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "allocation/method.h"
#include "allocation/requirements.h"
#include "tools/cli/app.h"

namespace coalesce::allocation {
namespace {

// Greedy: tasks by decreasing value, each takes the first feasible coalition
// of one or two free robots (in index order).
class GreedyTest : public Method {
 public:
  Result Allocate(const Problem& p, const Tree& params) const override {
    params.CheckKeys({"pairs"});
    const bool pairs = params.BoolOr("pairs", true);
    std::vector<int> order(p.tasks.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return p.tasks[a].value > p.tasks[b].value; });
    std::vector<bool> used(p.robots.size(), false);
    Result r;
    for (int t : order) {
      std::vector<std::vector<int>> cands;
      for (int a = 0; a < static_cast<int>(p.robots.size()); ++a) cands.push_back({a});
      if (pairs) {
        for (int a = 0; a < static_cast<int>(p.robots.size()); ++a) {
          for (int b = a + 1; b < static_cast<int>(p.robots.size()); ++b) cands.push_back({a, b});
        }
      }
      for (const auto& c : cands) {
        if (std::any_of(c.begin(), c.end(), [&](int x) { return used[x]; })) continue;
        if (!MeetsTask(p, t, c)) continue;
        for (int x : c) used[x] = true;
        Assignment a;
        a.task = t;
        a.robots = c;
        a.score = p.tasks[t].value;
        a.score_name = "value";
        r.assignments.push_back(a);
        break;
      }
    }
    r.stats.evaluated = static_cast<long long>(p.tasks.size());
    return r;
  }
};

void RegisterGreedyOnce() {
  if (Registry::Global().Find("greedy-test") != nullptr) return;
  Registry::Global().Register(MethodInfo{
      "greedy-test", "test method: greedy by task value over singles and pairs",
      {{"pairs", "bool", "true", "true|false", "also try pairs of robots"}},
      [] { return std::make_unique<GreedyTest>(); }});
}

TEST(RegistryTest, DuplicateNamesAreRefused) {
  RegisterGreedyOnce();
  EXPECT_THROW(Registry::Global().Register(MethodInfo{
                   "greedy-test", "again", {}, [] { return std::make_unique<GreedyTest>(); }}),
               std::invalid_argument);
  EXPECT_NE(Registry::Global().Find("optimal"), nullptr);
  const auto list = Registry::Global().List();
  EXPECT_TRUE(std::is_sorted(list.begin(), list.end(), [](const MethodInfo* a, const MethodInfo* b) {
    return a->name < b->name;
  }));
}

TEST(RegistryTest, UserMethodRunsThroughTheCommandLine) {
  RegisterGreedyOnce();
  const std::string path = ::testing::TempDir() + "greedy.yaml";
  {
    std::ofstream f(path);
    // Greedy serves the 60 task with {a, b} and strands the rest; optimal
    // serves 40 + 30.
    f << "resources: {lift: {combine: sum}}\n"
         "robots:\n"
         "  - {id: a, resources: {lift: 5}}\n"
         "  - {id: b, resources: {lift: 3}}\n"
         "  - {id: c, resources: {lift: 3}}\n"
         "tasks:\n"
         "  - {id: big, value: 60, requires: {lift: 8}}\n"
         "  - {id: mid, value: 40, requires: {lift: 5}}\n"
         "  - {id: small, value: 30, requires: {lift: 6}}\n"
         "allocation: {method: greedy-test}\n"
         "expect:\n"
         "  - {task: big, robots: [a, b]}\n"
         "  - {method: optimal, total_value: 70}\n"
         "  - {total_value: {min: 70}}\n";
  }
  std::ostringstream out, err;
  cli::Io io{out, err, false};
  EXPECT_EQ(cli::Main({"allocate", path, "--method", "greedy-test", "--json"}, io), cli::kExitExpectFailed);
  EXPECT_EQ(out.str(),
            "{\"method\":\"greedy-test\",\"assignments\":[{\"task\":\"big\",\"robots\":[\"a\","
            "\"b\"],\"score\":60,\"score_name\":\"value\",\"leader\":null,\"slots\":{},"
            "\"details\":{}}],\"unassigned\":[{\"task\":\"mid\",\"reason\":\"no coalition "
            "formed\"},{\"task\":\"small\",\"reason\":\"no coalition formed\"}],\"plan\":[],"
            "\"idle\":[\"c\"],"
            "\"total_value\":60,\"stats\":{\"generated\":0,\"evaluated\":3,\"feasible\":0,"
            "\"executable\":0,\"messages\":0,\"message_bytes\":0,\"extra\":{}},\"trace\":[]}\n");
  // Only greedy-test's two expectations were checked; the second fails.
  EXPECT_NE(err.str().find("PASS"), std::string::npos);
  EXPECT_NE(err.str().find("FAIL"), std::string::npos);
  EXPECT_EQ(err.str().find("[optimal]"), std::string::npos);

  // Without --method both methods run, one JSON line each.
  std::ostringstream out2, err2;
  cli::Io io2{out2, err2, false};
  EXPECT_EQ(cli::Main({"allocate", path, "--json"}, io2), cli::kExitExpectFailed);
  std::istringstream lines(out2.str());
  std::vector<std::string> got;
  for (std::string line; std::getline(lines, line);) got.push_back(line);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].rfind("{\"method\":\"greedy-test\"", 0), 0u);
  EXPECT_EQ(got[1].rfind("{\"method\":\"optimal\"", 0), 0u);
  EXPECT_NE(got[1].find("\"total_value\":70"), std::string::npos);

  // The method's own parameter error carries the file position of --param.
  std::ostringstream out3, err3;
  cli::Io io3{out3, err3, false};
  EXPECT_EQ(cli::Main({"allocate", path, "--param", "pairs=3"}, io3), cli::kExitBadInput);
  EXPECT_EQ(err3.str(), "coalesce allocate: --param pairs: expected true or false, got the number 3\n");

  std::ostringstream out4, err4;
  cli::Io io4{out4, err4, false};
  EXPECT_EQ(cli::Main({"allocate", "--list-methods"}, io4), cli::kExitOk);
  EXPECT_NE(out4.str().find("greedy-test  test method: greedy by task value over singles and pairs\n"),
            std::string::npos);
  std::ostringstream out5, err5;
  cli::Io io5{out5, err5, false};
  EXPECT_EQ(cli::Main({"allocate", "--help", "--method", "greedy-test"}, io5), cli::kExitOk);
  EXPECT_NE(out5.str().find("pairs (bool, default true, true|false)  also try pairs of robots"),
            std::string::npos);
}

}  // namespace
}  // namespace coalesce::allocation
