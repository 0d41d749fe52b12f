#pragma once
// Torque control of one PR-2 arm in the manner of ros_control's joint_trajectory_controller on
// the real robot: a setpoint (q, qd) per physics step from a joint trajectory, a feed-forward
// torque from the arm's inverse dynamics along the plan (ArmFeedforward), and PID feedback on
// the joint error with the gains of the PR-2's own arm controllers. The motor torques go to the
// arm's <motor> actuators (ctrl, N m) clamped to the URDF's effort limits; a clamp is reported
// to the caller, never silent. Gravity and Coriolis forces of the actual state are applied
// outside the motors (qfrc_applied = qfrc_bias on the arm's dofs), standing in for the PR-2's
// spring counterbalance and for MuJoCo 2.2.2's missing gravcomp: the real arm's 30 N m shoulder
// motors cannot hold it against gravity alone either.
//
// The controller's state lives in mjData.userdata (kArmControllerUserdata in pr2_mjcf.h): per
// arm the hold target (where Hold drives the arm) and the integrated joint error. So a copy of
// the data is a complete copy of the simulation and reruns are bit-identical.

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <array>
#include <string>

#include "base/input_error.h"
#include "base/name_table.h"
#include "sim/robot/dynamics_scratch.h"
#include "sim/robot/pr2_mjcf.h"

namespace ltldmp::sim {

/// How ExecuteTrajectory drives the arm.
enum class ArmControl {
  /// The default: C2 cubic spline through the IK solutions, inverse-dynamics feed-forward,
  /// PID with ArmControllerOptions::gains.
  kJointTrajectory,
  /// A simpler executor, kept for comparison: joint targets interpolated linearly between
  /// samples, a PD servo (servo_kp, servo_kd) with the joints' own damping fed forward, no
  /// inertial feed-forward (it lags fast plans by centimetres).
  kPositionServo,
};

/// The names of ArmControl in files, on the command line and in Python.
inline constexpr base::Named<ArmControl> kArmControlNames[] = {
    {"joint_trajectory", ArmControl::kJointTrajectory},
    {"position_servo", ArmControl::kPositionServo}};

/// "joint_trajectory" or "position_servo".
const char* ArmControlName(ArmControl control);

/// PID gains of one joint, in the units and meaning of control_toolbox::Pid on the PR-2:
/// torque = p * e + d * de/dt + clamp(i * integral(e), -i_clamp, i_clamp), e in rad.
struct JointGains {
  double p = 0.0;        ///< N m / rad
  double d = 0.0;        ///< N m s / rad
  double i = 0.0;        ///< N m / (rad s)
  double i_clamp = 0.0;  ///< N m, bound of the integral term
};
using ArmGains = std::array<JointGains, 7>;

/// The gains of the real PR-2's l_arm_controller / r_arm_controller (JointTrajectoryAction
/// controller, pr2_controller_configuration's pr2_arm_controllers.yaml), in chain order:
/// shoulder_pan p 2400 d 18 i 800 i_clamp 4; shoulder_lift 1200 / 10 / 700 / 4; upper_arm_roll
/// 1000 / 6 / 600 / 4; elbow_flex 700 / 4 / 450 / 4; forearm_roll 300 / 6 / 300 / 2; wrist_flex
/// 300 / 4 / 300 / 2; wrist_roll 300 / 4 / 300 / 2.
ArmGains Pr2ArmGains();

struct ArmControllerOptions {
  ArmControl mode = ArmControl::kJointTrajectory;
  /// Feedback gains of kJointTrajectory and of every hold.
  ArmGains gains = Pr2ArmGains();
  /// Stiffness of kPositionServo, N m / rad (> 0), as a MuJoCo position actuator's kp.
  double servo_kp = 600.0;
  /// Damping of kPositionServo on the velocity error, N m s / rad (>= 0): 20 N m s / rad on
  /// every joint, as passive joint damping with the planned velocity fed forward.
  double servo_kd = 20.0;
  /// Throws base::InputError naming the first bad field.
  void Validate() const;
};

/// What one control step applied.
struct ControlStep {
  Eigen::Matrix<double, 7, 1> torque = Eigen::Matrix<double, 7, 1>::Zero();  ///< motors, N m
  /// The joint whose demanded torque exceeded its effort limit the most (chain index), -1 if
  /// none did; its demand (N m, signed) and limit.
  int saturated_joint = -1;
  double demanded = 0.0;
  double limit = 0.0;
};

/// One arm's torque controller. Holds indices and gains only; the model must outlive it.
class ArmController {
 public:
  /// Throws base::InputError if the model lacks the arm's joints or motors, a motor has no
  /// positive ctrl range (the effort limit), or the model has too little userdata.
  ArmController(const mjModel& model, Arm arm, const ArmGains& gains = Pr2ArmGains());

