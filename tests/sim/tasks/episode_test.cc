#include "sim/tasks/episode.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "base/input_error.h"
#include "sim/tasks/demonstrator.h"
#include "tests/support/episode_equality.h"

namespace ltldmp::sim {
namespace {

using ::ltldmp::test::EpisodesBitEqual;
using ::testing::HasSubstr;

// Samples a piecewise-linear path through (time fraction, pose) knots.
PoseTrajectory Piecewise(const std::vector<std::pair<double, XyzRpy>>& knots, double duration,
                         int samples) {
  PoseTrajectory t;
  t.duration_s = duration;
  t.poses.resize(samples, 6);
  for (int i = 0; i < samples; ++i) {
    const double f = static_cast<double>(i) / (samples - 1);
    size_t k = 0;
    while (k + 2 < knots.size() && f > knots[k + 1].first) ++k;
    const double a =
        std::clamp((f - knots[k].first) / (knots[k + 1].first - knots[k].first), 0.0, 1.0);
    const double s = MinimumJerk(a);
    t.poses.row(i) = (knots[k].second + s * (knots[k + 1].second - knots[k].second)).transpose();
  }
  return t;
}

TEST(RunEpisode, CupTurnedUpsideDownOverTheFloorSpillsEverything) {
  const SceneSpec spec;
  const SceneLayout layout = SampleLayout(spec, 11);
  const Scene scene(spec, layout);
  const XyzRpy start = layout.left_start;
  XyzRpy flipped = start;
  flipped[3] += M_PI;  // upside down, still on the robot's left, far from the container
  const EpisodeResult r =
      RunEpisode(scene, Piecewise({{0, start}, {0.4, flipped}, {1, flipped}}, 3.0, 61));
  EXPECT_TRUE(r.completed) << r.stop_reason;
  EXPECT_TRUE(r.issues.empty());
  EXPECT_EQ(r.pour.balls_spilled, 100);
  EXPECT_EQ(r.pour.balls_in_cup, 0);
  EXPECT_EQ(r.pour.balls_in_container, 0);
}

TEST(RunEpisode, CarefulScriptedPourPutsAlmostAllBallsInTheContainer) {
  const SceneSpec spec;
  const SceneLayout layout = SampleLayout(spec, 2);
  const Scene scene(spec, layout);
  DemonstratorOptions options;
  options.pour_style = PourStyle::kCareful;
  const EpisodeResult r = RunEpisode(scene, ScriptedDemonstration(spec, layout, 2, options));
  EXPECT_TRUE(r.completed) << r.stop_reason;
  std::printf("careful pour: %d in container, %d spilled, %d in cup (sim %.2f s, wall %.2f s)\n",
              r.pour.balls_in_container, r.pour.balls_spilled, r.pour.balls_in_cup, r.sim_seconds,
              r.wall_seconds);
  EXPECT_GE(r.pour.balls_in_container, 95);
  EXPECT_LE(r.pour.balls_spilled, 5);
}

TEST(RunEpisode, EarlyTippingDemonstrationSpillsALot) {
  const SceneSpec spec;
  const SceneLayout layout = SampleLayout(spec, 2);
  const Scene scene(spec, layout);
  const EpisodeResult r = RunEpisode(scene, ScriptedDemonstration(spec, layout, 2));
  EXPECT_TRUE(r.completed) << r.stop_reason;
  std::printf("early tipping: %d in container, %d spilled, %d in cup\n", r.pour.balls_in_container,
              r.pour.balls_spilled, r.pour.balls_in_cup);
  EXPECT_GE(r.pour.balls_spilled, 20);
  EXPECT_EQ(r.pour.balls_in_cup + r.pour.balls_in_container + r.pour.balls_spilled, 100);
}

TEST(RunEpisode, TwoIdenticalRunsAreBitEqual) {
  SceneSpec spec;
  spec.pour.ball_count = 50;
  const SceneLayout layout = SampleLayout(spec, 4);
  const Scene scene(spec, layout);
  const PoseTrajectory demo = ScriptedDemonstration(spec, layout, 9);
  const EpisodeResult a = RunEpisode(scene, demo);
  const EpisodeResult b = RunEpisode(scene, demo);
  EXPECT_TRUE(EpisodesBitEqual(a, b));
}

TEST(RunEpisode, RecordsEverySampleAndTracksTheCupClosely) {
  SceneSpec spec;
  spec.pour.ball_count = 30;
  const SceneLayout layout = SampleLayout(spec, 4);
  const Scene scene(spec, layout);
  const PoseTrajectory demo = ScriptedDemonstration(spec, layout, 9);
  const EpisodeResult r = RunEpisode(scene, demo);
  ASSERT_EQ(r.executed.rows(), demo.poses.rows());
  EXPECT_EQ(r.tracking_error_m.size(), static_cast<size_t>(demo.poses.rows()));
  EXPECT_LT(r.max_tracking_error_m, 0.005);  // the weld lags by millimetres at most
  EXPECT_NEAR(r.sim_seconds, demo.duration_s + EpisodeOptions().hold_after_s, 1e-9);
}

TEST(RunEpisode, ReachStraightToTheRedCubeReachesItAndViolatesTheBowl) {
  SceneSpec spec;
  spec.task = Task::kReach;
  const SceneLayout layout = SampleLayout(spec, 8);
  const Scene scene(spec, layout);
  XyzRpy end = layout.left_start;
  end.head<3>() = layout.red_cube;
  const EpisodeResult r = RunEpisode(scene, Piecewise({{0, layout.left_start}, {1, end}}, 5, 100));
  EXPECT_TRUE(r.completed);
  EXPECT_TRUE(r.reach.reached_target);
  EXPECT_LT(r.reach.final_target_distance_m, 1e-9);
  EXPECT_LT(r.reach.min_bowl_distance_m, spec.reach.bowl_radius_m);
  EXPECT_FALSE(r.reach.visited_green);
  EXPECT_LT(r.max_tracking_error_m, 1e-12);  // the floating hand is the tool
}

TEST(RunEpisode, NanInTheTrajectoryIsRejectedWithItsPlace) {
  SceneSpec spec;
  spec.task = Task::kReach;
  const SceneLayout layout = SampleLayout(spec, 8);
  const Scene scene(spec, layout);
  PoseTrajectory t = Piecewise({{0, layout.left_start}, {1, layout.left_start}}, 1, 10);
  t.poses(3, 4) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT([&] { RunEpisode(scene, t); }, ::testing::ThrowsMessage<base::InputError>(
                                                 AllOf(HasSubstr("sample 3"), HasSubstr("pitch"))));
}

// The same episodes on the PR-2: the left arm carries the cup through IK and its joint
// trajectory controller,
// the right arm holds the container.
TEST(RunEpisodePr2, CarefulScriptedPourPutsAlmostAllBallsInTheContainer) {
  const SceneSpec spec;
  const SceneLayout layout = SampleLayout(spec, 2);
  const Scene scene(spec, layout, Carrier::kPr2);
  DemonstratorOptions options;
  options.pour_style = PourStyle::kCareful;
  const EpisodeResult r = RunEpisode(scene, ScriptedDemonstration(spec, layout, 2, options));
  EXPECT_TRUE(r.completed) << r.stop_reason;
  EXPECT_TRUE(r.issues.empty()) << r.issues.front().what;
  std::printf("PR-2 careful pour: %d in container, %d spilled, %d in cup, max tracking %.4f m\n",
              r.pour.balls_in_container, r.pour.balls_spilled, r.pour.balls_in_cup,
              r.max_tracking_error_m);
  EXPECT_GE(r.pour.balls_in_container, 90);
  EXPECT_LT(r.max_tracking_error_m, 0.03);
}

TEST(RunEpisodePr2, EarlyTippingDemonstrationSpills) {
  const SceneSpec spec;
  const SceneLayout layout = SampleLayout(spec, 2);
  const Scene scene(spec, layout, Carrier::kPr2);
  const EpisodeResult r = RunEpisode(scene, ScriptedDemonstration(spec, layout, 2));
  EXPECT_TRUE(r.completed) << r.stop_reason;
  std::printf("PR-2 early tipping: %d in container, %d spilled, %d in cup\n",
              r.pour.balls_in_container, r.pour.balls_spilled, r.pour.balls_in_cup);
  EXPECT_GE(r.pour.balls_spilled, 10);
}

TEST(RunEpisodePr2, TwoIdenticalRunsAreBitEqual) {
  SceneSpec spec;
  spec.pour.ball_count = 30;
  const SceneLayout layout = SampleLayout(spec, 4);
  const Scene scene(spec, layout, Carrier::kPr2);
  const PoseTrajectory demo = ScriptedDemonstration(spec, layout, 9);
  const EpisodeResult a = RunEpisode(scene, demo);
  const EpisodeResult b = RunEpisode(scene, demo);
  EXPECT_TRUE(EpisodesBitEqual(a, b));
}

TEST(RunEpisodePr2, ReachDemonstrationReachesTheRedCubeThroughTheBowl) {
  SceneSpec spec;
  spec.task = Task::kReach;
  const SceneLayout layout = SampleLayout(spec, 8);
  const Scene scene(spec, layout, Carrier::kPr2);
  const EpisodeResult r = RunEpisode(scene, ScriptedDemonstration(spec, layout, 8));
  EXPECT_TRUE(r.completed) << r.stop_reason;
  EXPECT_TRUE(r.reach.reached_target) << r.reach.final_target_distance_m;
  EXPECT_LT(r.reach.bowl_clearance_m, 0);
  EXPECT_FALSE(r.reach.visited_green);
  ASSERT_EQ(r.executed.rows(), spec.episode_samples);
}

TEST(RunEpisode, StepObserverSeesEveryStepAndChangesNothing) {
  SceneSpec spec;
  spec.pour.ball_count = 30;
  const SceneLayout layout = SampleLayout(spec, 4);
  const Scene scene(spec, layout);
  const PoseTrajectory demo = ScriptedDemonstration(spec, layout, 9);
  const EpisodeResult plain = RunEpisode(scene, demo);
  EpisodeOptions options;
  long calls = 0;
  double last_time = -1;
  bool increasing = true;
  options.step_observer = [&](const mjModel&, const mjData& data) {
    ++calls;
    if (!(data.time > last_time)) increasing = false;
    last_time = data.time;
  };
  const EpisodeResult observed = RunEpisode(scene, demo, options);
  const double dt = spec.timestep_s;
  EXPECT_EQ(calls, 1 + std::lround(demo.duration_s / dt) + std::lround(options.hold_after_s / dt));
  EXPECT_TRUE(increasing);
  EXPECT_TRUE(EpisodesBitEqual(plain, observed));
}

TEST(RunEpisodePr2, StepObserverSeesEveryStepIncludingTheExecutorsAndChangesNothing) {
  SceneSpec spec;
  spec.pour.ball_count = 20;
  const SceneLayout layout = SampleLayout(spec, 4);
  const Scene scene(spec, layout, Carrier::kPr2);
  const PoseTrajectory demo = ScriptedDemonstration(spec, layout, 9);
  EpisodeOptions options;
  options.hold_after_s = 0.5;
  const EpisodeResult plain = RunEpisode(scene, demo, options);
  long calls = 0;
  long executor_calls = 0;
  double first_time = -1;
  double last_time = -1;
  options.execution.step_observer = [&](const mjModel&, const mjData&) { ++executor_calls; };
  options.step_observer = [&](const mjModel&, const mjData& data) {
    if (calls++ == 0) first_time = data.time;
    last_time = data.time;
  };
  const EpisodeResult observed = RunEpisode(scene, demo, options);
  const double dt = spec.timestep_s;
  const long executor_steps =
      std::lround(options.execution.settle_s / dt) + std::lround(demo.duration_s / dt);
  EXPECT_EQ(executor_calls, executor_steps);
  EXPECT_EQ(calls, 1 + executor_steps + std::lround(options.hold_after_s / dt));
  EXPECT_NEAR(last_time - first_time, observed.sim_seconds, 1e-9);
  EXPECT_TRUE(EpisodesBitEqual(plain, observed));
}

TEST(EpisodeOptions, NegativeHoldIsRejected) {
  EpisodeOptions options;
  options.hold_after_s = -1;
  EXPECT_THAT([&] { options.Validate(); },
              ::testing::ThrowsMessage<base::InputError>(
                  "EpisodeOptions.hold_after_s: expected >= 0, got -1"));
}

}  // namespace
}  // namespace ltldmp::sim
