#pragma once
// A task scene as an immutable description (like mjModel): the compiled MuJoCo model of the
// scene's document (scene_mjcf.h: robot or floating hands, scenes/<task>.xml, cup, balls,
// container, reach objects) and the ids of everything the metrics need. Per-run state comes from
// MakeInitialState(); a Scene is never changed by a run, so one Scene serves many episodes.
//
// Carriers: with Carrier::kPr2 the cup is attached inside l_gripper_palm_link and the container
// inside r_gripper_palm_link (sim/robot/pr2_mjcf.h, `attachments`). With
// Carrier::kFloatingHands there is no robot: the left tool frame is a mocap body "left_hand";
// the cup is a free body welded to it (so contacts see the cup's real velocity), the container
// stands where the right gripper would hold it. Floating hands test the ball physics and the
// metrics without the arm, and run a trajectory exactly (no IK, no servo lag).
//
// Contact groups: balls contype 1 / conaffinity 5, cup and container contype 4 / conaffinity 1,
// so balls hit cup, container, floor, table, robot and each other, while cup and container
// never touch the robot that holds them (or each other).

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "sim/mujoco_model.h"
#include "sim/robot/arm_controller.h"
#include "sim/tasks/scene_mjcf.h"
#include "sim/tasks/scene_spec.h"

namespace ltldmp::sim {

class Scene {
 public:
  /// Builds the document (SceneMjcf), compiles it and looks up the ids. Validates the spec
  /// (base::InputError naming the field); throws MujocoError if the scene file is missing or
  /// MuJoCo rejects the document.
  Scene(const SceneSpec& spec, const SceneLayout& layout,
        Carrier carrier = Carrier::kFloatingHands);

  const SceneSpec& spec() const { return spec_; }
  const SceneLayout& layout() const { return layout_; }
  Carrier carrier() const { return carrier_; }
  const mjModel& model() const { return *model_; }
  /// The whole MJCF document that was compiled. Its <size> njmax / nconmax are tiny compile-time
  /// values (scene_mjcf.h); model() carries the real room for contacts and constraint rows.
  const std::string& mjcf() const { return mjcf_; }

  /// Site at the left tool frame ("l_tool").
  int tool_site() const { return tool_site_; }
  /// Floating hands: mocap index of "left_hand"; -1 with the PR-2.
  int hand_mocap() const { return hand_mocap_; }
  /// Body that carries the cup; the cup frame (centre of the bottom's top face, axis = its z)
  /// is `cup_offset()` in this body's frame (without rotation).
  int cup_body() const { return cup_body_; }
  const Eigen::Vector3d& cup_offset() const { return cup_offset_; }
  /// World position and rotation of the cup frame in `data` (after mj_forward / mj_step).
  void CupFrame(const mjData& data, Eigen::Vector3d& position, Eigen::Matrix3d& rotation) const;
  /// Body whose frame is the container frame (centre of the bottom's top face).
  int container_body() const { return container_body_; }
  /// One free body per ball, in creation order.
  const std::vector<int>& ball_bodies() const { return ball_bodies_; }
  /// Reach: bodies of the red cube, the bowl and the green cube; -1 in the pour scene.
  int red_cube_body() const { return red_cube_body_; }
  int bowl_body() const { return bowl_body_; }
  int green_cube_body() const { return green_cube_body_; }
  int torso_body() const { return torso_body_; }  // -1 with floating hands

  /// World pose of a torso-frame tool pose (the torso is not rotated): position and
  /// quaternion (w, x, y, z).
  void ToolPoseInWorld(const XyzRpy& pose_torso, double position[3], double quat[4]) const;
  /// The tool pose (the l_tool site) in the torso frame from `data`'s site kinematics: the
  /// site position minus layout().world_from_torso and the roll-pitch-yaw of its rotation.
  XyzRpy ToolPoseInTorso(const mjData& data) const;

  /// A fresh state: hands / arm at the layout's start pose and, in the pour scene, the balls
  /// dropped into the cup and settled for spec.pour.settle_s with the cup still. Deterministic.
  /// Throws MujocoError if MuJoCo warns while settling (the scene is badly tuned) or, with the
  /// PR-2, if the start pose cannot be reached.
  MjDataPtr MakeInitialState() const;

  /// The arms (PR-2) or the hand (floating hands) at the layout's start pose, mj_forward, the
  /// balls where the scene file puts them (not yet dropped into the cup): what the arm's
  /// kinematics and dynamics need without MakeInitialState's settling.
  MjDataPtr MakeStartPose() const;
  /// One physics step with the arms held: mj_step for floating hands; for the PR-2 mj_step1 /
  /// mj_step2 with both arms' controllers holding their hold targets (ArmController::Hold, as
  /// sim/robot/execute.h holds the other arm).
  void Step(mjData* data) const;

 private:
  SceneSpec spec_;
  SceneLayout layout_;
  Carrier carrier_;
  std::string mjcf_;
  MjModelPtr model_;
  int tool_site_ = -1;
  int hand_mocap_ = -1;
  int cup_body_ = -1;
  int container_body_ = -1;
  std::vector<int> ball_bodies_;
  int red_cube_body_ = -1;
  int bowl_body_ = -1;
  int green_cube_body_ = -1;
  int torso_body_ = -1;
  Eigen::Vector3d cup_offset_ = Eigen::Vector3d::Zero();
  std::vector<ArmController> arm_controllers_;  // PR-2: left and right

  // PR-2: sets both arms' joints (and their position targets) so the tools are at the layout's
  // start / hold poses.
  void MoveArmsToStart(mjData* data) const;
};

}  // namespace ltldmp::sim
