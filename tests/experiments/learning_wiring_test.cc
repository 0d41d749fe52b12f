#include "experiments/learning_wiring.h"

#include <gtest/gtest.h>

#include <random>

#include "base/seed_streams.h"

namespace ltldmp::experiments {
namespace {

namespace train = learn::train;

TEST(LearningWiring, TheInitialisationStreamIsNotTheDataStream) {
  // Both kinds draw their data from mt19937_64(seed): the initialisation must differ from it,
  // and be the same generator for the same seed.
  for (std::uint64_t seed : {0ULL, 1ULL, 7ULL, 123456789ULL}) {
    std::mt19937_64 data(seed), init = InitialisationRng(seed), again = InitialisationRng(seed);
    const auto first = init();
    EXPECT_NE(first, data()) << "seed " << seed;
    EXPECT_EQ(first, again()) << "seed " << seed;
    EXPECT_NE(base::DecorrelatedSeed(seed), base::TrainingSeed(seed));
  }
}

TEST(LearningWiring, TrainingOptionsSetTheModeAndTheTrainingSeedAndKeepTheRest) {
  train::TrainOptions given;
  given.epochs = 17;
  given.eta = 0.25;
  const train::TrainOptions imitation = TrainingOptions(given, Learning::kImitationOnly, 41);
  const train::TrainOptions spec = TrainingOptions(given, Learning::kWithSpec, 41);
  const train::TrainOptions adversarial = TrainingOptions(given, Learning::kAdversarial, 41);
  EXPECT_EQ(imitation.mode, train::TrainMode::kUnconstrained);
  EXPECT_EQ(spec.mode, train::TrainMode::kTrain);
  EXPECT_EQ(adversarial.mode, train::TrainMode::kAdversarial);
  for (const train::TrainOptions& options : {imitation, spec, adversarial}) {
    EXPECT_EQ(options.seed, 42u);
    EXPECT_EQ(options.epochs, 17);
    EXPECT_EQ(options.eta, 0.25);
  }
}

TEST(LearningWiring, RefinementTakesTheTrainingLossesAndKeepsItsOwnSettings) {
  train::TrainOptions trained;
  trained.imitation = train::ImitationLoss::kMeanDistance;
  trained.ltl.gamma = 0.02;
  trained.ltl.zeta = 3.0;
  train::RefineOptions refine;
  refine.margin = 0.01;
  refine.rounds = 2;
  const train::RefineOptions out = RefineOptionsFor(refine, trained);
  EXPECT_EQ(out.imitation, train::ImitationLoss::kMeanDistance);
  EXPECT_EQ(out.ltl.gamma, 0.02);
  EXPECT_EQ(out.ltl.zeta, 3.0);
  EXPECT_EQ(out.margin, 0.01);
  EXPECT_EQ(out.rounds, 2);
}

}  // namespace
}  // namespace ltldmp::experiments
