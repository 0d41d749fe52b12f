#include "learn/nn/mlp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "tests/support/error_message.h"

namespace ltldmp::learn::nn {
namespace {

using ::ltldmp::test::ExpectContainsAll;
using ::ltldmp::test::ThrowMessage;

// Uniform on [lo, hi), from the generator directly (independent of the library's sampler).
Eigen::MatrixXd RandomMatrix(int rows, int cols, std::mt19937_64& rng, double lo = -1,
                             double hi = 1) {
  std::uniform_real_distribution<double> uniform(lo, hi);
  Eigen::MatrixXd m(rows, cols);
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < rows; ++i) m(i, j) = uniform(rng);
  }
  return m;
}

// Forward pass with plain loops over the parameter accessors, for one example. Also returns
// the smallest |pre-activation| over the hidden units (the distance to a ReLU kink).
std::vector<double> LoopForward(const Mlp& mlp, const std::vector<double>& x,
                                double* min_abs_hidden = nullptr) {
  std::vector<double> a = x;
  double closest = std::numeric_limits<double>::infinity();
  for (int l = 0; l < mlp.num_layers(); ++l) {
    const auto w = mlp.weight(l);
    const auto b = mlp.bias(l);
    std::vector<double> z(w.rows());
    for (int i = 0; i < w.rows(); ++i) {
      double sum = b[i];
      for (int j = 0; j < w.cols(); ++j) sum += w(i, j) * a[j];
      z[i] = sum;
      if (l + 1 < mlp.num_layers()) {
        closest = std::min(closest, std::abs(sum));
        z[i] = std::max(sum, 0.0);
      }
    }
    a = z;
  }
  if (min_abs_hidden != nullptr) *min_abs_hidden = closest;
  return a;
}

std::vector<double> Column(const Eigen::MatrixXd& m, int j) {
  return std::vector<double>(m.col(j).data(), m.col(j).data() + m.rows());
}

// sum_ij C_ij * Y_ij: a scalar loss whose gradient with respect to Y is C.
double WeightedSum(const Mlp& mlp, const Eigen::MatrixXd& x, const Eigen::MatrixXd& c) {
  return (mlp.Forward(x).array() * c.array()).sum();
}

struct FdCase {
  MlpShape shape;
  int batch;
};

std::vector<FdCase> FdCases() {
  return {
      {{3, {5, 4}, 2}, 4},    {{4, {6}, 3}, 3},    {{2, {}, 1}, 5},
      {{5, {3, 3, 3}, 4}, 2}, {{6, {8, 7}, 5}, 1},
  };
}

constexpr int kSeeds = 4;
// Hidden pre-activations are kept at least this far from 0, so that steps of kStep (which
// move a pre-activation by about kStep * O(1)) never cross a ReLU kink; the loss is then
// exactly linear in each single parameter and input, and central differences are exact up
// to rounding (about 1e-16 / kStep = 1e-11).
constexpr double kKinkMargin = 1e-3;
constexpr double kStep = 1e-5;
constexpr double kRelativeTolerance = 1e-6;

// Inputs whose hidden pre-activations all stay kKinkMargin away from 0.
Eigen::MatrixXd InputsAwayFromKinks(const Mlp& mlp, int batch, std::mt19937_64& rng) {
  for (int attempt = 0; attempt < 1000; ++attempt) {
    Eigen::MatrixXd x = RandomMatrix(mlp.inputs(), batch, rng);
    bool ok = true;
    for (int j = 0; ok && j < batch; ++j) {
      double closest = 0;
      LoopForward(mlp, Column(x, j), &closest);
      ok = closest > kKinkMargin;
    }
    if (ok) return x;
  }
  ADD_FAILURE() << "no inputs away from the ReLU kinks";
  return Eigen::MatrixXd::Zero(mlp.inputs(), batch);
}

void ExpectClose(double finite_difference, double backprop, const std::string& what) {
  const double tolerance = kRelativeTolerance * std::max(std::abs(backprop), 1e-3);
  EXPECT_NEAR(finite_difference, backprop, tolerance) << what;
}

