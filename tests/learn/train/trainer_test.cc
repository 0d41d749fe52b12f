// Tests of learn/train/trainer (paper Algorithm 1) on a few generated 2-D demonstrations with
// a small network (hidden 16, 16): option and example checks name what is wrong; training
// without the constraint lowers the imitation loss, training with it lowers the constraint
// loss; the adversarial mode runs with either adversary and logs every log_every epochs; a
// seed gives bit-identical runs; with epsilon = 0 the adversarial update is the train mode's.

#include "learn/train/trainer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "learn/demos/tasks.h"
#include "learn/dmp/dmp.h"
#include "learn/train/model.h"
#include "tests/learn/train/test_support.h"
#include "tests/support/error_message.h"

namespace ltldmp::learn::train {
namespace {

using demos::Task;
using ::ltldmp::test::ExpectContainsAll;
using ::ltldmp::test::ThrowMessage;

const std::vector<int> kHidden = {16, 16};

Model MakeModel(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  return Model(test_support::TwoDLayout(), dmp::DmpOptions{}, kHidden, rng);
}

// Small, fast settings shared by the tests.
TrainOptions SmallOptions(TrainMode mode) {
  TrainOptions options;
  options.mode = mode;
  options.epochs = 40;
  options.batch_size = 4;
  options.learning_rate = 1e-2;
  options.iterations = 3;
  options.epsilon = 0.02;
  options.seed = 1;
  options.log_every = 1000;  // only the last epoch
  return options;
}

class TrainerTest : public ::testing::Test {
 protected:
  const std::string avoid_ = test_support::Spec(Task::kAvoid);
  const std::vector<Example> train_ = test_support::MakeExamples(Task::kAvoid, 8, 100, 11);
  const std::vector<Example> test_ = test_support::MakeExamples(Task::kAvoid, 4, 100, 12);
};

void ExpectFinite(const SetMetrics& metrics) {
  EXPECT_TRUE(std::isfinite(metrics.imitation));
  EXPECT_TRUE(std::isfinite(metrics.constraint_soft));
  EXPECT_TRUE(std::isfinite(metrics.constraint_exact));
  EXPECT_GE(metrics.satisfied, 0.0);
  EXPECT_LE(metrics.satisfied, 1.0);
}

void ExpectSameMetrics(const SetMetrics& a, const SetMetrics& b) {
  EXPECT_EQ(a.imitation, b.imitation);
  EXPECT_EQ(a.constraint_soft, b.constraint_soft);
  EXPECT_EQ(a.constraint_exact, b.constraint_exact);
  EXPECT_EQ(a.satisfied, b.satisfied);
  EXPECT_EQ(a.count, b.count);
}

// The message of the InputError that Validate throws for `options`.
std::string ValidateError(const TrainOptions& options) {
  return ThrowMessage<base::InputError>([&] { options.Validate(); });
}

TEST(TrainOptions, DefaultsAreValid) { EXPECT_NO_THROW(TrainOptions{}.Validate()); }

TEST(TrainOptions, ValidateNamesTheBadField) {
  TrainOptions options;
  options.epochs = 0;
  ExpectContainsAll(ValidateError(options), {"TrainOptions.epochs", "expected >= 1", "got 0"});
  options = {};
  options.batch_size = -3;
  ExpectContainsAll(ValidateError(options), {"TrainOptions.batch_size", "got -3"});
  options = {};
  options.learning_rate = 0;
  ExpectContainsAll(ValidateError(options), {"TrainOptions.learning_rate", "> 0", "got 0"});
  options.learning_rate = std::numeric_limits<double>::quiet_NaN();
  ExpectContainsAll(ValidateError(options), {"TrainOptions.learning_rate", "got nan"});
  options = {};
  options.eta = -0.5;
  ExpectContainsAll(ValidateError(options), {"TrainOptions.eta", ">= 0", "got -0.5"});
  options.eta = std::numeric_limits<double>::infinity();
  ExpectContainsAll(ValidateError(options), {"TrainOptions.eta", "got inf"});
  options = {};
  options.epsilon = -0.01;
  ExpectContainsAll(ValidateError(options), {"TrainOptions.epsilon", "got -0.01"});
  options = {};
  options.iterations = 0;
  ExpectContainsAll(ValidateError(options), {"TrainOptions.iterations", "got 0"});
  options = {};
  options.log_every = 0;
  ExpectContainsAll(ValidateError(options), {"TrainOptions.log_every", "got 0"});
  options = {};
  options.ltl.gamma = -1;
  ExpectContainsAll(ValidateError(options), {"gamma", "got -1"});
  // Zero eta and zero epsilon are allowed (no constraint, no perturbation).
  options = {};
  options.eta = 0;
  options.epsilon = 0;
  EXPECT_NO_THROW(options.Validate());
}

TEST_F(TrainerTest, TrainRejectsBadOptionsBeforeTraining) {
  Model model = MakeModel(1);
  const Eigen::VectorXd before = model.network().parameters();
  TrainOptions options = SmallOptions(TrainMode::kTrain);
  options.batch_size = 0;
  ExpectContainsAll(
      ThrowMessage<base::InputError>([&] { Train(&model, avoid_, train_, test_, options); }),
      {"TrainOptions.batch_size"});
  EXPECT_EQ(model.network().parameters(), before);
}

TEST_F(TrainerTest, BadArgumentsAndExamplesThrowWithMessages) {
  Model model = MakeModel(1);
  const Eigen::VectorXd before = model.network().parameters();
  const TrainOptions options = SmallOptions(TrainMode::kTrain);
  auto train_error = [&](const std::vector<Example>& train, const std::vector<Example>& test) {
    return ThrowMessage<base::InputError>([&] { Train(&model, avoid_, train, test, options); });
  };

  ExpectContainsAll(
      ThrowMessage<base::InputError>([&] { Train(nullptr, avoid_, train_, test_, options); }),
      {"null model"});
  ExpectContainsAll(train_error({}, test_), {"no training examples"});

  std::vector<Example> bad = train_;
  bad[2].inputs = bad[2].inputs.head(9).eval();
  ExpectContainsAll(train_error(bad, test_), {"training example 2", "expected 10 inputs, got 9"});

  bad = test_;
  bad[1].demonstration = bad[1].demonstration.topRows(50).eval();
  ExpectContainsAll(train_error(train_, bad),
                    {"test example 1", "expected a demonstration of 100 x 2", "got 50 x 2"});

  bad = train_;
  bad[0].demonstration = Eigen::MatrixXd::Zero(100, 3);
  ExpectContainsAll(train_error(bad, test_), {"training example 0", "got 100 x 3"});

  bad = train_;
  bad[3].inputs(7) = std::numeric_limits<double>::quiet_NaN();
  ExpectContainsAll(train_error(bad, test_), {"training example 3", "non-finite"});
  bad = train_;
  bad[4].demonstration(10, 1) = std::numeric_limits<double>::infinity();
  ExpectContainsAll(train_error(bad, test_), {"training example 4", "non-finite"});

  // A specification that does not compile against the layout.
  EXPECT_THROW(Train(&model, "G(norm(p - o9) >= 0.1)", train_, test_, options), base::InputError);
  EXPECT_EQ(model.network().parameters(), before);

  bad = test_;
  bad[0].inputs = Eigen::VectorXd::Zero(11);
  ExpectContainsAll(ThrowMessage<base::InputError>([&] { Evaluate(model, avoid_, bad, options); }),
                    {"evaluation example 0", "expected 10 inputs, got 11"});
}

TEST_F(TrainerTest, EvaluateMeasuresTheModelsRollouts) {
  const Model model = MakeModel(2);
  const TrainOptions options = SmallOptions(TrainMode::kTrain);
  const SetMetrics metrics = Evaluate(model, avoid_, train_, options);
  EXPECT_EQ(metrics.count, 8);
  double imitation = 0;
  for (const Example& example : train_) {
    imitation += Imitation<double>(model.Rollout(example.inputs), example.demonstration,
                                   options.imitation);
  }
  EXPECT_NEAR(metrics.imitation, imitation / 8, 1e-14);
  ExpectFinite(metrics);
  const SetMetrics empty = Evaluate(model, avoid_, {}, options);
  EXPECT_EQ(empty.count, 0);
  EXPECT_EQ(empty.imitation, 0.0);
}

TEST_F(TrainerTest, RolloutOfGivenWeightsRunsFromTheInputsStartToTheirGoal) {
  const Model model = MakeModel(4);
  const Example& example = train_[0];
  const Eigen::MatrixXd weights = model.Weights(example.inputs);
  EXPECT_EQ(model.Rollout(example.inputs, weights), model.Rollout(example.inputs));
  // Other weights (a refinement's) change the motion but not where it starts.
  const Eigen::MatrixXd other = weights + Eigen::MatrixXd::Constant(weights.rows(),
                                                                     weights.cols(), 5.0);
  const Eigen::MatrixXd moved = model.Rollout(example.inputs, other);
  EXPECT_GT((moved - model.Rollout(example.inputs)).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_EQ(moved.row(0).transpose(),
            example.inputs.segment(model.layout().start().offset, model.layout().dims()));
}

TEST_F(TrainerTest, UnconstrainedTrainingLowersTheImitationLoss) {
  Model model = MakeModel(3);
  const TrainOptions options = SmallOptions(TrainMode::kUnconstrained);
  const SetMetrics untrained = Evaluate(model, avoid_, train_, options);
  const SetMetrics untrained_test = Evaluate(model, avoid_, test_, options);
  const TrainResult result = Train(&model, avoid_, train_, test_, options);
  ASSERT_TRUE(result.failure.empty()) << result.failure;
  std::printf("imitation: untrained %.6g (test %.6g), trained %.6g (test %.6g)\n",
              untrained.imitation, untrained_test.imitation, result.train.imitation,
              result.test.imitation);
  // Measured: 0.0735 -> 0.0043 on the training set, test set to 0.0096 (40 epochs).
  EXPECT_LT(result.train.imitation, 0.2 * untrained.imitation);
  EXPECT_LT(result.test.imitation, 0.5 * untrained_test.imitation);
  ExpectFinite(result.test);
  EXPECT_EQ(result.train.count, 8);
  EXPECT_EQ(result.test.count, 4);
  // The result's metrics are those of the trained model.
  ExpectSameMetrics(result.train, Evaluate(model, avoid_, train_, options));
  ASSERT_EQ(result.log.size(), 1u);
  EXPECT_EQ(result.log[0].epoch, options.epochs);
  ExpectSameMetrics(result.log[0].train, result.train);
}

TEST_F(TrainerTest, TrainModeLowersTheConstraintLossBelowUnconstrained) {
  const Model initial = MakeModel(4);
  Model unconstrained = initial, constrained = initial;
  TrainOptions options = SmallOptions(TrainMode::kUnconstrained);
  options.epochs = 150;
  const TrainResult free_result = Train(&unconstrained, avoid_, train_, test_, options);
  options.mode = TrainMode::kTrain;
  const TrainResult constrained_result = Train(&constrained, avoid_, train_, test_, options);
  ASSERT_TRUE(free_result.failure.empty()) << free_result.failure;
  ASSERT_TRUE(constrained_result.failure.empty()) << constrained_result.failure;
  std::printf("constraint (soft, exact, satisfied): unconstrained %.6g %.6g %.3g, train %.6g "
              "%.6g %.3g; imitation %.6g vs %.6g\n",
              free_result.train.constraint_soft, free_result.train.constraint_exact,
              free_result.train.satisfied, constrained_result.train.constraint_soft,
              constrained_result.train.constraint_exact, constrained_result.train.satisfied,
              free_result.train.imitation, constrained_result.train.imitation);
  // Measured (150 epochs): soft 0.0877 -> 0.0135, exact 0.0996 -> 0.0200, satisfied 0 ->
  // 0.125, imitation 7e-5 -> 0.025.
  // The demonstrations violate the specification, so imitating them does too.
  EXPECT_GT(free_result.train.constraint_exact, 0.0);
  EXPECT_LT(constrained_result.train.constraint_soft, 0.5 * free_result.train.constraint_soft);
  EXPECT_LT(constrained_result.train.constraint_exact, 0.5 * free_result.train.constraint_exact);
  EXPECT_GE(constrained_result.train.satisfied, free_result.train.satisfied);
  // The price: the motions leave the demonstrations.
  EXPECT_GT(constrained_result.train.imitation, free_result.train.imitation);
}

TEST_F(TrainerTest, AdversarialModeLogsEveryLogEveryEpochsAndTheLast) {
  Model model = MakeModel(5);
  TrainOptions options = SmallOptions(TrainMode::kAdversarial);
  options.epochs = 7;
  options.log_every = 3;
  std::vector<std::pair<int, int>> progress;
  const TrainResult result = Train(&model, avoid_, train_, test_, options,
                                   [&](int done, int total) { progress.push_back({done, total}); });
  ASSERT_TRUE(result.failure.empty()) << result.failure;
  ASSERT_EQ(result.log.size(), 3u);
  EXPECT_EQ(result.log[0].epoch, 3);
  EXPECT_EQ(result.log[1].epoch, 6);
  EXPECT_EQ(result.log[2].epoch, 7);
  for (const EpochLog& entry : result.log) {
    EXPECT_EQ(entry.train.count, 8);
    EXPECT_EQ(entry.test.count, 4);
    ExpectFinite(entry.train);
    ExpectFinite(entry.test);
  }
  EXPECT_LE(result.log[0].seconds, result.log[1].seconds);
  EXPECT_LE(result.log[1].seconds, result.log[2].seconds);
  EXPECT_LE(result.log[2].seconds, result.seconds);
  ExpectSameMetrics(result.log[2].train, result.train);
  ExpectSameMetrics(result.log[2].test, result.test);
  ASSERT_EQ(progress.size(), 7u);
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(progress[i].first, i + 1);
    EXPECT_EQ(progress[i].second, 7);
  }

  // log_every 1: one entry per epoch.
  Model again = MakeModel(5);
  options.log_every = 1;
  options.epochs = 4;
  EXPECT_EQ(Train(&again, avoid_, train_, {}, options).log.size(), 4u);
}

TEST_F(TrainerTest, BothAdversariesRunAndDiffer) {
  const Model initial = MakeModel(6);
  Model projected = initial, sampled = initial;
  TrainOptions options = SmallOptions(TrainMode::kAdversarial);
  options.epochs = 10;
  options.adversary = Adversary::kProjectedGradient;
  const TrainResult projected_result = Train(&projected, avoid_, train_, test_, options);
  options.adversary = Adversary::kRandomSample;
  const TrainResult sampled_result = Train(&sampled, avoid_, train_, test_, options);
  ASSERT_TRUE(projected_result.failure.empty()) << projected_result.failure;
  ASSERT_TRUE(sampled_result.failure.empty()) << sampled_result.failure;
  ExpectFinite(projected_result.train);
  ExpectFinite(sampled_result.train);
  EXPECT_TRUE(projected.network().parameters().allFinite());
  EXPECT_NE(projected.network().parameters(), sampled.network().parameters());
  EXPECT_NE(projected.network().parameters(), initial.network().parameters());
  std::printf("adversarial constraint (soft): projected %.6g, sampled %.6g\n",
              projected_result.train.constraint_soft, sampled_result.train.constraint_soft);
}

// Patrol's negation turns `p == o` into `p != o`, whose loss is flat (zeta at equality, else
// 0): the negated-loss search has no gradient and ends where its random start put it, so it
// trains exactly like the random draw. Ascending the spec's own loss moves the inputs.
TEST_F(TrainerTest, OnPatrolTheNegatedSearchIsTheRandomDrawAndAscentIsNot) {
  const std::string patrol = test_support::Spec(Task::kPatrol);
  const std::vector<Example> train = test_support::MakeExamples(Task::kPatrol, 8, 100, 21);
  const Model initial = MakeModel(6);
  TrainOptions options = SmallOptions(TrainMode::kAdversarial);
  options.epochs = 5;
  std::vector<Model> models(3, initial);
  const Adversary adversaries[] = {Adversary::kProjectedGradient, Adversary::kRandomSample,
                                   Adversary::kConstraintAscent};
  for (int i = 0; i < 3; ++i) {
    options.adversary = adversaries[i];
    const TrainResult result = Train(&models[i], patrol, train, {}, options);
    ASSERT_TRUE(result.failure.empty()) << result.failure;
  }
  EXPECT_EQ(models[0].network().parameters(), models[1].network().parameters());
  EXPECT_NE(models[2].network().parameters(), models[1].network().parameters());
}

TEST_F(TrainerTest, AdversarialTrainingLowersTheConstraintLossBelowUnconstrained) {
  const Model initial = MakeModel(7);
  Model unconstrained = initial, adversarial = initial;
  TrainOptions options = SmallOptions(TrainMode::kUnconstrained);
  options.epochs = 150;
  const TrainResult free_result = Train(&unconstrained, avoid_, train_, test_, options);
  options.mode = TrainMode::kAdversarial;
  const TrainResult adversarial_result = Train(&adversarial, avoid_, train_, test_, options);
  ASSERT_TRUE(adversarial_result.failure.empty()) << adversarial_result.failure;
  std::printf("constraint (soft): unconstrained train %.6g test %.6g, adversarial train %.6g "
              "test %.6g\n",
              free_result.train.constraint_soft, free_result.test.constraint_soft,
              adversarial_result.train.constraint_soft, adversarial_result.test.constraint_soft);
  // Measured (150 epochs): training set 0.0877 -> 0, test set 0.0846 -> 0.0263.
  EXPECT_LT(adversarial_result.train.constraint_soft, 0.5 * free_result.train.constraint_soft);
  EXPECT_LT(adversarial_result.test.constraint_soft, 0.5 * free_result.test.constraint_soft);
}

TEST_F(TrainerTest, TheSameSeedGivesABitIdenticalRun) {
  TrainOptions options = SmallOptions(TrainMode::kAdversarial);
  options.epochs = 6;
  options.log_every = 2;
  Model first = MakeModel(8), second = MakeModel(8), other_seed = MakeModel(8);
  const TrainResult a = Train(&first, avoid_, train_, test_, options);
  const TrainResult b = Train(&second, avoid_, train_, test_, options);
  EXPECT_EQ(first.network().parameters(), second.network().parameters());
  ExpectSameMetrics(a.train, b.train);
  ExpectSameMetrics(a.test, b.test);
  ASSERT_EQ(a.log.size(), b.log.size());
  for (size_t i = 0; i < a.log.size(); ++i) {
    EXPECT_EQ(a.log[i].epoch, b.log[i].epoch);
    ExpectSameMetrics(a.log[i].train, b.log[i].train);
    ExpectSameMetrics(a.log[i].test, b.log[i].test);
  }

  // Another seed: other shuffles and adversarial draws, another network.
  options.seed = 2;
  const TrainResult c = Train(&other_seed, avoid_, train_, test_, options);
  EXPECT_NE(first.network().parameters(), other_seed.network().parameters());
  EXPECT_NE(a.train.imitation, c.train.imitation);
}

TEST_F(TrainerTest, TheSameSeedGivesABitIdenticalRunInTheTrainMode) {
  const TrainOptions options = SmallOptions(TrainMode::kTrain);
  Model first = MakeModel(9), second = MakeModel(9);
  const TrainResult a = Train(&first, avoid_, train_, test_, options);
  const TrainResult b = Train(&second, avoid_, train_, test_, options);
  EXPECT_EQ(first.network().parameters(), second.network().parameters());
  ExpectSameMetrics(a.train, b.train);
  ExpectSameMetrics(a.test, b.test);
}

TEST_F(TrainerTest, WithZeroEpsilonTheAdversarialUpdateIsTheTrainModes) {
  // z = the true inputs: imitation + eta * constraint at the inputs, as in the train mode.
  // One batch of all examples, so the adversary's draws (which advance the generator) do not
  // change the batches; only the summation order differs.
  const Model initial = MakeModel(10);
  TrainOptions options = SmallOptions(TrainMode::kTrain);
  options.batch_size = 8;
  options.epochs = 20;
  options.epsilon = 0;
  Model train_mode = initial;
  const TrainResult reference = Train(&train_mode, avoid_, train_, test_, options);
  for (Adversary adversary : {Adversary::kProjectedGradient, Adversary::kRandomSample}) {
    Model adversarial = initial;
    options.mode = TrainMode::kAdversarial;
    options.adversary = adversary;
    const TrainResult result = Train(&adversarial, avoid_, train_, test_, options);
    const double difference =
        (adversarial.network().parameters() - train_mode.network().parameters()).cwiseAbs().maxCoeff();
    std::printf("epsilon 0, %s: max parameter difference %.3g, constraint %.10g vs %.10g\n",
                adversary == Adversary::kProjectedGradient ? "projected" : "sampled", difference,
                result.train.constraint_soft, reference.train.constraint_soft);
    EXPECT_LT(difference, 1e-8);  // measured: 1.4e-15
    EXPECT_NEAR(result.train.constraint_soft, reference.train.constraint_soft,
                1e-8 * reference.train.constraint_soft);
    EXPECT_NEAR(result.train.imitation, reference.train.imitation,
                1e-8 * reference.train.imitation);
  }
}

TEST_F(TrainerTest, NumericalTroubleEndsTrainingWithAFailure) {
  // An absurd learning rate drives the network's outputs, and so the rollouts, to infinity:
  // trainer.h promises a TrainResult with `failure` set, not an exception.
  for (TrainMode mode : {TrainMode::kUnconstrained, TrainMode::kTrain}) {
    SCOPED_TRACE(mode == TrainMode::kTrain ? "train mode" : "unconstrained");
    Model model = MakeModel(11);
    TrainOptions options = SmallOptions(mode);
    options.learning_rate = 1e200;
    options.epochs = 5;
    options.log_every = 1;
    TrainResult result;
    EXPECT_NO_THROW(result = Train(&model, avoid_, train_, test_, options));
    ExpectContainsAll(result.failure, {"non-finite", "epoch"});
  }
}

}  // namespace
}  // namespace ltldmp::learn::train
