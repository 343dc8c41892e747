// Loads every Vig-Adams paper scenario (scenarios/papers/vig_adams_*.yaml)
// through the problem loader and checks each of its `expect:` entries, as
// `coalesce allocate FILE` does: the YAML files are the reproductions' source
// of truth, and tests/allocation/vig_adams_test.cc mirrors them in C++.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "allocation/method.h"
#include "behaviors/live/expectations.h"
#include "behaviors/live/problem_loader.h"

namespace coalesce::cli {
namespace {

// The run library under test (behaviors/live).
using live::AllocationExpectation;
using live::EvaluateExpectation;
using live::ExpectationOutcome;
using live::LoadProblemFile;
using live::ProblemFile;

std::vector<std::string> ScenarioFiles() {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator("scenarios/papers")) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("vig_adams_", 0) == 0 && entry.path().extension() == ".yaml") {
      files.push_back(entry.path().string());
    }
  }
  std::sort(files.begin(), files.end());  // directory order is not deterministic
  return files;
}

TEST(VigAdamsScenarios, EveryExpectationOfEveryPaperFilePasses) {
  const std::vector<std::string> files = ScenarioFiles();
  // Table I readings 1-9, Fig. 4(a)-(c), Table II (3 readings x 2 settings),
  // Table III readings 1-3, Table IV readings 1-3; and the physics runs
  // (*_run.yaml: Fig. 4(a)-(c), Table II and Table III readings 1-3), whose
  // expected coalitions the one-shot allocation must form too.
  ASSERT_EQ(files.size(), 33u);
  int checked = 0;
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    const ProblemFile file = LoadProblemFile(path);
    EXPECT_EQ(file.method, "vig-adams");
    EXPECT_FALSE(file.expectations.empty());
    for (const AllocationExpectation& e : file.expectations) {
      const std::string method = e.method.empty() ? file.method : e.method;
      const allocation::Tree& params = e.params.is_null() ? file.params : e.params;
      const allocation::Result result = allocation::RunMethod(method, file.problem, params);
      const ExpectationOutcome outcome = EvaluateExpectation(
          e.check, {&file.problem, &result, allocation::TotalValue(file.problem, result)});
      EXPECT_TRUE(outcome.pass) << path << ":" << e.mark.line << ": expected " << outcome.expected
                                << "; measured " << outcome.measured;
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

}  // namespace
}  // namespace coalesce::cli
