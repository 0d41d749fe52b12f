#include "sim/robot/pose.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "base/input_error.h"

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
              ::testing::ThrowsMessage<base::InputError>(
                  HasSubstr("expected angle columns [3, 6) in a matrix with 4 columns")));
}

TEST(Pose, BaseLinkPosesMoveIntoTheTorsoFrame) {
  const XyzRpy in_torso = BaseLinkToTorso(RealLeftGripperStartInBaseLink(), 0.15);
  const XyzRpy expected = Pose(0.532 + 0.05, 0.4, 0.777 - 0.739675 - 0.15, 0, 0, -kPi / 2);
  EXPECT_LT((in_torso - expected).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(TorsoInBaseLink(0.0).translation().z(), 0.739675, 1e-15);
}

// Seeded random rotations for the conversion tests: rpy with pitch in [pitch_lo, pitch_hi].
Eigen::Vector3d RandomRpy(std::mt19937_64& rng, double pitch_lo, double pitch_hi) {
  std::uniform_real_distribution<double> angle(-kPi + 1e-9, kPi), pitch(pitch_lo, pitch_hi);
  const double roll = angle(rng);
  const double p = pitch(rng);
  return Eigen::Vector3d(roll, p, angle(rng));
}

double MaxAbs(const Eigen::Matrix3d& m) { return m.cwiseAbs().maxCoeff(); }

TEST(Pose, RotationQuaternionAndIsometryOfAnRpyAgree) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < kNumTrials; ++trial) {
    const Eigen::Vector3d rpy = RandomRpy(rng, -kPi / 2, kPi / 2);
    const Eigen::Matrix3d r = RotationFromRpy(rpy[0], rpy[1], rpy[2]);
    // The isometry uses the very same rotation, bit for bit.
    const Eigen::Matrix3d from_pose =
        PoseFromXyzRpy(Pose(1, 2, 3, rpy[0], rpy[1], rpy[2])).linear();
    EXPECT_EQ(from_pose, r) << "trial " << trial;
    const Eigen::Quaterniond q = QuatFromRpy(rpy[0], rpy[1], rpy[2]);
    EXPECT_NEAR(q.norm(), 1.0, 1e-14) << "trial " << trial;
    EXPECT_EQ(q.coeffs(), Eigen::Quaterniond(r).coeffs()) << "trial " << trial;
    EXPECT_LT(MaxAbs(q.toRotationMatrix() - r), 1e-14) << "trial " << trial;
  }
}

TEST(Pose, RpyFromRotationInvertsRotationFromRpy) {
  const Eigen::Vector3d rpy(0.75 * kPi, 0.2, -kPi / 2);
  EXPECT_NEAR((RpyFromRotation(RotationFromRpy(rpy[0], rpy[1], rpy[2])) - rpy).norm(), 0, 1e-12);
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < kNumTrials; ++trial) {
    const Eigen::Vector3d p = RandomRpy(rng, -kPi / 2 + 1e-3, kPi / 2 - 1e-3);
    const Eigen::Vector3d back = RpyFromRotation(RotationFromRpy(p[0], p[1], p[2]));
    EXPECT_LT((back - p).cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial;
  }
}

TEST(Pose, ConversionsKeepTheRotationNearGimbalLock) {
  // Pitch 1e-12 .. 1e-2 from +-pi/2, and exactly at it. Roll and yaw are ill-conditioned there:
  // both inverses take them from matrix entries of size cos(pitch), so the rounding error of
  // the entries (~1e-16) becomes an angle error of ~1e-16 / cos(pitch). The careful inverse
  // keeps the rotation within that bound and is exact at the lock itself.
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> exponent(-12, -2);
  for (int trial = 0; trial < kNumTrials; ++trial) {
    const double sign = trial % 2 == 0 ? 1.0 : -1.0;
    const double gap = trial % 10 == 0 ? 0.0 : std::pow(10.0, exponent(rng));
    Eigen::Vector3d rpy = RandomRpy(rng, -1, 1);
    rpy[1] = sign * (kPi / 2 - gap);
    const Eigen::Matrix3d r = RotationFromRpy(rpy[0], rpy[1], rpy[2]);
    const double bound = gap == 0.0 ? 1e-12 : 1e-14 / gap + 1e-14;
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = r;
    const XyzRpy careful = XyzRpyFromPose(t);
    EXPECT_LE(std::abs(careful[4]), kPi / 2) << "trial " << trial;
    EXPECT_LT(MaxAbs(PoseFromXyzRpy(careful).linear() - r), bound)
        << "trial " << trial << " gap " << gap;
    // XyzRpyNear agrees with the careful inverse on the rotation, whatever the reference.
    const XyzRpy near = XyzRpyNear(t, Pose(0, 0, 0, rpy[0], rpy[1], rpy[2]));
    EXPECT_LT(MaxAbs(PoseFromXyzRpy(near).linear() - r), bound)
        << "trial " << trial << " gap " << gap;
    // The quick inverse also loses pitch digits to asin (~sqrt of the rounding error), and at
    // the lock itself it has no case of its own: roll and yaw come from rounding noise there,
    // so it is only held to a bound away from it.
    if (gap == 0.0) continue;
    const Eigen::Vector3d quick = RpyFromRotation(r);
    EXPECT_LT(MaxAbs(RotationFromRpy(quick[0], quick[1], quick[2]) - r), bound + 1e-7)
        << "trial " << trial << " gap " << gap;
  }
}

TEST(Pose, XyzRpyNearGivesTheSameRotationWithinPiOfAnyReference) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> reference(-10.0, 10.0);
  for (int trial = 0; trial < kNumTrials; ++trial) {
    const Eigen::Vector3d rpy = RandomRpy(rng, -kPi / 2 + 1e-3, kPi / 2 - 1e-3);
    const XyzRpy pose = Pose(0.1, -0.2, 0.3, rpy[0], rpy[1], rpy[2]);
    // Its own angles are what it gives back near themselves.
    EXPECT_LT((XyzRpyNear(PoseFromXyzRpy(pose), pose) - pose).cwiseAbs().maxCoeff(), 1e-9)
        << "trial " << trial;
    const XyzRpy ref = Pose(0, 0, 0, reference(rng), reference(rng), reference(rng));
    const XyzRpy near = XyzRpyNear(PoseFromXyzRpy(pose), ref);
    EXPECT_LT((near.head<3>() - pose.head<3>()).cwiseAbs().maxCoeff(), 1e-15) << "trial " << trial;
    EXPECT_LT(MaxAbs(PoseFromXyzRpy(near).linear() - PoseFromXyzRpy(pose).linear()), 1e-12)
        << "trial " << trial;
    for (int k = 3; k < 6; ++k) {
      EXPECT_LE(std::abs(near[k] - ref[k]), kPi + 1e-9) << "trial " << trial << " angle " << k;
    }
  }
}

}  // namespace
}  // namespace ltldmp::sim
