#include "sim/robot/arm_retiming.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "base/format_number.h"
#include "base/input_error.h"
#include "sim/robot/arm_controller.h"

namespace ltldmp::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The PR-2 MoveIt configuration's left-arm limits (arm_retiming.h names the file).
constexpr double kMoveItVelocity[7] = {1.5, 1.5, 2.0, 2.0, 2.0, 2.0, 2.0};
constexpr double kMoveItAcceleration[7] = {1.5, 2.5, 5.0, 10.0, 10.0, 10.0, 10.0};

// The tangent reference is kept off 0, where sqrt has no finite slope.
constexpr double kMinTangentX = 1e-6;

constexpr const char* kRowKinds[4] = {"velocity limit", "acceleration limit",
                                      "torque limit (positive side)",
                                      "torque limit (negative side)"};

std::string Num(double value) { return base::FormatSignificant(value, 6); }

}  // namespace

void ArmRetimingOptions::Validate() const {
  if (!std::isfinite(effort_fraction) || effort_fraction <= 0.0 || effort_fraction > 1.0) {
    throw base::InputError("ArmRetimingOptions.effort_fraction: expected a value in (0, 1], got " +
                           Num(effort_fraction));
  }
  if (intervals_per_segment < 1 || intervals_per_segment > 100) {
    throw base::InputError(
        "ArmRetimingOptions.intervals_per_segment: expected a value in [1, 100], got " +
        std::to_string(intervals_per_segment));
  }
}

ArmLimits ReadArmLimits(const mjModel& model, Arm arm, AccelerationLimits acceleration) {
  if (model.nuser_jnt <= kJointUserVelocityLimit) {
    throw base::InputError(
        "ReadArmLimits: the model has no joint velocity limits (jnt_user); expected a model "
        "with the generated PR-2 (sim/robot/pr2_mjcf.h)");
  }
  const ArmController controller(model, arm);
  const std::array<std::string, 7> names = ArmJointNames(arm);
  ArmLimits limits;
  limits.velocity.resize(7);
  limits.acceleration = Eigen::VectorXd::Constant(7, kInf);
  limits.effort.resize(7);
  for (int i = 0; i < 7; ++i) {
    const int joint = mj_name2id(&model, mjOBJ_JOINT, names[static_cast<size_t>(i)].c_str());
    if (joint < 0) throw base::InputError("ReadArmLimits: the model lacks joint " + names[i]);
    const double velocity = model.jnt_user[joint * model.nuser_jnt + kJointUserVelocityLimit];
    if (!(velocity > 0.0) || !std::isfinite(velocity)) {
      throw base::InputError("ReadArmLimits: joint " + names[static_cast<size_t>(i)] +
                             " has no positive velocity limit in jnt_user (got " + Num(velocity) +
                             ")");
    }
    limits.velocity(i) = velocity;
    limits.effort(i) = controller.effort_limit(i);
    if (acceleration == AccelerationLimits::kPr2MoveIt) {
      limits.velocity(i) = std::min(velocity, kMoveItVelocity[i]);
      limits.acceleration(i) = kMoveItAcceleration[i];
    }
  }
  return limits;
}

Eigen::VectorXd ArmRetimingGrid(const JointSpline& spline, int intervals_per_segment) {
  const Eigen::VectorXd& knots = spline.times();
  const Eigen::Index segments = knots.size() - 1;
  Eigen::VectorXd grid(segments * intervals_per_segment + 1);
  for (Eigen::Index k = 0; k < segments; ++k) {
    const double from = knots(k), to = knots(k + 1);
    for (int j = 0; j < intervals_per_segment; ++j) {
      const double alpha = static_cast<double>(j) / intervals_per_segment;
      grid(k * intervals_per_segment + j) = from + alpha * (to - from);
    }
  }
  grid(segments * intervals_per_segment) = knots(segments);
  return grid;
}

ArmPathDynamics ComputeArmPathDynamics(DynamicsScratch& scratch, Arm arm,
                                       const JointSpline& spline, int intervals_per_segment) {
  if (spline.joints() != 7) {
    throw base::InputError("ComputeArmPathDynamics: expected a spline of 7 joints, got " +
                           std::to_string(spline.joints()));
  }
  ArmPathDynamics out;
  out.grid = ArmRetimingGrid(spline, intervals_per_segment);
  const Eigen::Index points = out.grid.size();
  for (Eigen::MatrixXd* m : {&out.dq, &out.ddq, &out.torque_u, &out.torque_x, &out.damping}) {
    m->resize(points, 7);
  }
  ArmFeedforward feedforward(scratch, arm);
  Eigen::VectorXd q(7), dq(7), ddq(7), torque(7);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
  for (Eigen::Index i = 0; i < points; ++i) {
    spline.Evaluate(out.grid(i), q, dq, ddq);  // at s-dot = 1 the time derivatives are q', q''
    // Evaluate holds the end points with zero acceleration; the spline's own is wanted there.
    if (i == 0) ddq = spline.knot_accelerations().row(0).transpose();
    if (i == points - 1) ddq = spline.knot_accelerations().bottomRows(1).transpose();
    out.dq.row(i) = dq.transpose();
    out.ddq.row(i) = ddq.transpose();
    // MotorTorques is linear in the velocity and in the acceleration at fixed q.
    feedforward.MotorTorques(q, zero, dq, torque);
    out.torque_u.row(i) = torque.transpose();
    feedforward.MotorTorques(q, zero, ddq, torque);
    out.torque_x.row(i) = torque.transpose();
    feedforward.MotorTorques(q, dq, zero, torque);
    out.damping.row(i) = torque.transpose();
  }
  return out;
}

