#include "sim/robot/joint_spline.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "base/input_error.h"

namespace ltldmp::sim {
namespace {

using ::testing::HasSubstr;

constexpr int kTrials = 50;

// K knots at random increasing times (gaps 0.01..0.2 s) with random joint values in [-2, 2].
JointSpline RandomSpline(std::mt19937_64& rng, int k, int joints) {
  std::uniform_real_distribution<double> gap(0.01, 0.2), value(-2.0, 2.0);
  Eigen::VectorXd times(k);
  Eigen::MatrixXd knots(k, joints);
  double t = value(rng);
  for (int i = 0; i < k; ++i) {
    times(i) = t;
    t += gap(rng);
    for (int j = 0; j < joints; ++j) knots(i, j) = value(rng);
  }
  return JointSpline(times, knots);
}

TEST(JointSpline, PassesThroughEveryKnot) {
  std::mt19937_64 rng(1);
  for (int trial = 0; trial < kTrials; ++trial) {
    const JointSpline spline = RandomSpline(rng, 2 + trial % 20, 7);
    for (Eigen::Index i = 0; i < spline.times().size(); ++i) {
      const JointSetpoint s = spline.Evaluate(spline.times()(i));
      EXPECT_LT((s.q - spline.knots().row(i).transpose()).cwiseAbs().maxCoeff(), 1e-12)
          << "trial " << trial << " knot " << i;
    }
  }
}

TEST(JointSpline, StartsAndEndsAtRest) {
  std::mt19937_64 rng(2);
  for (int trial = 0; trial < kTrials; ++trial) {
    const JointSpline spline = RandomSpline(rng, 2 + trial % 20, 3);
    const Eigen::VectorXd& t = spline.times();
    // 1e-9 s inside the ends the velocity is at most 1e-9 * |qdd| (plus rounding).
    const double bound = 2e-9 * spline.knot_accelerations().cwiseAbs().maxCoeff() + 1e-9;
    EXPECT_LT(spline.Evaluate(t(0) + 1e-9).qd.cwiseAbs().maxCoeff(), bound);
    EXPECT_LT(spline.Evaluate(t(t.size() - 1) - 1e-9).qd.cwiseAbs().maxCoeff(), bound);
    // Outside the knots it holds the ends.
    const JointSetpoint before = spline.Evaluate(t(0) - 1.0);
    const JointSetpoint after = spline.Evaluate(t(t.size() - 1) + 1.0);
    EXPECT_EQ(before.q, spline.knots().row(0).transpose());
    EXPECT_EQ(after.q, spline.knots().row(t.size() - 1).transpose());
    EXPECT_EQ(after.qd.squaredNorm() + after.qdd.squaredNorm(), 0.0);
  }
}

TEST(JointSpline, VelocityAndAccelerationAreContinuousAtTheKnots) {
  std::mt19937_64 rng(3);
  constexpr double kEps = 1e-9;
  for (int trial = 0; trial < kTrials; ++trial) {
    const JointSpline spline = RandomSpline(rng, 3 + trial % 20, 7);
    const Eigen::MatrixXd& m = spline.knot_accelerations();
    const Eigen::VectorXd& times = spline.times();
    // Over 2 kEps the velocity moves by at most 2 kEps max|qdd| and the acceleration by
    // 2 kEps max|jerk|; a jump would be of the order of the values themselves.
    double jerk = 0.0;
    for (Eigen::Index i = 0; i + 1 < times.size(); ++i) {
      jerk = std::max(jerk, (m.row(i + 1) - m.row(i)).cwiseAbs().maxCoeff() /
                                (times(i + 1) - times(i)));
    }
    const double qd_bound = 4 * kEps * m.cwiseAbs().maxCoeff() + 1e-9;
    const double qdd_bound = 4 * kEps * jerk + 1e-6 * (1 + m.cwiseAbs().maxCoeff());
    for (Eigen::Index i = 1; i + 1 < times.size(); ++i) {
      const double t = times(i);
      const JointSetpoint left = spline.Evaluate(t - kEps);
      const JointSetpoint right = spline.Evaluate(t + kEps);
      EXPECT_LT((left.qd - right.qd).cwiseAbs().maxCoeff(), qd_bound) << "knot " << i;
      EXPECT_LT((left.qdd - right.qdd).cwiseAbs().maxCoeff(), qdd_bound) << "knot " << i;
    }
  }
}

TEST(JointSpline, DerivativesMatchCentralDifferences) {
  std::mt19937_64 rng(4);
  constexpr double kH = 1e-6;
  for (int trial = 0; trial < kTrials; ++trial) {
    const JointSpline spline = RandomSpline(rng, 2 + trial % 20, 4);
    const Eigen::VectorXd& times = spline.times();
    std::uniform_real_distribution<double> when(times(0) + 2 * kH, times(times.size() - 1) - 2 * kH);
    for (int k = 0; k < 20; ++k) {
      const double t = when(rng);
      const JointSetpoint s = spline.Evaluate(t);
      const JointSetpoint plus = spline.Evaluate(t + kH);
      const JointSetpoint minus = spline.Evaluate(t - kH);
      const Eigen::VectorXd qd = (plus.q - minus.q) / (2 * kH);
      const Eigen::VectorXd qdd = (plus.qd - minus.qd) / (2 * kH);
      EXPECT_LT((qd - s.qd).cwiseAbs().maxCoeff(), 1e-4 * (1 + s.qd.norm()));
      EXPECT_LT((qdd - s.qdd).cwiseAbs().maxCoeff(), 1e-3 * (1 + s.qdd.norm()));
    }
  }
}

TEST(JointSpline, ReproducesACubicThatStartsAndEndsAtRest) {
  // y = 3 t^2 - 2 t^3 on [0, 1] is a cubic with zero end slopes: every clamped cubic spline
  // through its samples is the cubic itself, whatever the knots.
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < kTrials; ++trial) {
    const int k = 2 + trial % 15;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<double> inner(static_cast<size_t>(k - 2));
    for (double& v : inner) v = u(rng);
    std::sort(inner.begin(), inner.end());
    Eigen::VectorXd times(k);
    times(0) = 0.0;
    times(k - 1) = 1.0;
    for (int i = 1; i + 1 < k; ++i) times(i) = inner[static_cast<size_t>(i - 1)];
    bool distinct = true;
    for (int i = 1; i < k; ++i) distinct = distinct && times(i) > times(i - 1) + 1e-6;
    if (!distinct) continue;
    Eigen::MatrixXd knots(k, 1);
    for (int i = 0; i < k; ++i) knots(i, 0) = 3 * times(i) * times(i) - 2 * std::pow(times(i), 3);
    const JointSpline spline(times, knots);
    for (double t = 0.01; t < 1.0; t += 0.0537) {
      const JointSetpoint s = spline.Evaluate(t);
      EXPECT_NEAR(s.q(0), 3 * t * t - 2 * t * t * t, 1e-10);
      EXPECT_NEAR(s.qd(0), 6 * t - 6 * t * t, 1e-9);
      EXPECT_NEAR(s.qdd(0), 6 - 12 * t, 1e-8);
    }
  }
}

TEST(JointSpline, BadKnotsAreRejectedWithTheirIndex) {
  Eigen::VectorXd times(3);
  times << 0.0, 0.1, 0.1;
  Eigen::MatrixXd knots = Eigen::MatrixXd::Zero(3, 2);
  EXPECT_THAT([&] { JointSpline(times, knots); },
              ::testing::ThrowsMessage<base::InputError>(
                  HasSubstr("knot 2: expected a time after 0.1 s, got 0.1 s")));
  EXPECT_THAT(
      [&] { JointSpline(times.head(1), knots.topRows(1)); },
      ::testing::ThrowsMessage<base::InputError>(HasSubstr("expected at least 2 knots, got 1")));
  times << 0.0, 0.1, 0.2;
  EXPECT_THAT([&] { JointSpline(times, knots.topRows(2)); },
              ::testing::ThrowsMessage<base::InputError>(
                  HasSubstr("expected 3 knot rows with at least one joint, got 2 x 2")));
  knots(1, 1) = std::nan("");
  EXPECT_THAT([&] { JointSpline(times, knots); },
              ::testing::ThrowsMessage<base::InputError>(
                  HasSubstr("knot 1: expected finite time and joint values")));
}

}  // namespace
}  // namespace ltldmp::sim
