#pragma once
// A small multilayer perceptron with analytic backpropagation: the network that maps a scene
// (start pose, goal, object positions) to DMP weights. Layers are affine maps y = W x + b with
// ReLU after every hidden layer and a linear output. Batches are matrices with ONE EXAMPLE
// PER COLUMN (inputs x batch -> outputs x batch), so every layer is one matrix product.
//
// The split follows mjModel/mjData: an Mlp describes the network (an immutable shape and its
// parameters); a Workspace holds the per-call state (activations kept for the backward pass)
// and is reused between calls, so repeated calls with the same batch size do not resize any
// buffer (Eigen's matrix product may still take its packing buffers from the heap for layers
// above 128 KiB, about one malloc per large product; see README.md).
//
// All parameters live in one flat vector (see Mlp::parameters() for the order), so that
// optimisers and tests can treat the network as a point in R^P.

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "base/input_error.h"

namespace ltldmp::learn::nn {

// Layer widths of a network: inputs -> hidden[0] -> ... -> hidden[n-1] -> outputs.
// An empty `hidden` gives a single affine layer (a linear model).
struct MlpShape {
  int inputs = 0;                        // input dimension, >= 1
  std::vector<int> hidden = {256, 256};  // hidden widths, each >= 1 (the paper: 256, 256)
  int outputs = 0;                       // output dimension, >= 1

  // Throws base::InputError naming the bad field ("MlpShape.hidden[1]: expected a width
  // >= 1, got 0"): every width must be >= 1 and the network must have at most
  // kMaxMlpParameters parameters (a guard against absurd sizes, e.g. from a corrupt file).
  void Validate() const;

  // Number of affine layers: hidden.size() + 1.
  int num_layers() const { return static_cast<int>(hidden.size()) + 1; }
  // Input width of affine layer `layer` (0 <= layer < num_layers()); no range check.
  int layer_inputs(int layer) const { return layer == 0 ? inputs : hidden[layer - 1]; }
  // Output width of affine layer `layer`; no range check.
  int layer_outputs(int layer) const { return layer == num_layers() - 1 ? outputs : hidden[layer]; }
  // Total number of parameters, sum over layers of out * in + out. Computed in 64 bits, so it
  // is meaningful even for shapes that Validate() rejects as too large.
  std::int64_t ParameterCount() const;

  // "10 -> 256 -> 256 -> 60", for messages.
  std::string ToString() const;

  bool operator==(const MlpShape& other) const {
    return inputs == other.inputs && hidden == other.hidden && outputs == other.outputs;
  }
  bool operator!=(const MlpShape& other) const { return !(*this == other); }
};

// Upper bound on MlpShape::ParameterCount() (2^27 doubles = 1 GiB).
inline constexpr std::int64_t kMaxMlpParameters = std::int64_t{1} << 27;

namespace internal {
// Where affine layer l's parameters live in the flat vector.
struct LayerSlice {
  int inputs = 0;
  int outputs = 0;
  Eigen::Index weight_offset = 0;  // W: outputs x inputs, column-major
  Eigen::Index bias_offset = 0;    // b: outputs
};
// One slice per layer, for a validated shape.
std::vector<LayerSlice> MakeLayerSlices(const MlpShape& shape);
}  // namespace internal

// Gradients of a scalar loss with respect to every parameter of an Mlp: the same shapes
// (W_l: out x in, b_l: out) and the same flat order as Mlp::parameters().
class Gradients {
 public:
  // An empty set (zero layers); Mlp::Backward sizes it in GradientMode::kOverwrite.
  Gradients() = default;
  // Zeros for a network of this shape. Throws base::InputError if !shape.Validate().
  explicit Gradients(const MlpShape& shape);

  const MlpShape& shape() const { return shape_; }
  // Layers of the shape (0 for a default-constructed set).
  int num_layers() const { return static_cast<int>(slices_.size()); }
  Eigen::Index ParameterCount() const { return values_.size(); }
  // True when the shape is `shape` (so Backward can write here without resizing).
  bool Matches(const MlpShape& shape) const { return !slices_.empty() && shape_ == shape; }

  // dLoss/dW_l (out x in) and dLoss/db_l (out); `layer` in [0, num_layers()), checked.
  Eigen::Map<const Eigen::MatrixXd> weight(int layer) const;
  Eigen::Map<const Eigen::VectorXd> bias(int layer) const;
  Eigen::Map<Eigen::MatrixXd> mutable_weight(int layer);
  Eigen::Map<Eigen::VectorXd> mutable_bias(int layer);

  // All gradients as one vector (ParameterCount()), in the order of Mlp::parameters().
  const Eigen::VectorXd& flat() const { return values_; }
  // Writable flat view; its size cannot change.
  Eigen::Map<Eigen::VectorXd> mutable_flat() {
    return Eigen::Map<Eigen::VectorXd>(values_.data(), values_.size());
  }
  // Copies flat() into `*out` (resized). Throws base::InputError if out is null.
  void GetFlat(Eigen::VectorXd* out) const;

  void SetZero() { values_.setZero(); }

 private:
  int CheckLayer(int layer) const;

  MlpShape shape_{0, {}, 0};
  std::vector<internal::LayerSlice> slices_;
  Eigen::VectorXd values_;
};

// What Mlp::Backward does with the parameter gradients it computes.
enum class GradientMode {
  kOverwrite,   // gradients = this batch's gradient (resized if its shape differs)
  kAccumulate,  // gradients += this batch's gradient (shape must already match)
};

// Per-call state of Mlp::Forward / Mlp::Backward: the input batch and every layer's output,
// kept for the backward pass, and scratch for the backward pass. Buffers are resized only
// when the batch size or the network shape changes. Not thread-safe: one per thread. A
// Workspace may serve several networks in turn; Backward uses what the last Forward stored.
class Workspace {
 public:
  Workspace() = default;

