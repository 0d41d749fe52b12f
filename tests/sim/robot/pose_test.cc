#include "sim/robot/pose.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace ltldmp::sim {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;
constexpr int kNumTrials = 1000;

XyzRpy Pose(double x, double y, double z, double roll, double pitch, double yaw) {
  XyzRpy p;
  p << x, y, z, roll, pitch, yaw;
  return p;
}

TEST(Pose, RpyFollowsTheUrdfConventionZYX) {
  const Eigen::Isometry3d yaw = PoseFromXyzRpy(Pose(0, 0, 0, 0, 0, kPi / 2));
  EXPECT_TRUE((yaw.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));
  const Eigen::Isometry3d roll = PoseFromXyzRpy(Pose(0, 0, 0, kPi / 2, 0, 0));
  EXPECT_TRUE((roll.linear() * Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitZ()));
  // Roll is applied first (innermost): R = Rz(yaw) Ry(pitch) Rx(roll).
  const Eigen::Matrix3d expected = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()))
                                       .toRotationMatrix();
  EXPECT_TRUE(PoseFromXyzRpy(Pose(1, 2, 3, 0.1, 0.2, 0.3)).linear().isApprox(expected, 1e-15));
  EXPECT_TRUE(PoseFromXyzRpy(Pose(1, 2, 3, 0.1, 0.2, 0.3))
                  .translation()
                  .isApprox(Eigen::Vector3d(1, 2, 3)));
}

TEST(Pose, XyzRpyRoundTripsThroughIsometry) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> xyz(-2.0, 2.0), angle(-kPi + 1e-9, kPi),
      pitch(-kPi / 2 + 1e-3, kPi / 2 - 1e-3);
  for (int trial = 0; trial < kNumTrials; ++trial) {
    const XyzRpy p = Pose(xyz(rng), xyz(rng), xyz(rng), angle(rng), pitch(rng), angle(rng));
    const XyzRpy back = XyzRpyFromPose(PoseFromXyzRpy(p));
    EXPECT_LT((back - p).cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial;
  }
}

TEST(Pose, IsometryRoundTripsThroughXyzRpy) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < kNumTrials; ++trial) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() << n(rng), n(rng), n(rng);
    t.linear() = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
    const Eigen::Isometry3d back = PoseFromXyzRpy(XyzRpyFromPose(t));
    EXPECT_LT((back.matrix() - t.matrix()).cwiseAbs().maxCoeff(), 1e-12) << "trial " << trial;
  }
}

TEST(Pose, GimbalLockStillGivesTheSameRotation) {
  const Eigen::Isometry3d t = PoseFromXyzRpy(Pose(0, 0, 0, 0.4, kPi / 2, -0.7));
  const Eigen::Isometry3d back = PoseFromXyzRpy(XyzRpyFromPose(t));
  EXPECT_LT((back.matrix() - t.matrix()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Pose, XyzRpyNearPicksTheEquivalentClosestToTheReference) {
  // Roll 0.75 pi + 0.5 wraps to about -1.14 in (-pi, pi]; near a reference of 2.8 it stays 2.86.
  const XyzRpy p = Pose(0, 0, 0, 0.75 * kPi + 0.5, 0.1, 0.2);
  const XyzRpy near = XyzRpyNear(PoseFromXyzRpy(p), Pose(0, 0, 0, 2.8, 0, 0));
  EXPECT_LT((near - p).cwiseAbs().maxCoeff(), 1e-12);
  // The other rpy triple of the same rotation is chosen when the reference is near it.
  const XyzRpy flipped = Pose(0, 0, 0, 0.1 + kPi, kPi - 0.2, 0.3 + kPi);
  const XyzRpy chosen = XyzRpyNear(PoseFromXyzRpy(Pose(0, 0, 0, 0.1, 0.2, 0.3)), flipped);
  EXPECT_LT((chosen - flipped).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Pose, UnwrapAnglesKeepsASequenceContinuousAcrossPi) {
  Eigen::MatrixXd samples(40, 6);
  for (int t = 0; t < 40; ++t) {
    const double roll = 2.5 + 0.05 * t;  // passes pi at t = 13
    const XyzRpy wrapped =
        XyzRpyFromPose(PoseFromXyzRpy(Pose(0.1 * t, 0, 0, roll, 0.2, -3.0 - 0.02 * t)));
    samples.row(t) = wrapped.transpose();
  }
  UnwrapAngles(samples);
  for (int t = 1; t < 40; ++t) {
    EXPECT_NEAR(samples(t, 3) - samples(t - 1, 3), 0.05, 1e-9) << t;
    EXPECT_NEAR(samples(t, 5) - samples(t - 1, 5), -0.02, 1e-9) << t;
  }
}

TEST(Pose, UnwrapAnglesRejectsMissingColumns) {
  Eigen::MatrixXd samples(3, 4);
  EXPECT_THAT([&] { UnwrapAngles(samples, 3); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("expected angle columns [3, 6) in a matrix with 4 columns")));
}

TEST(Pose, BaseLinkPosesMoveIntoTheTorsoFrame) {
  const XyzRpy in_torso = BaseLinkToTorso(RealLeftGripperStartInBaseLink(), 0.15);
  const XyzRpy expected = Pose(0.532 + 0.05, 0.4, 0.777 - 0.739675 - 0.15, 0, 0, -kPi / 2);
  EXPECT_LT((in_torso - expected).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(TorsoInBaseLink(0.0).translation().z(), 0.739675, 1e-15);
}

}  // namespace
}  // namespace ltldmp::sim
