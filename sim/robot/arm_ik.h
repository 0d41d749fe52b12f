#pragma once
// Damped-least-squares inverse kinematics for one PR-2 arm on MuJoCo's site Jacobian
// (mj_jacSite): 7 joints, a 6-D target (tool-frame position and orientation) in the torso frame,
// joint-limit clamping, warm start from given joints. Works on any compiled model that contains
// the generated PR-2 (sim/robot/pr2_mjcf.h), bare or inside a scene.

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

#include "base/input_error.h"
#include "sim/robot/pr2_mjcf.h"

namespace ltldmp::sim {

/// Settings of the IK solver.
struct IkOptions {
  /// Damping lambda of dq = J^T (J J^T + lambda^2 I)^-1 e (J: 6 x 7, metres and radians).
  double lambda = 0.01;
  /// Maximum DLS iterations over all attempts (>= 1). Warm-started solves along a path take 1;
  /// from 0.2 rad away typically 3, up to ~40 when the twin retry is needed.
  int max_iterations = 200;
  /// Converged when the position error is below this (m) and the rotation error below
  /// rotation_tolerance_rad.
  double position_tolerance_m = 1e-4;
  double rotation_tolerance_rad = 1e-3;
  /// Largest joint step per iteration (max-norm, rad; > 0): keeps far targets stable.
  double max_step_rad = 0.3;
  /// Throws base::InputError naming the first bad field.
  void Validate() const;
};

/// Outcome of one IK solve. Never an exception for an unreachable target: `converged` is false
/// and `reason` says why; `q` is then the best configuration found (least error).
struct IkResult {
  Eigen::VectorXd q;  ///< 7 arm joint angles, rad, chain order (see ArmJointNames)
  bool converged = false;
  int iterations = 0;  ///< DLS steps taken (all attempts)
  double position_error_m = 0.0;
  double rotation_error_rad = 0.0;
  std::string reason;  ///< "" when converged
};

/// IK for one arm of a model containing the PR-2. Holds indices only; the model must outlive it.
/// A descent stops when converged, after max_iterations, or after 25 iterations without
/// progress; a stall with the elbow or wrist straight on its limit is retried once from the
/// twin configuration with the neighbouring roll joints turned by pi (the same tool pose).
class ArmIk {
 public:
  /// Throws base::InputError if the model lacks the arm's joints, tool site, actuators or
  /// the torso body.
  ArmIk(const mjModel& model, Arm arm, const IkOptions& options = IkOptions());

  /// Solves for `target_in_torso` (tool frame in the torso frame) from `q_start` (7 joints,
  /// rad). `scratch` is any mjData of the model: its qpos (other joints) is used as is and its
  /// arm joints are overwritten. Throws base::InputError if q_start is not 7 finite values.
  IkResult Solve(const Eigen::Isometry3d& target_in_torso, const Eigen::VectorXd& q_start,
                 mjData& scratch) const;

  /// Tool frame in the torso frame from `data`'s current kinematics (site_xpos/site_xmat and
  /// the torso body's xpos/xmat; call mj_kinematics or mj_forward first).
  Eigen::Isometry3d ToolPoseInTorso(const mjData& data) const;

  /// The arm's 7 joint values in data.qpos.
  Eigen::VectorXd ArmQpos(const mjData& data) const;

  Arm arm() const { return arm_; }
  const IkOptions& options() const { return options_; }
  int qpos_index(int i) const { return qpos_index_[i]; }          ///< into qpos, i in [0, 7)
  int dof_index(int i) const { return dof_index_[i]; }            ///< into qvel / qfrc_*
  int actuator_index(int i) const { return actuator_index_[i]; }  ///< into ctrl
  int site_id() const { return site_id_; }
  int torso_body_id() const { return torso_body_id_; }
  bool limited(int i) const { return limited_[i]; }
  double lower(int i) const { return lower_[i]; }
  double upper(int i) const { return upper_[i]; }

 private:
  // Plain DLS descent from q_start for at most max_iterations steps; no reason text.
  IkResult Descend(const Eigen::Isometry3d& target_in_torso, const Eigen::VectorXd& q_start,
                   int max_iterations, mjData& scratch) const;

  const mjModel& model_;
  Arm arm_;
  IkOptions options_;
  int qpos_index_[7];
  int dof_index_[7];
  int actuator_index_[7];
  bool limited_[7];
  double lower_[7];
  double upper_[7];
  int site_id_;
  int torso_body_id_;
};

/// Rotation error vector (axis * angle, rad) taking `current` to `target`: log(target current^T).
Eigen::Vector3d RotationError(const Eigen::Matrix3d& target, const Eigen::Matrix3d& current);

}  // namespace ltldmp::sim
