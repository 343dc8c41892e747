// libFuzzer target: an allocation problem file read as `coalesce allocate`
// reads it (behaviors/live/problem_loader.h), method parameters included.
#include <cstddef>
#include <cstdint>
#include <string>

#include "behaviors/live/problem_loader.h"
#include "sim/yaml_file.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    coalesce::live::ParseProblemText(coalesce::fuzz::Text(data, size),
                                    COALESCE_SOURCE_DIR "/scenarios/papers/fuzz.yaml");
  } catch (const coalesce::sim::LoadError&) {
  }
  return 0;
}
