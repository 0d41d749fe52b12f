#pragma once
// A C2 cubic spline through joint-space knots, as a joint trajectory controller interpolates
// between the points of its trajectory: position, velocity and acceleration at any time, with
// velocity and acceleration continuous at every knot (no jumps at sample boundaries), starting
// and ending at rest (clamped ends: zero velocity at the first and last knot). Outside
// [first knot, last knot] it holds the end point with zero velocity and acceleration.

#include <Eigen/Core>

#include "base/input_error.h"

namespace ltldmp::sim {

/// Position, velocity and acceleration of every joint at one time.
struct JointSetpoint {
  Eigen::VectorXd q;    ///< rad
  Eigen::VectorXd qd;   ///< rad / s
  Eigen::VectorXd qdd;  ///< rad / s^2
};

class JointSpline {
 public:
  /// `times`: K >= 2 strictly increasing knot times (s); `knots`: K x J joint values (rad).
  /// Throws base::InputError for fewer than 2 knots, a size mismatch, non-finite values
  /// or times that do not increase (the message names the first bad knot).
  JointSpline(const Eigen::VectorXd& times, const Eigen::MatrixXd& knots);

  /// The spline at time t (s); J values each.
  JointSetpoint Evaluate(double t) const;
  /// Writes the spline at time t into q, qd, qdd (each resized to J).
  void Evaluate(double t, Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& qdd) const;

  int joints() const { return static_cast<int>(knots_.cols()); }
  const Eigen::VectorXd& times() const { return times_; }
  const Eigen::MatrixXd& knots() const { return knots_; }
  /// Second derivative at each knot (K x J), what the tridiagonal solve found.
  const Eigen::MatrixXd& knot_accelerations() const { return accelerations_; }

 private:
  Eigen::VectorXd times_;
  Eigen::MatrixXd knots_;
  Eigen::MatrixXd accelerations_;
};

}  // namespace ltldmp::sim
