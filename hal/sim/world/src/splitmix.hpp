// Internal: SplitMix64, a well-mixed 64-bit value of a key. The world's noise is hashed from
// (seed, time, channel) keys with it, so a run repeats bit for bit on every platform, which the
// standard library's distributions do not promise.
#pragma once

#include <cstdint>

namespace zeus::sim_world {

inline std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace zeus::sim_world
