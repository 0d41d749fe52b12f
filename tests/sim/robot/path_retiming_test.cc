#include "sim/robot/path_retiming.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "base/input_error.h"
#include "base/uniform.h"
#include "tests/support/error_message.h"

namespace ltldmp::sim {
namespace {

using internal::HalfPlane;
using internal::LpStatus;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTol = 1e-9;  // RetimingOptions' default tolerance
constexpr int kTrials = 40;

double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * base::UniformUnit(rng);
}

HalfPlane Unit(double a, double b, double d) {
  const double n = std::hypot(a, b);
  return {a / n, b / n, d / n};
}

// ---------------------------------------------------------------------------------------------
// The two-variable LP against brute force.

struct BruteForce {
  bool feasible = false;
  double best = kInf;  // minimum of the cost over the feasible vertices
  double x_lo = kInf, x_hi = -kInf;
};

// Every intersection of two non-parallel boundary lines that satisfies all half-planes: for a
// bounded non-empty polygon the optimum of any linear cost is among them.
BruteForce EnumerateVertices(const std::vector<HalfPlane>& planes, double cu, double cx) {
  BruteForce out;
  for (size_t i = 0; i < planes.size(); ++i) {
    for (size_t j = i + 1; j < planes.size(); ++j) {
      const HalfPlane& p = planes[i];
      const HalfPlane& q = planes[j];
      const double det = p.a * q.b - p.b * q.a;
      if (std::abs(det) < 1e-9) continue;
      const double u = (p.d * q.b - p.b * q.d) / det;
      const double x = (p.a * q.d - p.d * q.a) / det;
      bool ok = true;
      for (const HalfPlane& h : planes) ok = ok && h.a * u + h.b * x <= h.d + 1e-9;
      if (!ok) continue;
      out.feasible = true;
      out.best = std::min(out.best, cu * u + cx * x);
      out.x_lo = std::min(out.x_lo, x);
      out.x_hi = std::max(out.x_hi, x);
    }
  }
  return out;
}

std::vector<HalfPlane> RandomPlanes(std::mt19937_64& rng, int count, double box) {
  std::vector<HalfPlane> planes;
  // A box keeps the polygon bounded, so brute force over vertices is exact.
  planes.push_back({1, 0, box});
  planes.push_back({-1, 0, box});
  planes.push_back({0, 1, box});
  planes.push_back({0, -1, box});
  for (int k = 0; k < count; ++k) {
    const double angle = Uniform(rng, 0.0, 2.0 * M_PI);
    planes.push_back({std::cos(angle), std::sin(angle), Uniform(rng, -1.0, 3.0)});
  }
  return planes;
}

TEST(SolveLp2, RandomProblemsMatchVertexEnumeration) {
  std::mt19937_64 rng(7);
  int feasible = 0, infeasible = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const std::vector<HalfPlane> planes = RandomPlanes(rng, 1 + trial % 15, 5.0);
    const double angle = Uniform(rng, 0.0, 2.0 * M_PI);
    const double cu = std::cos(angle), cx = std::sin(angle);
    const BruteForce brute = EnumerateVertices(planes, cu, cx);
    const internal::LpSolution lp = internal::SolveLp2(planes, cu, cx, kTol, 1e-12);
    if (!brute.feasible) {
      ++infeasible;
      EXPECT_EQ(lp.status, LpStatus::kInfeasible) << "trial " << trial;
      continue;
    }
    ++feasible;
    ASSERT_EQ(lp.status, LpStatus::kOptimal) << "trial " << trial;
    EXPECT_NEAR(cu * lp.u + cx * lp.x, brute.best, 1e-9) << "trial " << trial;
    for (const HalfPlane& h : planes) EXPECT_LE(h.a * lp.u + h.b * lp.x, h.d + 1e-9);
    const internal::Interval x = internal::ProjectOntoX(planes, kTol, 1e-12);
    ASSERT_FALSE(x.empty);
    EXPECT_NEAR(x.lo, brute.x_lo, 1e-9) << "trial " << trial;
    EXPECT_NEAR(x.hi, brute.x_hi, 1e-9) << "trial " << trial;
  }
  // Both kinds occur, so both branches were compared.
  EXPECT_GT(feasible, 200);
  EXPECT_GT(infeasible, 200);
}

