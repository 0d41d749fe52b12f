#pragma once
// What both experiment kinds (two_d, robot) do the same way around learning: the random
// streams a run draws from its seed, which training mode a kind's mode trains in, the
// refinement's losses, and the rollout of a scene's inputs. One place, so the kinds cannot
// drift apart (a run of either kind with the same seed and settings initialises and trains the
// same network the same way).

#include <Eigen/Core>
#include <cstdint>
#include <random>

#include "learn/train/model.h"
#include "learn/train/refine.h"
#include "learn/train/trainer.h"

namespace ltldmp::experiments {

/// The generator of the network's initial weights for a run's seed (base::DecorrelatedSeed).
std::mt19937_64 InitialisationRng(std::uint64_t seed);

/// How a kind's mode trains: imitation only, with the spec, or with the spec and adversarial
/// inputs (Algorithm 1). Every mode that is neither of the first and last (constrained,
/// refined, train, refine) trains with the spec.
enum class Learning { kImitationOnly, kWithSpec, kAdversarial };

/// `options` for a run: its mode and its own training seed (base::TrainingSeed).
learn::train::TrainOptions TrainingOptions(learn::train::TrainOptions options, Learning learning,
                                           std::uint64_t seed);

/// The refinement of a model trained with `train`: the same imitation loss and LTL loss
/// options, the rest from `refine`.
learn::train::RefineOptions RefineOptionsFor(learn::train::RefineOptions refine,
                                             const learn::train::TrainOptions& train);

}  // namespace ltldmp::experiments
