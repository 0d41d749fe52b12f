#pragma once
// Time-optimal retiming of a fixed path by reachability analysis (TOPP-RA: Pham and Pham,
// "A New Approach to Time-Optimal Path Parameterization Based on Reachability Analysis",
// IEEE T-RO 2018). The path is kept; only the speed along it changes. The path parameter s is
// the plan's own time (s), so s-dot = 1 reproduces the plan's timing. Along a grid
// s_0 < ... < s_N the state is x = s-dot^2 (>= 0) and the control u = s-ddot; u_i is constant
// on [s_i, s_{i+1}], so x_{i+1} = x_i + 2 (s_{i+1} - s_i) u_i exactly. Every constraint is a
// linear row on (u_i, x_i) at a grid point:
//     lower_ij <= a_ij u_i + b_ij x_i + c_ij <= upper_ij,
// which carries joint velocity limits (a = 0, b = q'^2, upper = v_max^2), joint acceleration
// limits (a = q', b = q'', bounds +-a_max) and torque limits (tau = A u + B x + C from inverse
// dynamics along the path, bounds +-eta * effort), plus 0 <= x_i <= x_max_i (x_max = 1: never
// faster than the plan). A backward pass computes the controllable sets K_i (the x_i from
// which the end set can still be reached) with exact two-variable LPs; a greedy forward pass
// then takes the largest u_i that keeps x_{i+1} in K_{i+1}, which is time-optimal on the grid.
//
// No MuJoCo here: the caller builds the rows (docs/retiming.md lists what that takes). The
// module needs Eigen and ltldmp::base only.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "sim/robot/joint_spline.h"

namespace ltldmp::sim {

/// The retiming problem on a grid of N + 1 points with M constraint rows at every point (the
/// same M everywhere, so a row index names the same limit, e.g. one joint's torque, along the
/// whole path; a row that does not apply at a point has infinite bounds there).
struct RetimingProblem {
  Eigen::VectorXd s;       ///< N + 1 >= 2 strictly increasing path parameters (s).
  Eigen::MatrixXd a;       ///< (N + 1) x M coefficients of u (units of the row times s).
  Eigen::MatrixXd b;       ///< (N + 1) x M coefficients of x (units of the row).
  Eigen::MatrixXd c;       ///< (N + 1) x M constant terms (units of the row).
  Eigen::MatrixXd lower;   ///< (N + 1) x M lower bounds; -infinity for none.
  Eigen::MatrixXd upper;   ///< (N + 1) x M upper bounds; +infinity for none.
  Eigen::VectorXd x_max;   ///< N + 1 finite upper bounds on x = s-dot^2 (>= 0).
  double x_start = 0.0;    ///< x_0 (s-dot^2 at s_0): 0 starts at rest, 1 at plan speed.
  /// If set, x_start is only an upper bound: x_0 = min(x_start, max K_0), the fastest start
  /// the constraints allow (for a path whose q' is 0 at s_0, any x_0 starts at rest).
  bool x_start_is_upper_bound = false;
  double x_end_min = 0.0;  ///< x_N must lie in [x_end_min, x_end_max]; equal for a
  double x_end_max = 0.0;  ///< given end speed, [0, x_max_N] for a free one.
};

struct RetimingOptions {
  /// Feasibility tolerance: a row with (a, b) != 0 holds when the point (u, x) is within this
  /// distance of its feasible side, i.e. its residual is at most tolerance * hypot(a, b); a
  /// row with a = b = 0 holds when c is within tolerance * max(1, |c|) of its bounds. Sets
  /// that are empty by no more than this are kept (collapsed to their midpoint).
  double tolerance = 1e-9;
  /// Two rows whose unit normals have a cross product at most this in magnitude are treated
  /// as parallel (their intersection is not used as a vertex).
  double parallel_tolerance = 1e-12;

