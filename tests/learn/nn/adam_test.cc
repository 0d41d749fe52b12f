#include "learn/nn/adam.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "base/input_error.h"
#include "learn/nn/mlp.h"
#include "tests/support/error_message.h"

namespace ltldmp::learn::nn {
namespace {

using ::ltldmp::test::ExpectContainsAll;
using ::ltldmp::test::ThrowMessage;

std::string ValidateMessage(const AdamOptions& options) {
  return ThrowMessage<base::InputError>([&] { options.Validate(); });
}

TEST(AdamOptions, ValidateNamesTheBadField) {
  EXPECT_NO_THROW(AdamOptions().Validate());
  AdamOptions options;
  options.learning_rate = 0;
  ExpectContainsAll(ValidateMessage(options),
                    {"AdamOptions.learning_rate", "expected a finite number > 0", "got 0"});
  options.learning_rate = std::numeric_limits<double>::quiet_NaN();
  ExpectContainsAll(ValidateMessage(options), {"AdamOptions.learning_rate", "got nan"});
  options = AdamOptions();
  options.beta1 = 1;
  ExpectContainsAll(ValidateMessage(options),
                    {"AdamOptions.beta1", "expected a number in [0, 1)", "got 1"});
  options = AdamOptions();
  options.beta2 = -0.5;
  ExpectContainsAll(ValidateMessage(options), {"AdamOptions.beta2", "got -0.5"});
  options = AdamOptions();
  options.epsilon = 0;
  ExpectContainsAll(ValidateMessage(options), {"AdamOptions.epsilon", "got 0"});
  ExpectContainsAll(ThrowMessage<base::InputError>([&] { Adam adam(options); }),
                    {"AdamOptions.epsilon"});
}

TEST(Adam, DefaultsAreTorchs) {
  const AdamOptions options;
  EXPECT_EQ(options.learning_rate, 1e-3);
  EXPECT_EQ(options.beta1, 0.9);
  EXPECT_EQ(options.beta2, 0.999);
  EXPECT_EQ(options.epsilon, 1e-8);
}

// Three steps on p = (1, -2) with lr = 0.1, beta1 = 0.9, beta2 = 0.999, eps = 1e-8 and the
// gradient sequence g1 = (0.5, -1), g2 = (-0.25, 2), g3 = (1, 0). By the formula
//   m_t = 0.9 m + 0.1 g,  v_t = 0.999 v + 0.001 g^2,
//   p_t = p - 0.1 * (m_t / (1 - 0.9^t)) / (sqrt(v_t / (1 - 0.999^t)) + 1e-8):
// t = 1: m = (0.05, -0.1), v = (0.00025, 0.001), m_hat = g, v_hat = g^2, so
//        p = p - 0.1 g / (|g| + 1e-8) = (1 - 0.05 / 0.50000001, -2 + 0.1 / 1.00000001)
//          = (0.900000002, -1.90000001) to 9 digits;
// t = 2: m = (0.02, 0.11), v = (0.00031225, 0.004999),
//        m_hat = m / 0.19, v_hat = v / 0.001999;
// t = 3: m = (0.118, 0.099), v = (0.00131193775, 0.004994001),
//        m_hat = m / 0.271, v_hat = v / 0.002997001.
// The p values below were evaluated from these expressions in 50-digit decimal arithmetic.
TEST(Adam, MatchesAHandComputedThreeStepSequence) {
  AdamOptions options;
  options.learning_rate = 0.1;
  Adam adam(options);
  Eigen::Vector2d p(1.0, -2.0);
  const Eigen::Vector2d g[3] = {{0.5, -1.0}, {-0.25, 2.0}, {1.0, 0.0}};
  const Eigen::Vector2d expected[3] = {
      {0.90000000199999996000, -1.9000000009999999900},
      {0.87336629870784616256, -1.9366103534720750882},
      {0.80755513967708961557, -1.9649102620009305485},
  };
  for (int t = 0; t < 3; ++t) {
    adam.Step(g[t], p);
    EXPECT_EQ(adam.step_count(), t + 1);
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(p[i], expected[t][i], 1e-14) << "step " << t + 1 << " parameter " << i;
    }
  }
  EXPECT_NEAR(adam.first_moment()[0], 0.118, 1e-16);
  EXPECT_NEAR(adam.first_moment()[1], 0.099, 1e-16);
  EXPECT_NEAR(adam.second_moment()[0], 0.00131193775, 1e-17);
  EXPECT_NEAR(adam.second_moment()[1], 0.004994001, 1e-17);
}

TEST(Adam, SmallBeta1FollowsTheSameFormula) {
  // beta1 < 0.5 takes torch's other lerp branch; the moments are still the EMA.
  AdamOptions options;
  options.beta1 = 0.3;
  Adam adam(options);
  Eigen::Vector2d p(0, 0);
  adam.Step(Eigen::Vector2d(1.0, -3.0), p);
  adam.Step(Eigen::Vector2d(2.0, 0.5), p);
  EXPECT_NEAR(adam.first_moment()[0], 0.3 * 0.7 * 1.0 + 0.7 * 2.0, 1e-15);
  EXPECT_NEAR(adam.first_moment()[1], 0.3 * 0.7 * -3.0 + 0.7 * 0.5, 1e-15);
}

TEST(Adam, StepOnAnMlpEqualsTheFlatStep) {
  // A 1 -> 1 network has two parameters, W (1 x 1) and b.
  std::mt19937_64 rng(4);
  Mlp mlp(MlpShape{1, {}, 1}, rng);
  ASSERT_EQ(mlp.ParameterCount(), 2);
  Eigen::VectorXd flat = mlp.parameters();
  Adam on_mlp, on_flat;
  Workspace workspace;
  Gradients gradients;
  for (int t = 0; t < 5; ++t) {
    const Eigen::MatrixXd x = Eigen::MatrixXd::Constant(1, 3, 0.5 + t);
    mlp.Forward(x, &workspace);
    mlp.Backward(&workspace, workspace.outputs(), &gradients);
    on_mlp.Step(gradients, &mlp);
    on_flat.Step(gradients.flat(), flat);
    EXPECT_EQ(mlp.parameters(), flat);
  }
}

// Regression of y = sin(2 x0) + 0.5 x1^2 on 64 points of [-1, 1]^2 with a 2 -> 16 -> 16 -> 1
// network, mean squared error, full-batch Adam with lr 0.01.
struct RegressionRun {
  double initial_loss = 0;
  double final_loss = 0;
  Eigen::VectorXd parameters;
};

RegressionRun TrainRegression(int steps) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> uniform(-1, 1);
  const int n = 64;
  Eigen::MatrixXd x(2, n), y(1, n);
  for (int j = 0; j < n; ++j) {
    x(0, j) = uniform(rng);
    x(1, j) = uniform(rng);
    y(0, j) = std::sin(2 * x(0, j)) + 0.5 * x(1, j) * x(1, j);
  }
  Mlp mlp(MlpShape{2, {16, 16}, 1}, rng);
  AdamOptions options;
  options.learning_rate = 0.01;
  Adam adam(options);
  Workspace workspace;
  Gradients gradients;
  Eigen::MatrixXd d_outputs(1, n);
  RegressionRun run;
  for (int step = 0; step <= steps; ++step) {
    d_outputs = mlp.Forward(x, &workspace) - y;
    const double loss = d_outputs.squaredNorm() / n;
    if (step == 0) run.initial_loss = loss;
    run.final_loss = loss;
    if (step == steps) break;
    d_outputs *= 2.0 / n;
    mlp.Backward(&workspace, d_outputs, &gradients);
    adam.Step(gradients, &mlp);
  }
  run.parameters = mlp.parameters();
  return run;
}

