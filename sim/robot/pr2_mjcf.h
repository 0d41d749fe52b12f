#pragma once
// The PR-2 for MuJoCo, generated from the project's URDF (models/pr2/pr2.urdf) through urdfdom:
// there is no hand-kept MJCF copy. Only the 14 arm joints (7 per arm) move; the torso lift,
// head pan/tilt, grippers, casters and every other URDF joint are frozen at configured values
// into the body transforms. The pieces of RobotMjcf are spliced into a scene's <mujoco>
// document (sim/tasks) or assembled into a standalone robot by StandalonePr2Mjcf. They are
// written with sim/mjcf_writer.h, every number with all 17 significant digits.
//
// Names in the generated model: bodies are the URDF link names, arm joints and their torque
// motors (ctrl = N m, ctrlrange = the URDF's effort limit) carry the URDF joint names (e.g. "l_shoulder_pan_joint"), the tool frames are sites
// "l_tool" / "r_tool" (at l/r_gripper_tool_frame), and the head camera is "head_camera". The
// head camera sits at the URDF's wide_stereo_optical_frame (z forward, x right, y down) turned
// by pi about its x axis, because a MuJoCo camera looks along its -z with y up: quat (0 1 0 0).
//
// Collisions: robot collision geoms have contype 2 / conaffinity 1, so they never collide with
// each other (2 & 1 == 0) but do collide with scene geoms that keep MuJoCo's default
// contype = conaffinity = 1. Visual geoms (group 1) collide with nothing; collision geoms are in
// group 3 (hidden by default).

#include <array>
#include <map>
#include <string>

#include "base/input_error.h"

namespace ltldmp::sim {

/// Which PR-2 arm.
enum class Arm { kLeft, kRight };

/// "l" or "r": the URDF name prefix of an arm.
const char* ArmPrefix(Arm arm);

/// The 7 joint names of one arm in chain order: shoulder_pan, shoulder_lift, upper_arm_roll,
/// elbow_flex, forearm_roll, wrist_flex, wrist_roll (with the "l_" / "r_" prefix and "_joint").
std::array<std::string, 7> ArmJointNames(Arm arm);

/// Name of the tool-frame site of an arm in the generated model: "l_tool" or "r_tool".
std::string ToolSiteName(Arm arm);

/// Name of the torso body (the frame of 6-D poses): "torso_lift_link".
inline constexpr const char* kTorsoBody = "torso_lift_link";

/// Size of mjData.userdata in the generated model: the arm controller's state, 14 doubles per
/// arm (7 hold targets, 7 integrated joint errors; sim/robot/arm_controller.h). Keeping it in
/// mjData makes a copy of the data a complete copy of the simulation.
inline constexpr int kArmControllerUserdata = 28;

/// Size of each joint's jnt_user in the generated model: entry kJointUserVelocityLimit of an
/// arm joint is the URDF's velocity limit (rad/s); other joints' entries are 0.
inline constexpr int kJointUserSize = 1;
inline constexpr int kJointUserVelocityLimit = 0;

/// Name of the head camera in the generated model.
inline constexpr const char* kHeadCamera = "head_camera";

/// How the PR-2 model is generated. Units: metres, radians, N m / rad, seconds.
struct RobotMjcfOptions {
  /// The URDF to read; empty: the project's PR-2 with primitive shapes, DefaultPr2UrdfPath().
  std::string urdf_path;
  /// Frozen torso_lift_joint value, within the URDF limits [0, 0.33] m.
  double torso_lift_m = 0.15;
  /// Frozen head_pan_joint / head_tilt_joint values (URDF limits [-3.007, 3.007] and
  /// [-0.471238, 1.39626]); positive tilt looks down. The defaults look at the workspace in
  /// front of the robot at table height.
  double head_pan_rad = 0.0;
  double head_tilt_rad = 0.65;
  /// Frozen gap between the finger tips, in [0, 0.09] m. The four finger joints get the angle
  /// asin(gap / (2 * 0.09137)) (0.09137 m = finger length in the URDF), an approximation of the
  /// PR-2 gripper's linkage.
  double gripper_opening_m = 0.05;
  /// Added to the URDF damping of each arm joint, N m s / rad (>= 0). 0 by default: the joint
  /// trajectory controller damps with its own d gains, and passive damping would eat the
  /// effort budget (20 N m s / rad, what the position servo damps with, costs the 10 N m
  /// wrist motors their whole limit at 0.5 rad/s).
  double arm_extra_damping = 0.0;
  /// Rotor inertia added to each arm joint (MuJoCo armature), kg m^2 (>= 0).
  double arm_armature = 0.05;
  /// Physics time step, s (> 0).
  double timestep_s = 0.002;
  /// MuJoCo's <size njmax nconmax>: room for constraints and contacts (> 0).
  int njmax = 1000;
  int nconmax = 300;
  /// World position (m) and yaw (rad) of base_footprint (the floor point under the robot).
  std::array<double, 3> base_position_m = {0.0, 0.0, 0.0};
  double base_yaw_rad = 0.0;
  /// Extra MJCF placed inside the named link's body, e.g.
  /// {"l_gripper_palm_link", "<body name=\"cup\" pos=\"0.15 0 0\">...</body>"}: how held
  /// objects (cup, container) are attached as grasped. The link must exist in the URDF.
  std::map<std::string, std::string> attachments;

  /// Throws base::InputError naming the first bad field, its value and the valid range.
  void Validate() const;
};

/// Pieces to splice into a scene's <mujoco> document.
struct RobotMjcf {
  /// <compiler .../><option .../><size .../> (angles in radians, CG solver).
  std::string compiler_and_options;
  /// <default>..</default><asset>..</asset>: a top-level default (contact solref 0.005 1) with
  /// the classes "pr2_visual" / "pr2_collision", and the robot's materials (names "pr2_*").
  std::string defaults_and_assets;
  /// The robot's <body> tree (goes inside <worldbody>).
  std::string worldbody;
  /// <motor .../> elements, one per arm joint, ctrlrange = +-URDF effort (go inside <actuator>).
  std::string actuators;
  /// <exclude .../> elements (go inside <contact>); empty while contype/conaffinity suffice.
  std::string contact;
};

/// The project's PR-2: models/pr2/pr2.urdf in the data folder (sim/data_dir.h). Throws
/// base::InputError as DataDir() when the data folder is not found.
std::string DefaultPr2UrdfPath();

/// Reads options.urdf_path (empty: DefaultPr2UrdfPath()) with urdfdom and generates the MJCF
/// pieces.
/// Throws base::InputError for bad options (see Validate, and a frozen value outside the
/// URDF's joint limits, or an attachment to an unknown link) and std::runtime_error
/// "<path>: <reason>" for a missing/unreadable file, malformed URDF, or missing required
/// links/joints.
RobotMjcf GeneratePr2Mjcf(const RobotMjcfOptions& options);

/// As GeneratePr2Mjcf, from URDF text; `source` names it in messages (e.g. a path).
RobotMjcf GeneratePr2MjcfFromString(const std::string& urdf_text, const std::string& source,
                                    const RobotMjcfOptions& options);

/// A whole <mujoco model="pr2"> document: the robot alone, with a floor and a light.
std::string StandalonePr2Mjcf(const RobotMjcfOptions& options);

/// Assembles a document from robot pieces plus scene parts (each may be empty): `scene_assets`
/// goes in an extra <asset>, `scene_worldbody` beside the robot in <worldbody>.
std::string AssembleMjcf(const RobotMjcf& robot, const std::string& model_name,
                         const std::string& scene_assets, const std::string& scene_worldbody);

}  // namespace ltldmp::sim
