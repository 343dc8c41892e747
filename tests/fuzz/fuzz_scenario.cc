// libFuzzer target: a scenario file read as `coalesce run` reads it (the
// scenario loader, then the problem loader for its tasks), then its world
// built and stepped. The file is named as if in scenarios/papers/, so that
// `world: worlds/...` includes resolve to the committed worlds.
#include <cstddef>
#include <cstdint>
#include <string>

#include "behaviors/live/problem_loader.h"
#include "behaviors/live/scenario_file.h"
#include "sim/yaml_file.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = coalesce::fuzz::Text(data, size);
  const std::string file = COALESCE_SOURCE_DIR "/scenarios/papers/fuzz.yaml";
  coalesce::live::Scenario s;
  try {
    s = coalesce::live::ParseScenario(text, file);
    if (s.doc->Root().Find("tasks")) coalesce::live::ParseProblemText(text, file);
  } catch (const coalesce::sim::LoadError&) {
    return 0;
  }
  coalesce::fuzz::BuildAndStep(s.world);
  return 0;
}