TEST(SolveLp2, ParallelRows) {
  // Duplicates and same-direction parallels: the tighter one binds.
  std::vector<HalfPlane> planes = {
      Unit(1, 1, 2), Unit(1, 1, 2), Unit(2, 2, 3), {0, -1, 0}, {-1, 0, 0}};
  internal::LpSolution lp = internal::SolveLp2(planes, 0, -1, kTol, 1e-12);  // max x
  ASSERT_EQ(lp.status, LpStatus::kOptimal);
  EXPECT_NEAR(lp.x, 1.5, 1e-12);
  EXPECT_NEAR(lp.u, 0.0, 1e-12);
  // An antiparallel pair of zero width: the line u + x = 1, within x in [0, 1].
  planes = {Unit(1, 1, 1), Unit(-1, -1, -1), {0, 1, 1}, {0, -1, 0}};
  internal::Interval x = internal::ProjectOntoX(planes, kTol, 1e-12);
  ASSERT_FALSE(x.empty);
  EXPECT_DOUBLE_EQ(x.lo, 0.0);
  EXPECT_DOUBLE_EQ(x.hi, 1.0);
  lp = internal::SolveLp2(planes, 1, 0, kTol, 1e-12);  // min u on that segment: u = 0 at x = 1
  ASSERT_EQ(lp.status, LpStatus::kOptimal);
  EXPECT_NEAR(lp.u, 0.0, 1e-12);
  EXPECT_NEAR(lp.x, 1.0, 1e-12);
  // The same strip empty by less than the tolerance is kept, by more is empty.
  planes = {Unit(1, 1, 1), Unit(-1, -1, -1 - 1e-10), {0, 1, 1}, {0, -1, 0}};
  EXPECT_FALSE(internal::ProjectOntoX(planes, kTol, 1e-12).empty);
  planes = {Unit(1, 1, 1), Unit(-1, -1, -1 - 1e-6), {0, 1, 1}, {0, -1, 0}};
  EXPECT_TRUE(internal::ProjectOntoX(planes, kTol, 1e-12).empty);
  EXPECT_EQ(internal::SolveLp2(planes, 0, 1, kTol, 1e-12).status, LpStatus::kInfeasible);
  // Parallel rows in x alone: x <= 1 and x >= 2.
  planes = {{0, 1, 1}, {0, -1, -2}};
  EXPECT_TRUE(internal::ProjectOntoX(planes, kTol, 1e-12).empty);
}

TEST(SolveLp2, EmptySets) {
  // A triangle-free set: u >= 1, x >= 1, u + x <= 1.
  const std::vector<HalfPlane> planes = {{-1, 0, -1}, {0, -1, -1}, Unit(1, 1, 1)};
  EXPECT_TRUE(internal::ProjectOntoX(planes, kTol, 1e-12).empty);
  for (double angle = 0.0; angle < 6.3; angle += 0.5) {
    EXPECT_EQ(internal::SolveLp2(planes, std::cos(angle), std::sin(angle), kTol, 1e-12).status,
              LpStatus::kInfeasible);
  }
}

TEST(SolveLp2, UnboundedDirections) {
  // 0 <= x <= 1, u free: x is bounded, u is not.
  const std::vector<HalfPlane> strip = {{0, 1, 1}, {0, -1, 0}};
  internal::LpSolution lp = internal::SolveLp2(strip, 0, 1, kTol, 1e-12);
  ASSERT_EQ(lp.status, LpStatus::kOptimal);
  EXPECT_EQ(lp.x, 0.0);
  EXPECT_EQ(lp.u, 0.0);  // free across the cost: 0
  EXPECT_EQ(internal::SolveLp2(strip, 1, 0, kTol, 1e-12).status, LpStatus::kUnbounded);
  EXPECT_EQ(internal::SolveLp2(strip, -1, 0.3, kTol, 1e-12).status, LpStatus::kUnbounded);
  const internal::Interval x = internal::ProjectOntoX({{1, 0, 2}}, kTol, 1e-12);  // u <= 2
  EXPECT_FALSE(x.empty);
  EXPECT_EQ(x.lo, -kInf);
  EXPECT_EQ(x.hi, kInf);
  // A wedge u >= |x|: min u is 0 at the apex; min x is unbounded; no rows at all: feasible.
  const std::vector<HalfPlane> wedge = {Unit(-1, 1, 0), Unit(-1, -1, 0)};
  lp = internal::SolveLp2(wedge, 1, 0, kTol, 1e-12);
  ASSERT_EQ(lp.status, LpStatus::kOptimal);
  EXPECT_NEAR(lp.u, 0.0, 1e-15);
  EXPECT_NEAR(lp.x, 0.0, 1e-15);
  EXPECT_EQ(internal::SolveLp2(wedge, 0, 1, kTol, 1e-12).status, LpStatus::kUnbounded);
  EXPECT_EQ(internal::SolveLp2({}, 0, 0, kTol, 1e-12).status, LpStatus::kOptimal);
}

// ---------------------------------------------------------------------------------------------
// Problems.

// Joint paths q_j(s) = sum of three sines, with exact derivatives, on a grid over [0, S].
struct SinePath {
  std::vector<std::array<double, 9>> terms;  // per joint: 3 x (amplitude, frequency, phase)

