#include "experiments/learning_wiring.h"

#include "base/seed_streams.h"

namespace ltldmp::experiments {

std::mt19937_64 InitialisationRng(std::uint64_t seed) {
  return std::mt19937_64(base::DecorrelatedSeed(seed));
}

learn::train::TrainOptions TrainingOptions(learn::train::TrainOptions options, Learning learning,
                                           std::uint64_t seed) {
  options.seed = base::TrainingSeed(seed);
  switch (learning) {
    case Learning::kImitationOnly:
      options.mode = learn::train::TrainMode::kUnconstrained;
      break;
    case Learning::kWithSpec:
      options.mode = learn::train::TrainMode::kTrain;
      break;
    case Learning::kAdversarial:
      options.mode = learn::train::TrainMode::kAdversarial;
      break;
  }
  return options;
}

learn::train::RefineOptions RefineOptionsFor(learn::train::RefineOptions refine,
                                             const learn::train::TrainOptions& train) {
  refine.imitation = train.imitation;
  refine.ltl = train.ltl;
  return refine;
}

}  // namespace ltldmp::experiments
