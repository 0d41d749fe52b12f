#include "learn/demos/curves.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "base/format_number.h"
#include "base/input_error.h"

namespace ltldmp::learn::demos {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string Num(double value) { return base::FormatSignificant(value, 17); }

void CheckFinite(const Eigen::MatrixXd& m, const std::string& where, const char* what) {
  if (m.allFinite()) return;
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      if (!std::isfinite(m(r, c))) {
        throw base::InputError(where + ": " + what + " (" + std::to_string(r) + ", " +
                               std::to_string(c) + ") must be finite, got " + Num(m(r, c)));
      }
    }
  }
}

void CheckPolyline(const Eigen::MatrixXd& polyline, const char* where) {
  if (polyline.rows() < 2 || polyline.cols() < 1) {
    throw base::InputError(
        std::string(where) + ": expected a polyline of at least 2 rows and 1 column, got " +
        std::to_string(polyline.rows()) + " x " + std::to_string(polyline.cols()));
  }
  CheckFinite(polyline, where, "polyline entry");
}

}  // namespace

NaturalCubicSpline::NaturalCubicSpline(const Eigen::MatrixXd& knots) : knots_(knots) {
  const char* where = "NaturalCubicSpline";
  if (knots.rows() < 2 || knots.cols() < 1) {
    throw base::InputError(std::string(where) +
                           ": expected at least 2 knots (rows) of dimension >= 1, got " +
                           std::to_string(knots.rows()) + " x " + std::to_string(knots.cols()));
  }
  CheckFinite(knots, where, "knot entry");
  const Eigen::Index k_count = knots.rows();
  parameters_.resize(k_count);
  parameters_(0) = 0.0;
  for (Eigen::Index k = 1; k < k_count; ++k) {
    const double chord = (knots.row(k) - knots.row(k - 1)).norm();
    if (!(chord > 0.0)) {
      throw base::InputError(std::string(where) + ": knots " + std::to_string(k - 1) + " and " +
                             std::to_string(k) +
                             " coincide; consecutive knots must differ (chord length > 0)");
    }
    parameters_(k) = parameters_(k - 1) + chord;
  }

  // Second derivatives M_k from the tridiagonal system of the natural spline
  //   h_{k-1} M_{k-1} + 2 (h_{k-1} + h_k) M_k + h_k M_{k+1}
  //     = 6 ((q_{k+1} - q_k) / h_k - (q_k - q_{k-1}) / h_{k-1}),   M_0 = M_{K-1} = 0,
  // solved by the Thomas algorithm (the matrix is strictly diagonally dominant, so no pivoting
  // is needed), all D columns at once.
  second_ = Eigen::MatrixXd::Zero(k_count, knots.cols());
  const Eigen::Index n = k_count - 2;
  if (n > 0) {
    Eigen::VectorXd diag(n), upper(n);
    Eigen::MatrixXd rhs(n, knots.cols());
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Index k = i + 1;
      const double h0 = parameters_(k) - parameters_(k - 1);
      const double h1 = parameters_(k + 1) - parameters_(k);
      diag(i) = 2.0 * (h0 + h1);
      upper(i) = h1;
      rhs.row(i) =
          6.0 * ((knots.row(k + 1) - knots.row(k)) / h1 - (knots.row(k) - knots.row(k - 1)) / h0);
    }
    for (Eigen::Index i = 1; i < n; ++i) {
      const double lower = parameters_(i + 1) - parameters_(i);  // h_{k-1} of row i
      const double factor = lower / diag(i - 1);
      diag(i) -= factor * upper(i - 1);
      rhs.row(i) -= factor * rhs.row(i - 1);
    }
    second_.row(n) = rhs.row(n - 1) / diag(n - 1);
    for (Eigen::Index i = n - 2; i >= 0; --i) {
      second_.row(i + 1) = (rhs.row(i) - upper(i) * second_.row(i + 2)) / diag(i);
    }
  }
}

double NaturalCubicSpline::CheckParameter(double s, const char* where) const {
  // A parameter computed as fraction * length_parameter() may round just past an end.
  const double tolerance = 1e-12 * length_parameter();
  if (!(s >= -tolerance && s <= length_parameter() + tolerance)) {
    throw base::InputError(std::string("NaturalCubicSpline::") + where +
                           ": parameter s = " + Num(s) + " outside the spline's range [0, " +
                           Num(length_parameter()) + "]");
  }
  return std::clamp(s, 0.0, length_parameter());
}

