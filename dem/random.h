#pragma once
// Random numbers that are the same on every platform: std::mt19937_64 is
// specified bit for bit, the standard distributions are not, so cemdem draws
// its own deviates from the engine.

#include <cstdint>
#include <random>

namespace cemdem {

using Rng = std::mt19937_64;

// Uniform on [0, 1) from the top 53 bits.
inline double uniform01(Rng& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Uniform integer in [0, n), n > 0, without modulo bias.
inline std::uint64_t uniform_index(Rng& rng, std::uint64_t n) {
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  std::uint64_t v;
  do
    v = rng();
  while (v >= limit);
  return v % n;
}

} // namespace cemdem
