#include "learn/nn/adam.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "base/input_error.h"

namespace ltldmp::learn::nn {
namespace {

std::string Str(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

void CheckFinitePositive(double value, const char* field) {
  if (!std::isfinite(value) || value <= 0) {
    throw base::InputError(std::string("AdamOptions.") + field +
                           ": expected a finite number > 0, got " + Str(value));
  }
}

void CheckDecay(double value, const char* field) {
  if (!(value >= 0 && value < 1)) {  // also rejects NaN
    throw base::InputError(std::string("AdamOptions.") + field +
                           ": expected a number in [0, 1), got " + Str(value));
  }
}

}  // namespace

void AdamOptions::Validate() const {
  CheckFinitePositive(learning_rate, "learning_rate");
  CheckDecay(beta1, "beta1");
  CheckDecay(beta2, "beta2");
  CheckFinitePositive(epsilon, "epsilon");
}

Adam::Adam(const AdamOptions& options) : options_(options) { options_.Validate(); }

void Adam::Reset() {
  step_count_ = 0;
  m_.resize(0);
  v_.resize(0);
}

void Adam::Step(const Gradients& gradients, Mlp* mlp) {
  if (mlp == nullptr) throw base::InputError("Adam::Step: null network");
  if (!gradients.Matches(mlp->shape())) {
    throw base::InputError(
        "Adam::Step: gradients: expected the network's shape " + mlp->shape().ToString() +
        ", got " +
        (gradients.num_layers() == 0 ? std::string("an empty set") : gradients.shape().ToString()));
  }
  Step(gradients.flat(), mlp->mutable_parameters());
}

void Adam::Step(const Eigen::Ref<const Eigen::VectorXd>& gradient,
                Eigen::Ref<Eigen::VectorXd> parameters) {
  if (gradient.size() != parameters.size()) {
    throw base::InputError("Adam::Step: gradient: expected " + std::to_string(parameters.size()) +
                           " entries (one per parameter), got " + std::to_string(gradient.size()));
  }
  if (step_count_ > 0 && parameters.size() != m_.size()) {
    throw base::InputError("Adam::Step: parameters: expected " + std::to_string(m_.size()) +
                           " entries (the size at the first step), got " +
                           std::to_string(parameters.size()));
  }
  if (!gradient.allFinite()) {
    for (Eigen::Index i = 0; i < gradient.size(); ++i) {
      if (!std::isfinite(gradient[i])) {
        throw base::InputError("Adam::Step: gradient: expected finite values, got " +
                               Str(gradient[i]) + " at index " + std::to_string(i));
      }
    }
  }
  if (step_count_ == 0) {
    m_.setZero(parameters.size());
    v_.setZero(parameters.size());
  }
  ++step_count_;

  const double beta1 = options_.beta1;
  const double beta2 = options_.beta2;
  // torch's lerp(self, end, w) switches formula at |w| = 0.5 for accuracy; follow it.
  const double w = 1.0 - beta1;
  if (std::abs(w) < 0.5) {
    m_.array() = m_.array() + w * (gradient.array() - m_.array());
  } else {
    m_.array() = gradient.array() - (gradient.array() - m_.array()) * (1.0 - w);
  }
  v_.array() = v_.array() * beta2 + ((1.0 - beta2) * gradient.array()) * gradient.array();

  const double t = static_cast<double>(step_count_);
  const double bias_correction1 = 1.0 - std::pow(beta1, t);
  const double bias_correction2 = 1.0 - std::pow(beta2, t);
  const double step_size = options_.learning_rate / bias_correction1;
  const double bias_correction2_sqrt = std::sqrt(bias_correction2);
  // addcdiv(p, m, denom, value = -step_size) evaluates p + (value * m) / denom.
  parameters.array() +=
      ((-step_size) * m_.array()) / (v_.array().sqrt() / bias_correction2_sqrt + options_.epsilon);
}

}  // namespace ltldmp::learn::nn
