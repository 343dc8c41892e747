// libFuzzer target: an experiment file read as `coalesce sweep` reads it
// (tools/sweep/experiment.cc), then planned (MakePlan: every scenario it
// names loaded, generated teams generated, faults drawn, command lines
// built). MakePlan writes nothing and spawns nothing; WritePlanFiles and the
// pool are not called. The file is named as if in scenarios/experiments/, so
// that `file: ../papers/...` resolves to the committed scenarios.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/yaml_file.h"
#include "tests/fuzz/fuzz_common.h"
#include "tools/sweep/sweep.h"

namespace {

// A valid experiment may plan thousands of runs (the committed ones do) or
// generate 5000-robot teams per seed: that is the user's budget, not a
// defect, but planning it here would pass the 10 s hang limit (28 runs of
// the 40-robot Table III file took 13 s on a loaded machine). So each seed
// list is cut to its first seed (seed values take no other path through
// MakePlan), and plans still past these sizes are only loaded.
constexpr long long kMaxRuns = 50;
constexpr long long kMaxGeneratedRobots = 300;

bool CutToPlannable(coalesce::sweep::Experiment& e) {
  auto cut = [](std::vector<std::uint64_t>& seeds) {
    if (seeds.size() > 1) seeds.resize(1);
  };
  cut(e.seeds);
  const long long cells = static_cast<long long>(e.methods.size() * e.faults.size());
  long long runs = 0, generated = 0;
  for (coalesce::sweep::ScenarioEntry& s : e.scenarios) {
    cut(s.seeds);
    const long long seeds = static_cast<long long>(s.seeds.empty() ? e.seeds.size() : s.seeds.size());
    runs += cells * seeds;
    if (s.generate) generated += cells * seeds * s.generate->robots;
  }
  return runs <= kMaxRuns && generated <= kMaxGeneratedRobots;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    coalesce::sweep::Experiment e = coalesce::sweep::ParseExperiment(
        coalesce::fuzz::Text(data, size), COALESCE_SOURCE_DIR "/scenarios/experiments/fuzz.yaml");
    if (!CutToPlannable(e)) return 0;
    const coalesce::sweep::Plan plan = coalesce::sweep::MakePlan(e, "/nonexistent/fuzz-sweep");
    for (const coalesce::sweep::RunSpec& r : plan.runs) coalesce::sweep::CommandLine("coalesce", plan, r);
  } catch (const coalesce::sim::LoadError&) {
  }
  return 0;
}
