#include "sim/robot/arm_controller.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "base/input_error.h"
#include "sim/mujoco_model.h"
#include "sim/robot/arm_ik.h"
#include "sim/robot/dynamics_scratch.h"
#include "sim/robot/execute.h"

namespace ltldmp::sim {
namespace {

using ::testing::HasSubstr;

constexpr int kTrials = 20;

// The bare robot; contacts off so that no random arm pose touching the floor adds a force
// the inverse dynamics does not know of.
struct Robot {
  MjModelPtr model = LoadMjcfString(StandalonePr2Mjcf(RobotMjcfOptions()), "pr2");
  MjDataPtr data = MakeData(*model);
  Robot() { model->opt.disableflags |= mjDSBL_CONTACT; }
};

// A random arm state within the joint limits, velocities up to 1 rad/s, accelerations up to
// 5 rad/s^2.
struct ArmState {
  Eigen::VectorXd q, qd, qdd;
};
ArmState RandomState(const mjModel& model, Arm arm, std::mt19937_64& rng) {
  const ArmIk ik(model, arm);
  std::uniform_real_distribution<double> u(0.0, 1.0), v(-1.0, 1.0);
  ArmState s{Eigen::VectorXd(7), Eigen::VectorXd(7), Eigen::VectorXd(7)};
  for (int i = 0; i < 7; ++i) {
    const double lo = ik.limited(i) ? ik.lower(i) : -3.0;
    const double hi = ik.limited(i) ? ik.upper(i) : 3.0;
    s.q(i) = lo + (hi - lo) * (0.05 + 0.9 * u(rng));
    s.qd(i) = v(rng);
    s.qdd(i) = 5.0 * v(rng);
  }
  return s;
}

// mj_forward's qacc of the arm's dofs from a fresh data at the state s with only `force`
// (7 values, N m) applied to the arm's dofs (ctrl 0, no feedback).
Eigen::VectorXd ForwardAcceleration(Robot& robot, Arm arm, const ArmState& s,
                                    const Eigen::VectorXd& force) {
  const ArmIk ik(*robot.model, arm);
  mj_resetData(robot.model.get(), robot.data.get());
  for (int i = 0; i < 7; ++i) {
    robot.data->qpos[ik.qpos_index(i)] = s.q(i);
    robot.data->qvel[ik.dof_index(i)] = s.qd(i);
    robot.data->qfrc_applied[ik.dof_index(i)] = force(i);
  }
  mj_forward(robot.model.get(), robot.data.get());
  Eigen::VectorXd qacc(7);
  for (int i = 0; i < 7; ++i) qacc(i) = robot.data->qacc[ik.dof_index(i)];
  return qacc;
}

void SetState(const mjModel& model, mjData& data, Arm arm, const ArmState& s) {
  const ArmIk ik(model, arm);
  for (int i = 0; i < 7; ++i) {
    data.qpos[ik.qpos_index(i)] = s.q(i);
    data.qvel[ik.dof_index(i)] = s.qd(i);
  }
}

TEST(ArmFeedforward, InverseDynamicsReproducesThePlannedAccelerationUnderMjForward) {
  Robot robot;
  DynamicsScratch scratch(*robot.model);
  std::mt19937_64 rng(7);
  for (Arm arm : {Arm::kLeft, Arm::kRight}) {
    ArmFeedforward feedforward(scratch, arm);
    for (int trial = 0; trial < kTrials; ++trial) {
      const ArmState s = RandomState(*robot.model, arm, rng);
      const Eigen::VectorXd qacc =
          ForwardAcceleration(robot, arm, s, feedforward.InverseDynamics(s.q, s.qd, s.qdd));
      for (int i = 0; i < 7; ++i) {
        EXPECT_NEAR(qacc(i), s.qdd(i), 1e-8) << "trial " << trial << " joint " << i;
      }
    }
  }
}

TEST(ArmFeedforward, InverseDynamicsAgreesWithFiniteDifferencesOfMjForward) {
  // d qacc / d force of mj_forward is M^-1: its finite differences, inverted, must be the
  // change of the inverse-dynamics torque per unit of planned acceleration.
  Robot robot;
  DynamicsScratch scratch(*robot.model);
  ArmFeedforward feedforward(scratch, Arm::kLeft);
  std::mt19937_64 rng(8);
  constexpr double kEps = 1e-3;  // N m; qacc is linear in the force, so only rounding matters
  for (int trial = 0; trial < 5; ++trial) {
    const ArmState s = RandomState(*robot.model, Arm::kLeft, rng);
    Eigen::MatrixXd minv(7, 7);
    for (int j = 0; j < 7; ++j) {
      const Eigen::VectorXd push = kEps * Eigen::VectorXd::Unit(7, j);
      minv.col(j) = (ForwardAcceleration(robot, Arm::kLeft, s, push) -
                     ForwardAcceleration(robot, Arm::kLeft, s, -push)) /
                    (2 * kEps);
    }
    const Eigen::MatrixXd mass = minv.inverse();
    const Eigen::VectorXd base = feedforward.InverseDynamics(s.q, s.qd, s.qdd);
    for (int j = 0; j < 7; ++j) {
      Eigen::VectorXd qdd = s.qdd;
      qdd(j) += 1.0;
      const Eigen::VectorXd column = feedforward.InverseDynamics(s.q, s.qd, qdd) - base;
      EXPECT_LT((column - mass.col(j)).cwiseAbs().maxCoeff(), 1e-6 * (1 + mass.norm()))
          << "trial " << trial << " column " << j;
    }
  }
}

TEST(ArmFeedforward, MotorTorquesAreInverseDynamicsLessBiasPlusImplicitDamping) {
  Robot robot;
  DynamicsScratch scratch(*robot.model);
  DynamicsScratch reference_scratch(*robot.model);
  std::mt19937_64 rng(10);
  for (Arm arm : {Arm::kLeft, Arm::kRight}) {
    ArmFeedforward feedforward(scratch, arm);
    ArmFeedforward reference(reference_scratch, arm);
    const ArmIk ik(*robot.model, arm);
    for (int trial = 0; trial < kTrials; ++trial) {
      const ArmState s = RandomState(*robot.model, arm, rng);
      // Bias (gravity + Coriolis) at the state: mj_forward's qfrc_bias on a fresh data.
      ForwardAcceleration(robot, arm, s, Eigen::VectorXd::Zero(7));
      Eigen::VectorXd expected = reference.InverseDynamics(s.q, s.qd, s.qdd);
      for (int i = 0; i < 7; ++i) {
        const int dof = ik.dof_index(i);
        expected(i) += robot.model->opt.timestep * robot.model->dof_damping[dof] * s.qdd(i) -
                       robot.data->qfrc_bias[dof];
      }
      Eigen::VectorXd torque;
      feedforward.MotorTorques(s.q, s.qd, s.qdd, torque);
      EXPECT_LT((torque - expected).cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial;
    }
  }
}

TEST(ArmController, OneEulerStepOnThePlanLandsOnThePlannedVelocity) {
  // On the plan the PID adds nothing, so feed-forward alone must realise qdd through MuJoCo's
  // Euler step, whose joint damping is implicit.
  Robot robot;
  DynamicsScratch scratch(*robot.model);
  ArmFeedforward feedforward(scratch, Arm::kLeft);
  const ArmController controller(*robot.model, Arm::kLeft);
  const ArmController other(*robot.model, Arm::kRight);
  const ArmIk ik(*robot.model, Arm::kLeft);
  const double h = robot.model->opt.timestep;
  std::mt19937_64 rng(9);
  for (int trial = 0; trial < kTrials; ++trial) {
    ArmState s = RandomState(*robot.model, Arm::kLeft, rng);
    s.qdd *= 0.2;  // stay well inside the effort limits
    mj_resetData(robot.model.get(), robot.data.get());
    SetState(*robot.model, *robot.data, Arm::kLeft, s);
    other.Reset(*robot.data, other.HoldTarget(*robot.data));
    controller.Reset(*robot.data, s.q);
    mj_step1(robot.model.get(), robot.data.get());
    Eigen::VectorXd torque;
    feedforward.MotorTorques(s.q, s.qd, s.qdd, torque);
    const ControlStep applied = controller.Apply(s.q, s.qd, torque, *robot.data);
    ASSERT_EQ(applied.saturated_joint, -1) << "trial " << trial;
    other.Hold(*robot.data);
    mj_step2(robot.model.get(), robot.data.get());
    for (int i = 0; i < 7; ++i) {
      EXPECT_NEAR(robot.data->qvel[ik.dof_index(i)], s.qd(i) + h * s.qdd(i), 1e-9)
          << "trial " << trial << " joint " << i;
    }
  }
}

TEST(ArmController, HoldKeepsTheArmWhereItWasAgainstGravity) {
  Robot robot;
  ExecutionOptions options;
  ASSERT_EQ(MoveArmTo(*robot.model, *robot.data,
                      BaseLinkToTorso(RealLeftGripperStartInBaseLink(), 0.15), options),
            std::nullopt);
  const ArmController left(*robot.model, Arm::kLeft);
  const ArmController right(*robot.model, Arm::kRight);
  const ArmIk ik(*robot.model, Arm::kLeft);
  const Eigen::VectorXd target = left.HoldTarget(*robot.data);
  for (int s = 0; s < 1000; ++s) {
    mj_step1(robot.model.get(), robot.data.get());
    left.Hold(*robot.data);
    right.Hold(*robot.data);
    mj_step2(robot.model.get(), robot.data.get());
  }
  EXPECT_LT((ik.ArmQpos(*robot.data) - target).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(DescribeWarnings(*robot.data), "");
}

TEST(ArmController, ClampsToTheEffortLimitAndSaysWhichJoint) {
  Robot robot;
  const ArmController controller(*robot.model, Arm::kLeft);
  const ArmIk ik(*robot.model, Arm::kLeft);
  EXPECT_EQ(controller.effort_limit(0), 30.0);  // URDF: shoulder_pan effort 30
  EXPECT_EQ(controller.effort_limit(5), 10.0);  // wrist_flex effort 10
  mj_step1(robot.model.get(), robot.data.get());
  Eigen::VectorXd feedforward = Eigen::VectorXd::Zero(7);
  feedforward(5) = -25.0;
  feedforward(1) = 31.0;
  const Eigen::VectorXd q = ik.ArmQpos(*robot.data);
  const ControlStep step = controller.Apply(q, Eigen::VectorXd::Zero(7), feedforward, *robot.data);
  EXPECT_EQ(step.saturated_joint, 5);  // 2.5x its limit, worse than 31 / 30
  EXPECT_EQ(step.demanded, -25.0);
  EXPECT_EQ(step.limit, 10.0);
  EXPECT_EQ(step.torque(5), -10.0);
  EXPECT_EQ(step.torque(1), 30.0);
  EXPECT_EQ(robot.data->ctrl[ik.actuator_index(5)], -10.0);
}

TEST(ArmController, RejectsModelsWithoutTorqueMotors) {
  const std::string position_servos = R"(<mujoco><worldbody><body>
      <joint name="l_shoulder_pan_joint" type="hinge"/><geom size="0.1"/>
      <body><joint name="l_shoulder_lift_joint" type="hinge"/><geom size="0.1"/></body>
      </body></worldbody></mujoco>)";
  const MjModelPtr model = LoadMjcfString(position_servos, "bare");
  EXPECT_THAT([&] { ArmController(*model, Arm::kLeft); },
              ::testing::ThrowsMessage<base::InputError>(HasSubstr(
                  "ArmController: the model has no motor on joint 'l_shoulder_pan_joint'")));
  EXPECT_THAT([&] { ArmController(*model, Arm::kRight); },
              ::testing::ThrowsMessage<base::InputError>(
                  HasSubstr("ArmController: the model has no hinge joint 'r_shoulder_pan_joint'")));
  ArmControllerOptions options;
  options.gains[3].d = -1.0;
  EXPECT_THAT([&] { options.Validate(); },
              ::testing::ThrowsMessage<base::InputError>(
                  HasSubstr("ArmControllerOptions.gains[3].d: expected a value >= 0, got -1")));
  options = ArmControllerOptions();
  options.servo_kp = 0.0;
  EXPECT_THAT([&] { options.Validate(); },
              ::testing::ThrowsMessage<base::InputError>(
                  HasSubstr("ArmControllerOptions.servo_kp: expected a value > 0, got 0")));
}

}  // namespace
}  // namespace ltldmp::sim
