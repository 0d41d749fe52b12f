#include "sim/robot/pose.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "base/input_error.h"

namespace ltldmp::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

double WrapNear(double angle, double reference) {
  return angle - 2.0 * kPi * std::round((angle - reference) / (2.0 * kPi));
}

}  // namespace

Eigen::Matrix3d RotationFromRpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Quaterniond QuatFromRpy(double roll, double pitch, double yaw) {
  return Eigen::Quaterniond(RotationFromRpy(roll, pitch, yaw));
}

Eigen::Vector3d RpyFromRotation(const Eigen::Matrix3d& r) {
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  return Eigen::Vector3d(roll, pitch, yaw);
}

Eigen::Isometry3d PoseFromXyzRpy(const XyzRpy& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = pose.head<3>();
  t.linear() = RotationFromRpy(pose(3), pose(4), pose(5));
  return t;
}

XyzRpy XyzRpyFromPose(const Eigen::Isometry3d& pose) {
  const Eigen::Matrix3d r = pose.linear();
  XyzRpy out;
  out.head<3>() = pose.translation();
  // R = Rz(y) Ry(p) Rx(r): R20 = -sin p, R21 = cos p sin r, R22 = cos p cos r,
  // R10 = sin y cos p, R00 = cos y cos p.
  const double cos_pitch = std::hypot(r(0, 0), r(1, 0));
  out(4) = std::atan2(-r(2, 0), cos_pitch);
  if (cos_pitch > 1e-12) {
    out(3) = std::atan2(r(2, 1), r(2, 2));
    out(5) = std::atan2(r(1, 0), r(0, 0));
  } else {
    // Gimbal lock: only yaw -+ roll is defined; put it all in yaw.
    out(3) = 0.0;
    out(5) = std::atan2(-r(0, 1), r(1, 1));
  }
  return out;
}

XyzRpy XyzRpyNear(const Eigen::Isometry3d& pose, const XyzRpy& reference) {
  const XyzRpy a = XyzRpyFromPose(pose);
  XyzRpy b = a;
  b(3) = a(3) + kPi;
  b(4) = kPi - a(4);
  b(5) = a(5) + kPi;
  XyzRpy best = a;
  double best_distance = 0.0;
  bool first = true;
  for (XyzRpy candidate : {a, b}) {
    for (int k = 3; k < 6; ++k) candidate(k) = WrapNear(candidate(k), reference(k));
    const double distance = (candidate.tail<3>() - reference.tail<3>()).squaredNorm();
    if (first || distance < best_distance) {
      best = candidate;
      best_distance = distance;
      first = false;
    }
  }
  return best;
}

void UnwrapAngles(Eigen::MatrixXd& samples, int first_angle_column) {
  if (first_angle_column < 0 || first_angle_column + 3 > samples.cols()) {
    throw base::InputError("UnwrapAngles: expected angle columns [" +
                           std::to_string(first_angle_column) + ", " +
                           std::to_string(first_angle_column + 3) + ") in a matrix with " +
                           std::to_string(samples.cols()) + " columns");
  }
  for (Eigen::Index t = 1; t < samples.rows(); ++t) {
    for (int k = first_angle_column; k < first_angle_column + 3; ++k) {
      samples(t, k) = WrapNear(samples(t, k), samples(t - 1, k));
    }
  }
}

Eigen::Isometry3d TorsoInBaseLink(double torso_lift_m) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() << -0.05, 0.0, 0.739675 + torso_lift_m;
  return t;
}

XyzRpy BaseLinkToTorso(const XyzRpy& pose_in_base_link, double torso_lift_m) {
  const Eigen::Isometry3d in_torso =
      TorsoInBaseLink(torso_lift_m).inverse() * PoseFromXyzRpy(pose_in_base_link);
  return XyzRpyNear(in_torso, pose_in_base_link);
}

XyzRpy RealLeftGripperStartInBaseLink() {
  XyzRpy p;
  p << 0.532, 0.4, 0.777, 0.0, 0.0, -kPi / 2;
  return p;
}

XyzRpy RealRightGripperInBaseLink() {
  XyzRpy p;
  p << 0.524, -0.4, 0.884, 0.0, 0.0, kPi / 2;
  return p;
}

}  // namespace ltldmp::sim
