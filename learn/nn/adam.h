#pragma once
// The Adam optimiser (Kingma & Ba 2015) exactly as torch.optim.Adam computes it with its
// defaults (no weight decay, no AMSGrad), so that training here follows the authors' PyTorch
// code step for step. For step t = 1, 2, ... and gradient g:
//   m = m + (1 - beta1) (g - m)            (torch: exp_avg.lerp_(grad, 1 - beta1))
//   v = beta2 v + (1 - beta2) g^2          (torch: exp_avg_sq.mul_(beta2).addcmul_(...))
//   p = p - (lr / (1 - beta1^t)) * m / (sqrt(v) / sqrt(1 - beta2^t) + epsilon)
// i.e. p -= lr * m_hat / (sqrt(v_hat) + epsilon) with the bias-corrected moments m_hat,
// v_hat: epsilon is added after the bias correction, as PyTorch does. m and v start at zero.
// The operations and their order are those of torch's CPU kernels (lerp, addcmul, addcdiv);
// results may still differ in the last bits where torch's vectorised kernels fuse
// multiply-adds.

#include <Eigen/Core>
#include <cstdint>

#include "base/input_error.h"
#include "learn/nn/mlp.h"

namespace ltldmp::learn::nn {

struct AdamOptions {
  double learning_rate = 1e-3;  // lr, finite and > 0
  double beta1 = 0.9;           // decay of the first moment, in [0, 1)
  double beta2 = 0.999;         // decay of the second moment, in [0, 1)
  double epsilon = 1e-8;        // added to sqrt(v_hat), finite and > 0
  // Throws base::InputError naming the bad field ("AdamOptions.beta1: expected a number
  // in [0, 1), got 1").
  void Validate() const;
};

// Optimiser state (the moments and the step count) for one parameter vector. The vector's
// size is fixed by the first Step; Reset() forgets it.
class Adam {
 public:
  // Throws base::InputError if options.Validate() throws.
  explicit Adam(const AdamOptions& options = AdamOptions());

  const AdamOptions& options() const { return options_; }
  // Steps taken since construction or Reset().
  std::int64_t step_count() const { return step_count_; }
  // First and second moments m, v (empty before the first step).
  const Eigen::VectorXd& first_moment() const { return m_; }
  const Eigen::VectorXd& second_moment() const { return v_; }

  // One Adam step on `mlp`'s parameters with `gradients` (as from Mlp::Backward).
  // Throws base::InputError if mlp is null, gradients has another shape than mlp, or
  // as the flat Step below; on a throw nothing changes.
  void Step(const Gradients& gradients, Mlp* mlp);

  // One Adam step on any flat parameter vector: parameters -= update(gradient).
  // Throws base::InputError if the sizes differ, the size differs from that of the
  // first step, or a gradient entry is not finite (the message names its index: a trainer
  // should stop on a non-finite loss or gradient and report it); on a throw nothing changes.
  void Step(const Eigen::Ref<const Eigen::VectorXd>& gradient,
            Eigen::Ref<Eigen::VectorXd> parameters);

  // Back to the state after construction (zero moments, step 0, size not yet fixed).
  void Reset();

 private:
  AdamOptions options_;
  std::int64_t step_count_ = 0;
  Eigen::VectorXd m_;
  Eigen::VectorXd v_;
};

}  // namespace ltldmp::learn::nn
