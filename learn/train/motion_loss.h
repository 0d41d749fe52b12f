#pragma once
// The loss of one scene's motion as a function of its DMP weights and its inputs: the rollout
// from the input's start to its goal, the imitation loss against a demonstration and the
// temporal-logic loss of the specification with the scene's inputs bound as constants
// (paper eq. 10: imitation + eta * constraint). Gradients come back for the weights (to train
// the network) and for the inputs (for the adversary), through the rollout's start and goal
// and through the constants. Holds an ltl::Evaluator: one MotionLoss per thread.

#include <memory>

#include <Eigen/Core>

#include "learn/dmp/dmp.h"
#include "learn/ltl/evaluate.h"
#include "learn/train/imitation.h"
#include "learn/train/input_layout.h"

namespace ltldmp::learn::train {

struct MotionLossTerms {
  double imitation = 0;   // unweighted imitation loss (0 without a demonstration)
  double constraint = 0;  // unweighted soft constraint loss (0 without a specification)
  double total = 0;       // imitation_weight * imitation + constraint_weight * constraint
};

class MotionLoss {
 public:
  // `dmp` and `layout` must outlive this object. `spec` may be null (no constraint); it must
  // have been compiled against layout.MakeSignature().
  MotionLoss(const dmp::Dmp& dmp, const InputLayout& layout,
             std::shared_ptr<const ltl::CompiledFormula> spec, const ltl::LossOptions& options,
             ImitationLoss imitation);

  // The rollout (T x D) of `weights` (N x D) from the start to the goal in `inputs`.
  Eigen::MatrixXd Rollout(const Eigen::VectorXd& inputs, const Eigen::MatrixXd& weights) const;

  // Losses and, where the pointers are not null, d total / d weights and d total / d inputs
  // (overwritten). `demonstration` may be null (then the imitation term is 0).
  MotionLossTerms Evaluate(const Eigen::VectorXd& inputs, const Eigen::MatrixXd& weights,
                           const Eigen::MatrixXd* demonstration, double imitation_weight,
                           double constraint_weight, Eigen::MatrixXd* d_weights,
                           Eigen::VectorXd* d_inputs);

  // Soft loss, exact loss and verdict of the specification on a rollout. Requires a spec
  // (without one it is a programmer error: LTLDMP_DEMAND aborts).
  ltl::Evaluation Check(const Eigen::VectorXd& inputs, const Eigen::MatrixXd& rollout);

  bool has_spec() const { return evaluator_ != nullptr; }
  const ltl::LossOptions& options() const { return options_; }
  ImitationLoss imitation() const { return imitation_; }

 private:
  const dmp::Dmp& dmp_;
  const InputLayout& layout_;
  ltl::LossOptions options_;
  ImitationLoss imitation_;
  std::unique_ptr<ltl::Evaluator> evaluator_;
  ltl::Trace trace_, trace_gradient_;
  Eigen::MatrixXd d_rollout_, d_imitation_;
};

}  // namespace ltldmp::learn::train
