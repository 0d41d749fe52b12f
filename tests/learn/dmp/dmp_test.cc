#include "learn/dmp/dmp.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "base/input_error.h"
#include "tests/support/error_message.h"

namespace ltldmp::learn::dmp {
namespace {

using ::ltldmp::test::ThrowMessage;

constexpr int kNumTrials = 50;

Eigen::MatrixXd RandomMatrix(int rows, int cols, double scale, std::mt19937_64* rng) {
  std::normal_distribution<double> normal(0.0, scale);
  Eigen::MatrixXd m(rows, cols);
  for (int i = 0; i < m.size(); ++i) m.data()[i] = normal(*rng);
  return m;
}

// A smooth demonstration from (0.05, 0.02) to (0.95, 0.97) bending upwards.
Eigen::MatrixXd SmoothDemonstration(int samples) {
  Eigen::MatrixXd demo(samples, 2);
  for (int t = 0; t < samples; ++t) {
    const double s = t / (samples - 1.0);
    demo(t, 0) = 0.05 + 0.9 * s;
    demo(t, 1) = 0.02 + 0.95 * s + 0.2 * std::sin(M_PI * s);
  }
  return demo;
}

TEST(DmpOptions, ValidateNamesTheBadField) {
  DmpOptions options;
  options.basis = 1;
  EXPECT_NE(ThrowMessage<base::InputError>([&] { options.Validate(); }).find("DmpOptions.basis"),
            std::string::npos);
  options = DmpOptions();
  options.dt = -0.01;
  EXPECT_NE(ThrowMessage<base::InputError>([&] { options.Validate(); }).find("DmpOptions.dt"),
            std::string::npos);
  options = DmpOptions();
  options.alpha_x = 200;  // alpha_x * dt = 2: the canonical system would flip sign
  EXPECT_NE(ThrowMessage<base::InputError>([&] { Dmp dmp(options); }).find("overshoot"),
            std::string::npos);
}

TEST(Dmp, BasisCentresAndWidthsFollowTheAuthorsFormula) {
  const Dmp dmp;
  ASSERT_EQ(dmp.centers().size(), 30);
  EXPECT_DOUBLE_EQ(dmp.centers()(0), 1.0);
  EXPECT_DOUBLE_EQ(dmp.centers()(29), std::exp(-5.0));
  const double spacing = 0.55 * (dmp.centers()(1) - dmp.centers()(0));
  EXPECT_DOUBLE_EQ(dmp.widths()(0), 1.0 / (spacing * spacing));
  EXPECT_DOUBLE_EQ(dmp.widths()(29), dmp.widths()(28));
  EXPECT_DOUBLE_EQ(dmp.phase()(0), 1.0);
  EXPECT_NEAR(dmp.phase()(99), std::pow(1 - 5 * 0.01, 99), 1e-15);
}

// The affine form Y = a y0^T + b g^T + B W S is the Euler integration, to rounding.
TEST(Dmp, AffineRolloutEqualsStepByStepIntegration) {
  std::mt19937_64 rng(7);
  for (DmpForm form : {DmpForm::kModified, DmpForm::kIjspeert}) {
    DmpOptions options;
    options.form = form;
    const Dmp dmp(options);
    for (int trial = 0; trial < kNumTrials; ++trial) {
      const int dims = 1 + trial % 6;
      const Eigen::VectorXd y0 = RandomMatrix(dims, 1, 1.0, &rng);
      const Eigen::VectorXd g = RandomMatrix(dims, 1, 1.0, &rng);
      const Eigen::MatrixXd weights = RandomMatrix(30, dims, 5.0, &rng);
      const Eigen::MatrixXd affine = dmp.Rollout<double>(y0, g, weights);
      const Eigen::MatrixXd integrated = dmp.Integrate(y0, g, weights);
      const double scale = 1.0 + integrated.cwiseAbs().maxCoeff();
      EXPECT_LT((affine - integrated).cwiseAbs().maxCoeff(), 1e-12 * scale);
      EXPECT_EQ(affine.row(0), y0.transpose());
    }
  }
}

TEST(Dmp, MotionConvergesToTheGoal) {
  std::mt19937_64 rng(11);
  for (DmpForm form : {DmpForm::kModified, DmpForm::kIjspeert}) {
    DmpOptions options;
    options.form = form;
    options.samples = 400;  // 4 s: the phase has decayed and the spring-damper settled
    const Dmp dmp(options);
    for (int trial = 0; trial < kNumTrials; ++trial) {
      const Eigen::VectorXd y0 = RandomMatrix(3, 1, 1.0, &rng);
      const Eigen::VectorXd g = RandomMatrix(3, 1, 1.0, &rng);
      const Eigen::MatrixXd weights = RandomMatrix(30, 3, 1.0, &rng);
      const Eigen::MatrixXd rollout = dmp.Rollout<double>(y0, g, weights);
      EXPECT_LT((rollout.bottomRows(1).transpose() - g).norm(), 1e-3)
          << "form " << static_cast<int>(form) << " trial " << trial;
    }
  }
}

TEST(Dmp, ZeroWeightsGiveAStraightApproachWithoutOvershoot) {
  const Dmp dmp;
  Eigen::VectorXd y0(1), g(1);
  y0 << 0.0;
  g << 1.0;
  const Eigen::MatrixXd rollout = dmp.Rollout<double>(y0, g, Eigen::MatrixXd::Zero(30, 1));
  for (int t = 1; t < rollout.rows(); ++t) {
    EXPECT_GE(rollout(t, 0), rollout(t - 1, 0) - 1e-12);  // monotone
    EXPECT_LE(rollout(t, 0), 1.0 + 1e-12);                // critically damped: no overshoot
  }
}

// A smooth demonstration is reproduced closely. Least squares is the optimum over the
// rollout's samples; the bound is what the T = 100 rollout (which has not fully settled at
// its last sample) allows: measured 2.2e-3 (least squares) and 7.1e-3 (LWR) at worst.
TEST(Dmp, FittedSmoothDemonstrationIsReproduced) {
  for (DmpForm form : {DmpForm::kModified, DmpForm::kIjspeert}) {
    DmpOptions options;
    options.form = form;
    const Dmp dmp(options);
    const Eigen::MatrixXd demo = SmoothDemonstration(100);
    const Eigen::VectorXd y0 = demo.row(0).transpose();
    const Eigen::VectorXd g = demo.row(99).transpose();
    const Eigen::MatrixXd least_squares = dmp.Rollout<double>(y0, g, dmp.FitLeastSquares(demo));
    const Eigen::MatrixXd lwr = dmp.Rollout<double>(y0, g, dmp.FitLocallyWeighted(demo));
    EXPECT_LT((least_squares - demo).rowwise().norm().maxCoeff(), 3e-3);
    EXPECT_LT((lwr - demo).rowwise().norm().maxCoeff(), 1e-2);
    // Least squares is optimal for the squared imitation loss.
    EXPECT_LE((least_squares - demo).squaredNorm(), (lwr - demo).squaredNorm());
  }
}

// Without a ridge the fit solves the normal equations: the residual of the rollout is
// orthogonal to every basis response, so no weight change lowers the squared loss.
TEST(Dmp, LeastSquaresFitSatisfiesTheNormalEquations) {
  std::mt19937_64 rng(5);
  for (DmpForm form : {DmpForm::kModified, DmpForm::kIjspeert}) {
    DmpOptions options;
    options.form = form;
    const Dmp dmp(options);
    for (int trial = 0; trial < 10; ++trial) {
      Eigen::MatrixXd demo = SmoothDemonstration(100) + RandomMatrix(100, 2, 0.01, &rng);
      const Eigen::VectorXd y0 = demo.row(0).transpose();
      const Eigen::VectorXd g = demo.row(99).transpose();
      const Eigen::MatrixXd residual =
          dmp.Rollout<double>(y0, g, dmp.FitLeastSquares(demo, 0.0)) - demo;
      const Eigen::MatrixXd normal = dmp.basis_response().transpose() * residual;
      EXPECT_LT(normal.norm(), 1e-9 * dmp.basis_response().norm() * residual.norm());
    }
  }
}

// d/dW, d/dy0 and d/dg of L = sum(C .* Y) for a random C, against central differences.
TEST(Dmp, AdjointMatchesFiniteDifferences) {
  std::mt19937_64 rng(13);
  for (DmpForm form : {DmpForm::kModified, DmpForm::kIjspeert}) {
    DmpOptions options;
    options.form = form;
    const Dmp dmp(options);
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::VectorXd y0 = RandomMatrix(3, 1, 1.0, &rng);
      const Eigen::VectorXd g = RandomMatrix(3, 1, 1.0, &rng);
      const Eigen::MatrixXd weights = RandomMatrix(30, 3, 1.0, &rng);
      const Eigen::MatrixXd c = RandomMatrix(100, 3, 1.0, &rng);
      auto loss = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                      const Eigen::MatrixXd& w) {
        return (c.array() * dmp.Rollout<double>(a, b, w).array()).sum();
      };
      Eigen::MatrixXd d_weights;
      Eigen::VectorXd d_y0, d_g;
      dmp.RolloutAdjoint(y0, g, weights, c, &d_weights, &d_y0, &d_g);
      const double h = 1e-6;
      for (int i = 0; i < weights.size(); ++i) {
        Eigen::MatrixXd plus = weights, minus = weights;
        plus.data()[i] += h;
        minus.data()[i] -= h;
        const double fd = (loss(y0, g, plus) - loss(y0, g, minus)) / (2 * h);
        EXPECT_NEAR(d_weights.data()[i], fd, 1e-6 * (1 + std::abs(fd)));
      }
      for (int d = 0; d < 3; ++d) {
        Eigen::VectorXd plus = y0, minus = y0;
        plus(d) += h;
        minus(d) -= h;
        const double fd_y0 = (loss(plus, g, weights) - loss(minus, g, weights)) / (2 * h);
        EXPECT_NEAR(d_y0(d), fd_y0, 1e-6 * (1 + std::abs(fd_y0)));
        plus = g;
        minus = g;
        plus(d) += h;
        minus(d) -= h;
        const double fd_g = (loss(y0, plus, weights) - loss(y0, minus, weights)) / (2 * h);
        EXPECT_NEAR(d_g(d), fd_g, 1e-6 * (1 + std::abs(fd_g)));
      }
    }
  }
}

