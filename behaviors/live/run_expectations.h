// Evaluates a scenario's run criteria (what happened in the world) against
// the recorder's measurements.
#ifndef COALESCE_BEHAVIORS_LIVE_RUN_EXPECTATIONS_H_
#define COALESCE_BEHAVIORS_LIVE_RUN_EXPECTATIONS_H_

#include <string>
#include <vector>

#include "behaviors/live/problem_loader.h"
#include "behaviors/live/scenario_file.h"
#include "behaviors/task_manager.h"
#include "sim/json_value.h"
#include "sim/recorder.h"

namespace coalesce::live {

struct CriterionResult {
  std::string text;      // "crate1 displacement >= 1 m"
  std::string measured;  // "1.23 m"
  bool passed = false;
  Mark mark;
};

// One result per bound: an entry {object: crate1, displacement: {min: 1},
// rotation_deg: {max: 10}} gives two. `counts` is the live loop's tally
// (null without tasks: a `faults:` criterion then fails). An entry naming a
// `method` other than `method` (the run's) is not this run's criterion.
std::vector<CriterionResult> EvaluateRunExpectations(
    const Scenario& scenario, const std::vector<sim::BodyMotion>& motions,
    const std::vector<behaviors::TaskRecord>& tasks = {},
    const behaviors::TaskCounts* counts = nullptr, const std::string& method = "");

// The names of behaviors::TaskCounts' members, in its order: the keys of
// summary.json's `task_counts` and the counts a `{faults: {NAME: {min, max}}}`
// criterion may bound.
const std::vector<std::string>& FaultCountNames();

// The count of that name (one of FaultCountNames()), or -1.
int FaultCount(const behaviors::TaskCounts& counts, const std::string& name);

// The scenario's allocation criteria (task robots / size / score /
// unassigned, total_value) checked against the coalitions the live loop
// formed (`tasks`' coalitions), so a paper's expected coalition is asserted
// on the run itself. Entries for another method or other params, and stats
// entries, are left to `coalesce allocate`.
std::vector<CriterionResult> EvaluateLiveAllocation(
    const ProblemFile& problem, const std::string& method,
    const std::vector<behaviors::TaskRecord>& tasks);

sim::JsonValue CriteriaJson(const std::vector<CriterionResult>& results);

}  // namespace coalesce::live

#endif  // COALESCE_BEHAVIORS_LIVE_RUN_EXPECTATIONS_H_
