// Tests of learn/train/refine: option checks name the field; refining the least-squares fit
// of a generated demonstration (which violates its task's specification) ends with a motion
// that satisfies it (avoid, steady, slow) or meets it to a small exact loss (patrol), at a
// bounded cost in imitation; the Ceres Jets through the templated rollout and LTL loss
// (kAutodiff) and the analytic adjoint (kAdjoint) lead the solver to comparable repairs; bad
// sizes give messages and leave the weights alone.

#include "learn/train/refine.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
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

struct Problem {
  Eigen::VectorXd inputs;
  Eigen::MatrixXd demonstration;
  Eigen::MatrixXd weights;  // the demonstration's least-squares fit
};

Problem MakeProblem(const dmp::Dmp& dmp, Task task, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const demos::Demonstration demo = demos::GenerateDemonstration(task, dmp.samples(), rng);
  return {demo.scene.Inputs(), demo.trajectory, dmp.FitLeastSquares(demo.trajectory)};
}

// Independent measurement of a refined motion: imitation and the exact loss / verdict.
struct Measured {
  double imitation = 0;
  ltl::Evaluation evaluation;
};

Measured Measure(const dmp::Dmp& dmp, const InputLayout& layout, const std::string& spec,
                 const Problem& problem, const Eigen::MatrixXd& weights,
                 const RefineOptions& options) {
  const Eigen::MatrixXd rollout =
      dmp.Rollout<double>(problem.inputs.segment(0, 2), problem.inputs.segment(2, 2), weights);
  ltl::Evaluator evaluator(ltl::CompiledFormula::Compile(spec, layout.MakeSignature()));
  ltl::Trace trace;
  layout.Bind(rollout, problem.inputs, &trace);
  Measured measured;
  measured.imitation = Imitation<double>(rollout, problem.demonstration, options.imitation);
  measured.evaluation = evaluator.Evaluate(trace, options.ltl, 0);
  return measured;
}

std::string ValidateError(const RefineOptions& options) {
  return ThrowMessage<base::InputError>([&] { options.Validate(); });
}

TEST(RefineOptions, DefaultsAreValid) { EXPECT_NO_THROW(RefineOptions{}.Validate()); }

TEST(RefineOptions, ValidateNamesTheBadField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  RefineOptions options;
  options.eta = -1;
  ExpectContainsAll(ValidateError(options), {"RefineOptions.eta", ">= 0"});
  options.eta = nan;
  ExpectContainsAll(ValidateError(options), {"RefineOptions.eta"});
  options = {};
  options.max_iterations = 0;
  ExpectContainsAll(ValidateError(options), {"RefineOptions.max_iterations", ">= 1"});
  options = {};
  options.function_tolerance = 0;
  ExpectContainsAll(ValidateError(options), {"RefineOptions.function_tolerance", "> 0"});
  options = {};
  options.rounds = 0;
  ExpectContainsAll(ValidateError(options), {"RefineOptions.rounds", ">= 1"});
  options = {};
  options.eta_growth = 0.5;
  ExpectContainsAll(ValidateError(options), {"RefineOptions.eta_growth", ">= 1"});
  options = {};
  options.margin = -1e-3;
  ExpectContainsAll(ValidateError(options), {"RefineOptions.margin", ">= 0"});
  options = {};
  options.exact_tolerance = nan;
  ExpectContainsAll(ValidateError(options), {"RefineOptions.exact_tolerance"});
  options = {};
  options.ltl.zeta = 0;
  ExpectContainsAll(ValidateError(options), {"LossOptions.zeta"});
}

class RefineTest : public ::testing::Test {
 protected:
  const dmp::Dmp dmp_;
  const InputLayout layout_ = test_support::TwoDLayout();
};

