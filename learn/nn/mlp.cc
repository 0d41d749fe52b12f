#include "learn/nn/mlp.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "base/check.h"
#include "base/input_error.h"
#include "base/uniform.h"

namespace ltldmp::learn::nn {
namespace {

std::string Str(int value) { return std::to_string(value); }
std::string Str(std::int64_t value) { return std::to_string(value); }

std::string Str(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

// Throws if `values` has a non-finite entry, naming the first one.
void CheckFiniteVector(const Eigen::VectorXd& values, const std::string& where) {
  if (values.allFinite()) return;
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw base::InputError(where + ": expected finite values, got " + Str(values[i]) +
                             " at index " + Str(static_cast<std::int64_t>(i)));
    }
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------
// MlpShape
// ---------------------------------------------------------------------------------------

void MlpShape::Validate() const {
  if (inputs < 1) {
    throw base::InputError("MlpShape.inputs: expected a width >= 1, got " + Str(inputs));
  }
  for (size_t i = 0; i < hidden.size(); ++i) {
    if (hidden[i] < 1) {
      throw base::InputError("MlpShape.hidden[" + std::to_string(i) +
                             "]: expected a width >= 1, got " + Str(hidden[i]));
    }
  }
  if (outputs < 1) {
    throw base::InputError("MlpShape.outputs: expected a width >= 1, got " + Str(outputs));
  }
  const std::int64_t count = ParameterCount();
  if (count > kMaxMlpParameters) {
    throw base::InputError("MlpShape: expected at most " + Str(kMaxMlpParameters) +
                           " parameters, got " + Str(count) + " for " + ToString());
  }
}

std::int64_t MlpShape::ParameterCount() const {
  // Saturates instead of overflowing, so that absurd shapes still compare as too large.
  constexpr std::int64_t kCap = std::int64_t{1} << 62;
  std::int64_t count = 0;
  for (int l = 0; l < num_layers(); ++l) {
    const std::int64_t in = std::max(layer_inputs(l), 0);
    const std::int64_t out = std::max(layer_outputs(l), 0);
    count += out * in + out;  // each factor < 2^31, so the product fits
    if (count > kCap) return kCap;
  }
  return count;
}

std::string MlpShape::ToString() const {
  std::string text = std::to_string(inputs);
  for (int width : hidden) text += " -> " + std::to_string(width);
  return text + " -> " + std::to_string(outputs);
}

namespace internal {

std::vector<LayerSlice> MakeLayerSlices(const MlpShape& shape) {
  std::vector<LayerSlice> slices(shape.num_layers());
  Eigen::Index offset = 0;
  for (int l = 0; l < shape.num_layers(); ++l) {
    LayerSlice& slice = slices[l];
    slice.inputs = shape.layer_inputs(l);
    slice.outputs = shape.layer_outputs(l);
    slice.weight_offset = offset;
    offset += Eigen::Index{slice.outputs} * slice.inputs;
    slice.bias_offset = offset;
    offset += slice.outputs;
  }
  return slices;
}

}  // namespace internal

// ---------------------------------------------------------------------------------------
// Gradients
// ---------------------------------------------------------------------------------------

Gradients::Gradients(const MlpShape& shape) : shape_(shape) {
  shape_.Validate();
  slices_ = internal::MakeLayerSlices(shape_);
  values_.setZero(shape_.ParameterCount());
}

int Gradients::CheckLayer(int layer) const {
  if (layer < 0 || layer >= num_layers()) {
    throw base::InputError("Gradients: expected a layer index in [0, " + Str(num_layers()) +
                           "), got " + Str(layer));
  }
  return layer;
}

Eigen::Map<const Eigen::MatrixXd> Gradients::weight(int layer) const {
  const internal::LayerSlice& s = slices_[CheckLayer(layer)];
  return Eigen::Map<const Eigen::MatrixXd>(values_.data() + s.weight_offset, s.outputs, s.inputs);
}

Eigen::Map<const Eigen::VectorXd> Gradients::bias(int layer) const {
  const internal::LayerSlice& s = slices_[CheckLayer(layer)];
  return Eigen::Map<const Eigen::VectorXd>(values_.data() + s.bias_offset, s.outputs);
}

Eigen::Map<Eigen::MatrixXd> Gradients::mutable_weight(int layer) {
  const internal::LayerSlice& s = slices_[CheckLayer(layer)];
  return Eigen::Map<Eigen::MatrixXd>(values_.data() + s.weight_offset, s.outputs, s.inputs);
}

Eigen::Map<Eigen::VectorXd> Gradients::mutable_bias(int layer) {
  const internal::LayerSlice& s = slices_[CheckLayer(layer)];
  return Eigen::Map<Eigen::VectorXd>(values_.data() + s.bias_offset, s.outputs);
}

void Gradients::GetFlat(Eigen::VectorXd* out) const {
  if (out == nullptr) throw base::InputError("Gradients::GetFlat: null output vector");
  *out = values_;
}

// ---------------------------------------------------------------------------------------
// Workspace
// ---------------------------------------------------------------------------------------

const Eigen::MatrixXd& Workspace::outputs() const {
  LTLDMP_DEMAND(has_forward_);  // outputs exist only after a Forward
  return activations_.back();
}

// ---------------------------------------------------------------------------------------
// Mlp
// ---------------------------------------------------------------------------------------

Mlp::Mlp(const MlpShape& shape) : shape_(shape) {
  shape_.Validate();
  slices_ = internal::MakeLayerSlices(shape_);
  parameters_.resize(shape_.ParameterCount());
}

Mlp::Mlp(const MlpShape& shape, std::mt19937_64& rng) : Mlp(shape) {
  for (const internal::LayerSlice& s : slices_) {
    const double k = 1.0 / std::sqrt(static_cast<double>(s.inputs));
    const Eigen::Index end = s.bias_offset + s.outputs;
    for (Eigen::Index i = s.weight_offset; i < end; ++i) {
      // 53 random bits -> a double in [0, 1), exactly; then the affine map to [-k, k).
      const double u = base::UniformUnit(rng);
      parameters_[i] = -k + 2.0 * k * u;
    }
  }
}

Mlp::Mlp(const MlpShape& shape, const Eigen::VectorXd& parameters) : Mlp(shape) {
  SetParameters(parameters);
}

int Mlp::CheckLayer(int layer) const {
  if (layer < 0 || layer >= num_layers()) {
    throw base::InputError("Mlp: expected a layer index in [0, " + Str(num_layers()) + "), got " +
                           Str(layer));
  }
  return layer;
}

Eigen::Map<const Eigen::MatrixXd> Mlp::weight(int layer) const {
  const internal::LayerSlice& s = slices_[CheckLayer(layer)];
  return Eigen::Map<const Eigen::MatrixXd>(parameters_.data() + s.weight_offset, s.outputs,
                                           s.inputs);
}

Eigen::Map<const Eigen::VectorXd> Mlp::bias(int layer) const {
  const internal::LayerSlice& s = slices_[CheckLayer(layer)];
  return Eigen::Map<const Eigen::VectorXd>(parameters_.data() + s.bias_offset, s.outputs);
}

void Mlp::GetParameters(Eigen::VectorXd* out) const {
  if (out == nullptr) throw base::InputError("Mlp::GetParameters: null output vector");
  *out = parameters_;
}

void Mlp::SetParameters(const Eigen::VectorXd& parameters) {
  if (parameters.size() != parameters_.size()) {
    throw base::InputError("Mlp::SetParameters: expected " + Str(parameters_.size()) +
                           " parameters for a " + shape_.ToString() + " network, got " +
                           Str(parameters.size()));
  }
  CheckFiniteVector(parameters, "Mlp::SetParameters");
  parameters_ = parameters;
}

const Eigen::MatrixXd& Mlp::Forward(const Eigen::Ref<const Eigen::MatrixXd>& inputs,
                                    Workspace* workspace) const {
  if (workspace == nullptr) throw base::InputError("Mlp::Forward: null workspace");
  if (inputs.rows() != shape_.inputs) {
    throw base::InputError("Mlp::Forward: inputs: expected " + Str(shape_.inputs) +
                           " rows (one example per column) for a " + shape_.ToString() +
                           " network, got " + Str(inputs.rows()) + " x " + Str(inputs.cols()));
  }
  if (!inputs.allFinite()) {
    for (Eigen::Index j = 0; j < inputs.cols(); ++j) {
      for (Eigen::Index i = 0; i < inputs.rows(); ++i) {
        if (!std::isfinite(inputs(i, j))) {
          throw base::InputError("Mlp::Forward: inputs: expected finite values, got " +
                                 Str(inputs(i, j)) + " at row " + Str(i) + ", column " + Str(j));
        }
      }
    }
  }

  Workspace& ws = *workspace;
  const int layers = num_layers();
  ws.has_forward_ = false;  // stays false if anything below throws (e.g. bad_alloc)
  ws.activations_.resize(layers + 1);
  ws.activations_[0] = inputs;  // no allocation when the size repeats
  for (int l = 0; l < layers; ++l) {
    const Eigen::MatrixXd& in = ws.activations_[l];
    Eigen::MatrixXd& out = ws.activations_[l + 1];
    out.resize(slices_[l].outputs, in.cols());
    out.noalias() = weight(l) * in;
    out.colwise() += bias(l);
    if (l + 1 < layers) out = out.cwiseMax(0.0);
  }
  ws.has_forward_ = true;
  return ws.activations_.back();
}

Eigen::MatrixXd Mlp::Forward(const Eigen::Ref<const Eigen::MatrixXd>& inputs) const {
  Workspace workspace;
  return Forward(inputs, &workspace);
}

void Mlp::Backward(Workspace* workspace, const Eigen::Ref<const Eigen::MatrixXd>& d_outputs,
                   Gradients* gradients, Eigen::MatrixXd* d_inputs, GradientMode mode) const {
  if (workspace == nullptr) throw base::InputError("Mlp::Backward: null workspace");
  if (gradients == nullptr && d_inputs == nullptr) {
    throw base::InputError(
        "Mlp::Backward: expected gradients or d_inputs (or both), got two null pointers");
  }
  Workspace& ws = *workspace;
  const int layers = num_layers();
  bool shape_ok = ws.has_forward_ && static_cast<int>(ws.activations_.size()) == layers + 1;
  for (int l = 0; shape_ok && l < layers; ++l) {
    shape_ok = ws.activations_[l].rows() == slices_[l].inputs &&
               ws.activations_[l + 1].rows() == slices_[l].outputs;
  }
  if (!shape_ok) {
    throw base::InputError("Mlp::Backward: workspace: expected the state of a Forward of a " +
                           shape_.ToString() + " network, got " +
                           (ws.has_forward_ ? "one of another shape" : "no Forward"));
  }
  const Eigen::Index batch = ws.activations_[0].cols();
  if (d_outputs.rows() != shape_.outputs || d_outputs.cols() != batch) {
    throw base::InputError("Mlp::Backward: d_outputs: expected " + Str(shape_.outputs) + " x " +
                           Str(batch) + " (outputs x batch of the last Forward), got " +
                           Str(d_outputs.rows()) + " x " + Str(d_outputs.cols()));
  }
  if (gradients != nullptr && !gradients->Matches(shape_)) {
    if (mode == GradientMode::kAccumulate) {
      throw base::InputError("Mlp::Backward: gradients: expected the shape " + shape_.ToString() +
                             " to accumulate into, got " +
                             (gradients->num_layers() == 0 ? std::string("an empty set")
                                                           : gradients->shape().ToString()));
    }
    *gradients = Gradients(shape_);
  }

  ws.deltas_.resize(layers - 1);
  const bool accumulate = mode == GradientMode::kAccumulate;
  // delta = dLoss/d(pre-activation of layer l); the top layer is linear, so it is d_outputs.
  auto layer_backward = [&](int l, const Eigen::Ref<const Eigen::MatrixXd>& delta) {
    const Eigen::MatrixXd& in = ws.activations_[l];
    if (gradients != nullptr) {
      Eigen::Map<Eigen::MatrixXd> d_weight = gradients->mutable_weight(l);
      Eigen::Map<Eigen::VectorXd> d_bias = gradients->mutable_bias(l);
      if (accumulate) {
        d_weight.noalias() += delta * in.transpose();
        d_bias.noalias() += delta.rowwise().sum();
      } else {
        d_weight.noalias() = delta * in.transpose();
        d_bias.noalias() = delta.rowwise().sum();
      }
    }
    if (l > 0) {
      Eigen::MatrixXd& below = ws.deltas_[l - 1];
      below.resize(slices_[l].inputs, batch);
      below.noalias() = weight(l).transpose() * delta;
      // ReLU mask from the stored post-activation: positive exactly where the pre-activation
      // was positive.
      below.array() *= (in.array() > 0.0).cast<double>();
    } else if (d_inputs != nullptr) {
      d_inputs->resize(shape_.inputs, batch);
      d_inputs->noalias() = weight(0).transpose() * delta;
    }
  };
  layer_backward(layers - 1, d_outputs);
  for (int l = layers - 2; l >= 0; --l) layer_backward(l, ws.deltas_[l]);
}

}  // namespace ltldmp::learn::nn
