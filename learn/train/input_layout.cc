#include "learn/train/input_layout.h"

#include <algorithm>
#include <stdexcept>

#include "base/input_error.h"

namespace ltldmp::learn::train {

InputLayout::InputLayout(std::vector<InputSlice> slices, std::string start, std::string goal)
    : slices_(std::move(slices)) {
  std::vector<InputSlice> sorted = slices_;
  std::sort(sorted.begin(), sorted.end(),
            [](const InputSlice& a, const InputSlice& b) { return a.offset < b.offset; });
  int next = 0;
  for (const InputSlice& slice : sorted) {
    if (slice.size < 1 || slice.offset != next) {
      throw base::InputError("InputLayout: slice '" + slice.name + "' at offset " +
                             std::to_string(slice.offset) + " size " + std::to_string(slice.size) +
                             ": expected offset " + std::to_string(next) +
                             " and size >= 1 (slices must tile the input)");
    }
    next += slice.size;
  }
  size_ = next;
  auto find = [&](const std::string& name) {
    for (const InputSlice& slice : slices_) {
      if (slice.name == name) return slice;
    }
    throw base::InputError("InputLayout: no slice named '" + name + "'");
  };
  start_ = find(start);
  goal_ = find(goal);
  if (start_.size != goal_.size) {
    throw base::InputError("InputLayout: start and goal must have the same size, got " +
                           std::to_string(start_.size) + " and " + std::to_string(goal_.size));
  }
}

ltl::Signature InputLayout::MakeSignature(const std::string& signal_name) const {
  ltl::Signature signature;
  signature.AddSignal(signal_name, dims());
  for (const InputSlice& slice : slices_) signature.AddConstant(slice.name, slice.size);
  return signature;
}

void InputLayout::Bind(const Eigen::MatrixXd& rollout, const Eigen::VectorXd& inputs,
                       ltl::Trace* trace) const {
  trace->signals.resize(1);
  trace->signals[0] = rollout;
  trace->constants.resize(slices_.size());
  for (size_t k = 0; k < slices_.size(); ++k) {
    trace->constants[k] = inputs.segment(slices_[k].offset, slices_[k].size);
  }
}

void InputLayout::AddConstantGradients(const ltl::Trace& gradient, Eigen::VectorXd* d_inputs) const {
  for (size_t k = 0; k < slices_.size(); ++k) {
    d_inputs->segment(slices_[k].offset, slices_[k].size) += gradient.constants[k];
  }
}

}  // namespace ltldmp::learn::train
