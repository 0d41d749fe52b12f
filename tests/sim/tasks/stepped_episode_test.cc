#include "sim/tasks/stepped_episode.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "base/input_error.h"
#include "sim/tasks/demonstrator.h"
#include "sim/tasks/episode.h"

namespace ltldmp::sim {
namespace {

using ::testing::HasSubstr;

// Every qpos and qvel of the state, to compare runs bit for bit.
std::vector<double> State(const mjModel& m, const mjData& d) {
  std::vector<double> state(d.qpos, d.qpos + m.nq);
  state.insert(state.end(), d.qvel, d.qvel + m.nv);
  return state;
}

std::vector<double> SteppedRun(const Scene& scene, const PoseTrajectory& plan, int steps,
                               SteppedEpisode& episode) {
  episode.Reset();
  for (int k = 1; k <= steps; ++k) {
    const StepOutcome outcome = episode.Step(plan.poses.row(k).transpose());
    EXPECT_TRUE(outcome.ok) << outcome.stop_reason;
  }
  return State(scene.model(), episode.data());
}

TEST(SteppedEpisode, SameTargetsGiveBitIdenticalStatesAlsoAfterReset) {
  SceneSpec spec;
  spec.pour.ball_count = 20;
  const SceneLayout layout = SampleLayout(spec, 4);
  for (const Carrier carrier : {Carrier::kPr2, Carrier::kFloatingHands}) {
    const Scene scene(spec, layout, carrier);
    const PoseTrajectory demo = ScriptedDemonstration(spec, layout, 4);
    SteppedEpisode a(scene);
    SteppedEpisode b(scene);
    const std::vector<double> first = SteppedRun(scene, demo, 10, a);
    EXPECT_EQ(first, SteppedRun(scene, demo, 10, a));  // after Reset
    EXPECT_EQ(first, SteppedRun(scene, demo, 10, b));  // another episode of the scene
    EXPECT_EQ(a.steps(), 10);
    EXPECT_NEAR(a.time_s(), 10 * 0.05, 1e-12);
  }
}

TEST(SteppedEpisode, HoldingTheStartPoseKeepsTheBallsInTheCup) {
  SceneSpec spec;
  spec.pour.ball_count = 30;
  const SceneLayout layout = SampleLayout(spec, 2);
  for (const Carrier carrier : {Carrier::kPr2, Carrier::kFloatingHands}) {
    const Scene scene(spec, layout, carrier);
    SteppedEpisode episode(scene);
    episode.Reset();
    EXPECT_EQ(episode.Pour().balls_in_cup, 30);
    for (int k = 0; k < 10; ++k) {
      const StepOutcome outcome = episode.Step(layout.left_start);
      ASSERT_TRUE(outcome.ok) << outcome.stop_reason;
      EXPECT_LT(outcome.tracking_error_m, 0.002);
    }
    EXPECT_EQ(episode.Pour().balls_in_cup, 30);
    EXPECT_LT((episode.ToolPose().head<3>() - layout.left_start.head<3>()).norm(), 0.002);
  }
}

TEST(SteppedEpisode, SteppingTheDemonstrationFollowsRunEpisodeClosely) {
  // Not bit-equal (RunEpisode's spline looks ahead over the whole plan), but the tool path
  // and the reach metrics agree to millimetres.
  SceneSpec spec;
  spec.task = Task::kReach;
  const SceneLayout layout = SampleLayout(spec, 3);
  const Scene scene(spec, layout, Carrier::kPr2);
  const PoseTrajectory demo = ScriptedDemonstration(spec, layout, 3);
  const EpisodeResult planned = RunEpisode(scene, demo);
  SteppedEpisode episode(scene);
  episode.Reset();
  for (Eigen::Index k = 1; k < demo.poses.rows(); ++k) {
    const StepOutcome outcome = episode.Step(demo.poses.row(k).transpose());
    ASSERT_TRUE(outcome.ok) << outcome.stop_reason;
    EXPECT_LT((outcome.tool.head<3>() - planned.executed.row(k).head<3>().transpose()).norm(), 0.01)
        << "step " << k;
  }
  const ReachMetrics reach = episode.Reach();
  EXPECT_NEAR(reach.final_target_distance_m, planned.reach.final_target_distance_m, 0.003);
  EXPECT_NEAR(reach.min_bowl_distance_m, planned.reach.min_bowl_distance_m, 0.003);
  EXPECT_EQ(reach.reached_target, planned.reach.reached_target);
}

TEST(SteppedEpisode, ControlPeriodIsAWholeNumberOfPhysicsSteps) {
  SceneSpec spec;
  spec.task = Task::kReach;
  const Scene scene(spec, SampleLayout(spec, 0));
  EXPECT_EQ(SteppedEpisode(scene).physics_steps_per_step(), 25);  // 5 s / 99 samples, 2 ms
  SteppedEpisodeOptions options;
  options.control_period_s = 0.012;
  const SteppedEpisode episode(scene, options);
  EXPECT_EQ(episode.physics_steps_per_step(), 6);
  EXPECT_NEAR(episode.control_period_s(), 0.012, 1e-15);
  // Not a multiple of the 2 ms step: refused, with the nearest multiples.
  for (const auto& [period, nearest] :
       {std::pair{0.011, "nearest: 0.01 or 0.012 s"}, std::pair{0.001, "nearest: 0.002 s"}}) {
    options.control_period_s = period;
    try {
      SteppedEpisode bad(scene, options);
      FAIL() << "no exception for " << period;
    } catch (const base::InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("control_period_s: expected a whole multiple of the "
                                      "scene's physics step (timestep_s 0.002 s)"));
      EXPECT_THAT(e.what(), HasSubstr(nearest));
    }
  }
}

TEST(SteppedEpisode, LivePourSaysWhenTheBallsHaveSettled) {
  SceneSpec spec;
  spec.pour.ball_count = 20;
  const SceneLayout layout = SampleLayout(spec, 1);
  const Scene scene(spec, layout, Carrier::kFloatingHands);
  SteppedEpisode episode(scene);
  episode.Reset();
  LivePourMetrics live = episode.LivePour();
  EXPECT_EQ(live.balls_in_cup, 20);
  EXPECT_EQ(live.balls_in_flight, 0);
  // Turn the cup upside down over the container and hold it: balls fly, then none is left in
  // the cup or in the air.
  bool saw_flight = false;
  for (int k = 0; k < 80; ++k) {
    XyzRpy target = layout.left_start;
    target(3) = spec.pour.pour_roll_rad * std::min(1.0, (k + 1) / 10.0);
    const StepOutcome outcome = episode.Step(target);
    ASSERT_TRUE(outcome.ok) << outcome.stop_reason;
    EXPECT_TRUE(outcome.ik_converged);  // floating hands
    live = episode.LivePour();
    saw_flight = saw_flight || live.balls_in_flight > 0;
    const PourMetrics settled = episode.Pour();
    EXPECT_EQ(live.balls_in_flight + live.balls_spilled, settled.balls_spilled);
    EXPECT_EQ(live.balls_in_cup, settled.balls_in_cup);
  }
  EXPECT_TRUE(saw_flight);
  EXPECT_EQ(live.balls_in_cup, 0);
  EXPECT_EQ(live.balls_in_flight, 0);
}

TEST(SteppedEpisode, IkFailureIsFlaggedInTheOutcome) {
  SceneSpec spec;
  spec.task = Task::kReach;
  const SceneLayout layout = SampleLayout(spec, 0);
  const Scene scene(spec, layout, Carrier::kPr2);
  SteppedEpisode episode(scene);
  episode.Reset();
  EXPECT_TRUE(episode.Step(layout.left_start).ik_converged);
  XyzRpy far = layout.left_start;
  far(0) += 3.0;  // 3 m out: beyond the arm's reach
  const StepOutcome outcome = episode.Step(far);
  EXPECT_FALSE(outcome.ik_converged);
  ASSERT_FALSE(outcome.issues.empty());
}

TEST(SteppedEpisode, BadUseIsReportedWithItsReason) {
  SceneSpec spec;
  spec.task = Task::kReach;
  const SceneLayout layout = SampleLayout(spec, 0);
  const Scene scene(spec, layout);
  SteppedEpisodeOptions options;
  options.control_period_s = -1;
  try {
    SteppedEpisode bad(scene, options);
    FAIL() << "no exception";
  } catch (const base::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("SteppedEpisodeOptions.control_period_s: expected >= 0 s"));
  }
  SteppedEpisode episode(scene);
  try {
    episode.Step(layout.left_start);
    FAIL() << "no exception";
  } catch (const base::UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("call Reset() first"));
  }
  episode.Reset();
  XyzRpy nan = layout.left_start;
  nan(2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(episode.Step(nan), base::InputError);
  EXPECT_DEATH(episode.Pour(), "scene_.spec\\(\\).task == Task::kPour");  // a reach scene
}

TEST(SteppedEpisode, ResetThatFailsLeavesTheEpisodeAsItWas) {
  SceneSpec spec;
  spec.task = Task::kReach;
  SceneLayout layout = SampleLayout(spec, 0);
  layout.left_start(0) += 1.0;  // a metre further ahead: out of the left arm's reach
  const Scene scene(spec, layout, Carrier::kPr2);
  SteppedEpisode episode(scene);
  try {
    episode.Reset();
    FAIL() << "no exception";
  } catch (const MujocoError& e) {
    EXPECT_THAT(e.what(), HasSubstr("left arm cannot reach the start pose"));
  }
  // Still waiting for its first Reset: nothing of the failed one was kept.
  EXPECT_EQ(episode.steps(), 0);
  EXPECT_FALSE(episode.stopped());
  EXPECT_THROW(episode.data(), base::UsageError);
  EXPECT_FALSE(episode.has_state());
  try {
    episode.Step(layout.left_start);
    FAIL() << "no exception";
  } catch (const base::UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("call Reset() first"));
  }
}

}  // namespace
}  // namespace ltldmp::sim
