#pragma once
// Curves for the 2-D demonstrations (paper section IV-A): a natural cubic spline through a
// list of points, parameterised by cumulative chord length, and resampling of a densely
// sampled curve (a polyline, T x D) to points equally spaced in arc length or at chosen
// arc-length fractions (a time warp: the same path traversed at uneven speed).
//
// The usual pipeline is spline -> Sample(dense) -> ResampleByArcLength(count). With the
// default 10,000 dense samples the polyline's length differs from the curve's by a relative
// h^2 k^2 / 24 (h the dense spacing, k the curvature), at most 1.4e-9 for the curves of the
// 2-D tasks, so "equally spaced along the polyline" is equally spaced along the curve for every
// practical purpose. Chords between the resampled points are shorter than the arc between them
// where the curve bends: for the avoid/patrol curves their spread is below 1e-4 (relative), for
// the wobbled steady curve up to 4%.

#include <Eigen/Core>

#include "base/input_error.h"

namespace ltldmp::learn::demos {

// A natural cubic spline (second derivative zero at both ends) through K >= 2 knots in R^D.
// The parameter s runs from 0 at the first knot to length_parameter() at the last; knot k
// sits at s_k = s_{k-1} + |q_k - q_{k-1}| (chord length). Two knots give the straight
// segment between them. Immutable after construction.
class NaturalCubicSpline {
 public:
  // `knots`: K x D, one knot per row. Throws base::InputError when K < 2, D < 1, a value
  // is not finite, or two consecutive knots coincide (zero chord: no parameter interval).
  explicit NaturalCubicSpline(const Eigen::MatrixXd& knots);

  int num_knots() const { return static_cast<int>(knots_.rows()); }
  int dim() const { return static_cast<int>(knots_.cols()); }
  const Eigen::MatrixXd& knots() const { return knots_; }
  // s_k for every knot (K values, first 0, strictly increasing).
  const Eigen::VectorXd& knot_parameters() const { return parameters_; }
  // Total chord length, the last knot's parameter.
  double length_parameter() const { return parameters_(parameters_.size() - 1); }

  // Point at parameter s (D values). `s` must lie in [0, length_parameter()] (up to a relative
  // 1e-12 of rounding, which is clamped); throws base::InputError otherwise (or when it
  // is not finite).
  Eigen::VectorXd Evaluate(double s) const;
  // Derivative of order 1, 2 or 3 with respect to s at s (D values). At an interior knot the
  // right-hand segment is used (the first two derivatives are continuous there; the third
  // jumps). Throws base::InputError for another order or s outside the range.
  Eigen::VectorXd Derivative(double s, int order) const;
  // `count` >= 2 points at parameters equally spaced in [0, length_parameter()]
  // (count x D; first and last rows are the first and last knots exactly).
  Eigen::MatrixXd Sample(int count) const;

 private:
  int Segment(double s) const;
  // Returns s clamped to the range; throws when it lies outside by more than rounding.
  double CheckParameter(double s, const char* where) const;

  Eigen::MatrixXd knots_;       // K x D
  Eigen::VectorXd parameters_;  // K
  Eigen::MatrixXd second_;      // K x D second derivatives at the knots (0 at both ends)
};

// Cumulative length of a polyline (T x D, T >= 1): T values, the first 0, entry t the length
// from row 0 to row t. Throws base::InputError for an empty polyline or a non-finite value.
Eigen::VectorXd CumulativeLength(const Eigen::MatrixXd& polyline);

// Points at arc-length fractions along a polyline: row j is the point at distance
// fractions(j) * length from the first row, linearly interpolated between vertices; fraction 0
// gives the first row and 1 the last row exactly. Throws base::InputError when the
// polyline has fewer than 2 rows or zero length, a value is not finite, or a fraction is
// outside [0, 1].
Eigen::MatrixXd ResampleAtFractions(const Eigen::MatrixXd& polyline,
                                    const Eigen::VectorXd& fractions);

// `count` >= 2 points equally spaced in arc length along a polyline (count x D); the first and
// last rows equal the polyline's ends exactly. Same errors as ResampleAtFractions.
Eigen::MatrixXd ResampleByArcLength(const Eigen::MatrixXd& polyline, int count);

// The time warp of the "slow" task: `count` >= 2 arc-length fractions at equal time steps
// u_j = j / (count - 1) for a speed profile that is slow at both ends and fast in the middle,
//   f(u) = u - contrast * sin(2 pi u) / (2 pi),   speed f'(u) = 1 - contrast * cos(2 pi u),
// i.e. the mean speed times (1 - contrast) at the ends and (1 + contrast) in the middle.
// f(0) = 0, f(1) = 1, strictly increasing. `contrast` in [0, 1); throws
// base::InputError otherwise or when count < 2.
Eigen::VectorXd FastMiddleFractions(int count, double contrast);

// ResampleAtFractions(polyline, FastMiddleFractions(count, contrast)): the polyline's path
// traversed in `count` samples, slowly at both ends and fast in the middle.
Eigen::MatrixXd ResampleFastMiddle(const Eigen::MatrixXd& polyline, int count, double contrast);

}  // namespace ltldmp::learn::demos
