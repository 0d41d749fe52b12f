#include "learn/train/motion_loss.h"

#include <stdexcept>

#include "base/check.h"
#include "base/input_error.h"

namespace ltldmp::learn::train {

MotionLoss::MotionLoss(const dmp::Dmp& dmp, const InputLayout& layout,
                       std::shared_ptr<const ltl::CompiledFormula> spec,
                       const ltl::LossOptions& options, ImitationLoss imitation)
    : dmp_(dmp), layout_(layout), options_(options), imitation_(imitation) {
  options_.Validate();
  if (spec) evaluator_ = std::make_unique<ltl::Evaluator>(std::move(spec));
}

Eigen::MatrixXd MotionLoss::Rollout(const Eigen::VectorXd& inputs,
                                    const Eigen::MatrixXd& weights) const {
  if (inputs.size() != layout_.size()) {
    throw base::InputError("MotionLoss: expected " + std::to_string(layout_.size()) +
                           " inputs, got " + std::to_string(inputs.size()));
  }
  const Eigen::VectorXd y0 = inputs.segment(layout_.start().offset, layout_.dims());
  const Eigen::VectorXd g = inputs.segment(layout_.goal().offset, layout_.dims());
  return dmp_.Rollout<double>(y0, g, weights);
}

MotionLossTerms MotionLoss::Evaluate(const Eigen::VectorXd& inputs, const Eigen::MatrixXd& weights,
                                     const Eigen::MatrixXd* demonstration,
                                     double imitation_weight, double constraint_weight,
                                     Eigen::MatrixXd* d_weights, Eigen::VectorXd* d_inputs) {
  const Eigen::MatrixXd rollout = Rollout(inputs, weights);
  const bool want_gradient = d_weights != nullptr || d_inputs != nullptr;
  MotionLossTerms terms;
  d_rollout_.setZero(rollout.rows(), rollout.cols());
  if (d_inputs != nullptr) d_inputs->setZero(layout_.size());
  if (demonstration != nullptr) {
    if (demonstration->rows() != rollout.rows() || demonstration->cols() != rollout.cols()) {
      throw base::InputError(
          "MotionLoss: the demonstration is " + std::to_string(demonstration->rows()) + " x " +
          std::to_string(demonstration->cols()) + ", the rollout " +
          std::to_string(rollout.rows()) + " x " + std::to_string(rollout.cols()));
    }
    terms.imitation = ImitationWithGradient(rollout, *demonstration, imitation_, &d_imitation_);
    d_rollout_ += imitation_weight * d_imitation_;
  }
  if (evaluator_) {
    layout_.Bind(rollout, inputs, &trace_);
    if (want_gradient && constraint_weight != 0) {
      terms.constraint = evaluator_->LossAndGradient(trace_, options_, 0, &trace_gradient_);
      d_rollout_ += constraint_weight * trace_gradient_.signals[0];
      if (d_inputs != nullptr) {
        Eigen::VectorXd d_constants = Eigen::VectorXd::Zero(layout_.size());
        layout_.AddConstantGradients(trace_gradient_, &d_constants);
        *d_inputs += constraint_weight * d_constants;
      }
    } else {
      terms.constraint = evaluator_->Loss(trace_, options_, 0);
    }
  }
  terms.total = imitation_weight * terms.imitation + constraint_weight * terms.constraint;
  if (want_gradient) {
    const Eigen::VectorXd y0 = inputs.segment(layout_.start().offset, layout_.dims());
    const Eigen::VectorXd g = inputs.segment(layout_.goal().offset, layout_.dims());
    Eigen::MatrixXd w_gradient;
    Eigen::VectorXd y0_gradient, g_gradient;
    dmp_.RolloutAdjoint(y0, g, weights, d_rollout_, &w_gradient,
                        d_inputs ? &y0_gradient : nullptr, d_inputs ? &g_gradient : nullptr);
    if (d_weights != nullptr) *d_weights = std::move(w_gradient);
    if (d_inputs != nullptr) {
      d_inputs->segment(layout_.start().offset, layout_.dims()) += y0_gradient;
      d_inputs->segment(layout_.goal().offset, layout_.dims()) += g_gradient;
    }
  }
  return terms;
}

ltl::Evaluation MotionLoss::Check(const Eigen::VectorXd& inputs, const Eigen::MatrixXd& rollout) {
  LTLDMP_DEMAND(evaluator_ != nullptr);  // Check needs a specification
  layout_.Bind(rollout, inputs, &trace_);
  return evaluator_->Evaluate(trace_, options_, 0);
}

}  // namespace ltldmp::learn::train
