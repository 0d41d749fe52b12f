#pragma once
// The soft loss templated on the scalar, for automatic differentiation with ceres::Jet
// (Ceres' AutoDiffFirstOrderFunction, AutoDiffCostFunction). Same definition, same numbers
// (to rounding) as Evaluator::Loss; allocates its buffers on each call. The double version is
// instantiated in forward.cc; include soft_loss_impl.h to instantiate it for other scalars.

#include "learn/ltl/compile.h"
#include "learn/ltl/evaluate.h"

namespace ltldmp::learn::ltl {

// Soft loss of `formula` on `trace` at sample `at`. Trace values are not checked here
// (callers differentiate through it in inner loops): shapes must fit the signature.
template <typename Scalar>
Scalar SoftLoss(const CompiledFormula& formula, const TraceT<Scalar>& trace,
                const LossOptions& options, int at = 0);

}  // namespace ltldmp::learn::ltl
