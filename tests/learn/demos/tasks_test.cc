#include "learn/demos/tasks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "learn/demos/curves.h"
#include "learn/ltl/compile.h"
#include "learn/ltl/evaluate.h"
#include "tests/support/error_message.h"

namespace ltldmp::learn::demos {
namespace {

using ::ltldmp::test::ThrowMessage;

constexpr int kNumSeeds = 200;
constexpr int kSamples = 100;

bool InBox(const Eigen::Vector2d& p, const Box2d& box) {
  return (p.array() >= box.lo.array()).all() && (p.array() <= box.hi.array()).all();
}

Eigen::VectorXd Steps(const Eigen::MatrixXd& p) {
  return (p.bottomRows(p.rows() - 1) - p.topRows(p.rows() - 1)).rowwise().norm();
}

double MinDistance(const Eigen::MatrixXd& points, const Eigen::Vector2d& target) {
  return std::sqrt((points.rowwise() - target.transpose()).rowwise().squaredNorm().minCoeff());
}

Demonstration Generate(Task task, int seed) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
  return GenerateDemonstration(task, kSamples, rng);
}

// The trace the specifications are evaluated on: p, then the scene constants.
ltl::Signature SceneSignature() {
  ltl::Signature signature;
  signature.AddSignal(std::string(kTrajectorySignal), 2);
  for (std::string_view name : kSceneConstantNames) signature.AddConstant(std::string(name), 2);
  return signature;
}

ltl::Trace SceneTrace(const Demonstration& demo) {
  ltl::Trace trace;
  trace.signals.push_back(demo.trajectory);
  for (const auto& [name, value] : demo.scene.NamedConstants()) trace.constants.push_back(value);
  return trace;
}

TEST(Task, NamesRoundTrip) {
  for (Task task : kAllTasks) EXPECT_EQ(ParseTask(TaskName(task)), task);
  EXPECT_EQ(TaskName(Task::kAvoid), "avoid");
  EXPECT_EQ(TaskName(Task::kPatrol), "patrol");
  EXPECT_EQ(TaskName(Task::kSteady), "steady");
  EXPECT_EQ(TaskName(Task::kSlow), "slow");
  EXPECT_EQ(ParseSpecVariant("paper"), SpecVariant::kPaper);
  EXPECT_EQ(ParseSpecVariant(SpecVariantName(SpecVariant::kAuthors)), SpecVariant::kAuthors);
}

TEST(Task, UnknownNamesListTheValidOnes) {
  EXPECT_EQ(ThrowMessage([] { ParseTask("Avoid"); }),
            "unknown 2-D task 'Avoid'; expected one of: avoid, patrol, steady, slow");
  EXPECT_EQ(ThrowMessage([] { ParseSpecVariant("mine"); }),
            "unknown specification variant 'mine'; expected one of: paper, authors");
}

TEST(SpecText, IsThePapersAndTheAuthorsText) {
  EXPECT_EQ(SpecText(Task::kAvoid), "G(norm(p - o2)^2 >= 0.1)");
  EXPECT_EQ(SpecText(Task::kPatrol), "F(p == o2) & F(p == o3)");
  EXPECT_EQ(SpecText(Task::kSteady), "G(p[1] >= 0.25 & p[1] <= 0.75)");
  EXPECT_EQ(SpecText(Task::kSlow), "G(norm(d(p)) <= 0.015)");
  EXPECT_EQ(SpecText(Task::kAvoid, SpecVariant::kAuthors), "G(norm(p - o2) > 0.1)");
  EXPECT_EQ(SpecText(Task::kSlow, SpecVariant::kAuthors), "G(norm(d(p)) < 0.01)");
  EXPECT_EQ(SpecText(Task::kPatrol, SpecVariant::kAuthors), SpecText(Task::kPatrol));
  EXPECT_EQ(SpecText(Task::kSteady, SpecVariant::kAuthors), SpecText(Task::kSteady));
}

TEST(SpecText, CompilesAgainstTheSceneNames) {
  const ltl::Signature signature = SceneSignature();
  for (Task task : kAllTasks) {
    for (SpecVariant variant : {SpecVariant::kPaper, SpecVariant::kAuthors}) {
      EXPECT_NO_THROW(ltl::CompiledFormula::Compile(SpecText(task, variant), signature))
          << SpecText(task, variant);
    }
  }
}

// Properties every task's demonstrations share, over kNumSeeds seeds.
class EveryTask : public ::testing::TestWithParam<Task> {};

TEST_P(EveryTask, DemosStartAndEndInTheirBoxesAndPassThroughTheAttractor) {
  const Task task = GetParam();
  const GeneratorOptions options;
  const bool steady = task == Task::kSteady;
  for (int seed = 0; seed < kNumSeeds; ++seed) {
    const Demonstration demo = Generate(task, seed);
    const Scene2d& scene = demo.scene;
    ASSERT_EQ(demo.trajectory.rows(), kSamples);
    ASSERT_EQ(demo.trajectory.cols(), 2);
    EXPECT_TRUE(InBox(scene.start, steady ? options.steady_start_box : options.start_box))
        << "seed " << seed;
    EXPECT_TRUE(InBox(scene.goal, steady ? options.steady_goal_box : options.goal_box))
        << "seed " << seed;
    EXPECT_TRUE(
        InBox(scene.objects[0], steady ? options.steady_attractor_box : options.attractor_box))
        << "seed " << seed;
    EXPECT_EQ(demo.trajectory.row(0), scene.start.transpose()) << "seed " << seed;
    EXPECT_EQ(demo.trajectory.row(kSamples - 1), scene.goal.transpose()) << "seed " << seed;
    // A sane range: splines through three points of the unit square overshoot a little.
    EXPECT_GT(demo.trajectory.minCoeff(), -0.3) << "seed " << seed;
    EXPECT_LT(demo.trajectory.maxCoeff(), 1.3) << "seed " << seed;
    EXPECT_TRUE(scene.Inputs().allFinite()) << "seed " << seed;
    // No sample stands still, none jumps.
    const Eigen::VectorXd steps = Steps(demo.trajectory);
    EXPECT_GT(steps.minCoeff(), 0.001) << "seed " << seed;
    EXPECT_LT(steps.maxCoeff(), 0.05) << "seed " << seed;
    // o1 is a knot of the spline; without the wobble the nearest sample is within one step.
    if (!steady) {
      EXPECT_LT(MinDistance(demo.trajectory, scene.objects[0]), steps.maxCoeff())
          << "seed " << seed;
    }
    // Objects the specification does not use lie in the distractor box.
    if (task == Task::kAvoid) {
      EXPECT_TRUE(InBox(scene.objects[2], options.distractor_box)) << "seed " << seed;
    }
    if (task == Task::kSteady || task == Task::kSlow) {
      EXPECT_TRUE(InBox(scene.objects[1], options.distractor_box)) << "seed " << seed;
      EXPECT_TRUE(InBox(scene.objects[2], options.distractor_box)) << "seed " << seed;
    }
  }
}

TEST_P(EveryTask, DemosViolateThePapersSpecification) {
  // The point of the tasks: the demonstrations do not satisfy the specification the learner
  // adds. Checked with the Boolean semantics of learn/ltl.
  const Task task = GetParam();
  ltl::Evaluator evaluator(ltl::CompiledFormula::Compile(SpecText(task), SceneSignature()));
  int violating = 0;
  for (int seed = 0; seed < kNumSeeds; ++seed) {
    if (!evaluator.Satisfied(SceneTrace(Generate(task, seed)))) ++violating;
  }
  // Steady: about 81% (the wobble stays inside when the curve runs near y = 0.5); the others
  // always.
  EXPECT_GE(violating, (task == Task::kSteady ? 0.7 : 1.0) * kNumSeeds);
}

INSTANTIATE_TEST_SUITE_P(Tasks, EveryTask, ::testing::ValuesIn(kAllTasks),
                         [](const ::testing::TestParamInfo<Task>& param_info) {
                           return std::string(TaskName(param_info.param));
                         });

TEST(GenerateDemonstration, AvoidDemosPassTooCloseToTheObstacle) {
  int violating_paper = 0;
  int violating_authors = 0;
  for (int seed = 0; seed < kNumSeeds; ++seed) {
    const Demonstration demo = Generate(Task::kAvoid, seed);
    const Eigen::Vector2d& obstacle = demo.scene.objects[1];
    EXPECT_LE((obstacle - demo.scene.objects[0]).norm(), 0.05) << "seed " << seed;
    const double min_distance = MinDistance(demo.trajectory, obstacle);
    if (min_distance * min_distance < 0.1) ++violating_paper;
    if (min_distance <= 0.1) ++violating_authors;
  }
  // "In most cases"; by construction (obstacle within 0.05 of a knot, steps ~0.015) all.
  EXPECT_GE(violating_paper, 0.95 * kNumSeeds);
  EXPECT_GE(violating_authors, 0.95 * kNumSeeds);
}

TEST(GenerateDemonstration, PatrolDemosMissBothPointsByFiveToTenCentimetres) {
  for (int seed = 0; seed < kNumSeeds; ++seed) {
    const Demonstration demo = Generate(Task::kPatrol, seed);
    for (int k = 1; k <= 2; ++k) {
      const double miss = MinDistance(demo.trajectory, demo.scene.objects[k]);
      EXPECT_GE(miss, 0.05) << "seed " << seed << " o" << k + 1;
      EXPECT_LE(miss, 0.1) << "seed " << seed << " o" << k + 1;
    }
    // o2 left of the curve at 25% of its length, o3 right of it at 75%.
    const auto side = [&](int j, const Eigen::Vector2d& point) {
      const Eigen::Vector2d tangent =
          (demo.trajectory.row(j + 1) - demo.trajectory.row(j - 1)).transpose();
      const Eigen::Vector2d offset = point - demo.trajectory.row(j).transpose();
      return tangent.x() * offset.y() - tangent.y() * offset.x();
    };
    EXPECT_GT(side(25, demo.scene.objects[1]), 0.0) << "seed " << seed;
    EXPECT_LT(side(74, demo.scene.objects[2]), 0.0) << "seed " << seed;
  }
}

TEST(GenerateDemonstration, SteadyDemosLeaveTheBand) {
  int leaving = 0;
  for (int seed = 0; seed < kNumSeeds; ++seed) {
    const Demonstration demo = Generate(Task::kSteady, seed);
    // Start and goal are inside the band, so a motion that keeps steady exists.
    EXPECT_GE(demo.scene.start.y(), 0.25);
    EXPECT_LE(demo.scene.start.y(), 0.75);
    EXPECT_GE(demo.scene.goal.y(), 0.25);
    EXPECT_LE(demo.scene.goal.y(), 0.75);
    const Eigen::VectorXd y = demo.trajectory.col(1);
    if (y.minCoeff() < 0.25 || y.maxCoeff() > 0.75) ++leaving;
    // The wobble of amplitude 0.2 spans at least 0.35 of y (two periods, both signs).
    EXPECT_GT(y.maxCoeff() - y.minCoeff(), 0.35) << "seed " << seed;
  }
  // About 81% over 1000 seeds: the wobble stays inside when the curve runs near y = 0.5.
  EXPECT_GE(leaving, 0.7 * kNumSeeds);
}

TEST(GenerateDemonstration, SlowDemosSpeedUpInTheMiddle) {
  const GeneratorOptions options;
  for (int seed = 0; seed < kNumSeeds; ++seed) {
    const Demonstration demo = Generate(Task::kSlow, seed);
    const Eigen::VectorXd steps = Steps(demo.trajectory);
    EXPECT_GT(steps.maxCoeff(), 0.015) << "seed " << seed;
    // Fast in the middle, slow at the ends.
    EXPECT_GT(steps(kSamples / 2), 2.0 * steps(0)) << "seed " << seed;
    EXPECT_GT(steps(kSamples / 2), 2.0 * steps(kSamples - 2)) << "seed " << seed;

    // The same curve resampled evenly (what the other tasks use) has equal steps.
    Eigen::MatrixXd knots(3, 2);
    knots.row(0) = demo.scene.start.transpose();
    knots.row(1) = demo.scene.objects[0].transpose();
    knots.row(2) = demo.scene.goal.transpose();
    const Eigen::MatrixXd dense = NaturalCubicSpline(knots).Sample(options.dense_samples);
    const Eigen::VectorXd even = Steps(ResampleByArcLength(dense, kSamples));
    EXPECT_LT((even.maxCoeff() - even.minCoeff()) / even.mean(), 1e-3) << "seed " << seed;
    EXPECT_GT(steps.maxCoeff(), 1.3 * even.maxCoeff()) << "seed " << seed;
    // ... and the slow demo is that same path at the warped arc-length fractions.
    EXPECT_EQ(demo.trajectory, ResampleFastMiddle(dense, kSamples, options.slow_contrast))
        << "seed " << seed;
  }
}

TEST(GenerateDemonstrations, SameSeedGivesTheSameDemos) {
  for (Task task : kAllTasks) {
    std::mt19937_64 a(123), b(123), c(124);
    const auto first = GenerateDemonstrations(task, 5, kSamples, a);
    const auto second = GenerateDemonstrations(task, 5, kSamples, b);
    const auto other = GenerateDemonstrations(task, 5, kSamples, c);
    ASSERT_EQ(first.size(), 5u);
    for (int i = 0; i < 5; ++i) {
      EXPECT_EQ(first[i].scene.Inputs(), second[i].scene.Inputs());
      EXPECT_EQ(first[i].trajectory, second[i].trajectory);
      EXPECT_NE(first[i].scene.Inputs(), other[i].scene.Inputs());
    }
    // Consecutive demos differ.
    EXPECT_NE(first[0].scene.Inputs(), first[1].scene.Inputs());
  }
}

TEST(GenerateDemonstrations, HonoursTheSampleCount) {
  std::mt19937_64 rng(9);
  for (Task task : kAllTasks) {
    for (int samples : {2, 3, 50, 250}) {
      const Demonstration demo = GenerateDemonstration(task, samples, rng);
      EXPECT_EQ(demo.trajectory.rows(), samples);
      EXPECT_EQ(demo.trajectory.row(samples - 1), demo.scene.goal.transpose());
    }
  }
  EXPECT_TRUE(GenerateDemonstrations(Task::kAvoid, 0, kSamples, rng).empty());
}

TEST(GenerateDemonstrations, RejectsBadArgumentsWithClearMessages) {
  std::mt19937_64 rng(10);
  EXPECT_EQ(ThrowMessage([&] { GenerateDemonstrations(Task::kAvoid, -1, kSamples, rng); }),
            "GenerateDemonstrations: count must be >= 0, got -1");
  EXPECT_EQ(ThrowMessage([&] { GenerateDemonstration(Task::kAvoid, 1, rng); }),
            "GenerateDemonstration: samples must be >= 2, got 1");
}

TEST(GeneratorOptions, ValidateNamesTheBadField) {
  EXPECT_NO_THROW(GeneratorOptions().Validate());
  {
    GeneratorOptions options;
    options.goal_box.lo = {1.0, 0.9};
    options.goal_box.hi = {0.9, 1.0};
    EXPECT_EQ(ThrowMessage([&] { options.Validate(); }),
              "GeneratorOptions.goal_box: lo must be <= hi component-wise, got lo (1, 0.9), hi "
              "(0.9, 1)");
  }
  {
    GeneratorOptions options;
    options.patrol_offset_max = 0.01;
    EXPECT_EQ(ThrowMessage([&] { options.Validate(); }),
              "GeneratorOptions.patrol_offset_max: must be finite and >= patrol_offset_min "
              "(0.05), got 0.01");
  }
  {
    GeneratorOptions options;
    options.slow_contrast = 1.0;
    EXPECT_EQ(ThrowMessage([&] { options.Validate(); }),
              "GeneratorOptions.slow_contrast: must lie in [0, 1), got 1");
  }
  {
    GeneratorOptions options;
    options.avoid_radius = 0.0;
    EXPECT_EQ(ThrowMessage([&] { options.Validate(); }),
              "GeneratorOptions.avoid_radius: must be finite and > 0, got 0");
  }
  {
    GeneratorOptions options;
    options.dense_samples = 1;
    std::mt19937_64 rng(11);
    EXPECT_EQ(ThrowMessage([&] { GenerateDemonstration(Task::kSlow, kSamples, rng, options); }),
              "GeneratorOptions.dense_samples: must be >= 2, got 1");
  }
}

TEST(GeneratorOptions, ChangeTheDemos) {
  GeneratorOptions options;
  options.wobble_amplitude = 0.0;
  options.steady_attractor_box = {Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(0.5, 0.5)};
  options.steady_start_box = {Eigen::Vector2d(0.0, 0.5), Eigen::Vector2d(0.0, 0.5)};
  options.steady_goal_box = {Eigen::Vector2d(1.0, 0.5), Eigen::Vector2d(1.0, 0.5)};
  std::mt19937_64 rng(12);
  // Without the wobble, through three points on y = 0.5: a straight, steady line.
  const Demonstration demo = GenerateDemonstration(Task::kSteady, kSamples, rng, options);
  EXPECT_LT((demo.trajectory.col(1).array() - 0.5).abs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace ltldmp::learn::demos
