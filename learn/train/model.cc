#include "learn/train/model.h"

namespace ltldmp::learn::train {
namespace {
nn::MlpShape Shape(const InputLayout& layout, const dmp::DmpOptions& options,
                   const std::vector<int>& hidden) {
  nn::MlpShape shape;
  shape.inputs = layout.size();
  shape.hidden = hidden;
  shape.outputs = options.basis * layout.dims();
  return shape;
}
}  // namespace

Model::Model(InputLayout layout, const dmp::DmpOptions& dmp_options,
             const std::vector<int>& hidden, std::mt19937_64& rng)
    : layout_(std::move(layout)),
      dmp_(dmp_options),
      network_(Shape(layout_, dmp_options, hidden), rng) {}

Eigen::MatrixXd Model::WeightsFromOutput(const Eigen::Ref<const Eigen::VectorXd>& output) const {
  return Eigen::Map<const Eigen::MatrixXd>(output.data(), dmp_.basis(), layout_.dims());
}

Eigen::MatrixXd Model::Weights(const Eigen::VectorXd& inputs) const {
  return WeightsFromOutput(network_.Forward(inputs).col(0));
}

Eigen::MatrixXd Model::Rollout(const Eigen::VectorXd& inputs) const {
  return Rollout(inputs, Weights(inputs));
}

Eigen::MatrixXd Model::Rollout(const Eigen::VectorXd& inputs,
                               const Eigen::MatrixXd& weights) const {
  const Eigen::VectorXd y0 = inputs.segment(layout_.start().offset, layout_.dims());
  const Eigen::VectorXd g = inputs.segment(layout_.goal().offset, layout_.dims());
  return dmp_.Rollout<double>(y0, g, weights);
}

}  // namespace ltldmp::learn::train