int NaturalCubicSpline::Segment(double s) const {
  const double* begin = parameters_.data();
  const double* end = begin + parameters_.size();
  const int upper = static_cast<int>(std::upper_bound(begin, end, s) - begin);
  return std::clamp(upper - 1, 0, num_knots() - 2);
}

Eigen::VectorXd NaturalCubicSpline::Evaluate(double s) const {
  s = CheckParameter(s, "Evaluate");
  const int i = Segment(s);
  const double h = parameters_(i + 1) - parameters_(i);
  const double a = parameters_(i + 1) - s;
  const double b = s - parameters_(i);
  const auto m0 = second_.row(i);
  const auto m1 = second_.row(i + 1);
  const Eigen::RowVectorXd y = (m0 * (a * a * a) + m1 * (b * b * b)) / (6.0 * h) +
                               (knots_.row(i) - m0 * (h * h / 6.0)) * (a / h) +
                               (knots_.row(i + 1) - m1 * (h * h / 6.0)) * (b / h);
  return y.transpose();
}

Eigen::VectorXd NaturalCubicSpline::Derivative(double s, int order) const {
  if (order < 1 || order > 3) {
    throw base::InputError("NaturalCubicSpline::Derivative: order must be 1, 2 or 3, got " +
                           std::to_string(order));
  }
  s = CheckParameter(s, "Derivative");
  const int i = Segment(s);
  const double h = parameters_(i + 1) - parameters_(i);
  const double a = parameters_(i + 1) - s;
  const double b = s - parameters_(i);
  const auto m0 = second_.row(i);
  const auto m1 = second_.row(i + 1);
  Eigen::RowVectorXd d;
  if (order == 1) {
    d = (m1 * (b * b) - m0 * (a * a)) / (2.0 * h) + (knots_.row(i + 1) - knots_.row(i)) / h -
        (m1 - m0) * (h / 6.0);
  } else if (order == 2) {
    d = (m0 * a + m1 * b) / h;
  } else {
    d = (m1 - m0) / h;
  }
  return d.transpose();
}

Eigen::MatrixXd NaturalCubicSpline::Sample(int count) const {
  if (count < 2) {
    throw base::InputError("NaturalCubicSpline::Sample: count must be >= 2, got " +
                           std::to_string(count));
  }
  // Evaluate() inlined with a running segment index: dense sampling (10,000 points per
  // demonstration) must not allocate per point.
  const int d_count = dim();
  Eigen::MatrixXd points(count, d_count);
  const double length = length_parameter();
  int i = 0;
  for (int j = 0; j < count; ++j) {
    const double s = j == count - 1 ? length : length * j / (count - 1);
    while (i < num_knots() - 2 && s >= parameters_(i + 1)) ++i;
    const double h = parameters_(i + 1) - parameters_(i);
    const double a = parameters_(i + 1) - s;
    const double b = s - parameters_(i);
    for (int d = 0; d < d_count; ++d) {
      const double m0 = second_(i, d);
      const double m1 = second_(i + 1, d);
      points(j, d) = (m0 * (a * a * a) + m1 * (b * b * b)) / (6.0 * h) +
                     (knots_(i, d) - m0 * (h * h / 6.0)) * (a / h) +
                     (knots_(i + 1, d) - m1 * (h * h / 6.0)) * (b / h);
    }
  }
  points.row(0) = knots_.row(0);
  points.row(count - 1) = knots_.row(num_knots() - 1);
  return points;
}