// ---------------------------------------------------------------------------------------

TEST(MlpShape, ValidateNamesTheBadField) {
  ExpectContainsAll(ThrowMessage<base::InputError>([] {
                      MlpShape{0, {4}, 2}.Validate();
                    }),
                    {"MlpShape.inputs", "expected a width >= 1", "got 0"});
  ExpectContainsAll(ThrowMessage<base::InputError>([] {
                      MlpShape{3, {4, 0}, 2}.Validate();
                    }),
                    {"MlpShape.hidden[1]", "got 0"});
  ExpectContainsAll(ThrowMessage<base::InputError>([] {
                      MlpShape{3, {4}, -2}.Validate();
                    }),
                    {"MlpShape.outputs", "got -2"});
  ExpectContainsAll(ThrowMessage<base::InputError>([] { MlpShape().Validate(); }),
                    {"MlpShape.inputs"});
  ExpectContainsAll(ThrowMessage<base::InputError>([] {
                      MlpShape{10, {100000, 100000}, 3}.Validate();
                    }),
                    {"MlpShape", "expected at most 134217728 parameters", "got 10001500003"});
  EXPECT_NO_THROW((MlpShape{10, {256, 256}, 60}.Validate()));
  EXPECT_NO_THROW((MlpShape{1, {}, 1}.Validate()));
}

TEST(MlpShape, CountsParametersAndPrints) {
  const MlpShape shape{10, {256, 256}, 60};
  EXPECT_EQ(shape.num_layers(), 3);
  EXPECT_EQ(shape.ParameterCount(), 10 * 256 + 256 + 256 * 256 + 256 + 256 * 60 + 60);
  EXPECT_EQ(shape.ToString(), "10 -> 256 -> 256 -> 60");
  EXPECT_EQ((MlpShape{2, {}, 3}.ParameterCount()), 9);
  EXPECT_EQ(MlpShape().hidden, (std::vector<int>{256, 256}));  // the paper's default
}

TEST(Mlp, ConstructorRejectsABadShapeNamingTheField) {
  std::mt19937_64 rng(1);
  ExpectContainsAll(ThrowMessage<base::InputError>([&] {
                      static_cast<void>(Mlp(MlpShape{2, {0}, 1}, rng));
                    }),
                    {"MlpShape.hidden[0]"});
  ExpectContainsAll(ThrowMessage<base::InputError>([&] {
                      static_cast<void>(Mlp(MlpShape{2, {3}, 0}, Eigen::VectorXd::Zero(13)));
                    }),
                    {"MlpShape.outputs"});
}

// 2-2-1 network with dyadic numbers, so every value below is exact in binary and the
// expected outputs, worked out by hand, compare with ==.
//   W1 = [1 -2; 0.5 0.25], b1 = [0.125; -0.375], W2 = [2 -1], b2 = [0.5]
Mlp HandNetwork() {
  Eigen::VectorXd p(9);
  // Flat order: W1 column-major (W1(0,0), W1(1,0), W1(0,1), W1(1,1)), b1, W2, b2.
  p << 1, 0.5, -2, 0.25, 0.125, -0.375, 2, -1, 0.5;
  return Mlp(MlpShape{2, {2}, 1}, p);
}

TEST(Mlp, ForwardMatchesAHandComputed221Network) {
  const Mlp mlp = HandNetwork();
  EXPECT_EQ(mlp.weight(0)(0, 1), -2);  // the flat order is column-major
  EXPECT_EQ(mlp.weight(0)(1, 0), 0.5);
  Eigen::MatrixXd x(2, 2);
  x << 1, 3,  //
      2, -1;  // examples (1, 2) and (3, -1)
  // Example (1, 2): z1 = 1 - 4 + 0.125 = -2.875 -> 0, z2 = 0.5 + 0.5 - 0.375 = 0.625;
  //                 y = 2 * 0 - 0.625 + 0.5 = -0.125.
  // Example (3, -1): z1 = 3 + 2 + 0.125 = 5.125, z2 = 1.5 - 0.25 - 0.375 = 0.875;
  //                 y = 10.25 - 0.875 + 0.5 = 9.875.
  Workspace workspace;
  const Eigen::MatrixXd& y = mlp.Forward(x, &workspace);
  ASSERT_EQ(y.rows(), 1);
  ASSERT_EQ(y.cols(), 2);
  EXPECT_EQ(y(0, 0), -0.125);
  EXPECT_EQ(y(0, 1), 9.875);
  EXPECT_EQ(workspace.batch_size(), 2);
  EXPECT_EQ(&workspace.outputs(), &y);
}

