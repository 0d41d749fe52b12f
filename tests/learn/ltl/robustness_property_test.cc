// Property tests of the signed robustness semantics (learn/ltl/semantics.h, robust_combine.h,
// robustness_impl.h, robustness_adjoint.cc, evaluate.cc) over thousands of seeded random
// formulas (every operator and window of random_formula.h) and random traces.
//
// What is rejected, and why. The Boolean verdict and the sign of a sound robustness agree only
// where no atom's robustness is zero (a tie `q <= 0.5` at q = 0.5 holds but has robustness 0).
// The sign tests therefore reject a (formula, trace, at) whenever some comparison of the
// compiled negation normal form, at some sample the evaluation at `at` reads, has a classical
// margin within 1e-9 of zero: |a_c - b_c| for every component c of an order, |a - b| (the
// Euclidean norm) for = and !=. Such a trace is drawn again (up to 20 times, continuous values
// in [-1, 1]); a formula for which every draw is rejected (e.g. `1 <= 1` or `d(q) >= 0`, which
// is 0 at sample 0) is dropped. Both counts are printed and recorded (RecordProperty).
//
// Properties:
//  - sound semantics (classical, agm, dgmsr, cumulative): rho > 0 exactly when satisfied;
//  - negation: rho(!f) == -rho(f) exactly for classical, lse, agm and dgmsr (not cumulative:
//    rho+ and rho- are not each other's negation);
//  - derived operators: G f == !F !f, f R g == !(!f U !g), f W g == (f U g) | G f (these three
//    lower to the same negation normal form, so they check the compiler), and F f == true U f,
//    G f == false R f where true/false are the identities (+-inf: classical, lse, dgmsr,
//    cumulative; not AGM, whose true is 1);
//  - classical, atoms 1-Lipschitz in the trace (scalar_atoms_only): rho is L-Lipschitz in the
//    max norm of the trace, and a perturbation of every entry by less than |rho| / L keeps the
//    verdict;
//  - classical vs the loss at gamma = 0: loss == max(0, -rho) (where it holds: see that test);
//  - lse: |rho_tau - rho_classical| <= tau * (a bound computed from the tree), tau -> 0;
//  - agm, dgmsr: one-argument combinations are the argument; constant windows; dgmsr's limits
//    (min as p grows and eps shrinks; geometric mean of positive arguments as eps -> 0);
//  - cumulative: rho+ >= 0 >= rho-, and rho is rho+ if > 0 else rho-;
//  - every semantics: the reverse gradient equals central differences and ceres::Jet forward
//    derivatives; batches equal one-by-one evaluations; the loss semantics is unchanged; bad
//    parameters are rejected with the documented messages.

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "learn/ltl/ast.h"
#include "learn/ltl/compile.h"
#include "learn/ltl/evaluate.h"
#include "learn/ltl/forward_impl.h"
#include "learn/ltl/semantics.h"
#include "learn/ltl/soft_loss_impl.h"
#include "tests/learn/ltl/random_formula.h"

