#include "sim/tasks/metrics.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace ltldmp::sim {
namespace {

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
  EXPECT_THROW(MeasureReach(ReachSpec(), ReachLayout(), Eigen::MatrixXd(4, 2)),
               std::invalid_argument);
}

}  // namespace
}  // namespace ltldmp::sim