TEST(Mlp, BackwardMatchesTheHandComputed221Gradient) {
  const Mlp mlp = HandNetwork();
  Eigen::MatrixXd x(2, 2);
  x << 1, 3, 2, -1;
  Workspace workspace;
  mlp.Forward(x, &workspace);
  Gradients gradients;
  Eigen::MatrixXd d_inputs;
  mlp.Backward(&workspace, Eigen::MatrixXd::Ones(1, 2), &gradients, &d_inputs);
  // Loss = y(0) + y(1). Hidden outputs h = (0, 0.625) and (5.125, 0.875).
  // dW2 = sum_j h_j^T = [5.125 1.5], db2 = 2.
  // delta1 = W2^T masked by h > 0: (0, -1) and (2, -1).
  // dW1 = (0, -1)(1, 2)^T + (2, -1)(3, -1)^T = [6 -2; -4 -1], db1 = (2, -2).
  // dX = W1^T delta1: (-0.5, -0.25) and (1.5, -4.25).
  Eigen::MatrixXd dw1(2, 2), dw2(1, 2), dx(2, 2);
  dw1 << 6, -2, -4, -1;
  dw2 << 5.125, 1.5;
  dx << -0.5, 1.5, -0.25, -4.25;
  EXPECT_EQ(gradients.weight(0), dw1);
  EXPECT_EQ(gradients.bias(0), Eigen::Vector2d(2, -2));
  EXPECT_EQ(gradients.weight(1), dw2);
  EXPECT_EQ(gradients.bias(1)[0], 2);
  EXPECT_EQ(d_inputs, dx);
}

TEST(Mlp, ForwardMatchesALoopReferenceOnRandomNetworks) {
  for (const FdCase& c : FdCases()) {
    for (int seed = 1; seed <= kSeeds; ++seed) {
      std::mt19937_64 rng(seed);
      const Mlp mlp(c.shape, rng);
      const Eigen::MatrixXd x = RandomMatrix(c.shape.inputs, c.batch, rng, -2, 2);
      Workspace workspace;
      const Eigen::MatrixXd y = mlp.Forward(x, &workspace);
      for (int j = 0; j < c.batch; ++j) {
        const std::vector<double> expected = LoopForward(mlp, Column(x, j));
        for (int i = 0; i < c.shape.outputs; ++i) {
          EXPECT_NEAR(y(i, j), expected[i], 1e-12) << c.shape.ToString() << " seed " << seed;
        }
      }
    }
  }
}

TEST(Mlp, BackwardMatchesCentralDifferencesForParameters) {
  for (const FdCase& c : FdCases()) {
    for (int seed = 1; seed <= kSeeds; ++seed) {
      std::mt19937_64 rng(100 + seed);
      Mlp mlp(c.shape, rng);
      const Eigen::MatrixXd x = InputsAwayFromKinks(mlp, c.batch, rng);
      const Eigen::MatrixXd weights = RandomMatrix(c.shape.outputs, c.batch, rng);
      Workspace workspace;
      mlp.Forward(x, &workspace);
      Gradients gradients;
      mlp.Backward(&workspace, weights, &gradients);
      ASSERT_EQ(gradients.ParameterCount(), mlp.ParameterCount());

      const Eigen::VectorXd p0 = mlp.parameters();
      for (Eigen::Index k = 0; k < p0.size(); ++k) {
        Eigen::VectorXd p = p0;
        p[k] = p0[k] + kStep;
        mlp.SetParameters(p);
        const double plus = WeightedSum(mlp, x, weights);
        p[k] = p0[k] - kStep;
        mlp.SetParameters(p);
        const double minus = WeightedSum(mlp, x, weights);
        ExpectClose((plus - minus) / (2 * kStep), gradients.flat()[k],
                    c.shape.ToString() + " seed " + std::to_string(seed) + " parameter " +
                        std::to_string(k));
      }
      mlp.SetParameters(p0);
    }
  }
}

