#include "sim/robot/arm_ik.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <stdexcept>
#include <vector>

#include "base/input_error.h"
#include "sim/mujoco_model.h"
#include "sim/robot/execute.h"

namespace ltldmp::sim {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;

class ArmIkTest : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = LoadMjcfString(StandalonePr2Mjcf(RobotMjcfOptions()), "pr2");
    data_ = MakeData(*model_);
  }
  MjModelPtr model_;
  MjDataPtr data_;
};

// Random joints inside the limits (margin 0.05 rad), continuous joints in [-pi, pi].
Eigen::VectorXd RandomJoints(const ArmIk& ik, std::mt19937& rng) {
  Eigen::VectorXd q(7);
  for (int i = 0; i < 7; ++i) {
    const double upper = ik.upper(i) - 0.05;
    std::uniform_real_distribution<double> u(ik.limited(i) ? ik.lower(i) + 0.05 : -kPi,
                                             ik.limited(i) ? upper : kPi);
    q(i) = u(rng);
  }
  return q;
}

TEST_F(ArmIkTest, ReachesRandomReachableTargetsInFewIterationsWithinLimits) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> noise(-0.2, 0.2);
  for (Arm arm : {Arm::kLeft, Arm::kRight}) {
    const ArmIk ik(*model_, arm);
    int worst_iterations = 0;
    std::vector<int> iterations;
    for (int trial = 0; trial < 200; ++trial) {
      const Eigen::VectorXd q_true = RandomJoints(ik, rng);
      SetArmJoints(*model_, *data_, arm, q_true);
      const Eigen::Isometry3d target = ik.ToolPoseInTorso(*data_);
      Eigen::VectorXd q_start = q_true;
      for (int i = 0; i < 7; ++i) q_start(i) += noise(rng);
      const IkResult result = ik.Solve(target, q_start, *data_);
      ASSERT_TRUE(result.converged) << "trial " << trial << ": " << result.reason;
      EXPECT_EQ(result.reason, "");
      EXPECT_LT(result.position_error_m, 1e-4);
      EXPECT_LT(result.rotation_error_rad, 1e-3);
      // Typically 3; stalls at the straight-wrist limit recover through the rolls' pi twin in
      // up to ~40 (measured over 2000 cases).
      EXPECT_LE(result.iterations, 60) << "trial " << trial;
      iterations.push_back(result.iterations);
      worst_iterations = std::max(worst_iterations, result.iterations);
      for (int i = 0; i < 7; ++i) {
        if (!ik.limited(i)) continue;
        EXPECT_GE(result.q(i), ik.lower(i)) << "joint " << i;
        EXPECT_LE(result.q(i), ik.upper(i)) << "joint " << i;
      }
      // The solution really puts the tool at the target.
      SetArmJoints(*model_, *data_, arm, result.q);
      EXPECT_LT((ik.ToolPoseInTorso(*data_).translation() - target.translation()).norm(), 1e-4);
    }
    std::sort(iterations.begin(), iterations.end());
    EXPECT_LE(iterations[iterations.size() / 2], 5) << "median iterations";
    RecordProperty(std::string("worst_iterations_") + ArmPrefix(arm),
                   std::to_string(worst_iterations));
  }
}

TEST_F(ArmIkTest, RecoversWhenTheStraightWristIsPinnedOnItsLimit) {
  const ArmIk ik(*model_, Arm::kLeft);
  Eigen::VectorXd q_true(7);
  q_true << 0.3, 0.2, 0.5, -1.2, 0.4, -0.3, 0.2;
  SetArmJoints(*model_, *data_, Arm::kLeft, q_true);
  const Eigen::Isometry3d target = ik.ToolPoseInTorso(*data_);
  // Rolls turned by pi: reaching the target from here needs wrist_flex = +0.3, past its upper
  // limit 0, so the descent pins the wrist at 0 and stalls there.
  Eigen::VectorXd q_start = q_true;
  q_start(4) += kPi;
  q_start(5) = 0.0;
  q_start(6) += kPi;
  const IkResult result = ik.Solve(target, q_start, *data_);
  ASSERT_TRUE(result.converged) << result.reason;
  EXPECT_NEAR(result.q(5), -0.3, 1e-3);
}

TEST_F(ArmIkTest, ReportsAnUnreachableTargetWithoutThrowing) {
  const ArmIk ik(*model_, Arm::kLeft);
  mj_kinematics(model_.get(), data_.get());
  Eigen::Isometry3d target = ik.ToolPoseInTorso(*data_);
  target.translation() += Eigen::Vector3d(2.0, 0.0, 0.0);
  const IkResult result = ik.Solve(target, ik.ArmQpos(*data_), *data_);
  EXPECT_FALSE(result.converged);
  EXPECT_THAT(result.reason, HasSubstr("did not converge"));
  EXPECT_THAT(result.reason, HasSubstr("out of reach"));
  EXPECT_GT(result.position_error_m, 1.0);
  ASSERT_EQ(result.q.size(), 7);
  for (int i = 0; i < 7; ++i) {
    if (!ik.limited(i)) continue;
    EXPECT_GE(result.q(i), ik.lower(i));
    EXPECT_LE(result.q(i), ik.upper(i));
  }
}

TEST_F(ArmIkTest, ClampsAStartOutsideTheLimits) {
  const ArmIk ik(*model_, Arm::kLeft);
  mj_kinematics(model_.get(), data_.get());
  const Eigen::Isometry3d target = ik.ToolPoseInTorso(*data_);
  Eigen::VectorXd q_start = Eigen::VectorXd::Zero(7);
  q_start(3) = 1.0;  // elbow flex upper limit is 0
  const IkResult result = ik.Solve(target, q_start, *data_);
  EXPECT_LE(result.q(3), 0.0);
}

TEST_F(ArmIkTest, RejectsABadStartAndBadOptions) {
  const ArmIk ik(*model_, Arm::kRight);
  EXPECT_THAT([&] { ik.Solve(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(6), *data_); },
              ::testing::ThrowsMessage<base::InputError>(
                  HasSubstr("expected q_start with 7 finite joint angles, got 6 values")));
  IkOptions options;
  options.lambda = -1.0;
  EXPECT_THAT([&] { ArmIk(*model_, Arm::kLeft, options); },
              ::testing::ThrowsMessage<base::InputError>(
                  HasSubstr("IkOptions.lambda: expected a value >= 0, got -1")));
  options = IkOptions();
  options.max_iterations = 0;
  EXPECT_THAT([&] { options.Validate(); },
              ::testing::ThrowsMessage<base::InputError>(
                  HasSubstr("IkOptions.max_iterations: expected a value >= 1, got 0")));
}

TEST(ArmIk, RejectsAModelWithoutTheRobot) {
  const MjModelPtr model = LoadMjcfString(
      "<mujoco><worldbody><geom type=\"sphere\" size=\"1\"/></worldbody></mujoco>", "empty");
  EXPECT_THAT([&] { ArmIk(*model, Arm::kLeft); },
              ::testing::ThrowsMessage<base::InputError>(
                  HasSubstr("no hinge joint 'l_shoulder_pan_joint'")));
}

TEST(ArmIk, RotationErrorIsTheAxisAngleFromCurrentToTarget) {
  const Eigen::Matrix3d current = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).matrix();
  const Eigen::Matrix3d target =
      Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()).matrix() * current;
  EXPECT_TRUE(RotationError(target, current).isApprox(Eigen::Vector3d(0, 0, 0.2), 1e-12));
}

}  // namespace
}  // namespace ltldmp::sim
