// Hand-computed cases of the signed robustness semantics (learn/ltl/robust_combine.h,
// robustness_impl.h): each semantics' value on small formulas and traces, the finite-trace
// conventions (X and empty windows), lse's sign flip (it is not sound), the counterexamples to
// "loss at gamma = 0 == max(0, -classical rho)" that robustness_property_test.cc excludes, and
// regression cases for the fixes found by the property tests.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "learn/ltl/compile.h"
#include "learn/ltl/evaluate.h"
#include "tests/learn/ltl/random_formula.h"

namespace ltldmp::learn::ltl {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Signals q, r (scalar) and p (2-D); constant o (2-D).
Signature TestSignature() {
  Signature s;
  s.AddSignal("q", 1);
  s.AddSignal("r", 1);
  s.AddSignal("p", 2);
  s.AddConstant("o", 2);
  return s;
}

// A trace with q and r as given (same length), p and o zero unless given.
Trace MakeTrace(const std::vector<double>& q, const std::vector<double>& r = {},
                const std::vector<std::vector<double>>& p = {}, std::vector<double> o = {0, 0}) {
  const int n = static_cast<int>(q.size());
  Trace trace;
  Trace::Matrix mq(n, 1), mr(n, 1), mp = Trace::Matrix::Zero(n, 2);
  for (int t = 0; t < n; ++t) {
    mq(t, 0) = q[t];
    mr(t, 0) = r.empty() ? 0.0 : r[t];
    if (!p.empty()) mp.row(t) << p[t][0], p[t][1];
  }
  trace.signals = {mq, mr, mp};
  trace.constants = {Eigen::Vector2d(o[0], o[1])};
  return trace;
}

double Rho(const std::string& formula, const Trace& trace, Semantics semantics, int at = 0,
           RobustnessParameters parameters = {}) {
  Evaluator eval(CompiledFormula::Compile(formula, TestSignature()));
  LossOptions options;
  options.semantics = semantics;
  options.robustness = parameters;
  return eval.Robustness(trace, options, at);
}

double ExactLoss(const std::string& formula, const Trace& trace, int at = 0) {
  Evaluator eval(CompiledFormula::Compile(formula, TestSignature()));
  LossOptions options;
  options.gamma = 0;
  return eval.Loss(trace, options, at);
}

std::string Name(Semantics semantics) {
  for (const auto& entry : kSemanticsNames) {
    if (entry.value == semantics) return std::string(entry.name);
  }
  return "?";
}

bool Satisfied(const std::string& formula, const Trace& trace, int at = 0) {
  Evaluator eval(CompiledFormula::Compile(formula, TestSignature()));
  return eval.Satisfied(trace, at);
}

TEST(Robustness, ClassicalAtomsAndOperators) {
  const Trace trace = MakeTrace({0.5, 0.2, 0.9}, {-0.1, -0.3, 0.4}, {{1, 0.5}, {0, 0}, {0, 0}});
  const Semantics c = Semantics::kClassical;
  EXPECT_DOUBLE_EQ(Rho("q > 0", trace, c), 0.5);
  EXPECT_DOUBLE_EQ(Rho("q <= 0.75", trace, c), 0.25);
  EXPECT_DOUBLE_EQ(Rho("q == 0.25", trace, c), -0.25);
  EXPECT_DOUBLE_EQ(Rho("q != 0.25", trace, c), 0.25);
  EXPECT_DOUBLE_EQ(Rho("G(q > 0)", trace, c), 0.2);
  EXPECT_DOUBLE_EQ(Rho("F(q > 0.6)", trace, c), 0.3);
  EXPECT_DOUBLE_EQ(Rho("G[1,1](q > 0)", trace, c), 0.2);
  // r > 0 first holds at 2 (0.4); q > 0 holds before: min(0.4, 0.5, 0.2) = 0.2, against
  // k = 0: -0.1 and k = 1: min(-0.3, 0.5).
  EXPECT_DOUBLE_EQ(Rho("(q > 0) U (r > 0)", trace, c), 0.2);
  // R: for every k, r > 0 at k or q > 0 before: k = 0: -0.1; k = 1: max(-0.3, 0.5) = 0.5;
  // k = 2: max(0.4, 0.5, 0.2) = 0.5. The minimum is -0.1.
  EXPECT_DOUBLE_EQ(Rho("(q > 0) R (r > 0)", trace, c), -0.1);
  // p <= o at 0: components o - p = (-1, -0.5): a conjunction, the minimum -1; p == o is
  // -|p - o| = -sqrt(1.25); its negation, a disjunction of the negated components, is +1.
  EXPECT_DOUBLE_EQ(Rho("p <= o", trace, c), -1);
  EXPECT_DOUBLE_EQ(Rho("p == o", trace, c), -std::sqrt(1.25));
  EXPECT_DOUBLE_EQ(Rho("!(p <= o)", trace, c), 1);
  // Finite-trace conventions: X false and WX true at the last sample, empty windows.
  EXPECT_EQ(Rho("X(q > 0)", trace, c, 2), -kInf);
  EXPECT_EQ(Rho("WX(q > 0)", trace, c, 2), kInf);
  EXPECT_DOUBLE_EQ(Rho("X(q > 0)", trace, c, 1), 0.9);
  EXPECT_EQ(Rho("F[5,6](q > 0)", trace, c), -kInf);
  EXPECT_EQ(Rho("G[5,6](q > 0)", trace, c), kInf);
  EXPECT_EQ(Rho("true", trace, c), kInf);
  EXPECT_EQ(Rho("false", trace, c), -kInf);
}

TEST(Robustness, LseAgmDgmsrAndCumulativeByHand) {
  const Trace trace = MakeTrace({0.5, -1, 0.25}, {0.2, 0.2, 0.2});
  // lse, tau = 0.1: G(q > 0) = -0.1 ln(e^-5 + e^10 + e^-2.5).
  RobustnessParameters lse;
  lse.temperature = 0.1;
  EXPECT_NEAR(Rho("G(q > 0)", trace, Semantics::kLse, 0, lse),
              -0.1 * std::log(std::exp(-5.0) + std::exp(10.0) + std::exp(-2.5)), 1e-14);
  // agm: some argument <= 0: the mean of the non-positive ones, (-1) / 3; all positive: the
  // geometric mean of 1 + x minus 1.
  EXPECT_NEAR(Rho("G(q > 0)", trace, Semantics::kAgm), -1.0 / 3, 1e-15);
  EXPECT_NEAR(Rho("(q > 0) & (r > 0)", trace, Semantics::kAgm), std::sqrt(1.5 * 1.2) - 1, 1e-15);
  // F is the dual: positive parts' mean when some argument is > 0, (0.5 + 0.25) / 3.
  EXPECT_NEAR(Rho("F(q > 0)", trace, Semantics::kAgm), 0.75 / 3, 1e-15);
  // agm_scale 0.25 clamps q = 0.5 to 1 and -1 to -1; true is 1.
  RobustnessParameters scaled;
  scaled.agm_scale = 0.25;
  EXPECT_EQ(Rho("q > 0", trace, Semantics::kAgm, 0, scaled), 1);
  EXPECT_EQ(Rho("q > 0", trace, Semantics::kAgm, 1, scaled), -1);
  EXPECT_EQ(Rho("true", trace, Semantics::kAgm), 1);
  EXPECT_EQ(Rho("false", trace, Semantics::kAgm), -1);
  // dgmsr, eps 1e-3, p 2, w 1: some argument <= 0: sqrt(eps) - (eps^2 + (1/3) 1^4)^(1/4);
  // all positive: (eps^2 + (0.5 0.2)^2)^(1/4) - sqrt(eps).
  RobustnessParameters dgmsr;
  dgmsr.dgmsr_eps = 1e-3;
  EXPECT_NEAR(Rho("G(q > 0)", trace, Semantics::kDgmsr, 0, dgmsr),
              std::sqrt(1e-3) - std::pow(1e-6 + 1.0 / 3, 0.25), 1e-14);
  EXPECT_NEAR(Rho("(q > 0) & (r > 0)", trace, Semantics::kDgmsr, 0, dgmsr),
              std::pow(1e-6 + 0.01, 0.25) - std::sqrt(1e-3), 1e-14);
  // cumulative: F sums, rho+ = 0.5 + 0.25, rho- = -1; G takes the minimum, rho+ = 0 (so rho is
  // rho- = -1).
  Evaluator f(CompiledFormula::Compile("F(q > 0)", TestSignature()));
  LossOptions cumulative;
  cumulative.semantics = Semantics::kCumulative;
  double plus = 0, minus = 0;
  EXPECT_DOUBLE_EQ(f.Robustness(trace, cumulative, 0, nullptr, &plus, &minus), 0.75);
  EXPECT_DOUBLE_EQ(plus, 0.75);
  EXPECT_DOUBLE_EQ(minus, -1);
  Evaluator g(CompiledFormula::Compile("G(q > 0)", TestSignature()));
  EXPECT_DOUBLE_EQ(g.Robustness(trace, cumulative, 0, nullptr, &plus, &minus), -1);
  EXPECT_EQ(plus, 0);
  EXPECT_DOUBLE_EQ(minus, -1);
}

TEST(Robustness, LseSignFlipFoundByTheRandomSearch) {
  // The first lse (default tau 0.005) sign disagreement that
  // RobustnessProperty.SoundSemanticsHaveTheSignOfTheVerdict finds (seed 101), kept as it
  // printed it. The formula does not read p (zero here).
  const std::string formula = "!(o[0] < c) U (o[1] <= c * q * o[1])";
  const std::vector<double> q = {-0.86482703561442564, 0.39768583043724215,   0.3791311594339708,
                                 -0.12444788292451725, -0.030267047175851824, -0.38619805518685646,
                                 0.18294691495736415,  0.16684708694691186,   0.18952349605434771,
                                 0.82236541631371352,  0.10661074710927942,   -0.94598953377600625};
  Trace trace = MakeZeroTrace(test_support::TestSignature(), static_cast<int>(q.size()));
  for (size_t t = 0; t < q.size(); ++t) trace.signals[1](static_cast<int>(t), 0) = q[t];
  trace.constants[0] << 0.60772897675152104, 0.0035677574322179328;
  trace.constants[1] << -0.65585753962797999;
  Evaluator eval(CompiledFormula::Compile(formula, test_support::TestSignature()));
  LossOptions lse, classical;
  lse.semantics = Semantics::kLse;
  classical.semantics = Semantics::kClassical;
  EXPECT_FALSE(eval.Satisfied(trace, 0));
  EXPECT_LT(eval.Robustness(trace, classical, 0), 0);
  EXPECT_NEAR(eval.Robustness(trace, lse, 0), 0.0090149121227016127, 1e-15);
}

TEST(Robustness, LseIsNotSound) {
  // The smallest case, by hand: G over three samples that each hold by 0.001. The soft minimum
  // is 0.001 - 0.005 ln 3 = -0.00449 < 0 although the formula holds; classical gives 0.001.
  const Trace trace = MakeTrace({0.001, 0.001, 0.001});
  EXPECT_TRUE(Satisfied("G(q > 0)", trace));
  EXPECT_NEAR(Rho("G(q > 0)", trace, Semantics::kLse), 0.001 - 0.005 * std::log(3.0), 1e-15);
  EXPECT_LT(Rho("G(q > 0)", trace, Semantics::kLse), 0);
  EXPECT_DOUBLE_EQ(Rho("G(q > 0)", trace, Semantics::kClassical), 0.001);
  // And the mirror image: F over samples that each fail by 0.001 is violated, lse is > 0.
  const Trace failing = MakeTrace({-0.001, -0.001, -0.001});
  EXPECT_FALSE(Satisfied("F(q > 0)", failing));
  EXPECT_GT(Rho("F(q > 0)", failing, Semantics::kLse), 0);
}

TEST(Robustness, WhereTheLossIsNotTheNegativePartOfClassicalRobustness) {
  // One counterexample each to exact loss == max(0, -rho) (robustness_property_test.cc).
  auto both = [](const std::string& formula, const Trace& trace, int at, double loss, double rho) {
    EXPECT_DOUBLE_EQ(ExactLoss(formula, trace, at), loss) << formula;
    EXPECT_EQ(Rho(formula, trace, Semantics::kClassical, at), rho) << formula;
  };
  // A 2-D order: the loss sums the components' violations (1 + 1), rho is the minimum (-1).
  both("p <= o", MakeTrace({0}, {0}, {{1, 1}}), 0, 2, -1);
  // false, X at the last sample and an empty F window: loss false_loss (1), rho -inf.
  both("false", MakeTrace({0}), 0, 1, -kInf);
  both("X(q > 0)", MakeTrace({0.5, 0.5}), 1, 1, -kInf);
  both("F[3,4](q > 0)", MakeTrace({0.5, 0.5}), 0, 1, -kInf);
  // false absorbed by a disjunction still caps the loss: min(1, 1.65) vs rho = -1.65.
  both("false | q <= -0.75", MakeTrace({0.9}), 0, 1, -1.65);
  // A violated != and a strict tie: loss zeta (1), rho 0.
  both("q != 0.5", MakeTrace({0.5}), 0, 1, 0);
  both("q < 0.5", MakeTrace({0.5}), 0, 1, 0);
}

TEST(Robustness, NegatedWeakUntilIsTheNegationOfWeakUntil) {
  // Regression: !(f W g) used to run the Boolean equivalent (f & !g) U (!f & !g). With
  // f = q > 0, g = r > 0, q = (-0.5, -1), r = (-2, -1): f U g = max(g0, min(g1, f0)) =
  // max(-2, min(-1, -0.5)) = -1 and G f = min(-0.5, -1) = -1, so rho(f W g) = -1 and
  // rho(!(f W g)) must be 1; the old form gives max(min(-f0, -g0), min(-f1, -g1, f0, -g0)) =
  // max(min(0.5, 2), min(1, 1, -0.5, 2)) = 0.5.
  const Trace trace = MakeTrace({-0.5, -1}, {-2, -1});
  for (Semantics semantics :
       {Semantics::kClassical, Semantics::kLse, Semantics::kAgm, Semantics::kDgmsr}) {
    const double rho = Rho("(q > 0) W (r > 0)", trace, semantics);
    EXPECT_EQ(Rho("!((q > 0) W (r > 0))", trace, semantics), -rho);
  }
  EXPECT_DOUBLE_EQ(Rho("!((q > 0) W (r > 0))", trace, Semantics::kClassical), 1);
  // The Boolean-equivalent form, written out, still gives 0.5: Boolean-equal, not min/max-equal.
  EXPECT_DOUBLE_EQ(
      Rho("((q > 0) & !(r > 0)) U (!(q > 0) & !(r > 0))", trace, Semantics::kClassical), 0.5);
  // The loss keeps its lowering: (f & !g) U (!f & !g) at gamma = 0 is 0 here (satisfied at 0).
  EXPECT_EQ(ExactLoss("!((q > 0) W (r > 0))", trace), 0);
  EXPECT_TRUE(Satisfied("!((q > 0) W (r > 0))", trace));
}

TEST(Robustness, DgmsrDropsTrueAndKeepsTheOneArgumentLeft) {
  // Regression: x & true under dgmsr used to be the D-GMSR formula of the single x
  // (sqrt(eps + x^2) - sqrt(eps) for x > 0), not x.
  RobustnessParameters dgmsr;
  dgmsr.dgmsr_eps = 1e-3;
  const Trace trace = MakeTrace({0.27, -0.4});
  for (int at : {0, 1}) {
    const double x = Rho("q > 0", trace, Semantics::kDgmsr, at, dgmsr);
    EXPECT_EQ(Rho("(q > 0) & true", trace, Semantics::kDgmsr, at, dgmsr), x);
    EXPECT_EQ(Rho("(q > 0) | false", trace, Semantics::kDgmsr, at, dgmsr), x);
  }
  // WX at the last sample is true (+inf): dropped as well.
  EXPECT_EQ(Rho("(q > 0) & WX(q > 0)", trace, Semantics::kDgmsr, 1, dgmsr), -0.4);
  // F f == true U f.
  EXPECT_EQ(Rho("true U (q > 0)", trace, Semantics::kDgmsr, 0, dgmsr),
            Rho("F(q > 0)", trace, Semantics::kDgmsr, 0, dgmsr));
}

TEST(Robustness, SoundSemanticsKeepTheSignOfTinyMargins) {
  // Atoms that hold (or fail) by tiny margins: the sign must survive rounding. AGM's geometric
  // mean of 1 + x and D-GMSR's sqrt(M) - sqrt(eps) cancel catastrophically unless computed
  // with log1p / expm1.
  for (double x : {1e-20, 1e-9, 1e-5}) {
    for (int n : {2, 10, 100}) {
      const Trace holds = MakeTrace(std::vector<double>(n, x));
      const Trace fails = MakeTrace(std::vector<double>(n, -x));
      for (Semantics semantics :
           {Semantics::kClassical, Semantics::kAgm, Semantics::kDgmsr, Semantics::kCumulative}) {
        EXPECT_GT(Rho("G(q > 0)", holds, semantics), 0)
            << Name(semantics) << " " << x << " x " << n;
        EXPECT_GT(Rho("F(q > 0)", holds, semantics), 0)
            << Name(semantics) << " " << x << " x " << n;
        EXPECT_LT(Rho("G(q > 0)", fails, semantics), 0)
            << Name(semantics) << " " << x << " x " << n;
        EXPECT_LT(Rho("F(q > 0)", fails, semantics), 0)
            << Name(semantics) << " " << x << " x " << n;
      }
    }
  }
}

}  // namespace
}  // namespace ltldmp::learn::ltl