  /// Throws base::InputError naming the first field that is not finite and in (0, 1e-3].
  void Validate() const;
};

/// The retimed path: state and control per grid point and the time at each grid point.
struct RetimedPath {
  Eigen::VectorXd s;  ///< N + 1 grid points (s), the problem's.
  Eigen::VectorXd x;  ///< N + 1 values of s-dot^2 (dimensionless: s is time).
  /// N + 1 values of s-ddot (1/s): u_i for i < N is the constant s-ddot on [s_i, s_{i+1}]
  /// (u_i = (x_{i+1} - x_i) / (2 (s_{i+1} - s_i))); u_N is the admissible value at s_N nearest
  /// u_{N-1} (it drives no interval; it is what the constraints at s_N are checked with).
  Eigen::VectorXd u;
  Eigen::VectorXd t;                 ///< N + 1 time stamps (s), t_0 = 0, strictly increasing.
  Eigen::VectorXd controllable_min;  ///< N + 1 lower ends of the controllable sets K_i.
  Eigen::VectorXd controllable_max;  ///< N + 1 upper ends of the controllable sets K_i.

  double duration() const { return t(t.size() - 1); }
};

/// Thrown when the constraints leave no admissible speed: a controllable set is empty, the
/// start condition lies outside K_0, or the path would stop (x = 0 at both ends of an
/// interval, an infinite time). grid_index() is the grid point and row() the constraint row
/// that cannot be met (-1 when the x bounds or boundary conditions alone are at fault or no
/// single row can be blamed); the message says the same in words with the row's numbers.
class RetimingInfeasible : public base::InputError {
 public:
  RetimingInfeasible(const std::string& message, int grid_index, int row)
      : base::InputError(message), grid_index_(grid_index), row_(row) {}
  int grid_index() const { return grid_index_; }
  int row() const { return row_; }

