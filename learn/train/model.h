#pragma once
// The learned model of the paper (Fig. 2): a network from a scene's inputs to the weights of
// a DMP, whose rollout from the input's start to its goal is the motion.

#include <random>
#include <vector>

#include <Eigen/Core>

#include "learn/dmp/dmp.h"
#include "learn/nn/mlp.h"
#include "learn/train/input_layout.h"

namespace ltldmp::learn::train {

class Model {
 public:
  // A freshly initialised network inputs -> hidden... -> N * D (PyTorch's default init).
  Model(InputLayout layout, const dmp::DmpOptions& dmp_options, const std::vector<int>& hidden,
        std::mt19937_64& rng);

  const InputLayout& layout() const { return layout_; }
  const dmp::Dmp& dmp() const { return dmp_; }
  const nn::Mlp& network() const { return network_; }
  nn::Mlp& mutable_network() { return network_; }

  // The network's output for one example as DMP weights: output i + N d is weight (i, d).
  Eigen::MatrixXd WeightsFromOutput(const Eigen::Ref<const Eigen::VectorXd>& output) const;
  // Weights (N x D) and rollout (T x D) for one scene's inputs.
  Eigen::MatrixXd Weights(const Eigen::VectorXd& inputs) const;
  Eigen::MatrixXd Rollout(const Eigen::VectorXd& inputs) const;
  // The rollout of other weights (N x D, e.g. refined ones) from the inputs' start to goal.
  Eigen::MatrixXd Rollout(const Eigen::VectorXd& inputs, const Eigen::MatrixXd& weights) const;

 private:
  InputLayout layout_;
  dmp::Dmp dmp_;
  nn::Mlp network_;
};

}  // namespace ltldmp::learn::train
