#include "sim/robot/joint_spline.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "base/input_error.h"

namespace ltldmp::sim {

JointSpline::JointSpline(const Eigen::VectorXd& times, const Eigen::MatrixXd& knots)
    : times_(times), knots_(knots) {
  const Eigen::Index k = times.size();
  if (k < 2) {
    throw base::InputError("JointSpline: expected at least 2 knots, got " + std::to_string(k));
  }
  if (knots.rows() != k || knots.cols() < 1) {
    std::ostringstream message;
    message << "JointSpline: expected " << k << " knot rows with at least one joint, got "
            << knots.rows() << " x " << knots.cols();
    throw base::InputError(message.str());
  }
  for (Eigen::Index i = 0; i < k; ++i) {
    if (!std::isfinite(times(i)) || !knots.row(i).allFinite()) {
      throw base::InputError("JointSpline: knot " + std::to_string(i) +
                             ": expected finite time and joint values");
    }
    if (i > 0 && !(times(i) > times(i - 1))) {
      std::ostringstream message;
      message << "JointSpline: knot " << i << ": expected a time after " << times(i - 1)
              << " s, got " << times(i) << " s";
      throw base::InputError(message.str());
    }
  }
  // Second derivatives M at the knots from the clamped-end conditions (S'(t_0) = S'(t_K-1) = 0)
  // and C2 continuity: a symmetric, strictly diagonally dominant tridiagonal system, solved for
  // all joints at once by forward elimination and back substitution.
  const Eigen::Index n = k - 1;
  Eigen::VectorXd h = times.tail(n) - times.head(n);
  Eigen::MatrixXd slope(n, knots.cols());
  for (Eigen::Index i = 0; i < n; ++i) slope.row(i) = (knots.row(i + 1) - knots.row(i)) / h(i);
  Eigen::VectorXd diag(k), upper(k);
  Eigen::MatrixXd rhs(k, knots.cols());
  diag(0) = 2.0 * h(0);
  upper(0) = h(0);
  rhs.row(0) = 6.0 * slope.row(0);
  for (Eigen::Index i = 1; i < n; ++i) {
    diag(i) = 2.0 * (h(i - 1) + h(i));
    upper(i) = h(i);
    rhs.row(i) = 6.0 * (slope.row(i) - slope.row(i - 1));
  }
  diag(n) = 2.0 * h(n - 1);
  upper(n) = 0.0;
  rhs.row(n) = -6.0 * slope.row(n - 1);
  // Row i's sub-diagonal entry is h(i - 1), equal to row i - 1's upper entry.
  for (Eigen::Index i = 1; i <= n; ++i) {
    const double factor = h(i - 1) / diag(i - 1);
    diag(i) -= factor * upper(i - 1);
    rhs.row(i) -= factor * rhs.row(i - 1);
  }
  accelerations_.resize(k, knots.cols());
  accelerations_.row(n) = rhs.row(n) / diag(n);
  for (Eigen::Index i = n - 1; i >= 0; --i) {
    accelerations_.row(i) = (rhs.row(i) - upper(i) * accelerations_.row(i + 1)) / diag(i);
  }
}

JointSetpoint JointSpline::Evaluate(double t) const {
  JointSetpoint setpoint;
  Evaluate(t, setpoint.q, setpoint.qd, setpoint.qdd);
  return setpoint;
}

void JointSpline::Evaluate(double t, Eigen::VectorXd& q, Eigen::VectorXd& qd,
                           Eigen::VectorXd& qdd) const {
  const Eigen::Index k = times_.size();
  if (!(t > times_(0)) || t >= times_(k - 1)) {
    q = (t >= times_(k - 1) ? knots_.row(k - 1) : knots_.row(0)).transpose();
    qd = Eigen::VectorXd::Zero(knots_.cols());
    qdd = Eigen::VectorXd::Zero(knots_.cols());
    return;
  }
  // Segment i with times_(i) <= t < times_(i + 1).
  const Eigen::Index i =
      std::upper_bound(times_.data(), times_.data() + k, t) - times_.data() - 1;
  const double h = times_(i + 1) - times_(i);
  const double a = times_(i + 1) - t;
  const double b = t - times_(i);
  const auto m0 = accelerations_.row(i).transpose();
  const auto m1 = accelerations_.row(i + 1).transpose();
  const auto y0 = knots_.row(i).transpose();
  const auto y1 = knots_.row(i + 1).transpose();
  const Eigen::VectorXd c0 = y0 / h - m0 * (h / 6.0);
  const Eigen::VectorXd c1 = y1 / h - m1 * (h / 6.0);
  q = m0 * (a * a * a / (6.0 * h)) + m1 * (b * b * b / (6.0 * h)) + c0 * a + c1 * b;
  qd = -m0 * (a * a / (2.0 * h)) + m1 * (b * b / (2.0 * h)) - c0 + c1;
  qdd = m0 * (a / h) + m1 * (b / h);
}

}  // namespace ltldmp::sim