TEST(Mlp, BackwardMatchesCentralDifferencesForInputs) {
  for (const FdCase& c : FdCases()) {
    for (int seed = 1; seed <= kSeeds; ++seed) {
      std::mt19937_64 rng(200 + seed);
      const Mlp mlp(c.shape, rng);
      const Eigen::MatrixXd x = InputsAwayFromKinks(mlp, c.batch, rng);
      const Eigen::MatrixXd weights = RandomMatrix(c.shape.outputs, c.batch, rng);
      Workspace workspace;
      mlp.Forward(x, &workspace);
      Eigen::MatrixXd d_inputs;
      mlp.Backward(&workspace, weights, nullptr, &d_inputs);
      ASSERT_EQ(d_inputs.rows(), c.shape.inputs);
      ASSERT_EQ(d_inputs.cols(), c.batch);
      for (int j = 0; j < c.batch; ++j) {
        for (int i = 0; i < c.shape.inputs; ++i) {
          Eigen::MatrixXd xp = x, xm = x;
          xp(i, j) += kStep;
          xm(i, j) -= kStep;
          const double fd =
              (WeightedSum(mlp, xp, weights) - WeightedSum(mlp, xm, weights)) / (2 * kStep);
          ExpectClose(fd, d_inputs(i, j),
                      c.shape.ToString() + " seed " + std::to_string(seed) + " input (" +
                          std::to_string(i) + ", " + std::to_string(j) + ")");
        }
      }
    }
  }
}

TEST(Mlp, AccumulateAddsAndOverwriteReplaces) {
  std::mt19937_64 rng(7);
  const Mlp mlp(MlpShape{3, {5, 4}, 2}, rng);
  const Eigen::MatrixXd x = RandomMatrix(3, 6, rng);
  const Eigen::MatrixXd d = RandomMatrix(2, 6, rng);
  Workspace workspace;
  mlp.Forward(x, &workspace);
  Gradients once;
  Eigen::MatrixXd d_inputs;
  mlp.Backward(&workspace, d, &once, &d_inputs);

  Gradients twice(mlp.shape());
  mlp.Backward(&workspace, d, &twice, nullptr, GradientMode::kAccumulate);
  mlp.Backward(&workspace, d, &twice, nullptr, GradientMode::kAccumulate);
  EXPECT_TRUE(twice.flat().isApprox(2 * once.flat(), 1e-15));

  // Overwrite forgets what was there; the batch halves give the sum of their gradients.
  mlp.Backward(&workspace, d, &twice);
  EXPECT_EQ(twice.flat(), once.flat());
  Gradients halves;
  mlp.Forward(x.leftCols(3), &workspace);
  mlp.Backward(&workspace, d.leftCols(3), &halves);
  mlp.Forward(x.rightCols(3), &workspace);
  mlp.Backward(&workspace, d.rightCols(3), &halves, nullptr, GradientMode::kAccumulate);
  EXPECT_TRUE(halves.flat().isApprox(once.flat(), 1e-14));

  // The input gradient does not depend on whether parameter gradients are wanted.
  mlp.Forward(x, &workspace);
  Eigen::MatrixXd d_inputs_alone;
  mlp.Backward(&workspace, d, nullptr, &d_inputs_alone);
  EXPECT_EQ(d_inputs_alone, d_inputs);
}

