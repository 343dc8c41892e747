// Seeded random streams, one per component. Everything here is written out
// (no std::*_distribution) so that the same seed gives the same numbers bit
// for bit on every standard library: the generator is xoshiro256** (Blackman
// and Vigna), streams are derived from (seed, name) with FNV-1a and
// SplitMix64, and Normal() is Marsaglia's polar method, which needs only
// std::sqrt (correctly rounded by IEEE 754) and std::log.
#ifndef COALESCE_SIM_RNG_H_
#define COALESCE_SIM_RNG_H_

#include <cstdint>
#include <string>

namespace coalesce::sim {

// 64-bit FNV-1a hash of the bytes of `text`.
std::uint64_t Fnv1a64(const std::string& text);

// One SplitMix64 step: advances `state` and returns the next output.
std::uint64_t SplitMix64(std::uint64_t& state);

// A xoshiro256** generator. Copyable; a copy continues the same sequence.
class Rng {
 public:
  // Seeds the 256-bit state from `seed` through SplitMix64 (never all zero).
  explicit Rng(std::uint64_t seed = 0);

  // The next 64 raw bits.
  std::uint64_t NextU64();
  // Uniform on [0, 1), 53 random bits.
  double Uniform();
  // Uniform on [lo, hi).
  double Uniform(double lo, double hi);
  // Gaussian with the given mean and standard deviation (sd >= 0; sd == 0
  // returns `mean` without consuming randomness, so a noiseless sensor does
  // not shift the stream of anything else).
  double Normal(double mean, double sd) {
    if (sd == 0) return mean;
    // Every second deviate is the spare of the draw before: inline, so the
    // many sensor readings that take one pay no call.
    if (has_spare_) {
      has_spare_ = false;
      return mean + sd * spare_;
    }
    return NormalDraw(mean, sd);
  }

 private:
  // Normal's draw of a new pair (Marsaglia's polar method); keeps the spare.
  double NormalDraw(double mean, double sd);

  std::uint64_t s_[4];
  bool has_spare_ = false;  // the polar method yields two deviates per draw
  double spare_ = 0;
};

// The stream of the component called `name` (e.g. "r3/laser") under the
// scenario seed `seed`: distinct names give independent streams, the same
// (seed, name) always the same stream.
Rng DeriveStream(std::uint64_t seed, const std::string& name);

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_RNG_H_
