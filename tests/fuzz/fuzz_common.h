// What every loader fuzz target shares: the input as text, and a world that
// loaded is built and stepped, because what the loaders accept must be safe
// for the engine (Box2D aborts on a non-finite float) and for the sensors.
// Bad input must surface as sim::LoadError; any other exception, a crash, a
// hang or a leak is a finding.
#ifndef COALESCE_TESTS_FUZZ_FUZZ_COMMON_H_
#define COALESCE_TESTS_FUZZ_FUZZ_COMMON_H_

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>

#include "sim/sensors.h"
#include "sim/world.h"

namespace coalesce::fuzz {

inline std::string Text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Builds the world, drives every robot forward and turning for a few steps
// with its sensors on, and aborts when a body's state is not finite.
inline void BuildAndStep(const sim::WorldDef& def) {
  std::unique_ptr<sim::World> world = sim::MakeBox2dWorld(def);
  sim::SensorSystem sensors(def, 1);
  for (int step = 0; step < 5; ++step) {
    for (int r = 0; r < static_cast<int>(def.robots.size()); ++r) {
      world->SetWheelSpeeds(r, 1e9, -1e9);  // clamped to max_wheel_speed
    }
    world->Step();
    sensors.Update(world->Time(), world->Bodies(), world->Contacts());
    for (const sim::BodyState& b : world->Bodies()) {
      if (!std::isfinite(b.pose.x) || !std::isfinite(b.pose.y) || !std::isfinite(b.pose.theta)) {
        std::abort();  // accepted input that makes the physics diverge
      }
    }
  }
}

}  // namespace coalesce::fuzz

#endif  // COALESCE_TESTS_FUZZ_FUZZ_COMMON_H_