TEST(Mlp, WorkspaceBuffersAreReusedWhenTheBatchSizeRepeats) {
  std::mt19937_64 rng(8);
  const Mlp mlp(MlpShape{10, {32, 32}, 60}, rng);
  const Eigen::MatrixXd x1 = RandomMatrix(10, 32, rng);
  const Eigen::MatrixXd x2 = RandomMatrix(10, 32, rng);
  const Eigen::MatrixXd d = RandomMatrix(60, 32, rng);
  Workspace workspace;
  Gradients gradients;
  Eigen::MatrixXd d_inputs;
  const double* outputs = mlp.Forward(x1, &workspace).data();
  mlp.Backward(&workspace, d, &gradients, &d_inputs);
  const double* gradient_data = gradients.flat().data();
  const double* d_inputs_data = d_inputs.data();
  EXPECT_EQ(mlp.Forward(x2, &workspace).data(), outputs);
  mlp.Backward(&workspace, d, &gradients, &d_inputs);
  EXPECT_EQ(gradients.flat().data(), gradient_data);
  EXPECT_EQ(d_inputs.data(), d_inputs_data);

  // A reused workspace gives exactly what a fresh one gives, also after a batch size change.
  const Eigen::MatrixXd small = RandomMatrix(10, 5, rng);
  EXPECT_EQ(mlp.Forward(small, &workspace), mlp.Forward(small));
  EXPECT_EQ(mlp.Forward(x1, &workspace), mlp.Forward(x1));
}

TEST(Mlp, InitialisationRespectsEachLayersFanInBound) {
  std::mt19937_64 rng(3);
  const Mlp mlp(MlpShape{3, {7, 5}, 2}, rng);
  for (int l = 0; l < mlp.num_layers(); ++l) {
    const double k = 1.0 / std::sqrt(static_cast<double>(mlp.weight(l).cols()));
    EXPECT_GE(mlp.weight(l).minCoeff(), -k) << "layer " << l;
    EXPECT_LT(mlp.weight(l).maxCoeff(), k) << "layer " << l;
    EXPECT_GE(mlp.bias(l).minCoeff(), -k) << "layer " << l;
    EXPECT_LT(mlp.bias(l).maxCoeff(), k) << "layer " << l;
  }
}

// Sample moments of n draws from U(-k, k): mean 0 with standard error k / sqrt(3 n);
// variance k^2 / 3 with standard error sqrt(4 / 45) k^2 / sqrt(n) (Var(X^2) = 4 k^4 / 45).
// Allow 5 standard errors; the seed is fixed, so the test is deterministic.
void ExpectUniformMoments(const Eigen::Ref<const Eigen::VectorXd>& values, double k) {
  const double n = static_cast<double>(values.size());
  const double mean = values.mean();
  const double variance = (values.array() - mean).square().sum() / (n - 1);
  EXPECT_NEAR(mean, 0.0, 5 * k / std::sqrt(3 * n));
  EXPECT_NEAR(variance, k * k / 3, 5 * std::sqrt(4.0 / 45) * k * k / std::sqrt(n));
  EXPECT_GE(values.minCoeff(), -k);
  EXPECT_LT(values.maxCoeff(), k);
  // With this many draws the extremes come within 0.1% of the bounds.
  EXPECT_LT(values.minCoeff(), -0.999 * k);
  EXPECT_GT(values.maxCoeff(), 0.999 * k);
  // Each quarter of [-k, k) holds a quarter of the draws (binomial, 5 standard errors).
  for (int q = 0; q < 4; ++q) {
    const double lo = -k + q * k / 2, hi = lo + k / 2;
    const double count = ((values.array() >= lo) && (values.array() < hi)).cast<double>().sum();
    EXPECT_NEAR(count / n, 0.25, 5 * std::sqrt(0.25 * 0.75 / n)) << "quarter " << q;
  }
}

TEST(Mlp, InitialisationHasTheMomentsOfTorchsDefaultUniform) {
  std::mt19937_64 rng(11);
  const Mlp wide(MlpShape{400, {}, 500}, rng);  // 200000 weights, k = 1/20
  const Eigen::MatrixXd& w = wide.weight(0);
  ExpectUniformMoments(Eigen::Map<const Eigen::VectorXd>(w.data(), w.size()), 0.05);
  const Mlp tall(MlpShape{4, {}, 50000}, rng);  // 50000 biases, k = 1/2
  ExpectUniformMoments(tall.bias(0), 0.5);
}