  static SinePath Random(std::mt19937_64& rng, int joints) {
    SinePath p;
    for (int j = 0; j < joints; ++j) {
      std::array<double, 9> t{};
      for (int k = 0; k < 3; ++k) {
        t[3 * k] = Uniform(rng, -0.6, 0.6);
        t[3 * k + 1] = Uniform(rng, 0.5, 4.0);
        t[3 * k + 2] = Uniform(rng, 0.0, 6.3);
      }
      p.terms.push_back(t);
    }
    return p;
  }

  JointPath OnGrid(const Eigen::VectorXd& grid) const {
    const Eigen::Index n = grid.size(), joints = static_cast<Eigen::Index>(terms.size());
    JointPath path{Eigen::MatrixXd::Zero(n, joints), Eigen::MatrixXd::Zero(n, joints),
                   Eigen::MatrixXd::Zero(n, joints)};
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < joints; ++j) {
        const Eigen::Vector3d v = At(j, grid(i));
        path.q(i, j) = v(0);
        path.dq(i, j) = v(1);
        path.ddq(i, j) = v(2);
      }
    }
    return path;
  }

  Eigen::Vector3d At(Eigen::Index j, double s) const {
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    const auto& t = terms[j];
    for (int k = 0; k < 3; ++k) {
      const double amp = t[3 * k], w = t[3 * k + 1], arg = w * s + t[3 * k + 2];
      v(0) += amp * std::sin(arg);
      v(1) += amp * w * std::cos(arg);
      v(2) -= amp * w * w * std::sin(arg);
    }
    return v;
  }
};

Eigen::VectorXd RandomGrid(std::mt19937_64& rng, int points, double length) {
  Eigen::VectorXd grid(points);
  grid(0) = 0.0;
  for (int i = 1; i < points; ++i) grid(i) = grid(i - 1) + Uniform(rng, 0.5, 1.5);
  return grid * (length / grid(points - 1));
}

struct RandomCase {
  RetimingProblem problem;
  JointPath path;
  SinePath sines;
};

RandomCase MakeRandomCase(std::mt19937_64& rng, int min_points = 20, int max_points = 150) {
  RandomCase c;
  const int joints = 1 + static_cast<int>(rng() % 7);
  const int points = min_points + static_cast<int>(rng() % (max_points - min_points));
  const double length = Uniform(rng, 0.5, 4.0);
  const Eigen::VectorXd grid = RandomGrid(rng, points, length);
  c.sines = SinePath::Random(rng, joints);
  c.path = c.sines.OnGrid(grid);
  Eigen::VectorXd v(joints), a(joints);
  for (int j = 0; j < joints; ++j) {
    v(j) = Uniform(rng, 0.2, 3.0);
    a(j) = Uniform(rng, 0.5, 10.0);
  }
  c.problem = JointLimitProblem(grid, c.path, v, a, Uniform(rng, 0.5, 4.0));
  return c;
}

// The admissible u at grid point i for state x from the raw rows (no normalisation: an
// independent recomputation), optionally also landing in [k_lo, k_hi] at point i + 1.
struct URange {
  double lo = -kInf, hi = kInf;
  bool x_rows_hold = true;  // the rows without u hold at x
};

URange AdmissibleU(const RetimingProblem& p, Eigen::Index i, double x, bool reach, double k_lo,
                   double k_hi, double slack) {
  URange r;
  for (Eigen::Index j = 0; j < p.a.cols(); ++j) {
    const double a = p.a(i, j), rest = p.b(i, j) * x + p.c(i, j);
    const double scale = std::max(std::hypot(a, p.b(i, j)), 1e-300);
    const double lo = p.lower(i, j) - slack * scale, hi = p.upper(i, j) + slack * scale;
    if (a == 0.0) {
      r.x_rows_hold = r.x_rows_hold && rest >= lo && rest <= hi;
    } else if (a > 0.0) {
      r.lo = std::max(r.lo, (lo - rest) / a);
      r.hi = std::min(r.hi, (hi - rest) / a);
    } else {
      r.lo = std::max(r.lo, (hi - rest) / a);
      r.hi = std::min(r.hi, (lo - rest) / a);
    }
  }
  if (reach) {
    const double two_delta = 2.0 * (p.s(i + 1) - p.s(i));
    r.lo = std::max(r.lo, (k_lo - slack - x) / two_delta);
    r.hi = std::min(r.hi, (k_hi + slack - x) / two_delta);
  }
  return r;
}

bool Admissible(const RetimingProblem& p, Eigen::Index i, double x, bool reach, double k_lo,
                double k_hi, double slack) {
  const URange r = AdmissibleU(p, i, x, reach, k_lo, k_hi, slack);
  return r.x_rows_hold && r.lo <= r.hi && x >= -slack && x <= p.x_max(i) + slack;
}

