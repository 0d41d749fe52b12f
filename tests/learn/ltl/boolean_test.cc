// Tests of learn/ltl/boolean: the Boolean verdict (LTL on finite traces, docs/ltl.md). An
// independent oracle written here straight from the definitions (for formulas over
// the scalar signal q) is compared with Evaluator::Satisfied on thousands of random cases;
// negation duality on random formulas over every operator; and hand-made cases.

#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <string>
#include <vector>

#include "learn/ltl/ast.h"
#include "learn/ltl/compile.h"
#include "learn/ltl/evaluate.h"
#include "learn/ltl/parser.h"
#include "tests/learn/ltl/random_formula.h"

namespace ltldmp::learn::ltl {
namespace {

using test_support::RandomFormulaGenerator;
using test_support::RandomFormulaOptions;
using test_support::TestSignature;

// ---- the oracle ------------------------------------------------------------------------------

// Value at sample i of a simple scalar term over q: q, numbers, d(x), -x, abs(x), x + y.
double OracleTerm(const Term& term, const std::vector<double>& q, int i) {
  switch (term.kind) {
    case TermKind::kName:
      EXPECT_EQ(term.name, "q");
      return q[i];
    case TermKind::kNumber:
      return term.numbers[0];
    case TermKind::kDiff:  // x_i - x_{i-1}, zero at i = 0
      return i == 0 ? 0.0 : OracleTerm(*term.args[0], q, i) - OracleTerm(*term.args[0], q, i - 1);
    case TermKind::kNeg:
      return -OracleTerm(*term.args[0], q, i);
    case TermKind::kAbs:
      return std::abs(OracleTerm(*term.args[0], q, i));
    case TermKind::kAdd:
      return OracleTerm(*term.args[0], q, i) + OracleTerm(*term.args[1], q, i);
    default:
      ADD_FAILURE() << "oracle: unsupported term " << ToString(term);
      return 0;
  }
}

bool OracleCompare(double a, Comparison c, double b) {
  switch (c) {
    case Comparison::kLess:
      return a < b;
    case Comparison::kLessEqual:
      return a <= b;
    case Comparison::kEqual:
      return a == b;
    case Comparison::kNotEqual:
      return a != b;
    case Comparison::kGreaterEqual:
      return a >= b;
    case Comparison::kGreater:
      return a > b;
  }
  return false;
}

// The samples [i + lo, min(i + hi, T - 1)] of a window at i (empty when first > last).
struct Range {
  long long first, last;
};
Range WindowAt(const Window& w, int i, int length) {
  const long long hi = w.hi == Window::kUnbounded ? LLONG_MAX / 4 : static_cast<long long>(w.hi);
  return {static_cast<long long>(i) + w.lo, std::min<long long>(i + hi, length - 1)};
}

// Truth value of `f` at every sample (index i of the result), from docs/ltl.md:
//   X f at the last sample is false, WX f true; G, F over [i, T) or the window;
//   f U g: g at some k in the window and f at every j in [i, k); f W g = (f U g) | G f;
//   f R g: at every k in the window, g at k or f at some j in [i, k).
std::vector<bool> Oracle(const Formula& f, const std::vector<double>& q) {
  const int n = static_cast<int>(q.size());
  std::vector<bool> out(n, false);
  std::vector<std::vector<bool>> a;
  for (const FormulaPtr& arg : f.args) a.push_back(Oracle(*arg, q));
  auto until = [&](const std::vector<bool>& lhs, const std::vector<bool>& rhs, Window w, int i) {
    const Range r = WindowAt(w, i, n);
    for (long long k = r.first; k <= r.last; ++k) {
      bool lhs_before = true;
      for (long long j = i; j < k; ++j) lhs_before = lhs_before && lhs[j];
      if (rhs[k] && lhs_before) return true;
    }
    return false;
  };
  for (int i = 0; i < n; ++i) {
    bool v = false;
    switch (f.kind) {
      case FormulaKind::kTrue:
        v = true;
        break;
      case FormulaKind::kFalse:
        v = false;
        break;
      case FormulaKind::kCompare:
        v = OracleCompare(OracleTerm(*f.lhs, q, i), f.comparison, OracleTerm(*f.rhs, q, i));
        break;
      case FormulaKind::kNot:
        v = !a[0][i];
        break;
      case FormulaKind::kAnd:
        v = true;
        for (const auto& x : a) v = v && x[i];
        break;
      case FormulaKind::kOr:
        v = false;
        for (const auto& x : a) v = v || x[i];
        break;
      case FormulaKind::kImplies:
        v = !a[0][i] || a[1][i];
        break;
      case FormulaKind::kNext:
        v = i + 1 < n && a[0][i + 1];
        break;
      case FormulaKind::kWeakNext:
        v = i + 1 >= n || a[0][i + 1];
        break;
      case FormulaKind::kAlways: {
        const Range r = WindowAt(f.window, i, n);
        v = true;
        for (long long t = r.first; t <= r.last; ++t) v = v && a[0][t];
        break;
      }
      case FormulaKind::kEventually: {
        const Range r = WindowAt(f.window, i, n);
        v = false;
        for (long long t = r.first; t <= r.last; ++t) v = v || a[0][t];
        break;
      }
      case FormulaKind::kUntil:
        v = until(a[0], a[1], f.window, i);
        break;
      case FormulaKind::kWeakUntil: {
        bool always = true;
        for (int t = i; t < n; ++t) always = always && a[0][t];
        v = until(a[0], a[1], Window{}, i) || always;
        break;
      }
      case FormulaKind::kRelease: {
        const Range r = WindowAt(f.window, i, n);
        v = true;
        for (long long k = r.first; k <= r.last; ++k) {
          bool lhs_before = false;
          for (long long j = i; j < k; ++j) lhs_before = lhs_before || a[0][j];
          v = v && (a[1][k] || lhs_before);
        }
        break;
      }
    }
    out[i] = v;
  }
  return out;
}

Signature QSignature() {
  Signature s;
  s.AddSignal("q", 1);
  return s;
}

Trace QTrace(const std::vector<double>& q) {
  Trace t;
  t.signals.push_back(Eigen::Map<const Eigen::VectorXd>(q.data(), q.size()));
  return t;
}

std::string ToText(const std::vector<double>& q) {
  std::string s = "q = [";
  for (size_t i = 0; i < q.size(); ++i) s += (i ? ", " : "") + std::to_string(q[i]);
  return s + "]";
}

TEST(Satisfied, AgreesWithAnIndependentOracleOnRandomScalarFormulas) {
  RandomFormulaOptions options;
  options.scalar_atoms_only = true;
  RandomFormulaGenerator gen(31337, options);
  constexpr int kNumTrials = 6000;
  int failures = 0, satisfied = 0, checked = 0;
  for (int trial = 0; trial < kNumTrials && failures < 10; ++trial) {
    FormulaPtr tree = gen.Formula();
    auto f = CompiledFormula::Compile(tree, QSignature());
    Evaluator eval(f);
    const int length = gen.RandomLength();
    std::vector<double> q(length);
    for (double& v : q) v = 0.25 * gen.UniformInt(-4, 4);
    const Trace trace = QTrace(q);
    const std::vector<bool> expected = Oracle(*tree, q);
    // Every start index, not only 0.
    for (int at = 0; at < length; ++at) {
      const bool got = eval.Satisfied(trace, at);
      ++checked;
      satisfied += expected[at];
      if (got != expected[at]) {
        ADD_FAILURE() << "formula " << ToString(*tree) << "\n"
                      << ToText(q) << "\nat " << at << ": oracle says " << expected[at]
                      << ", Satisfied() says " << got;
        ++failures;
        break;
      }
    }
  }
  // The cases must not be trivial: both verdicts occur often.
  EXPECT_GT(satisfied, checked / 5);
  EXPECT_LT(satisfied, checked * 4 / 5);
}

// ---- negation duality on random formulas over every operator -------------------------------

TEST(Satisfied, NegationFlipsTheVerdictOnRandomFormulas) {
  RandomFormulaGenerator gen(2718);
  int failures = 0;
  for (int trial = 0; trial < 5000 && failures < 10; ++trial) {
    FormulaPtr tree = gen.Formula();
    auto f = CompiledFormula::Compile(tree, TestSignature());
    auto not_f = CompiledFormula::Compile(MakeFormula(FormulaKind::kNot, {tree}), TestSignature());
    Evaluator ef(f), en(not_f);
    const Trace trace = gen.RandomTrace(gen.RandomLength(), false);
    const int at = gen.UniformInt(0, trace.length() - 1);
    if (ef.Satisfied(trace, at) == en.Satisfied(trace, at)) {
      ADD_FAILURE() << "Satisfied(f) == Satisfied(!f) for f = " << ToString(*tree) << " at " << at
                    << "\n"
                    << test_support::TraceToString(trace);
      ++failures;
    }
  }
}

// ---- hand-made cases -------------------------------------------------------------------------

bool Holds(const std::string& text, const std::vector<double>& q, int at = 0) {
  return Evaluator(CompiledFormula::Compile(text, QSignature())).Satisfied(QTrace(q), at);
}

TEST(Satisfied, NextIsStrongAndWeakNextIsWeakAtTheLastSample) {
  const std::vector<double> q = {0, 3};
  EXPECT_TRUE(Holds("X(q >= 1)", q, 0));
  EXPECT_FALSE(Holds("X(q <= 1)", q, 0));
  EXPECT_FALSE(Holds("X(q >= 1)", q, 1));
  EXPECT_FALSE(Holds("X true", q, 1));
  EXPECT_TRUE(Holds("WX false", q, 1));
  EXPECT_FALSE(Holds("WX false", q, 0));
  EXPECT_TRUE(Holds("!X(q >= 1)", q, 1));
  EXPECT_FALSE(Holds("!WX(q >= 1)", q, 1));
  EXPECT_FALSE(Holds("X true", {0}, 0));
  EXPECT_TRUE(Holds("WX false", {0}, 0));
}

TEST(Satisfied, StrongUntilNeedsTheRightSideWeakUntilDoesNot) {
  const std::vector<double> q = {-1, -2, 0};
  EXPECT_FALSE(Holds("q <= 0 U q >= 5", q));
  EXPECT_TRUE(Holds("q <= 0 W q >= 5", q));
  EXPECT_TRUE(Holds("q <= 0 U q >= 0", q));
  EXPECT_TRUE(Holds("q <= -1 U q >= 0", q));
  EXPECT_FALSE(Holds("q <= -1 U q >= 0", {-1, -0.5, -2, 0}));  // f fails at 1, before g at 3
  EXPECT_FALSE(Holds("q <= 0 W q >= 5", {-1, 2, 7}));
  EXPECT_TRUE(Holds("q <= 0 W q >= 5", {-1, 0, 7}));
}

TEST(Satisfied, ReleaseHoldsUntilAndIncludingTheReleasingSample) {
  // g = q <= 0 must hold up to and including the first sample where f = q >= 5 holds.
  EXPECT_TRUE(Holds("q >= 5 R q <= 0", {0, 0, 0}));
  EXPECT_FALSE(Holds("q >= 5 R q <= 0", {0, -1, 0, 3}));
  EXPECT_FALSE(Holds("q >= 5 R q <= 0", {0, 0, 6, 3}));  // g fails at the releasing sample
  EXPECT_FALSE(Holds("q >= 5 R q <= 0", {0, -6, 0, 3}));
  EXPECT_TRUE(Holds("q >= 5 R (q <= 0 | q >= 5)", {0, 0, 6, 3}));  // released at 2
}

TEST(Satisfied, WindowsRunFromILoToMinIHiAndTheEnd) {
  const std::vector<double> q = {5, 0, 0, 7};
  EXPECT_TRUE(Holds("G[1,2](q <= 0)", q));
  EXPECT_FALSE(Holds("G[1,3](q <= 0)", q));
  EXPECT_FALSE(Holds("G[2,10](q <= 0)", q));
  EXPECT_FALSE(Holds("G[0,0](q <= 0)", q));
  EXPECT_TRUE(Holds("G[0,0](q <= 0)", q, 1));
  EXPECT_FALSE(Holds("F[1,2](q >= 5)", q));
  EXPECT_TRUE(Holds("F[0,1](q >= 5)", q));
  EXPECT_TRUE(Holds("F[3,9](q >= 5)", q));
  EXPECT_TRUE(Holds("F[2,9](q >= 5)", q, 1));
  // Empty windows: G is true, F is false.
  EXPECT_TRUE(Holds("G[5,7] false", q));
  EXPECT_FALSE(Holds("F[5,7] true", q));
  EXPECT_TRUE(Holds("G[1,2] false", q, 3));
  EXPECT_FALSE(Holds("F[1,2] true", q, 3));
}

TEST(Satisfied, BoundedUntilAndReleaseLookBackToI) {
  // f must hold on [i, k), not only on [i + lo, k).
  EXPECT_FALSE(Holds("q <= 0 U[1,2] q >= 5", {0, 3, 6, 0}));
  EXPECT_TRUE(Holds("q <= 0 U[1,2] q >= 5", {0, 0, 6, 0}));
  EXPECT_FALSE(Holds("q <= 0 U[1,2] q >= 5", {1, 0, 6, 0}));
  EXPECT_FALSE(Holds("q <= 0 U[0,1] q >= 5", {0, 0, 6, 0}));  // g only at 2
  EXPECT_FALSE(Holds("q <= 0 U[5,6] true", {0, 0, 0}));       // empty window
  // R: f before the window releases g inside it.
  EXPECT_FALSE(Holds("q >= 5 R[1,2] q <= 0", {0, 0, 3, 0}));
  EXPECT_TRUE(Holds("q >= 5 R[1,2] q <= 0", {6, 0, 3, 0}));
  EXPECT_TRUE(Holds("q >= 5 R[5,6] false", {0, 0, 0}));  // empty window
}

TEST(Satisfied, VectorComparisonsHoldComponentwiseAndNotEqualWhenOneDiffers) {
  Signature s;
  s.AddSignal("p", 2);
  s.AddConstant("o", 2);
  auto check = [&](const std::string& text, Eigen::Vector2d p, Eigen::Vector2d o) {
    Trace t;
    t.signals.push_back(p.transpose());
    t.constants.push_back(o);
    return Evaluator(CompiledFormula::Compile(text, s)).Satisfied(t);
  };
  const Eigen::Vector2d p(1, 2), o(1, 3);
  EXPECT_TRUE(check("p <= o", p, o));
  EXPECT_FALSE(check("p < o", p, o));
  EXPECT_FALSE(check("p >= o", p, o));
  EXPECT_TRUE(check("p != o", p, o));
  EXPECT_FALSE(check("p == o", p, o));
  EXPECT_TRUE(check("!(p >= o)", p, o));
  EXPECT_TRUE(check("p == o", o, o));
  EXPECT_FALSE(check("p != o", o, o));
  EXPECT_TRUE(check("p[0] == o[0]", p, o));
}

TEST(Satisfied, DifferenceIsZeroAtTheFirstSample) {
  EXPECT_TRUE(Holds("d(q) == 0", {3, 5}));
  EXPECT_TRUE(Holds("X(d(q) == 2)", {3, 5}));
  EXPECT_TRUE(Holds("d(q) == 2", {3, 5}, 1));
  EXPECT_FALSE(Holds("G(d(d(q)) == 0)", {1, 2, 3, 4}));  // d(d(q)) = 0, 1, 0, 0
  EXPECT_TRUE(Holds("X X G(d(d(q)) == 0)", {1, 2, 3, 4}));
}

}  // namespace
}  // namespace ltldmp::learn::ltl
