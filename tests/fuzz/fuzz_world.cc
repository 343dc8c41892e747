// libFuzzer target: a world file (tools/cli/world_loader.h), then the world
// it describes built and stepped.
#include <cstddef>
#include <cstdint>

#include "tests/fuzz/fuzz_common.h"
#include "tools/cli/world_loader.h"
#include "tools/cli/yaml_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  coalesce::cli::WorldFile world;
  try {
    world = coalesce::cli::ParseWorld(coalesce::fuzz::Text(data, size), "fuzz.yaml");
  } catch (const coalesce::cli::LoadError&) {
    return 0;
  }
  coalesce::fuzz::BuildAndStep(world.def);
  return 0;
}
