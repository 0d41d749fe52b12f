#pragma once
// Test support for learn/ltl: a seeded generator of random parse trees (every formula and
// term operator of docs/ltl.md) over a fixed test signature, and of random traces
// for it, plus small helpers the property tests share (term dimensions, trace conversion).
//
// The test signature: signals p (2-D) and q (scalar); constants o (2-D) and c (scalar).
// Traces on the "grid" take values that are multiples of 0.25 in [-1, 1], so that ties,
// equalities and `!=` violations happen often; "continuous" traces are uniform in [-1, 1]
// (for gradient checks away from ties).

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "learn/ltl/ast.h"
#include "learn/ltl/compile.h"

namespace ltldmp::learn::ltl::test_support {

struct RandomFormulaOptions {
  // Deepest nesting of formula nodes (a lone comparison has depth 1).
  int max_depth = 4;
  // Deepest nesting of term operators inside a comparison (a name or number has depth 0).
  int max_term_depth = 2;
  // For gradient checks: no construct whose derivative is undefined at a point the trace can
  // hit exactly (no d(.) under norm/dist/sqrt, no identical operands of `-`, dist or of a
  // comparison, no zero literals, sqrt(abs(x) + 0.25) instead of sqrt(abs(x))).
  bool smooth = false;
  // For round trips: number literals are sometimes arbitrary doubles (17 significant digits,
  // tiny and huge magnitudes) and not only grid values.
  bool exotic_numbers = false;
  // For the independent Boolean oracle: every comparison is between a "simple scalar term"
  // (q, d(q), -x, abs(x), x + k) and a grid number, in either order.
  bool scalar_atoms_only = false;
  // Probability that an inner formula node is a leaf before max_depth is reached.
  double leaf_probability = 0.3;
};

// p: signal 2-D, q: signal 1-D, o: constant 2-D, c: constant 1-D (in this order).
Signature TestSignature();

// Dimension of `term` over TestSignature() (1 for scalars). Aborts on unknown names.
int TermDim(const Term& term);

class RandomFormulaGenerator {
 public:
  explicit RandomFormulaGenerator(std::uint64_t seed, RandomFormulaOptions options = {});

  // A random formula of depth <= options.max_depth that compiles against TestSignature().
  FormulaPtr Formula();
  // A random term of dimension `dim` (1 or 2) and term depth <= `depth`.
  TermPtr Term(int dim, int depth);

  // A random trace for TestSignature() with `length` samples: grid values (multiples of 0.25
  // in [-1, 1]) or, if `continuous`, uniform values in [-1, 1].
  Trace RandomTrace(int length, bool continuous);
  // A random trace length in [1, 12].
  int RandomLength();

  int UniformInt(int lo, int hi);  // inclusive
  double Uniform(double lo, double hi);
  bool Chance(double probability);
  std::mt19937_64& rng() { return rng_; }

 private:
  FormulaPtr FormulaAt(int depth_left);
  FormulaPtr Atom();
  FormulaPtr SimpleScalarAtom();
  TermPtr SimpleScalarTerm(int depth);
  TermPtr Leaf(int dim);
  TermPtr SafeDenominator(int dim, int depth);
  TermPtr TermImpl(int dim, int depth, bool under_nonsmooth, bool allow_pow);
  TermPtr OtherThan(const TermPtr& avoid, int dim, int depth, bool under_nonsmooth);
  double GridValue();      // a multiple of 0.25 in [-1, 1]
  double LiteralNumber();  // a non-negative literal
  Window RandomWindow();

  RandomFormulaOptions options_;
  std::mt19937_64 rng_;
};

// The trace `trace` converted to another scalar (e.g. ceres::Jet), with derivative part zero.
template <typename Scalar>
TraceT<Scalar> ConvertTrace(const Trace& trace) {
  TraceT<Scalar> out;
  for (const auto& s : trace.signals) out.signals.push_back(s.template cast<Scalar>());
  for (const auto& c : trace.constants) out.constants.push_back(c.template cast<Scalar>());
  return out;
}

// Number of scalar entries (every sample of every signal, every constant component).
int NumTraceEntries(const Trace& trace);
// Entry `k` of `trace` in the order: signals (row-major per signal), then constants.
double& TraceEntry(Trace& trace, int k);
double TraceEntry(const Trace& trace, int k);
// Human-readable description of entry `k` ("q[3][0]": signal q, sample 3, component 0;
// "o[1]": constant o, component 1) for failure messages.
std::string TraceEntryName(const Signature& signature, const Trace& trace, int k);
// A readable dump of a trace for failure messages.
std::string TraceToString(const Trace& trace);

}  // namespace ltldmp::learn::ltl::test_support