  // Batch size of the last Forward (0 before any).
  Eigen::Index batch_size() const { return has_forward_ ? activations_.front().cols() : 0; }
  // Outputs of the last Forward (outputs x batch). Calling it before any Forward is a
  // programmer error (LTLDMP_DEMAND aborts).
  const Eigen::MatrixXd& outputs() const;

 private:
  friend class Mlp;
  // activations_[0]: copy of the inputs; activations_[l + 1]: output of layer l (after the
  // ReLU for hidden layers). deltas_[l]: dLoss / d(pre-activation of hidden layer l).
  std::vector<Eigen::MatrixXd> activations_;
  std::vector<Eigen::MatrixXd> deltas_;
  bool has_forward_ = false;
};

// A multilayer perceptron: its shape and its parameters. Const methods are thread-safe (each
// thread with its own Workspace).
//
// Flat parameter order (parameters(), GetParameters, SetParameters, Gradients::flat()): for
// layer l = 0, 1, ..., first W_l in column-major order (entry (i, j) of the out x in matrix
// at offset + i + j * out), then b_l. PyTorch stores nn.Linear weights row-major, so a
// torch state_dict weight is the transpose of this layout.
class Mlp {
 public:
  // PyTorch's default nn.Linear initialisation: every W_l and b_l entry independent uniform
  // on [-k, k) with k = 1 / sqrt(fan_in) (fan_in = the layer's input width), which is what
  // kaiming_uniform_(a = sqrt(5)) gives. Values are drawn in the flat parameter order, each
  // from one rng() call as -k + 2k * (rng() >> 11) * 2^-53, so a seed gives the same network
  // on every platform (std::uniform_real_distribution is implementation-defined).
  // Throws base::InputError if shape.Validate() throws.
  Mlp(const MlpShape& shape, std::mt19937_64& rng);

  // A network with the given flat parameters (shape.ParameterCount() values, all finite).
  // Throws base::InputError on a bad shape, wrong size or non-finite value.
  Mlp(const MlpShape& shape, const Eigen::VectorXd& parameters);

  const MlpShape& shape() const { return shape_; }
  int inputs() const { return shape_.inputs; }
  int outputs() const { return shape_.outputs; }
  int num_layers() const { return static_cast<int>(slices_.size()); }
  Eigen::Index ParameterCount() const { return parameters_.size(); }

  // W_l (out x in) and b_l (out) of layer `layer` in [0, num_layers()), checked.
  Eigen::Map<const Eigen::MatrixXd> weight(int layer) const;
  Eigen::Map<const Eigen::VectorXd> bias(int layer) const;

  // All parameters (ParameterCount()), in the flat order above; no copy.
  const Eigen::VectorXd& parameters() const { return parameters_; }
  // Copies parameters() into `*out` (resized). Throws base::InputError if out is null.
  void GetParameters(Eigen::VectorXd* out) const;
  // Replaces every parameter. Throws base::InputError, naming expected and got, if the
  // size is not ParameterCount() or a value is not finite; the network is then unchanged.
  void SetParameters(const Eigen::VectorXd& parameters);
  // Writable flat view for optimisers (its size cannot change); the caller keeps the values
  // finite.
  Eigen::Map<Eigen::VectorXd> mutable_parameters() {
    return Eigen::Map<Eigen::VectorXd>(parameters_.data(), parameters_.size());
  }

  // Outputs (outputs x batch) for `inputs` (inputs x batch, one example per column). The
  // result lives in `workspace` and stays valid until its next Forward; the workspace keeps
  // what Backward needs. Resizes no buffer when the workspace last saw this shape and batch
  // size. Throws base::InputError if workspace is null, inputs has the wrong number of
  // rows, or an input is not finite (the message names the row and column).
  const Eigen::MatrixXd& Forward(const Eigen::Ref<const Eigen::MatrixXd>& inputs,
                                 Workspace* workspace) const;
  // Convenience: the same with a temporary workspace (allocates).
  Eigen::MatrixXd Forward(const Eigen::Ref<const Eigen::MatrixXd>& inputs) const;

  // Backpropagates d_outputs = dLoss/d(outputs) (outputs x batch, the batch of the last
  // Forward on `workspace`, which must have been made by a network of this shape with these
  // parameters):
  // - `gradients`: dLoss/d(parameters), summed over the batch (a mean loss must scale
  //   d_outputs by 1 / batch). With GradientMode::kOverwrite it is overwritten (and resized
  //   if its shape differs); with kAccumulate the result is added and the shape must match.
  //   May be null when only the input gradient is wanted.
  // - `d_inputs`: if not null, overwritten with dLoss/d(inputs) (inputs x batch), e.g. for
  //   adversarial perturbation of the inputs. It must not be the matrix d_outputs refers to.
  // ReLU'(0) is taken as 0, as in PyTorch. Throws base::InputError if workspace is null
  // or holds no Forward of this shape, if both outputs are null, if d_outputs has the wrong
  // size, or if kAccumulate is asked for with gradients of another shape. Allocates only to
  // size the workspace scratch, `gradients` or `d_inputs` when their sizes change.
  void Backward(Workspace* workspace, const Eigen::Ref<const Eigen::MatrixXd>& d_outputs,
                Gradients* gradients, Eigen::MatrixXd* d_inputs = nullptr,
                GradientMode mode = GradientMode::kOverwrite) const;

 private:
  explicit Mlp(const MlpShape& shape);
  int CheckLayer(int layer) const;

  MlpShape shape_;
  std::vector<internal::LayerSlice> slices_;
  Eigen::VectorXd parameters_;
};

}  // namespace ltldmp::learn::nn
