// Tests of learn/ltl/adjoint: Evaluator::LossAndGradient against central finite differences
// on random smooth formulas and continuous random traces (every signal sample and every
// constant component), a hand-computed soft-max gradient, and the gradient of the paper's
// "slow" spec where the trajectory is at rest (norm of a zero step).

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "learn/ltl/compile.h"
#include "learn/ltl/evaluate.h"
#include "tests/learn/ltl/random_formula.h"

namespace ltldmp::learn::ltl {
namespace {

using test_support::NumTraceEntries;
using test_support::RandomFormulaGenerator;
using test_support::RandomFormulaOptions;
using test_support::TestSignature;
using test_support::TraceEntry;
using test_support::TraceToString;

// Central difference of the loss in entry k with step h.
double CentralDifference(Evaluator& eval, Trace trace, const LossOptions& options, int at, int k,
                         double h) {
  const double x = TraceEntry(trace, k);
  TraceEntry(trace, k) = x + h;
  const double plus = eval.Loss(trace, options, at);
  TraceEntry(trace, k) = x - h;
  const double minus = eval.Loss(trace, options, at);
  return (plus - minus) / (2 * h);
}

TEST(LossAndGradient, MatchesCentralFiniteDifferencesOnRandomSmoothFormulas) {
  RandomFormulaOptions smooth;
  smooth.smooth = true;
  RandomFormulaGenerator gen(10, smooth);
  constexpr int kNumTrials = 400;
  int failures = 0, cases_with_kinks = 0, entries_checked = 0, nonzero = 0;
  for (int trial = 0; trial < kNumTrials && failures < 10; ++trial) {
    FormulaPtr tree = gen.Formula();
    Evaluator eval(CompiledFormula::Compile(tree, TestSignature()));
    const Trace trace = gen.RandomTrace(gen.RandomLength(), /*continuous=*/true);
    const int at = gen.UniformInt(0, trace.length() - 1);
    LossOptions options;
    options.gamma = gen.Uniform(0.05, 0.5);
    options.normalization = gen.Chance(0.5) ? SoftNormalization::kSum : SoftNormalization::kMean;
    options.zeta = gen.Uniform(0.2, 2);
    options.false_loss = gen.Uniform(0.5, 2);
    options.margin = gen.Chance(0.5) ? 0.0 : gen.Uniform(0, 0.2);

    // A gradient of the wrong shape and garbage values: it must be reshaped and overwritten.
    Trace gradient = MakeZeroTrace(TestSignature(), 1);
    gradient.signals[0].setConstant(1e300);
    const double loss = eval.LossAndGradient(trace, options, at, &gradient);
    ASSERT_EQ(gradient.signals.size(), trace.signals.size());
    ASSERT_EQ(gradient.constants.size(), trace.constants.size());
    for (size_t s = 0; s < trace.signals.size(); ++s) {
      ASSERT_EQ(gradient.signals[s].rows(), trace.signals[s].rows());
      ASSERT_EQ(gradient.signals[s].cols(), trace.signals[s].cols());
    }
    for (size_t c = 0; c < trace.constants.size(); ++c) {
      ASSERT_EQ(gradient.constants[c].size(), trace.constants[c].size());
    }
    EXPECT_NEAR(loss, eval.Loss(trace, options, at), 1e-12 * std::max(1.0, std::abs(loss)));

    bool kink = false;
    for (int k = 0; k < NumTraceEntries(trace) && failures < 10; ++k) {
      const double fd = CentralDifference(eval, trace, options, at, k, 1e-5);
      const double fd_small = CentralDifference(eval, trace, options, at, k, 3e-6);
      // Two step sizes disagree: a kink (e.g. an atom switching on) within a step. Skip.
      if (std::abs(fd - fd_small) > 1e-6 * std::max(1.0, std::abs(fd))) {
        kink = true;
        continue;
      }
      const double g = TraceEntry(gradient, k);
      ++entries_checked;
      nonzero += g != 0;
      if (!(std::abs(g - fd) <= 1e-5 * std::max(1.0, std::abs(fd)))) {
        ADD_FAILURE() << "formula " << ToString(*tree) << " at " << at << " gamma " << options.gamma
                      << " zeta " << options.zeta << " margin " << options.margin << "\n"
                      << TraceToString(trace) << "d loss / d "
                      << test_support::TraceEntryName(TestSignature(), trace, k) << ": adjoint "
                      << g << ", central difference " << fd;
        ++failures;
      }
    }
    cases_with_kinks += kink;
  }
  // Kinks must be rare on continuous traces, else the check above checks little.
  EXPECT_LT(cases_with_kinks, kNumTrials / 10);
  EXPECT_GT(nonzero, entries_checked / 10);
}

TEST(LossAndGradient, SoftMaxGradientIsTheSoftMaxWeights) {
  Signature s;
  s.AddSignal("q", 1);
  Evaluator eval(CompiledFormula::Compile("G(q <= 1)", s));
  Trace trace;
  Trace::Matrix q(3, 1);
  q << 2, 3, 0.5;  // losses 1, 2, 0
  trace.signals.push_back(q);
  for (SoftNormalization normalization : {SoftNormalization::kSum, SoftNormalization::kMean}) {
    LossOptions options;
    options.gamma = 0.5;
    options.normalization = normalization;
    Trace gradient;
    eval.LossAndGradient(trace, options, 0, &gradient);
    const double e1 = std::exp(1 / 0.5), e2 = std::exp(2 / 0.5), e0 = 1;
    const double z = e0 + e1 + e2;
    EXPECT_NEAR(gradient.signals[0](0, 0), e1 / z, 1e-12);
    EXPECT_NEAR(gradient.signals[0](1, 0), e2 / z, 1e-12);
    EXPECT_EQ(gradient.signals[0](2, 0), 0);  // q = 0.5 < 1: the atom is inactive
  }
}

TEST(LossAndGradient, ConstantsGetGradientsToo) {
  Signature s;
  s.AddSignal("p", 2);
  s.AddConstant("o", 2);
  Evaluator eval(CompiledFormula::Compile("F(dist(p, o) <= 0.1)", s));
  Trace trace;
  Trace::Matrix p(1, 2);
  p << 3, 4;
  trace.signals.push_back(p);
  trace.constants.push_back(Eigen::Vector2d(0, 0));
  LossOptions options;
  Trace gradient;
  const double loss = eval.LossAndGradient(trace, options, 0, &gradient);
  EXPECT_NEAR(loss, 4.9, 1e-12);  // one sample: no soft offset
  EXPECT_NEAR(gradient.signals[0](0, 0), 0.6, 1e-12);
  EXPECT_NEAR(gradient.signals[0](0, 1), 0.8, 1e-12);
  EXPECT_NEAR(gradient.constants[0](0), -0.6, 1e-12);
  EXPECT_NEAR(gradient.constants[0](1), -0.8, 1e-12);
}

TEST(LossAndGradient, SlowSpecGradientIsFiniteAndCorrectWhereTheTrajectoryIsAtRest) {
  // d(p) is zero at sample 0 by definition and at sample 1 because the trajectory pauses (a DMP
  // rollout repeats its first sample). norm() of a zero step must not poison the gradient.
  Signature s;
  s.AddSignal("p", 2);
  Evaluator eval(CompiledFormula::Compile("G(norm(d(p)) <= 0.015)", s));
  Trace trace;
  Trace::Matrix p(4, 2);
  p << 0, 0, 0, 0, 0.01, 0, 0.05, 0.01;
  trace.signals.push_back(p);
  for (double gamma : {0.005, 0.0}) {
    LossOptions options;
    options.gamma = gamma;
    Trace gradient;
    eval.LossAndGradient(trace, options, 0, &gradient);
    ASSERT_TRUE(gradient.signals[0].allFinite()) << "gamma " << gamma << "\n"
                                                 << gradient.signals[0];
    for (int k = 0; k < 8; ++k) {
      const double fd = CentralDifference(eval, trace, options, 0, k, 1e-7);
      EXPECT_NEAR(TraceEntry(gradient, k), fd, 1e-5 * std::max(1.0, std::abs(fd)))
          << "gamma " << gamma << " entry " << k;
    }
  }
  // At rest everywhere: satisfied, and the gradient is exactly zero.
  Trace still;
  still.signals.push_back(Trace::Matrix::Zero(5, 2));
  Trace gradient;
  const double loss = eval.LossAndGradient(still, LossOptions(), 0, &gradient);
  EXPECT_NEAR(loss, 0, 1e-15);
  ASSERT_TRUE(gradient.signals[0].allFinite()) << gradient.signals[0];
  EXPECT_EQ(gradient.signals[0].cwiseAbs().maxCoeff(), 0);
}

TEST(LossAndGradient, GradientIsFiniteOnRandomGridTraces) {
  // Ties, equalities and exact zeros everywhere (but no sqrt of 0 or division near 0 from the
  // generator): the gradient may pick any subgradient but must stay finite.
  RandomFormulaOptions options_gen;
  options_gen.smooth = true;  // no norm/dist of d(.) or of identical operands
  RandomFormulaGenerator gen(12, options_gen);
  int failures = 0;
  for (int trial = 0; trial < 1000 && failures < 10; ++trial) {
    FormulaPtr tree = gen.Formula();
    Evaluator eval(CompiledFormula::Compile(tree, TestSignature()));
    const Trace trace = gen.RandomTrace(gen.RandomLength(), /*continuous=*/false);
    LossOptions options;
    options.gamma = trial % 3 == 0 ? 0.0 : 0.05;
    Trace gradient;
    const double loss = eval.LossAndGradient(trace, options, 0, &gradient);
    bool finite = std::isfinite(loss);
    for (int k = 0; k < NumTraceEntries(gradient); ++k)
      finite = finite && std::isfinite(TraceEntry(gradient, k));
    if (!finite) {
      ADD_FAILURE() << "formula " << ToString(*tree) << " gamma " << options.gamma << "\n"
                    << TraceToString(trace) << "loss " << loss << ", gradient\n"
                    << TraceToString(gradient);
      ++failures;
    }
  }
}

}  // namespace
}  // namespace ltldmp::learn::ltl
