#include "sim/tasks/metrics.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>

#include "base/input_error.h"
#include "tests/support/place_ball.h"

namespace ltldmp::sim {
namespace {

using ::ltldmp::test::PlaceBall;

const Eigen::Matrix3d kId = Eigen::Matrix3d::Identity();

TEST(ClassifyBall, UsesTheInteriorVolumesInTheirOwnFrames) {
  const PourSpec spec;  // cup r 0.045 h 0.11; container 0.22 x 0.22 x 0.1
  const Eigen::Vector3d cup(0, 0, 1), box(1, 0, 0.5);
  EXPECT_EQ(ClassifyBall(spec, Eigen::Vector3d(0.01, 0, 1.02), cup, kId, box, kId),
            BallPlace::kCup);
  EXPECT_EQ(ClassifyBall(spec, Eigen::Vector3d(1.1, -0.1, 0.55), cup, kId, box, kId),
            BallPlace::kContainer);
  EXPECT_EQ(ClassifyBall(spec, Eigen::Vector3d(0.5, 0, 0.01), cup, kId, box, kId),
            BallPlace::kSpilled);
  EXPECT_EQ(ClassifyBall(spec, Eigen::Vector3d(0, 0, 1.2), cup, kId, box, kId),
            BallPlace::kSpilled);  // above the rim
  // Cup tipped by 90 degrees about x: its axis points along -y; a ball 5 cm along the axis is
  // still inside, one 5 cm above the cup origin in world is outside.
  const Eigen::Matrix3d tipped =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_EQ(ClassifyBall(spec, Eigen::Vector3d(0, -0.05, 1), cup, tipped, box, kId),
            BallPlace::kCup);
  EXPECT_EQ(ClassifyBall(spec, Eigen::Vector3d(0, 0, 1.05), cup, tipped, box, kId),
            BallPlace::kSpilled);
}

TEST(ClassifyBallState, BallOutsideIsInFlightWhileItMayStillGoIn) {
  const PourSpec spec;  // cup r 0.045 h 0.11; container 0.22 x 0.22 x 0.1; balls r 0.0075
  const Eigen::Vector3d cup(0, 0, 1), box(1, 0, 0.5);  // the rim is at z = 0.6
  const Eigen::Vector3d still = Eigen::Vector3d::Zero(), falling(0.1, 0, -1.5);
  auto state = [&](const Eigen::Vector3d& ball, const Eigen::Vector3d& velocity) {
    return ClassifyBallState(spec, ball, velocity, cup, kId, box, kId);
  };
  // In the cup and in the container, however they move.
  for (const Eigen::Vector3d& v : {still, falling}) {
    EXPECT_EQ(state(Eigen::Vector3d(0.01, 0, 1.02), v), BallState::kCup);
    EXPECT_EQ(state(Eigen::Vector3d(1.1, -0.1, 0.55), v), BallState::kContainer);
  }
  // Falling above the rim, between cup and container or beside the container: in flight.
  EXPECT_EQ(state(Eigen::Vector3d(0.5, 0, 0.8), falling), BallState::kInFlight);
  EXPECT_EQ(state(Eigen::Vector3d(1.3, 0, 0.61), falling), BallState::kInFlight);
  // Below the rim beside the container, falling or lying on the floor (z = its radius),
  // rolling or not: spilled.
  EXPECT_EQ(state(Eigen::Vector3d(1.3, 0, 0.59), falling), BallState::kSpilled);
  EXPECT_EQ(state(Eigen::Vector3d(1.5, 0.5, 0.0075), still), BallState::kSpilled);
  EXPECT_EQ(state(Eigen::Vector3d(1.5, 0.5, 0.0075), Eigen::Vector3d(0.3, 0, 0)),
            BallState::kSpilled);
  // Under the container: spilled.
  EXPECT_EQ(state(Eigen::Vector3d(1, 0, 0.4), falling), BallState::kSpilled);
  // At rest above the rim (perched on a wall): spilled; just moving: in flight.
  const Eigen::Vector3d creeping(0, 0, 1.5 * kBallRestSpeedMps);
  EXPECT_EQ(state(Eigen::Vector3d(1.12, 0, 0.61), still), BallState::kSpilled);
  EXPECT_EQ(state(Eigen::Vector3d(1.12, 0, 0.61), 0.5 * creeping), BallState::kSpilled);
  EXPECT_EQ(state(Eigen::Vector3d(1.12, 0, 0.61), creeping), BallState::kInFlight);
  // Sloshing just over the cup's lip (within a ball diameter), even below the rim: in flight;
  // further out below the rim: spilled.
  const Eigen::Vector3d low_cup(0, 0, 0.45);  // its lip at z = 0.56, below the rim
  auto near_low_cup = [&](const Eigen::Vector3d& ball) {
    return ClassifyBallState(spec, ball, falling, low_cup, kId, box, kId);
  };
  EXPECT_EQ(near_low_cup(Eigen::Vector3d(0, 0, 0.45 + 0.11 + 0.01)), BallState::kInFlight);
  EXPECT_EQ(near_low_cup(Eigen::Vector3d(0.055, 0, 0.5)), BallState::kInFlight);
  EXPECT_EQ(near_low_cup(Eigen::Vector3d(0, 0, 0.45 + 0.11 + 0.02)), BallState::kSpilled);
  EXPECT_EQ(near_low_cup(Eigen::Vector3d(0.065, 0, 0.5)), BallState::kSpilled);
}

// A pour scene (floating hands, `balls` balls) in its initial state: every ball in the cup.
struct SettledPour {
  SceneSpec spec;
  std::unique_ptr<Scene> scene;
  MjDataPtr data;
  explicit SettledPour(int balls) {
    spec.pour.ball_count = balls;
    spec.pour.settle_s = 0.2;
    scene = std::make_unique<Scene>(spec, SampleLayout(spec, 0), Carrier::kFloatingHands);
    data = scene->MakeInitialState();
  }
  Eigen::Vector3d ContainerBottom() const {
    return Eigen::Map<const Eigen::Vector3d>(data->xpos + 3 * scene->container_body());
  }
};

TEST(MeasureLivePour, TellsFallingFromLyingOutsideFromPouredFromLeft) {
  SettledPour pour(5);
  const Scene& scene = *pour.scene;
  mjData& d = *pour.data;
  mj_forward(&scene.model(), &d);
  const double r = pour.spec.pour.ball_radius_m;
  const Eigen::Vector3d bottom = pour.ContainerBottom();
  const double rim = bottom.z() + pour.spec.pour.container_inner_size.z();
  const Eigen::Vector3d still = Eigen::Vector3d::Zero();
  // Ball 0 stays in the cup. Ball 1 lies in the container.
  PlaceBall(scene, d, 1, bottom + Eigen::Vector3d(0.05, 0.05, r), still);
  // Ball 2 lies on the floor far from everything; ball 3 rolls there. Both are spilled.
  PlaceBall(scene, d, 2, Eigen::Vector3d(1.5, 1.0, r - 1e-4), still);
  PlaceBall(scene, d, 3, Eigen::Vector3d(1.5, 1.2, r - 1e-4), Eigen::Vector3d(0.3, 0, 0));
  // Ball 4 falls 0.3 m above the container's rim, beside it: in flight.
  const Eigen::Vector3d beside = bottom + Eigen::Vector3d(0.3, 0, 0);
  PlaceBall(scene, d, 4, Eigen::Vector3d(beside.x(), beside.y(), rim + 0.3),
            Eigen::Vector3d(0, 0, -1.5));
  mj_forward(&scene.model(), &d);

  const LivePourMetrics live = MeasureLivePour(scene, d);
  EXPECT_EQ(live.balls_total, 5);
  EXPECT_EQ(live.balls_in_cup, 1);
  EXPECT_EQ(live.balls_in_container, 1);
  EXPECT_EQ(live.balls_spilled, 2);
  EXPECT_EQ(live.balls_in_flight, 1);
  // The result's count takes the falling ball for spilled.
  EXPECT_EQ(MeasurePour(scene, d).balls_spilled, 3);

  // Past the rim it can no longer get in; stopped in the air it is going nowhere.
  PlaceBall(scene, d, 4, Eigen::Vector3d(beside.x(), beside.y(), rim - 0.01),
            Eigen::Vector3d(0, 0, -1.5));
  mj_forward(&scene.model(), &d);
  EXPECT_EQ(MeasureLivePour(scene, d).balls_in_flight, 0);
  PlaceBall(scene, d, 4, Eigen::Vector3d(beside.x(), beside.y(), rim + 0.3), still);
  mj_forward(&scene.model(), &d);
  EXPECT_EQ(MeasureLivePour(scene, d).balls_in_flight, 0);
}

TEST(MeasureLivePour, SplitsMeasurePoursSpilledAndKeepsItsOtherCounts) {
  // Random states: balls anywhere around the cup and the container, at random speeds.
  SettledPour pour(20);
  const Scene& scene = *pour.scene;
  mjData& d = *pour.data;
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> offset(-0.3, 0.3), speed(-1.0, 1.0), coin(0, 1);
  constexpr int kNumTrials = 20;
  int in_flight = 0, spilled = 0;
  for (int trial = 0; trial < kNumTrials; ++trial) {
    for (int i = 0; i < 20; ++i) {
      const Eigen::Vector3d around =
          coin(random) < 0.5 ? pour.ContainerBottom() : Eigen::Vector3d(1.0, 0.5, 0.2);
      Eigen::Vector3d p = around + Eigen::Vector3d(offset(random), offset(random), offset(random));
      p.z() = std::max(p.z(), 0.0);
      const Eigen::Vector3d v = coin(random) < 0.3
                                    ? Eigen::Vector3d::Zero()
                                    : Eigen::Vector3d(speed(random), speed(random), speed(random));
      PlaceBall(scene, d, i, p, v);
    }
    mj_forward(&scene.model(), &d);
    const PourMetrics final_count = MeasurePour(scene, d);
    const LivePourMetrics live = MeasureLivePour(scene, d);
    EXPECT_EQ(live.balls_total, final_count.balls_total);
    EXPECT_EQ(live.balls_in_cup, final_count.balls_in_cup);
    EXPECT_EQ(live.balls_in_container, final_count.balls_in_container);
    EXPECT_EQ(live.balls_in_flight + live.balls_spilled, final_count.balls_spilled);
    in_flight += live.balls_in_flight;
    spilled += live.balls_spilled;
  }
  EXPECT_GT(in_flight, 0);  // the cases were mixed
  EXPECT_GT(spilled, 0);
}

TEST(MeasureLivePour, ReachSceneIsRejected) {
  SceneSpec spec;
  spec.task = Task::kReach;
  const Scene scene(spec, SampleLayout(spec, 0));
  MjDataPtr data = scene.MakeInitialState();
  try {
    MeasureLivePour(scene, *data);
    FAIL() << "no exception";
  } catch (const base::InputError& e) {
    EXPECT_STREQ(e.what(), "MeasureLivePour: expected a pour scene, got a reach scene");
  }
}

SceneLayout ReachLayout() {
  SceneLayout layout;
  layout.red_cube = Eigen::Vector3d(1, 0, 0);
  layout.bowl = Eigen::Vector3d(0.5, 0, 0);
  layout.green_cube = Eigen::Vector3d(0.5, 0.5, 0);
  return layout;
}

Eigen::MatrixXd Line(const Eigen::Vector3d& a, const Eigen::Vector3d& b, int n) {
  Eigen::MatrixXd path(n, 3);
  for (int i = 0; i < n; ++i) path.row(i) = (a + (b - a) * i / (n - 1.0)).transpose();
  return path;
}

TEST(MeasureReach, StraightLineThroughTheBowlViolatesItsClearance) {
  const ReachSpec spec;  // bowl radius 0.08, tolerance 0.02
  const ReachMetrics m = MeasureReach(
      spec, ReachLayout(), Line(Eigen::Vector3d(0, 0.01, 0), Eigen::Vector3d(1, 0, 0), 101));
  EXPECT_LT(m.min_bowl_distance_m, spec.bowl_radius_m);
  EXPECT_NEAR(m.min_bowl_distance_m, 0.005, 1e-3);
  EXPECT_LT(m.bowl_clearance_m, 0);
  EXPECT_TRUE(m.reached_target);
  EXPECT_EQ(m.final_target_distance_m, 0);
  EXPECT_NEAR(m.min_green_distance_m, 0.495, 1e-2);
  EXPECT_FALSE(m.visited_green);
}

TEST(MeasureReach, DetourThroughTheGreenCubeKeepsClearAndVisits) {
  const ReachSpec spec;
  Eigen::MatrixXd path(3, 3);
  path << 0, 0, 0, 0.5, 0.51, 0, 1, 0.05, 0;
  const ReachMetrics m = MeasureReach(spec, ReachLayout(), path);
  EXPECT_GT(m.bowl_clearance_m, 0);
  EXPECT_TRUE(m.visited_green);
  EXPECT_NEAR(m.final_target_distance_m, 0.05, 1e-12);
  EXPECT_FALSE(m.reached_target);  // 5 cm > 2 cm
}

TEST(MeasureReach, BadShapeIsReported) {
  EXPECT_THROW(MeasureReach(ReachSpec(), ReachLayout(), Eigen::MatrixXd(4, 2)), base::InputError);
}

}  // namespace
}  // namespace ltldmp::sim