TEST(Mlp, SameSeedGivesIdenticalParameters) {
  const MlpShape shape{10, {64, 64}, 60};
  std::mt19937_64 a(42), b(42), c(43);
  const Mlp first(shape, a), second(shape, b), other(shape, c);
  EXPECT_EQ(first.parameters(), second.parameters());
  EXPECT_NE(first.parameters(), other.parameters());
  // The generator advances by one draw per parameter.
  std::mt19937_64 fresh(42);
  fresh.discard(static_cast<unsigned long long>(shape.ParameterCount()));
  EXPECT_EQ(a(), fresh());
}

TEST(Mlp, InitialisationFollowsTheDocumentedFormula) {
  // Each value is -k + 2k * (rng() >> 11) * 2^-53, in flat order: the same on every platform.
  std::mt19937_64 rng(5), reference(5);
  const Mlp mlp(MlpShape{4, {3}, 2}, rng);
  for (int l = 0; l < 2; ++l) {
    const double k = l == 0 ? 0.5 : 1.0 / std::sqrt(3.0);
    const Eigen::Index begin = l == 0 ? 0 : 15, end = l == 0 ? 15 : 23;
    for (Eigen::Index i = begin; i < end; ++i) {
      const double u = static_cast<double>(reference() >> 11) * 0x1p-53;
      EXPECT_EQ(mlp.parameters()[i], -k + 2 * k * u) << "parameter " << i;
    }
  }
}

TEST(Mlp, FlatParametersRoundTripInColumnMajorOrder) {
  std::mt19937_64 rng(9);
  Mlp mlp(MlpShape{3, {4}, 2}, rng);
  EXPECT_EQ(mlp.ParameterCount(), 3 * 4 + 4 + 4 * 2 + 2);
  Eigen::VectorXd p;
  mlp.GetParameters(&p);
  EXPECT_EQ(p, mlp.parameters());
  EXPECT_EQ(mlp.weight(0)(2, 1), p[2 + 1 * 4]);
  EXPECT_EQ(mlp.bias(0)[3], p[12 + 3]);
  EXPECT_EQ(mlp.weight(1)(1, 3), p[16 + 1 + 3 * 2]);
  EXPECT_EQ(mlp.bias(1)[1], p[24 + 1]);
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(p.size(), -1, 1);
  mlp.SetParameters(q);
  EXPECT_EQ(mlp.parameters(), q);

  Gradients gradients(mlp.shape());
  EXPECT_EQ(gradients.ParameterCount(), mlp.ParameterCount());
  gradients.mutable_weight(1)(1, 3) = 7;
  gradients.mutable_bias(0)[3] = 5;
  Eigen::VectorXd flat;
  gradients.GetFlat(&flat);
  EXPECT_EQ(flat[16 + 1 + 3 * 2], 7);
  EXPECT_EQ(flat[15], 5);
  EXPECT_EQ(flat.cwiseAbs().sum(), 12);
  gradients.SetZero();
  EXPECT_EQ(gradients.flat().cwiseAbs().sum(), 0);
}

TEST(Mlp, ForwardRejectsTheWrongInputRowsNamingExpectedAndGot) {
  std::mt19937_64 rng(1);
  const Mlp mlp(MlpShape{3, {4}, 2}, rng);
  Workspace workspace;
  const std::string message =
      ThrowMessage<base::InputError>([&] { mlp.Forward(Eigen::MatrixXd::Zero(4, 2), &workspace); });
  ExpectContainsAll(message, {"Mlp::Forward", "expected 3 rows", "one example per column",
                              "3 -> 4 -> 2", "got 4 x 2"});
  ExpectContainsAll(
      ThrowMessage<base::InputError>([&] { mlp.Forward(Eigen::MatrixXd::Zero(3, 2), nullptr); }),
      {"null workspace"});
}