// Refines the least-squares fit of a `task` demonstration and checks the report against an
// independent measurement. Returns the report; `weights` gets the refined weights.
RefineReport RefineTask(const dmp::Dmp& dmp, const InputLayout& layout, Task task,
                        std::uint64_t seed, const RefineOptions& options,
                        Eigen::MatrixXd* weights) {
  const std::string spec = test_support::Spec(task);
  const Problem problem = MakeProblem(dmp, task, seed);
  *weights = problem.weights;
  const RefineReport report =
      Refine(dmp, layout, spec, problem.inputs, problem.demonstration, options, weights);
  ltl::LossOptions unmargined = options.ltl;
  unmargined.margin = 0;
  RefineOptions measure_options = options;
  measure_options.ltl = unmargined;
  const Measured before = Measure(dmp, layout, spec, problem, problem.weights, measure_options);
  const Measured after = Measure(dmp, layout, spec, problem, *weights, measure_options);
  EXPECT_NEAR(report.imitation_before, before.imitation, 1e-14);
  EXPECT_NEAR(report.exact_before, before.evaluation.exact_loss, 1e-14);
  EXPECT_NEAR(report.constraint_before, before.evaluation.loss, 1e-14);
  EXPECT_EQ(report.satisfied_before, before.evaluation.satisfied);
  EXPECT_NEAR(report.imitation_after, after.imitation, 1e-14);
  EXPECT_NEAR(report.exact_after, after.evaluation.exact_loss, 1e-14);
  EXPECT_NEAR(report.constraint_after, after.evaluation.loss, 1e-14);
  EXPECT_EQ(report.satisfied_after, after.evaluation.satisfied);
  EXPECT_GE(report.rounds, 1);
  EXPECT_LE(report.rounds, options.rounds);
  EXPECT_DOUBLE_EQ(report.eta_used, options.eta * std::pow(options.eta_growth, report.rounds - 1));
  EXPECT_GT(report.iterations, 0);
  EXPECT_GT(report.evaluations, 0);
  EXPECT_FALSE(report.termination.empty());
  std::printf("%s (%s): imitation %.3g -> %.3g, exact %.3g -> %.3g, satisfied %d -> %d, "
              "rounds %d, eta %g, iterations %d, evaluations %d, %.3f s: %s\n",
              std::string(demos::TaskName(task)).c_str(),
              options.gradient == RefineGradient::kAutodiff ? "autodiff" : "adjoint",
              report.imitation_before, report.imitation_after, report.exact_before,
              report.exact_after, report.satisfied_before, report.satisfied_after, report.rounds,
              report.eta_used, report.iterations, report.evaluations, report.seconds,
              report.termination.c_str());
  return report;
}

// Refinement repairs the violated avoid, steady and slow tasks; patrol is met to a small
// exact loss (a sampled motion reaches a point only approximately).
struct TaskBound {
  Task task;
  double imitation_after;  // upper bound on the refined imitation loss (squared)
};

TEST_F(RefineTest, RepairsTheDemonstrationsOfAvoidSteadyAndSlow) {
  // Measured (autodiff / adjoint): imitation after 0.0188 / 0.0199 (avoid), 0.0010 / 0.0010
  // (steady), 0.0033 / 0.0033 (slow), from 4e-8, 2e-6, 9e-9 before; two rounds each (eta 10).
  for (const TaskBound& bound :
       {TaskBound{Task::kAvoid, 0.03}, TaskBound{Task::kSteady, 0.005},
        TaskBound{Task::kSlow, 0.01}}) {
    SCOPED_TRACE(std::string(demos::TaskName(bound.task)));
    std::vector<double> imitation;
    for (RefineGradient gradient : {RefineGradient::kAutodiff, RefineGradient::kAdjoint}) {
      SCOPED_TRACE(gradient == RefineGradient::kAutodiff ? "autodiff" : "adjoint");
      RefineOptions options;
      options.gradient = gradient;
      Eigen::MatrixXd weights;
      const RefineReport report = RefineTask(dmp_, layout_, bound.task, 1, options, &weights);
      imitation.push_back(report.imitation_after);
      EXPECT_FALSE(report.satisfied_before);
      EXPECT_GT(report.exact_before, 0.0);
      EXPECT_TRUE(report.satisfied_after);
      EXPECT_EQ(report.exact_after, 0.0);
      // The least-squares fit is the best imitation: refinement can only give some up.
      EXPECT_GE(report.imitation_after, report.imitation_before);
      EXPECT_LE(report.imitation_after, bound.imitation_after);
    }
    // Hundreds of iterations apart, the two runs end near each other, not at the same point:
    // measured 6% apart for avoid and below 1% for the others in the Release build, but with
    // x86-64-v3 at -O2 under the sanitizers steady's autodiff run ends at 0.00093 and its
    // adjoint run at 0.00064 (rounding sends Ceres into another nearby repair). So: within 2x.
    EXPECT_LE(std::max(imitation[0], imitation[1]), 2 * std::min(imitation[0], imitation[1]));
  }
}