// Every row at every grid point, recomputed from the problem.
void ExpectFeasible(const RetimingProblem& p, const RetimedPath& r, const std::string& label) {
  const Eigen::Index n = p.s.size() - 1;
  ASSERT_EQ(r.x.size(), n + 1);
  for (Eigen::Index i = 0; i <= n; ++i) {
    EXPECT_GE(r.x(i), 0.0) << label << " point " << i;
    EXPECT_LE(r.x(i), p.x_max(i) + kTol) << label << " point " << i;
    for (Eigen::Index j = 0; j < p.a.cols(); ++j) {
      const double value = p.a(i, j) * r.u(i) + p.b(i, j) * r.x(i) + p.c(i, j);
      const double slack = kTol * std::max(std::hypot(p.a(i, j), p.b(i, j)), 1.0);
      EXPECT_GE(value, p.lower(i, j) - slack) << label << " point " << i << " row " << j;
      EXPECT_LE(value, p.upper(i, j) + slack) << label << " point " << i << " row " << j;
    }
    if (i < n) {
      EXPECT_NEAR(r.x(i + 1), r.x(i) + 2.0 * (p.s(i + 1) - p.s(i)) * r.u(i), 1e-12)
          << label << " point " << i;
      EXPECT_GT(r.t(i + 1), r.t(i)) << label << " point " << i;
    }
  }
  EXPECT_EQ(r.t(0), 0.0);
  EXPECT_GE(r.x(n), p.x_end_min - kTol) << label;
  EXPECT_LE(r.x(n), p.x_end_max + kTol) << label;
}

// ---------------------------------------------------------------------------------------------
// Retiming.

// A 1-DOF straight path q(s) = L s (plan duration 1 s) on N intervals under |v| <= V,
// |a| <= A, rest to rest.
double StraightLineDuration(double length, double v_max, double a_max, int intervals) {
  const Eigen::VectorXd grid = Eigen::VectorXd::LinSpaced(intervals + 1, 0.0, 1.0);
  JointPath path{length * grid, Eigen::VectorXd::Constant(intervals + 1, length),
                 Eigen::VectorXd::Zero(intervals + 1)};
  const RetimingProblem p = JointLimitProblem(grid, path, Eigen::VectorXd::Constant(1, v_max),
                                              Eigen::VectorXd::Constant(1, a_max), 1e6);
  const RetimedPath r = RetimePath(p);
  ExpectFeasible(p, r, "straight line");
  return r.duration();
}

TEST(RetimePath, StraightLineMatchesTheTrapezoidalProfile) {
  struct Case {
    double length, v_max, a_max, analytic;
    const char* name;
  };
  const Case cases[] = {
      {1.0, 0.5, 1.0, 0.5 / 1.0 + 1.0 / 0.5, "trapezoidal V/A + L/V"},
      {1.0, 0.7, 1.3, 0.7 / 1.3 + 1.0 / 0.7, "trapezoidal V/A + L/V"},
      {0.1, 1.0, 1.0, 2.0 * std::sqrt(0.1 / 1.0), "triangular 2 sqrt(L/A)"},
      {2.0, 1.5, 4.0, 1.5 / 4.0 + 2.0 / 1.5, "trapezoidal V/A + L/V"},
  };
  for (const Case& c : cases) {
    std::printf("%s, L %g V %g A %g: analytic %.6f s\n", c.name, c.length, c.v_max, c.a_max,
                c.analytic);
    // Odd N: the switching points fall inside grid cells (on the grid the result is exact).
    double error_101 = 0.0, error_1601 = 0.0;
    for (int n : {25, 51, 101, 201, 401, 801, 1601}) {
      const double duration = StraightLineDuration(c.length, c.v_max, c.a_max, n);
      const double error = std::abs(duration - c.analytic) / c.analytic;
      std::printf("  N %4d: %.6f s, relative error %.2e\n", n, duration, error);
      if (n >= 101) {
        EXPECT_LT(error, 0.01) << c.name << " N " << n;
      }
      if (n == 101) error_101 = error;
      if (n == 1601) error_1601 = error;
    }
    EXPECT_LT(error_1601, 0.2 * error_101) << c.name;  // converging, about as 1 / N
  }
}

