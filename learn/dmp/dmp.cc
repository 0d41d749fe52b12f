#include "learn/dmp/dmp.h"

#include <Eigen/QR>
#include <cmath>
#include <stdexcept>
#include <string>

#include "base/format_number.h"
#include "base/input_error.h"

namespace ltldmp::learn::dmp {
namespace {

std::string Text(double value) { return base::FormatSignificant(value, 6); }

void RequirePositive(const char* field, double value) {
  if (!std::isfinite(value) || value <= 0) {
    throw base::InputError(std::string("DmpOptions.") + field +
                           ": expected a finite number > 0, got " + Text(value));
  }
}

}  // namespace

void DmpOptions::Validate() const {
  if (basis < 2) {
    throw base::InputError("DmpOptions.basis: expected at least 2 basis functions, got " +
                           std::to_string(basis));
  }
  if (samples < 2) {
    throw base::InputError("DmpOptions.samples: expected at least 2 samples, got " +
                           std::to_string(samples));
  }
  RequirePositive("dt", dt);
  RequirePositive("tau", tau);
  RequirePositive("alpha_x", alpha_x);
  RequirePositive("stiffness", stiffness);
  if (!std::isfinite(damping) || damping < 0) {
    throw base::InputError("DmpOptions.damping: expected a finite number >= 0, got " +
                           Text(damping));
  }
  if (alpha_x * dt * tau >= 1) {
    throw base::InputError("DmpOptions: alpha_x * dt * tau = " + Text(alpha_x * dt * tau) +
                           " makes the canonical system's Euler step overshoot (expected < 1)");
  }
}

namespace {

// Integrates one dimension with the authors' Euler scheme. `extra(t, x)` is the forcing part
// of the acceleration beyond the spring-damper, K (g - y) - D dy / tau.
template <typename Extra>
Eigen::VectorXd IntegrateScalar(const DmpOptions& o, double y0, double g, Extra extra) {
  Eigen::VectorXd out(o.samples);
  double y = y0, dy = 0, x = 1;
  out(0) = y0;
  for (int t = 1; t < o.samples; ++t) {
    x -= o.alpha_x * x * o.dt * o.tau;
    const double ddy = o.tau * (o.stiffness * (g - y) - o.damping * dy / o.tau + extra(t, x));
    dy += ddy * o.dt * o.tau;
    y += dy * o.dt;
    out(t) = y;
  }
  return out;
}

}  // namespace

Dmp::Dmp(const DmpOptions& options) : options_(options) {
  options_.Validate();
  const int n = options_.basis;
  const int samples = options_.samples;
  centers_.resize(n);
  for (int i = 0; i < n; ++i) centers_(i) = std::exp(-options_.alpha_x * i / (n - 1.0));
  widths_.resize(n);
  for (int i = 0; i + 1 < n; ++i) {
    const double spacing = 0.55 * (centers_(i + 1) - centers_(i));
    widths_(i) = 1.0 / (spacing * spacing);
  }
  widths_(n - 1) = widths_(n - 2);

  phase_.resize(samples);
  phase_(0) = 1;
  for (int t = 1; t < samples; ++t) {
    phase_(t) = phase_(t - 1) - options_.alpha_x * phase_(t - 1) * options_.dt * options_.tau;
  }

  // Normalised basis activations x psi_i(x) / sum psi(x) at each sample's phase.
  Eigen::MatrixXd activation(samples, n);
  for (int t = 0; t < samples; ++t) {
    const double x = phase_(t);
    const Eigen::ArrayXd psi = (-widths_.array() * (x - centers_.array()).square()).exp();
    activation.row(t) = (x * psi / psi.sum()).matrix().transpose();
  }
  const bool modified = options_.form == DmpForm::kModified;
  const double k = options_.stiffness;
  basis_response_.resize(samples, n);
  for (int i = 0; i < n; ++i) {
    basis_response_.col(i) = IntegrateScalar(options_, 0, 0, [&](int t, double) {
      return (modified ? k : 1.0) * activation(t, i);
    });
  }
  // -K (g - y0) x: +K x for a unit start, -K x for a unit goal (modified form only).
  start_response_ = IntegrateScalar(options_, 1, 0, [&](int, double x) { return modified ? k * x : 0.0; });
  goal_response_ = IntegrateScalar(options_, 0, 1, [&](int, double x) { return modified ? -k * x : 0.0; });
}

void Dmp::CheckShapes(Eigen::Index y0, Eigen::Index g, Eigen::Index rows,
                      Eigen::Index cols) const {
  if (rows != options_.basis || cols < 1 || y0 != cols || g != cols) {
    throw base::InputError("Dmp: expected weights " + std::to_string(options_.basis) +
                           " x D with start and goal of "
                           "size D, got weights " +
                           std::to_string(rows) + " x " + std::to_string(cols) + ", start " +
                           std::to_string(y0) + ", goal " + std::to_string(g));
  }
}

void Dmp::RolloutAdjoint(const Eigen::VectorXd& y0, const Eigen::VectorXd& g,
                         const Eigen::MatrixXd& weights, const Eigen::MatrixXd& d_rollout,
                         Eigen::MatrixXd* d_weights, Eigen::VectorXd* d_y0,
                         Eigen::VectorXd* d_g) const {
  CheckShapes(y0.size(), g.size(), weights.rows(), weights.cols());
  if (d_rollout.rows() != options_.samples || d_rollout.cols() != weights.cols()) {
    throw base::InputError(
        "Dmp::RolloutAdjoint: expected dL/dY of " + std::to_string(options_.samples) + " x " +
        std::to_string(weights.cols()) + ", got " + std::to_string(d_rollout.rows()) + " x " +
        std::to_string(d_rollout.cols()));
  }
  const Eigen::MatrixXd bt_dy = basis_response_.transpose() * d_rollout;  // N x D
  const bool ijspeert = options_.form == DmpForm::kIjspeert;
  if (d_weights != nullptr) {
    *d_weights = bt_dy;
    if (ijspeert) *d_weights = bt_dy * (g - y0).asDiagonal();
  }
  // With Ijspeert's scaling the weights' term (g - y0) B w also depends on y0 and g.
  Eigen::VectorXd scaled_term;
  if (ijspeert) scaled_term = (bt_dy.array() * weights.array()).colwise().sum().transpose();
  if (d_y0 != nullptr) {
    *d_y0 = d_rollout.transpose() * start_response_;
    if (ijspeert) *d_y0 -= scaled_term;
  }
  if (d_g != nullptr) {
    *d_g = d_rollout.transpose() * goal_response_;
    if (ijspeert) *d_g += scaled_term;
  }
}

Eigen::MatrixXd Dmp::Integrate(const Eigen::VectorXd& y0, const Eigen::VectorXd& g,
                               const Eigen::MatrixXd& weights) const {
  CheckShapes(y0.size(), g.size(), weights.rows(), weights.cols());
  const double k = options_.stiffness;
  Eigen::MatrixXd out(options_.samples, weights.cols());
  for (Eigen::Index d = 0; d < weights.cols(); ++d) {
    out.col(d) = IntegrateScalar(options_, y0(d), g(d), [&](int, double x) {
      const Eigen::ArrayXd psi = (-widths_.array() * (x - centers_.array()).square()).exp();
      const double f = x * (psi * weights.col(d).array()).sum() / psi.sum();
      if (options_.form == DmpForm::kModified) return -k * (g(d) - y0(d)) * x + k * f;
      return (g(d) - y0(d)) * f;
    });
  }
  return out;
}

namespace {
void CheckDemonstration(const Eigen::MatrixXd& demonstration, int samples) {
  if (demonstration.rows() != samples || demonstration.cols() < 1) {
    throw base::InputError("Dmp fit: expected a demonstration of " + std::to_string(samples) +
                           " samples (rows) x D, got " + std::to_string(demonstration.rows()) +
                           " x " + std::to_string(demonstration.cols()));
  }
  if (!demonstration.allFinite()) {
    throw base::InputError("Dmp fit: the demonstration holds a non-finite value");
  }
}
}  // namespace

Eigen::MatrixXd Dmp::FitLeastSquares(const Eigen::MatrixXd& demonstration,
                                     double regularization) const {
  CheckDemonstration(demonstration, options_.samples);
  if (!std::isfinite(regularization) || regularization < 0) {
    throw base::InputError("Dmp::FitLeastSquares: regularization must be >= 0, got " +
                           Text(regularization));
  }
  const Eigen::VectorXd y0 = demonstration.row(0).transpose();
  const Eigen::VectorXd g = demonstration.row(options_.samples - 1).transpose();
  Eigen::MatrixXd residual = demonstration - start_response_ * y0.transpose() -
                             goal_response_ * g.transpose();
  // Ridge regression as one least-squares problem [B; sqrt(r) I] W = [R; 0], solved by QR
  // for accuracy (B's columns are close to collinear).
  const int n = options_.basis;
  Eigen::MatrixXd system(options_.samples + n, n);
  // The ridge is relative to the mean squared column norm of B, so it means the same for
  // either form (their B differ by the factor K).
  const double scale = basis_response_.squaredNorm() / n;
  system << basis_response_, std::sqrt(regularization * scale) * Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(options_.samples + n, demonstration.cols());
  rhs.topRows(options_.samples) = residual;
  Eigen::MatrixXd weights = system.colPivHouseholderQr().solve(rhs);
  if (options_.form == DmpForm::kIjspeert) {
    for (Eigen::Index d = 0; d < weights.cols(); ++d) {
      const double extent = g(d) - y0(d);
      weights.col(d) = extent != 0 ? Eigen::VectorXd(weights.col(d) / extent)
                                   : Eigen::VectorXd::Zero(n);
    }
  }
  return weights;
}

Eigen::MatrixXd Dmp::FitLocallyWeighted(const Eigen::MatrixXd& demonstration) const {
  CheckDemonstration(demonstration, options_.samples);
  const DmpOptions& o = options_;
  const int samples = o.samples, n = o.basis;
  const Eigen::Index dims = demonstration.cols();
  const Eigen::VectorXd y0 = demonstration.row(0).transpose();
  const Eigen::VectorXd g = demonstration.row(samples - 1).transpose();
  Eigen::MatrixXd weights = Eigen::MatrixXd::Zero(n, dims);
  for (Eigen::Index d = 0; d < dims; ++d) {
    // Invert the Euler scheme: the step to sample t used y_{t-1}, dy_{t-1} and phase x_t.
    Eigen::VectorXd velocity = Eigen::VectorXd::Zero(samples);
    for (int t = 1; t < samples; ++t) {
      velocity(t) = (demonstration(t, d) - demonstration(t - 1, d)) / o.dt;
    }
    Eigen::VectorXd target(samples - 1), phase(samples - 1);
    const double extent = g(d) - y0(d);
    for (int t = 1; t < samples; ++t) {
      const double ddy = (velocity(t) - velocity(t - 1)) / (o.dt * o.tau);
      const double spring = o.stiffness * (g(d) - demonstration(t - 1, d)) -
                            o.damping * velocity(t - 1) / o.tau;
      const double x = phase_(t);
      const double forcing = ddy / o.tau - spring;  // the forcing part of the acceleration
      target(t - 1) = o.form == DmpForm::kModified
                          ? (forcing + o.stiffness * extent * x) / o.stiffness
                          : (extent != 0 ? forcing / extent : 0.0);
      phase(t - 1) = x;
    }
    for (int i = 0; i < n; ++i) {
      const Eigen::ArrayXd psi =
          (-widths_(i) * (phase.array() - centers_(i)).square()).exp();
      const double numerator = (psi * phase.array() * target.array()).sum();
      const double denominator = (psi * phase.array().square()).sum();
      weights(i, d) = denominator > 0 ? numerator / denominator : 0.0;
    }
  }
  return weights;
}

}  // namespace ltldmp::learn::dmp