namespace ltldmp::learn::ltl {
namespace {

using test_support::ConvertTrace;
using test_support::NumTraceEntries;
using test_support::RandomFormulaGenerator;
using test_support::RandomFormulaOptions;
using test_support::TermDim;
using test_support::TestSignature;
using test_support::TraceEntry;
using test_support::TraceEntryName;
using test_support::TraceToString;

using Jet = ceres::Jet<double, 1>;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr Semantics kSigned[] = {Semantics::kClassical, Semantics::kLse, Semantics::kAgm,
                                 Semantics::kDgmsr, Semantics::kCumulative};
constexpr Semantics kSound[] = {Semantics::kClassical, Semantics::kAgm, Semantics::kDgmsr,
                                Semantics::kCumulative};

std::string Name(Semantics semantics) {
  for (const auto& entry : kSemanticsNames) {
    if (entry.value == semantics) return std::string(entry.name);
  }
  return "?";
}

// Prints a count and records it in the test's XML output.
void Report(const std::string& key, long long value) {
  std::printf("[ counts   ] %s = %lld\n", key.c_str(), value);
  ::testing::Test::RecordProperty(key, std::to_string(value));
}

LossOptions With(Semantics semantics) {
  LossOptions options;
  options.semantics = semantics;
  return options;
}

// Random parameters of the signed semantics (each semantics reads its own).
RobustnessParameters RandomParameters(RandomFormulaGenerator& gen, bool for_gradients) {
  RobustnessParameters p;
  p.temperature = for_gradients ? gen.Uniform(0.02, 0.5) : (gen.Chance(0.5) ? 0.005 : 0.1);
  p.agm_scale = gen.Chance(0.5) ? 1.0 : gen.Uniform(0.5, 4);
  p.dgmsr_eps = for_gradients ? (gen.Chance(0.5) ? 1e-2 : 1e-4) : (gen.Chance(0.5) ? 1e-8 : 1e-3);
  p.dgmsr_p = gen.UniformInt(1, 4);
  p.dgmsr_weight = gen.Chance(0.5) ? 1.0 : gen.Uniform(0.5, 2);
  return p;
}

// The smallest classical margin of any comparison of the negation normal form the robustness
// runs, at any sample the evaluation at `at` reads (per component for the orders, the norm for
// = and !=); see the top.
double SmallestAtomMargin(const CompiledFormula& formula, const Trace& trace, int at) {
  const internal::Program& program = formula.program();
  const internal::NodeList& list = internal::RobustnessNodes(program);
  const int length = trace.length();
  std::vector<internal::Values<double>> terms;
  internal::EvaluateTerms(program, trace, length, &terms);
  std::vector<internal::Range> ranges;
  internal::ComputeRanges(list, length, at, &ranges);
  double smallest = kInf;
  for (size_t id = 0; id < list.nodes.size(); ++id) {
    const internal::FormulaNode& node = list.nodes[id];
    if (!internal::IsComparison(node.kind)) continue;
    const internal::Values<double>& a = terms[node.lhs];
    const internal::Values<double>& b = terms[node.rhs];
    const int dim = static_cast<int>(std::max(a.cols(), b.cols()));
    for (int t = ranges[id].lo; t <= ranges[id].hi; ++t) {
      const bool norm =
          node.kind == internal::NodeKind::kEqual || node.kind == internal::NodeKind::kNotEqual;
      double sum = 0;
      for (int c = 0; c < dim; ++c) {
        const double diff = internal::At(a, t, c) - internal::At(b, t, c);
        if (!std::isfinite(diff)) return 0;  // reject: not a usable trace
        if (norm) {
          sum += diff * diff;
        } else {
          smallest = std::min(smallest, std::abs(diff));
        }
      }
      if (norm) smallest = std::min(smallest, std::sqrt(sum));
    }
  }
  return smallest;
}

// Draws continuous traces of `length` samples until every atom is at least 1e-9 from zero
// (see the top); false if 20 draws are all rejected. Counts rejected draws.
bool DrawTraceAwayFromTies(RandomFormulaGenerator& gen, const CompiledFormula& formula, int length,
                           int at, Trace* trace, long long* rejected_traces) {
  for (int attempt = 0; attempt < 20; ++attempt) {
    *trace = gen.RandomTrace(length, /*continuous=*/true);
    if (SmallestAtomMargin(formula, *trace, at) >= 1e-9) return true;
    ++*rejected_traces;
  }
  return false;
}

// Exact equality that treats equal infinities as equal (they are) and prints doubles fully.
bool Same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }
std::string Num(double x) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

// ---- sign and verdict ------------------------------------------------------------------------

TEST(RobustnessProperty, SoundSemanticsHaveTheSignOfTheVerdict) {
  RandomFormulaGenerator gen(101);
  constexpr int kNumFormulas = 4000;
  long long used = 0, rejected_traces = 0, rejected_formulas = 0, satisfied = 0;
  long long checked[5] = {}, tiny[5] = {}, lse_disagreements = 0;
  int failures = 0;
  for (int trial = 0; trial < kNumFormulas && failures < 10; ++trial) {
    FormulaPtr tree = gen.Formula();
    auto f = CompiledFormula::Compile(tree, TestSignature());
    Evaluator eval(f);
    const int length = gen.RandomLength();
    const int at = gen.UniformInt(0, length - 1);
    Trace trace;
    if (!DrawTraceAwayFromTies(gen, *f, length, at, &trace, &rejected_traces)) {
      ++rejected_formulas;
      continue;
    }
    ++used;
    const bool verdict = eval.Satisfied(trace, at);
    satisfied += verdict;
    // lse (default tau 0.005) is not sound: count its disagreements and show the first one
    // (robustness_test.cc keeps it as a regression case).
    const double lse = eval.Robustness(trace, With(Semantics::kLse), at);
    if (!(verdict ? lse > 0 : lse < 0)) {
      if (lse_disagreements++ == 0) {
        std::printf("[ lse      ] first sign disagreement: %s at %d, satisfied %d, lse %.17g\n%s",
                    ToString(*tree).c_str(), at, verdict, lse, TraceToString(trace).c_str());
      }
    }
    for (int s = 0; s < 4; ++s) {
      LossOptions options = With(kSound[s]);
      options.robustness = RandomParameters(gen, /*for_gradients=*/false);
      const double rho = eval.Robustness(trace, options, at);
      ++checked[s];
      tiny[s] += std::abs(rho) < 1e-300;
      if (verdict ? rho > 0 : rho < 0) continue;
      ADD_FAILURE() << Name(kSound[s]) << ": formula " << ToString(*tree) << " at " << at << "\n"
                    << TraceToString(trace) << "satisfied " << verdict << " but rho " << Num(rho)
                    << " (agm_scale " << options.robustness.agm_scale << ", dgmsr eps "
                    << options.robustness.dgmsr_eps << " p " << options.robustness.dgmsr_p << " w "
                    << options.robustness.dgmsr_weight << ")";
      ++failures;
    }
  }
  Report("formulas_checked", used);
  Report("traces_rejected_atom_within_1e-9", rejected_traces);
  Report("formulas_dropped_every_trace_rejected", rejected_formulas);
  Report("satisfied", satisfied);
  for (int s = 0; s < 4; ++s) {
    Report("checked_" + Name(kSound[s]), checked[s]);
    // D-GMSR values can fall below the smallest double (robust_combine.h keeps their sign).
    Report("abs_rho_below_1e-300_" + Name(kSound[s]), tiny[s]);
  }
  Report("lse_sign_disagreements_not_sound", lse_disagreements);
  EXPECT_GE(used, 3000);
  EXPECT_GT(satisfied, used / 5);
  EXPECT_LT(satisfied, used * 4 / 5);
}

// ---- negation and derived operators ----------------------------------------------------------

TEST(RobustnessProperty, NegationNegatesTheRobustnessExactly) {
  // The negation normal form pushes ! to the atoms, where r becomes -r (b - a vs a - b is exact
  // in IEEE arithmetic), X and WX swap (-inf vs +inf at the end), and every disjunction is
  // computed as the negated conjunction of the negated values, so rho(!f) is -rho(f) bit for
  // bit, including f W g, whose negation must therefore be lowered as the negation of
  // (f U g) | G f in the robustness' own algebra.
  RandomFormulaGenerator gen(102);
  constexpr int kNumFormulas = 2000;
  constexpr Semantics kDual[] = {Semantics::kClassical, Semantics::kLse, Semantics::kAgm,
                                 Semantics::kDgmsr};
  long long checked = 0;
  int failures = 0;
  for (int trial = 0; trial < kNumFormulas && failures < 10; ++trial) {
    FormulaPtr tree = gen.Formula();
    Evaluator ef(CompiledFormula::Compile(tree, TestSignature()));
    Evaluator en(CompiledFormula::Compile(MakeFormula(FormulaKind::kNot, {tree}), TestSignature()));
    const Trace trace = gen.RandomTrace(gen.RandomLength(), /*continuous=*/trial % 2 == 0);
    const int at = gen.UniformInt(0, trace.length() - 1);
    for (Semantics semantics : kDual) {
      LossOptions options = With(semantics);
      options.robustness = RandomParameters(gen, false);
      const double rho = ef.Robustness(trace, options, at);
      const double rho_not = en.Robustness(trace, options, at);
      ++checked;
      if (Same(rho_not, -rho)) continue;
      ADD_FAILURE() << Name(semantics) << ": formula " << ToString(*tree) << " at " << at << "\n"
                    << TraceToString(trace) << "rho(f) " << Num(rho) << ", rho(!f) "
                    << Num(rho_not);
      ++failures;
    }
  }
  Report("negation_pairs_checked", checked);
}

Window RandomWindow(RandomFormulaGenerator& gen) {
  if (gen.Chance(0.4)) return {};
  Window w;
  w.lo = gen.UniformInt(0, 3);
  w.hi = w.lo + gen.UniformInt(0, gen.Chance(0.2) ? 14 : 4);
  return w;
}

TEST(RobustnessProperty, DerivedOperatorsAreTheirDefinitions) {
  RandomFormulaOptions small;
  small.max_depth = 3;
  RandomFormulaGenerator gen(103, small);
  constexpr int kNumTrials = 1500;
  auto Not = [](FormulaPtr f) { return MakeFormula(FormulaKind::kNot, {std::move(f)}); };
  long long checked = 0;
  int failures = 0;
  for (int trial = 0; trial < kNumTrials && failures < 10; ++trial) {
    const FormulaPtr f = gen.Formula(), g = gen.Formula();
    const Window w = RandomWindow(gen);
    struct Identity {
      const char* name;
      FormulaPtr lhs, rhs;
      bool needs_infinite_identities;  // true/false must be +-inf (not AGM)
    };
    const Identity identities[] = {
        {"G f == !F !f", MakeFormula(FormulaKind::kAlways, {f}, w),
         Not(MakeFormula(FormulaKind::kEventually, {Not(f)}, w)), false},
        {"f R g == !(!f U !g)", MakeFormula(FormulaKind::kRelease, {f, g}, w),
         Not(MakeFormula(FormulaKind::kUntil, {Not(f), Not(g)}, w)), false},
        {"f W g == (f U g) | G f", MakeFormula(FormulaKind::kWeakUntil, {f, g}),
         MakeFormula(FormulaKind::kOr, {MakeFormula(FormulaKind::kUntil, {f, g}),
                                        MakeFormula(FormulaKind::kAlways, {f})}),
         false},
        {"F f == true U f", MakeFormula(FormulaKind::kEventually, {f}, w),
         MakeFormula(FormulaKind::kUntil, {MakeConstant(true), f}, w), true},
        {"G f == false R f", MakeFormula(FormulaKind::kAlways, {f}, w),
         MakeFormula(FormulaKind::kRelease, {MakeConstant(false), f}, w), true},
        {"f == f & true", f, MakeFormula(FormulaKind::kAnd, {f, MakeConstant(true)}), true},
        {"f == f | false", f, MakeFormula(FormulaKind::kOr, {f, MakeConstant(false)}), true},
    };
    const Trace trace = gen.RandomTrace(gen.RandomLength(), /*continuous=*/trial % 2 == 0);
    const int at = gen.UniformInt(0, trace.length() - 1);
    for (const Identity& identity : identities) {
      Evaluator el(CompiledFormula::Compile(identity.lhs, TestSignature()));
      Evaluator er(CompiledFormula::Compile(identity.rhs, TestSignature()));
      for (Semantics semantics : kSigned) {
        if (identity.needs_infinite_identities && semantics == Semantics::kAgm) continue;
        LossOptions options = With(semantics);
        options.robustness = RandomParameters(gen, false);
        const double a = el.Robustness(trace, options, at);
        const double b = er.Robustness(trace, options, at);
        ++checked;
        if (Same(a, b)) continue;
        ADD_FAILURE() << Name(semantics) << ": " << identity.name
                      << " fails for f = " << ToString(*f) << ", g = " << ToString(*g) << " at "
                      << at << "\n"
                      << TraceToString(trace) << "lhs " << ToString(*identity.lhs) << " = "
                      << Num(a) << "\nrhs " << ToString(*identity.rhs) << " = " << Num(b);
        ++failures;
      }
    }
  }
  Report("identity_instances_checked", checked);
}

// ---- classical: Lipschitz, perturbation, and the loss ---------------------------------------

// Lipschitz constant in the max norm of the trace of a term built by SimpleScalarTerm (q, d(q),
// -x, abs(x), x + k): d(x) = x_t - x_{t-1} doubles it, the others keep it.
double TermLipschitz(const Term& term) {
  switch (term.kind) {
    case TermKind::kNumber:
      return 0;
    case TermKind::kName:
      return 1;
    case TermKind::kDiff:
      return 2 * TermLipschitz(*term.args[0]);
    case TermKind::kNeg:
    case TermKind::kAbs:
      return TermLipschitz(*term.args[0]);
    case TermKind::kAdd:
      return TermLipschitz(*term.args[0]) + TermLipschitz(*term.args[1]);
    default:
      ADD_FAILURE() << "unexpected term " << ToString(term);
      return kInf;
  }
}
// The largest atom Lipschitz constant of a scalar_atoms_only formula: every atom's margin
// (b - a, a - b, -|a - b|, |a - b|) is Lipschitz with L(a) + L(b) and min/max keep it.
double FormulaLipschitz(const Formula& f) {
  if (f.kind == FormulaKind::kCompare) return TermLipschitz(*f.lhs) + TermLipschitz(*f.rhs);
  double l = 0;
  for (const FormulaPtr& arg : f.args) l = std::max(l, FormulaLipschitz(*arg));
  return l;
}

TEST(RobustnessProperty, ClassicalIsLipschitzAndSmallPerturbationsKeepTheVerdict) {
  RandomFormulaOptions scalar;
  scalar.scalar_atoms_only = true;
  RandomFormulaGenerator gen(104, scalar);
  constexpr int kNumFormulas = 2000;
  const LossOptions classical = With(Semantics::kClassical);
  long long used = 0, rejected_traces = 0, rejected_formulas = 0, infinite = 0, lipschitz_one = 0;
  long long perturbations = 0, lipschitz_checks = 0;
  double tightest = 0;  // largest |rho(y) - rho(x)| / (L |y - x|) seen
  int failures = 0;
  for (int trial = 0; trial < kNumFormulas && failures < 10; ++trial) {
    FormulaPtr tree = gen.Formula();
    auto f = CompiledFormula::Compile(tree, TestSignature());
    Evaluator eval(f);
    const int length = gen.RandomLength();
    const int at = gen.UniformInt(0, length - 1);
    Trace x;
    if (!DrawTraceAwayFromTies(gen, *f, length, at, &x, &rejected_traces)) {
      ++rejected_formulas;
      continue;
    }
    ++used;
    const double lipschitz = std::max(FormulaLipschitz(*tree), 1.0);
    lipschitz_one += lipschitz == 1.0;
    const double rho = eval.Robustness(x, classical, at);
    const bool verdict = eval.Satisfied(x, at);
    infinite += !std::isfinite(rho);
    // rho = +-inf: the verdict does not depend on the atoms at all; any perturbation keeps it.
    const double radius = std::isfinite(rho) ? 0.999 * std::abs(rho) / lipschitz : 1.0;
    for (int k = 0; k < 5; ++k) {
      Trace y = x;
      for (int e = 0; e < NumTraceEntries(y); ++e) TraceEntry(y, e) += gen.Uniform(-radius, radius);
      ++perturbations;
      const double rho_y = eval.Robustness(y, classical, at);
      const bool verdict_y = eval.Satisfied(y, at);
      if (verdict_y != verdict || (!std::isfinite(rho) && rho_y != rho)) {
        ADD_FAILURE() << "formula " << ToString(*tree) << " at " << at << " (L " << lipschitz
                      << ")\n"
                      << TraceToString(x) << "rho " << Num(rho) << ", verdict " << verdict
                      << "; perturbed by < " << radius << ":\n"
                      << TraceToString(y) << "rho " << Num(rho_y) << ", verdict " << verdict_y;
        ++failures;
      }
    }
    // |rho(x) - rho(z)| <= L |x - z|_inf for an arbitrary z.
    for (int k = 0; k < 3 && std::isfinite(rho); ++k) {
      Trace z = x;
      double distance = 0;
      const double scale = gen.Uniform(1e-3, 1.0);
      for (int e = 0; e < NumTraceEntries(z); ++e) {
        const double step = gen.Uniform(-scale, scale);
        TraceEntry(z, e) += step;
        distance = std::max(distance, std::abs(step));
      }
      const double rho_z = eval.Robustness(z, classical, at);
      ++lipschitz_checks;
      const double change = std::abs(rho_z - rho);
      if (distance > 0) tightest = std::max(tightest, change / (lipschitz * distance));
      if (!(change <= lipschitz * distance + 1e-12)) {
        ADD_FAILURE() << "formula " << ToString(*tree) << " at " << at << " (L " << lipschitz
                      << "): |rho(x) - rho(z)| = " << change << " > L * " << distance << "\n"
                      << TraceToString(x) << "and z\n"
                      << TraceToString(z);
        ++failures;
      }
    }
  }
  Report("formulas_checked", used);
  Report("formulas_with_lipschitz_1", lipschitz_one);
  Report("traces_rejected_atom_within_1e-9", rejected_traces);
  Report("formulas_dropped_every_trace_rejected", rejected_formulas);
  Report("infinite_rho", infinite);
  Report("perturbations_checked", perturbations);
  Report("lipschitz_checks", lipschitz_checks);
  EXPECT_GE(used, 1000);
  // The bound is attained (rho is a single atom's margin for most perturbations).
  EXPECT_GT(tightest, 0.9);
  EXPECT_LE(tightest, 1.0 + 1e-9);
}

// No constant, no X/WX and no window that can be empty (lo > 0): see the test below.
bool LossIdentityApplies(const Formula& f) {
  switch (f.kind) {
    case FormulaKind::kTrue:
    case FormulaKind::kFalse:
    case FormulaKind::kNext:
    case FormulaKind::kWeakNext:
      return false;
    case FormulaKind::kCompare:
      return true;
    default:
      break;
  }
  if (f.window.lo > 0) return false;
  for (const FormulaPtr& arg : f.args) {
    if (!LossIdentityApplies(*arg)) return false;
  }
  return true;
}

TEST(RobustnessProperty, ClassicalRobustnessIsMinusTheLossAtGammaZeroWhereBothAreMinMax) {
  // The loss at gamma = 0 and the classical robustness are the same max/min tree over the same
  // negation normal form, with atom values max(0, -r) and r. max(0, -.) turns min into max and
  // max into min, so loss == max(0, -rho) exactly when every atom's loss is max(0, -r):
  //  - true for scalar orders away from ties (`<`, `>` add zeta at a tie, where r = 0), for
  //    `==` (|a - b| = max(0, -(-|a - b|))) and `!=` away from equality (0 = max(0, -|a - b|));
  //  - false for vector orders (the loss sums the components, rho takes their minimum),
  //    for `false`, X at the last sample and empty windows (loss false_loss, rho -inf), for
  //    a violated `!=` or a strict tie (loss zeta, rho 0). robustness_test.cc has one
  //    counterexample of each.
  // A negated W is not excluded: the loss lowers it to (f & !g) U (!f & !g), the robustness
  // to (!f R !g) & F !f (program.h); the two differ only where both are positive, so their
  // negative parts, and the identity, agree (checked here on every such formula drawn).
  // Part 1: scalar atoms, no constants, no X/WX, no window with lo > 0: loss == max(0, -rho).
  // Part 2: the same scalar-atom generator with constants, X and windows, and false_loss =
  //   1e300 (larger than any atom's loss): a min/max tree is monotone, so wherever rho is
  //   finite the false_loss never wins and loss == max(0, -rho); where rho = -inf,
  //   loss == false_loss.
  RandomFormulaOptions scalar;
  scalar.scalar_atoms_only = true;
  RandomFormulaGenerator gen(105, scalar);
  constexpr int kNumFormulas = 3000;
  long long part1 = 0, part2 = 0, not_applicable = 0, rejected_traces = 0, rejected_formulas = 0;
  long long minus_inf = 0;
  int failures = 0;
  for (int trial = 0; trial < kNumFormulas && failures < 10; ++trial) {
    FormulaPtr tree = gen.Formula();
    auto f = CompiledFormula::Compile(tree, TestSignature());
    Evaluator eval(f);
    const int length = gen.RandomLength();
    const int at = gen.UniformInt(0, length - 1);
    Trace trace;
    if (!DrawTraceAwayFromTies(gen, *f, length, at, &trace, &rejected_traces)) {
      ++rejected_formulas;
      continue;
    }
    const double rho = eval.Robustness(trace, With(Semantics::kClassical), at);
    LossOptions exact;
    exact.gamma = 0;
    const bool applies = LossIdentityApplies(*tree);
    if (applies) {
      ++part1;
      const double loss = eval.Loss(trace, exact, at);
      if (!(loss == std::max(0.0, -rho))) {
        ADD_FAILURE() << "formula " << ToString(*tree) << " at " << at << "\n"
                      << TraceToString(trace) << "loss " << Num(loss) << ", rho " << Num(rho);
        ++failures;
      }
    } else {
      ++not_applicable;
    }
    exact.false_loss = 1e300;
    const double loss = eval.Loss(trace, exact, at);
    ++part2;
    minus_inf += rho == -kInf;
    const double expected = rho == -kInf ? exact.false_loss : std::max(0.0, -rho);
    if (!(loss == expected)) {
      ADD_FAILURE() << "false_loss 1e300: formula " << ToString(*tree) << " at " << at << "\n"
                    << TraceToString(trace) << "loss " << Num(loss) << ", rho " << Num(rho);
      ++failures;
    }
  }
  Report("identity_checked_restricted_formulas", part1);
  Report("formulas_outside_the_restriction", not_applicable);
  Report("identity_checked_false_loss_1e300", part2);
  Report("of_which_rho_minus_inf", minus_inf);
  Report("traces_rejected_atom_within_1e-9", rejected_traces);
  Report("formulas_dropped_every_trace_rejected", rejected_formulas);
  EXPECT_GE(part1, 1000);
}

// ---- lse: the bound from the tree ------------------------------------------------------------

double Ln(long long n) { return n <= 1 ? 0.0 : std::log(static_cast<double>(n)); }

// Bound(f, positive)[i] / tau: how far the lse robustness of f (or !f) at i can be from the
// classical one. Every lse combination of n values is within tau * ln(n) of the min/max and is
// 1-Lipschitz in the max norm, so a node's error is at most tau * ln(arity) plus the largest
// error among its arguments; a vector order (either polarity) combines its dim components;
// = and != are exact norms; Until (and Release) is an outer combination over k in the window of
// inner ones over {g_k} + {f_j : i <= j < k}.
class LseBound {
 public:
  explicit LseBound(int length) : n_(length) {}

