#pragma once
// Independent random streams from one seed. A run's seed feeds several generators (scene
// layouts, network initialisation, training, ball placement); seeding two mt19937_64 with the
// same value would make their streams identical, so each use other than the first takes the
// seed through one of these functions. One place for the constants, so every kind and module
// derives its streams the same way.

#include <cstdint>

namespace ltldmp::base {

/// The seed XORed with 2^64 / golden ratio (0x9e3779b97f4a7c15, the constant of splitmix64 and
/// Fibonacci hashing): a second stream whose bits differ from the seed's in about half the
/// places, for any seed. The network initialisation and the ball lattice take it.
inline constexpr std::uint64_t DecorrelatedSeed(std::uint64_t seed) {
  return seed ^ 0x9e3779b97f4a7c15ULL;
}

/// The seed of the training's own stream (batch order, adversarial starts): seed + 1.
inline constexpr std::uint64_t TrainingSeed(std::uint64_t seed) { return seed + 1; }

}  // namespace ltldmp::base
