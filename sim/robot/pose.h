#pragma once
// The 6-D pose convention of ltldmp's PR-2 trajectories: x y z (metres) of the tool frame and
// roll pitch yaw (radians, URDF convention R = Rz(yaw) Ry(pitch) Rx(roll)), expressed in the
// torso frame (URDF link torso_lift_link). XyzRpy is the one 6-D pose type of sim/ and of the
// code that uses it; every roll-pitch-yaw conversion (to rotations, quaternions and isometries
// and back) is here. Also: unwrapping of angle sequences, and the base_link -> torso
// change of frame for the real set-up's poses.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "base/input_error.h"

namespace ltldmp::sim {

/// A 6-D pose: (x, y, z, roll, pitch, yaw), metres and radians.
using XyzRpy = Eigen::Matrix<double, 6, 1>;

/// The rotation Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d RotationFromRpy(double roll, double pitch, double yaw);

/// The same rotation as a unit quaternion (MuJoCo's w x y z order: `.w()` first), converted
/// from RotationFromRpy's matrix.
Eigen::Quaterniond QuatFromRpy(double roll, double pitch, double yaw);

/// Roll, pitch, yaw of a rotation with pitch = asin(-R20) in [-pi/2, pi/2], roll and yaw from
/// atan2: the quick inverse of RotationFromRpy that every recorded tool pose uses
/// (XyzRpyNear then picks the angles). Less accurate than XyzRpyFromPose near gimbal lock,
/// where asin loses digits and roll and yaw are not defined; replacing one by the other would
/// change the bits of every recorded trajectory.
Eigen::Vector3d RpyFromRotation(const Eigen::Matrix3d& rotation);

/// The isometry of `pose`: translation (x, y, z), rotation RotationFromRpy(roll, pitch, yaw).
Eigen::Isometry3d PoseFromXyzRpy(const XyzRpy& pose);

/// The inverse of PoseFromXyzRpy, with roll and yaw in (-pi, pi] and pitch in [-pi/2, pi/2].
/// At pitch = +-pi/2 (gimbal lock) roll is set to 0 and yaw carries the rotation.
XyzRpy XyzRpyFromPose(const Eigen::Isometry3d& pose);

/// Like XyzRpyFromPose, but of the two rpy triples that give the same rotation
/// ((r, p, y) and (r + pi, pi - p, y + pi)) and their 2*pi shifts, returns the one closest to
/// `reference` (rows 3..5), so a recorded trajectory can be compared with a commanded one.
XyzRpy XyzRpyNear(const Eigen::Isometry3d& pose, const XyzRpy& reference);

/// Unwraps columns [first_angle_column, first_angle_column + 3) of `samples` (T x D) in place:
/// each angle is shifted by a multiple of 2*pi to be within pi of the previous sample's.
/// Throws base::InputError if the columns do not exist.
void UnwrapAngles(Eigen::MatrixXd& samples, int first_angle_column = 3);

/// Pose of torso_lift_link in base_link for a torso lift (m): the URDF's torso_lift_joint
/// origin (-0.05, 0, 0.739675) raised by `torso_lift_m`.
Eigen::Isometry3d TorsoInBaseLink(double torso_lift_m);

/// Re-expresses a base_link-frame xyz-rpy pose in the torso frame for a torso lift (m).
XyzRpy BaseLinkToTorso(const XyzRpy& pose_in_base_link, double torso_lift_m);

/// The real experiments' poses (base_link frame, from the reference set-up's notes): the left
/// gripper's start (holding the cup), the right gripper (holding the container) and the roll
/// of the left gripper when pouring.
XyzRpy RealLeftGripperStartInBaseLink();
XyzRpy RealRightGripperInBaseLink();
inline constexpr double kRealPouringRollRad = 0.75 * 3.14159265358979323846;

}  // namespace ltldmp::sim