Eigen::VectorXd CumulativeLength(const Eigen::MatrixXd& polyline) {
  if (polyline.rows() < 1 || polyline.cols() < 1) {
    throw base::InputError("CumulativeLength: expected a non-empty polyline, got " +
                           std::to_string(polyline.rows()) + " x " +
                           std::to_string(polyline.cols()));
  }
  CheckFinite(polyline, "CumulativeLength", "polyline entry");
  // Plain loops: this runs over 10,000-row dense curves, also in unoptimised builds.
  const Eigen::Index rows = polyline.rows();
  Eigen::VectorXd length(rows);
  length(0) = 0.0;
  for (Eigen::Index t = 1; t < rows; ++t) {
    double squared = 0.0;
    for (Eigen::Index d = 0; d < polyline.cols(); ++d) {
      const double delta = polyline(t, d) - polyline(t - 1, d);
      squared += delta * delta;
    }
    length(t) = length(t - 1) + std::sqrt(squared);
  }
  return length;
}

Eigen::MatrixXd ResampleAtFractions(const Eigen::MatrixXd& polyline,
                                    const Eigen::VectorXd& fractions) {
  CheckPolyline(polyline, "ResampleAtFractions");
  for (Eigen::Index j = 0; j < fractions.size(); ++j) {
    if (!(fractions(j) >= 0.0 && fractions(j) <= 1.0)) {
      throw base::InputError("ResampleAtFractions: fraction " + std::to_string(j) +
                             " must lie in [0, 1], got " + Num(fractions(j)));
    }
  }
  const Eigen::VectorXd cumulative = CumulativeLength(polyline);
  const Eigen::Index last = polyline.rows() - 1;
  const double total = cumulative(last);
  if (!(total > 0.0)) {
    throw base::InputError(
        "ResampleAtFractions: the polyline has zero length (all its points coincide)");
  }
  const double* begin = cumulative.data();
  const double* end = begin + cumulative.size();
  Eigen::MatrixXd points(fractions.size(), polyline.cols());
  for (Eigen::Index j = 0; j < fractions.size(); ++j) {
    const double f = fractions(j);
    if (f == 0.0) {
      points.row(j) = polyline.row(0);
      continue;
    }
    if (f == 1.0) {
      points.row(j) = polyline.row(last);
      continue;
    }
    const double target = f * total;
    // The last vertex at or before `target`; the segment after it has positive length
    // because cumulative(i + 1) > target >= cumulative(i).
    Eigen::Index i = (std::upper_bound(begin, end, target) - begin) - 1;
    i = std::clamp<Eigen::Index>(i, 0, last - 1);
    const double segment = cumulative(i + 1) - cumulative(i);
    if (!(segment > 0.0)) {  // only when rounding put `target` at the very end
      points.row(j) = polyline.row(i + 1);
      continue;
    }
    const double w = std::clamp((target - cumulative(i)) / segment, 0.0, 1.0);
    points.row(j) = (1.0 - w) * polyline.row(i) + w * polyline.row(i + 1);
  }
  return points;
}

Eigen::MatrixXd ResampleByArcLength(const Eigen::MatrixXd& polyline, int count) {
  if (count < 2) {
    throw base::InputError("ResampleByArcLength: count must be >= 2, got " + std::to_string(count));
  }
  Eigen::VectorXd fractions(count);
  for (int j = 0; j < count; ++j) fractions(j) = static_cast<double>(j) / (count - 1);
  fractions(count - 1) = 1.0;
  return ResampleAtFractions(polyline, fractions);
}

Eigen::VectorXd FastMiddleFractions(int count, double contrast) {
  if (count < 2) {
    throw base::InputError("FastMiddleFractions: count must be >= 2, got " + std::to_string(count));
  }
  if (!(contrast >= 0.0 && contrast < 1.0)) {
    throw base::InputError(
        "FastMiddleFractions: contrast must lie in [0, 1) (speed 1 - contrast at the ends "
        "must stay positive), got " +
        Num(contrast));
  }
  Eigen::VectorXd fractions(count);
  for (int j = 0; j < count; ++j) {
    const double u = static_cast<double>(j) / (count - 1);
    fractions(j) = u - contrast * std::sin(2.0 * kPi * u) / (2.0 * kPi);
  }
  // sin(2 pi) is not exactly 0 in floating point: pin the ends.
  fractions(0) = 0.0;
  fractions(count - 1) = 1.0;
  return fractions;
}

Eigen::MatrixXd ResampleFastMiddle(const Eigen::MatrixXd& polyline, int count, double contrast) {
  return ResampleAtFractions(polyline, FastMiddleFractions(count, contrast));
}

}  // namespace ltldmp::learn::demos
