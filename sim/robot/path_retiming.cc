#include "sim/robot/path_retiming.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "base/check.h"
#include "base/format_number.h"

namespace ltldmp::sim {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string Num(double value) { return base::FormatSignificant(value, 6); }

std::string IntervalText(double lo, double hi) { return "[" + Num(lo) + ", " + Num(hi) + "]"; }

void CheckOptionField(const char* name, double value) {
  if (!std::isfinite(value) || value <= 0.0 || value > 1e-3) {
    throw base::InputError(std::string("RetimingOptions.") + name +
                           ": expected a finite value in (0, 1e-3], got " + Num(value));
  }
}

void RequireShape(const char* name, const Eigen::MatrixXd& m, Eigen::Index rows,
                  Eigen::Index cols) {
  if (m.rows() != rows || m.cols() != cols) {
    throw base::InputError(std::string("RetimingProblem.") + name + ": expected " +
                           std::to_string(rows) + " x " + std::to_string(cols) +
                           " (grid points x rows), got " + std::to_string(m.rows()) + " x " +
                           std::to_string(m.cols()));
  }
}

void RequireFinite(const char* name, const Eigen::MatrixXd& m) {
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      if (!std::isfinite(m(i, j))) {
        throw base::InputError(std::string("RetimingProblem.") + name + " at grid point " +
                               std::to_string(i) + ", row " + std::to_string(j) +
                               ": expected a finite value, got " + Num(m(i, j)));
      }
    }
  }
}

void ValidateProblem(const RetimingProblem& p) {
  const Eigen::Index points = p.s.size();
  if (points < 2) {
    throw base::InputError("RetimingProblem.s: expected at least 2 grid points, got " +
                           std::to_string(points));
  }
  for (Eigen::Index i = 0; i < points; ++i) {
    if (!std::isfinite(p.s(i))) {
      throw base::InputError("RetimingProblem.s at grid point " + std::to_string(i) +
                             ": expected a finite value, got " + Num(p.s(i)));
    }
    if (i > 0 && !(p.s(i) > p.s(i - 1))) {
      throw base::InputError("RetimingProblem.s at grid point " + std::to_string(i) +
                             ": expected strictly increasing values, got " + Num(p.s(i)) +
                             " after " + Num(p.s(i - 1)));
    }
  }
  const Eigen::Index rows = p.a.cols();
  RequireShape("a", p.a, points, rows);
  RequireShape("b", p.b, points, rows);
  RequireShape("c", p.c, points, rows);
  RequireShape("lower", p.lower, points, rows);
  RequireShape("upper", p.upper, points, rows);
  RequireFinite("a", p.a);
  RequireFinite("b", p.b);
  RequireFinite("c", p.c);
  for (Eigen::Index i = 0; i < points; ++i) {
    for (Eigen::Index j = 0; j < rows; ++j) {
      const double lo = p.lower(i, j), hi = p.upper(i, j);
      if (std::isnan(lo) || std::isnan(hi) || lo == kInf || hi == -kInf || lo > hi) {
        throw base::InputError("RetimingProblem bounds at grid point " + std::to_string(i) +
                               ", row " + std::to_string(j) +
                               ": expected lower <= upper (lower < +inf, upper > -inf), got " +
                               IntervalText(lo, hi));
      }
    }
  }
  if (p.x_max.size() != points) {
    throw base::InputError("RetimingProblem.x_max: expected " + std::to_string(points) +
                           " values (one per grid point), got " + std::to_string(p.x_max.size()));
  }
  for (Eigen::Index i = 0; i < points; ++i) {
    if (!std::isfinite(p.x_max(i)) || p.x_max(i) < 0.0) {
      throw base::InputError("RetimingProblem.x_max at grid point " + std::to_string(i) +
                             ": expected a finite value >= 0, got " + Num(p.x_max(i)));
    }
  }
  if (!std::isfinite(p.x_start) || p.x_start < 0.0) {
    throw base::InputError("RetimingProblem.x_start: expected a finite value >= 0, got " +
                           Num(p.x_start));
  }
  if (!std::isfinite(p.x_end_min) || !std::isfinite(p.x_end_max) || p.x_end_min < 0.0 ||
      p.x_end_min > p.x_end_max) {
    throw base::InputError(
        "RetimingProblem.x_end_min, x_end_max: expected finite 0 <= x_end_min <= x_end_max, "
        "got " +
        IntervalText(p.x_end_min, p.x_end_max));
  }
}

