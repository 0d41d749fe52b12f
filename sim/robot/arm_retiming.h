#pragma once
// Retiming one PR-2 arm's joint path within the arm's limits, as a real robot stack does before
// its trajectory controller runs a plan (MoveIt re-times every Cartesian path). The path is the
// C2 joint spline through the IK solutions (sim/robot/joint_spline.h), its parameter the plan's
// own time; sim/robot/path_retiming.h finds the fastest speed along it, never faster than the
// plan, under these rows per grid point and joint (docs/retiming.md derives them):
//   velocity      q'^2 x <= v_max^2                  (the URDF's limit, jnt_user of the model)
//   acceleration  |q' u + q'' x| <= a_max            (optional preset, AccelerationLimits)
//   torque        |A u + B x| + d sqrt(x) <= eta * effort, with A = (M + h D) q',
//                 B = (M + h D) q'' and d = |D q'|: the motors' share of the feed-forward
//                 (ArmFeedforward::MotorTorques; gravity and Coriolis forces are the
//                 counterbalance's, sim/robot/arm_controller.h), h the time step, D the joint
//                 damping. sqrt(x) is not linear: it is bounded from above by its tangent at a
//                 reference x_ref, sqrt(x) <= (x + x_ref) / (2 sqrt(x_ref)), which is
//                 conservative for every x and exact at x_ref; a first pass takes x_ref = 1
//                 (or less where the velocity limit or the damping alone allow less), a second
//                 the first pass's x, so its bound is exact where the first pass went and the
//                 first pass's answer stays feasible: the second is never slower.

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <string>
#include <string_view>

#include "base/name_table.h"
#include "sim/robot/dynamics_scratch.h"
#include "sim/robot/joint_spline.h"
#include "sim/robot/path_retiming.h"
#include "sim/robot/pr2_mjcf.h"

namespace ltldmp::sim {

/// How a plan's timing reaches the motors.
enum class Timing {
  /// The default: the planned path re-timed within the arm's limits (RetimeArmPath).
  kRetimed,
  /// The plan's own timing, whatever the motors can do (torque is clamped and reported).
  kAsPlanned,
};

/// The names of Timing in files, on the command line and in Python.
inline constexpr base::Named<Timing> kTimingNames[] = {{"retimed", Timing::kRetimed},
                                                       {"as_planned", Timing::kAsPlanned}};


/// Joint acceleration limits of the retiming.
enum class AccelerationLimits {
  /// None: velocity and torque limits only (the motors' own limits).
  kNone,
  /// The PR-2's MoveIt configuration (moveit/moveit_pr2, pr2_moveit_config/config/
  /// joint_limits.yaml), left arm: 1.5, 2.5, 5, 10, 10, 10, 10 rad/s^2 in chain order (the
  /// right arm's elbow and wrist joints are listed at 20 there); its velocity limits (1.5, 1.5,
  /// 2, 2, 2, 2, 2 rad/s) are used too where they are below the URDF's.
  kPr2MoveIt,
};

/// The names of AccelerationLimits.
inline constexpr base::Named<AccelerationLimits> kAccelerationLimitsNames[] = {
    {"none", AccelerationLimits::kNone}, {"pr2_moveit", AccelerationLimits::kPr2MoveIt}};


struct ArmRetimingOptions {
  /// eta: the share of each motor's effort limit the retimed feed-forward may ask for, in
  /// (0, 1]; the rest is left for the PID's correction of tracking errors.
  double effort_fraction = 0.8;
  /// None by default: the motors' own limits. The MoveIt preset slows the scripted
  /// demonstrations themselves by 7-20% (docs/retiming.md, "Choices").
  AccelerationLimits acceleration = AccelerationLimits::kNone;
  /// Grid intervals per plan segment (>= 1): the grid is the plan's sample times, each
  /// segment cut into this many equal parts. 4 by measurement (docs/retiming.md): on 50 ms
  /// segments the torque between grid points then overshoots eta by under 1% of the effort.
  int intervals_per_segment = 4;
  /// Throws base::InputError naming the first bad field.
  void Validate() const;
};

/// One arm's limits in chain order: velocity (rad/s), acceleration (rad/s^2; +infinity where
/// there is none) and effort (N m).
struct ArmLimits {
  Eigen::VectorXd velocity;
  Eigen::VectorXd acceleration;
  Eigen::VectorXd effort;
};

/// The limits of `arm` in `model` (velocity from jnt_user, effort from the motors' ctrl range)
/// with the acceleration preset. Throws base::InputError if the model lacks the arm or a
/// joint has no positive velocity limit.
ArmLimits ReadArmLimits(const mjModel& model, Arm arm, AccelerationLimits acceleration);

/// Constraint rows per grid point of RetimeArmPath's problem, in this order: 7 velocity rows,
/// 7 acceleration rows, 7 upper and 7 lower torque rows (row = 7 * kind + joint).
inline constexpr int kArmRetimingRows = 28;

/// The path's kinematics and the motors' torque coefficients on the retiming grid, computed
/// once (three inverse-dynamics calls per point) for both passes: points x 7 each.
struct ArmPathDynamics {
  Eigen::VectorXd grid;      ///< plan times (s): ArmRetimingGrid
  Eigen::MatrixXd dq;        ///< q' (rad / s of plan time)
  Eigen::MatrixXd ddq;       ///< q'' (rad / s^2); the spline's own at the clamped ends
  Eigen::MatrixXd torque_u;  ///< A = (M + h D) q' (N m per unit s-ddot)
  Eigen::MatrixXd torque_x;  ///< B = (M + h D) q'' (N m per unit s-dot^2)
  Eigen::MatrixXd damping;   ///< D q' (N m per unit s-dot)
};

/// ArmPathDynamics of `spline` (knots at plan times, 7 joints of `arm`) on `scratch`, whose
/// positions must be those of the simulation (the held object's pose matters). Changes the
/// scratch's arm positions, velocities and accelerations.
ArmPathDynamics ComputeArmPathDynamics(DynamicsScratch& scratch, Arm arm,
                                       const JointSpline& spline, int intervals_per_segment);

/// The retiming problem (kArmRetimingRows rows per point, before WithNextPointRows): x_max = 1,
/// start at the fastest admissible speed (x_start = 1 as an upper bound: the clamped spline
/// starts at rest whatever s-dot is), end free in [0, 1]. `x_ref` (one value per grid point,
/// > 0) is where the damping term's tangent touches sqrt(x).
RetimingProblem ArmRetimingProblem(const ArmPathDynamics& dynamics, const ArmLimits& limits,
                                   const ArmRetimingOptions& options, const Eigen::VectorXd& x_ref);

/// The grid of ArmRetimingProblem: knot times with each segment cut in equal parts.
Eigen::VectorXd ArmRetimingGrid(const JointSpline& spline, int intervals_per_segment);

/// The time-optimal retiming of `spline` within the arm's limits (two passes, see the file
/// comment). Throws base::InputError for bad options and RetimingInfeasible when the arm cannot
/// follow the path at any speed, with a message naming the plan time, the joint and the limit.
RetimedPath RetimeArmPath(DynamicsScratch& scratch, Arm arm, const JointSpline& spline,
                          const ArmRetimingOptions& options);

}  // namespace ltldmp::sim
