#pragma once
// What the executor tests share: the bare PR-2 with both arms at the real set-up's poses, and
// a minimum-jerk motion of the left tool from its start pose.

#include <gtest/gtest.h>

#include "sim/mujoco_model.h"
#include "sim/robot/execute.h"
#include "sim/robot/pose.h"

namespace ltldmp::sim::test {

inline constexpr double kTorsoLift = 0.15;  // RobotMjcfOptions' default

/// A minimum-jerk motion of the left tool from the real set-up's start pose over `duration_s`
/// in `samples` samples: 0.1 m forward, 0.15 m right, 0.1 m up and 0.6 rad of roll.
inline PoseTrajectory MinimumJerkMotion(double duration_s, int samples) {
  const XyzRpy start = BaseLinkToTorso(RealLeftGripperStartInBaseLink(), kTorsoLift);
  XyzRpy delta;
  delta << 0.1, -0.15, 0.1, 0.6, 0.0, 0.0;
  PoseTrajectory trajectory;
  trajectory.duration_s = duration_s;
  trajectory.poses.resize(samples, 6);
  for (int t = 0; t < samples; ++t) {
    const double tau = t / static_cast<double>(samples - 1);
    const double s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
    trajectory.poses.row(t) = (start + s * delta).transpose();
  }
  return trajectory;
}

struct Robot {
  MjModelPtr model;
  MjDataPtr data;
};

/// The bare robot with the right arm at the real set-up's pose and the left at the motion's
/// start.
inline Robot PlacedRobot() {
  Robot robot{LoadMjcfString(StandalonePr2Mjcf(RobotMjcfOptions()), "pr2"), nullptr};
  robot.data = MakeData(*robot.model);
  ExecutionOptions right;
  right.arm = Arm::kRight;
  EXPECT_EQ(MoveArmTo(*robot.model, *robot.data,
                      BaseLinkToTorso(RealRightGripperInBaseLink(), kTorsoLift), right),
            std::nullopt);
  EXPECT_EQ(MoveArmTo(*robot.model, *robot.data,
                      MinimumJerkMotion(3.0, 61).poses.row(0).transpose(), ExecutionOptions()),
            std::nullopt);
  return robot;
}

}  // namespace ltldmp::sim::test