// The half-planes of one grid point's rows, normalised to unit normals. Rows with a = b = 0
// have no half-plane: they hold or fail whatever (u, x) is, which StaticRowFails checks.
void AppendRowPlanes(const RetimingProblem& p, Eigen::Index i, Eigen::Index j,
                     std::vector<internal::HalfPlane>& planes) {
  const double a = p.a(i, j), b = p.b(i, j), c = p.c(i, j);
  const double norm = std::hypot(a, b);
  if (norm == 0.0) return;
  if (p.upper(i, j) != kInf) planes.push_back({a / norm, b / norm, (p.upper(i, j) - c) / norm});
  if (p.lower(i, j) != -kInf) planes.push_back({-a / norm, -b / norm, (c - p.lower(i, j)) / norm});
}

bool StaticRowFails(const RetimingProblem& p, Eigen::Index i, Eigen::Index j, double tolerance) {
  if (p.a(i, j) != 0.0 || p.b(i, j) != 0.0) return false;
  const double c = p.c(i, j), slack = tolerance * std::max(1.0, std::abs(c));
  return c < p.lower(i, j) - slack || c > p.upper(i, j) + slack;
}

void AppendXBounds(double lo, double hi, std::vector<internal::HalfPlane>& planes) {
  planes.push_back({0.0, 1.0, hi});
  planes.push_back({0.0, -1.0, -lo});
}

// x + 2 delta u in [k_lo, k_hi]: the next state lands in the next controllable set.
void AppendReach(double delta, double k_lo, double k_hi, std::vector<internal::HalfPlane>& planes) {
  const double a = 2.0 * delta, norm = std::hypot(a, 1.0);
  planes.push_back({a / norm, 1.0 / norm, k_hi / norm});
  planes.push_back({-a / norm, -1.0 / norm, -k_lo / norm});
}

// The interval of u that the half-planes allow at a fixed x (u-free rows are ignored: the
// projection that produced x has already accounted for them).
internal::Interval UAtX(const std::vector<internal::HalfPlane>& planes, double x) {
  internal::Interval u{-kInf, kInf, false};
  for (const internal::HalfPlane& h : planes) {
    if (h.a > 0.0) {
      u.hi = std::min(u.hi, (h.d - h.b * x) / h.a);
    } else if (h.a < 0.0) {
      u.lo = std::max(u.lo, (h.d - h.b * x) / h.a);
    }
  }
  u.empty = u.lo > u.hi;
  return u;
}

// " together with rows 0..j-1" ("" for the first row).
std::string EarlierRows(Eigen::Index j) {
  if (j == 0) return "";
  if (j == 1) return " together with row 0";
  return " together with rows 0.." + std::to_string(j - 1);
}

std::string RowText(const RetimingProblem& p, Eigen::Index i, Eigen::Index j) {
  return "row " + std::to_string(j) + " (" + Num(p.a(i, j)) + " u + " + Num(p.b(i, j)) + " x + " +
         Num(p.c(i, j)) + " in " + IntervalText(p.lower(i, j), p.upper(i, j)) + ")";
}

