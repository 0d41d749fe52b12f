#include "sim/tasks/demonstrator.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "base/input_error.h"
#include "sim/tasks/metrics.h"

namespace ltldmp::sim {
namespace {

constexpr int kNumTrials = 100;

TEST(ScriptedDemonstration, HasTheSpecsSamplesAndStartsAtTheLayoutStart) {
  const SceneSpec spec;
  const SceneLayout layout = SampleLayout(spec, 3);
  const PoseTrajectory demo = ScriptedDemonstration(spec, layout, 3);
  EXPECT_EQ(demo.poses.rows(), 100);
  EXPECT_EQ(demo.poses.cols(), 6);
  EXPECT_EQ(demo.duration_s, 5.0);
  EXPECT_EQ(XyzRpy(demo.poses.row(0).transpose()), layout.left_start);
}

TEST(ScriptedDemonstration, SameSeedSameDemoOtherSeedOtherTremor) {
  const SceneSpec spec;
  const SceneLayout layout = SampleLayout(spec, 3);
  EXPECT_EQ(ScriptedDemonstration(spec, layout, 5).poses,
            ScriptedDemonstration(spec, layout, 5).poses);
  EXPECT_NE(ScriptedDemonstration(spec, layout, 5).poses,
            ScriptedDemonstration(spec, layout, 6).poses);
}

TEST(ScriptedDemonstration, TremorIsMillimetresAndSmooth) {
  const SceneSpec spec;
  const SceneLayout layout = SampleLayout(spec, 3);
  DemonstratorOptions still;
  still.tremor_position_m = 0;
  still.tremor_angle_rad = 0;
  still.timing_jitter = 0;
  DemonstratorOptions shaky = still;
  shaky.tremor_position_m = 0.0015;
  const Eigen::MatrixXd diff = ScriptedDemonstration(spec, layout, 1, shaky).poses -
                               ScriptedDemonstration(spec, layout, 1, still).poses;
  const double max_offset = diff.leftCols(3).cwiseAbs().maxCoeff();
  EXPECT_GT(max_offset, 0.0005);
  EXPECT_LT(max_offset, 0.006);
  // Low-pass: consecutive samples differ on average by much less than the tremor's RMS (white
  // noise of the same RMS would give about 1.1 times the RMS).
  const Eigen::MatrixXd jumps =
      (diff.bottomRows(diff.rows() - 1) - diff.topRows(diff.rows() - 1)).leftCols(3);
  const double mean_jump = jumps.cwiseAbs().mean();
  const double rms = std::sqrt(diff.leftCols(3).squaredNorm() / (3.0 * diff.rows()));
  EXPECT_LT(mean_jump, 0.5 * rms);
}

TEST(ScriptedDemonstration, PourTipsBeforeTheCupIsOverTheContainer) {
  const SceneSpec spec;
  for (std::uint64_t seed = 0; seed < kNumTrials; ++seed) {
    const SceneLayout layout = SampleLayout(spec, seed);
    const PoseTrajectory demo = ScriptedDemonstration(spec, layout, seed);
    // The first sample with the cup past 90 degrees is still far (> 15 cm) from the container.
    int tipped = -1;
    for (int i = 0; i < demo.poses.rows() && tipped < 0; ++i) {
      if (demo.poses(i, 3) - layout.left_start[3] > M_PI / 2) tipped = i;
    }
    ASSERT_GE(tipped, 0) << seed;
    const Eigen::Vector2d offset =
        (RotationFromRpy(0, 0, layout.left_start[5]) * spec.pour.cup_in_tool).head<2>();
    const Eigen::Vector2d cup = demo.poses.row(tipped).head<2>().transpose() + offset;
    EXPECT_GT((cup - layout.container.head<2>()).norm(), 0.15) << seed;
    // It ends with the cup's axis over the container at the pouring roll (within the tremor).
    const Eigen::Index last = demo.poses.rows() - 1;
    EXPECT_LT(
        (demo.poses.row(last).head<2>().transpose() + offset - layout.container.head<2>()).norm(),
        0.01);
    EXPECT_NEAR(demo.poses(last, 3) - layout.left_start[3], spec.pour.pour_roll_rad, 0.05);
  }
}

TEST(ScriptedDemonstration, ReachPassesThroughTheBowlAndMissesTheGreenCube) {
  SceneSpec spec;
  spec.task = Task::kReach;
  for (std::uint64_t seed = 0; seed < kNumTrials; ++seed) {
    const SceneLayout layout = SampleLayout(spec, seed);
    const PoseTrajectory demo = ScriptedDemonstration(spec, layout, seed);
    const ReachMetrics m = MeasureReach(spec.reach, layout, demo.poses.leftCols(3));
    EXPECT_TRUE(m.reached_target) << seed << ": " << m.final_target_distance_m;
    EXPECT_LT(m.bowl_clearance_m, 0) << seed << ": " << m.min_bowl_distance_m;
    EXPECT_FALSE(m.visited_green) << seed;
  }
}

TEST(DemonstratorOptions, BadValuesAreNamed) {
  DemonstratorOptions options;
  options.tremor_cutoff_hz = 20;
  EXPECT_THAT([&] { options.Validate(); },
              ::testing::ThrowsMessage<base::InputError>(
                  "DemonstratorOptions.tremor_cutoff_hz: expected a value in (0, 10), got 20"));
}

TEST(MinimumJerk, StartsAndEndsAtRest) {
  EXPECT_EQ(MinimumJerk(0), 0);
  EXPECT_EQ(MinimumJerk(1), 1);
  EXPECT_DOUBLE_EQ(MinimumJerk(0.5), 0.5);
  const double h = 1e-6;
  EXPECT_NEAR((MinimumJerk(h) - MinimumJerk(0)) / h, 0, 1e-6);
  EXPECT_NEAR((MinimumJerk(1) - MinimumJerk(1 - h)) / h, 0, 1e-6);
}

}  // namespace
}  // namespace ltldmp::sim
