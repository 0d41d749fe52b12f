// The refinement objective of the signed semantics, instantiated apart from refine.cc (see
// refine_objective.h).

#include "learn/train/refine_objective.h"

namespace ltldmp::learn::train::internal {

ceres::FirstOrderFunction* NewSignedRefineObjective(const dmp::Dmp& dmp, const InputLayout& layout,
                                                    const ltl::CompiledFormula& formula,
                                                    const Eigen::VectorXd& inputs,
                                                    const Eigen::MatrixXd& demonstration,
                                                    const RefineOptions& options, double eta) {
  return new RefineObjective<true>(dmp, layout, formula, inputs, demonstration, options, eta);
}

}  // namespace ltldmp::learn::train::internal