// Why no (u, x) with x in [x_lo, x_hi] satisfies grid point i's rows (and, when `reach` is
// set, lands in [k_lo, k_hi] at point i + 1): names the first row that fails alone, else the
// first row whose addition empties the set. Returns the exception to throw.
RetimingInfeasible Diagnose(const RetimingProblem& p, Eigen::Index i, double x_lo, double x_hi,
                            bool reach, double k_lo, double k_hi, const std::string& what,
                            const RetimingOptions& options) {
  const int index = static_cast<int>(i);
  const std::string where = "path retiming: " + what + " at grid point " + std::to_string(i) +
                            " (s = " + Num(p.s(i)) + "): ";
  const std::string x_text =
      x_lo == x_hi ? "x = " + Num(x_lo) : "any x = s-dot^2 in " + IntervalText(x_lo, x_hi);
  const Eigen::Index rows = p.a.cols();
  std::vector<internal::HalfPlane> planes;
  auto empty = [&](const std::vector<internal::HalfPlane>& h) {
    return internal::ProjectOntoX(h, options.tolerance, options.parallel_tolerance).empty;
  };
  if (x_lo > x_hi + options.tolerance) {
    return RetimingInfeasible(where + "the bounds on x leave nothing: " + IntervalText(x_lo, x_hi),
                              index, -1);
  }
  for (Eigen::Index j = 0; j < rows; ++j) {
    planes.clear();
    AppendXBounds(x_lo, x_hi, planes);
    AppendRowPlanes(p, i, j, planes);
    if (StaticRowFails(p, i, j, options.tolerance) || empty(planes)) {
      return RetimingInfeasible(
          where + "constraint " + RowText(p, i, j) + " cannot hold for " + x_text, index,
          static_cast<int>(j));
    }
  }
  planes.clear();
  AppendXBounds(x_lo, x_hi, planes);
  for (Eigen::Index j = 0; j < rows; ++j) {
    AppendRowPlanes(p, i, j, planes);
    if (empty(planes)) {
      return RetimingInfeasible(where + "constraint " + RowText(p, i, j) + " cannot hold" +
                                    EarlierRows(j) + " for " + x_text,
                                index, static_cast<int>(j));
    }
  }
  if (reach) {
    const std::string k_text = "reaching the controllable set " + IntervalText(k_lo, k_hi) +
                               " of grid point " + std::to_string(i + 1);
    planes.clear();
    AppendXBounds(x_lo, x_hi, planes);
    AppendReach(p.s(i + 1) - p.s(i), k_lo, k_hi, planes);
    for (Eigen::Index j = 0; j < rows; ++j) {
      AppendRowPlanes(p, i, j, planes);
      if (empty(planes)) {
        return RetimingInfeasible(where + "constraint " + RowText(p, i, j) + " cannot hold" +
                                      EarlierRows(j) + " for " + x_text + " while " + k_text,
                                  index, static_cast<int>(j));
      }
    }
    return RetimingInfeasible(
        where + "no single row is to blame: " + x_text + " and " + k_text + " leave nothing", index,
        -1);
  }
  return RetimingInfeasible(where + "no single row is to blame; " + x_text + " leaves nothing",
                            index, -1);
}

// The largest violation of grid point i's rows at (u, x), in the units the tolerance is
// stated in, and the row where it occurs.
std::pair<double, Eigen::Index> WorstViolation(const RetimingProblem& p, Eigen::Index i, double u,
                                               double x) {
  double worst = 0.0;
  Eigen::Index worst_row = -1;
  for (Eigen::Index j = 0; j < p.a.cols(); ++j) {
    const double value = p.a(i, j) * u + p.b(i, j) * x + p.c(i, j);
    const double norm = std::hypot(p.a(i, j), p.b(i, j));
    const double scale = norm > 0.0 ? norm : std::max(1.0, std::abs(p.c(i, j)));
    const double violation = std::max(p.lower(i, j) - value, value - p.upper(i, j)) / scale;
    if (violation > worst) {
      worst = violation;
      worst_row = j;
    }
  }
  return {worst, worst_row};
}

// The quintic Hermite coefficients of one interval of one joint, in tau = (s - s_i) / h.
struct Quintic {
  double c[6];
};

