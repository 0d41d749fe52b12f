#pragma once
// Template implementation of SoftLoss (forward.h): the paper's loss, or, when the options name a
// signed semantics, the hinge of the margin minus the robustness. Include this to instantiate
// SoftLoss for a scalar such as ceres::Jet.

#include "learn/ltl/forward.h"
#include "learn/ltl/forward_impl.h"
#include "learn/ltl/robustness_impl.h"

namespace ltldmp::learn::ltl {

template <typename Scalar>
Scalar SoftLoss(const CompiledFormula& formula, const TraceT<Scalar>& trace,
                const LossOptions& options, int at) {
  if (options.semantics != Semantics::kLoss) {
    return internal::RobustnessLoss(formula.program(), trace, options, at);
  }
  internal::ForwardState<Scalar> state;
  return internal::ForwardLoss(formula.program(), trace, options, options.gamma, options.margin, at,
                               &state);
}

}  // namespace ltldmp::learn::ltl
