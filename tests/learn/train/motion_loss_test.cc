// Tests of learn/train/motion_loss: with a real DMP, the 2-D scene layout and the four
// tasks' specifications, the terms equal independent computations (Imitation, the
// evaluator on the bound trace) and d total / d weights and d total / d inputs equal central
// finite differences, with and without a demonstration, for several imitation and
// constraint weights, both imitation kinds and both DMP forms; without a specification only
// the imitation term is left; bad sizes give messages.

#include "learn/train/motion_loss.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "learn/demos/tasks.h"
#include "learn/dmp/dmp.h"
#include "learn/ltl/compile.h"
#include "learn/ltl/evaluate.h"
#include "tests/learn/train/test_support.h"
#include "tests/support/error_message.h"

namespace ltldmp::learn::train {
namespace {

using demos::Task;
using ::ltldmp::test::ExpectContainsAll;
using ::ltldmp::test::ThrowMessage;

constexpr double kStep = 1e-6;           // central differences
constexpr double kRelativeTolerance = 1e-5;  // of the largest gradient entry

ltl::LossOptions SmoothOptions() {
  ltl::LossOptions options;
  options.gamma = 0.05;
  return options;
}

// A scene, its demonstration and weights near the demonstration's least-squares fit (so that
// the rollout violates the task's specification, as the demonstration does, and the
// constraint's gradient is not zero).
struct Scenario {
  Eigen::VectorXd inputs;
  Eigen::MatrixXd demonstration;
  Eigen::MatrixXd weights;
};

Scenario MakeScenario(Task task, const dmp::Dmp& dmp, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const demos::Demonstration demo = demos::GenerateDemonstration(task, dmp.samples(), rng);
  Scenario scenario;
  scenario.inputs = demo.scene.Inputs();
  scenario.demonstration = demo.trajectory;
  scenario.weights = dmp.FitLeastSquares(demo.trajectory);
  const double scale = std::sqrt(scenario.weights.squaredNorm() / scenario.weights.size());
  std::uniform_real_distribution<double> noise(-0.2 * scale, 0.2 * scale);
  for (Eigen::Index i = 0; i < scenario.weights.size(); ++i) scenario.weights.data()[i] += noise(rng);
  return scenario;
}

std::shared_ptr<const ltl::CompiledFormula> Compile(const std::string& text,
                                                    const InputLayout& layout) {
  return ltl::CompiledFormula::Compile(text, layout.MakeSignature());
}

// Largest |analytic - numeric| relative to the largest |analytic|.
double RelativeError(const Eigen::MatrixXd& analytic, const Eigen::MatrixXd& numeric) {
  const double scale = analytic.cwiseAbs().maxCoeff();
  return (analytic - numeric).cwiseAbs().maxCoeff() / (scale > 0 ? scale : 1.0);
}

struct Weighting {
  double imitation;
  double constraint;
};

class MotionLossFixture : public ::testing::Test {
 protected:
  const InputLayout layout_ = test_support::TwoDLayout();
};

// Checks one configuration: the terms and both gradients (against central differences).
// Returns the largest relative gradient error seen.
double CheckConfiguration(MotionLoss* loss, const Scenario& scenario, bool with_demonstration,
                          Weighting weighting, const std::string& label) {
  SCOPED_TRACE(label);
  const Eigen::MatrixXd* demonstration = with_demonstration ? &scenario.demonstration : nullptr;
  auto total = [&](const Eigen::VectorXd& inputs, const Eigen::MatrixXd& weights) {
    return loss->Evaluate(inputs, weights, demonstration, weighting.imitation,
                          weighting.constraint, nullptr, nullptr)
        .total;
  };
  // Stale values in the outputs must be overwritten.
  Eigen::MatrixXd d_weights = Eigen::MatrixXd::Constant(3, 3, 7.0);
  Eigen::VectorXd d_inputs = Eigen::VectorXd::Constant(4, 7.0);
  const MotionLossTerms terms =
      loss->Evaluate(scenario.inputs, scenario.weights, demonstration, weighting.imitation,
                     weighting.constraint, &d_weights, &d_inputs);

  // The terms.
  const Eigen::MatrixXd rollout = loss->Rollout(scenario.inputs, scenario.weights);
  const double imitation =
      with_demonstration ? Imitation<double>(rollout, scenario.demonstration, loss->imitation())
                         : 0.0;
  EXPECT_NEAR(terms.imitation, imitation, 1e-13 * (1 + imitation));
  if (loss->has_spec() && weighting.constraint != 0) {
    const double constraint = loss->Check(scenario.inputs, rollout).loss;
    EXPECT_NEAR(terms.constraint, constraint, 1e-13 * (1 + constraint));
    EXPECT_GT(terms.constraint, 0) << "the scenario should violate the specification";
  }
  EXPECT_NEAR(terms.total, weighting.imitation * terms.imitation + weighting.constraint * terms.constraint,
              1e-13 * (1 + std::abs(terms.total)));
  EXPECT_NEAR(total(scenario.inputs, scenario.weights), terms.total,
              1e-13 * (1 + std::abs(terms.total)));

  // d total / d weights.
  EXPECT_EQ(d_weights.rows(), scenario.weights.rows());
  EXPECT_EQ(d_weights.cols(), scenario.weights.cols());
  Eigen::MatrixXd numeric_weights(scenario.weights.rows(), scenario.weights.cols());
  for (Eigen::Index k = 0; k < scenario.weights.size(); ++k) {
    Eigen::MatrixXd plus = scenario.weights, minus = scenario.weights;
    plus.data()[k] += kStep;
    minus.data()[k] -= kStep;
    numeric_weights.data()[k] =
        (total(scenario.inputs, plus) - total(scenario.inputs, minus)) / (2 * kStep);
  }
  // d total / d inputs.
  EXPECT_EQ(d_inputs.size(), scenario.inputs.size());
  Eigen::VectorXd numeric_inputs(scenario.inputs.size());
  for (Eigen::Index k = 0; k < scenario.inputs.size(); ++k) {
    Eigen::VectorXd plus = scenario.inputs, minus = scenario.inputs;
    plus(k) += kStep;
    minus(k) -= kStep;
    numeric_inputs(k) =
        (total(plus, scenario.weights) - total(minus, scenario.weights)) / (2 * kStep);
  }
  double worst = 0;
  if (d_weights.size() == numeric_weights.size() && d_inputs.size() == numeric_inputs.size()) {
    const double weights_error = RelativeError(d_weights, numeric_weights);
    const double inputs_error = RelativeError(d_inputs, numeric_inputs);
    EXPECT_LE(weights_error, kRelativeTolerance) << "analytic\n"
                                                 << d_weights.transpose() << "\nnumeric\n"
                                                 << numeric_weights.transpose();
    EXPECT_LE(inputs_error, kRelativeTolerance) << "analytic " << d_inputs.transpose()
                                                << "\nnumeric  " << numeric_inputs.transpose();
    // Not a vacuous comparison: the gradients are there when their terms are.
    if (weighting.constraint != 0 || (with_demonstration && weighting.imitation != 0)) {
      EXPECT_GT(d_weights.cwiseAbs().maxCoeff(), 1e-8);
      EXPECT_GT(d_inputs.cwiseAbs().maxCoeff(), 1e-8);
    }
    worst = std::max(weights_error, inputs_error);
  }
  return worst;
}

TEST_F(MotionLossFixture, GradientsMatchCentralDifferencesForEveryTask) {
  const dmp::Dmp dmp;
  const std::vector<Weighting> weightings = {{1, 1}, {1, 0}, {0, 1}, {0.3, 2.5}};
  double worst = 0;
  std::uint64_t seed = 100;
  for (Task task : demos::kAllTasks) {
    for (ImitationLoss kind : {ImitationLoss::kSquared, ImitationLoss::kMeanDistance}) {
      MotionLoss loss(dmp, layout_, Compile(test_support::Spec(task), layout_), SmoothOptions(),
                      kind);
      ASSERT_TRUE(loss.has_spec());
      const Scenario scenario = MakeScenario(task, dmp, seed++);
      for (bool with_demonstration : {true, false}) {
        for (const Weighting& weighting : weightings) {
          std::ostringstream label;
          label << demos::TaskName(task)
                << (kind == ImitationLoss::kSquared ? " squared" : " mean distance")
                << (with_demonstration ? " with" : " without") << " demonstration, weights "
                << weighting.imitation << ", " << weighting.constraint;
          worst = std::max(worst, CheckConfiguration(&loss, scenario, with_demonstration,
                                                     weighting, label.str()));
        }
      }
    }
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
  std::printf("worst relative gradient error: %.3g\n", worst);
}

TEST_F(MotionLossFixture, GradientsMatchCentralDifferencesForIjspeertsForm) {
  // (g - y0) scales the forcing term: the input gradient flows through it too.
  dmp::DmpOptions options;
  options.form = dmp::DmpForm::kIjspeert;
  const dmp::Dmp dmp(options);
  for (Task task : {Task::kAvoid, Task::kSlow}) {
    MotionLoss loss(dmp, layout_, Compile(test_support::Spec(task), layout_), SmoothOptions(),
                    ImitationLoss::kSquared);
    const Scenario scenario = MakeScenario(task, dmp, 7);
    CheckConfiguration(&loss, scenario, true, {1, 1},
                       std::string("Ijspeert ") + std::string(demos::TaskName(task)));
  }
}

TEST_F(MotionLossFixture, GradientsMatchCentralDifferencesForTheAuthorsSpecifications) {
  const dmp::Dmp dmp;
  for (Task task : {Task::kAvoid, Task::kSlow}) {
    MotionLoss loss(dmp, layout_,
                    Compile(std::string(demos::SpecText(task, demos::SpecVariant::kAuthors)),
                            layout_),
                    SmoothOptions(), ImitationLoss::kMeanDistance);
    CheckConfiguration(&loss, MakeScenario(task, dmp, 21), true, {1, 5},
                       std::string("authors' ") + std::string(demos::TaskName(task)));
  }
}

TEST_F(MotionLossFixture, AvoidDependsOnlyOnStartGoalAndO2) {
  const dmp::Dmp dmp;
  MotionLoss loss(dmp, layout_, Compile(test_support::Spec(Task::kAvoid), layout_),
                  SmoothOptions(), ImitationLoss::kSquared);
  const Scenario scenario = MakeScenario(Task::kAvoid, dmp, 3);
  Eigen::VectorXd d_inputs;
  loss.Evaluate(scenario.inputs, scenario.weights, nullptr, 0.0, 1.0, nullptr, &d_inputs);
  ASSERT_EQ(d_inputs.size(), 10);
  // o1 (4, 5) and o3 (8, 9) are not in the formula and do not move the rollout.
  EXPECT_EQ(d_inputs(4), 0.0);
  EXPECT_EQ(d_inputs(5), 0.0);
  EXPECT_EQ(d_inputs(8), 0.0);
  EXPECT_EQ(d_inputs(9), 0.0);
  EXPECT_NE(d_inputs.segment(6, 2).norm(), 0.0);  // o2
  EXPECT_NE(d_inputs.segment(2, 2).norm(), 0.0);  // goal, through the rollout
}

TEST_F(MotionLossFixture, RolloutRunsFromTheInputsStartToTheirGoal) {
  const dmp::Dmp dmp;
  MotionLoss loss(dmp, layout_, nullptr, SmoothOptions(), ImitationLoss::kSquared);
  const Scenario scenario = MakeScenario(Task::kPatrol, dmp, 4);
  const Eigen::MatrixXd rollout = loss.Rollout(scenario.inputs, scenario.weights);
  const Eigen::VectorXd start = scenario.inputs.segment(0, 2), goal = scenario.inputs.segment(2, 2);
  EXPECT_EQ(rollout, dmp.Rollout<double>(start, goal, scenario.weights));
  EXPECT_EQ(rollout.rows(), dmp.samples());
  EXPECT_TRUE(rollout.row(0).transpose().isApprox(start, 1e-15));
}

TEST_F(MotionLossFixture, WithoutASpecificationOnlyImitationCounts) {
  const dmp::Dmp dmp;
  MotionLoss loss(dmp, layout_, nullptr, SmoothOptions(), ImitationLoss::kSquared);
  EXPECT_FALSE(loss.has_spec());
  const Scenario scenario = MakeScenario(Task::kAvoid, dmp, 5);
  const MotionLossTerms terms = loss.Evaluate(scenario.inputs, scenario.weights,
                                              &scenario.demonstration, 2.0, 3.0, nullptr, nullptr);
  EXPECT_EQ(terms.constraint, 0.0);
  EXPECT_GT(terms.imitation, 0.0);
  EXPECT_DOUBLE_EQ(terms.total, 2.0 * terms.imitation);
  CheckConfiguration(&loss, scenario, true, {2.0, 3.0}, "no specification");

  // Nothing to lose without a demonstration either: zero loss and zero gradients.
  Eigen::MatrixXd d_weights;
  Eigen::VectorXd d_inputs;
  const MotionLossTerms none =
      loss.Evaluate(scenario.inputs, scenario.weights, nullptr, 1.0, 1.0, &d_weights, &d_inputs);
  EXPECT_EQ(none.total, 0.0);
  EXPECT_EQ(d_weights, Eigen::MatrixXd::Zero(dmp.basis(), 2));
  EXPECT_EQ(d_inputs, Eigen::VectorXd::Zero(10));

  // Check without a specification is a programmer error.
  const Eigen::MatrixXd rollout = loss.Rollout(scenario.inputs, scenario.weights);
  EXPECT_DEATH(loss.Check(scenario.inputs, rollout),
               "internal error at .*motion_loss.cc:[0-9]+: check 'evaluator_ != nullptr'");
}

TEST_F(MotionLossFixture, ConstraintTermIsReportedUnweightedEvenAtWeightZero) {
  // motion_loss.h: `constraint` is the unweighted soft constraint loss, 0 only without a
  // specification; the weight scales its share of `total`, not the reported term.
  const dmp::Dmp dmp;
  MotionLoss loss(dmp, layout_, Compile(test_support::Spec(Task::kAvoid), layout_),
                  SmoothOptions(), ImitationLoss::kSquared);
  const Scenario scenario = MakeScenario(Task::kAvoid, dmp, 6);
  const double expected =
      loss.Check(scenario.inputs, loss.Rollout(scenario.inputs, scenario.weights)).loss;
  ASSERT_GT(expected, 0);
  const MotionLossTerms terms = loss.Evaluate(scenario.inputs, scenario.weights,
                                              &scenario.demonstration, 1.0, 0.0, nullptr, nullptr);
  EXPECT_NEAR(terms.constraint, expected, 1e-13);
  EXPECT_DOUBLE_EQ(terms.total, terms.imitation);
}

TEST_F(MotionLossFixture, CheckReportsTheSoftAndExactLossesAndTheVerdict) {
  const dmp::Dmp dmp;
  MotionLoss loss(dmp, layout_, Compile(test_support::Spec(Task::kAvoid), layout_),
                  SmoothOptions(), ImitationLoss::kSquared);
  const Scenario scenario = MakeScenario(Task::kAvoid, dmp, 8);
  // The demonstration passes within 0.05 of o2: violated, exact loss = 0.1 - min squared
  // distance.
  const ltl::Evaluation evaluation = loss.Check(scenario.inputs, scenario.demonstration);
  EXPECT_FALSE(evaluation.satisfied);
  const Eigen::Vector2d o2 = scenario.inputs.segment(6, 2);
  const double closest = (scenario.demonstration.rowwise() - o2.transpose()).rowwise().squaredNorm().minCoeff();
  EXPECT_NEAR(evaluation.exact_loss, 0.1 - closest, 1e-12);
  EXPECT_GT(evaluation.loss, 0.0);
  // With o2 moved far away the same motion satisfies the formula.
  Eigen::VectorXd far = scenario.inputs;
  far.segment(6, 2) << 5.0, -5.0;
  const ltl::Evaluation away = loss.Check(far, scenario.demonstration);
  EXPECT_TRUE(away.satisfied);
  EXPECT_EQ(away.exact_loss, 0.0);
}

TEST_F(MotionLossFixture, BadSizesGiveMessages) {
  const dmp::Dmp dmp;
  MotionLoss loss(dmp, layout_, Compile(test_support::Spec(Task::kAvoid), layout_),
                  SmoothOptions(), ImitationLoss::kSquared);
  const Scenario scenario = MakeScenario(Task::kAvoid, dmp, 9);
  Eigen::MatrixXd d_weights;
  Eigen::VectorXd d_inputs;

  const Eigen::VectorXd short_inputs = scenario.inputs.head(9);
  ExpectContainsAll(ThrowMessage<base::InputError>([&] {
                      loss.Evaluate(short_inputs, scenario.weights, nullptr, 1, 1, &d_weights,
                                    &d_inputs);
                    }),
                    {"MotionLoss", "expected 10 inputs, got 9"});
  ExpectContainsAll(
      ThrowMessage<base::InputError>([&] { loss.Rollout(short_inputs, scenario.weights); }),
      {"expected 10 inputs, got 9"});

  const Eigen::MatrixXd short_demonstration = scenario.demonstration.topRows(99);
  ExpectContainsAll(ThrowMessage<base::InputError>([&] {
                      loss.Evaluate(scenario.inputs, scenario.weights, &short_demonstration, 1, 1,
                                    &d_weights, &d_inputs);
                    }),
                    {"demonstration is 99 x 2", "rollout 100 x 2"});
  const Eigen::MatrixXd wide_demonstration = Eigen::MatrixXd::Zero(100, 3);
  ExpectContainsAll(ThrowMessage<base::InputError>([&] {
                      loss.Evaluate(scenario.inputs, scenario.weights, &wide_demonstration, 1, 1,
                                    nullptr, nullptr);
                    }),
                    {"demonstration is 100 x 3"});

  const Eigen::MatrixXd few_weights = scenario.weights.topRows(29);
  ExpectContainsAll(ThrowMessage<base::InputError>([&] {
                      loss.Evaluate(scenario.inputs, few_weights, nullptr, 1, 1, &d_weights,
                                    &d_inputs);
                    }),
                    {"expected weights 30 x D", "got weights 29 x 2"});

  ltl::LossOptions bad = SmoothOptions();
  bad.gamma = -1;
  ExpectContainsAll(ThrowMessage<base::InputError>([&] {
                      MotionLoss unused(dmp, layout_, nullptr, bad, ImitationLoss::kSquared);
                    }),
                    {"LossOptions.gamma", "got -1"});

  // A specification compiled against another signature does not fit the bound trace.
  ltl::Signature other;
  other.AddSignal("p", 2);
  other.AddConstant("o2", 2);
  MotionLoss mismatched(dmp, layout_,
                        ltl::CompiledFormula::Compile(test_support::Spec(Task::kAvoid), other),
                        SmoothOptions(), ImitationLoss::kSquared);
  ExpectContainsAll(ThrowMessage<base::InputError>([&] {
                      mismatched.Evaluate(scenario.inputs, scenario.weights, nullptr, 1, 1,
                                          &d_weights, &d_inputs);
                    }),
                    {"trace"});

  // A non-finite object is named by the evaluator's check.
  Eigen::VectorXd nan_inputs = scenario.inputs;
  nan_inputs(7) = std::nan("");
  ExpectContainsAll(ThrowMessage<base::InputError>([&] {
                      loss.Evaluate(nan_inputs, scenario.weights, nullptr, 1, 1, &d_weights,
                                    &d_inputs);
                    }),
                    {"o2"});
}

}  // namespace
}  // namespace ltldmp::learn::train