TEST(Dmp, JetRolloutCarriesExactDerivatives) {
  using Jet = ceres::Jet<double, 1>;
  std::mt19937_64 rng(17);
  const Dmp dmp;
  const Eigen::VectorXd y0 = RandomMatrix(2, 1, 1.0, &rng);
  const Eigen::VectorXd g = RandomMatrix(2, 1, 1.0, &rng);
  const Eigen::MatrixXd weights = RandomMatrix(30, 2, 1.0, &rng);
  Dmp::Matrix<Jet> jet_weights = weights.cast<Jet>();
  jet_weights(4, 1).v[0] = 1.0;  // d/d w_{4,1}
  const Dmp::Matrix<Jet> rollout =
      dmp.Rollout<Jet>(y0.cast<Jet>(), g.cast<Jet>(), jet_weights);
  for (int t = 0; t < 100; ++t) {
    EXPECT_NEAR(rollout(t, 1).v[0], dmp.basis_response()(t, 4), 1e-14);
    EXPECT_EQ(rollout(t, 0).v[0], 0.0);
    EXPECT_NEAR(rollout(t, 1).a, dmp.Rollout<double>(y0, g, weights)(t, 1), 1e-14);
  }
}

TEST(Dmp, BadShapesAreRejectedWithTheSizes) {
  const Dmp dmp;
  const Eigen::VectorXd y0 = Eigen::VectorXd::Zero(2);
  const std::string message = ThrowMessage<base::InputError>(
      [&] { dmp.Rollout<double>(y0, y0, Eigen::MatrixXd::Zero(29, 2)); });
  EXPECT_NE(message.find("expected weights 30 x D"), std::string::npos) << message;
  EXPECT_NE(message.find("got weights 29 x 2"), std::string::npos) << message;
  const std::string fit =
      ThrowMessage<base::InputError>([&] { dmp.FitLeastSquares(Eigen::MatrixXd::Zero(50, 2)); });
  EXPECT_NE(fit.find("expected a demonstration of 100 samples"), std::string::npos) << fit;
  Eigen::MatrixXd nan_demo = Eigen::MatrixXd::Zero(100, 2);
  nan_demo(3, 1) = std::nan("");
  EXPECT_NE(
      ThrowMessage<base::InputError>([&] { dmp.FitLocallyWeighted(nan_demo); }).find("non-finite"),
      std::string::npos);
}

}  // namespace
}  // namespace ltldmp::learn::dmp