TEST(RetimePath, LooseLimitsKeepThePlanTiming) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < kTrials; ++trial) {
    RandomCase c = MakeRandomCase(rng);
    const Eigen::Index joints = c.path.q.cols();
    RetimingProblem& p = c.problem;
    p = JointLimitProblem(p.s, c.path, Eigen::VectorXd::Constant(joints, 1e3),
                          Eigen::VectorXd::Constant(joints, 1e4), 1.0);
    p.x_start = p.x_end_min = p.x_end_max = 1.0;
    const RetimedPath r = RetimePath(p);
    EXPECT_LT((r.x.array() - 1.0).abs().maxCoeff(), 1e-9) << "trial " << trial;
    EXPECT_LT(r.u.cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial;
    EXPECT_LT((r.t - p.s).cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial;
    for (double t = 0.0; t < r.duration(); t += 0.002) {
      EXPECT_NEAR(SamplePathTime(r, t).s, t, 1e-9);
    }
  }
}

// The largest k with s-dot = k (u = 0, x = k^2) admissible at every grid point, by bisection.
double BestUniformRate(const RetimingProblem& p) {
  auto ok = [&](double k) {
    for (Eigen::Index i = 0; i < p.s.size(); ++i) {
      if (k * k > p.x_max(i)) return false;
      for (Eigen::Index j = 0; j < p.a.cols(); ++j) {
        const double value = p.b(i, j) * k * k + p.c(i, j);
        if (value < p.lower(i, j) || value > p.upper(i, j)) return false;
      }
    }
    return true;
  };
  double lo = 0.0, hi = std::sqrt(p.x_max.maxCoeff());
  if (ok(hi)) return hi;
  for (int iteration = 0; iteration < 100; ++iteration) {
    const double mid = 0.5 * (lo + hi);
    (ok(mid) ? lo : hi) = mid;
  }
  return lo;
}

TEST(RetimePath, FeasibleMonotoneAndNoSlowerThanTheBestUniformScale) {
  // Grids of 50+ points: on coarse ones (20-50 points over up to 4 s, so 2 delta |q''/q'| > 1
  // near a reversal of some joint) the greedy step can dip (docs/retiming.md, Limitations);
  // 15 of 400 such problems were slower than the uniform scale, none of 400 with 50+ points.
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 400; ++trial) {
    RandomCase c = MakeRandomCase(rng, 50, 150);
    RetimingProblem& p = c.problem;
    const double k = BestUniformRate(p);
    ASSERT_GT(k, 0.0);
    // Same boundary speeds as the uniform scaling, so it is one of the candidates.
    p.x_start = p.x_end_min = p.x_end_max = k * k;
    const RetimedPath r = RetimePath(p);
    const std::string label = "trial " + std::to_string(trial);
    ExpectFeasible(p, r, label);
    const double uniform = p.s(p.s.size() - 1) / k;
    EXPECT_LE(r.duration(), uniform * (1.0 + 1e-9)) << label;
    double last_s = -kInf;
    for (double t = -0.01; t < r.duration() + 0.01; t += 0.002) {
      const PathTimeSample st = SamplePathTime(r, t);
      EXPECT_GE(st.s, last_s) << label << " t " << t;
      EXPECT_GE(st.s_dot, 0.0);
      last_s = st.s;
    }
  }
}

TEST(RetimePath, RandomProblemsStayInTheirControllableSets) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < kTrials; ++trial) {
    RandomCase c = MakeRandomCase(rng);
    RetimingProblem& p = c.problem;
    const Eigen::Index n = p.s.size() - 1;
    // Rest to rest, or a free end; from rest or from a speed inside K_0 (set below).
    if (trial % 2 == 1) p.x_end_max = p.x_max(n);
    RetimedPath r = RetimePath(p);
    if (trial % 3 == 1) {
      p.x_start = 0.5 * r.controllable_max(0);
      r = RetimePath(p);
    }
    const std::string label = "trial " + std::to_string(trial);
    ExpectFeasible(p, r, label);
    for (Eigen::Index i = 0; i <= n; ++i) {
      const double lo = r.controllable_min(i), hi = r.controllable_max(i);
      ASSERT_LE(lo, hi) << label << " point " << i;
      EXPECT_GE(r.x(i), lo - kTol) << label << " point " << i;  // forward pass stays in K
      EXPECT_LE(r.x(i), hi + kTol) << label << " point " << i;
      const bool reach = i < n;
      const double k_lo = reach ? r.controllable_min(i + 1) : 0.0;
      const double k_hi = reach ? r.controllable_max(i + 1) : 0.0;
      // Both ends of K_i are admissible, and K_i is as large as it can be: just past an end
      // that is not the x bound itself nothing is admissible.
      EXPECT_TRUE(Admissible(p, i, lo, reach, k_lo, k_hi, 1e-9)) << label << " point " << i;
      EXPECT_TRUE(Admissible(p, i, hi, reach, k_lo, k_hi, 1e-9)) << label << " point " << i;
      const double step = 1e-6 * (1.0 + hi);
      const double x_top = i == n ? std::min(p.x_end_max, p.x_max(n)) : p.x_max(i);
      if (hi + step <= x_top) {
        EXPECT_FALSE(Admissible(p, i, hi + step, reach, k_lo, k_hi, 0.0)) << label << " " << i;
      }
      const double x_bottom = i == n ? p.x_end_min : 0.0;
      if (lo - step >= x_bottom) {
        EXPECT_FALSE(Admissible(p, i, lo - step, reach, k_lo, k_hi, 0.0)) << label << " " << i;
      }
      // Greedy: a slightly larger u_i is not admissible.
      if (reach) {
        const URange u = AdmissibleU(p, i, r.x(i), true, k_lo, k_hi, 0.0);
        EXPECT_NEAR(r.u(i), u.hi, 1e-7 * (1.0 + std::abs(u.hi))) << label << " point " << i;
      }
    }
  }
}

