#pragma once
// Soft maximum and minimum (log-sum-exp with temperature gamma), written once for both
// directions: `sign` +1 is the maximum, -1 the minimum (min(x) = -max(-x)). Templated on the
// scalar so that ceres::Jet differentiates through them; always shifted by the extremum
// before exp, so values of 1e3 with gamma 5e-3 stay finite. Internal to learn/ltl.

#include <cmath>

#include "learn/ltl/evaluate.h"

namespace ltldmp::learn::ltl::internal {

// The larger (sign +1) or smaller (sign -1) of a and b.
template <typename S>
inline const S& Extreme(const S& a, const S& b, int sign) {
  return (sign > 0 ? (b > a) : (b < a)) ? b : a;
}

// Unnormalised soft extremum of two values: sign * gamma * ln(exp(sign a / g) + exp(sign b / g)).
// gamma == 0 gives the exact extremum.
template <typename S>
inline S SoftPair(const S& a, const S& b, double gamma, int sign) {
  using std::abs;
  using std::exp;
  using std::log1p;
  const S& m = Extreme(a, b, sign);
  if (gamma == 0) return m;
  return m + double(sign) * gamma * log1p(exp(-abs(a - b) / gamma));
}

// Offset that turns the `sum` soft extremum of n values into the `mean` one.
inline double MeanShift(double gamma, int n, SoftNormalization normalization, int sign) {
  if (normalization == SoftNormalization::kSum || gamma == 0 || n <= 1) return 0;
  return -sign * gamma * std::log(static_cast<double>(n));
}

// Soft extremum of x[0], ..., x[n-1], normalised. An empty set gives
// `empty` (0 for a maximum, false_loss for a minimum).
template <typename S>
S SoftExtremum(const S* x, int n, double gamma, SoftNormalization normalization,
               int sign, double empty) {
  using std::exp;
  using std::log;
  if (n == 0) return S(empty);
  S m = x[0];
  for (int i = 1; i < n; ++i) m = Extreme(m, x[i], sign);
  if (gamma == 0 || n == 1) return m;
  S sum(0.0);
  for (int i = 0; i < n; ++i) sum += exp(double(sign) * (x[i] - m) / gamma);
  return m + double(sign) * gamma * log(sum) + MeanShift(gamma, n, normalization, sign);
}

}  // namespace ltldmp::learn::ltl::internal