Quintic HermiteQuintic(double p0, double v0, double a0, double p1, double v1, double a1, double h) {
  Quintic q;
  q.c[0] = p0;
  q.c[1] = v0 * h;
  q.c[2] = 0.5 * a0 * h * h;
  const double dp = p1 - (q.c[0] + q.c[1] + q.c[2]);
  const double dv = v1 * h - (q.c[1] + 2.0 * q.c[2]);
  const double da = a1 * h * h - 2.0 * q.c[2];
  q.c[3] = 10.0 * dp - 4.0 * dv + 0.5 * da;
  q.c[4] = -15.0 * dp + 7.0 * dv - da;
  q.c[5] = 6.0 * dp - 3.0 * dv + 0.5 * da;
  return q;
}

// The interval [grid_i, grid_{i+1}] holding s (the last one for s at or past the end).
Eigen::Index IntervalOf(const Eigen::VectorXd& grid, double s) {
  const Eigen::Index n = grid.size();
  const double* begin = grid.data();
  const Eigen::Index i = std::upper_bound(begin, begin + n, s) - begin - 1;
  return std::clamp<Eigen::Index>(i, 0, n - 2);
}

}  // namespace

void RetimingOptions::Validate() const {
  CheckOptionField("tolerance", tolerance);
  CheckOptionField("parallel_tolerance", parallel_tolerance);
}

namespace internal {

Interval ProjectOntoX(const std::vector<HalfPlane>& planes, double tolerance,
                      double parallel_tolerance) {
  Interval x{-kInf, kInf, false};
  for (const HalfPlane& h : planes) {
    if (h.a != 0.0) continue;
    if (h.b > 0.0) {
      x.hi = std::min(x.hi, h.d / h.b);
    } else if (h.b < 0.0) {
      x.lo = std::max(x.lo, h.d / h.b);
    } else if (h.d < -tolerance) {
      x.empty = true;
      return x;
    }
  }
  // Each pair of an upper bound on u (a_p > 0) and a lower one (a_q < 0) gives, with the
  // positive weights -a_q and a_p, the u-free consequence alpha x <= beta; together with the
  // u-free rows these are exactly the projection (Fourier-Motzkin).
  for (const HalfPlane& p : planes) {
    if (!(p.a > 0.0)) continue;
    for (const HalfPlane& q : planes) {
      if (!(q.a < 0.0)) continue;
      const double alpha = p.a * q.b - q.a * p.b;
      const double beta = p.a * q.d - q.a * p.d;
      if (std::abs(alpha) <= parallel_tolerance) {
        // Parallel: a strip in u, empty when its width beta / (weights) is negative.
        if (beta < -tolerance * (p.a - q.a)) {
          x.empty = true;
          return x;
        }
      } else if (alpha > 0.0) {
        x.hi = std::min(x.hi, beta / alpha);
      } else {
        x.lo = std::max(x.lo, beta / alpha);
      }
    }
  }
  if (x.lo > x.hi) {
    if (x.lo > x.hi + tolerance) {
      x.empty = true;
      return x;
    }
    const double mid = 0.5 * (x.lo + x.hi);
    x.lo = x.hi = mid;
  }
  return x;
}

LpSolution SolveLp2(const std::vector<HalfPlane>& planes, double cost_u, double cost_x,
                    double tolerance, double parallel_tolerance) {
  // Coordinates (v, w) with w along the cost and v across it: z = v e2 + w e1.
  double norm = std::hypot(cost_u, cost_x);
  double e1u = 0.0, e1x = 1.0;
  if (norm > 0.0) {
    e1u = cost_u / norm;
    e1x = cost_x / norm;
  }
  const double e2u = -e1x, e2x = e1u;
  std::vector<HalfPlane> rotated;
  rotated.reserve(planes.size());
  for (const HalfPlane& h : planes) {
    rotated.push_back({h.a * e2u + h.b * e2x, h.a * e1u + h.b * e1x, h.d});
  }
  const Interval w = ProjectOntoX(rotated, tolerance, parallel_tolerance);
  LpSolution solution;
  if (w.empty) return solution;
  double w_star = w.lo;
  if (norm == 0.0) {
    w_star = std::isfinite(w.lo) ? w.lo : (std::isfinite(w.hi) ? w.hi : 0.0);
  } else if (!std::isfinite(w.lo)) {
    solution.status = LpStatus::kUnbounded;
    return solution;
  }
  const Interval v = UAtX(rotated, w_star);
  double v_star = 0.0;
  if (std::isfinite(v.lo) && std::isfinite(v.hi)) {
    v_star = 0.5 * (v.lo + v.hi);
  } else if (std::isfinite(v.lo)) {
    v_star = v.lo;
  } else if (std::isfinite(v.hi)) {
    v_star = v.hi;
  }
  solution.status = LpStatus::kOptimal;
  solution.u = v_star * e2u + w_star * e1u;
  solution.x = v_star * e2x + w_star * e1x;
  return solution;
}

}  // namespace internal