Eigen::VectorXd FirstTangentPoints(const ArmPathDynamics& dynamics, const ArmLimits& limits,
                                   const ArmRetimingOptions& options) {
  Eigen::VectorXd x_ref = Eigen::VectorXd::Ones(dynamics.grid.size());
  for (Eigen::Index i = 0; i < x_ref.size(); ++i) {
    for (int j = 0; j < 7; ++j) {
      const double speed = std::abs(dynamics.dq(i, j)), d = std::abs(dynamics.damping(i, j));
      const double effort = options.effort_fraction * limits.effort(j);
      if (speed > 0.0) x_ref(i) = std::min(x_ref(i), std::pow(limits.velocity(j) / speed, 2));
      if (d > 0.0) x_ref(i) = std::min(x_ref(i), std::pow(effort / d, 2));
    }
    x_ref(i) = std::max(x_ref(i), kMinTangentX);
  }
  return x_ref;
}

RetimingProblem ArmRetimingProblem(const ArmPathDynamics& dynamics, const ArmLimits& limits,
                                   const ArmRetimingOptions& options,
                                   const Eigen::VectorXd& x_ref) {
  options.Validate();
  const Eigen::Index points = dynamics.grid.size();
  if (x_ref.size() != points || !(x_ref.array() > 0.0).all() || !x_ref.allFinite()) {
    throw base::InputError("ArmRetimingProblem: expected " + std::to_string(points) +
                           " positive finite tangent points x_ref, got " +
                           std::to_string(x_ref.size()));
  }
  RetimingProblem p;
  p.s = dynamics.grid;
  p.a = Eigen::MatrixXd::Zero(points, kArmRetimingRows);
  p.b = Eigen::MatrixXd::Zero(points, kArmRetimingRows);
  p.c = Eigen::MatrixXd::Zero(points, kArmRetimingRows);
  p.lower = Eigen::MatrixXd::Constant(points, kArmRetimingRows, -kInf);
  p.upper = Eigen::MatrixXd::Constant(points, kArmRetimingRows, kInf);
  for (Eigen::Index i = 0; i < points; ++i) {
    const double root = std::sqrt(x_ref(i));
    for (int j = 0; j < 7; ++j) {
      const double dq = dynamics.dq(i, j), ddq = dynamics.ddq(i, j);
      p.b(i, j) = dq * dq;
      p.upper(i, j) = limits.velocity(j) * limits.velocity(j);
      if (std::isfinite(limits.acceleration(j))) {
        p.a(i, 7 + j) = dq;
        p.b(i, 7 + j) = ddq;
        p.lower(i, 7 + j) = -limits.acceleration(j);
        p.upper(i, 7 + j) = limits.acceleration(j);
      }
      // |damping| sqrt(x) <= |damping| (x + x_ref) / (2 sqrt(x_ref)) on each side.
      const double d = std::abs(dynamics.damping(i, j));
      const double effort = options.effort_fraction * limits.effort(j);
      p.a(i, 14 + j) = dynamics.torque_u(i, j);
      p.b(i, 14 + j) = dynamics.torque_x(i, j) + d / (2.0 * root);
      p.c(i, 14 + j) = 0.5 * d * root;
      p.upper(i, 14 + j) = effort;
      p.a(i, 21 + j) = dynamics.torque_u(i, j);
      p.b(i, 21 + j) = dynamics.torque_x(i, j) - d / (2.0 * root);
      p.c(i, 21 + j) = -0.5 * d * root;
      p.lower(i, 21 + j) = -effort;
    }
  }
  p.x_max = Eigen::VectorXd::Ones(points);
  p.x_start = 1.0;
  p.x_start_is_upper_bound = true;
  p.x_end_min = 0.0;
  p.x_end_max = 1.0;
  return p;
}

RetimedPath RetimeArmPath(DynamicsScratch& scratch, Arm arm, const JointSpline& spline,
                          const ArmRetimingOptions& options) {
  options.Validate();
  const ArmLimits limits = ReadArmLimits(scratch.model(), arm, options.acceleration);
  const ArmPathDynamics dynamics =
      ComputeArmPathDynamics(scratch, arm, spline, options.intervals_per_segment);
  Eigen::VectorXd x_ref = FirstTangentPoints(dynamics, limits, options);
  RetimedPath path;
  for (int pass = 0; pass < 2; ++pass) {
    const RetimingProblem problem =
        WithNextPointRows(ArmRetimingProblem(dynamics, limits, options, x_ref));
    try {
      path = RetimePath(problem);
    } catch (const RetimingInfeasible& e) {
      // Pass 1's answer is feasible for pass 2's rows, so pass 2 fails only on rounding; it
      // is reported like pass 1's failure, never replaced by pass 1's answer in silence.
      std::string where = "retiming the " + std::string(ArmPrefix(arm)) + " arm at plan time " +
                          Num(problem.s(e.grid_index())) + " s (grid point " +
                          std::to_string(e.grid_index()) + ")";
      if (e.row() >= 0) {
        const int row = e.row() % kArmRetimingRows;  // WithNextPointRows doubled them
        where += ": " + ArmJointNames(arm)[static_cast<size_t>(row % 7)] + " " +
                 kRowKinds[row / 7] + (e.row() >= kArmRetimingRows ? " (next grid point)" : "");
      }
      throw RetimingInfeasible(where + "; " + e.what(), e.grid_index(), e.row());
    }
    x_ref = path.x.cwiseMax(kMinTangentX);
  }
  return path;
}

}  // namespace ltldmp::sim
