// Tests of learn/ltl/evaluate: options and argument checks, hand-computed losses and verdicts
// (the paper's 2-D specs, PR-2 pour and reach specs, the `mean`/`sum` normalisations, next and
// until on finite traces, windows, zeta and false_loss), batches, and numerical stability on
// long traces with large losses. Expected values are computed here from the definitions in
// docs/ltl.md; the tolerance is stated with each check (kTol unless noted).

#include "learn/ltl/evaluate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "learn/ltl/compile.h"
#include "tests/learn/ltl/random_formula.h"

namespace ltldmp::learn::ltl {
namespace {

using test_support::RandomFormulaGenerator;
using test_support::TestSignature;

// Absolute tolerance of hand-computed losses (values are O(1); rounding is ~1e-16).
constexpr double kTol = 1e-12;

using Real = long double;

// Soft max / min of docs/ltl.md, in long double, shifted by the extremum.
Real SoftMax(const std::vector<Real>& x, Real gamma, SoftNormalization normalization) {
  Real m = x[0];
  for (Real v : x) m = std::max(m, v);
  if (gamma == 0) return m;
  Real s = 0;
  for (Real v : x) s += std::exp((v - m) / gamma);
  Real r = m + gamma * std::log(s);
  if (normalization == SoftNormalization::kMean) r -= gamma * std::log(static_cast<Real>(x.size()));
  return r;
}
Real SoftMin(std::vector<Real> x, Real gamma, SoftNormalization normalization) {
  for (Real& v : x) v = -v;
  return -SoftMax(x, gamma, normalization);
}

LossOptions Options(double gamma, SoftNormalization normalization = SoftNormalization::kMean) {
  LossOptions options;
  options.gamma = gamma;
  options.normalization = normalization;
  return options;
}
const LossOptions kExact = Options(0);

// A dynamic-size vector (fixed-size 3-vectors trip a GCC 12 -Warray-bounds false positive
// with AVX).
Trace::Vector Vec(std::initializer_list<double> values) {
  Trace::Vector v(values.size());
  int i = 0;
  for (double x : values) v(i++) = x;
  return v;
}

// ---- signatures and traces ---------------------------------------------------------------------

// 2-D tasks: signal p, constants o1, o2, o3.
Signature PlaneSignature() {
  Signature s;
  s.AddSignal("p", 2);
  s.AddConstant("o1", 2);
  s.AddConstant("o2", 2);
  s.AddConstant("o3", 2);
  return s;
}
Trace PlaneTrace(const std::vector<Eigen::Vector2d>& p, Eigen::Vector2d o1, Eigen::Vector2d o2,
                 Eigen::Vector2d o3) {
  Trace t;
  Trace::Matrix m(p.size(), 2);
  for (size_t i = 0; i < p.size(); ++i) m.row(i) = p[i].transpose();
  t.signals.push_back(m);
  t.constants = {o1, o2, o3};
  return t;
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

Evaluation Eval(const std::string& text, const Signature& s, const Trace& t,
                const LossOptions& options, int at = 0) {
  Evaluator eval(CompiledFormula::Compile(text, s));
  return eval.Evaluate(t, options, at);
}
// Exact loss and verdict of a formula over q.
Evaluation EvalQ(const std::string& text, const std::vector<double>& q, int at = 0,
                 LossOptions options = kExact) {
  return Eval(text, QSignature(), QTrace(q), options, at);
}

// ---- options and arguments ---------------------------------------------------------------------

void ExpectInvalidOptions(const LossOptions& options, const std::string& field) {
  try {
    options.Validate();
    ADD_FAILURE() << "Validate accepted a bad " << field;
  } catch (const base::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
  // Evaluation checks the options too.
  Evaluator eval(CompiledFormula::Compile("G(q <= 1)", QSignature()));
  EXPECT_THROW(eval.Loss(QTrace({0, 1}), options), base::InputError) << field;
  Trace gradient;
  EXPECT_THROW(eval.LossAndGradient(QTrace({0, 1}), options, 0, &gradient), base::InputError)
      << field;
  EXPECT_THROW(eval.Evaluate(QTrace({0, 1}), options), base::InputError) << field;
}

TEST(LossOptions, DefaultsAreThoseOfTheDesign) {
  const LossOptions options;
  EXPECT_EQ(options.gamma, 0.005);
  EXPECT_EQ(options.normalization, SoftNormalization::kMean);
  EXPECT_EQ(options.zeta, 1.0);
  EXPECT_EQ(options.false_loss, 1.0);
  EXPECT_EQ(options.margin, 0.0);
  EXPECT_NO_THROW(options.Validate());
  EXPECT_NO_THROW(kExact.Validate());  // gamma = 0 is the exact loss
}

TEST(LossOptions, ValidateNamesTheBadField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double bad : {-1e-3, -1.0, nan, inf}) {
    LossOptions options;
    options.gamma = bad;
    ExpectInvalidOptions(options, "gamma");
  }
  for (double bad : {0.0, -1.0, nan, inf}) {
    LossOptions options;
    options.zeta = bad;
    ExpectInvalidOptions(options, "zeta");
  }
  for (double bad : {0.0, -2.0, nan, inf}) {
    LossOptions options;
    options.false_loss = bad;
    ExpectInvalidOptions(options, "false_loss");
  }
  for (double bad : {-0.1, nan, inf}) {
    LossOptions options;
    options.margin = bad;
    ExpectInvalidOptions(options, "margin");
  }
}

TEST(Evaluator, RejectsAnIndexOutsideTheTrace) {
  auto f = CompiledFormula::Compile("G(q <= 1)", QSignature());
  Evaluator eval(f);
  const Trace t = QTrace({0, 1, 2});
  const LossOptions options;
  for (int at : {-1, 3, 4, 1000, std::numeric_limits<int>::min()}) {
    SCOPED_TRACE(at);
    Trace gradient;
    EXPECT_THROW(eval.Loss(t, options, at), base::InputError);
    EXPECT_THROW(eval.Satisfied(t, at), base::InputError);
    EXPECT_THROW(eval.Evaluate(t, options, at), base::InputError);
    EXPECT_THROW(eval.LossAndGradient(t, options, at, &gradient), base::InputError);
    EXPECT_THROW(EvaluateBatch(f, {t}, options, at), base::InputError);
    std::vector<Trace> gradients;
    EXPECT_THROW(LossAndGradientBatch(f, {t}, options, at, &gradients), base::InputError);
  }
  EXPECT_NO_THROW(eval.Loss(t, options, 2));
}

TEST(Evaluator, EvaluateReportsSoftLossExactLossAndVerdict) {
  Evaluator eval(CompiledFormula::Compile("G(q <= 1)", QSignature()));
  const Trace t = QTrace({0, 3, 1.5});
  const LossOptions options = Options(0.1);
  const Evaluation e = eval.Evaluate(t, options);
  EXPECT_NEAR(e.exact_loss, 2, kTol);
  EXPECT_NEAR(e.loss, static_cast<double>(SoftMax({0, 2, 0.5}, 0.1, SoftNormalization::kMean)),
              kTol);
  EXPECT_FALSE(e.satisfied);
  EXPECT_EQ(e.loss, eval.Loss(t, options));
  EXPECT_EQ(e.exact_loss, eval.Loss(t, kExact));
  EXPECT_EQ(e.satisfied, eval.Satisfied(t));
}

TEST(Evaluator, IsMovableAndReusableAcrossTraceLengths) {
  Evaluator a(CompiledFormula::Compile("F(q >= 1)", QSignature()));
  EXPECT_NEAR(a.Loss(QTrace({0, 0.5}), kExact), 0.5, kTol);
  Evaluator b(std::move(a));
  EXPECT_NEAR(b.Loss(QTrace({0, 0, 0, 0.75, 0, 0}), kExact), 0.25, kTol);
  EXPECT_NEAR(b.Loss(QTrace({2}), kExact), 0, kTol);
  Evaluator c(CompiledFormula::Compile("G(q >= 1)", QSignature()));
  c = std::move(b);
  EXPECT_NEAR(c.Loss(QTrace({0, 0.5}), kExact), 0.5, kTol);
  EXPECT_EQ(c.formula().formula().kind, FormulaKind::kEventually);
}

// ---- the paper's 2-D specs ---------------------------------------------------------------------

TEST(PaperSpecs, AvoidIsTheWorstSquaredDistanceShortfall) {
  const char* avoid = "G(norm(p - o2)^2 >= 0.1)";
  const Eigen::Vector2d o(0.5, 0.6), unused(9, 9);
  // Squared distances to o2: 0.61, 0.01, 0.41; only sample 1 is too close, by 0.09.
  const Trace t = PlaneTrace({{0, 0}, {0.5, 0.5}, {1, 1}}, unused, o, unused);
  const Evaluation e = Eval(avoid, PlaneSignature(), t, LossOptions());
  EXPECT_NEAR(e.exact_loss, 0.09, kTol);
  EXPECT_FALSE(e.satisfied);
  const Real g = 0.005;
  EXPECT_NEAR(e.loss, static_cast<double>(g * std::log((2 + std::exp(0.09L / g)) / 3)), kTol);
  const Evaluation sum = Eval(avoid, PlaneSignature(), t, Options(0.005, SoftNormalization::kSum));
  EXPECT_NEAR(sum.loss, static_cast<double>(g * std::log(2 + std::exp(0.09L / g))), kTol);
  // Far enough everywhere (squared distances 1.25, 0.25, 0.25): satisfied, loss 0.
  const Trace far = PlaneTrace({{0, 0}, {0.5, 0.5}, {1, 1}}, unused, {0.5, 1.0}, unused);
  const Evaluation ok = Eval(avoid, PlaneSignature(), far, LossOptions());
  EXPECT_TRUE(ok.satisfied);
  EXPECT_EQ(ok.exact_loss, 0);
  EXPECT_NEAR(ok.loss, 0, kTol);  // mean soft max of zeros
}

TEST(PaperSpecs, PatrolIsTheLargerOfTheTwoClosestApproaches) {
  const char* patrol = "F(p == o2) & F(p == o3)";
  const Eigen::Vector2d o2(0.5, 0.5), o3(1, 1), unused(9, 9);
  const Trace t = PlaneTrace({{0, 0}, {0.5, 0.5}, {1, 0}}, unused, o2, o3);
  // Distances to o2: sqrt(0.5), 0, sqrt(0.5); to o3: sqrt(2), sqrt(0.5), 1.
  const Evaluation e = Eval(patrol, PlaneSignature(), t, Options(0.01));
  EXPECT_NEAR(e.exact_loss, std::sqrt(0.5), kTol);
  EXPECT_FALSE(e.satisfied);
  const SoftNormalization mean = SoftNormalization::kMean;
  const Real s = std::sqrt(0.5L);
  const Real f2 = SoftMin({s, 0, s}, 0.01L, mean);
  const Real f3 = SoftMin({std::sqrt(2.0L), s, 1}, 0.01L, mean);
  EXPECT_NEAR(e.loss, static_cast<double>(SoftMax({f2, f3}, 0.01L, mean)), kTol);
  // Visiting both: satisfied, exact loss 0, soft loss at least gamma * ln(3) from each F.
  const Trace both = PlaneTrace({{0, 0}, {0.5, 0.5}, {1, 1}}, unused, o2, o3);
  const Evaluation ok = Eval(patrol, PlaneSignature(), both, Options(0.01));
  EXPECT_TRUE(ok.satisfied);
  EXPECT_EQ(ok.exact_loss, 0);
  const Real g2 = SoftMin({s, 0, s}, 0.01L, mean);
  const Real g3 = SoftMin({std::sqrt(2.0L), s, 0}, 0.01L, mean);
  EXPECT_NEAR(ok.loss, static_cast<double>(SoftMax({g2, g3}, 0.01L, mean)), kTol);
  EXPECT_NEAR(ok.loss, 0.01 * std::log(3.0), 1e-6);
}

TEST(PaperSpecs, SteadyIsTheWorstExcursionOutOfTheBand) {
  const char* steady = "G(p[1] >= 0.25 & p[1] <= 0.75)";
  const Eigen::Vector2d unused(9, 9);
  const Trace t = PlaneTrace({{0, 0.5}, {0.3, 0.8}, {0.6, 0.1}}, unused, unused, unused);
  // Excursions: 0, 0.05 above, 0.15 below.
  const Evaluation e = Eval(steady, PlaneSignature(), t, Options(0.02));
  EXPECT_NEAR(e.exact_loss, 0.15, kTol);
  EXPECT_FALSE(e.satisfied);
  const SoftNormalization mean = SoftNormalization::kMean;
  const Real a0 = SoftMax({0, 0}, 0.02L, mean);
  const Real a1 = SoftMax({0, 0.8L - 0.75L}, 0.02L, mean);
  const Real a2 = SoftMax({0.25L - 0.1L, 0}, 0.02L, mean);
  EXPECT_NEAR(e.loss, static_cast<double>(SoftMax({a0, a1, a2}, 0.02L, mean)), 1e-10);
  const Trace ok = PlaneTrace({{0, 0.25}, {0.3, 0.75}, {0.6, 0.5}}, unused, unused, unused);
  EXPECT_TRUE(Eval(steady, PlaneSignature(), ok, kExact).satisfied);
  EXPECT_EQ(Eval(steady, PlaneSignature(), ok, kExact).exact_loss, 0);
}

TEST(PaperSpecs, SlowIsTheWorstStepLengthOverTheLimit) {
  const char* slow = "G(norm(d(p)) <= 0.015)";
  const Eigen::Vector2d unused(9, 9);
  // Steps: 0 (first sample), 0.01, norm(0.02, 0.04) = sqrt(0.002).
  const Trace t = PlaneTrace({{0, 0}, {0.01, 0}, {0.03, 0.04}}, unused, unused, unused);
  const Evaluation e = Eval(slow, PlaneSignature(), t, LossOptions());
  EXPECT_NEAR(e.exact_loss, std::sqrt(0.002) - 0.015, kTol);
  EXPECT_FALSE(e.satisfied);
  const Real g = 0.005;
  EXPECT_NEAR(
      e.loss,
      static_cast<double>(SoftMax({0, 0, std::sqrt(0.002L) - 0.015L}, g, SoftNormalization::kMean)),
      kTol);
  const Trace ok = PlaneTrace({{0, 0}, {0, 0}, {0.01, 0}, {0.02, 0.01}}, unused, unused, unused);
  EXPECT_TRUE(Eval(slow, PlaneSignature(), ok, kExact).satisfied);
}

// ---- PR-2 specs --------------------------------------------------------------------------------

Signature PourSignature() {
  Signature s;
  s.AddSignal("roll", 1);
  s.AddSignal("pos", 3);
  s.AddConstant("container", 3);
  return s;
}
Trace PourTrace(const std::vector<double>& roll) {
  Trace t;
  t.signals.push_back(Eigen::Map<const Eigen::VectorXd>(roll.data(), roll.size()));
  Trace::Matrix pos(4, 3);
  // Distances to the container: 1, 0.5, 0.05, 0.
  pos << 0, 0, 0.5, 0.5, 0, 0.5, 0.95, 0, 0.5, 1, 0, 0.5;
  t.signals.push_back(pos);
  t.constants.push_back(Vec({1, 0, 0.5}));
  return t;
}

TEST(Pr2Specs, PourKeepsTheCupLevelUntilOverTheContainer) {
  const char* pour = "(roll <= 0.3) U (dist(pos, container) <= 0.1)";
  // Over the container (within 0.1) from sample 2 on; level (roll <= 0.3) before: satisfied.
  const Evaluation ok = Eval(pour, PourSignature(), PourTrace({0.1, 0.2, 0.6, 0.9}), kExact);
  EXPECT_TRUE(ok.satisfied);
  EXPECT_EQ(ok.exact_loss, 0);
  // Tipped early (roll 0.5 at sample 1). L(g) = 0.9, 0.4, 0, 0; L(f) = 0, 0.2, 0.3, 0.6:
  // min over k of max({L(g,k)} + {L(f,j): j < k}) = min(0.9, 0.4, 0.2, 0.3) = 0.2.
  const Trace early = PourTrace({0.1, 0.5, 0.6, 0.9});
  const Evaluation e = Eval(pour, PourSignature(), early, Options(0.005));
  EXPECT_FALSE(e.satisfied);
  EXPECT_NEAR(e.exact_loss, 0.2, kTol);
  const Real g = 0.005;
  const SoftNormalization mean = SoftNormalization::kMean;
  const Real expected =
      SoftMin({SoftMax({0.9L}, g, mean), SoftMax({0.4L, 0}, g, mean),
               SoftMax({0, 0, 0.2L}, g, mean), SoftMax({0, 0, 0.2L, 0.3L}, g, mean)},
              g, mean);
  EXPECT_NEAR(e.loss, static_cast<double>(expected), 1e-10);
  // From sample 1: min(0.4, max(0, 0.2), max(0, 0.2, 0.3)) = 0.2; from sample 2: satisfied.
  EXPECT_NEAR(Eval(pour, PourSignature(), early, kExact, 1).exact_loss, 0.2, kTol);
  EXPECT_TRUE(Eval(pour, PourSignature(), early, kExact, 2).satisfied);
  EXPECT_EQ(Eval(pour, PourSignature(), early, kExact, 2).exact_loss, 0);
  // Never over the container: strong until is violated however level the cup is.
  Trace never = PourTrace({0, 0, 0, 0});
  never.constants[0] = Vec({1, 0, 1.5});  // distances >= 1
  const Evaluation n = Eval(pour, PourSignature(), never, kExact);
  EXPECT_FALSE(n.satisfied);
  EXPECT_NEAR(n.exact_loss, 0.9, kTol);  // closest approach: sample 3, distance 1
}

TEST(Pr2Specs, ReachAvoidsTheBowlAndVisitsTheGreenCube) {
  const char* reach = "G(dist(pos, bowl) >= 0.15) & F(dist(pos, green) <= 0.02)";
  Signature s;
  s.AddSignal("pos", 3);
  s.AddConstant("bowl", 3);
  s.AddConstant("green", 3);
  auto trace = [](double x0) {
    Trace t;
    Trace::Matrix pos(4, 3);
    pos << x0, 0, 0, 0.5, 0, 0, 0.99, 0, 0, 1, 0.5, 0;
    t.signals.push_back(pos);
    t.constants = {Vec({0, 0, 0}), Vec({1, 0, 0})};
    return t;
  };
  // Bowl distances 0.1, 0.5, 0.99, ...: 0.05 too close at sample 0; green reached at sample 2.
  const Evaluation e = Eval(reach, s, trace(0.1), kExact);
  EXPECT_FALSE(e.satisfied);
  EXPECT_NEAR(e.exact_loss, 0.05, kTol);
  const Evaluation ok = Eval(reach, s, trace(0.2), kExact);
  EXPECT_TRUE(ok.satisfied);
  EXPECT_EQ(ok.exact_loss, 0);
  // Soft: G over the bowl losses (0.05, 0, 0, 0), F over the green ones (0.88, 0.48, 0, 0.48).
  const Real g = 0.005;
  const SoftNormalization mean = SoftNormalization::kMean;
  const Real avoid = SoftMax({0.15L - 0.1L, 0, 0, 0}, g, mean);
  const Real visit = SoftMin({0.9L - 0.02L, 0.5L - 0.02L, 0, std::sqrt(0.25L) - 0.02L}, g, mean);
  EXPECT_NEAR(Eval(reach, s, trace(0.1), Options(0.005)).loss,
              static_cast<double>(SoftMax({avoid, visit}, g, mean)), 1e-10);
}

// ---- soft normalisations
// -------------------------------------------------------------------------

TEST(SoftNormalization, MeanPutsAFloorOfGammaLnTUnderEventually) {
  std::vector<double> q(100, 1.0);
  q[37] = 0;  // one satisfying sample, 99 violating with loss 1
  const Evaluation e = EvalQ("F(q <= 0)", q, 0, Options(0.005));
  EXPECT_TRUE(e.satisfied);
  EXPECT_EQ(e.exact_loss, 0);
  // -gamma ln((1 + 99 exp(-200)) / 100) = gamma ln(100) to ~1e-87.
  EXPECT_NEAR(e.loss, 0.005 * std::log(100.0), 1e-9);
  EXPECT_NEAR(e.loss, 0.0230, 5e-5);  // docs/ltl.md: 0.023 for T = 100
  // With `sum`, the soft min of the same is gamma ln(1 + 99 exp(-200)) below 0: 0.
  EXPECT_NEAR(EvalQ("F(q <= 0)", q, 0, Options(0.005, SoftNormalization::kSum)).loss, 0, 1e-12);
}

TEST(SoftNormalization, MeanSoftMaxOfZerosIsZeroAndSumAddsGammaLnN) {
  const std::vector<double> q(100, 0.5);  // every atom below has loss 0
  const double g = 0.005;
  EXPECT_NEAR(EvalQ("G(q <= 1)", q, 0, Options(g)).loss, 0, 1e-15);
  EXPECT_NEAR(EvalQ("F(q <= 1)", q, 0, Options(g)).loss, 0, 1e-15);
  EXPECT_NEAR(EvalQ("q <= 1 & q <= 2 & q <= 3", q, 0, Options(g)).loss, 0, 1e-15);
  const SoftNormalization sum = SoftNormalization::kSum;
  EXPECT_NEAR(EvalQ("G(q <= 1)", q, 0, Options(g, sum)).loss, g * std::log(100.0), kTol);
  EXPECT_NEAR(EvalQ("F(q <= 1)", q, 0, Options(g, sum)).loss, -g * std::log(100.0), kTol);
  EXPECT_NEAR(EvalQ("q <= 1 & q <= 2 & q <= 3", q, 0, Options(g, sum)).loss, g * std::log(3.0),
              kTol);
  EXPECT_NEAR(EvalQ("q <= 1 | q <= 2", q, 0, Options(g, sum)).loss, -g * std::log(2.0), kTol);
  // G[0,9] sees 10 samples.
  EXPECT_NEAR(EvalQ("G[0,9](q <= 1)", q, 0, Options(g, sum)).loss, g * std::log(10.0), kTol);
  EXPECT_NEAR(EvalQ("G[0,9](q <= 1)", q, 95, Options(g, sum)).loss, g * std::log(5.0), kTol);
}

TEST(SoftNormalization, MeanSoftMaxOfOneLargeValueLosesGammaLnNOverN) {
  std::vector<double> q(100, 1.0);
  q[37] = 0;
  // G(q <= 0): 99 losses of 1 and one 0; mean soft max = 1 + gamma ln(0.99 + 0.01 e^-200).
  const double g = 0.005;
  EXPECT_NEAR(EvalQ("G(q <= 0)", q, 0, Options(g)).loss, 1 + g * std::log(0.99), kTol);
  EXPECT_NEAR(EvalQ("G(q <= 0)", q, 0, Options(g, SoftNormalization::kSum)).loss,
              1 + g * std::log(99.0), kTol);
  EXPECT_NEAR(EvalQ("G(q <= 0)", q, 0, kExact).loss, 1, kTol);
}

// ---- finite-trace operators -----------------------------------------------------------------

TEST(FiniteTrace, StrongNextAtTheLastSampleCostsFalseLossWeakNextNothing) {
  LossOptions options = kExact;
  options.false_loss = 2.5;
  const std::vector<double> q = {0, 3};
  EXPECT_NEAR(EvalQ("X(q <= 1)", q, 0, options).exact_loss, 2, kTol);
  const Evaluation x_last = EvalQ("X(q <= 1)", q, 1, options);
  EXPECT_FALSE(x_last.satisfied);
  EXPECT_NEAR(x_last.exact_loss, 2.5, kTol);
  EXPECT_NEAR(EvalQ("X true", q, 1, options).exact_loss, 2.5, kTol);
  EXPECT_NEAR(EvalQ("WX(q >= 5)", q, 0, options).exact_loss, 2, kTol);
  const Evaluation wx_last = EvalQ("WX(q >= 5)", q, 1, options);
  EXPECT_TRUE(wx_last.satisfied);
  EXPECT_EQ(wx_last.exact_loss, 0);
  EXPECT_EQ(EvalQ("WX false", q, 1, options).exact_loss, 0);
  // Negations swap them: !X f = WX !f, !WX f = X !f.
  EXPECT_EQ(EvalQ("!X(q <= 1)", q, 1, options).exact_loss, 0);
  EXPECT_TRUE(EvalQ("!X(q <= 1)", q, 1, options).satisfied);
  EXPECT_NEAR(EvalQ("!WX(q >= 5)", q, 1, options).exact_loss, 2.5, kTol);
  EXPECT_NEAR(EvalQ("!WX(q >= 5)", q, 0, options).exact_loss, 0, kTol);  // q1 = 3 < 5
  EXPECT_NEAR(EvalQ("!X(q >= 5)", q, 0, options).exact_loss, 0, kTol);
  EXPECT_NEAR(EvalQ("!X(q <= 5)", q, 0, options).exact_loss, 2, kTol);  // q1 > 5 misses by 2
}

TEST(FiniteTrace, StrongUntilNeedsTheRightSideToOccurWeakUntilDoesNot) {
  const std::vector<double> q = {-1, -2, 0};  // never reaches 5, always <= 0
  const Evaluation u = EvalQ("q <= 0 U q >= 5", q);
  EXPECT_FALSE(u.satisfied);
  EXPECT_NEAR(u.exact_loss, 5, kTol);  // min over k of 5 - q_k
  const Evaluation w = EvalQ("q <= 0 W q >= 5", q);
  EXPECT_TRUE(w.satisfied);
  EXPECT_EQ(w.exact_loss, 0);
  EXPECT_TRUE(EvalQ("q <= 0 U q >= 0", q).satisfied);
  // q = -1, 2, 7: U gives min(6, max(3, 0), max(0, 0, 2)) = 2; G(q <= 0) gives 7; W = min = 2.
  const std::vector<double> r = {-1, 2, 7};
  EXPECT_NEAR(EvalQ("q <= 0 U q >= 5", r).exact_loss, 2, kTol);
  EXPECT_NEAR(EvalQ("q <= 0 W q >= 5", r).exact_loss, 2, kTol);
  EXPECT_FALSE(EvalQ("q <= 0 W q >= 5", r).satisfied);
  // !(f W g) = (f & !g) U (!f & !g). On q = -1, -2, 0: L(f & !g) = 0 everywhere and
  // L(!f & !g) = L(q > 0) = 1, 2, 0 + zeta = 1: min(1, max(2, 0), max(1, 0, 0)) = 1.
  EXPECT_NEAR(EvalQ("!(q <= 0 W q >= 5)", q).exact_loss, 1, kTol);
  EXPECT_FALSE(EvalQ("!(q <= 0 W q >= 5)", q).satisfied);
}

TEST(FiniteTrace, WindowsAndEmptyWindows) {
  LossOptions options = kExact;
  options.false_loss = 2.5;
  const std::vector<double> q = {5, 0, 0, 7};
  auto loss = [&](const char* text, int at = 0) { return EvalQ(text, q, at, options).exact_loss; };
  EXPECT_EQ(loss("G[1,2](q <= 0)"), 0);
  EXPECT_NEAR(loss("G[1,3](q <= 0)"), 7, kTol);
  EXPECT_NEAR(loss("G[2,10](q <= 0)"), 7, kTol);  // the window runs past the end
  EXPECT_NEAR(loss("G[0,0](q <= 0)"), 5, kTol);
  EXPECT_NEAR(loss("G(q <= 0)"), 7, kTol);
  EXPECT_NEAR(loss("F[1,2](q >= 5)"), 5, kTol);
  EXPECT_EQ(loss("F[0,1](q >= 5)"), 0);
  EXPECT_EQ(loss("F[3,9](q >= 5)"), 0);
  EXPECT_NEAR(loss("F[1,1](q >= 6)", 1), 6, kTol);  // sample 2 only
  EXPECT_EQ(loss("F[1,2](q >= 6)", 1), 0);          // samples 2 and 3
  // Empty windows: G is true (loss 0), F is false (false_loss).
  EXPECT_EQ(loss("G[5,7] false"), 0);
  EXPECT_TRUE(EvalQ("G[5,7] false", q, 0, options).satisfied);
  EXPECT_NEAR(loss("F[5,7] true"), 2.5, kTol);
  EXPECT_FALSE(EvalQ("F[5,7] true", q, 0, options).satisfied);
  EXPECT_EQ(loss("G[1,2](q >= 100)", 3), 0);
  EXPECT_NEAR(loss("F[1,2](q >= -100)", 3), 2.5, kTol);
  // Soft losses of empty windows are the same constants.
  LossOptions soft = Options(0.1);
  soft.false_loss = 2.5;
  EXPECT_EQ(EvalQ("G[5,7] false", q, 0, soft).loss, 0);
  EXPECT_NEAR(EvalQ("F[5,7] true", q, 0, soft).loss, 2.5, kTol);
}

TEST(FiniteTrace, BoundedUntilAndReleaseCountTheLeftSideFromI) {
  LossOptions options = kExact;
  options.false_loss = 2.5;
  auto loss = [&](const char* text, const std::vector<double>& q, int at = 0) {
    return EvalQ(text, q, at, options).exact_loss;
  };
  // f = q <= 0, g = q >= 5. q = 0, 3, 6, 0 over U[1,2]: k = 1: max(2, 0); k = 2: max(0, 0, 3).
  EXPECT_NEAR(loss("q <= 0 U[1,2] q >= 5", {0, 3, 6, 0}), 2, kTol);
  EXPECT_EQ(loss("q <= 0 U[1,2] q >= 5", {0, 0, 6, 0}), 0);
  EXPECT_NEAR(loss("q <= 0 U[1,2] q >= 5", {1, 0, 6, 0}), 1, kTol);  // f fails at 0 < lo
  EXPECT_NEAR(loss("q <= 0 U[0,0] q >= 5", {0, 0, 6, 0}), 5, kTol);
  EXPECT_NEAR(loss("q <= 0 U[5,6] q >= 5", {0, 0, 6, 0}), 2.5, kTol);  // empty: false_loss
  // f = q >= 5, g = q <= 0 over R[1,2]: max over k of min({L(g,k)} + {L(f,j): j < k}).
  EXPECT_NEAR(loss("q >= 5 R[1,2] q <= 0", {0, 0, 3, 0}), 3, kTol);
  EXPECT_EQ(loss("q >= 5 R[1,2] q <= 0", {6, 0, 3, 0}), 0);          // f before the window releases
  EXPECT_NEAR(loss("q >= 5 R[1,2] q <= 0", {4, 0, 3, 0}), 1, kTol);  // min(3, 1, 5)
  EXPECT_EQ(loss("q >= 5 R[5,6] q <= 0", {0, 0, 3, 0}), 0);          // empty: 0
  EXPECT_NEAR(loss("q >= 5 R q <= 0", {0, 0, 3, 0}), 3, kTol);
  EXPECT_NEAR(loss("q >= 5 R q <= 0", {0, 0, 3, 0}, 2), 3, kTol);
  EXPECT_EQ(loss("q >= 5 R q <= 0", {0, 0, 3, 0}, 3), 0);
}

TEST(Atoms, NotEqualAndStrictComparisonsCostZetaOnEquality) {
  LossOptions options = kExact;
  options.zeta = 0.5;
  auto loss = [&](const char* text, double q) { return EvalQ(text, {q}, 0, options).exact_loss; };
  EXPECT_NEAR(loss("q != 1", 1), 0.5, kTol);
  EXPECT_EQ(loss("q != 2", 1), 0);
  EXPECT_NEAR(loss("q < 1", 1), 0.5, kTol);
  EXPECT_NEAR(loss("q > 1", 1), 0.5, kTol);
  EXPECT_NEAR(loss("q < 0", 1), 1, kTol);
  EXPECT_NEAR(loss("q > 3", 1), 2, kTol);
  EXPECT_EQ(loss("q < 3", 1), 0);
  EXPECT_EQ(loss("q <= 1", 1), 0);
  EXPECT_EQ(loss("q >= 1", 1), 0);
  EXPECT_NEAR(loss("q <= 0.25", 1), 0.75, kTol);
  EXPECT_NEAR(loss("q >= 1.5", 1), 0.5, kTol);
  EXPECT_NEAR(loss("q == 0.25", 1), 0.75, kTol);
  EXPECT_NEAR(loss("q == 1.25", 1), 0.25, kTol);
  // Negations: !(q < 1) = q >= 1, !(q != 1) = q == 1, !(q == 1) = q != 1.
  EXPECT_NEAR(loss("!(q < 1)", 0), 1, kTol);
  EXPECT_NEAR(loss("!(q != 1)", 1.5), 0.5, kTol);
  EXPECT_NEAR(loss("!(q == 1)", 1), 0.5, kTol);
  EXPECT_NEAR(loss("!(q <= 1)", 1), 0.5, kTol);  // q > 1 at equality
  EXPECT_NEAR(loss("!(q >= 1)", 1), 0.5, kTol);
}

TEST(Atoms, VectorComparisonsSumComponentsAndEqualityIsEuclidean) {
  Signature s;
  s.AddSignal("p", 2);
  s.AddConstant("o", 2);
  LossOptions options = kExact;
  options.zeta = 0.5;
  auto eval = [&](const char* text, Eigen::Vector2d p, Eigen::Vector2d o) {
    Trace t;
    t.signals.push_back(p.transpose());
    t.constants.push_back(o);
    return Eval(text, s, t, options);
  };
  const Eigen::Vector2d p(1, 2), o(1, 3);
  EXPECT_NEAR(eval("p < o", p, o).exact_loss, 0.5, kTol);  // 0 + zeta, 0
  EXPECT_EQ(eval("p <= o", p, o).exact_loss, 0);
  EXPECT_NEAR(eval("p > o", p, o).exact_loss, 1.5, kTol);  // zeta, 1
  EXPECT_NEAR(eval("p >= o", p, o).exact_loss, 1, kTol);
  EXPECT_EQ(eval("p != o", p, o).exact_loss, 0);
  EXPECT_NEAR(eval("p == o", p, o).exact_loss, 1, kTol);
  EXPECT_NEAR(eval("p == o", {0, 0}, {3, 4}).exact_loss, 5, kTol);  // Euclidean
  EXPECT_NEAR(eval("p <= o", {4, 5}, {3, 4}).exact_loss, 2, kTol);  // summed
  EXPECT_NEAR(eval("p != o", o, o).exact_loss, 0.5, kTol);
  EXPECT_EQ(eval("p == o", o, o).exact_loss, 0);
  EXPECT_NEAR(eval("!(p == o)", o, o).exact_loss, 0.5, kTol);
}

TEST(Atoms, NegatedVectorComparisonIsTheDisjunctionOfTheComponents) {
  Signature s;
  s.AddSignal("p", 2);
  s.AddConstant("o", 2);
  Trace t;
  t.signals.push_back(Eigen::RowVector2d(0, 0));
  t.constants.push_back(Eigen::Vector2d(1, 0.5));
  // !(p <= o) = p[0] > o[0] | p[1] > o[1]: min(1, 0.5) = 0.5 (and not the sum).
  const Evaluation e = Eval("!(p <= o)", s, t, Options(0.05));
  EXPECT_NEAR(e.exact_loss, 0.5, kTol);
  EXPECT_FALSE(e.satisfied);
  EXPECT_NEAR(e.loss, static_cast<double>(SoftMin({1, 0.5L}, 0.05L, SoftNormalization::kMean)),
              kTol);
  // One component is enough: satisfied.
  Trace t2 = t;
  t2.signals[0] = Eigen::RowVector2d(0, 0.75);
  EXPECT_TRUE(Eval("!(p <= o)", s, t2, kExact).satisfied);
  EXPECT_EQ(Eval("!(p <= o)", s, t2, kExact).exact_loss, 0);
}

TEST(Atoms, FalseCostsFalseLoss) {
  LossOptions options = kExact;
  options.false_loss = 3;
  const std::vector<double> q = {0, 0, 0, 0};
  EXPECT_NEAR(EvalQ("false", q, 0, options).exact_loss, 3, kTol);
  EXPECT_FALSE(EvalQ("false", q, 0, options).satisfied);
  EXPECT_NEAR(EvalQ("!true", q, 0, options).exact_loss, 3, kTol);
  EXPECT_NEAR(EvalQ("G false", q, 0, options).exact_loss, 3, kTol);
  EXPECT_NEAR(EvalQ("F false", q, 0, options).exact_loss, 3, kTol);
  EXPECT_EQ(EvalQ("true", q, 0, options).exact_loss, 0);
  EXPECT_EQ(EvalQ("false | q <= 1", q, 0, options).exact_loss, 0);
  EXPECT_EQ(EvalQ("false -> q >= 5", q, 0, options).exact_loss, 0);
  LossOptions soft = Options(0.01);
  soft.false_loss = 3;
  EXPECT_NEAR(EvalQ("G false", q, 0, soft).loss, 3, kTol);  // mean soft max of equal values
  EXPECT_NEAR(EvalQ("F false", q, 0, soft).loss, 3, kTol);
}

TEST(Atoms, ImpliesIsNotLeftOrRight) {
  // q = 3: q >= 1 holds, q >= 5 misses by 2; !(q >= 1) = q < 1 misses by 2: min(2, 2) = 2.
  EXPECT_NEAR(EvalQ("q >= 1 -> q >= 5", {3}).exact_loss, 2, kTol);
  EXPECT_NEAR(EvalQ("q >= 2 -> q >= 5", {3}).exact_loss, 1, kTol);  // q < 2 misses by 1
  EXPECT_EQ(EvalQ("q >= 4 -> q >= 5", {3}).exact_loss, 0);
  EXPECT_NEAR(EvalQ("!(q >= 1 -> q >= 5)", {6}).exact_loss, 1, kTol);  // q < 5 misses by 1
}

TEST(Margin, OrdersMustHoldByTheMarginInTheSoftLossOnly) {
  LossOptions options = kExact;
  options.margin = 0.25;
  // q = 0.9 holds q <= 1 by 0.1 only: max(0.9 - 1 + 0.25, 0) = 0.15; q = 0.5 by enough.
  const Evaluation e = EvalQ("G(q <= 1)", {0.9, 0.5}, 0, options);
  EXPECT_NEAR(e.loss, 0.15, kTol);
  EXPECT_EQ(e.exact_loss, 0);  // the exact loss and the verdict ignore the margin
  EXPECT_TRUE(e.satisfied);
  EXPECT_NEAR(EvalQ("q >= 1", {1.1}, 0, options).loss, 0.15, kTol);
  EXPECT_NEAR(EvalQ("!(q <= 1)", {1.1}, 0, options).loss, 0.15, kTol);  // q > 1
  EXPECT_NEAR(EvalQ("q < 1", {1}, 0, options).loss, 0.25 + 1, kTol);    // margin + zeta
  EXPECT_EQ(EvalQ("q <= 1", {0.5}, 0, options).loss, 0);
  // Equalities are not orders: no margin.
  EXPECT_NEAR(EvalQ("q == 1", {1.1}, 0, options).loss, 0.1, kTol);
  EXPECT_EQ(EvalQ("q != 1", {1.1}, 0, options).loss, 0);
  // Vectors: every component must hold by the margin, summed.
  Signature s;
  s.AddSignal("p", 2);
  s.AddConstant("o", 2);
  Trace t;
  t.signals.push_back(Eigen::RowVector2d(0.9, 0.8));
  t.constants.push_back(Eigen::Vector2d(1, 1));
  EXPECT_NEAR(Eval("p <= o", s, t, options).loss, 0.15 + 0.05, kTol);
  // Soft: the soft max of the margin losses.
  LossOptions soft = Options(0.01);
  soft.margin = 0.25;
  EXPECT_NEAR(EvalQ("G(q <= 1)", {0.9, 0.5}, 0, soft).loss,
              static_cast<double>(SoftMax({0.15L, 0}, 0.01L, SoftNormalization::kMean)), kTol);
}

// ---- batches
// ---------------------------------------------------------------------------------------

TEST(Batch, EvaluateBatchEqualsEvaluatingEachTrace) {
  RandomFormulaGenerator gen(5);
  for (int trial = 0; trial < 50; ++trial) {
    auto f = CompiledFormula::Compile(gen.Formula(), TestSignature());
    std::vector<Trace> traces;
    for (int k = 0; k < 5; ++k) traces.push_back(gen.RandomTrace(gen.UniformInt(4, 12), k % 2));
    const LossOptions options =
        Options(0.05, trial % 2 ? SoftNormalization::kSum : SoftNormalization::kMean);
    const int at = gen.UniformInt(0, 3);
    const std::vector<Evaluation> batch = EvaluateBatch(f, traces, options, at);
    ASSERT_EQ(batch.size(), traces.size());
    Evaluator eval(f);
    for (size_t k = 0; k < traces.size(); ++k) {
      const Evaluation one = eval.Evaluate(traces[k], options, at);
      EXPECT_EQ(batch[k].loss, one.loss);
      EXPECT_EQ(batch[k].exact_loss, one.exact_loss);
      EXPECT_EQ(batch[k].satisfied, one.satisfied);
    }
  }
  EXPECT_TRUE(
      EvaluateBatch(CompiledFormula::Compile("true", TestSignature()), {}, LossOptions()).empty());
}

TEST(Batch, LossAndGradientBatchEqualsEachTrace) {
  test_support::RandomFormulaOptions smooth;
  smooth.smooth = true;
  RandomFormulaGenerator gen(6, smooth);
  for (int trial = 0; trial < 50; ++trial) {
    auto f = CompiledFormula::Compile(gen.Formula(), TestSignature());
    std::vector<Trace> traces;
    for (int k = 0; k < 4; ++k) traces.push_back(gen.RandomTrace(gen.UniformInt(3, 10), true));
    const LossOptions options = Options(0.1);
    std::vector<Trace> gradients(7);  // resized by the call
    const std::vector<double> losses = LossAndGradientBatch(f, traces, options, 1, &gradients);
    ASSERT_EQ(losses.size(), traces.size());
    ASSERT_EQ(gradients.size(), traces.size());
    Evaluator eval(f);
    for (size_t k = 0; k < traces.size(); ++k) {
      Trace gradient;
      const double loss = eval.LossAndGradient(traces[k], options, 1, &gradient);
      EXPECT_EQ(losses[k], loss);
      const int n = test_support::NumTraceEntries(traces[k]);
      ASSERT_EQ(test_support::NumTraceEntries(gradients[k]), n);
      for (int e = 0; e < n; ++e) {
        EXPECT_EQ(test_support::TraceEntry(gradients[k], e), test_support::TraceEntry(gradient, e));
      }
    }
  }
}

// ---- stability
// ---------------------------------------------------------------------------------------

// T = 10,000 samples of a 7-D signal x with |x_t| around 1e3, so every loss is ~1e3 and
// exp(loss / gamma) overflows unless the evaluator shifts by the extremum.
class Stability : public ::testing::Test {
 protected:
  static constexpr int kLength = 10000;
  static constexpr int kDim = 7;

  void MakeTrace(double radius, double spread, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> uniform(0, 1);
    Trace::Matrix x(kLength, kDim);
    for (int t = 0; t < kLength; ++t) {
      Eigen::Matrix<double, 1, kDim> dir;
      for (int k = 0; k < kDim; ++k) dir(k) = normal(rng);
      x.row(t) = (radius + spread * uniform(rng)) * dir.normalized();
    }
    trace_ = Trace{};
    trace_.signals.push_back(x);
    norms_.resize(kLength);
    for (int t = 0; t < kLength; ++t) {
      Real s = 0;
      for (int k = 0; k < kDim; ++k) s += static_cast<Real>(x(t, k)) * x(t, k);
      norms_[t] = std::sqrt(s);
    }
  }

  Signature signature_ = [] {
    Signature s;
    s.AddSignal("x", kDim);
    return s;
  }();
  Trace trace_;
  std::vector<Real> norms_;  // |x_t| in long double
};

TEST_F(Stability, AlwaysOverLongTraceWithLargeLossesMatchesALongDoubleReference) {
  struct Config {
    double gamma, radius, spread;
    SoftNormalization normalization;
  };
  for (const Config& c : {Config{0.005, 1000, 200, SoftNormalization::kMean},
                          Config{0.005, 1000, 0.05, SoftNormalization::kMean},
                          Config{0.005, 1000, 0.05, SoftNormalization::kSum},
                          Config{1.0, 1000, 5, SoftNormalization::kMean}}) {
    SCOPED_TRACE("gamma " + std::to_string(c.gamma) + " spread " + std::to_string(c.spread));
    MakeTrace(c.radius, c.spread, 11);
    Evaluator eval(CompiledFormula::Compile("G(norm(x) <= 1)", signature_));
    const LossOptions options = Options(c.gamma, c.normalization);
    Trace gradient;
    const double loss = eval.LossAndGradient(trace_, options, 0, &gradient);

    // Reference: l_t = |x_t| - 1; m + gamma ln(sum exp((l - m) / gamma)) [- gamma ln T].
    std::vector<Real> l(kLength);
    Real m = -1;
    for (int t = 0; t < kLength; ++t) m = std::max(m, l[t] = norms_[t] - 1);
    Real s = 0;
    for (Real v : l) s += std::exp((v - m) / c.gamma);
    Real ref = m + c.gamma * std::log(s);
    if (c.normalization == SoftNormalization::kMean) ref -= c.gamma * std::log(Real(kLength));

    ASSERT_TRUE(std::isfinite(loss));
    EXPECT_NEAR(loss, static_cast<double>(ref), 1e-6 * std::abs(static_cast<double>(ref)));
    EXPECT_NEAR(loss, static_cast<double>(ref), 1e-8);  // far above rounding (~1e-12)
    EXPECT_NEAR(eval.Loss(trace_, kExact), static_cast<double>(m), 1e-9);

    // dL/dx_t = w_t x_t / |x_t| with the soft-max weights w_t = exp((l_t - m)/gamma) / s.
    ASSERT_EQ(gradient.signals.size(), 1u);
    ASSERT_EQ(gradient.signals[0].rows(), kLength);
    ASSERT_EQ(gradient.signals[0].cols(), kDim);
    EXPECT_TRUE(gradient.signals[0].allFinite());
    double worst = 0;
    for (int t = 0; t < kLength; ++t) {
      const Real w = std::exp((l[t] - m) / c.gamma) / s;
      for (int k = 0; k < kDim; ++k) {
        const Real expected = w * trace_.signals[0](t, k) / norms_[t];
        worst =
            std::max(worst, std::abs(gradient.signals[0](t, k) - static_cast<double>(expected)));
      }
    }
    EXPECT_LT(worst, 1e-9);
  }
}

TEST_F(Stability, EventuallyOverLongTraceWithLargeLossesMatchesALongDoubleReference) {
  MakeTrace(1000, 0.05, 12);
  Evaluator eval(CompiledFormula::Compile("F(norm(x) <= 1)", signature_));
  for (SoftNormalization normalization : {SoftNormalization::kMean, SoftNormalization::kSum}) {
    const double gamma = 0.005;
    Trace gradient;
    const double loss = eval.LossAndGradient(trace_, Options(gamma, normalization), 0, &gradient);
    Real m = 1e30;
    for (Real n : norms_) m = std::min(m, n - 1);
    Real s = 0;
    for (Real n : norms_) s += std::exp(-((n - 1) - m) / gamma);
    Real ref = m - gamma * std::log(s);
    if (normalization == SoftNormalization::kMean) ref += gamma * std::log(Real(kLength));
    ASSERT_TRUE(std::isfinite(loss));
    EXPECT_NEAR(loss, static_cast<double>(ref), 1e-6 * std::abs(static_cast<double>(ref)));
    EXPECT_NEAR(loss, static_cast<double>(ref), 1e-8);
    EXPECT_TRUE(gradient.signals[0].allFinite());
    // The weights of a soft min sum to one: sum_t dL/dx_t . x_t / |x_t| = 1.
    Real total = 0;
    for (int t = 0; t < kLength; ++t) {
      for (int k = 0; k < kDim; ++k)
        total += gradient.signals[0](t, k) * trace_.signals[0](t, k) / norms_[t];
    }
    EXPECT_NEAR(static_cast<double>(total), 1.0, 1e-9);
  }
}

TEST_F(Stability, UntilOverLongTraceWithLargeLossesMatchesALongDoubleReference) {
  MakeTrace(1000, 50, 13);
  const double gamma = 0.005;
  Evaluator eval(CompiledFormula::Compile("(norm(x) <= 1) U (x[0] >= 5000)", signature_));
  for (SoftNormalization normalization : {SoftNormalization::kMean, SoftNormalization::kSum}) {
    const bool mean = normalization == SoftNormalization::kMean;
    Trace gradient;
    const double loss = eval.LossAndGradient(trace_, Options(gamma, normalization), 0, &gradient);
    // inner_k = soft max of {5000 - x_k[0]} + {|x_j| - 1 : j < k} (running log-sum-exp);
    // loss = soft min over k of inner_k.
    std::vector<Real> inner(kLength);
    Real fm = -std::numeric_limits<Real>::infinity(), fs = 0;  // running max and scaled sum
    for (int k = 0; k < kLength; ++k) {
      const Real g = 5000 - static_cast<Real>(trace_.signals[0](k, 0));
      const Real m = std::max(fm, g);
      const Real s = (k == 0 ? 0 : fs * std::exp((fm - m) / gamma)) + std::exp((g - m) / gamma);
      inner[k] = m + gamma * std::log(s) - (mean ? gamma * std::log(Real(k + 1)) : 0);
      const Real f = norms_[k] - 1;
      const Real nm = std::max(fm, f);
      fs = (k == 0 ? 0 : fs * std::exp((fm - nm) / gamma)) + std::exp((f - nm) / gamma);
      fm = nm;
    }
    Real ref = -SoftMax(
        [&] {
          std::vector<Real> neg(kLength);
          for (int k = 0; k < kLength; ++k) neg[k] = -inner[k];
          return neg;
        }(),
        gamma, normalization);
    ASSERT_TRUE(std::isfinite(loss));
    EXPECT_NEAR(loss, static_cast<double>(ref), 1e-6 * std::abs(static_cast<double>(ref)));
    EXPECT_NEAR(loss, static_cast<double>(ref), 1e-8);
    EXPECT_TRUE(gradient.signals[0].allFinite());
    EXPECT_NEAR(loss, eval.Loss(trace_, Options(gamma, normalization)), 1e-12 * std::abs(loss));
  }
}

}  // namespace
}  // namespace ltldmp::learn::ltl