TEST(Adam, MinimisesASmallRegressionProblem) {
  const RegressionRun run = TrainRegression(1500);
  // The targets have variance about 0.25 and the untrained network is far off; after 1500
  // steps the fit is good to a mean squared error below 2e-3 (about 1e-4 observed).
  EXPECT_GT(run.initial_loss, 0.1);
  EXPECT_LT(run.final_loss, 2e-3);
  EXPECT_LT(run.final_loss, run.initial_loss / 100);
}

TEST(Adam, TrainingIsBitReproducible) {
  const RegressionRun a = TrainRegression(50), b = TrainRegression(50);
  EXPECT_EQ(a.parameters, b.parameters);
  EXPECT_EQ(a.final_loss, b.final_loss);
}

TEST(Adam, RejectsBadStepsAndLeavesEverythingUnchanged) {
  Adam adam;
  Eigen::Vector3d p(1, 2, 3);
  ExpectContainsAll(ThrowMessage<base::InputError>([&] { adam.Step(Eigen::Vector2d(1, 1), p); }),
                    {"Adam::Step", "expected 3 entries", "got 2"});
  adam.Step(Eigen::Vector3d(1, 1, 1), p);
  const Eigen::Vector3d after_one = p;
  Eigen::Vector2d q(0, 0);
  ExpectContainsAll(ThrowMessage<base::InputError>([&] { adam.Step(Eigen::Vector2d(1, 1), q); }),
                    {"expected 3 entries (the size at the first step)", "got 2"});
  Eigen::Vector3d bad(0, std::numeric_limits<double>::quiet_NaN(), 0);
  ExpectContainsAll(ThrowMessage<base::InputError>([&] { adam.Step(bad, p); }),
                    {"expected finite values", "got nan", "index 1"});
  EXPECT_EQ(adam.step_count(), 1);
  EXPECT_EQ(p, after_one);

  std::mt19937_64 rng(1);
  Mlp mlp(MlpShape{2, {3}, 1}, rng);
  const Gradients wrong(MlpShape{2, {4}, 1});
  ExpectContainsAll(ThrowMessage<base::InputError>([&] { adam.Step(wrong, &mlp); }),
                    {"expected the network's shape 2 -> 3 -> 1", "got 2 -> 4 -> 1"});
  ExpectContainsAll(ThrowMessage<base::InputError>([&] { adam.Step(Gradients(), &mlp); }),
                    {"got an empty set"});
  ExpectContainsAll(ThrowMessage<base::InputError>([&] { adam.Step(wrong, nullptr); }),
                    {"null network"});
}

TEST(Adam, ResetStartsAfresh) {
  Adam adam;
  Eigen::Vector2d p(0, 0);
  adam.Step(Eigen::Vector2d(1, 2), p);
  adam.Reset();
  EXPECT_EQ(adam.step_count(), 0);
  EXPECT_EQ(adam.first_moment().size(), 0);
  Eigen::Vector3d q(0, 0, 0);  // a new size is fine after Reset
  adam.Step(Eigen::Vector3d(1, -1, 0), q);
  // First step: -lr * g / (|g| + eps), and exactly 0 where g is 0.
  EXPECT_NEAR(q[0], -1e-3 / (1 + 1e-8), 1e-18);
  EXPECT_NEAR(q[1], 1e-3 / (1 + 1e-8), 1e-18);
  EXPECT_EQ(q[2], 0);
}

}  // namespace
}  // namespace ltldmp::learn::nn
