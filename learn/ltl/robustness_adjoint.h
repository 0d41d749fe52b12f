#pragma once
// Reverse-mode gradient of a signed robustness (internal to learn/ltl): given the values of a
// forward pass (robustness_impl.h), propagates d rho / d value from the root down the negation
// normal form, recomputing each combination's partials from the stored child values, then
// through the terms to every sample of every signal and every constant. Use
// Evaluator::Robustness or Evaluator::LossAndGradient.

#include <vector>

#include "learn/ltl/robustness_impl.h"

namespace ltldmp::learn::ltl::internal {

struct RobustnessAdjoint {
  std::vector<std::vector<double>> nodes;  // d rho / d node value, per nnf node and sample
  std::vector<Values<double>> terms;       // d rho / d term value
  std::vector<double> args, partials, outer_partials, slopes;
  std::vector<double> inner_values;
};

// Adds seed * d rho / d trace to `gradient` (shaped like the trace), rho being the root's
// value at `at` in `forward`.
void RobustnessBackward(const Program& program, const SemanticsSpec& spec,
                        const RobustnessState<double>& forward, int at, double seed,
                        RobustnessAdjoint* state, Trace* gradient);

}  // namespace ltldmp::learn::ltl::internal
