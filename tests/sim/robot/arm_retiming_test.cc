#include "sim/robot/arm_retiming.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "base/input_error.h"
#include "sim/mujoco_model.h"
#include "sim/robot/execute.h"
#include "tests/sim/robot/placed_robot.h"

namespace ltldmp::sim {
namespace {

using ::testing::HasSubstr;

using test::PlacedRobot;
using test::Robot;

PoseTrajectory Motion(double duration_s, int samples = 61) {
  return test::MinimumJerkMotion(duration_s, samples);
}

// The joint spline ExecuteTrajectory follows (knots at the plan's sample times).
JointSpline SplineOf(const Robot& robot, const PoseTrajectory& trajectory) {
  const JointPlan plan =
      SolveJointPlan(*robot.model, *robot.data, trajectory, ExecutionOptions());
  Eigen::VectorXd times(trajectory.poses.rows());
  for (Eigen::Index t = 0; t < times.size(); ++t) {
    times(t) = trajectory.duration_s * static_cast<double>(t) /
               static_cast<double>(times.size() - 1);
  }
  return JointSpline(times, plan.joint_targets);
}

// The motors' torque of the retimed motion at time t, recomputed from scratch with mj_inverse
// on a fresh copy of the model (not through ArmFeedforward): M qdd + D qd + h D qdd.
struct Demand {
  Eigen::VectorXd qd, torque;
};
Demand Recompute(const Robot& robot, const JointSpline& spline, const RetimedPath& timing,
                 double t) {
  const PathTimeSample st = SamplePathTime(timing, t);
  JointSetpoint at = spline.Evaluate(st.s);
  if (st.s <= spline.times()(0)) at.qdd = spline.knot_accelerations().row(0).transpose();
  if (st.s >= spline.times()(spline.times().size() - 1)) {
    at.qdd = spline.knot_accelerations().bottomRows(1).transpose();
  }
  const Eigen::VectorXd qd = at.qd * st.s_dot;
  const Eigen::VectorXd qdd = at.qd * st.s_ddot + at.qdd * st.s_dot * st.s_dot;
  DynamicsScratch scratch(*robot.model);
  scratch.CopyPositions(*robot.data);
  const mjModel& m = scratch.model();
  mjData& d = scratch.data();
  const ArmController controller(*robot.model, Arm::kLeft);
  const ArmIk ik(*robot.model, Arm::kLeft);
  for (int i = 0; i < 7; ++i) {
    d.qpos[ik.qpos_index(i)] = at.q(i);
    d.qvel[controller.dof_index(i)] = qd(i);
    d.qacc[controller.dof_index(i)] = qdd(i);
  }
  mj_inverse(&m, &d);
  Demand demand{qd, Eigen::VectorXd(7)};
  for (int i = 0; i < 7; ++i) {
    const int dof = controller.dof_index(i);
    // The counterbalance applies qfrc_bias of the state; the implicit damping needs h D qdd.
    demand.torque(i) = d.qfrc_inverse[dof] - d.qfrc_bias[dof] +
                       m.opt.timestep * m.dof_damping[dof] * qdd(i);
  }
  return demand;
}

TEST(RetimeArmPath, LooseLimitsKeepThePlansTimingExactly) {
  // The smooth 3 s motion is far inside the limits: s-dot = 1 everywhere.
  const Robot robot = PlacedRobot();
  const JointSpline spline = SplineOf(robot, Motion(3.0));
  DynamicsScratch scratch(*robot.model);
  scratch.CopyPositions(*robot.data);
  const RetimedPath path = RetimeArmPath(scratch, Arm::kLeft, spline, ArmRetimingOptions());
  EXPECT_LT((path.x.array() - 1.0).abs().maxCoeff(), 1e-9);
  EXPECT_NEAR(path.duration(), 3.0, 1e-9);
}

// The fast plan of these tests: the motion in 0.3 s at 20 Hz (7 samples, 50 ms segments as in
// the experiments' plans), several times what the shoulder motors give.
PoseTrajectory FastPlan() { return Motion(0.3, 7); }

// The fast plan retimed with the default options, and what the checks need.
class FastRetiming : public ::testing::Test {
 protected:
  Robot robot = PlacedRobot();
  JointSpline spline = SplineOf(robot, FastPlan());
  ArmRetimingOptions options;
  RetimedPath path;
  ArmLimits limits;
  FastRetiming() {
    // Torque and velocity limits only, so that the torque is what binds.
    options.acceleration = AccelerationLimits::kNone;
    DynamicsScratch scratch(*robot.model);
    scratch.CopyPositions(*robot.data);
    path = RetimeArmPath(scratch, Arm::kLeft, spline, options);
    limits = ReadArmLimits(*robot.model, Arm::kLeft, options.acceleration);
  }
};

TEST_F(FastRetiming, IsSlowedIntoEveryLimitAsARecheckByMjInverseConfirms) {
  EXPECT_GT(path.duration(), 0.4);  // 0.3 s asks more than the motors' torque
  // Time is strictly increasing and s-dot never exceeds the plan's.
  for (Eigen::Index i = 1; i < path.t.size(); ++i) EXPECT_GT(path.t(i), path.t(i - 1));
  EXPECT_LE(path.x.maxCoeff(), 1.0 + 1e-9);
  // Dense resampling, 1 ms: between grid points the bound holds up to the discretisation
  // error (u constant per cell, O(delta)): 0.9% of the effort here (docs/retiming.md).
  double worst_torque = 0.0, worst_speed = 0.0;
  for (double t = 0.0; t <= path.duration(); t += 1e-3) {
    const Demand demand = Recompute(robot, spline, path, t);
    for (int j = 0; j < 7; ++j) {
      worst_torque = std::max(worst_torque, std::abs(demand.torque(j)) / limits.effort(j));
      worst_speed = std::max(worst_speed, std::abs(demand.qd(j)) / limits.velocity(j));
    }
  }
  EXPECT_LE(worst_torque, options.effort_fraction + 0.015);
  EXPECT_GT(worst_torque, options.effort_fraction - 0.05);  // time-optimal: it uses the limit
  EXPECT_LE(worst_speed, 1.0 + 1e-6);
  RecordProperty("retimed_duration_s", std::to_string(path.duration()));
  RecordProperty("worst_effort_ratio", std::to_string(worst_torque));
}

TEST_F(FastRetiming, IsNoSlowerThanTheBestUniformSlowDown) {
  // Bisection on a uniform time scale c (s = c t, x = c^2, u = 0) against the true torque and
  // velocity at the grid points: the retiming must not take longer than 0.3 s / c.
  const Eigen::VectorXd grid = ArmRetimingGrid(spline, options.intervals_per_segment);
  auto feasible = [&](double c) {
    RetimedPath uniform;
    uniform.s = grid;
    uniform.x = Eigen::VectorXd::Constant(grid.size(), c * c);
    uniform.u = Eigen::VectorXd::Zero(grid.size());
    uniform.t = grid / c;
    for (Eigen::Index i = 0; i < grid.size(); ++i) {
      const Demand demand = Recompute(robot, spline, uniform, grid(i) / c);
      for (int j = 0; j < 7; ++j) {
        if (std::abs(demand.torque(j)) > options.effort_fraction * limits.effort(j)) return false;
        if (std::abs(demand.qd(j)) > limits.velocity(j)) return false;
      }
    }
    return true;
  };
  double lo = 1e-3, hi = 1.0;
  ASSERT_TRUE(feasible(lo));
  ASSERT_FALSE(feasible(hi));
  for (int k = 0; k < 40; ++k) (feasible(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
  EXPECT_LE(path.duration(), 0.3 / lo * (1.0 + 1e-6));
  RecordProperty("uniform_duration_s", std::to_string(0.3 / lo));
  RecordProperty("retimed_duration_s", std::to_string(path.duration()));
}

TEST(RetimeArmPath, MoveItAccelerationLimitsHold) {
  const Robot robot = PlacedRobot();
  const JointSpline spline = SplineOf(robot, Motion(0.8));
  DynamicsScratch scratch(*robot.model);
  scratch.CopyPositions(*robot.data);
  ArmRetimingOptions options;
  options.acceleration = AccelerationLimits::kPr2MoveIt;
  options.intervals_per_segment = 4;
  const RetimedPath path = RetimeArmPath(scratch, Arm::kLeft, spline, options);
  const ArmLimits limits = ReadArmLimits(*robot.model, Arm::kLeft, options.acceleration);
  EXPECT_DOUBLE_EQ(limits.acceleration(0), 1.5);
  EXPECT_DOUBLE_EQ(limits.velocity(0), 1.5);
  // At the grid points (where the rows are imposed) every joint's acceleration is in bounds.
  Eigen::VectorXd q(7), dq(7), ddq(7);
  for (Eigen::Index i = 1; i + 1 < path.s.size(); ++i) {
    spline.Evaluate(path.s(i), q, dq, ddq);
    for (int j = 0; j < 7; ++j) {
      EXPECT_LE(std::abs(dq(j) * path.u(i) + ddq(j) * path.x(i)), limits.acceleration(j) + 1e-6)
          << "grid point " << i << " joint " << j;
    }
  }
}

TEST(RetimeArmPath, ReadsTheUrdfVelocityLimitsFromTheModel) {
  const Robot robot = PlacedRobot();
  const ArmLimits limits = ReadArmLimits(*robot.model, Arm::kLeft, AccelerationLimits::kNone);
  // models/pr2/pr2.urdf: l_shoulder_pan_joint velocity 2.088, effort 30; l_wrist_flex 3.078, 10.
  EXPECT_DOUBLE_EQ(limits.velocity(0), 2.088);
  EXPECT_DOUBLE_EQ(limits.velocity(5), 3.078);
  EXPECT_DOUBLE_EQ(limits.effort(0), 30.0);
  EXPECT_DOUBLE_EQ(limits.effort(5), 10.0);
  EXPECT_TRUE(std::isinf(limits.acceleration(3)));
}

TEST(RetimeArmPath, RejectsBadOptionsByName) {
  ArmRetimingOptions options;
  options.effort_fraction = 1.5;
  EXPECT_THROW(
      {
        try {
          options.Validate();
        } catch (const base::InputError& e) {
          EXPECT_THAT(e.what(), HasSubstr("effort_fraction"));
          throw;
        }
      },
      base::InputError);
  options = ArmRetimingOptions();
  options.intervals_per_segment = 0;
  EXPECT_THROW(options.Validate(), base::InputError);
  EXPECT_THROW(base::ValueOf(kTimingNames, "fast", "execution"), base::InputError);
  EXPECT_EQ(base::ValueOf(kTimingNames, "as_planned", "execution"), Timing::kAsPlanned);
  EXPECT_EQ(base::NameOf(kTimingNames, Timing::kRetimed), "retimed");
  EXPECT_EQ(base::ValueOf(kAccelerationLimitsNames, "pr2_moveit", "acceleration_limits"),
            AccelerationLimits::kPr2MoveIt);
}

TEST(RetimeArmPath, IsBitIdenticalOnRerun) {
  const Robot robot = PlacedRobot();
  const JointSpline spline = SplineOf(robot, FastPlan());
  DynamicsScratch a(*robot.model), b(*robot.model);
  a.CopyPositions(*robot.data);
  b.CopyPositions(*robot.data);
  const RetimedPath first = RetimeArmPath(a, Arm::kLeft, spline, ArmRetimingOptions());
  const RetimedPath second = RetimeArmPath(b, Arm::kLeft, spline, ArmRetimingOptions());
  EXPECT_TRUE(first.x == second.x);
  EXPECT_TRUE(first.t == second.t);
}

// End to end: the 0.3 s motion saturates the motors as planned (the negative control) and
// runs with no torque-limited step retimed, tracking within 3 mm along the same path.
TEST(ExecuteRetimed, AFastPlanRunsWithinTheMotorsRetimedAndSaturatesAsPlanned) {
  Robot planned_robot = PlacedRobot();
  Robot retimed_robot = PlacedRobot();
  const PoseTrajectory trajectory = Motion(0.3);
  ExecutionOptions as_planned;
  as_planned.timing = Timing::kAsPlanned;
  const ExecutionResult planned =
      ExecuteTrajectory(*planned_robot.model, *planned_robot.data, trajectory, as_planned);
  EXPECT_GT(planned.saturated_steps, 0);
  EXPECT_GT(planned.peak_effort_ratio, 1.0);
  EXPECT_DOUBLE_EQ(planned.executed_duration_s, planned.planned_duration_s);

  const ExecutionResult retimed = ExecuteTrajectory(*retimed_robot.model, *retimed_robot.data,
                                                    trajectory, ExecutionOptions());
  EXPECT_TRUE(retimed.completed);
  EXPECT_EQ(retimed.saturated_steps, 0);
  EXPECT_LT(retimed.peak_effort_ratio, 1.0);
  EXPECT_GT(retimed.executed_duration_s, 2.0 * retimed.planned_duration_s);
  EXPECT_LT(retimed.max_tracking_error_m, 0.003);
  // The executed samples keep the plan's period (5 ms) in executed time, so there are more.
  EXPECT_GT(retimed.executed.rows(), trajectory.poses.rows());
  EXPECT_EQ(retimed.path_time_s.size(), retimed.executed.rows());
  for (Eigen::Index k = 1; k < retimed.path_time_s.size(); ++k) {
    EXPECT_GE(retimed.path_time_s(k), retimed.path_time_s(k - 1));
  }
  // Geometry kept: the last executed pose is the plan's last within the tracking bound.
  EXPECT_LT((retimed.executed.bottomRows(1).leftCols(3) - trajectory.poses.bottomRows(1).leftCols(3))
                .norm(),
            0.003);
  RecordProperty("planned_peak_effort", std::to_string(planned.peak_effort_ratio));
  RecordProperty("retimed_peak_effort", std::to_string(retimed.peak_effort_ratio));
  RecordProperty("retimed_duration_s", std::to_string(retimed.executed_duration_s));
}

TEST(ExecuteRetimed, APlanWithinTheLimitsRunsAsItDoesAsPlanned) {
  Robot a = PlacedRobot();
  Robot b = PlacedRobot();
  ExecutionOptions as_planned;
  as_planned.timing = Timing::kAsPlanned;
  const ExecutionResult planned = ExecuteTrajectory(*a.model, *a.data, Motion(3.0), as_planned);
  const ExecutionResult retimed =
      ExecuteTrajectory(*b.model, *b.data, Motion(3.0), ExecutionOptions());
  ASSERT_EQ(planned.executed.rows(), retimed.executed.rows());
  // s-dot = 1 to 1e-9 gives setpoints within rounding: the runs agree to a micrometre.
  EXPECT_LT((planned.executed - retimed.executed).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_NEAR(retimed.executed_duration_s, 3.0, 1e-9);
}

TEST(ExecuteRetimed, ThePositionServoFollowsTheSameTiming) {
  // The servo as planned lags the 0.3 s plan; retimed it runs the slower s(t) and lags less.
  Robot planned_robot = PlacedRobot();
  Robot retimed_robot = PlacedRobot();
  const PoseTrajectory trajectory = Motion(0.3);
  ExecutionOptions servo;
  servo.control.mode = ArmControl::kPositionServo;
  ExecutionOptions as_planned = servo;
  as_planned.timing = Timing::kAsPlanned;
  const ExecutionResult planned =
      ExecuteTrajectory(*planned_robot.model, *planned_robot.data, trajectory, as_planned);
  const ExecutionResult retimed =
      ExecuteTrajectory(*retimed_robot.model, *retimed_robot.data, trajectory, servo);
  EXPECT_TRUE(retimed.completed);
  EXPECT_GT(retimed.executed_duration_s, 2.0 * retimed.planned_duration_s);
  EXPECT_LT(retimed.max_tracking_error_m, planned.max_tracking_error_m);
  RecordProperty("servo_planned_tracking_m", std::to_string(planned.max_tracking_error_m));
  RecordProperty("servo_retimed_tracking_m", std::to_string(retimed.max_tracking_error_m));
}

}  // namespace
}  // namespace ltldmp::sim