namespace {

// The half-planes of every row of the problem at grid point i, into `planes` (cleared first).
void PointPlanes(const RetimingProblem& p, Eigen::Index i,
                 std::vector<internal::HalfPlane>& planes) {
  planes.clear();
  for (Eigen::Index j = 0; j < p.a.cols(); ++j) AppendRowPlanes(p, i, j, planes);
}

// Whether every row without u and x (a static limit) holds at grid point i.
bool StaticRowsHold(const RetimingProblem& p, Eigen::Index i, double tol) {
  for (Eigen::Index j = 0; j < p.a.cols(); ++j) {
    if (StaticRowFails(p, i, j, tol)) return false;
  }
  return true;
}

// Backward pass: the controllable sets K_N from the end range, then each K_i from K_{i+1},
// into result.controllable_min/max. Throws RetimingInfeasible where one is empty.
void ControllableSets(const RetimingProblem& p, const RetimingOptions& options,
                      RetimedPath& result) {
  const Eigen::Index n = p.s.size() - 1;
  const double tol = options.tolerance, par = options.parallel_tolerance;
  result.controllable_min.resize(n + 1);
  result.controllable_max.resize(n + 1);
  std::vector<internal::HalfPlane> planes;
  {
    const double lo = std::max(p.x_end_min, 0.0), hi = std::min(p.x_end_max, p.x_max(n));
    PointPlanes(p, n, planes);
    AppendXBounds(lo, hi, planes);
    const internal::Interval k = internal::ProjectOntoX(planes, tol, par);
    if (k.empty || !StaticRowsHold(p, n, tol)) {
      throw Diagnose(p, n, lo, hi, false, 0.0, 0.0,
                     "no admissible end speed (x_N in " + IntervalText(p.x_end_min, p.x_end_max) +
                         ", x_max " + Num(p.x_max(n)) + ")",
                     options);
    }
    result.controllable_min(n) = k.lo;
    result.controllable_max(n) = k.hi;
  }
  for (Eigen::Index i = n - 1; i >= 0; --i) {
    PointPlanes(p, i, planes);
    AppendXBounds(0.0, p.x_max(i), planes);
    AppendReach(p.s(i + 1) - p.s(i), result.controllable_min(i + 1), result.controllable_max(i + 1),
                planes);
    const internal::Interval k = internal::ProjectOntoX(planes, tol, par);
    if (k.empty || !StaticRowsHold(p, i, tol)) {
      throw Diagnose(p, i, 0.0, p.x_max(i), true, result.controllable_min(i + 1),
                     result.controllable_max(i + 1), "the controllable set is empty", options);
    }
    result.controllable_min(i) = k.lo;
    result.controllable_max(i) = k.hi;
  }
}

// The start condition, which must lie in K_0 (with an upper bound only: reach down to it).
double StartSpeed(const RetimingProblem& p, const RetimingOptions& options,
                  const RetimedPath& result) {
  const Eigen::Index n = p.s.size() - 1;
  const double tol = options.tolerance;
  const double x_start =
      p.x_start_is_upper_bound ? std::min(p.x_start, result.controllable_max(0)) : p.x_start;
  if (x_start < result.controllable_min(0) - tol || x_start > result.controllable_max(0) + tol) {
    throw Diagnose(
        p, 0, x_start, x_start, n > 0, result.controllable_min(1), result.controllable_max(1),
        "the start condition x_0 = " + Num(x_start) + " lies outside the controllable set " +
            IntervalText(result.controllable_min(0), result.controllable_max(0)),
        options);
  }
  return x_start;
}

// Forward pass: the largest u_i keeping x_{i+1} in K_{i+1}, into result.x and result.u.
void GreedyForward(const RetimingProblem& p, double x_start, RetimedPath& result) {
  const Eigen::Index n = p.s.size() - 1;
  std::vector<internal::HalfPlane> point_planes;
  result.x.resize(n + 1);
  result.u.resize(n + 1);
  result.x(0) = std::clamp(x_start, result.controllable_min(0), result.controllable_max(0));
  for (Eigen::Index i = 0; i < n; ++i) {
    const double delta = p.s(i + 1) - p.s(i), x = result.x(i);
    PointPlanes(p, i, point_planes);
    AppendReach(delta, result.controllable_min(i + 1), result.controllable_max(i + 1),
                point_planes);
    const internal::Interval u = UAtX(point_planes, x);
    // x_i in K_i makes the interval non-empty up to rounding; an empty one by rounding takes
    // its midpoint, and the check below catches anything beyond the tolerance.
    const double u_star = u.empty ? 0.5 * (u.lo + u.hi) : u.hi;
    result.x(i + 1) = std::clamp(x + 2.0 * delta * u_star, result.controllable_min(i + 1),
                                 result.controllable_max(i + 1));
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    result.u(i) = (result.x(i + 1) - result.x(i)) / (2.0 * (p.s(i + 1) - p.s(i)));
  }
  PointPlanes(p, n, point_planes);
  const internal::Interval u = UAtX(point_planes, result.x(n));
  result.u(n) = u.empty ? 0.5 * (u.lo + u.hi) : std::clamp(result.u(n - 1), u.lo, u.hi);
}

// Every row must hold within the tolerance: a violation here is never saturated away.
void CheckRows(const RetimingProblem& p, double tol, const RetimedPath& result) {
  const Eigen::Index n = p.s.size() - 1;
  for (Eigen::Index i = 0; i <= n; ++i) {
    const auto [violation, row] = WorstViolation(p, i, result.u(i), result.x(i));
    if (violation > tol) {
      throw RetimingInfeasible(
          "path retiming: numerical failure at grid point " + std::to_string(i) +
              " (s = " + Num(p.s(i)) + "): " + RowText(p, i, row) + " is violated by " +
              Num(violation) + " at u = " + Num(result.u(i)) + ", x = " + Num(result.x(i)) +
              " (tolerance " + Num(tol) + "); the rows are badly scaled",
          static_cast<int>(i), static_cast<int>(row));
    }
  }
}

// Time stamps: with constant u on an interval, s-dot is linear in t and the interval takes
// 2 delta / (s-dot_i + s-dot_{i+1}), finite unless s-dot is 0 at both ends.
void TimeStamps(const RetimingProblem& p, RetimedPath& result) {
  const Eigen::Index n = p.s.size() - 1;
  result.t.resize(n + 1);
  result.t(0) = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double speeds = std::sqrt(result.x(i)) + std::sqrt(result.x(i + 1));
    if (!(speeds > 0.0)) {
      throw RetimingInfeasible(
          "path retiming: the path stops between grid points " + std::to_string(i) + " and " +
              std::to_string(i + 1) + " (s = " + Num(p.s(i)) + " to " + Num(p.s(i + 1)) +
              "): the constraints allow only s-dot = 0 there (controllable sets " +
              IntervalText(result.controllable_min(i), result.controllable_max(i)) + " and " +
              IntervalText(result.controllable_min(i + 1), result.controllable_max(i + 1)) + ")",
          static_cast<int>(i), -1);
    }
    result.t(i + 1) = result.t(i) + 2.0 * (p.s(i + 1) - p.s(i)) / speeds;
  }
}

}  // namespace

