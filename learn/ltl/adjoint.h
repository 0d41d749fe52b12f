#pragma once
// Reverse-mode gradient of the soft loss (internal to learn/ltl): given the values of a
// forward pass, propagates d loss / d value from the root down the negation normal form,
// then through the terms to every sample of every signal and every constant. Soft max/min
// weights are recomputed from the stored results, exp((x - result) / gamma) <= 1, so the pass
// is as stable as the forward one. Use Evaluator::LossAndGradient.

#include <vector>

#include "learn/ltl/forward_impl.h"

namespace ltldmp::learn::ltl::internal {

struct AdjointState {
  std::vector<std::vector<double>> nodes;  // d loss / d node value, per nnf node and sample
  std::vector<Values<double>> terms;       // d loss / d term value
  std::vector<double> weights, buffer_a, buffer_b, buffer_c, buffer_d;
};

// Adds d loss / d trace to `gradient`, which must be shaped like the trace (zero it first).
void Backward(const Program& program, const LossOptions& options,
              const ForwardState<double>& forward, int at, AdjointState* state,
              Trace* gradient);

// Adds d out / d trace to `gradient` given d out / d term value in `bars` (consumed: the
// arguments' entries accumulate their users'), for the term values `values` of a forward pass.
void TermsBackward(const Program& program, const std::vector<Values<double>>& values, int length,
                   std::vector<Values<double>>* bars, Trace* gradient);

}  // namespace ltldmp::learn::ltl::internal
