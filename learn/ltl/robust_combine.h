#pragma once
// The n-ary combinations of the signed robustness semantics (internal to learn/ltl): the
// conjunction, the disjunction and the temporal disjunction (F and Until's outer choice, which
// cumulative robustness sums) of each semantics, its true/false values and the map an atom's
// robustness goes through. Templated on the scalar so that ceres::Jet differentiates through
// them; `partials`, when not null (double only), receives d result / d x_i. docs/ltl.md,
// "Robustness semantics", has the equations.
//
// Conventions shared by every semantics: a combination of one argument is that argument; an
// empty conjunction is true and an empty disjunction false. Where true and false are +inf and
// -inf (classical, lse, dgmsr, cumulative), +inf is the identity of a conjunction (dropped) and
// -inf its absorbing value, and the mirror image for a disjunction; their partials are 0.

#include <algorithm>
#include <cmath>
#include <limits>

#include "learn/ltl/semantics.h"

namespace ltldmp::learn::ltl::internal {

// Cumulative robustness is two evaluations of the same tree: its positive part rho+ and its
// negative part rho-. Every other semantics has one part, kValue.
enum class Part { kValue, kPositive, kNegative };

struct SemanticsSpec {
  Semantics semantics = Semantics::kClassical;
  Part part = Part::kValue;
  RobustnessParameters parameters;
};

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();
inline constexpr double kSmallest = std::numeric_limits<double>::denorm_min();

// The real part of a scalar (the value of a ceres::Jet), for partials and tests of finiteness.
inline double Real(double x) { return x; }
template <typename Jet>
double Real(const Jet& x) {
  return x.a;
}

inline double TrueValue(const SemanticsSpec& spec) {
  if (spec.semantics == Semantics::kAgm) return 1.0;
  if (spec.part == Part::kNegative) return 0.0;
  return kInfinity;
}
inline double FalseValue(const SemanticsSpec& spec) {
  if (spec.semantics == Semantics::kAgm) return -1.0;
  if (spec.part == Part::kPositive) return 0.0;
  return -kInfinity;
}

// The value an atom's robustness r (trace units) enters the tree with, and d map / d r.
template <typename S>
S AtomMap(const SemanticsSpec& spec, const S& r, double* slope) {
  double d = 1.0;
  S out = r;
  if (spec.semantics == Semantics::kAgm) {
    const double scale = spec.parameters.agm_scale;
    out = r / scale;
    d = 1.0 / scale;
    if (out > S(1.0) || out < S(-1.0)) {
      out = S(out > S(1.0) ? 1.0 : -1.0);
      d = 0.0;
    }
  } else if (spec.part == Part::kPositive ? !(r > S(0.0))
                                          : spec.part == Part::kNegative && r > S(0.0)) {
    out = S(0.0);
    d = 0.0;
  }
  if (slope != nullptr) *slope = d;
  return out;
}

// Index of the first smallest (sign +1) or largest (sign -1) of x[0..n).
template <typename S>
int ExtremeIndex(const S* x, int n, int sign) {
  int best = 0;
  for (int i = 1; i < n; ++i) {
    if (sign > 0 ? x[i] < x[best] : x[i] > x[best]) best = i;
  }
  return best;
}

// Log-sum-exp soft minimum tau * -ln(sum exp(-x_i / tau)), shifted by the minimum.
template <typename S>
S LseMin(const S* x, int n, double tau, double* partials) {
  using std::exp;
  using std::log;
  const int best = ExtremeIndex(x, n, +1);
  const S m = x[best];
  if (m == S(-kInfinity) || m == S(kInfinity)) {
    if (partials != nullptr) std::fill(partials, partials + n, 0.0);
    return m;
  }
  S sum(0.0);
  for (int i = 0; i < n; ++i) {
    if (x[i] == S(kInfinity)) continue;  // the identity: exp(-inf) = 0, but not via inf - m
    sum += exp(-(x[i] - m) / tau);
  }
  const S result = m - tau * log(sum);
  if (partials != nullptr) {
    for (int i = 0; i < n; ++i) {
      partials[i] = x[i] == S(kInfinity) ? 0.0 : std::exp(-(Real(x[i]) - Real(result)) / tau);
    }
  }
  return result;
}

// AGM conjunction of values in [-1, 1] (Mehdipour et al. 2019, eq. 8): the mean of the
// negative parts if some argument is <= 0, else the geometric mean of (1 + x_i), minus 1
// (with log1p and expm1, so that tiny positive arguments give a tiny positive value, not 0).
template <typename S>
S AgmConjunction(const S* x, int n, double* partials) {
  using std::expm1;
  using std::log1p;
  bool some_nonpositive = false;
  for (int i = 0; i < n; ++i) some_nonpositive = some_nonpositive || !(x[i] > S(0.0));
  if (some_nonpositive) {
    S sum(0.0);
    for (int i = 0; i < n; ++i) {
      if (!(x[i] > S(0.0))) sum += x[i];
    }
    if (partials != nullptr) {
      for (int i = 0; i < n; ++i) partials[i] = !(x[i] > S(0.0)) ? 1.0 / n : 0.0;
    }
    return sum / double(n);
  }
  S log_sum(0.0);
  for (int i = 0; i < n; ++i) log_sum += log1p(x[i]);
  const S result = expm1(log_sum / double(n));
  if (partials != nullptr) {
    for (int i = 0; i < n; ++i) partials[i] = (Real(result) + 1.0) / (n * (1.0 + Real(x[i])));
  }
  return result;
}

// x^k for an integer k >= 1 by repeated squaring (exact for the small k of D-GMSR's 2p).
template <typename S>
S IntegerPower(S x, int k) {
  S result(1.0);
  while (k > 0) {
    if (k & 1) result *= x;
    k >>= 1;
    if (k > 0) x *= x;
  }
  return result;
}

// D-GMSR conjunction (Uzun et al. 2024, eq. 11-12) with equal weights w over the n' finite
// arguments (+inf dropped): with some x_i <= 0, sqrt(eps) - M_p^(1/2), where
// M_p = (eps^p + (1/n') sum_{x_i < 0} |x_i|^(2p))^(1/p); else M_0^(1/2) - sqrt(eps), where
// M_0 = (eps^(n' w) + prod x_i^(2w))^(1/(n' w)). Both means are taken in log space relative to
// eps, so products of hundreds of factors neither underflow nor overflow, and the differences
// with sqrt(eps) are sqrt(eps) expm1(.) of a log1p(.): no cancellation, so arguments far below
// sqrt(eps) still give a value of the right sign. D-GMSR shrinks such values fast (roughly
// x^(2w n') / eps^(...) per level), so nested operators can take them below the smallest double;
// there the value is rounded away from zero to +-kSmallest (an error below 5e-324) so that
// its sign, which soundness rests on, survives.
template <typename S>
S DgmsrConjunction(const S* x, int n, const RobustnessParameters& parameters, double* partials) {
  using std::exp;
  using std::expm1;
  using std::log;
  using std::log1p;
  const double eps = parameters.dgmsr_eps;
  const int p = parameters.dgmsr_p;
  const double w = parameters.dgmsr_weight;
  if (partials != nullptr) std::fill(partials, partials + n, 0.0);
  int finite = 0;
  bool some_nonpositive = false;
  for (int i = 0; i < n; ++i) {
    if (x[i] == S(-kInfinity)) return S(-kInfinity);
    if (x[i] == S(kInfinity)) continue;
    ++finite;
    some_nonpositive = some_nonpositive || !(x[i] > S(0.0));
  }
  if (finite == 0) return S(kInfinity);
  if (finite == 1) {
    // With +inf dropped one argument is left, and a combination of one argument is that
    // argument (the D-GMSR formula of one value x is not x: about x -/+ sqrt(eps)).
    for (int i = 0; i < n; ++i) {
      if (x[i] == S(kInfinity)) continue;
      if (partials != nullptr) partials[i] = 1.0;
      return x[i];
    }
  }
  const double log_n = std::log(static_cast<double>(finite));
  const double log_eps = std::log(eps);
  const double root_eps = std::sqrt(eps);
  if (some_nonpositive) {
    // e = p ln(M_p / eps) = ln(1 + exp(D)) with D = ln((1/n') sum_{x_i < 0} |x_i|^(2p) / eps^p),
    // taken from m = max |x_i| and the ratios |x_i| / m <= 1 (integer powers: one log per call,
    // not one per argument); the result is -sqrt(eps) expm1(e / (2p)).
    S m(0.0);
    for (int i = 0; i < n; ++i) {
      if (x[i] < S(0.0) && -x[i] > m) m = -x[i];
    }
    const bool some_negative = m > S(0.0);
    S e(0.0);
    if (some_negative) {
      S ratios(0.0);
      for (int i = 0; i < n; ++i) {
        if (x[i] < S(0.0)) ratios += IntegerPower(S(-x[i] / m), 2 * p);
      }
      const S big_d = 2.0 * p * log(m) + log(ratios) - log_n - p * log_eps;
      e = big_d > S(0.0) ? S(big_d + log1p(exp(-big_d))) : S(log1p(exp(big_d)));
    }
    const S log_mp = log_eps + e / double(p);
    if (partials != nullptr) {
      // d/dx_i = M_p^(1/2 - p) |x_i|^(2p - 1) / n' = (|x_i| / M_p^(1/2))^(2p - 1) / n'
      const double root_mp = std::exp(0.5 * Real(log_mp));
      for (int i = 0; i < n; ++i) {
        if (x[i] < S(0.0)) partials[i] = IntegerPower(-Real(x[i]) / root_mp, 2 * p - 1) / finite;
      }
    }
    const S result = -root_eps * expm1(e / (2.0 * p));
    // Some x_i < 0: the value is < 0 even where it underflows (see above).
    return some_negative && !(result < S(0.0)) ? S(-kSmallest) : result;
  }
  // e = W ln(M_0 / eps) = ln(1 + exp(d)), d = 2w sum ln x_i - W ln eps, W = n' w; the result
  // is sqrt(eps) expm1(e / (2W)).
  const double total_weight = finite * w;
  S log_product(0.0);
  for (int i = 0; i < n; ++i) {
    if (x[i] != S(kInfinity)) log_product += 2.0 * w * log(x[i]);
  }
  const S d = log_product - total_weight * log_eps;
  const S e = d > S(0.0) ? S(d + log1p(exp(-d))) : S(log1p(exp(d)));
  const S log_sum = total_weight * log_eps + e;  // ln(eps^W + prod x_i^(2w))
  const S log_m0 = log_sum / total_weight;
  if (partials != nullptr) {
    // d/dx_i = M_0^(1/2) * exp(2w sum ln x - W ln M_0) / (n' x_i)
    const double common = std::exp(0.5 * Real(log_m0) + Real(log_product) - Real(log_sum));
    for (int i = 0; i < n; ++i) {
      if (x[i] != S(kInfinity)) partials[i] = common / (finite * Real(x[i]));
    }
  }
  const S result = root_eps * expm1(e / (2.0 * total_weight));
  // Every x_i > 0: the value is > 0 even where it underflows (see above).
  return result > S(0.0) ? result : S(kSmallest);
}

// The conjunction (sign +1) or disjunction (sign -1) of x[0..n) under `spec`. The disjunction
// is the dual -conjunction(-x), computed by negating in place and back (x is scratch).
template <typename S>
S Combine(const SemanticsSpec& spec, S* x, int n, int sign, double* partials) {
  if (n == 0) return S(sign > 0 ? TrueValue(spec) : FalseValue(spec));
  if (n == 1) {
    if (partials != nullptr) partials[0] = 1.0;
    return x[0];
  }
  switch (spec.semantics) {
    case Semantics::kClassical:
    case Semantics::kCumulative:
    case Semantics::kLoss: {
      const int best = ExtremeIndex(x, n, sign);
      if (partials != nullptr) {
        std::fill(partials, partials + n, 0.0);
        partials[best] = 1.0;
      }
      return x[best];
    }
    default:
      break;
  }
  if (sign < 0) {
    for (int i = 0; i < n; ++i) x[i] = -x[i];
  }
  S result(0.0);
  switch (spec.semantics) {
    case Semantics::kLse:
      result = LseMin(x, n, spec.parameters.temperature, partials);
      break;
    case Semantics::kAgm:
      result = AgmConjunction(x, n, partials);
      break;
    default:
      result = DgmsrConjunction(x, n, spec.parameters, partials);
      break;
  }
  if (sign < 0) {
    for (int i = 0; i < n; ++i) x[i] = -x[i];
    result = -result;
  }
  return result;
}

// F's and Until's choice over time: cumulative robustness sums it (an empty sum is false),
// every other semantics takes the disjunction.
template <typename S>
S TemporalDisjunction(const SemanticsSpec& spec, S* x, int n, double* partials) {
  if (spec.semantics != Semantics::kCumulative || n == 0) return Combine(spec, x, n, -1, partials);
  S sum(0.0);
  for (int i = 0; i < n; ++i) sum += x[i];
  if (partials != nullptr) {
    for (int i = 0; i < n; ++i) partials[i] = std::isfinite(Real(sum)) ? 1.0 : 0.0;
  }
  return sum;
}

}  // namespace ltldmp::learn::ltl::internal
