#pragma once
// What the entries of a scene's input vector mean: named slices (e.g. `start` 0..1, `goal`
// 2..3, `o1` 4..5, ...), which of them are the DMP's start y0 and goal g, and how the input
// binds to a temporal-logic specification. Every slice becomes a constant of the same name
// in the formula's signature, and the rollout the signal `p`, so moving an input (as the
// adversary does) moves the constraint with it.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "learn/ltl/compile.h"

namespace ltldmp::learn::train {

struct InputSlice {
  std::string name;
  int offset = 0;
  int size = 1;
};

class InputLayout {
 public:
  // `slices` must tile [0, total) without overlap (any order); `start` and `goal` name two of
  // them of equal size D, the motion's dimension. Throws base::InputError otherwise.
  InputLayout(std::vector<InputSlice> slices, std::string start, std::string goal);

  int size() const { return size_; }
  int dims() const { return start_.size; }
  const std::vector<InputSlice>& slices() const { return slices_; }
  const InputSlice& start() const { return start_; }
  const InputSlice& goal() const { return goal_; }

  // Signal `signal_name` (dims()) plus one constant per slice.
  ltl::Signature MakeSignature(const std::string& signal_name = "p") const;

  // Fills `trace` (shaped for MakeSignature) with the rollout (T x dims) and the slices of
  // `inputs`. Reuses the trace's storage.
  void Bind(const Eigen::MatrixXd& rollout, const Eigen::VectorXd& inputs, ltl::Trace* trace) const;

  // d_inputs += the constants' gradients of `gradient` (shaped like a bound trace).
  void AddConstantGradients(const ltl::Trace& gradient, Eigen::VectorXd* d_inputs) const;

 private:
  std::vector<InputSlice> slices_;
  InputSlice start_, goal_;
  int size_ = 0;
};

}  // namespace ltldmp::learn::train