TEST_F(RefineTest, PatrolEndsWithASmallExactLoss) {
  // Measured: autodiff with the defaults (300 iterations a round), exact loss 0.061 -> 1.4e-8
  // after three rounds (eta 100), imitation 3e-8 -> 0.0080; adjoint with 1000 iterations,
  // 5e-10 after one round, imitation 0.0019. (The adjoint with 300 iterations a round: see
  // ReturnsTheBestRoundNotTheLast.)
  for (RefineGradient gradient : {RefineGradient::kAutodiff, RefineGradient::kAdjoint}) {
    SCOPED_TRACE(gradient == RefineGradient::kAutodiff ? "autodiff" : "adjoint");
    RefineOptions options;
    options.gradient = gradient;
    if (gradient == RefineGradient::kAdjoint) options.max_iterations = 1000;
    Eigen::MatrixXd weights;
    const RefineReport report = RefineTask(dmp_, layout_, Task::kPatrol, 2, options, &weights);
    // The demonstration misses o2 and o3 by 0.05 to 0.1 (its fit by a little more or less).
    EXPECT_GT(report.exact_before, 0.04);
    EXPECT_LE(report.exact_after, 1e-4);
    EXPECT_LE(report.imitation_after, 0.02);
  }
}

TEST_F(RefineTest, AutodiffAndAdjointGradientsTakeTheSameSteps) {
  // If the Jets through the templated rollout and LTL loss and the analytic adjoints give
  // the same gradients, L-BFGS takes the same steps. Over 10 iterations the weights agree to
  // 1e-13 (relative, measured) for every task; after some 40 iterations rounding differences
  // grow to ~1e-8 and over hundreds of iterations to percents, so the runs are kept short.
  for (Task task : demos::kAllTasks) {
    SCOPED_TRACE(std::string(demos::TaskName(task)));
    RefineOptions options;
    options.rounds = 1;
    options.max_iterations = 10;
    Eigen::MatrixXd autodiff_weights, adjoint_weights;
    options.gradient = RefineGradient::kAutodiff;
    const RefineReport autodiff = RefineTask(dmp_, layout_, task, 3, options, &autodiff_weights);
    options.gradient = RefineGradient::kAdjoint;
    const RefineReport adjoint = RefineTask(dmp_, layout_, task, 3, options, &adjoint_weights);
    // The solver moved: the comparison is not of two copies of the start.
    EXPECT_LT(autodiff.exact_after, 0.9 * autodiff.exact_before);
    const double weight_difference = (autodiff_weights - adjoint_weights).cwiseAbs().maxCoeff() /
                                     autodiff_weights.cwiseAbs().maxCoeff();
    std::printf("%s: relative weight difference %.3g, imitation %.15g vs %.15g, soft %.15g vs "
                "%.15g\n",
                std::string(demos::TaskName(task)).c_str(), weight_difference,
                autodiff.imitation_after, adjoint.imitation_after, autodiff.constraint_after,
                adjoint.constraint_after);
    EXPECT_LE(weight_difference, 1e-9);
    // Measured: 1e-8 relative at worst (steady, imitation 5.9e-6, sanitizer build).
    EXPECT_NEAR(autodiff.imitation_after, adjoint.imitation_after,
                1e-7 * autodiff.imitation_after + 1e-12);
    EXPECT_NEAR(autodiff.constraint_after, adjoint.constraint_after,
                1e-7 * autodiff.constraint_after + 1e-15);
    EXPECT_EQ(autodiff.satisfied_after, adjoint.satisfied_after);
    // (Iteration and evaluation counts are not compared: where the solve converges, as
    // steady's does after 7 iterations, the line search may stop one evaluation apart.)
  }
}

TEST_F(RefineTest, OneStepOfAutodiffAndAdjointAgreesToRounding) {
  // One L-BFGS iteration: the step is the gradient at the start times the line search's
  // step, so this compares the two gradients themselves (measured: 1e-16 relative).
  for (Task task : demos::kAllTasks) {
    SCOPED_TRACE(std::string(demos::TaskName(task)));
    RefineOptions options;
    options.rounds = 1;
    options.max_iterations = 1;
    const Problem problem = MakeProblem(dmp_, task, 4);
    Eigen::MatrixXd autodiff_weights = problem.weights, adjoint_weights = problem.weights;
    options.gradient = RefineGradient::kAutodiff;
    Refine(dmp_, layout_, test_support::Spec(task), problem.inputs, problem.demonstration,
           options, &autodiff_weights);
    options.gradient = RefineGradient::kAdjoint;
    Refine(dmp_, layout_, test_support::Spec(task), problem.inputs, problem.demonstration,
           options, &adjoint_weights);
    const Eigen::MatrixXd autodiff_step = autodiff_weights - problem.weights;
    const Eigen::MatrixXd adjoint_step = adjoint_weights - problem.weights;
    ASSERT_GT(autodiff_step.cwiseAbs().maxCoeff(), 0.0);
    EXPECT_LE((autodiff_step - adjoint_step).cwiseAbs().maxCoeff(),
              1e-10 * autodiff_step.cwiseAbs().maxCoeff());
  }
}

