// Tests of learn/ltl/forward: SoftLoss<double> is Evaluator::Loss (to rounding), and
// SoftLoss<ceres::Jet> differentiates the same loss: seeded one parameter at a time, its
// derivative parts equal the adjoint gradient of Evaluator::LossAndGradient to ~1e-10 on
// random smooth formulas, for every signal sample and every constant component.

#include "learn/ltl/forward.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "learn/ltl/compile.h"
#include "learn/ltl/evaluate.h"
#include "learn/ltl/soft_loss_impl.h"
#include "tests/learn/ltl/random_formula.h"

namespace ltldmp::learn::ltl {
namespace {

using test_support::ConvertTrace;
using test_support::NumTraceEntries;
using test_support::RandomFormulaGenerator;
using test_support::RandomFormulaOptions;
using test_support::TestSignature;
using test_support::TraceToString;

using Jet = ceres::Jet<double, 1>;

// Entry k of a trace of any scalar, in the order of test_support::TraceEntry.
template <typename Scalar>
Scalar& Entry(TraceT<Scalar>& trace, int k) {
  for (auto& s : trace.signals) {
    if (k < s.size()) return s(k / s.cols(), k % s.cols());
    k -= static_cast<int>(s.size());
  }
  for (auto& c : trace.constants) {
    if (k < c.size()) return c(k);
    k -= static_cast<int>(c.size());
  }
  ADD_FAILURE() << "entry out of range";
  static Scalar dummy;
  return dummy;
}

LossOptions RandomOptions(RandomFormulaGenerator& gen, bool allow_exact) {
  LossOptions options;
  const int pick = gen.UniformInt(allow_exact ? 0 : 1, 3);
  options.gamma = pick == 0 ? 0.0 : pick == 1 ? 0.005 : pick == 2 ? 0.1 : gen.Uniform(0.05, 0.5);
  options.normalization = gen.Chance(0.5) ? SoftNormalization::kSum : SoftNormalization::kMean;
  options.zeta = gen.Chance(0.5) ? 1.0 : 0.3;
  options.false_loss = gen.Chance(0.5) ? 1.0 : 2.0;
  options.margin = gen.Chance(0.5) ? 0.0 : 0.1;
  return options;
}

TEST(SoftLoss, DoubleEqualsEvaluatorLoss) {
  RandomFormulaGenerator gen(8);
  int failures = 0;
  for (int trial = 0; trial < 2000 && failures < 10; ++trial) {
    FormulaPtr tree = gen.Formula();
    auto f = CompiledFormula::Compile(tree, TestSignature());
    Evaluator eval(f);
    const Trace trace = gen.RandomTrace(gen.RandomLength(), trial % 2 == 1);
    const int at = gen.UniformInt(0, trace.length() - 1);
    const LossOptions options = RandomOptions(gen, /*allow_exact=*/true);
    const double expected = eval.Loss(trace, options, at);
    const double got = SoftLoss<double>(*f, trace, options, at);
    if (!(std::abs(got - expected) <= 1e-12 * std::max(1.0, std::abs(expected)))) {
      ADD_FAILURE() << "formula " << ToString(*tree) << " at " << at << " gamma " << options.gamma
                    << " margin " << options.margin << "\n"
                    << TraceToString(trace) << "Evaluator::Loss " << expected
                    << ", SoftLoss<double> " << got;
      ++failures;
    }
  }
}

TEST(SoftLoss, JetDerivativesEqualTheAdjointGradient) {
  RandomFormulaOptions smooth;
  smooth.smooth = true;
  RandomFormulaGenerator gen(9, smooth);
  int failures = 0, entries_checked = 0, nonzero = 0;
  for (int trial = 0; trial < 300 && failures < 10; ++trial) {
    FormulaPtr tree = gen.Formula();
    auto f = CompiledFormula::Compile(tree, TestSignature());
    Evaluator eval(f);
    const Trace trace = gen.RandomTrace(gen.RandomLength(), /*continuous=*/true);
    const int at = gen.UniformInt(0, trace.length() - 1);
    const LossOptions options = RandomOptions(gen, /*allow_exact=*/false);
    Trace gradient;
    const double loss = eval.LossAndGradient(trace, options, at, &gradient);
    ASSERT_EQ(NumTraceEntries(gradient), NumTraceEntries(trace));
    const TraceT<Jet> base = ConvertTrace<Jet>(trace);
    for (int k = 0; k < NumTraceEntries(trace) && failures < 10; ++k) {
      TraceT<Jet> seeded = base;
      Entry(seeded, k).v[0] = 1;
      const Jet jet = SoftLoss<Jet>(*f, seeded, options, at);
      const double adjoint = test_support::TraceEntry(gradient, k);
      ++entries_checked;
      nonzero += adjoint != 0;
      const bool ok = std::abs(jet.a - loss) <= 1e-12 * std::max(1.0, std::abs(loss)) &&
                      std::abs(jet.v[0] - adjoint) <= 1e-10 * std::max(1.0, std::abs(adjoint));
      if (!ok) {
        ADD_FAILURE() << "formula " << ToString(*tree) << " at " << at << " gamma " << options.gamma
                      << " margin " << options.margin << "\n"
                      << TraceToString(trace) << "d loss / d "
                      << test_support::TraceEntryName(TestSignature(), trace, k) << ": Jet "
                      << jet.v[0] << ", adjoint " << adjoint << " (loss: Jet " << jet.a
                      << ", Evaluator " << loss << ")";
        ++failures;
      }
    }
  }
  // Not a vacuous comparison of zeros.
  EXPECT_GT(nonzero, entries_checked / 10);
}

TEST(SoftLoss, JetGradientOfSlowSpecIsFiniteWhenTheTrajectoryPauses) {
  // A DMP rollout starts at rest: d(p) is exactly zero at sample 0 and often at sample 1.
  Signature s;
  s.AddSignal("p", 2);
  auto f = CompiledFormula::Compile("G(norm(d(p)) <= 0.015)", s);
  Trace trace;
  Trace::Matrix p(4, 2);
  p << 0, 0, 0, 0, 0.01, 0, 0.05, 0.01;
  trace.signals.push_back(p);
  const LossOptions options;
  Trace gradient;
  Evaluator(f).LossAndGradient(trace, options, 0, &gradient);
  for (int k = 0; k < 8; ++k) {
    TraceT<Jet> seeded = ConvertTrace<Jet>(trace);
    Entry(seeded, k).v[0] = 1;
    const Jet jet = SoftLoss<Jet>(*f, seeded, options, 0);
    EXPECT_TRUE(std::isfinite(jet.v[0])) << "entry " << k;
    EXPECT_NEAR(jet.v[0], test_support::TraceEntry(gradient, k), 1e-10) << "entry " << k;
  }
}

}  // namespace
}  // namespace ltldmp::learn::ltl