  std::vector<double> Of(const Formula& f, bool positive) const {
    std::vector<double> out(n_, 0.0);
    switch (f.kind) {
      case FormulaKind::kTrue:
      case FormulaKind::kFalse:
        return out;
      case FormulaKind::kCompare: {
        const bool ordered =
            f.comparison != Comparison::kEqual && f.comparison != Comparison::kNotEqual;
        if (ordered)
          std::fill(out.begin(), out.end(), Ln(std::max(TermDim(*f.lhs), TermDim(*f.rhs))));
        return out;
      }
      case FormulaKind::kNot:
        return Of(*f.args[0], !positive);
      case FormulaKind::kAnd:
      case FormulaKind::kOr: {
        for (const FormulaPtr& arg : f.args) out = Max(out, Of(*arg, positive));
        return Add(out, Ln(static_cast<long long>(f.args.size())));
      }
      case FormulaKind::kImplies:
        return Add(Max(Of(*f.args[0], !positive), Of(*f.args[1], positive)), Ln(2));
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
      case FormulaKind::kRelease:
        return Until(Of(*f.args[0], positive), Of(*f.args[1], positive), f.window);
      case FormulaKind::kWeakUntil: {
        const std::vector<double> a = Of(*f.args[0], positive);
        const std::vector<double> not_b = Of(*f.args[1], false);
        if (positive) {  // (f U g) | G f
          return Add(Max(Until(a, Of(*f.args[1], true), {}), WindowOp(a, {})), Ln(2));
        }
        // !(f W g) = (!f R !g) & F !f (the robustness' lowering, program.h)
        const std::vector<double> not_a = Of(*f.args[0], false);
        return Add(Max(Until(not_a, not_b, {}), WindowOp(not_a, {})), Ln(2));
      }
    }
    return out;
  }