 private:
  int grid_index_;
  int row_;
};

/// The time-optimal retiming of `problem` on its grid. Every row holds at every (u_i, x_i)
/// within options.tolerance, 0 <= x_i <= x_max_i and x_N in the end range (within tolerance),
/// x_i in K_i, and the result is a pure function of the input (bit-identical reruns).
/// Throws base::InputError for a malformed problem (sizes, non-finite values, s not
/// increasing, lower > upper, bad boundary values; the message names the field and index) or
/// bad options, and RetimingInfeasible when no admissible speed exists.
RetimedPath RetimePath(const RetimingProblem& problem, const RetimingOptions& options = {});

/// The path parameter, its rate and its second derivative at one time.
struct PathTimeSample {
  double s = 0.0;       ///< path parameter (s)
  double s_dot = 0.0;   ///< ds/dt (dimensionless)
  double s_ddot = 0.0;  ///< d^2s/dt^2 (1/s)
};

/// s(t), s-dot(t), s-ddot(t) of a retimed path at time t (s): constant s-ddot = u_i on
/// [t_i, t_{i+1}), so s-dot is linear and s quadratic in t there; at t_i exactly s-ddot = u_i.
/// s is continuous and non-decreasing in t, s-dot continuous and >= 0. Times outside
/// [0, duration] are clamped to it (so before 0 the start and after the end the end state).
PathTimeSample SamplePathTime(const RetimedPath& path, double t);

/// A joint path q(s) given on the retiming grid: values and derivatives with respect to s.
struct JointPath {
  Eigen::MatrixXd q;    ///< (N + 1) x J joint values (rad)
  Eigen::MatrixXd dq;   ///< (N + 1) x J dq/ds (rad / s of plan time)
  Eigen::MatrixXd ddq;  ///< (N + 1) x J d^2q/ds^2 (rad / s^2 of plan time)
};

/// q, q' and q'' at path parameter `s` (J values each), from the quintic Hermite interpolant
/// of `path` on the grid `grid` (N + 1 increasing values): it matches q, q', q'' at every grid
/// point, so it is C2. `s` outside the grid is clamped to it. Returned in a JointSetpoint with
/// q = q(s), qd = q'(s), qdd = q''(s).
JointSetpoint InterpolateJointPath(const JointPath& path, const Eigen::VectorXd& grid, double s);

/// The joint trajectory of `path` retimed by `timing` at time t (s): q(s(t)),
/// q-dot = q' s-dot, q-ddot = q' s-ddot + q'' s-dot^2 (rad, rad/s, rad/s^2). The path must be
/// given on timing.s (checked: throws base::InputError on a size mismatch).
JointSetpoint ComposeJointPath(const JointPath& path, const RetimedPath& timing, double t);

/// Rows for joint velocity and acceleration limits along `path` (given on `grid`), in the
/// order velocity of joint 0..J-1, then acceleration of joint 0..J-1 (so row j is joint j's
/// velocity and row J + j its acceleration): q'^2 x <= v_max^2 and
/// -a_max <= q' u + q'' x <= a_max. x_max is set to `x_max` everywhere and the boundary
/// conditions to rest-to-rest (x_start = x_end_min = x_end_max = 0); change them after.
/// velocity_limit and acceleration_limit: J positive values (rad/s, rad/s^2). Throws
/// base::InputError on sizes that do not match or limits that are not positive and finite.
RetimingProblem JointLimitProblem(const Eigen::VectorXd& grid, const JointPath& path,
                                  const Eigen::VectorXd& velocity_limit,
                                  const Eigen::VectorXd& acceleration_limit, double x_max);

/// The same problem with every interval's control also bound by the next grid point's rows
/// (TOPP-RA's first-order interpolation scheme, Pham and Pham 2018, section VI-B): row j + M of
/// point i < N is row j of point i + 1 at (u_i, x_{i+1} = x_i + 2 delta_i u_i), i.e.
/// a' = a_{i+1} + 2 delta_i b_{i+1}, b' = b_{i+1}, c' = c_{i+1}, with its bounds; point N
/// repeats its own rows. So each interval's constant s-ddot meets the limits at both of its
/// ends, where imposing them at the start only (collocation) lets the end of an interval
/// overshoot when x changes much within it. 2 M rows; row r names row r mod M of the input.
RetimingProblem WithNextPointRows(const RetimingProblem& problem);

namespace internal {

/// One half-plane a u + b x <= d of the (u, x) plane.
struct HalfPlane {
  double a = 0.0;
  double b = 0.0;
  double d = 0.0;
};

/// A closed interval; empty when `empty` is set (lo and hi then mean nothing).
struct Interval {
  double lo = 0.0;
  double hi = 0.0;
  bool empty = false;
};

/// The projection onto the x axis of the polygon {(u, x): every half-plane holds}: exact
/// Fourier-Motzkin elimination of u (each pair of rows bounding u from both sides gives one
/// bound on x; rows without u bound x directly). Half-planes must have unit normals
/// (hypot(a, b) = 1). Pairs with |cross product| <= parallel_tolerance are parallel: they
/// only make the set empty when their strip is empty by more than `tolerance`. A result
/// empty by no more than `tolerance` is collapsed to its midpoint. Ends may be infinite.
Interval ProjectOntoX(const std::vector<HalfPlane>& planes, double tolerance,
                      double parallel_tolerance);

enum class LpStatus { kOptimal, kInfeasible, kUnbounded };

struct LpSolution {
  LpStatus status = LpStatus::kInfeasible;
  double u = 0.0;  ///< the minimiser (kOptimal only)
  double x = 0.0;
};

/// Minimises cost_u u + cost_x x over the half-planes (unit normals; any number, including
/// none): rotates the plane so the cost is one axis, projects onto it (ProjectOntoX) and
/// picks the other coordinate inside the remaining interval (its midpoint when the optimum is
/// an edge, the finite end on a ray, 0 when free). A zero cost is a feasibility problem.
LpSolution SolveLp2(const std::vector<HalfPlane>& planes, double cost_u, double cost_x,
                    double tolerance, double parallel_tolerance);

}  // namespace internal

}  // namespace ltldmp::sim
