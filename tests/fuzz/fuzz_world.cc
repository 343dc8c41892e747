// libFuzzer target: a world file (sim/world_file.h), then the world
// it describes built and stepped.
#include <cstddef>
#include <cstdint>

#include "tests/fuzz/fuzz_common.h"
#include "sim/world_file.h"
#include "sim/yaml_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  coalesce::sim::WorldFile world;
  try {
    world = coalesce::sim::ParseWorld(coalesce::fuzz::Text(data, size), "fuzz.yaml");
  } catch (const coalesce::sim::LoadError&) {
    return 0;
  }
  coalesce::fuzz::BuildAndStep(world.def);
  return 0;
}
