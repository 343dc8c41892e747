// libFuzzer target: a scenario file read as `coalesce run` reads it (the
// scenario loader, then the problem loader for its tasks), then its world
// built and stepped. The file is named as if in scenarios/papers/, so that
// `world: worlds/...` includes resolve to the committed worlds.
#include <cstddef>
#include <cstdint>
#include <string>

#include "tests/fuzz/fuzz_common.h"
#include "tools/cli/problem_loader.h"
#include "tools/cli/scenario_loader.h"
#include "sim/yaml_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = coalesce::fuzz::Text(data, size);
  const std::string file = COALESCE_SOURCE_DIR "/scenarios/papers/fuzz.yaml";
  coalesce::cli::Scenario s;
  try {
    s = coalesce::cli::ParseScenario(text, file);
    if (s.doc->Root().Find("tasks")) coalesce::cli::ParseProblemText(text, file);
  } catch (const coalesce::cli::LoadError&) {
    return 0;
  }
  coalesce::fuzz::BuildAndStep(s.world);
  return 0;
}