TEST(RetimePath, RerunsAreBitIdentical) {
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < 10; ++trial) {
    const RandomCase c = MakeRandomCase(rng);
    const RetimedPath first = RetimePath(c.problem), second = RetimePath(c.problem);
    EXPECT_TRUE(first.x == second.x && first.u == second.u && first.t == second.t &&
                first.controllable_min == second.controllable_min &&
                first.controllable_max == second.controllable_max)
        << "trial " << trial;
  }
}

// ---------------------------------------------------------------------------------------------
// Infeasible and malformed input.

RetimingProblem StraightLineProblem(int points) {
  const Eigen::VectorXd grid = Eigen::VectorXd::LinSpaced(points, 0.0, 1.0);
  JointPath path{grid, Eigen::VectorXd::Ones(points), Eigen::VectorXd::Zero(points)};
  return JointLimitProblem(grid, path, Eigen::VectorXd::Constant(1, 0.5),
                           Eigen::VectorXd::Constant(1, 2.0), 1.0);
}

// One more row per point; at point `bad` it is a static torque b x + c in [-3, 3] with c = 5,
// which needs x = (3 - 5) / 0.1 = -20 < 0.
RetimingProblem WithStaticTorqueRow(RetimingProblem p, Eigen::Index bad) {
  const Eigen::Index points = p.s.size(), rows = p.a.cols();
  for (Eigen::MatrixXd* m : {&p.a, &p.b, &p.c, &p.lower, &p.upper}) {
    m->conservativeResize(points, rows + 1);
  }
  p.a.col(rows).setZero();
  p.b.col(rows).setConstant(0.1);
  p.c.col(rows).setConstant(1.0);
  p.lower.col(rows).setConstant(-3.0);
  p.upper.col(rows).setConstant(3.0);
  p.c(bad, rows) = 5.0;
  return p;
}

TEST(RetimePath, InfeasibleRowIsNamedWithItsGridPoint) {
  const RetimingProblem p = WithStaticTorqueRow(StraightLineProblem(20), 7);
  try {
    RetimePath(p);
    FAIL() << "expected RetimingInfeasible";
  } catch (const RetimingInfeasible& e) {
    EXPECT_EQ(e.grid_index(), 7);
    EXPECT_EQ(e.row(), 2);
    test::ExpectContainsAll(e.what(), {"controllable set is empty", "grid point 7",
                                       "row 2 (0 u + 0.1 x + 5 in [-3, 3])",
                                       "cannot hold for any x = s-dot^2 in [0, 1]"});
  }
  // A constant row (a = b = 0) out of its bounds is named the same way.
  RetimingProblem constant = WithStaticTorqueRow(StraightLineProblem(20), 7);
  constant.b(12, 2) = 0.0;
  constant.c(12, 2) = -4.0;
  const std::string message = test::ThrowMessage<RetimingInfeasible>([&] { RetimePath(constant); });
  test::ExpectContainsAll(message, {"grid point 12", "row 2 (0 u + 0 x + -4 in [-3, 3])"});
}

TEST(RetimePath, StartFasterThanTheLimitsAllowIsNamed) {
  // v_max = 0.5 on q' = 1 means x <= 0.25; starting at plan speed (x_0 = 1) is too fast.
  RetimingProblem p = StraightLineProblem(20);
  p.x_start = 1.0;
  try {
    RetimePath(p);
    FAIL() << "expected RetimingInfeasible";
  } catch (const RetimingInfeasible& e) {
    EXPECT_EQ(e.grid_index(), 0);
    EXPECT_EQ(e.row(), 0);
    test::ExpectContainsAll(e.what(),
                            {"start condition x_0 = 1", "grid point 0",
                             "row 0 (0 u + 1 x + 0 in [-inf, 0.25])", "cannot hold for x = 1"});
  }
  // Fast enough for the velocity limit but too fast to stop by the end: the acceleration row
  // (row 1) cannot bring x down into K_1.
  p = JointLimitProblem(p.s, JointPath{p.s, Eigen::VectorXd::Ones(20), Eigen::VectorXd::Zero(20)},
                        Eigen::VectorXd::Constant(1, 10.0), Eigen::VectorXd::Constant(1, 0.5), 4.0);
  p.x_start = 4.0;
  try {
    RetimePath(p);
    FAIL() << "expected RetimingInfeasible";
  } catch (const RetimingInfeasible& e) {
    EXPECT_EQ(e.grid_index(), 0);
    EXPECT_EQ(e.row(), 1);
    test::ExpectContainsAll(e.what(),
                            {"start condition x_0 = 4", "row 1 (1 u + 0 x + 0 in [-0.5, 0.5])",
                             "while reaching the controllable set", "of grid point 1"});
  }
}