RetimedPath RetimePath(const RetimingProblem& problem, const RetimingOptions& options) {
  options.Validate();
  ValidateProblem(problem);
  RetimedPath result;
  result.s = problem.s;
  ControllableSets(problem, options, result);
  GreedyForward(problem, StartSpeed(problem, options, result), result);
  CheckRows(problem, options.tolerance, result);
  TimeStamps(problem, result);
  return result;
}

PathTimeSample SamplePathTime(const RetimedPath& path, double t) {
  const Eigen::Index n = path.t.size() - 1;
  LTLDMP_DEMAND_GE(n, 1);
  PathTimeSample out;
  if (!(t < path.t(n))) {  // at or past the end (NaN too: the end state)
    out.s = path.s(n);
    out.s_dot = std::sqrt(path.x(n));
    out.s_ddot = path.u(n);
    return out;
  }
  t = std::max(t, 0.0);
  const Eigen::Index i = IntervalOf(path.t, t);
  const double tau = t - path.t(i);
  const double v0 = std::sqrt(path.x(i));
  const double v = std::max(v0 + path.u(i) * tau, 0.0);
  out.s = std::clamp(path.s(i) + 0.5 * tau * (v0 + v), path.s(i), path.s(i + 1));
  out.s_dot = v;
  out.s_ddot = path.u(i);
  return out;
}

