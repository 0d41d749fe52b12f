// Tests of learn/train/imitation: both kinds of imitation loss on hand-computed cases, the
// analytic gradient of ImitationWithGradient against central finite differences, and the
// templated Imitation<ceres::Jet> against both.

#include "learn/train/imitation.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ltldmp::learn::train {
namespace {

using Jet = ceres::Jet<double, 1>;
using JetMatrix = Eigen::Matrix<Jet, Eigen::Dynamic, Eigen::Dynamic>;

Eigen::MatrixXd RandomMatrix(int rows, int cols, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uniform(-1, 1);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = uniform(rng);
  return m;
}

double Value(const Eigen::MatrixXd& rollout, const Eigen::MatrixXd& demonstration,
             ImitationLoss kind) {
  Eigen::MatrixXd unused;
  return ImitationWithGradient(rollout, demonstration, kind, &unused);
}

TEST(Imitation, SquaredIsTheMeanSquaredDistance) {
  Eigen::MatrixXd rollout(2, 2), demonstration(2, 2);
  rollout << 1, 2, 3, 4;
  demonstration << 1, 2, 0, 0;
  // Samples: distance 0 and 5; mean of squares (0 + 25) / 2.
  EXPECT_DOUBLE_EQ(Imitation<double>(rollout, demonstration, ImitationLoss::kSquared), 12.5);
  Eigen::MatrixXd gradient;
  EXPECT_DOUBLE_EQ(
      ImitationWithGradient(rollout, demonstration, ImitationLoss::kSquared, &gradient), 12.5);
  Eigen::MatrixXd expected(2, 2);
  expected << 0, 0, 3, 4;  // 2 / T * (rollout - demonstration)
  EXPECT_TRUE(gradient.isApprox(expected, 1e-15)) << gradient;
}

TEST(Imitation, MeanDistanceIsTheMeanEuclideanDistance) {
  Eigen::MatrixXd rollout(2, 2), demonstration(2, 2);
  rollout << 1, 2, 3, 4;
  demonstration << 1, 2, 0, 0;
  EXPECT_DOUBLE_EQ(Imitation<double>(rollout, demonstration, ImitationLoss::kMeanDistance), 2.5);
  Eigen::MatrixXd gradient;
  EXPECT_DOUBLE_EQ(
      ImitationWithGradient(rollout, demonstration, ImitationLoss::kMeanDistance, &gradient),
      2.5);
  Eigen::MatrixXd expected(2, 2);
  // The matching sample has no gradient; the other one the unit direction / T.
  expected << 0, 0, 0.3, 0.4;
  EXPECT_TRUE(gradient.isApprox(expected, 1e-15)) << gradient;
  EXPECT_TRUE(gradient.allFinite());
}

TEST(Imitation, OneDimensionalCase) {
  Eigen::MatrixXd rollout(3, 1), demonstration = Eigen::MatrixXd::Zero(3, 1);
  rollout << 1, -2, 0.5;
  EXPECT_DOUBLE_EQ(Imitation<double>(rollout, demonstration, ImitationLoss::kSquared), 1.75);
  EXPECT_DOUBLE_EQ(Imitation<double>(rollout, demonstration, ImitationLoss::kMeanDistance),
                   3.5 / 3);
  Eigen::MatrixXd gradient;
  ImitationWithGradient(rollout, demonstration, ImitationLoss::kMeanDistance, &gradient);
  EXPECT_TRUE(gradient.isApprox(Eigen::Vector3d(1, -1, 1) / 3, 1e-15)) << gradient;
}

TEST(Imitation, IdenticalMotionsHaveZeroLossAndGradient) {
  std::mt19937_64 rng(3);
  const Eigen::MatrixXd motion = RandomMatrix(7, 3, rng);
  for (ImitationLoss kind : {ImitationLoss::kSquared, ImitationLoss::kMeanDistance}) {
    Eigen::MatrixXd gradient = Eigen::MatrixXd::Constant(2, 2, 9);  // overwritten and resized
    EXPECT_EQ(ImitationWithGradient(motion, motion, kind, &gradient), 0.0);
    EXPECT_EQ(gradient, Eigen::MatrixXd::Zero(7, 3));
    EXPECT_EQ(Imitation<double>(motion, motion, kind), 0.0);
  }
}

TEST(Imitation, TemplatedValueEqualsTheValueWithGradient) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::MatrixXd rollout = RandomMatrix(1 + trial, 1 + trial % 3, rng);
    const Eigen::MatrixXd demonstration = RandomMatrix(1 + trial, 1 + trial % 3, rng);
    for (ImitationLoss kind : {ImitationLoss::kSquared, ImitationLoss::kMeanDistance}) {
      const double reference = Value(rollout, demonstration, kind);
      EXPECT_NEAR(Imitation<double>(rollout, demonstration, kind), reference,
                  1e-14 * reference);
    }
  }
}

TEST(Imitation, GradientMatchesCentralDifferences) {
  std::mt19937_64 rng(7);
  const double h = 1e-6;
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::MatrixXd rollout = RandomMatrix(5 + trial, 2 + trial % 2, rng);
    const Eigen::MatrixXd demonstration = RandomMatrix(5 + trial, 2 + trial % 2, rng);
    for (ImitationLoss kind : {ImitationLoss::kSquared, ImitationLoss::kMeanDistance}) {
      Eigen::MatrixXd gradient;
      ImitationWithGradient(rollout, demonstration, kind, &gradient);
      ASSERT_EQ(gradient.rows(), rollout.rows());
      ASSERT_EQ(gradient.cols(), rollout.cols());
      for (Eigen::Index k = 0; k < rollout.size(); ++k) {
        Eigen::MatrixXd plus = rollout, minus = rollout;
        plus.data()[k] += h;
        minus.data()[k] -= h;
        const double numeric =
            (Value(plus, demonstration, kind) - Value(minus, demonstration, kind)) / (2 * h);
        EXPECT_NEAR(gradient.data()[k], numeric, 1e-8)
            << "trial " << trial << " entry " << k
            << (kind == ImitationLoss::kSquared ? " squared" : " mean distance");
      }
    }
  }
}

TEST(Imitation, JetDerivativesEqualTheAnalyticGradient) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::MatrixXd rollout = RandomMatrix(6, 2, rng);
    Eigen::MatrixXd demonstration = RandomMatrix(6, 2, rng);
    demonstration.row(2) = rollout.row(2);  // one exact match: no derivative there
    for (ImitationLoss kind : {ImitationLoss::kSquared, ImitationLoss::kMeanDistance}) {
      Eigen::MatrixXd gradient;
      const double value = ImitationWithGradient(rollout, demonstration, kind, &gradient);
      for (Eigen::Index k = 0; k < rollout.size(); ++k) {
        JetMatrix jets = rollout.cast<Jet>();
        jets.data()[k].v[0] = 1.0;
        const Jet loss = Imitation<Jet>(jets, demonstration, kind);
        EXPECT_NEAR(loss.a, value, 1e-14 * value);
        ASSERT_TRUE(std::isfinite(loss.v[0])) << "entry " << k;
        EXPECT_NEAR(loss.v[0], gradient.data()[k], 1e-14) << "trial " << trial << " entry " << k;
      }
    }
  }
}

}  // namespace
}  // namespace ltldmp::learn::train