TEST(RetimePath, PathThatMustStopIsReported) {
  RetimingProblem p = StraightLineProblem(20);
  p.x_max(9) = p.x_max(10) = 0.0;
  const std::string message = test::ThrowMessage<RetimingInfeasible>([&] { RetimePath(p); });
  test::ExpectContainsAll(message, {"the path stops between grid points 9 and 10"});
}

TEST(RetimePath, EndSpeedOutsideItsBoundsIsNamed) {
  RetimingProblem p = StraightLineProblem(20);
  p.x_end_min = 2.0;  // above x_max = 1
  p.x_end_max = 3.0;
  const std::string message = test::ThrowMessage<RetimingInfeasible>([&] { RetimePath(p); });
  test::ExpectContainsAll(message, {"no admissible end speed", "grid point 19",
                                    "the bounds on x leave nothing: [2, 1]"});
}

TEST(RetimePath, MalformedInputIsNamed) {
  RetimingProblem p = StraightLineProblem(5);
  p.s(3) = p.s(2);
  EXPECT_EQ(test::ThrowMessage<base::InputError>([&] { RetimePath(p); }),
            "RetimingProblem.s at grid point 3: expected strictly increasing values, got 0.5 "
            "after 0.5");
  p = StraightLineProblem(5);
  p.b.resize(4, 2);
  EXPECT_EQ(test::ThrowMessage<base::InputError>([&] { RetimePath(p); }),
            "RetimingProblem.b: expected 5 x 2 (grid points x rows), got 4 x 2");
  p = StraightLineProblem(5);
  p.lower(2, 1) = 1.0;
  p.upper(2, 1) = 0.0;
  test::ExpectContainsAll(test::ThrowMessage<base::InputError>([&] { RetimePath(p); }),
                          {"grid point 2, row 1", "expected lower <= upper", "got [1, 0]"});
  p = StraightLineProblem(5);
  p.x_max(4) = -1.0;
  test::ExpectContainsAll(test::ThrowMessage<base::InputError>([&] { RetimePath(p); }),
                          {"RetimingProblem.x_max at grid point 4", "got -1"});
  p = StraightLineProblem(5);
  p.x_end_min = 1.0;
  test::ExpectContainsAll(test::ThrowMessage<base::InputError>([&] { RetimePath(p); }),
                          {"x_end_min <= x_end_max", "got [1, 0]"});
}

TEST(RetimingOptions, ValidateNamesTheBadField) {
  RetimingOptions options;
  options.Validate();
  options.tolerance = 0.0;
  EXPECT_EQ(test::ThrowMessage<base::InputError>([&] { options.Validate(); }),
            "RetimingOptions.tolerance: expected a finite value in (0, 1e-3], got 0");
  options = {};
  options.parallel_tolerance = std::nan("");
  test::ExpectContainsAll(test::ThrowMessage<base::InputError>([&] { options.Validate(); }),
                          {"RetimingOptions.parallel_tolerance", "got nan"});
  EXPECT_THROW(RetimePath(StraightLineProblem(5), options), base::InputError);
}

// ---------------------------------------------------------------------------------------------
// Sampling and the joint path.

TEST(SamplePathTime, HitsTheGridAndIsContinuous) {
  std::mt19937_64 rng(17);
  for (int trial = 0; trial < kTrials; ++trial) {
    const RandomCase c = MakeRandomCase(rng);
    const RetimedPath r = RetimePath(c.problem);
    for (Eigen::Index i = 0; i < r.t.size(); ++i) {
      const PathTimeSample st = SamplePathTime(r, r.t(i));
      EXPECT_NEAR(st.s, r.s(i), 1e-12) << "trial " << trial << " point " << i;
      EXPECT_NEAR(st.s_dot, std::sqrt(r.x(i)), 1e-9) << "trial " << trial << " point " << i;
      EXPECT_EQ(st.s_ddot, r.u(i));
      if (i > 0) {  // from the left: the end of the previous interval
        const double before = std::nextafter(r.t(i), -kInf);
        EXPECT_NEAR(SamplePathTime(r, before).s, r.s(i), 1e-9);
        EXPECT_NEAR(SamplePathTime(r, before).s_dot, std::sqrt(r.x(i)), 1e-6);
      }
    }
    const PathTimeSample late = SamplePathTime(r, r.duration() + 1.0);
    EXPECT_EQ(late.s, r.s(r.s.size() - 1));
    EXPECT_EQ(SamplePathTime(r, -1.0).s, r.s(0));
  }
}