TEST(Mlp, ForwardRejectsNonFiniteInputsNamingTheEntry) {
  std::mt19937_64 rng(1);
  const Mlp mlp(MlpShape{3, {4}, 2}, rng);
  Workspace workspace;
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(3, 4);
  x(1, 2) = std::numeric_limits<double>::quiet_NaN();
  ExpectContainsAll(ThrowMessage<base::InputError>([&] { mlp.Forward(x, &workspace); }),
                    {"expected finite values", "got nan", "row 1, column 2"});
  x(1, 2) = 0;
  x(2, 3) = -std::numeric_limits<double>::infinity();
  ExpectContainsAll(ThrowMessage<base::InputError>([&] { mlp.Forward(x, &workspace); }),
                    {"got -inf", "row 2, column 3"});
}

TEST(Mlp, SetParametersRejectsBadVectorsAndKeepsTheOldValues) {
  std::mt19937_64 rng(1);
  Mlp mlp(MlpShape{3, {4}, 2}, rng);  // 26 parameters
  const Eigen::VectorXd before = mlp.parameters();
  ExpectContainsAll(
      ThrowMessage<base::InputError>([&] { mlp.SetParameters(Eigen::VectorXd::Zero(25)); }),
      {"Mlp::SetParameters", "expected 26 parameters", "got 25"});
  Eigen::VectorXd bad = Eigen::VectorXd::Zero(26);
  bad[5] = std::numeric_limits<double>::infinity();
  ExpectContainsAll(ThrowMessage<base::InputError>([&] { mlp.SetParameters(bad); }),
                    {"expected finite values", "got inf", "index 5"});
  EXPECT_EQ(mlp.parameters(), before);
  ExpectContainsAll(ThrowMessage<base::InputError>([&] { mlp.weight(2); }),
                    {"expected a layer index in [0, 2)", "got 2"});
}

TEST(Mlp, BackwardRejectsBadArgumentsNamingExpectedAndGot) {
  std::mt19937_64 rng(1);
  const Mlp mlp(MlpShape{3, {4}, 2}, rng);
  const Mlp other(MlpShape{3, {5}, 2}, rng);
  Workspace workspace;
  Gradients gradients;
  const Eigen::MatrixXd d = Eigen::MatrixXd::Ones(2, 4);
  ExpectContainsAll(
      ThrowMessage<base::InputError>([&] { mlp.Backward(&workspace, d, &gradients); }),
      {"Mlp::Backward", "workspace", "got no Forward"});
  other.Forward(Eigen::MatrixXd::Zero(3, 4), &workspace);
  ExpectContainsAll(
      ThrowMessage<base::InputError>([&] { mlp.Backward(&workspace, d, &gradients); }),
      {"3 -> 4 -> 2", "got one of another shape"});
  mlp.Forward(Eigen::MatrixXd::Zero(3, 4), &workspace);
  ExpectContainsAll(ThrowMessage<base::InputError>(
                        [&] { mlp.Backward(&workspace, Eigen::MatrixXd::Ones(2, 3), &gradients); }),
                    {"d_outputs", "expected 2 x 4", "got 2 x 3"});
  ExpectContainsAll(
      ThrowMessage<base::InputError>([&] { mlp.Backward(&workspace, d, nullptr, nullptr); }),
      {"expected gradients or d_inputs"});
  Gradients wrong(other.shape());
  ExpectContainsAll(ThrowMessage<base::InputError>([&] {
                      mlp.Backward(&workspace, d, &wrong, nullptr, GradientMode::kAccumulate);
                    }),
                    {"gradients", "expected the shape 3 -> 4 -> 2", "got 3 -> 5 -> 2"});
  ExpectContainsAll(ThrowMessage<base::InputError>([&] {
                      mlp.Backward(&workspace, d, &gradients, nullptr, GradientMode::kAccumulate);
                    }),
                    {"got an empty set"});
  // Overwrite mode resizes gradients of another shape.
  mlp.Backward(&workspace, d, &wrong);
  EXPECT_EQ(wrong.shape(), mlp.shape());
  EXPECT_DEATH(Workspace().outputs(), "internal error at .*mlp.cc:[0-9]+: check 'has_forward_'");
}

}  // namespace
}  // namespace ltldmp::learn::nn