JointSetpoint InterpolateJointPath(const JointPath& path, const Eigen::VectorXd& grid, double s) {
  const Eigen::Index points = grid.size(), joints = path.q.cols();
  if (points < 2 || path.q.rows() != points || path.dq.rows() != points ||
      path.ddq.rows() != points || path.dq.cols() != joints || path.ddq.cols() != joints) {
    throw base::InputError("JointPath: expected q, dq and ddq of " + std::to_string(points) +
                           " x J (grid points " + "x joints, at least 2 points), got " +
                           std::to_string(path.q.rows()) + " x " + std::to_string(path.q.cols()) +
                           ", " + std::to_string(path.dq.rows()) + " x " +
                           std::to_string(path.dq.cols()) + ", " + std::to_string(path.ddq.rows()) +
                           " x " + std::to_string(path.ddq.cols()));
  }
  s = std::clamp(s, grid(0), grid(points - 1));
  const Eigen::Index i = IntervalOf(grid, s);
  const double h = grid(i + 1) - grid(i), tau = (s - grid(i)) / h;
  JointSetpoint out;
  out.q.resize(joints);
  out.qd.resize(joints);
  out.qdd.resize(joints);
  for (Eigen::Index j = 0; j < joints; ++j) {
    const Quintic c = HermiteQuintic(path.q(i, j), path.dq(i, j), path.ddq(i, j), path.q(i + 1, j),
                                     path.dq(i + 1, j), path.ddq(i + 1, j), h);
    // Horner in tau for the value and both derivatives.
    double value = c.c[5], first = 5.0 * c.c[5], second = 20.0 * c.c[5];
    for (int k = 4; k >= 0; --k) value = value * tau + c.c[k];
    for (int k = 4; k >= 1; --k) first = first * tau + k * c.c[k];
    for (int k = 4; k >= 2; --k) second = second * tau + k * (k - 1) * c.c[k];
    out.q(j) = value;
    out.qd(j) = first / h;
    out.qdd(j) = second / (h * h);
  }
  return out;
}

JointSetpoint ComposeJointPath(const JointPath& path, const RetimedPath& timing, double t) {
  const PathTimeSample st = SamplePathTime(timing, t);
  JointSetpoint out = InterpolateJointPath(path, timing.s, st.s);
  // out holds q(s), q'(s), q''(s); the chain rule turns them into time derivatives.
  out.qdd = out.qd * st.s_ddot + out.qdd * (st.s_dot * st.s_dot);
  out.qd *= st.s_dot;
  return out;
}

