// libFuzzer target: an allocation problem file read as `coalesce allocate`
// reads it (tools/cli/problem_loader.h), method parameters included.
#include <cstddef>
#include <cstdint>
#include <string>

#include "tests/fuzz/fuzz_common.h"
#include "tools/cli/problem_loader.h"
#include "sim/yaml_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    coalesce::cli::ParseProblemText(coalesce::fuzz::Text(data, size),
                                    COALESCE_SOURCE_DIR "/scenarios/papers/fuzz.yaml");
  } catch (const coalesce::cli::LoadError&) {
  }
  return 0;
}
