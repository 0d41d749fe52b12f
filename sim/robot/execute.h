#pragma once
// Executes a 6-D tool-frame trajectory (xyz + rpy in the torso frame, sim/robot/pose.h) with one
// PR-2 arm on any compiled model that contains the generated robot (bare or a full scene):
// damped-least-squares IK per sample warm-started along the path (on a DynamicsScratch, never
// on the simulation's data), then the spline's timing re-timed within the arm's velocity and
// torque limits by default (sim/robot/arm_retiming.h; Timing::kAsPlanned keeps the plan's),
// then by default a joint trajectory controller: a C2 cubic spline through the IK solutions
// (sim/robot/joint_spline.h) at the path parameter s(t) gives q, qd, qdd at every physics step,
// the arm's inverse dynamics along it is fed forward and PID feedback with the real PR-2's
// gains closes the loop, torques clamped to the URDF's effort limits (sim/robot/
// arm_controller.h). The other arm holds its target. Simulation trouble (MuJoCo warnings and
// errors, IK failures, torque saturation) is reported in the result, never thrown.

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "sim/robot/arm_controller.h"
#include "sim/robot/arm_ik.h"
#include "sim/robot/arm_retiming.h"
#include "sim/robot/pose.h"

namespace ltldmp::sim {

/// T samples of a tool pose, equally spaced over `duration_s`.
struct PoseTrajectory {
  double duration_s = 5.0;  ///< time from the first to the last sample, s (> 0)
  Eigen::MatrixXd poses;    ///< T x 6: x y z (m), roll pitch yaw (rad), torso frame; T >= 2
};

/// Called after every physics step (model, data); must not change the simulation (it only
/// gets const access). Position-dependent fields (xpos, site_xpos) are those mj_step2 left:
/// computed at the start of the step.
using StepObserver = std::function<void(const mjModel&, const mjData&)>;

/// How a trajectory is executed.
struct ExecutionOptions {
  Arm arm = Arm::kLeft;
  IkOptions ik;
  /// Physics steps per trajectory segment (then the run lasts (T - 1) * substeps * timestep,
  /// whatever duration_s says); 0 = sample t is recorded at the physics step nearest
  /// t * duration_s / (T - 1) (at least one step per segment).
  int substeps = 0;
  /// Time the first sample's joint targets are held before the trajectory starts, s (>= 0):
  /// lets the arm (and anything it holds) come to rest.
  double settle_s = 0.2;
  /// The controller (joint trajectory by default; the position servo for comparison).
  ArmControllerOptions control;
  /// How the plan's timing reaches the motors: retimed within the arm's limits (the default,
  /// as a real robot stack does) or as planned. Retimed, the joint path is followed at the
  /// speed s-dot(t) <= 1 RetimeArmPath finds (the position servo follows the same s(t)).
  Timing timing = Timing::kRetimed;
  ArmRetimingOptions retiming;
  /// If set, called after every physics step (settling and trajectory), e.g. to grab video
  /// frames. Empty (the default): nothing is called. Results are bit-identical either way.
  StepObserver step_observer;
  /// Throws base::InputError naming the first bad field.
  void Validate() const;
};

/// Something that went wrong at a sample (-1 = before the trajectory: settling or set-up).
struct SimIssue {
  int sample = -1;
  std::string what;
};

/// What happened.
struct ExecutionResult {
  /// K + 1 tool poses at the sample times of executed time: every duration_s / (T - 1) s from
  /// the start, until the (retimed) path has ended (K = T - 1 as planned; K >= T - 1 retimed).
  /// Rows after a stop are the last recorded pose; rpy chosen near the plan's.
  Eigen::MatrixXd executed;
  /// K + 1: |executed xyz - commanded xyz|, the commanded pose being the plan's at the path
  /// parameter of that time (as planned: the plan's sample; retimed: the C2 spline of the
  /// plan's poses at s(t), the geometric path the joints follow).
  Eigen::VectorXd tracking_error_m;
  /// K + 1: the plan time s (s) each executed sample was commanded at (as planned: its time).
  Eigen::VectorXd path_time_s;
  double planned_duration_s = 0.0;   ///< the plan's duration (last sample, on the step grid)
  double executed_duration_s = 0.0;  ///< the executed path's duration (= planned as planned)
  double max_tracking_error_m = 0.0;
  std::vector<SimIssue> issues;  ///< IK failures, torque saturation, warnings, errors, in order
  bool completed = false;        ///< all samples simulated without a warning or error
  double sim_seconds = 0.0;      ///< simulated time including settling
  double wall_seconds = 0.0;
  Eigen::MatrixXd joint_targets;  ///< T x 7: IK solutions used as targets
  /// Physics steps in which a motor of the executing arm asked more than its effort limit.
  long saturated_steps = 0;
  /// Largest |motor torque| / effort limit demanded over the run (1 = at the limit).
  double peak_effort_ratio = 0.0;
};

/// The joint-space plan of a tool trajectory: IK per sample, warm-started along the path.
struct JointPlan {
  Eigen::MatrixXd joint_targets;  ///< T x 7 IK solutions (rad)
  std::vector<SimIssue> issues;   ///< samples where IK did not converge (best q kept)
};

/// IK of every sample of `trajectory` for options.arm, from the arm's joints in `data`, on a
/// scratch copy of the model (the simulation's data is not touched).
JointPlan SolveJointPlan(const mjModel& model, const mjData& data,
                         const PoseTrajectory& trajectory, const ExecutionOptions& options);

/// The s(t) ExecuteTrajectory follows retimed for `trajectory` from `data`'s state: the joint
/// spline through SolveJointPlan's solutions, knots at the plan's physics steps, retimed by
/// RetimeArmPath with options.retiming (whatever options.timing says). Throws
/// RetimingInfeasible when the arm cannot follow the path. Floating hands use it to run the
/// PR-2's timing.
RetimedPath RetimeTrajectory(const mjModel& model, const mjData& data,
                             const PoseTrajectory& trajectory, const ExecutionOptions& options);

/// Called after each sample is recorded: (sample index, model, data). The data's kinematics
/// (xpos, site_xpos, ...) are those of its current qpos (mj_kinematics was called).
using SampleObserver = std::function<void(int, const mjModel&, const mjData&)>;

/// Executes `trajectory` with options.arm on `model` from `data`'s current state. The other
/// arm holds its hold target (ArmController::Hold). Afterwards the executing arm's hold target
/// is the last sample's joints, ctrl holds the last torques and data.qfrc_applied of the 14
/// arm dofs the last counterbalance (other dofs are not touched). Use MoveArmTo / SetArmJoints
/// first so the arm starts at the first pose and the other arm holds where it is. A demanded
/// torque beyond an effort limit is clamped and reported as a SimIssue at its sample (the run
/// goes on: the arm does what its motors can). Retimed (options.timing), a path the arm cannot
/// follow at any speed (RetimingInfeasible) is an issue at sample -1 naming the plan time, the
/// joint and the limit, and nothing runs (completed = false).
/// Throws base::InputError for a bad trajectory (T < 2, columns != 6, non-finite value:
/// message names the sample and column; duration <= 0) or bad options, or if the model lacks
/// the robot. IK that does not converge at a sample gives a SimIssue and the best q is used;
/// a MuJoCo warning or MujocoError stops the run with a SimIssue (completed = false).
ExecutionResult ExecuteTrajectory(const mjModel& model, mjData& data,
                                  const PoseTrajectory& trajectory, const ExecutionOptions& options,
                                  const SampleObserver& observer = nullptr);

/// Puts options.arm at `pose` (torso frame) instantly: IK from the arm's current joints, then
/// qpos and the hold target of the arm set to the solution (SetArmJoints), zero velocity,
/// mj_forward. Returns a SimIssue
/// (sample 0) if IK did not converge (the best q is set anyway), std::nullopt on success.
std::optional<SimIssue> MoveArmTo(const mjModel& model, mjData& data, const XyzRpy& pose,
                                  const ExecutionOptions& options);

/// Sets one arm's joints (7 values, rad) in qpos and as its controller's hold target (integral
/// cleared, ctrl 0), zeroes all velocities, mj_forward.
/// Throws base::InputError if q is not 7 finite values.
void SetArmJoints(const mjModel& model, mjData& data, Arm arm, const Eigen::VectorXd& q);

/// Throws base::InputError if `trajectory` is not executable (see ExecuteTrajectory).
void ValidateTrajectory(const PoseTrajectory& trajectory);

}  // namespace ltldmp::sim