RetimingProblem WithNextPointRows(const RetimingProblem& problem) {
  ValidateProblem(problem);
  const Eigen::Index points = problem.s.size(), rows = problem.a.cols();
  RetimingProblem out = problem;
  out.a.resize(points, 2 * rows);
  out.b.resize(points, 2 * rows);
  out.c.resize(points, 2 * rows);
  out.lower.resize(points, 2 * rows);
  out.upper.resize(points, 2 * rows);
  for (Eigen::Index i = 0; i < points; ++i) {
    const Eigen::Index next = std::min(i + 1, points - 1);
    const double delta = next > i ? problem.s(next) - problem.s(i) : 0.0;
    out.a.row(i) << problem.a.row(i), problem.a.row(next) + 2.0 * delta * problem.b.row(next);
    out.b.row(i) << problem.b.row(i), problem.b.row(next);
    out.c.row(i) << problem.c.row(i), problem.c.row(next);
    out.lower.row(i) << problem.lower.row(i), problem.lower.row(next);
    out.upper.row(i) << problem.upper.row(i), problem.upper.row(next);
  }
  return out;
}

RetimingProblem JointLimitProblem(const Eigen::VectorXd& grid, const JointPath& path,
                                  const Eigen::VectorXd& velocity_limit,
                                  const Eigen::VectorXd& acceleration_limit, double x_max) {
  const Eigen::Index points = grid.size(), joints = path.q.cols();
  if (path.dq.rows() != points || path.ddq.rows() != points || path.dq.cols() != joints ||
      path.ddq.cols() != joints) {
    throw base::InputError("JointLimitProblem: expected dq and ddq of " + std::to_string(points) +
                           " x " + std::to_string(joints) + " (grid points x joints), got " +
                           std::to_string(path.dq.rows()) + " x " + std::to_string(path.dq.cols()) +
                           " and " + std::to_string(path.ddq.rows()) + " x " +
                           std::to_string(path.ddq.cols()));
  }
  auto check_limits = [&](const char* name, const Eigen::VectorXd& limits) {
    if (limits.size() != joints) {
      throw base::InputError(std::string("JointLimitProblem: expected ") + std::to_string(joints) +
                             " " + name + " limits, got " + std::to_string(limits.size()));
    }
    for (Eigen::Index j = 0; j < joints; ++j) {
      if (!std::isfinite(limits(j)) || limits(j) <= 0.0) {
        throw base::InputError(std::string("JointLimitProblem: ") + name + " limit of joint " +
                               std::to_string(j) + ": expected a finite value > 0, got " +
                               Num(limits(j)));
      }
    }
  };
  check_limits("velocity", velocity_limit);
  check_limits("acceleration", acceleration_limit);
  RetimingProblem p;
  p.s = grid;
  p.a = Eigen::MatrixXd::Zero(points, 2 * joints);
  p.b.resize(points, 2 * joints);
  p.c = Eigen::MatrixXd::Zero(points, 2 * joints);
  p.lower.resize(points, 2 * joints);
  p.upper.resize(points, 2 * joints);
  for (Eigen::Index i = 0; i < points; ++i) {
    for (Eigen::Index j = 0; j < joints; ++j) {
      const double dq = path.dq(i, j);
      p.b(i, j) = dq * dq;
      p.lower(i, j) = -kInf;
      p.upper(i, j) = velocity_limit(j) * velocity_limit(j);
      p.a(i, joints + j) = dq;
      p.b(i, joints + j) = path.ddq(i, j);
      p.lower(i, joints + j) = -acceleration_limit(j);
      p.upper(i, joints + j) = acceleration_limit(j);
    }
  }
  p.x_max = Eigen::VectorXd::Constant(points, x_max);
  return p;
}

}  // namespace ltldmp::sim