TEST_F(RefineTest, ASatisfiedMotionKeepsItsImitation) {
  // A specification the demonstration already meets: the least-squares fit is optimal.
  const Problem problem = MakeProblem(dmp_, Task::kAvoid, 4);
  Eigen::MatrixXd weights = problem.weights;
  const RefineReport report = Refine(dmp_, layout_, "G(norm(p - goal) <= 10)", problem.inputs,
                                     problem.demonstration, RefineOptions{}, &weights);
  EXPECT_TRUE(report.satisfied_before);
  EXPECT_TRUE(report.satisfied_after);
  EXPECT_EQ(report.rounds, 1);
  EXPECT_NEAR(report.imitation_after, report.imitation_before, 1e-12);
  EXPECT_LE((weights - problem.weights).cwiseAbs().maxCoeff(),
            1e-4 * problem.weights.cwiseAbs().maxCoeff());
}

TEST_F(RefineTest, BadSizesGiveMessagesAndLeaveTheWeightsAlone) {
  const Problem problem = MakeProblem(dmp_, Task::kAvoid, 5);
  const std::string spec = test_support::Spec(Task::kAvoid);
  const RefineOptions options;
  Eigen::MatrixXd weights = problem.weights;
  auto error = [&](const Eigen::VectorXd& inputs, const Eigen::MatrixXd& demonstration,
                   Eigen::MatrixXd* w) {
    return ThrowMessage<base::InputError>(
        [&] { Refine(dmp_, layout_, spec, inputs, demonstration, options, w); });
  };
  ExpectContainsAll(error(problem.inputs, problem.demonstration, nullptr), {"null weights"});

  Eigen::MatrixXd few = problem.weights.topRows(29);
  ExpectContainsAll(error(problem.inputs, problem.demonstration, &few),
                    {"expected weights 30 x 2", "got 29 x 2"});
  EXPECT_EQ(few, problem.weights.topRows(29));
  Eigen::MatrixXd wide = Eigen::MatrixXd::Zero(30, 3);
  ExpectContainsAll(error(problem.inputs, problem.demonstration, &wide), {"got 30 x 3"});

  ExpectContainsAll(error(problem.inputs.head(8), problem.demonstration, &weights),
                    {"expected 10 inputs, got 8"});
  ExpectContainsAll(error(problem.inputs, problem.demonstration.topRows(60), &weights),
                    {"expected a demonstration of 100 x 2"});
  EXPECT_EQ(weights, problem.weights);

  RefineOptions bad = options;
  bad.rounds = 0;
  ExpectContainsAll(ThrowMessage<base::InputError>([&] {
                      Refine(dmp_, layout_, spec, problem.inputs, problem.demonstration, bad,
                             &weights);
                    }),
                    {"RefineOptions.rounds"});
  EXPECT_THROW(Refine(dmp_, layout_, "G(norm(p - o7) >= 0.1)", problem.inputs,
                      problem.demonstration, options, &weights),
               base::InputError);
  EXPECT_EQ(weights, problem.weights);
}

TEST_F(RefineTest, ReturnsTheBestRoundNotTheLast) {
  // The adjoint with 300 iterations a round on patrol (seed 2): the third round reaches exact
  // loss 9e-6 and the fourth, at eta 1000, ends worse at 1.2e-4; the refined weights are those
  // of the best round.
  RefineOptions options;
  options.gradient = RefineGradient::kAdjoint;
  Eigen::MatrixXd weights;
  const RefineReport report = RefineTask(dmp_, layout_, Task::kPatrol, 2, options, &weights);
  EXPECT_GE(report.best_round, 1);
  EXPECT_LE(report.best_round, report.rounds);
  EXPECT_LE(report.exact_after, 2e-5);
}

}  // namespace
}  // namespace ltldmp::learn::train
