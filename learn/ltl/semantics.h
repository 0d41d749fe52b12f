#pragma once
// Which quantitative semantics turns a trace into a number: the paper's loss (non-negative,
// zero exactly when the formula holds) or one of five signed robustness semantics (positive
// when it holds, by how much, in the trace's own units). docs/ltl.md, "Robustness semantics",
// gives the equations, the citations and the finite-trace conventions of each.

#include "base/name_table.h"

namespace ltldmp::learn::ltl {

enum class Semantics {
  kLoss,        // the paper's loss (evaluate.h); the default
  kClassical,   // space robustness: min/max (Donze & Maler 2010; Fainekos & Pappas 2009)
  kLse,         // log-sum-exp soft min/max with a temperature (Pant et al. 2017; STLCG)
  kAgm,         // arithmetic-geometric mean robustness (Mehdipour, Vasile & Belta 2019)
  kDgmsr,       // discrete-time generalised mean smooth robustness (Uzun et al. 2024)
  kCumulative,  // (rho+, rho-) with summing F (Haghighi, Mehdipour, Bartocci & Belta 2019)
};
// The names of Semantics in files, on the command line and in Python.
inline constexpr base::Named<Semantics> kSemanticsNames[] = {
    {"loss", Semantics::kLoss},   {"classical", Semantics::kClassical},
    {"lse", Semantics::kLse},     {"agm", Semantics::kAgm},
    {"dgmsr", Semantics::kDgmsr}, {"cumulative", Semantics::kCumulative}};

// The parameters of the signed semantics (each is read by one semantics only).
struct RobustnessParameters {
  // lse: temperature tau of tau * ln(sum exp(x / tau)); the error at an n-ary node is at
  // most tau * ln(n).
  double temperature = 0.005;
  // agm: an atom's robustness r (trace units) enters as clamp(r / agm_scale, -1, 1), the
  // normalisation to [-1, 1] that AGM assumes. Choose it at least as large as the atoms' range
  // over the traces of interest, or the clamp flattens their gradient.
  double agm_scale = 1.0;
  // dgmsr: eps > 0, integer p >= 1 and the weight w > 0 of every argument.
  double dgmsr_eps = 1e-8;
  int dgmsr_p = 2;
  double dgmsr_weight = 1.0;
  // Throws base::InputError naming the field (temperature, agm_scale, dgmsr_eps, dgmsr_weight
  // finite and > 0; dgmsr_p in [1, 64]).
  void Validate() const;
};

// True for the semantics whose sign agrees with the Boolean verdict wherever no atom is zero.
inline bool IsSound(Semantics semantics) {
  return semantics == Semantics::kClassical || semantics == Semantics::kAgm ||
         semantics == Semantics::kDgmsr || semantics == Semantics::kCumulative;
}

}  // namespace ltldmp::learn::ltl