  /// Call between mj_step1 and mj_step2 (qfrc_bias must be of the current state). Writes the
  /// motor torques clamp(feedforward + PID(q - qpos, qd - qvel)) into data.ctrl, the
  /// counterbalance qfrc_bias into data.qfrc_applied of the arm's dofs, and integrates the
  /// joint error (timestep * e) in data.userdata. q, qd: the setpoint (7 each, rad, rad / s);
  /// feedforward: 7 motor torques, N m.
  ControlStep Apply(const Eigen::Ref<const Eigen::VectorXd>& q,
                    const Eigen::Ref<const Eigen::VectorXd>& qd,
                    const Eigen::Ref<const Eigen::VectorXd>& feedforward, mjData& data) const;

  /// Apply with the hold target, zero velocity and no feed-forward: keeps the arm where
  /// SetHoldTarget last put it, against the load it carries (the integral term takes it up).
  ControlStep Hold(mjData& data) const;

  /// Sets the hold target (7 joints, rad). The integrated error is kept: the same PID state
  /// carries over from holding to tracking and back, as on the real controller.
  void SetHoldTarget(mjData& data, const Eigen::Ref<const Eigen::VectorXd>& q) const;
  /// Sets the hold target and clears the integrated error (after the arm was placed by hand).
  void Reset(mjData& data, const Eigen::Ref<const Eigen::VectorXd>& q) const;
  Eigen::VectorXd HoldTarget(const mjData& data) const;

  /// Effort limit of joint i (chain order), N m: the motor's ctrl range.
  double effort_limit(int i) const { return effort_[i]; }
  int dof_index(int i) const { return dof_[i]; }
  Arm arm() const { return arm_; }
  const ArmGains& gains() const { return gains_; }
  /// Returns this controller with other gains (same model and arm).
  ArmController WithGains(const ArmGains& gains) const;

 private:
  const mjModel* model_;
  Arm arm_;
  ArmGains gains_;
  int qpos_[7];
  int dof_[7];
  int actuator_[7];
  double effort_[7];
  int userdata_;  // first of the arm's 14 userdata entries
};

/// Inverse dynamics of the arms along a plan, computed on a DynamicsScratch (never on the
/// simulation's data). The other arm and every other body are at rest at the scratch's qpos.
class ArmFeedforward {
 public:
  /// `scratch` must be a scratch of the model the controller runs on and outlive this object.
  ArmFeedforward(DynamicsScratch& scratch, Arm arm);

  /// mj_inverse at (q, qd, qdd) on the arm's dofs (7 each): the generalized force under which
  /// mj_forward gives qacc = qdd at that state (gravity, Coriolis, the held object, rotor
  /// armature, minus the joint damping's passive force), N m.
  Eigen::VectorXd InverseDynamics(const Eigen::Ref<const Eigen::VectorXd>& q,
                                  const Eigen::Ref<const Eigen::VectorXd>& qd,
                                  const Eigen::Ref<const Eigen::VectorXd>& qdd);

  /// The motors' share of it for ArmController::Apply: InverseDynamics - qfrc_bias(q, qd) (the
  /// counterbalance applies the bias of the actual state) + timestep * damping * qdd, because
  /// MuJoCo's Euler integrator treats joint damping implicitly and so realises
  /// (M + timestep * D)^-1 force instead of M^-1 force. Written into `torque` (resized to 7),
  /// so the per-step call allocates nothing.
  void MotorTorques(const Eigen::Ref<const Eigen::VectorXd>& q,
                    const Eigen::Ref<const Eigen::VectorXd>& qd,
                    const Eigen::Ref<const Eigen::VectorXd>& qdd, Eigen::VectorXd& torque);

 private:
  // Puts the arm of the scratch at (q, qd, qdd); throws base::InputError unless each has
  // 7 finite values.
  void SetPlannedState(const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& qd,
                       const Eigen::Ref<const Eigen::VectorXd>& qdd);

  DynamicsScratch& scratch_;
  int qpos_[7];
  int dof_[7];
};

}  // namespace ltldmp::sim
