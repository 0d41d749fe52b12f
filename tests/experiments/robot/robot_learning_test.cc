#include "experiments/robot/robot_learning.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "base/input_error.h"
#include "learn/ltl/compile.h"
#include "learn/ltl/evaluate.h"

namespace ltldmp::experiments::robot {
namespace {

using ::testing::HasSubstr;

Eigen::MatrixXd StraightPour(int samples, double tip_start) {
  // Moves 20 cm above the container's bottom from (0.5, 0.4) to above the container at
  // (0.5, -0.3) during the first 60% of the time, then holds; the roll goes from 0 to 0.75 pi
  // over the last 40% of the time, starting at `tip_start`.
  Eigen::MatrixXd poses(samples, 6);
  for (int t = 0; t < samples; ++t) {
    const double u = static_cast<double>(t) / (samples - 1);
    const double tip = std::clamp((u - tip_start) / 0.4, 0.0, 1.0);
    poses.row(t) << 0.5, 0.4 - 0.7 * std::min(u / 0.6, 1.0), 0.2, 0.75 * M_PI * tip, 0, -M_PI / 2;
  }
  return poses;
}

TEST(RobotLayout, SlicesStartGoalAndTheTasksObjects) {
  const learn::train::InputLayout pour = RobotLayout(RobotTask::kPour);
  EXPECT_EQ(pour.size(), 15);
  EXPECT_EQ(pour.dims(), 6);
  EXPECT_EQ(pour.goal().offset, 6);
  const learn::train::InputLayout reach = RobotLayout(RobotTask::kReach);
  EXPECT_EQ(reach.size(), 21);
  EXPECT_EQ(reach.slices().back().name, "red");
}

TEST(ToLearned, ScalesTheAnglesByPiAndBack) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> uniform(-3, 3);
  Eigen::MatrixXd poses(20, 6);
  for (Eigen::Index i = 0; i < poses.size(); ++i) poses.data()[i] = uniform(rng);
  const Eigen::MatrixXd learned = ToLearned(poses);
  EXPECT_EQ(learned.leftCols(3), poses.leftCols(3));
  EXPECT_NEAR(learned(3, 4), poses(3, 4) / M_PI, 1e-15);
  EXPECT_LT((FromLearned(learned) - poses).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_THAT([] { ToLearned(Eigen::MatrixXd(3, 2)); },
              ::testing::ThrowsMessage<base::InputError>(HasSubstr("T x 6")));
}

TEST(RobotInputs, TakesStartAndGoalFromTheDemonstrationAndObjectsByName) {
  const Eigen::MatrixXd demo = ToLearned(StraightPour(50, 0.2));
  const Eigen::VectorXd inputs =
      RobotInputs(RobotTask::kPour, demo, {{"container", Eigen::Vector3d(0.5, -0.3, 0.0)}});
  EXPECT_EQ(inputs.head(6), demo.row(0).transpose());
  EXPECT_EQ(inputs.segment(6, 6), demo.row(49).transpose());
  EXPECT_EQ(inputs.tail(3), Eigen::Vector3d(0.5, -0.3, 0.0));
  EXPECT_THAT(
      [&] {
        RobotInputs(RobotTask::kReach, demo, {{"bowl", Eigen::Vector3d::Zero()}});
      },
      ::testing::ThrowsMessage<base::InputError>(HasSubstr("'green'")));
}

// The pour spec judges when the cup tips: early tipping violates it, tipping over the
// container satisfies it.
TEST(DefaultSpec, PourIsViolatedByEarlyTippingAndMetByLateTipping) {
  auto formula = learn::ltl::CompiledFormula::Compile(
      DefaultSpec(RobotTask::kPour), RobotLayout(RobotTask::kPour).MakeSignature());
  learn::ltl::Evaluator evaluator(formula);
  for (const auto& [tip_start, satisfied] :
       std::vector<std::pair<double, bool>>{{0.2, false}, {0.6, true}}) {
    SCOPED_TRACE(tip_start);
    const Eigen::MatrixXd demo = ToLearned(StraightPour(100, tip_start));
    const Eigen::VectorXd inputs =
        RobotInputs(RobotTask::kPour, demo, {{"container", Eigen::Vector3d(0.5, -0.3, 0.0)}});
    learn::ltl::Trace trace;
    RobotLayout(RobotTask::kPour).Bind(demo, inputs, &trace);
    const learn::ltl::Evaluation evaluation = evaluator.Evaluate(trace, {}, 0);
    EXPECT_EQ(evaluation.satisfied, satisfied);
    EXPECT_EQ(evaluation.exact_loss == 0.0, satisfied);
  }
}

TEST(DefaultSpec, ReachNeedsClearanceAndAVisit) {
  auto formula = learn::ltl::CompiledFormula::Compile(
      DefaultSpec(RobotTask::kReach), RobotLayout(RobotTask::kReach).MakeSignature());
  learn::ltl::Evaluator evaluator(formula);
  // A straight line from (0.4, 0.3, 0.1) to the red cube at (0.9, -0.3, 0.05) passes the bowl at
  // its middle and never comes near the green cube.
  Eigen::MatrixXd line(60, 6);
  for (int t = 0; t < 60; ++t) {
    const double u = t / 59.0;
    line.row(t) << 0.4 + 0.5 * u, 0.3 - 0.6 * u, 0.1 - 0.05 * u, 0, 0, 0;
  }
  const Eigen::Vector3d bowl = 0.5 * (line.row(0) + line.row(59)).head(3).transpose();
  const Eigen::VectorXd inputs = RobotInputs(
      RobotTask::kReach, line,
      {{"bowl", bowl}, {"green", Eigen::Vector3d(0.6, 0.4, 0.05)}, {"red", Eigen::Vector3d(0.9, -0.3, 0.05)}});
  learn::ltl::Trace trace;
  RobotLayout(RobotTask::kReach).Bind(line, inputs, &trace);
  EXPECT_FALSE(evaluator.Evaluate(trace, {}, 0).satisfied);
}

}  // namespace
}  // namespace ltldmp::experiments::robot
