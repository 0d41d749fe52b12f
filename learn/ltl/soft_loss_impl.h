#pragma once
// Template implementation of SoftLoss (forward.h): the paper's loss, or, when the options name a
// signed semantics, the hinge of the margin minus the robustness. Include this to instantiate
// SoftLoss for a scalar such as ceres::Jet.

#include "learn/ltl/forward.h"
#include "learn/ltl/forward_impl.h"
#include "learn/ltl/robustness_impl.h"

namespace ltldmp::learn::ltl {
namespace internal {

// The loss semantics' soft loss alone. Code whose loss numbers must not move calls this one
// (learn/train/refine.cc): with the robustness pass instantiated beside it in the same file,
// the compiler lays the loss pass out differently (inlining, FMA contraction) and the refined
// weights change in their last bits.
template <typename Scalar>
Scalar PaperSoftLoss(const CompiledFormula& formula, const TraceT<Scalar>& trace,
                     const LossOptions& options, int at) {
  ForwardState<Scalar> state;
  return ForwardLoss(formula.program(), trace, options, options.gamma, options.margin, at, &state);
}

}  // namespace internal

template <typename Scalar>
Scalar SoftLoss(const CompiledFormula& formula, const TraceT<Scalar>& trace,
                const LossOptions& options, int at) {
  if (options.semantics != Semantics::kLoss) {
    return internal::RobustnessLoss(formula.program(), trace, options, at);
  }
  return internal::PaperSoftLoss(formula, trace, options, at);
}

}  // namespace ltldmp::learn::ltl
