// Property tests of the LTL loss (learn/ltl/evaluate, forward, boolean) over thousands of
// seeded random formulas (every operator) and random traces on a grid of values (so that ties
// and equalities happen):
//  - the exact loss (gamma = 0) is 0 if and only if the formula is satisfied, and >= 0;
//  - !!f has the loss of f (exact and soft); !f has the opposite verdict;
//  - the soft loss tends to the exact loss as gamma -> 0, within a bound computed from the
//    tree: every soft max/min over n values is within gamma * ln(n) of the exact one and all of
//    them are 1-Lipschitz in the max norm, so the error at a node is at most gamma * ln(n) plus
//    the largest error among the values it combines.

#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <string>
#include <vector>

#include "learn/ltl/ast.h"
#include "learn/ltl/compile.h"
#include "learn/ltl/evaluate.h"
#include "tests/learn/ltl/random_formula.h"

namespace ltldmp::learn::ltl {
namespace {

using test_support::RandomFormulaGenerator;
using test_support::TermDim;
using test_support::TestSignature;
using test_support::TraceToString;

// ---- the soft-vs-exact bound ----------------------------------------------------------------

double Ln(long long n) { return n <= 1 ? 0.0 : std::log(static_cast<double>(n)); }

struct Range {
  long long first, last;
  long long size() const { return last >= first ? last - first + 1 : 0; }
};
Range WindowAt(const Window& w, int i, int length) {
  const long long hi = w.hi == Window::kUnbounded ? LLONG_MAX / 4 : static_cast<long long>(w.hi);
  return {static_cast<long long>(i) + w.lo, std::min<long long>(i + hi, length - 1)};
}

// Bound(f, positive)[i] / gamma: how far the soft loss of f (or of !f when !positive) at i can
// be from the exact one, in units of gamma, following the negation normal form of docs/ltl.md.
class SoftBound {
 public:
  explicit SoftBound(int length) : n_(length) {}

  std::vector<double> Of(const Formula& f, bool positive) {
    std::vector<double> out(n_, 0.0);
    switch (f.kind) {
      case FormulaKind::kTrue:
      case FormulaKind::kFalse:
        return out;
      case FormulaKind::kCompare: {
        // A negated vector <, <=, >=, > is a disjunction (soft min) of its components.
        const int dim = std::max(TermDim(*f.lhs), TermDim(*f.rhs));
        const bool ordered =
            f.comparison != Comparison::kEqual && f.comparison != Comparison::kNotEqual;
        if (!positive && ordered) std::fill(out.begin(), out.end(), Ln(dim));
        return out;
      }
      case FormulaKind::kNot:
        return Of(*f.args[0], !positive);
      case FormulaKind::kAnd:
      case FormulaKind::kOr: {
        for (const FormulaPtr& arg : f.args) {
          const std::vector<double> b = Of(*arg, positive);
          for (int i = 0; i < n_; ++i) out[i] = std::max(out[i], b[i]);
        }
        for (double& v : out) v += Ln(static_cast<long long>(f.args.size()));
        return out;
      }
      case FormulaKind::kImplies: {  // !a | b, negated a & !b
        const std::vector<double> a = Of(*f.args[0], !positive);
        const std::vector<double> b = Of(*f.args[1], positive);
        for (int i = 0; i < n_; ++i) out[i] = Ln(2) + std::max(a[i], b[i]);
        return out;
      }
      case FormulaKind::kNext:
      case FormulaKind::kWeakNext: {
        const std::vector<double> a = Of(*f.args[0], positive);
        for (int i = 0; i + 1 < n_; ++i) out[i] = a[i + 1];
        return out;
      }
      case FormulaKind::kAlways:
      case FormulaKind::kEventually:
        return WindowOp(Of(*f.args[0], positive), f.window);
      case FormulaKind::kUntil:
      case FormulaKind::kRelease:  // the same nesting of soft operators either way
        return Until(Of(*f.args[0], positive), Of(*f.args[1], positive), f.window);
      case FormulaKind::kWeakUntil: {
        const std::vector<double> a = Of(*f.args[0], positive);
        if (positive) {  // (f U g) | G f
          const std::vector<double> u = Until(a, Of(*f.args[1], true), {});
          const std::vector<double> g = WindowOp(a, {});
          for (int i = 0; i < n_; ++i) out[i] = Ln(2) + std::max(u[i], g[i]);
          return out;
        }
        // (f & !g) U (!f & !g)
        const std::vector<double> not_a = Of(*f.args[0], false);
        const std::vector<double> not_b = Of(*f.args[1], false);
        std::vector<double> lhs(n_), rhs(n_);
        for (int i = 0; i < n_; ++i) {
          lhs[i] = Ln(2) + std::max(a[i], not_b[i]);
          rhs[i] = Ln(2) + std::max(not_a[i], not_b[i]);
        }
        return Until(lhs, rhs, {});
      }
    }
    return out;
  }

