#pragma once
// Uniform draws from the raw bits of a std::mt19937_64. std::uniform_real_distribution is
// implementation-defined (libstdc++ and libc++ give different numbers for the same seed), so
// every seeded draw in ltldmp goes through these, and a seed means the same numbers on every
// platform.

#include <cstdint>
#include <random>

namespace ltldmp::base {

// The top 53 bits of `bits` as a double in [0, 1): every value a multiple of 2^-53.
inline double UnitFromBits(std::uint64_t bits) {
  return static_cast<double>(bits >> 11) * 0x1.0p-53;
}

// One draw in [0, 1).
inline double UniformUnit(std::mt19937_64& random) { return UnitFromBits(random()); }

}  // namespace ltldmp::base
