#pragma once
// The refinement objective differentiated by Ceres Jets (internal to learn/train): imitation +
// eta * constraint of the DMP rollout of the flat weights. The loss semantics' version is
// instantiated in refine.cc, the signed semantics' in refine_signed.cc, each file holding one,
// so that the loss semantics' code is compiled as it was before the signed semantics existed
// (see PaperSoftLoss in learn/ltl/soft_loss_impl.h).

#include <ceres/ceres.h>

#include <cmath>

#include "learn/dmp/dmp.h"
#include "learn/ltl/soft_loss_impl.h"
#include "learn/train/input_layout.h"
#include "learn/train/motion_loss.h"
#include "learn/train/refine.h"

namespace ltldmp::learn::train::internal {

using Jet = ceres::Jet<double, kRefineJetWidth>;

// imitation + eta * constraint as a function of the flat weights (column-major N x D), the
// constraint being the paper's loss (kSigned false) or a signed semantics' hinge (true).
template <bool kSigned>
class RefineObjective : public ceres::FirstOrderFunction {
 public:
  RefineObjective(const dmp::Dmp& dmp, const InputLayout& layout,
                  const ltl::CompiledFormula& formula, const Eigen::VectorXd& inputs,
                  const Eigen::MatrixXd& demonstration, const RefineOptions& options, double eta)
      : dmp_(dmp),
        layout_(layout),
        formula_(formula),
        inputs_(inputs),
        demonstration_(demonstration),
        options_(options),
        eta_(eta),
        y0_(inputs.segment(layout.start().offset, layout.dims())),
        g_(inputs.segment(layout.goal().offset, layout.dims())) {}

  int NumParameters() const override { return dmp_.basis() * layout_.dims(); }

  bool Evaluate(const double* parameters, double* cost, double* gradient) const override {
    const int n = NumParameters();
    if (gradient == nullptr) {
      const Eigen::Map<const Eigen::MatrixXd> weights(parameters, dmp_.basis(), layout_.dims());
      *cost = Loss<double>(weights);
      return std::isfinite(*cost);
    }
    // One forward pass per chunk of kRefineJetWidth weights.
    for (int chunk = 0; chunk < n; chunk += kRefineJetWidth) {
      Eigen::Matrix<Jet, Eigen::Dynamic, Eigen::Dynamic> weights(dmp_.basis(), layout_.dims());
      for (int i = 0; i < n; ++i) {
        weights.data()[i] = Jet(parameters[i]);
        if (i >= chunk && i < chunk + kRefineJetWidth) weights.data()[i].v[i - chunk] = 1.0;
      }
      const Jet loss = Loss<Jet>(weights);
      *cost = loss.a;
      for (int k = 0; k < kRefineJetWidth && chunk + k < n; ++k) gradient[chunk + k] = loss.v[k];
    }
    return std::isfinite(*cost);
  }

  template <typename T, typename Weights>
  T Loss(const Weights& weights) const {
    using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
    using Vector = Eigen::Matrix<T, Eigen::Dynamic, 1>;
    const Matrix w = weights.template cast<T>();
    const Matrix rollout = dmp_.Rollout<T>(y0_.cast<T>(), g_.cast<T>(), w);
    ltl::TraceT<T> trace;
    trace.signals.push_back(rollout);
    for (const InputSlice& slice : layout_.slices()) {
      trace.constants.push_back(
          Vector(inputs_.segment(slice.offset, slice.size).template cast<T>()));
    }
    if constexpr (kSigned) {
      return Imitation<T>(rollout, demonstration_, options_.imitation) +
             eta_ * ltl::internal::RobustnessLoss(formula_.program(), trace, options_.ltl, 0);
    } else {
      return Imitation<T>(rollout, demonstration_, options_.imitation) +
             eta_ * ltl::internal::PaperSoftLoss<T>(formula_, trace, options_.ltl, 0);
    }
  }

 private:
  const dmp::Dmp& dmp_;
  const InputLayout& layout_;
  const ltl::CompiledFormula& formula_;
  const Eigen::VectorXd& inputs_;
  const Eigen::MatrixXd& demonstration_;
  const RefineOptions& options_;
  double eta_;
  Eigen::VectorXd y0_, g_;
};

// A RefineObjective<true> (refine_signed.cc), owned by the caller.
ceres::FirstOrderFunction* NewSignedRefineObjective(const dmp::Dmp& dmp, const InputLayout& layout,
                                                    const ltl::CompiledFormula& formula,
                                                    const Eigen::VectorXd& inputs,
                                                    const Eigen::MatrixXd& demonstration,
                                                    const RefineOptions& options, double eta);

}  // namespace ltldmp::learn::train::internal