TEST(InterpolateJointPath, MatchesGridAndIsExactForQuintics) {
  const Eigen::VectorXd grid = (Eigen::VectorXd(4) << 0.0, 0.3, 0.5, 1.2).finished();
  auto poly = [](double s) {
    return Eigen::Vector3d(
        1 - 2 * s + 3 * s * s - s * s * s + 0.5 * std::pow(s, 4) - 0.7 * std::pow(s, 5),
        -2 + 6 * s - 3 * s * s + 2 * std::pow(s, 3) - 3.5 * std::pow(s, 4),
        6 - 6 * s + 6 * s * s - 14 * std::pow(s, 3));
  };
  JointPath path{Eigen::MatrixXd(4, 1), Eigen::MatrixXd(4, 1), Eigen::MatrixXd(4, 1)};
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d v = poly(grid(i));
    path.q(i, 0) = v(0);
    path.dq(i, 0) = v(1);
    path.ddq(i, 0) = v(2);
  }
  for (double s = 0.0; s <= 1.2; s += 0.01) {
    const JointSetpoint q = InterpolateJointPath(path, grid, s);
    const Eigen::Vector3d v = poly(s);
    EXPECT_NEAR(q.q(0), v(0), 1e-12) << "s " << s;
    EXPECT_NEAR(q.qd(0), v(1), 1e-11) << "s " << s;
    EXPECT_NEAR(q.qdd(0), v(2), 1e-10) << "s " << s;
  }
}

TEST(ComposeJointPath, ChainRuleAgainstFiniteDifferences) {
  std::mt19937_64 rng(19);
  for (int trial = 0; trial < 10; ++trial) {
    const RandomCase c = MakeRandomCase(rng);
    const RetimedPath r = RetimePath(c.problem);
    const double h = 1e-5;
    for (double t = 0.01; t < r.duration() - 0.01; t += 0.013) {
      const JointSetpoint q = ComposeJointPath(c.path, r, t);
      const JointSetpoint before = ComposeJointPath(c.path, r, t - h);
      const JointSetpoint after = ComposeJointPath(c.path, r, t + h);
      const double s = SamplePathTime(r, t).s;
      for (Eigen::Index j = 0; j < q.q.size(); ++j) {
        // The quintic interpolant of the sines: error (h/2)^6 max|q^(6)| / 6! < 1e-3 here.
        EXPECT_NEAR(q.q(j), c.sines.At(j, s)(0), 1e-3) << "trial " << trial << " t " << t;
      }
      // q-ddot jumps where u does (at grid times), which spoils the differences across them.
      const PathTimeSample a = SamplePathTime(r, t - h), b = SamplePathTime(r, t + h);
      if (a.s_ddot != b.s_ddot) continue;
      for (Eigen::Index j = 0; j < q.q.size(); ++j) {
        EXPECT_NEAR(q.qd(j), (after.q(j) - before.q(j)) / (2 * h), 1e-6) << "t " << t;
        EXPECT_NEAR(q.qdd(j), (after.qd(j) - before.qd(j)) / (2 * h), 1e-4) << "t " << t;
      }
    }
  }
}

TEST(JointLimitProblem, RowsAreVelocityThenAcceleration) {
  const Eigen::VectorXd grid = Eigen::VectorXd::LinSpaced(3, 0.0, 1.0);
  JointPath path{Eigen::MatrixXd::Zero(3, 2),
                 (Eigen::MatrixXd(3, 2) << 1, 2, 3, 4, 5, 6).finished(),
                 (Eigen::MatrixXd(3, 2) << 7, 8, 9, 10, 11, 12).finished()};
  const RetimingProblem p =
      JointLimitProblem(grid, path, Eigen::Vector2d(0.5, 2.0), Eigen::Vector2d(3.0, 4.0), 1.0);
  EXPECT_EQ(p.b(1, 1), 16.0);  // q'^2 of joint 1
  EXPECT_EQ(p.upper(1, 1), 4.0);
  EXPECT_EQ(p.a(2, 3), 6.0);  // q' of joint 1
  EXPECT_EQ(p.b(2, 3), 12.0);
  EXPECT_EQ(p.lower(2, 3), -4.0);
  test::ExpectContainsAll(test::ThrowMessage<base::InputError>([&] {
                            JointLimitProblem(grid, path, Eigen::Vector2d(0.5, 0.0),
                                              Eigen::Vector2d(3.0, 4.0), 1.0);
                          }),
                          {"velocity limit of joint 1", "got 0"});
}

}  // namespace
}  // namespace ltldmp::sim
