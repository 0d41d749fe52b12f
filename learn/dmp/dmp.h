#pragma once
// Dynamic Movement Primitives, per dimension, integrated with the explicit Euler scheme of the
// authors' code (docs/dmp.md). For fixed constants a rollout is affine in the weights:
//   Y = a y0^T + b g^T + B W S,
// with a, b (T) the responses to the start and the goal, B (T x N) the response to each basis
// weight (the same for every dimension), W (N x D) the weights and S = I for the modified form
// or diag(g - y0) for Ijspeert's. B, a and b are computed once when a Dmp is built, so a
// rollout is one matrix product and its adjoint is B^T dL/dY.
//
// A Dmp is an immutable description (like mjModel); rollouts are values it produces.

#include <Eigen/Core>
#include <type_traits>

#include "base/input_error.h"
#include "base/name_table.h"

namespace ltldmp::learn::dmp {

enum class DmpForm {
  // The authors' form (Pastor / Hoffmann "modified"): the forcing term is K f(x) with a
  // -K (g - y0) x term, so the weights do not scale with the movement's extent.
  kModified,
  // Ijspeert's original form (the paper's eq. 1-3): the forcing term is (g - y0) f(x).
  kIjspeert,
};

/// Their names in files, on the command line and in Python.
inline constexpr base::Named<DmpForm> kDmpFormNames[] = {{"modified", DmpForm::kModified},
                                                         {"ijspeert", DmpForm::kIjspeert}};

struct DmpOptions {
  int basis = 30;        // N, number of radial basis functions
  int samples = 100;     // T, samples of a rollout (the first is y0)
  double dt = 0.01;      // integration step [s]
  double tau = 1.0;      // speed factor (> 1 is faster)
  double alpha_x = 5.0;  // canonical system decay
  double stiffness = 156.25;  // K = alpha_y * beta_y
  double damping = 25.0;      // D = alpha_y (critically damped with K = D^2 / 4)
  DmpForm form = DmpForm::kModified;
  // Throws base::InputError naming the bad field.
  void Validate() const;
};

class Dmp {
 public:
  template <typename T>
  using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
  template <typename T>
  using Vector = Eigen::Matrix<T, Eigen::Dynamic, 1>;

  explicit Dmp(const DmpOptions& options = {});

  const DmpOptions& options() const { return options_; }
  int basis() const { return options_.basis; }
  int samples() const { return options_.samples; }
  // Basis centres c (N) in canonical time, c_i = exp(-alpha_x * i / (N - 1)), and widths h.
  const Eigen::VectorXd& centers() const { return centers_; }
  const Eigen::VectorXd& widths() const { return widths_; }
  // Canonical phase x at each sample (T).
  const Eigen::VectorXd& phase() const { return phase_; }
  // Response to unit basis weights (T x N), to a unit start (T) and to a unit goal (T).
  const Eigen::MatrixXd& basis_response() const { return basis_response_; }
  const Eigen::VectorXd& start_response() const { return start_response_; }
  const Eigen::VectorXd& goal_response() const { return goal_response_; }

  // Rollout, T x D, of start y0 (D), goal g (D) and weights W (N x D). Templated on the
  // scalar so that ceres::Jet can differentiate through it. Throws on mismatched sizes.
  template <typename T>
  Matrix<T> Rollout(const Vector<T>& y0, const Vector<T>& g, const Matrix<T>& weights) const;

  // Gradients of a loss through a rollout: given dL/dY (T x D), writes dL/dW (N x D) and,
  // when not null, dL/dy0 and dL/dg (D).
  void RolloutAdjoint(const Eigen::VectorXd& y0, const Eigen::VectorXd& g,
                      const Eigen::MatrixXd& weights, const Eigen::MatrixXd& d_rollout,
                      Eigen::MatrixXd* d_weights, Eigen::VectorXd* d_y0,
                      Eigen::VectorXd* d_g) const;

  // The same rollout integrated step by step (the reference the affine form is tested on).
  Eigen::MatrixXd Integrate(const Eigen::VectorXd& y0, const Eigen::VectorXd& g,
                            const Eigen::MatrixXd& weights) const;

  // Weights that reproduce a demonstration (T x D, rows are samples) with y0 its first and g
  // its last sample:
  // - FitLeastSquares: the exact minimiser of the squared imitation loss over the rollout's
  //   samples, with a ridge penalty `regularization` * mean squared column norm of B on W;
  // - FitLocallyWeighted: Schaal's locally weighted regression of the forcing term computed
  //   from the demonstration's finite differences, one basis function at a time.
  Eigen::MatrixXd FitLeastSquares(const Eigen::MatrixXd& demonstration,
                                  double regularization = 1e-10) const;
  Eigen::MatrixXd FitLocallyWeighted(const Eigen::MatrixXd& demonstration) const;

 private:
  void CheckShapes(Eigen::Index y0, Eigen::Index g, Eigen::Index rows, Eigen::Index cols) const;
  // One Euler step of every dimension; `forcing` is f(x) per dimension after scaling.
  DmpOptions options_;
  Eigen::VectorXd centers_, widths_, phase_;
  Eigen::MatrixXd basis_response_;
  Eigen::VectorXd start_response_, goal_response_;
};

template <typename T>
Dmp::Matrix<T> Dmp::Rollout(const Vector<T>& y0, const Vector<T>& g,
                            const Matrix<T>& weights) const {
  CheckShapes(y0.size(), g.size(), weights.rows(), weights.cols());
  const Eigen::Index samples = basis_response_.rows(), n = basis_response_.cols();
  const bool ijspeert = options_.form == DmpForm::kIjspeert;
  Matrix<T> rollout(samples, weights.cols());
  if constexpr (std::is_same_v<T, double>) {
    rollout.noalias() = basis_response_ * weights;
    if (ijspeert) rollout *= (g - y0).asDiagonal();
    rollout.noalias() += start_response_ * y0.transpose() + goal_response_ * g.transpose();
  } else {
    // Eigen's generic product is slow for ceres::Jet; plain loops with double coefficients
    // times Jets are several times faster.
    for (Eigen::Index d = 0; d < weights.cols(); ++d) {
      for (Eigen::Index t = 0; t < samples; ++t) {
        T forcing(0.0);
        for (Eigen::Index i = 0; i < n; ++i) forcing += basis_response_(t, i) * weights(i, d);
        if (ijspeert) forcing *= g(d) - y0(d);
        rollout(t, d) = start_response_(t) * y0(d) + goal_response_(t) * g(d) + forcing;
      }
    }
  }
  return rollout;
}

}  // namespace ltldmp::learn::dmp
