// Tests of learn/train/input_layout: the slices must tile the input (messages name the slice,
// its offset and size and what was expected), the signature is the signal plus one constant
// per slice, Bind copies the rollout and each slice to its constant, and
// AddConstantGradients adds each constant's gradient at its slice's offset.

#include "learn/train/input_layout.h"

#include <gtest/gtest.h>

#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "learn/ltl/compile.h"
#include "learn/ltl/evaluate.h"
#include "tests/learn/train/test_support.h"
#include "tests/support/error_message.h"

namespace ltldmp::learn::train {
namespace {

using ::ltldmp::test::ExpectContainsAll;
using ::ltldmp::test::ThrowMessage;

// A dynamic vector of `values` (assigning fixed-size temporaries to dynamic vectors trips
// GCC 12's -Warray-bounds with -march=native).
Eigen::VectorXd Values(std::initializer_list<double> values) {
  Eigen::VectorXd v(values.size());
  Eigen::Index i = 0;
  for (double value : values) v(i++) = value;
  return v;
}

std::string LayoutError(std::vector<InputSlice> slices, const std::string& start,
                        const std::string& goal) {
  return ThrowMessage<base::InputError>(
      [&] { InputLayout layout(std::move(slices), start, goal); });
}

TEST(InputLayout, TwoDLayoutHasTenInputsInTwoDimensions) {
  const InputLayout layout = test_support::TwoDLayout();
  EXPECT_EQ(layout.size(), 10);
  EXPECT_EQ(layout.dims(), 2);
  EXPECT_EQ(layout.start().name, "start");
  EXPECT_EQ(layout.start().offset, 0);
  EXPECT_EQ(layout.goal().name, "goal");
  EXPECT_EQ(layout.goal().offset, 2);
  ASSERT_EQ(layout.slices().size(), 5u);
  EXPECT_EQ(layout.slices()[3].name, "o2");
  EXPECT_EQ(layout.slices()[3].offset, 6);
}

TEST(InputLayout, AcceptsSlicesInAnyOrderAndKeepsThatOrder) {
  const InputLayout layout({{"w", 4, 3}, {"goal", 2, 2}, {"start", 0, 2}}, "start", "goal");
  EXPECT_EQ(layout.size(), 7);
  EXPECT_EQ(layout.dims(), 2);
  EXPECT_EQ(layout.start().offset, 0);
  EXPECT_EQ(layout.goal().offset, 2);
  ASSERT_EQ(layout.slices().size(), 3u);
  EXPECT_EQ(layout.slices()[0].name, "w");
  EXPECT_EQ(layout.slices()[2].name, "start");
}

TEST(InputLayout, StartAndGoalMayBeOneSlice) {
  const InputLayout layout({{"x", 0, 3}}, "x", "x");
  EXPECT_EQ(layout.size(), 3);
  EXPECT_EQ(layout.dims(), 3);
}

TEST(InputLayout, RejectsAGapWithTheSliceAndTheExpectedOffset) {
  ExpectContainsAll(
      LayoutError({{"start", 0, 2}, {"goal", 3, 2}}, "start", "goal"),
      {"InputLayout", "slice 'goal'", "offset 3", "size 2", "expected offset 2", "tile"});
}

TEST(InputLayout, RejectsALayoutThatDoesNotBeginAtZero) {
  ExpectContainsAll(LayoutError({{"start", 1, 2}, {"goal", 3, 2}}, "start", "goal"),
                    {"slice 'start'", "offset 1", "expected offset 0"});
}

TEST(InputLayout, RejectsAnOverlap) {
  ExpectContainsAll(LayoutError({{"start", 0, 2}, {"goal", 1, 2}}, "start", "goal"),
                    {"slice 'goal'", "offset 1", "size 2", "expected offset 2"});
  // Two slices at the same offset.
  ExpectContainsAll(LayoutError({{"start", 0, 2}, {"goal", 2, 2}, {"o", 2, 2}}, "start", "goal"),
                    {"offset 2", "expected offset 4"});
}

TEST(InputLayout, RejectsAnEmptySlice) {
  ExpectContainsAll(LayoutError({{"start", 0, 2}, {"goal", 2, 2}, {"o", 4, 0}}, "start", "goal"),
                    {"slice 'o'", "size 0", "size >= 1"});
}

TEST(InputLayout, RejectsAnUnknownStartOrGoal) {
  const std::vector<InputSlice> slices = {{"start", 0, 2}, {"goal", 2, 2}};
  ExpectContainsAll(LayoutError(slices, "begin", "goal"),
                    {"InputLayout", "no slice named 'begin'"});
  ExpectContainsAll(LayoutError(slices, "start", "end"), {"no slice named 'end'"});
}

TEST(InputLayout, RejectsStartAndGoalOfDifferentSizes) {
  ExpectContainsAll(LayoutError({{"start", 0, 2}, {"goal", 2, 3}}, "start", "goal"),
                    {"start and goal must have the same size", "got 2 and 3"});
}

TEST(InputLayout, ADuplicateOrSignalNameIsRejectedByTheLatestAtTheSignature) {
  // The constructor may accept these (it checks the tiling); the signature cannot hold two
  // entries of one name, and the message names it.
  ExpectContainsAll(ThrowMessage<base::InputError>([] {
                      InputLayout layout(
                          {{"start", 0, 2}, {"goal", 2, 2}, {"o", 4, 2}, {"o", 6, 2}}, "start",
                          "goal");
                      layout.MakeSignature();
                    }),
                    {"'o'"});
  ExpectContainsAll(
      ThrowMessage<base::InputError>([] {
        InputLayout layout({{"start", 0, 2}, {"goal", 2, 2}, {"p", 4, 2}}, "start", "goal");
        layout.MakeSignature("p");
      }),
      {"'p'"});
}

TEST(InputLayout, SignatureHasTheSignalAndOneConstantPerSlice) {
  const InputLayout layout({{"o", 4, 3}, {"goal", 2, 2}, {"start", 0, 2}}, "start", "goal");
  const ltl::Signature signature = layout.MakeSignature();
  ASSERT_EQ(signature.signals().size(), 1u);
  EXPECT_EQ(signature.signals()[0].name, "p");
  EXPECT_EQ(signature.signals()[0].dim, 2);
  ASSERT_EQ(signature.constants().size(), 3u);
  for (size_t k = 0; k < layout.slices().size(); ++k) {
    EXPECT_EQ(signature.constants()[k].name, layout.slices()[k].name);
    EXPECT_EQ(signature.constants()[k].dim, layout.slices()[k].size);
  }
  const ltl::Signature named = layout.MakeSignature("y");
  ASSERT_EQ(named.signals().size(), 1u);
  EXPECT_EQ(named.signals()[0].name, "y");
  EXPECT_FALSE(named.FindSignal("p").has_value());
}

TEST(InputLayout, TheTasksSpecificationsCompileAgainstTheTwoDSignature) {
  const ltl::Signature signature = test_support::TwoDLayout().MakeSignature();
  for (demos::Task task : demos::kAllTasks) {
    for (demos::SpecVariant variant : {demos::SpecVariant::kPaper, demos::SpecVariant::kAuthors}) {
      EXPECT_NO_THROW(ltl::CompiledFormula::Compile(demos::SpecText(task, variant), signature))
          << demos::SpecText(task, variant);
    }
  }
}

TEST(InputLayout, BindPutsTheRolloutAndEverySliceInPlace) {
  const InputLayout layout({{"o", 4, 3}, {"goal", 2, 2}, {"start", 0, 2}}, "start", "goal");
  Eigen::VectorXd inputs(7);
  inputs << 0.1, 0.2, 0.9, 1.0, 5, 6, 7;
  Eigen::MatrixXd rollout(4, 2);
  rollout << 1, 2, 3, 4, 5, 6, 7, 8;
  ltl::Trace trace;
  // Storage from an earlier, differently shaped trace is reused.
  trace.signals.assign(3, Eigen::MatrixXd::Ones(9, 9));
  trace.constants.assign(1, Eigen::VectorXd::Ones(9));
  layout.Bind(rollout, inputs, &trace);
  ASSERT_EQ(trace.signals.size(), 1u);
  EXPECT_EQ(trace.signals[0], rollout);
  ASSERT_EQ(trace.constants.size(), 3u);
  EXPECT_EQ(trace.constants[0], Values({5, 6, 7}));
  EXPECT_EQ(trace.constants[1], Values({0.9, 1.0}));
  EXPECT_EQ(trace.constants[2], Values({0.1, 0.2}));

  // The bound trace fits the signature, and a formula reads the constants by name.
  const ltl::Signature signature = layout.MakeSignature();
  auto formula = ltl::CompiledFormula::Compile("p[0] >= start[0] & o[2] == 7 & goal[1] == 1",
                                               signature);
  EXPECT_NO_THROW(formula->CheckTrace(trace));
  ltl::Evaluator evaluator(formula);
  EXPECT_TRUE(evaluator.Satisfied(trace));
  inputs(6) = 7.5;
  layout.Bind(rollout, inputs, &trace);
  EXPECT_FALSE(evaluator.Satisfied(trace));
}

TEST(InputLayout, AddConstantGradientsAddsEachConstantAtItsOffset) {
  const InputLayout layout({{"o", 4, 3}, {"goal", 2, 2}, {"start", 0, 2}}, "start", "goal");
  ltl::Trace gradient = ltl::MakeZeroTrace(layout.MakeSignature(), 5);
  gradient.signals[0].setConstant(100);  // not an input: ignored
  gradient.constants[0] = Values({1, 2, 3});  // o
  gradient.constants[1] = Values({4, 5});     // goal
  gradient.constants[2] = Values({6, 7});     // start
  Eigen::VectorXd d_inputs(7);
  d_inputs << 10, 20, 30, 40, 50, 60, 70;
  layout.AddConstantGradients(gradient, &d_inputs);
  Eigen::VectorXd expected(7);
  expected << 16, 27, 34, 45, 51, 62, 73;
  EXPECT_EQ(d_inputs, expected);
}

TEST(InputLayout, GradientOfAConstantReachesItsInputThroughBind) {
  // d/d inputs of the loss of `o2 - start` bound from the 2-D layout: only o2 and start.
  const InputLayout layout = test_support::TwoDLayout();
  auto formula = ltl::CompiledFormula::Compile("o2[0] - start[1] <= -1", layout.MakeSignature());
  ltl::Evaluator evaluator(formula);
  Eigen::VectorXd inputs = Eigen::VectorXd::LinSpaced(10, 0.0, 0.9);
  ltl::Trace trace, gradient;
  layout.Bind(Eigen::MatrixXd::Zero(3, 2), inputs, &trace);
  ltl::LossOptions options;
  options.gamma = 0;
  // Loss = max(o2[0] - start[1] + 1, 0) = 0.6 - 0.1 + 1.
  EXPECT_NEAR(evaluator.LossAndGradient(trace, options, 0, &gradient), 1.5, 1e-15);
  Eigen::VectorXd d_inputs = Eigen::VectorXd::Zero(10);
  layout.AddConstantGradients(gradient, &d_inputs);
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(10);
  expected(1) = -1;  // start[1]
  expected(6) = 1;   // o2[0]
  EXPECT_EQ(d_inputs, expected);
}

}  // namespace
}  // namespace ltldmp::learn::train
