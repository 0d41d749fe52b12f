#include "learn/demos/curves.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "tests/support/error_message.h"

namespace ltldmp::learn::demos {
namespace {

using ::ltldmp::test::ThrowMessage;

constexpr int kNumTrials = 200;

// Random knots in the unit square with consecutive knots at least 0.05 apart.
Eigen::MatrixXd RandomKnots(std::mt19937_64& rng, int count, int dim = 2) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::MatrixXd knots(count, dim);
  for (int k = 0; k < count; ++k) {
    do {
      for (int d = 0; d < dim; ++d) knots(k, d) = unit(rng);
    } while (k > 0 && (knots.row(k) - knots.row(k - 1)).norm() < 0.05);
  }
  return knots;
}

// Relative spread (max - min) / mean of the distances between consecutive rows.
double StepSpread(const Eigen::MatrixXd& points) {
  const Eigen::VectorXd steps =
      (points.bottomRows(points.rows() - 1) - points.topRows(points.rows() - 1)).rowwise().norm();
  return (steps.maxCoeff() - steps.minCoeff()) / steps.mean();
}

TEST(NaturalCubicSpline, InterpolatesItsKnots) {
  std::mt19937_64 rng(1);
  for (int trial = 0; trial < kNumTrials; ++trial) {
    const int count = 2 + trial % 7;
    const Eigen::MatrixXd knots = RandomKnots(rng, count, 1 + trial % 3);
    const NaturalCubicSpline spline(knots);
    ASSERT_EQ(spline.num_knots(), count);
    for (int k = 0; k < count; ++k) {
      const Eigen::VectorXd at = spline.Evaluate(spline.knot_parameters()(k));
      EXPECT_LT((at - knots.row(k).transpose()).cwiseAbs().maxCoeff(), 1e-12)
          << "trial " << trial << " knot " << k;
    }
  }
}

TEST(NaturalCubicSpline, ParameterIsCumulativeChordLength) {
  Eigen::MatrixXd knots(3, 2);
  knots << 0, 0, 3, 4, 3, 5;
  const NaturalCubicSpline spline(knots);
  EXPECT_DOUBLE_EQ(spline.knot_parameters()(0), 0.0);
  EXPECT_DOUBLE_EQ(spline.knot_parameters()(1), 5.0);
  EXPECT_DOUBLE_EQ(spline.knot_parameters()(2), 6.0);
  EXPECT_DOUBLE_EQ(spline.length_parameter(), 6.0);
}

TEST(NaturalCubicSpline, FirstAndSecondDerivativesAreContinuousAtKnots) {
  std::mt19937_64 rng(2);
  const double eps = 1e-9;
  for (int trial = 0; trial < kNumTrials; ++trial) {
    const int count = 3 + trial % 6;
    const NaturalCubicSpline spline(RandomKnots(rng, count));
    for (int k = 1; k + 1 < count; ++k) {
      const double s = spline.knot_parameters()(k);
      for (int order = 1; order <= 2; ++order) {
        const Eigen::VectorXd left = spline.Derivative(s - eps, order);
        const Eigen::VectorXd right = spline.Derivative(s + eps, order);
        const double scale = 1.0 + right.norm();
        EXPECT_LT((left - right).norm() / scale, 1e-6)
            << "trial " << trial << " knot " << k << " order " << order;
      }
      // The value itself is continuous too.
      EXPECT_LT((spline.Evaluate(s - eps) - spline.Evaluate(s + eps)).norm(), 1e-6);
    }
  }
}

TEST(NaturalCubicSpline, DerivativesMatchFiniteDifferences) {
  std::mt19937_64 rng(3);
  const double h = 1e-6;
  for (int trial = 0; trial < 50; ++trial) {
    const NaturalCubicSpline spline(RandomKnots(rng, 5));
    for (double fraction : {0.1, 0.37, 0.5, 0.81}) {
      const double s = fraction * spline.length_parameter();
      const Eigen::VectorXd fd1 = (spline.Evaluate(s + h) - spline.Evaluate(s - h)) / (2 * h);
      const Eigen::VectorXd fd2 =
          (spline.Derivative(s + h, 1) - spline.Derivative(s - h, 1)) / (2 * h);
      EXPECT_LT((spline.Derivative(s, 1) - fd1).norm(), 1e-6 * (1 + fd1.norm()));
      EXPECT_LT((spline.Derivative(s, 2) - fd2).norm(), 1e-5 * (1 + fd2.norm()));
    }
  }
}

TEST(NaturalCubicSpline, SecondDerivativeVanishesAtTheEnds) {
  std::mt19937_64 rng(4);
  for (int trial = 0; trial < 50; ++trial) {
    const NaturalCubicSpline spline(RandomKnots(rng, 4));
    EXPECT_LT(spline.Derivative(0.0, 2).norm(), 1e-9);
    EXPECT_LT(spline.Derivative(spline.length_parameter(), 2).norm(), 1e-9);
  }
}

TEST(NaturalCubicSpline, ReproducesStraightLines) {
  // Knots on a line, unevenly spaced: a natural spline reproduces linear data exactly.
  Eigen::MatrixXd knots(4, 2);
  knots << 0.0, 0.0, 0.1, 0.2, 0.4, 0.8, 0.5, 1.0;
  const NaturalCubicSpline spline(knots);
  for (int j = 0; j <= 20; ++j) {
    const Eigen::VectorXd p = spline.Evaluate(spline.length_parameter() * j / 20.0);
    EXPECT_NEAR(p(1), 2.0 * p(0), 1e-12);
    EXPECT_NEAR(spline.Derivative(spline.length_parameter() * j / 20.0, 2).norm(), 0.0, 1e-9);
  }
  const NaturalCubicSpline two(knots.topRows(2));
  const Eigen::VectorXd mid = two.Evaluate(two.length_parameter() / 2);
  EXPECT_NEAR(mid(0), 0.05, 1e-15);
  EXPECT_NEAR(mid(1), 0.1, 1e-15);
}

TEST(NaturalCubicSpline, SampleStartsAndEndsAtTheEndKnots) {
  std::mt19937_64 rng(5);
  const Eigen::MatrixXd knots = RandomKnots(rng, 3);
  const Eigen::MatrixXd points = NaturalCubicSpline(knots).Sample(57);
  ASSERT_EQ(points.rows(), 57);
  ASSERT_EQ(points.cols(), 2);
  EXPECT_EQ(points.row(0), knots.row(0));
  EXPECT_EQ(points.row(56), knots.row(2));
}

TEST(NaturalCubicSpline, SampleAgreesWithEvaluate) {
  std::mt19937_64 rng(8);
  for (int trial = 0; trial < 20; ++trial) {
    const NaturalCubicSpline spline(RandomKnots(rng, 2 + trial % 6, 1 + trial % 3));
    const int count = 2 + 37 * trial;
    const Eigen::MatrixXd points = spline.Sample(count);
    for (int j = 0; j < count; ++j) {
      const double s = spline.length_parameter() * j / (count - 1);
      EXPECT_LT((points.row(j).transpose() - spline.Evaluate(s)).norm(), 1e-14)
          << "trial " << trial << " sample " << j;
    }
  }
}

TEST(NaturalCubicSpline, RejectsBadKnotsWithClearMessages) {
  EXPECT_NE(ThrowMessage([] {
              NaturalCubicSpline(Eigen::MatrixXd::Zero(1, 2));
            }).find("expected at least 2 knots (rows) of dimension >= 1, got 1 x 2"),
            std::string::npos);
  Eigen::MatrixXd repeated(3, 2);
  repeated << 0, 0, 0.5, 0.5, 0.5, 0.5;
  EXPECT_NE(ThrowMessage([&] { NaturalCubicSpline{repeated}; }).find("knots 1 and 2 coincide"),
            std::string::npos);
  Eigen::MatrixXd nan = Eigen::MatrixXd::Zero(2, 2);
  nan(1, 0) = std::nan("");
  EXPECT_NE(ThrowMessage([&] {
              NaturalCubicSpline{nan};
            }).find("knot entry (1, 0) must be finite, got nan"),
            std::string::npos);
  Eigen::MatrixXd line(2, 2);
  line << 0, 0, 1, 0;
  const NaturalCubicSpline spline(line);
  EXPECT_NE(ThrowMessage([&] {
              spline.Evaluate(1.5);
            }).find("parameter s = 1.5 outside the spline's range [0, 1]"),
            std::string::npos);
  EXPECT_NE(ThrowMessage([&] { spline.Derivative(0.5, 4); }).find("order must be 1, 2 or 3, got 4"),
            std::string::npos);
  EXPECT_NE(ThrowMessage([&] { spline.Sample(1); }).find("count must be >= 2, got 1"),
            std::string::npos);
}

TEST(CumulativeLength, SumsSegmentLengths) {
  Eigen::MatrixXd polyline(4, 2);
  polyline << 0, 0, 3, 4, 3, 4, 3, 5;
  const Eigen::VectorXd length = CumulativeLength(polyline);
  ASSERT_EQ(length.size(), 4);
  EXPECT_DOUBLE_EQ(length(0), 0.0);
  EXPECT_DOUBLE_EQ(length(1), 5.0);
  EXPECT_DOUBLE_EQ(length(2), 5.0);
  EXPECT_DOUBLE_EQ(length(3), 6.0);
}

TEST(ResampleByArcLength, GivesEqualSpacingAndKeepsTheEnds) {
  std::mt19937_64 rng(6);
  for (int trial = 0; trial < kNumTrials; ++trial) {
    // Curves like the 2-D tasks': start near (0, 0), an attractor, goal near (1, 1).
    Eigen::MatrixXd knots(3, 2);
    std::uniform_real_distribution<double> small(0.0, 0.1), mid(0.25, 0.8), big(0.9, 1.0);
    knots << small(rng), small(rng), mid(rng), mid(rng), big(rng), big(rng);
    const Eigen::MatrixXd dense = NaturalCubicSpline(knots).Sample(10000);
    const Eigen::MatrixXd points = ResampleByArcLength(dense, 100);
    ASSERT_EQ(points.rows(), 100);
    EXPECT_EQ(points.row(0), knots.row(0));
    EXPECT_EQ(points.row(99), knots.row(2));
    EXPECT_LT(StepSpread(points), 1e-3) << "trial " << trial;
    // The steps add up to (nearly) the curve's length.
    const double length = CumulativeLength(dense)(9999);
    const Eigen::VectorXd resampled_length = CumulativeLength(points);
    EXPECT_NEAR(resampled_length(99), length, 1e-3 * length);
  }
}

TEST(ResampleByArcLength, IsExactOnAPolylineWithACorner) {
  // An L of total length 2: 5 points at arc lengths 0, 0.5, 1, 1.5, 2; the corner is one.
  Eigen::MatrixXd polyline(3, 2);
  polyline << 0, 0, 1, 0, 1, 1;
  const Eigen::MatrixXd points = ResampleByArcLength(polyline, 5);
  Eigen::MatrixXd expected(5, 2);
  expected << 0, 0, 0.5, 0, 1, 0, 1, 0.5, 1, 1;
  EXPECT_LT((points - expected).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(ResampleByArcLength, SkipsRepeatedVertices) {
  Eigen::MatrixXd polyline(5, 1);
  polyline << 0, 0, 1, 1, 2;
  const Eigen::MatrixXd points = ResampleByArcLength(polyline, 5);
  for (int j = 0; j < 5; ++j) EXPECT_NEAR(points(j, 0), 0.5 * j, 1e-15);
}

TEST(ResampleByArcLength, RejectsBadInputWithClearMessages) {
  EXPECT_NE(ThrowMessage([] {
              ResampleByArcLength(Eigen::MatrixXd::Zero(1, 2), 10);
            }).find("expected a polyline of at least 2 rows and 1 column, got 1 x 2"),
            std::string::npos);
  EXPECT_NE(ThrowMessage([] {
              ResampleByArcLength(Eigen::MatrixXd::Zero(3, 2), 10);
            }).find("zero length"),
            std::string::npos);
  EXPECT_NE(ThrowMessage([] {
              ResampleByArcLength(Eigen::MatrixXd::Identity(2, 2), 1);
            }).find("count must be >= 2, got 1"),
            std::string::npos);
  Eigen::VectorXd fractions(2);
  fractions << 0.5, 1.5;
  EXPECT_NE(ThrowMessage([&] {
              ResampleAtFractions(Eigen::MatrixXd::Identity(2, 2), fractions);
            }).find("fraction 1 must lie in [0, 1], got 1.5"),
            std::string::npos);
}

TEST(FastMiddleFractions, IsIncreasingFromZeroToOneAndFastestInTheMiddle) {
  for (double contrast : {0.0, 0.3, 0.5, 0.9}) {
    const Eigen::VectorXd f = FastMiddleFractions(101, contrast);
    EXPECT_EQ(f(0), 0.0);
    EXPECT_EQ(f(100), 1.0);
    const Eigen::VectorXd steps = f.tail(100) - f.head(100);
    EXPECT_GT(steps.minCoeff(), 0.0);
    // Steps around the middle are the longest; at the ends the shortest. Their ratio tends
    // to (1 + contrast) / (1 - contrast).
    Eigen::Index longest = 0, shortest = 0;
    steps.maxCoeff(&longest);
    steps.minCoeff(&shortest);
    if (contrast > 0) {
      EXPECT_TRUE(longest == 49 || longest == 50) << longest;
      EXPECT_TRUE(shortest == 0 || shortest == 99) << shortest;
      EXPECT_NEAR(steps.maxCoeff() / steps.minCoeff(), (1 + contrast) / (1 - contrast),
                  0.01 * (1 + contrast) / (1 - contrast));
    } else {
      EXPECT_LT(steps.maxCoeff() - steps.minCoeff(), 1e-15);
    }
  }
  EXPECT_NE(ThrowMessage([] { FastMiddleFractions(10, 1.0); }).find("contrast must lie in [0, 1)"),
            std::string::npos);
}

TEST(ResampleFastMiddle, KeepsThePathButNotTheSpacing) {
  std::mt19937_64 rng(7);
  const Eigen::MatrixXd dense = NaturalCubicSpline(RandomKnots(rng, 3)).Sample(10000);
  const Eigen::MatrixXd even = ResampleByArcLength(dense, 100);
  const Eigen::MatrixXd warped = ResampleFastMiddle(dense, 100, 0.5);
  EXPECT_EQ(warped.row(0), dense.row(0));
  EXPECT_EQ(warped.row(99), dense.row(9999));
  const auto steps = [](const Eigen::MatrixXd& p) -> Eigen::VectorXd {
    return (p.bottomRows(p.rows() - 1) - p.topRows(p.rows() - 1)).rowwise().norm();
  };
  const double mean = steps(even).mean();
  EXPECT_GT(steps(warped).maxCoeff(), 1.45 * mean);
  EXPECT_LT(steps(warped).minCoeff(), 0.55 * mean);
  // Same total length, so the same path.
  EXPECT_NEAR(steps(warped).sum(), steps(even).sum(), 1e-3 * steps(even).sum());
}

}  // namespace
}  // namespace ltldmp::learn::demos