 private:
  static std::vector<double> Max(std::vector<double> a, const std::vector<double>& b) {
    for (size_t i = 0; i < a.size(); ++i) a[i] = std::max(a[i], b[i]);
    return a;
  }
  static std::vector<double> Add(std::vector<double> a, double v) {
    for (double& x : a) x += v;
    return a;
  }
  struct Span {
    long long first, last;
    long long size() const { return last >= first ? last - first + 1 : 0; }
  };
  Span WindowAt(const Window& w, int i) const {
    const long long hi = w.hi == Window::kUnbounded ? LLONG_MAX / 4 : static_cast<long long>(w.hi);
    return {static_cast<long long>(i) + w.lo, std::min<long long>(i + hi, n_ - 1)};
  }
  std::vector<double> WindowOp(const std::vector<double>& a, const Window& w) const {
    std::vector<double> out(n_, 0.0);
    for (int i = 0; i < n_; ++i) {
      const Span r = WindowAt(w, i);
      if (r.size() == 0) continue;  // an empty window is exactly +-inf
      double m = 0;
      for (long long t = r.first; t <= r.last; ++t) m = std::max(m, a[t]);
      out[i] = Ln(r.size()) + m;
    }
    return out;
  }
  std::vector<double> Until(const std::vector<double>& f, const std::vector<double>& g,
                            const Window& w) const {
    std::vector<double> out(n_, 0.0);
    for (int i = 0; i < n_; ++i) {
      const Span r = WindowAt(w, i);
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

TEST(RobustnessProperty, LseIsWithinTauTimesTheTreeBoundOfClassicalAndConverges) {
  RandomFormulaGenerator gen(106);
  constexpr int kNumFormulas = 2000;
  const double taus[] = {0.3, 1e-2, 1e-3, 1e-6};
  long long checked = 0, infinite = 0;
  double largest_ratio = 0;  // |lse - classical| / bound over cases with bound > 0
  int failures = 0;
  for (int trial = 0; trial < kNumFormulas && failures < 10; ++trial) {
    FormulaPtr tree = gen.Formula();
    Evaluator eval(CompiledFormula::Compile(tree, TestSignature()));
    const Trace trace = gen.RandomTrace(gen.RandomLength(), /*continuous=*/trial % 2 == 0);
    const int at = gen.UniformInt(0, trace.length() - 1);
    const double units = LseBound(trace.length()).Of(*tree, true)[at];
    const double classical = eval.Robustness(trace, With(Semantics::kClassical), at);
    infinite += !std::isfinite(classical);
    for (double tau : taus) {
      LossOptions options = With(Semantics::kLse);
      options.robustness.temperature = tau;
      const double lse = eval.Robustness(trace, options, at);
      ++checked;
      const double error = std::isfinite(classical) ? std::abs(lse - classical) : 0.0;
      const double bound = tau * units;
      if (bound > 0) largest_ratio = std::max(largest_ratio, error / bound);
      const bool ok = std::isfinite(classical) ? error <= bound + 1e-12 * (1 + std::abs(classical))
                                               : lse == classical;
      if (!ok) {
        ADD_FAILURE() << "formula " << ToString(*tree) << " at " << at << " tau " << tau << "\n"
                      << TraceToString(trace) << "lse " << Num(lse) << ", classical "
                      << Num(classical) << ", |difference| " << error << " > tau * " << units;
        ++failures;
      }
    }
  }
  Report("lse_cases_checked", checked);
  Report("of_which_infinite", infinite);
  // The bound is not vacuous.
  EXPECT_GT(largest_ratio, 0.3);
}

// ---- agm and dgmsr ----------------------------------------------------------------------------

TEST(RobustnessProperty, OneArgumentCombinationsAreTheArgument) {
  // G[o,o] f and F[o,o] f are X^o f where the window is not empty; U[0,0] and R[0,0] combine
  // one inner value ({g_t}) once, so h U[0,0] f and h R[0,0] f are f; G f and F f at the last
  // sample are f there. Bit for bit under every semantics.
  RandomFormulaGenerator gen(107);
  long long checked = 0;
  int failures = 0;
  for (int trial = 0; trial < 1000 && failures < 10; ++trial) {
    const FormulaPtr f = gen.Formula();
    const Trace trace = gen.RandomTrace(gen.RandomLength(), trial % 2 == 0);
    const int length = trace.length();
    const int offset = gen.UniformInt(0, 2);
    const int at = gen.UniformInt(0, length - 1);
    const Window one{offset, offset}, zero{0, 0};
    FormulaPtr shifted = f;
    for (int i = 0; i < offset; ++i) shifted = MakeFormula(FormulaKind::kNext, {shifted});
    struct Case {
      FormulaPtr form, reference;
      int at;
    };
    std::vector<Case> cases = {
        {MakeFormula(FormulaKind::kUntil, {gen.Formula(), f}, zero), f, at},
        {MakeFormula(FormulaKind::kRelease, {gen.Formula(), f}, zero), f, at},
        {MakeFormula(FormulaKind::kAlways, {f}), f, length - 1},
        {MakeFormula(FormulaKind::kEventually, {f}), f, length - 1},
    };
    if (at + offset < length) {  // else the window is empty (G true, F false; X^o f false)
      cases.push_back({MakeFormula(FormulaKind::kAlways, {f}, one), shifted, at});
      cases.push_back({MakeFormula(FormulaKind::kEventually, {f}, one), shifted, at});
    }
    for (const Case& c : cases) {
      Evaluator eval(CompiledFormula::Compile(c.form, TestSignature()));
      Evaluator reference(CompiledFormula::Compile(c.reference, TestSignature()));
      for (Semantics semantics : kSigned) {
        LossOptions options = With(semantics);
        options.robustness = RandomParameters(gen, false);
        const double a = eval.Robustness(trace, options, c.at);
        const double b = reference.Robustness(trace, options, c.at);
        ++checked;
        if (Same(a, b)) continue;
        ADD_FAILURE() << Name(semantics) << ": " << ToString(*c.form) << " at " << c.at << "\n"
                      << TraceToString(trace) << Num(a) << " vs " << ToString(*c.reference) << " "
                      << Num(b);
        ++failures;
      }
    }
  }
  Report("one_argument_cases_checked", checked);
}

Trace ScalarTrace(const std::vector<double>& q) {
  Trace trace;
  Trace::Matrix m(static_cast<int>(q.size()), 1);
  for (size_t t = 0; t < q.size(); ++t) m(static_cast<int>(t), 0) = q[t];
  trace.signals.push_back(m);
  return trace;
}
Signature ScalarSignature() {
  Signature s;
  s.AddSignal("q", 1);
  return s;
}

TEST(RobustnessProperty, ConstantWindows) {
  // G(q > 0) over n equal samples c: AGM gives c (the mean of n copies of c, or the geometric
  // mean of n copies of 1 + c, minus 1: exact in real arithmetic, a few ulps in floating point).
  // D-GMSR gives, for c > 0, (eps^W + c^(2W))^(1/(2W)) - sqrt(eps) with W = n w (n w >= 1/2), in
  // [c - sqrt(eps), c] because (a + b)^s <= a^s + b^s for 0 < s <= 1; for c < 0,
  // sqrt(eps) - (eps^p + c^(2p))^(1/(2p)), in [c, c + sqrt(eps)]. So |rho - c| <= sqrt(eps).
  Evaluator always(CompiledFormula::Compile("G(q > 0)", ScalarSignature()));
  Evaluator eventually(CompiledFormula::Compile("F(q > 0)", ScalarSignature()));
  RandomFormulaGenerator gen(108);
  long long checked = 0;
  int failures = 0;
  for (int trial = 0; trial < 2000 && failures < 10; ++trial) {
    const int n = gen.UniformInt(1, 40);
    double c = gen.Uniform(-1, 1);
    if (std::abs(c) < 1e-6) c = 0.5;
    const Trace trace = ScalarTrace(std::vector<double>(n, c));
    LossOptions agm = With(Semantics::kAgm);
    agm.robustness.agm_scale = gen.Chance(0.5) ? 1.0 : 2.0;
    const double expected_agm = c / agm.robustness.agm_scale;
    for (Evaluator* eval : {&always, &eventually}) {
      const double rho = eval->Robustness(trace, agm, 0);
      ++checked;
      if (!(std::abs(rho - expected_agm) <= 8 * std::numeric_limits<double>::epsilon())) {
        ADD_FAILURE() << "agm over " << n << " samples of " << Num(c) << ": " << Num(rho);
        ++failures;
      }
    }
    LossOptions dgmsr = With(Semantics::kDgmsr);
    dgmsr.robustness.dgmsr_eps = std::pow(10.0, -gen.UniformInt(2, 12));
    dgmsr.robustness.dgmsr_p = gen.UniformInt(1, 8);
    dgmsr.robustness.dgmsr_weight = gen.Uniform(0.5, 2);
    const double root_eps = std::sqrt(dgmsr.robustness.dgmsr_eps);
    for (Evaluator* eval : {&always, &eventually}) {
      const double rho = eval->Robustness(trace, dgmsr, 0);
      // (F is the dual -conj(-c): the same interval.)
      const bool conj = eval == &always;
      const double lo = n == 1 ? c : (c > 0 ? c - root_eps : c);
      const double hi = n == 1 ? c : (c > 0 ? c : c + root_eps);
      ++checked;
      // Rounding slack 1e-13, far below sqrt(eps) >= 1e-6.
      if (!(rho >= lo - 1e-13 && rho <= hi + 1e-13)) {
        ADD_FAILURE() << "dgmsr " << (conj ? "G" : "F") << " over " << n << " samples of " << Num(c)
                      << ", eps " << dgmsr.robustness.dgmsr_eps << " p " << dgmsr.robustness.dgmsr_p
                      << " w " << dgmsr.robustness.dgmsr_weight << ": " << Num(rho) << " not in ["
                      << Num(lo) << ", " << Num(hi) << "]";
        ++failures;
      }
    }
  }
  Report("constant_window_cases_checked", checked);
}

TEST(RobustnessProperty, DgmsrTendsToTheMinimumOrToTheGeometricMean) {
  // G(q > 0) over samples x (atoms r = x). Some x_i <= 0: rho = sqrt(eps) - S^(1/(2p)), S =
  // eps^p + (1/n) sum_{x_i < 0} |x_i|^(2p). With M = max |x_i| over x_i < 0 = -min x,
  // M n^(-1/(2p)) <= S^(1/(2p)) <= sqrt(eps) + M, so
  //   min x <= rho <= min x + sqrt(eps) + M (1 - n^(-1/(2p))),
  // which tends to min x as p grows and eps shrinks. All x_i > 0: rho in [GM - sqrt(eps), GM],
  // GM the geometric mean of x (the weight cancels), so rho -> GM as eps -> 0 (not the min).
  Evaluator eval(CompiledFormula::Compile("G(q > 0)", ScalarSignature()));
  RandomFormulaGenerator gen(109);
  long long checked = 0;
  int failures = 0;
  double last_gap_to_min = kInf;
  for (int trial = 0; trial < 300 && failures < 10; ++trial) {
    const int n = gen.UniformInt(2, 30);
    const bool all_positive = trial % 2 == 0;
    std::vector<double> x(n);
    for (double& v : x) v = all_positive ? gen.Uniform(0.05, 1) : gen.Uniform(-1, 1);
    if (!all_positive) x[gen.UniformInt(0, n - 1)] = -gen.Uniform(0.05, 1);
    const Trace trace = ScalarTrace(x);
    const double min = *std::min_element(x.begin(), x.end());
    double log_sum = 0;
    for (double v : x) log_sum += std::log(std::max(v, 1e-300));
    const double gm = std::exp(log_sum / n);
    double gap_at_largest_p = 0;
    for (int p : {1, 2, 4, 8, 16, 32, 64}) {
      for (double eps : {1e-2, 1e-4, 1e-8, 1e-12}) {
        LossOptions options = With(Semantics::kDgmsr);
        options.robustness.dgmsr_p = p;
        options.robustness.dgmsr_eps = eps;
        options.robustness.dgmsr_weight = gen.Uniform(0.5, 2);
        const double rho = eval.Robustness(trace, options, 0);
        double lo, hi;
        if (all_positive) {
          lo = gm - std::sqrt(eps);
          hi = gm;
        } else {
          lo = min;
          hi = min + std::sqrt(eps) - min * (1 - std::pow(n, -1.0 / (2 * p)));
        }
        ++checked;
        const double slack = 1e-12;
        if (!(rho >= lo - slack && rho <= hi + slack)) {
          ADD_FAILURE() << "dgmsr p " << p << " eps " << eps << " over " << n << " values ("
                        << (all_positive ? "all > 0" : "some < 0") << "): rho " << Num(rho)
                        << " not in [" << Num(lo) << ", " << Num(hi) << "], min " << min
                        << ", geometric mean " << gm << "\n"
                        << TraceToString(trace);
          ++failures;
        }
        if (!all_positive && p == 64 && eps == 1e-12) gap_at_largest_p = rho - min;
      }
    }
    if (!all_positive) {
      // p = 64, eps = 1e-12 within 1e-6 + 2.7% of |min| (ln(30) / 128 = 2.7%) of the minimum.
      EXPECT_LE(gap_at_largest_p, 1e-6 + 0.027 * std::abs(min));
      last_gap_to_min = gap_at_largest_p;
    }
  }
  Report("dgmsr_limit_cases_checked", checked);
  EXPECT_TRUE(std::isfinite(last_gap_to_min));
}

// ---- cumulative ----------------------------------------------------------------------------

TEST(RobustnessProperty, CumulativePartsHaveTheirSigns) {
  RandomFormulaGenerator gen(110);
  long long checked = 0, positive_chosen = 0;
  int failures = 0;
  for (int trial = 0; trial < 3000 && failures < 10; ++trial) {
    FormulaPtr tree = gen.Formula();
    Evaluator eval(CompiledFormula::Compile(tree, TestSignature()));
    const Trace trace = gen.RandomTrace(gen.RandomLength(), trial % 2 == 0);
    const int at = gen.UniformInt(0, trace.length() - 1);
    const LossOptions options = With(Semantics::kCumulative);
    const Evaluation e = eval.Evaluate(trace, options, at);
    double plus = NAN, minus = NAN;
    const double rho = eval.Robustness(trace, options, at, nullptr, &plus, &minus);
    ++checked;
    positive_chosen += e.robustness_positive > 0;
    const bool ok = e.robustness_positive >= 0 && e.robustness_negative <= 0 &&
                    Same(e.robustness, e.robustness_positive > 0 ? e.robustness_positive
                                                                 : e.robustness_negative) &&
                    Same(rho, e.robustness) && Same(plus, e.robustness_positive) &&
                    Same(minus, e.robustness_negative);
    if (!ok) {
      ADD_FAILURE() << "formula " << ToString(*tree) << " at " << at << "\n"
                    << TraceToString(trace) << "rho " << Num(e.robustness) << " rho+ "
                    << Num(e.robustness_positive) << " rho- " << Num(e.robustness_negative)
                    << " (Robustness: " << Num(rho) << ", " << Num(plus) << ", " << Num(minus)
                    << ")";
      ++failures;
    }
    // The other semantics leave the parts NaN; the loss leaves all three NaN.
    LossOptions classical = With(Semantics::kClassical);
    const Evaluation c = eval.Evaluate(trace, classical, at);
    const Evaluation l = eval.Evaluate(trace, LossOptions{}, at);
    EXPECT_TRUE(std::isnan(c.robustness_positive) && std::isnan(c.robustness_negative) &&
                !std::isnan(c.robustness));
    EXPECT_TRUE(std::isnan(l.robustness) && std::isnan(l.robustness_positive) &&
                std::isnan(l.robustness_negative));
  }
  Report("cumulative_cases_checked", checked);
  EXPECT_GT(positive_chosen, checked / 5);
}

// ---- gradients -------------------------------------------------------------------------------

double CentralDifference(Evaluator& eval, Trace trace, const LossOptions& options, int at, int k,
                         double h) {
  const double x = TraceEntry(trace, k);
  TraceEntry(trace, k) = x + h;
  const double plus = eval.Robustness(trace, options, at);
  TraceEntry(trace, k) = x - h;
  const double minus = eval.Robustness(trace, options, at);
  return (plus - minus) / (2 * h);
}

TEST(RobustnessProperty, ReverseGradientMatchesCentralDifferences) {
  // Smooth formulas (no d(.) under norm, no identical operands, sqrt(abs(x) + 0.25)) on
  // continuous traces. min/max, AGM's branch at 0 and its clamp, and cumulative's switch from
  // rho+ to rho- still have kinks; an entry whose central differences with steps h and h/2
  // disagree has one within a step and is skipped (counted; they must be rare).
  RandomFormulaOptions smooth;
  smooth.smooth = true;
  RandomFormulaGenerator gen(111, smooth);
  constexpr int kNumFormulas = 300;
  long long entries[5] = {}, skipped[5] = {}, nonzero[5] = {}, infinite[5] = {};
  long long finite[5] = {}, some_nonzero[5] = {};
  int failures = 0;
  for (int trial = 0; trial < kNumFormulas && failures < 10; ++trial) {
    FormulaPtr tree = gen.Formula();
    Evaluator eval(CompiledFormula::Compile(tree, TestSignature()));
    const Trace trace = gen.RandomTrace(gen.RandomLength(), /*continuous=*/true);
    const int at = gen.UniformInt(0, trace.length() - 1);
    for (int s = 0; s < 5 && failures < 10; ++s) {
      LossOptions options = With(kSigned[s]);
      options.robustness = RandomParameters(gen, /*for_gradients=*/true);
      Trace gradient = MakeZeroTrace(TestSignature(), 1);
      gradient.signals[0].setConstant(1e300);  // wrong shape, garbage: reshaped and overwritten
      const double rho = eval.Robustness(trace, options, at, &gradient);
      ASSERT_EQ(NumTraceEntries(gradient), NumTraceEntries(trace));
      if (!std::isfinite(rho)) {
        ++infinite[s];
        for (int k = 0; k < NumTraceEntries(trace); ++k) EXPECT_EQ(TraceEntry(gradient, k), 0);
        continue;
      }
      ++finite[s];
      bool any = false;
      for (int k = 0; k < NumTraceEntries(trace); ++k) any = any || TraceEntry(gradient, k) != 0;
      some_nonzero[s] += any;
      for (int k = 0; k < NumTraceEntries(trace) && failures < 10; ++k) {
        const double h = 1e-5;
        const double fd = CentralDifference(eval, trace, options, at, k, h);
        const double fd_half = CentralDifference(eval, trace, options, at, k, h / 2);
        if (!(std::abs(fd - fd_half) <= 1e-6 * std::max(1.0, std::abs(fd)))) {
          ++skipped[s];
          continue;
        }
        const double g = TraceEntry(gradient, k);
        ++entries[s];
        nonzero[s] += g != 0;
        if (!(std::abs(g - fd) <= 1e-5 * std::max(1.0, std::abs(fd)))) {
          ADD_FAILURE() << Name(kSigned[s]) << ": formula " << ToString(*tree) << " at " << at
                        << "\n"
                        << TraceToString(trace) << "d rho / d "
                        << TraceEntryName(TestSignature(), trace, k) << ": reverse " << g
                        << ", central difference " << fd << " (rho " << Num(rho) << ")";
          ++failures;
        }
      }
    }
  }
  for (int s = 0; s < 5; ++s) {
    Report("entries_checked_" + Name(kSigned[s]), entries[s]);
    Report("entries_skipped_kink_" + Name(kSigned[s]), skipped[s]);
    Report("nonzero_gradients_" + Name(kSigned[s]), nonzero[s]);
    Report("formulas_infinite_rho_" + Name(kSigned[s]), infinite[s]);
    Report("formulas_with_a_nonzero_gradient_" + Name(kSigned[s]), some_nonzero[s]);
    EXPECT_LT(skipped[s], (entries[s] + skipped[s]) / 50) << Name(kSigned[s]);  // < 2%
    // Not a vacuous comparison of zeros. A classical (and cumulative) gradient is one atom's
    // gradient, so most entries are 0; most formulas have some nonzero entry.
    EXPECT_GT(some_nonzero[s], finite[s] / 2) << Name(kSigned[s]);
    EXPECT_GT(nonzero[s], entries[s] / 20) << Name(kSigned[s]);
  }
}

// Entry k of a trace of any scalar, in the order of test_support::TraceEntry.
Jet& JetEntry(TraceT<Jet>& trace, int k) {
  for (auto& s : trace.signals) {
    if (k < s.size()) return s(k / s.cols(), k % s.cols());
    k -= static_cast<int>(s.size());
  }
  for (auto& c : trace.constants) {
    if (k < c.size()) return c(k);
    k -= static_cast<int>(c.size());
  }
  ADD_FAILURE() << "entry out of range";
  static Jet dummy;
  return dummy;
}

TEST(RobustnessProperty, JetDerivativesOfTheHingeAreMinusTheReverseGradient) {
  // With margin 1e6 (above every rho here) the hinge max(0, margin - rho) is active, so
  // SoftLoss<Jet> gives margin - rho and its derivative -d rho; LossAndGradient gives the same.
  RandomFormulaOptions smooth;
  smooth.smooth = true;
  RandomFormulaGenerator gen(112, smooth);
  long long entries[5] = {}, nonzero[5] = {};
  int failures = 0;
  for (int trial = 0; trial < 200 && failures < 10; ++trial) {
    FormulaPtr tree = gen.Formula();
    auto f = CompiledFormula::Compile(tree, TestSignature());
    Evaluator eval(f);
    const Trace trace = gen.RandomTrace(gen.RandomLength(), /*continuous=*/true);
    const int at = gen.UniformInt(0, trace.length() - 1);
    const TraceT<Jet> base = ConvertTrace<Jet>(trace);
    for (int s = 0; s < 5 && failures < 10; ++s) {
      LossOptions options = With(kSigned[s]);
      options.robustness = RandomParameters(gen, true);
      options.margin = 1e6;
      Trace gradient, loss_gradient;
      const double rho = eval.Robustness(trace, options, at, &gradient);
      if (!std::isfinite(rho)) continue;
      ASSERT_LT(rho, options.margin);
      const double loss = eval.LossAndGradient(trace, options, at, &loss_gradient);
      EXPECT_EQ(loss, options.margin - rho);
      for (int k = 0; k < NumTraceEntries(trace) && failures < 10; ++k) {
        TraceT<Jet> seeded = base;
        JetEntry(seeded, k).v[0] = 1;
        const Jet jet = SoftLoss<Jet>(*f, seeded, options, at);
        const double g = TraceEntry(gradient, k);
        ++entries[s];
        nonzero[s] += g != 0;
        const bool ok = std::abs(jet.a - loss) <= 1e-15 * options.margin &&
                        std::abs(jet.v[0] + g) <= 1e-9 * std::max(1.0, std::abs(g)) &&
                        TraceEntry(loss_gradient, k) == -g;
        if (!ok) {
          ADD_FAILURE() << Name(kSigned[s]) << ": formula " << ToString(*tree) << " at " << at
                        << "\n"
                        << TraceToString(trace) << "d / d "
                        << TraceEntryName(TestSignature(), trace, k) << ": Jet " << jet.v[0]
                        << ", -reverse " << -g << ", LossAndGradient "
                        << TraceEntry(loss_gradient, k) << " (hinge: Jet " << Num(jet.a)
                        << ", Evaluator " << Num(loss) << ")";
          ++failures;
        }
      }
    }
  }
  for (int s = 0; s < 5; ++s) {
    Report("jet_entries_checked_" + Name(kSigned[s]), entries[s]);
    Report("jet_nonzero_" + Name(kSigned[s]), nonzero[s]);
    EXPECT_GT(nonzero[s], entries[s] / 20) << Name(kSigned[s]);
  }
}

// ---- batches, the loss semantics, bad input ---------------------------------------------------

TEST(RobustnessProperty, BatchesEqualOneByOne) {
  RandomFormulaGenerator gen(113);
  long long checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    FormulaPtr tree = gen.Formula();
    auto f = CompiledFormula::Compile(tree, TestSignature());
    const int length = gen.RandomLength();
    std::vector<Trace> traces;
    for (int i = 0; i < 4; ++i) traces.push_back(gen.RandomTrace(length, gen.Chance(0.5)));
    const int at = gen.UniformInt(0, length - 1);
    for (Semantics semantics : kSigned) {
      LossOptions options = With(semantics);
      options.robustness = RandomParameters(gen, false);
      options.margin = gen.Chance(0.5) ? 0.0 : 0.5;
      const std::vector<Evaluation> batch = EvaluateBatch(f, traces, options, at);
      std::vector<Trace> gradients;
      const std::vector<double> losses = LossAndGradientBatch(f, traces, options, at, &gradients);
      ASSERT_EQ(batch.size(), traces.size());
      ASSERT_EQ(losses.size(), traces.size());
      ASSERT_EQ(gradients.size(), traces.size());
      for (size_t i = 0; i < traces.size(); ++i) {
        Evaluator one(f);  // a fresh evaluator: no state carried over
        const Evaluation e = one.Evaluate(traces[i], options, at);
        Trace gradient;
        const double loss = one.LossAndGradient(traces[i], options, at, &gradient);
        ++checked;
        EXPECT_TRUE(Same(batch[i].loss, e.loss) && Same(batch[i].exact_loss, e.exact_loss) &&
                    batch[i].satisfied == e.satisfied && Same(batch[i].robustness, e.robustness) &&
                    Same(batch[i].robustness_positive, e.robustness_positive) &&
                    Same(batch[i].robustness_negative, e.robustness_negative))
            << Name(semantics) << ": " << ToString(*tree);
        EXPECT_TRUE(Same(losses[i], loss) && Same(loss, e.loss)) << Name(semantics);
        for (int k = 0; k < NumTraceEntries(gradient); ++k) {
          ASSERT_TRUE(Same(TraceEntry(gradients[i], k), TraceEntry(gradient, k)))
              << Name(semantics) << ": " << ToString(*tree) << " entry " << k;
        }
      }
    }
  }
  Report("batch_items_checked", checked);
}

TEST(RobustnessProperty, TheLossSemanticsIsUnchangedByTheRobustnessOptions) {
  // semantics = kLoss (the default) with arbitrary robustness parameters gives bit for bit what
  // a fresh LossOptions with the same loss fields gives: Loss, LossAndGradient, Evaluate and
  // SoftLoss<double>.
  RandomFormulaGenerator gen(114);
  long long checked = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    FormulaPtr tree = gen.Formula();
    auto f = CompiledFormula::Compile(tree, TestSignature());
    Evaluator eval(f);
    const Trace trace = gen.RandomTrace(gen.RandomLength(), gen.Chance(0.5));
    const int at = gen.UniformInt(0, trace.length() - 1);
    LossOptions fresh;
    fresh.gamma = gen.Chance(0.3) ? 0.0 : gen.Uniform(0.001, 0.3);
    fresh.normalization = gen.Chance(0.5) ? SoftNormalization::kSum : SoftNormalization::kMean;
    fresh.margin = gen.Chance(0.5) ? 0.0 : 0.05;
    LossOptions explicit_loss = fresh;
    explicit_loss.semantics = Semantics::kLoss;
    explicit_loss.robustness = RandomParameters(gen, false);
    ASSERT_EQ(LossOptions{}.semantics, Semantics::kLoss);
    Trace g1, g2;
    const double l1 = eval.LossAndGradient(trace, fresh, at, &g1);
    const double l2 = eval.LossAndGradient(trace, explicit_loss, at, &g2);
    const Evaluation e1 = eval.Evaluate(trace, fresh, at);
    const Evaluation e2 = eval.Evaluate(trace, explicit_loss, at);
    ++checked;
    EXPECT_TRUE(Same(l1, l2) && Same(eval.Loss(trace, fresh, at), l1) &&
                Same(eval.Loss(trace, explicit_loss, at), l1) &&
                Same(SoftLoss<double>(*f, trace, explicit_loss, at), l1) &&
                Same(e1.loss, e2.loss) && Same(e1.exact_loss, e2.exact_loss) &&
                e1.satisfied == e2.satisfied && Same(e1.loss, l1))
        << ToString(*tree);
    for (int k = 0; k < NumTraceEntries(trace); ++k) {
      ASSERT_TRUE(Same(TraceEntry(g1, k), TraceEntry(g2, k))) << ToString(*tree);
    }
  }
  Report("loss_cases_checked", checked);
}

// The message of the InputError `call` throws ("" if none).
template <typename Call>
std::string InputErrorOf(Call call) {
  try {
    call();
  } catch (const base::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RobustnessProperty, BadParametersAndTheLossSemanticsAreRejectedWithTheirMessages) {
  auto with = [](auto edit) {
    RobustnessParameters p;
    edit(p);
    return p;
  };
  EXPECT_EQ(InputErrorOf([&] { with([](auto& p) { p.temperature = 0; }).Validate(); }),
            "RobustnessParameters.temperature: expected a finite number > 0, got 0");
  EXPECT_EQ(InputErrorOf([&] { with([](auto& p) { p.agm_scale = -1; }).Validate(); }),
            "RobustnessParameters.agm_scale: expected a finite number > 0, got -1");
  EXPECT_EQ(InputErrorOf([&] { with([](auto& p) { p.dgmsr_p = 0; }).Validate(); }),
            "RobustnessParameters.dgmsr_p: expected an integer in [1, 64], got 0");
  EXPECT_EQ(InputErrorOf([&] { with([](auto& p) { p.dgmsr_p = 65; }).Validate(); }),
            "RobustnessParameters.dgmsr_p: expected an integer in [1, 64], got 65");
  EXPECT_EQ(InputErrorOf([&] { with([](auto& p) { p.dgmsr_eps = NAN; }).Validate(); }),
            "RobustnessParameters.dgmsr_eps: expected a finite number > 0, got nan");
  EXPECT_EQ(InputErrorOf([&] { with([](auto& p) { p.dgmsr_weight = kInf; }).Validate(); }),
            "RobustnessParameters.dgmsr_weight: expected a finite number > 0, got inf");
  EXPECT_EQ(InputErrorOf([&] { with([](auto& p) { p.temperature = NAN; }).Validate(); }),
            "RobustnessParameters.temperature: expected a finite number > 0, got nan");
  EXPECT_EQ(InputErrorOf([] { RobustnessParameters{}.Validate(); }), "");

  Evaluator eval(CompiledFormula::Compile("G(q > 0)", ScalarSignature()));
  const Trace trace = ScalarTrace({0.5, 1});
  const std::string loss_message =
      "robustness: the semantics 'loss' has no signed robustness (choose classical, lse, agm, "
      "dgmsr or cumulative)";
  EXPECT_EQ(InputErrorOf([&] { eval.Robustness(trace, LossOptions{}, 0); }), loss_message);
  Trace gradient;
  EXPECT_EQ(InputErrorOf([&] { eval.Robustness(trace, LossOptions{}, 0, &gradient); }),
            loss_message);
  // The options are validated on every path that reads them (LossOptions::Validate calls
  // RobustnessParameters::Validate, even for the loss semantics).
  LossOptions bad = With(Semantics::kLse);
  bad.robustness.temperature = 0;
  const std::string temperature =
      "RobustnessParameters.temperature: expected a finite number > 0, got 0";
  EXPECT_EQ(InputErrorOf([&] { eval.Robustness(trace, bad, 0); }), temperature);
  EXPECT_EQ(InputErrorOf([&] { eval.Loss(trace, bad, 0); }), temperature);
  EXPECT_EQ(InputErrorOf([&] { eval.Evaluate(trace, bad, 0); }), temperature);
  EXPECT_EQ(InputErrorOf([&] { eval.LossAndGradient(trace, bad, 0, &gradient); }), temperature);
  bad.semantics = Semantics::kLoss;
  EXPECT_EQ(InputErrorOf([&] { eval.Loss(trace, bad, 0); }), temperature);
  // A negative margin is rejected for the hinge as for the loss.
  LossOptions negative_margin = With(Semantics::kClassical);
  negative_margin.margin = -1;
  EXPECT_EQ(InputErrorOf([&] { eval.Loss(trace, negative_margin, 0); }),
            "LossOptions.margin: expected a finite number >= 0, got -1");
  // An index outside the trace.
  EXPECT_EQ(InputErrorOf([&] { eval.Robustness(trace, With(Semantics::kAgm), 2); }),
            "evaluation index 2 is outside the trace (expected 0 <= index < 2)");
}

}  // namespace
}  // namespace ltldmp::learn::ltl