 private:
  std::vector<double> WindowOp(const std::vector<double>& a, const Window& w) const {
    std::vector<double> out(n_, 0.0);
    for (int i = 0; i < n_; ++i) {
      const Range r = WindowAt(w, i, n_);
      if (r.size() == 0) continue;  // empty set: false_loss or 0, exactly
      double m = 0;
      for (long long t = r.first; t <= r.last; ++t) m = std::max(m, a[t]);
      out[i] = Ln(r.size()) + m;
    }
    return out;
  }

  // Outer soft op over k in the window of inner soft ops over {g_k} + {f_j : i <= j < k}.
  std::vector<double> Until(const std::vector<double>& f, const std::vector<double>& g,
                            const Window& w) const {
    std::vector<double> out(n_, 0.0);
    for (int i = 0; i < n_; ++i) {
      const Range r = WindowAt(w, i, n_);
      if (r.size() == 0) continue;
      double outer = 0;
      for (long long k = r.first; k <= r.last; ++k) {
        double m = g[k];
        for (long long j = i; j < k; ++j) m = std::max(m, f[j]);
        outer = std::max(outer, Ln(k - i + 1) + m);
      }
      out[i] = Ln(r.size()) + outer;
    }
    return out;
  }

  int n_;
};

double Tolerance(double x) { return 1e-9 * (1 + std::abs(x)); }

// ---- the properties ----------------------------------------------------------------------------

TEST(LossProperty, ExactLossIsZeroExactlyWhenSatisfiedAndNeverNegative) {
  RandomFormulaGenerator gen(1);
  constexpr int kNumTrials = 6000;
  int failures = 0, satisfied = 0;
  const double zetas[] = {0.25, 1, 3};
  for (int trial = 0; trial < kNumTrials && failures < 10; ++trial) {
    FormulaPtr tree = gen.Formula();
    auto f = CompiledFormula::Compile(tree, TestSignature());
    Evaluator eval(f);
    const Trace trace = gen.RandomTrace(gen.RandomLength(), /*continuous=*/trial % 10 == 0);
    const int at = gen.UniformInt(0, trace.length() - 1);
    LossOptions options;
    options.gamma = 0;
    options.zeta = zetas[gen.UniformInt(0, 2)];
    options.false_loss = zetas[gen.UniformInt(0, 2)];
    const Evaluation e = eval.Evaluate(trace, options, at);
    satisfied += e.satisfied;
    const bool ok = e.exact_loss >= 0 && (e.exact_loss == 0) == e.satisfied &&
                    e.loss == e.exact_loss && eval.Satisfied(trace, at) == e.satisfied &&
                    eval.Loss(trace, options, at) == e.exact_loss;
    if (!ok) {
      ADD_FAILURE() << "formula " << ToString(*tree) << "\nat " << at << " zeta " << options.zeta
                    << " false_loss " << options.false_loss << "\n"
                    << TraceToString(trace) << "exact loss " << e.exact_loss << ", loss " << e.loss
                    << ", satisfied " << e.satisfied << ", Satisfied() "
                    << eval.Satisfied(trace, at);
      ++failures;
    }
  }
  EXPECT_GT(satisfied, kNumTrials / 5);
  EXPECT_LT(satisfied, kNumTrials * 4 / 5);
}

TEST(LossProperty, NegationFlipsTheVerdictAndDoubleNegationKeepsTheLoss) {
  RandomFormulaGenerator gen(2);
  constexpr int kNumTrials = 5000;
  int failures = 0;
  for (int trial = 0; trial < kNumTrials && failures < 10; ++trial) {
    FormulaPtr tree = gen.Formula();
    FormulaPtr not_tree = MakeFormula(FormulaKind::kNot, {tree});
    FormulaPtr not_not_tree = MakeFormula(FormulaKind::kNot, {not_tree});
    Evaluator ef(CompiledFormula::Compile(tree, TestSignature()));
    Evaluator en(CompiledFormula::Compile(not_tree, TestSignature()));
    Evaluator enn(CompiledFormula::Compile(not_not_tree, TestSignature()));
    const Trace trace = gen.RandomTrace(gen.RandomLength(), false);
    const int at = gen.UniformInt(0, trace.length() - 1);
    LossOptions options;
    options.gamma = gen.Chance(0.5) ? 0.05 : 0.005;
    options.normalization = gen.Chance(0.5) ? SoftNormalization::kSum : SoftNormalization::kMean;
    const Evaluation e = ef.Evaluate(trace, options, at);
    const Evaluation n = en.Evaluate(trace, options, at);
    const Evaluation nn = enn.Evaluate(trace, options, at);
    const bool ok = n.satisfied == !e.satisfied && (n.exact_loss == 0) == n.satisfied &&
                    n.exact_loss >= 0 && nn.satisfied == e.satisfied &&
                    std::abs(nn.exact_loss - e.exact_loss) <= 1e-12 * (1 + e.exact_loss) &&
                    std::abs(nn.loss - e.loss) <= 1e-12 * (1 + std::abs(e.loss));
    if (!ok) {
      ADD_FAILURE() << "formula " << ToString(*tree) << "\nat " << at << " gamma " << options.gamma
                    << "\n"
                    << TraceToString(trace) << "f:   loss " << e.loss << " exact " << e.exact_loss
                    << " satisfied " << e.satisfied << "\n!f:  loss " << n.loss << " exact "
                    << n.exact_loss << " satisfied " << n.satisfied << "\n!!f: loss " << nn.loss
                    << " exact " << nn.exact_loss << " satisfied " << nn.satisfied;
      ++failures;
    }
  }
}

TEST(LossProperty, SoftLossTendsToTheExactLossWithinTheNormalisationBound) {
  RandomFormulaGenerator gen(3);
  constexpr int kNumTrials = 5000;
  const double gammas[] = {1e-2, 1e-3, 1e-4};
  int failures = 0;
  double largest_seen_ratio = 0;  // |soft - exact| / bound, over cases with bound > 0
  for (int trial = 0; trial < kNumTrials && failures < 10; ++trial) {
    FormulaPtr tree = gen.Formula();
    Evaluator eval(CompiledFormula::Compile(tree, TestSignature()));
    const Trace trace = gen.RandomTrace(gen.RandomLength(), /*continuous=*/trial % 4 == 0);
    const int at = gen.UniformInt(0, trace.length() - 1);
    const double units = SoftBound(trace.length()).Of(*tree, true)[at];
    LossOptions exact;
    exact.gamma = 0;
    const double exact_loss = eval.Loss(trace, exact, at);
    for (SoftNormalization normalization : {SoftNormalization::kSum, SoftNormalization::kMean}) {
      for (double gamma : gammas) {
        LossOptions options;
        options.gamma = gamma;
        options.normalization = normalization;
        const Evaluation e = eval.Evaluate(trace, options, at);
        const double bound = gamma * units;
        const double error = std::abs(e.loss - exact_loss);
        bool ok = std::isfinite(e.loss) && error <= bound + Tolerance(exact_loss) &&
                  std::abs(e.exact_loss - exact_loss) <= 1e-12 * (1 + exact_loss);
        // The mean soft max of non-negative values is at least their mean, the mean soft min at
        // least their min: the `mean` soft loss is never negative.
        if (normalization == SoftNormalization::kMean) ok = ok && e.loss >= -1e-12;
        if (bound > 0) largest_seen_ratio = std::max(largest_seen_ratio, error / bound);
        if (!ok) {
          ADD_FAILURE() << "formula " << ToString(*tree) << "\nat " << at << "\n"
                        << TraceToString(trace) << "normalization "
                        << (normalization == SoftNormalization::kSum ? "sum" : "mean") << " gamma "
                        << gamma << ": soft " << e.loss << ", exact " << exact_loss
                        << " (Evaluate's exact " << e.exact_loss << "), |soft - exact| " << error
                        << " > bound " << bound << " = gamma * " << units;
          ++failures;
        }
      }
    }
  }
  // The bound is not vacuous: some case comes close to it.
  EXPECT_GT(largest_seen_ratio, 0.3);
}

TEST(LossProperty, SoftLossIsFiniteAndMeanSoftLossIsNonNegativeForLargerGamma) {
  RandomFormulaGenerator gen(4);
  int failures = 0;
  for (int trial = 0; trial < 3000 && failures < 10; ++trial) {
    FormulaPtr tree = gen.Formula();
    Evaluator eval(CompiledFormula::Compile(tree, TestSignature()));
    const Trace trace = gen.RandomTrace(gen.RandomLength(), trial % 2 == 0);
    const int at = gen.UniformInt(0, trace.length() - 1);
    LossOptions options;
    options.gamma = gen.Uniform(0.05, 2);
    const double loss = eval.Loss(trace, options, at);
    if (!(std::isfinite(loss) && loss >= -1e-12)) {
      ADD_FAILURE() << "formula " << ToString(*tree) << " at " << at << " gamma " << options.gamma
                    << ": mean soft loss " << loss << "\n"
                    << TraceToString(trace);
      ++failures;
    }
  }
}

TEST(LossProperty, MarginRaisesTheSoftLossByAtMostTwiceTheMarginAndNotTheExactLoss) {
  // Every atom loss grows by at most margin per component (at most 2 components here) and
  // every soft max/min is monotone and 1-Lipschitz, so 0 <= loss(margin) - loss(0) <= 2 margin.
  RandomFormulaGenerator gen(5);
  int failures = 0;
  for (int trial = 0; trial < 3000 && failures < 10; ++trial) {
    FormulaPtr tree = gen.Formula();
    Evaluator eval(CompiledFormula::Compile(tree, TestSignature()));
    const Trace trace = gen.RandomTrace(gen.RandomLength(), trial % 2 == 0);
    const int at = gen.UniformInt(0, trace.length() - 1);
    LossOptions plain;
    plain.gamma = trial % 3 == 0 ? 0.0 : 0.02;
    LossOptions with_margin = plain;
    with_margin.margin = gen.Uniform(0, 0.3);
    const Evaluation a = eval.Evaluate(trace, plain, at);
    const Evaluation b = eval.Evaluate(trace, with_margin, at);
    const double rise = b.loss - a.loss;
    const bool ok = rise >= -1e-12 && rise <= 2 * with_margin.margin + Tolerance(a.loss) &&
                    a.exact_loss == b.exact_loss && a.satisfied == b.satisfied;
    if (!ok) {
      ADD_FAILURE() << "formula " << ToString(*tree) << " at " << at << " gamma " << plain.gamma
                    << " margin " << with_margin.margin << "\n"
                    << TraceToString(trace) << "loss " << a.loss << " -> " << b.loss << ", exact "
                    << a.exact_loss << " -> " << b.exact_loss << ", satisfied " << a.satisfied
                    << " -> " << b.satisfied;
      ++failures;
    }
  }
}

}  // namespace
}  // namespace ltldmp::learn::ltl
