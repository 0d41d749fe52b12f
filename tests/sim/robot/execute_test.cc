#include "sim/robot/execute.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "base/input_error.h"
#include "sim/mujoco_model.h"
#include "tests/sim/robot/placed_robot.h"

namespace ltldmp::sim {
namespace {

using ::testing::HasSubstr;

using test::kTorsoLift;
using test::PlacedRobot;
using test::Robot;

// A smooth (minimum-jerk) 3 s, 61-sample motion of the left tool (placed_robot.h).
PoseTrajectory SmoothTrajectory() { return test::MinimumJerkMotion(3.0, 61); }

TEST(ExecuteTrajectory, TracksASmoothTrajectoryWithoutWarnings) {
  Robot robot = PlacedRobot();
  const PoseTrajectory trajectory = SmoothTrajectory();
  int observed = 0;
  const ExecutionResult result =
      ExecuteTrajectory(*robot.model, *robot.data, trajectory, ExecutionOptions(),
                        [&](int sample, const mjModel&, const mjData&) {
                          EXPECT_EQ(sample, observed);
                          ++observed;
                        });
  EXPECT_TRUE(result.completed);
  for (const SimIssue& issue : result.issues) ADD_FAILURE() << issue.sample << ": " << issue.what;
  EXPECT_EQ(observed, 61);
  EXPECT_EQ(DescribeWarnings(*robot.data), "");
  EXPECT_EQ(result.executed.rows(), 61);
  EXPECT_LT(result.max_tracking_error_m, 0.001);
  EXPECT_EQ(result.saturated_steps, 0);
  // Orientation is tracked too (rpy of the record chosen near the plan's).
  EXPECT_LT((result.executed.rightCols(3) - trajectory.poses.rightCols(3)).cwiseAbs().maxCoeff(),
            0.05);
  EXPECT_NEAR(result.sim_seconds, 0.2 + 3.0, 1e-9);
  RecordProperty("max_tracking_error_m", std::to_string(result.max_tracking_error_m));
}

TEST(ExecuteTrajectory, TheJointTrajectoryControllerTracksBetterThanTheOldServo) {
  const PoseTrajectory trajectory = SmoothTrajectory();
  Robot a = PlacedRobot();
  const ExecutionResult controller =
      ExecuteTrajectory(*a.model, *a.data, trajectory, ExecutionOptions());
  Robot b = PlacedRobot();
  ExecutionOptions servo;
  servo.control.mode = ArmControl::kPositionServo;
  const ExecutionResult lagging = ExecuteTrajectory(*b.model, *b.data, trajectory, servo);
  EXPECT_TRUE(lagging.completed);
  EXPECT_GT(lagging.max_tracking_error_m, 3.0 * controller.max_tracking_error_m);
  RecordProperty("servo_max_tracking_error_m", std::to_string(lagging.max_tracking_error_m));
}

TEST(ExecuteTrajectory, AFastTrajectoryReportsTorqueSaturationAtItsSamples) {
  // The smooth motion squeezed into 0.3 s asks far more than the 10-30 N m motors give.
  // As planned: retimed (the default), the same plan runs within the limits
  // (arm_retiming_test.cc).
  Robot robot = PlacedRobot();
  PoseTrajectory trajectory = SmoothTrajectory();
  trajectory.duration_s = 0.3;
  ExecutionOptions as_planned;
  as_planned.timing = Timing::kAsPlanned;
  const ExecutionResult result =
      ExecuteTrajectory(*robot.model, *robot.data, trajectory, as_planned);
  EXPECT_TRUE(result.completed);  // saturation is reported, not a stop
  EXPECT_GT(result.saturated_steps, 0);
  EXPECT_GT(result.peak_effort_ratio, 1.0);
  int saturated = 0;
  for (const SimIssue& issue : result.issues) {
    if (issue.what.find("torque limit: l_") == 0) {
      ++saturated;
      EXPECT_GE(issue.sample, 1);
      EXPECT_LE(issue.sample, 60);
      EXPECT_THAT(issue.what, HasSubstr("N m (effort limit "));
    }
  }
  EXPECT_GT(saturated, 0);
  EXPECT_GT(result.max_tracking_error_m, 0.003);
}

TEST(ExecuteTrajectory, OtherArmHoldsItsPose) {
  Robot robot = PlacedRobot();
  const ArmIk right(*robot.model, Arm::kRight);
  const Eigen::Isometry3d before = right.ToolPoseInTorso(*robot.data);
  ExecuteTrajectory(*robot.model, *robot.data, SmoothTrajectory(), ExecutionOptions());
  EXPECT_LT((right.ToolPoseInTorso(*robot.data).translation() - before.translation()).norm(),
            0.005);
}

TEST(ExecuteTrajectory, TwoRunsAreBitIdentical) {
  Robot a = PlacedRobot();
  Robot b = PlacedRobot();
  const ExecutionResult first =
      ExecuteTrajectory(*a.model, *a.data, SmoothTrajectory(), ExecutionOptions());
  const ExecutionResult second =
      ExecuteTrajectory(*b.model, *b.data, SmoothTrajectory(), ExecutionOptions());
  EXPECT_TRUE(first.executed == second.executed);
  for (int i = 0; i < a.model->nq; ++i) EXPECT_EQ(a.data->qpos[i], b.data->qpos[i]);
  for (int i = 0; i < a.model->nu; ++i) EXPECT_EQ(a.data->ctrl[i], b.data->ctrl[i]);
  for (int i = 0; i < a.model->nuserdata; ++i) EXPECT_EQ(a.data->userdata[i], b.data->userdata[i]);
}

TEST(ExecuteTrajectory, UnreachableSampleIsReportedAndTheRunContinues) {
  Robot robot = PlacedRobot();
  PoseTrajectory trajectory = SmoothTrajectory();
  trajectory.poses(30, 0) += 2.0;
  // As planned, executed sample 30 is plan sample 30 (retimed, the samples are at the plan's
  // period of executed time, and the arm slows down where the IK's best q jumps).
  ExecutionOptions as_planned;
  as_planned.timing = Timing::kAsPlanned;
  const ExecutionResult result =
      ExecuteTrajectory(*robot.model, *robot.data, trajectory, as_planned);
  ASSERT_FALSE(result.issues.empty());
  EXPECT_EQ(result.issues.front().sample, 30);
  EXPECT_THAT(result.issues.front().what, HasSubstr("did not converge"));
  EXPECT_GT(result.tracking_error_m(30), 0.5);
}

TEST(ExecuteTrajectory, StopsAtTheFirstMujocoWarning) {
  // A scene with room for a single contact and a box resting on the floor with four corners:
  // MuJoCo warns "too many contacts" on the first step, during settling.
  RobotMjcfOptions options;
  options.nconmax = 1;
  const std::string xml = AssembleMjcf(GeneratePr2Mjcf(options), "crowded", "",
                                       "<geom name=\"floor\" type=\"plane\" size=\"3 3 0.1\"/>"
                                       "<body name=\"box\" pos=\"1.5 0 0.05\"><freejoint/>"
                                       "<geom type=\"box\" size=\"0.05 0.05 0.05\"/></body>");
  const MjModelPtr model = LoadMjcfString(xml, "crowded");
  const MjDataPtr data = MakeData(*model);
  const ExecutionResult result =
      ExecuteTrajectory(*model, *data, SmoothTrajectory(), ExecutionOptions());
  EXPECT_FALSE(result.completed);
  ASSERT_FALSE(result.issues.empty());
  EXPECT_EQ(result.issues.back().sample, -1);
  EXPECT_THAT(result.issues.back().what, HasSubstr("MuJoCo warning: too many contacts"));
  EXPECT_EQ(result.executed.rows(), 61);
}

TEST(ExecuteTrajectory, RejectsNanAndNamesTheSample) {
  Robot robot = PlacedRobot();
  PoseTrajectory trajectory = SmoothTrajectory();
  trajectory.poses(7, 4) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT([&] { ExecuteTrajectory(*robot.model, *robot.data, trajectory, ExecutionOptions()); },
              ::testing::ThrowsMessage<base::InputError>(HasSubstr(
                  "PoseTrajectory.poses: sample 7 column 4 (pitch): expected a finite value")));
}

TEST(ExecuteTrajectory, RejectsTooFewSamplesWrongColumnsAndBadDuration) {
  Robot robot = PlacedRobot();
  PoseTrajectory trajectory = SmoothTrajectory();
  trajectory.poses.conservativeResize(1, 6);
  EXPECT_THAT(
      [&] { ValidateTrajectory(trajectory); },
      ::testing::ThrowsMessage<base::InputError>(HasSubstr("expected at least 2 samples, got 1")));
  trajectory = SmoothTrajectory();
  trajectory.poses.conservativeResize(61, 3);
  EXPECT_THAT([&] { ValidateTrajectory(trajectory); },
              ::testing::ThrowsMessage<base::InputError>(
                  HasSubstr("expected 6 columns (x y z roll pitch yaw), got 3")));
  trajectory = SmoothTrajectory();
  trajectory.duration_s = 0.0;
  EXPECT_THAT([&] { ExecuteTrajectory(*robot.model, *robot.data, trajectory, ExecutionOptions()); },
              ::testing::ThrowsMessage<base::InputError>(
                  HasSubstr("PoseTrajectory.duration_s: expected a value > 0 s, got 0")));
}

TEST(ExecuteTrajectory, RejectsBadOptions) {
  ExecutionOptions options;
  options.settle_s = -1.0;
  EXPECT_THAT([&] { options.Validate(); },
              ::testing::ThrowsMessage<base::InputError>(
                  HasSubstr("ExecutionOptions.settle_s: expected a value >= 0 s, got -1")));
  options = ExecutionOptions();
  options.substeps = -2;
  EXPECT_THAT([&] { options.Validate(); },
              ::testing::ThrowsMessage<base::InputError>(
                  HasSubstr("ExecutionOptions.substeps: expected a value >= 0, got -2")));
  options = ExecutionOptions();
  options.control.servo_kp = -3.0;
  EXPECT_THAT([&] { options.Validate(); },
              ::testing::ThrowsMessage<base::InputError>(
                  HasSubstr("ArmControllerOptions.servo_kp: expected a value > 0, got -3")));
  options = ExecutionOptions();
  options.ik.max_step_rad = 0.0;
  EXPECT_THAT([&] { options.Validate(); },
              ::testing::ThrowsMessage<base::InputError>(
                  HasSubstr("IkOptions.max_step_rad: expected a value > 0, got 0")));
}

TEST(MoveArmTo, PutsTheToolAtThePoseAtRest) {
  const MjModelPtr model = LoadMjcfString(StandalonePr2Mjcf(RobotMjcfOptions()), "pr2");
  const MjDataPtr data = MakeData(*model);
  const XyzRpy pose = BaseLinkToTorso(RealLeftGripperStartInBaseLink(), kTorsoLift);
  EXPECT_EQ(MoveArmTo(*model, *data, pose, ExecutionOptions()), std::nullopt);
  const ArmIk ik(*model, Arm::kLeft);
  EXPECT_LT((ik.ToolPoseInTorso(*data).translation() - pose.head<3>()).norm(), 1e-4);
  for (int i = 0; i < model->nv; ++i) EXPECT_EQ(data->qvel[i], 0.0);
  const ArmController controller(*model, Arm::kLeft);
  EXPECT_EQ(controller.HoldTarget(*data), ik.ArmQpos(*data));
  for (int i = 0; i < 7; ++i) EXPECT_EQ(data->ctrl[ik.actuator_index(i)], 0.0);
}

TEST(MoveArmTo, ReportsAnUnreachablePose) {
  const MjModelPtr model = LoadMjcfString(StandalonePr2Mjcf(RobotMjcfOptions()), "pr2");
  const MjDataPtr data = MakeData(*model);
  XyzRpy pose;
  pose << 2.5, 0.2, 0.0, 0.0, 0.0, 0.0;
  const std::optional<SimIssue> issue = MoveArmTo(*model, *data, pose, ExecutionOptions());
  ASSERT_TRUE(issue.has_value());
  EXPECT_EQ(issue->sample, 0);
  EXPECT_THAT(issue->what, HasSubstr("did not converge"));
}

}  // namespace
}  // namespace ltldmp::sim
