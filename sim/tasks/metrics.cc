#include "sim/tasks/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "base/input_error.h"

namespace ltldmp::sim {
namespace {

Eigen::Vector3d BodyPosition(const mjData& data, int body) {
  return Eigen::Map<const Eigen::Vector3d>(data.xpos + 3 * body);
}

Eigen::Matrix3d BodyRotation(const mjData& data, int body) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data.xmat + 9 * body);
}

}  // namespace

BallPlace ClassifyBall(const PourSpec& spec, const Eigen::Vector3d& ball_world,
                       const Eigen::Vector3d& cup_origin, const Eigen::Matrix3d& cup_rotation,
                       const Eigen::Vector3d& container_origin,
                       const Eigen::Matrix3d& container_rotation) {
  const Eigen::Vector3d in_cup = cup_rotation.transpose() * (ball_world - cup_origin);
  if (std::hypot(in_cup.x(), in_cup.y()) <= spec.cup_inner_radius_m && in_cup.z() >= 0 &&
      in_cup.z() <= spec.cup_height_m) {
    return BallPlace::kCup;
  }
  const Eigen::Vector3d in_box = container_rotation.transpose() * (ball_world - container_origin);
  const Eigen::Vector3d& size = spec.container_inner_size;
  if (std::abs(in_box.x()) <= size.x() / 2 && std::abs(in_box.y()) <= size.y() / 2 &&
      in_box.z() >= 0 && in_box.z() <= size.z()) {
    return BallPlace::kContainer;
  }
  return BallPlace::kSpilled;
}

PourMetrics MeasurePour(const Scene& scene, const mjData& data) {
  if (scene.spec().task != Task::kPour) {
    throw base::InputError("MeasurePour: expected a pour scene, got a " +
                           TaskName(scene.spec().task) + " scene");
  }
  // The live classification refines kSpilled only (ClassifyBallState), so its in-flight and
  // spilled balls together are the balls outside the cup and the container.
  const LivePourMetrics live = MeasureLivePour(scene, data);
  PourMetrics metrics;
  metrics.balls_total = live.balls_total;
  metrics.balls_in_container = live.balls_in_container;
  metrics.balls_in_cup = live.balls_in_cup;
  metrics.balls_spilled = live.balls_in_flight + live.balls_spilled;
  return metrics;
}

BallState ClassifyBallState(const PourSpec& spec, const Eigen::Vector3d& ball_world,
                            const Eigen::Vector3d& ball_velocity, const Eigen::Vector3d& cup_origin,
                            const Eigen::Matrix3d& cup_rotation,
                            const Eigen::Vector3d& container_origin,
                            const Eigen::Matrix3d& container_rotation) {
  switch (ClassifyBall(spec, ball_world, cup_origin, cup_rotation, container_origin,
                       container_rotation)) {
    case BallPlace::kCup:
      return BallState::kCup;
    case BallPlace::kContainer:
      return BallState::kContainer;
    case BallPlace::kSpilled:
      break;
  }
  if (ball_velocity.norm() < kBallRestSpeedMps) return BallState::kSpilled;
  const Eigen::Vector3d in_box = container_rotation.transpose() * (ball_world - container_origin);
  if (in_box.z() >= spec.container_inner_size.z()) return BallState::kInFlight;
  const Eigen::Vector3d in_cup = cup_rotation.transpose() * (ball_world - cup_origin);
  const double diameter = 2 * spec.ball_radius_m;
  const bool at_lip = std::hypot(in_cup.x(), in_cup.y()) <= spec.cup_inner_radius_m + diameter &&
                      in_cup.z() >= -diameter && in_cup.z() <= spec.cup_height_m + diameter;
  return at_lip ? BallState::kInFlight : BallState::kSpilled;
}

LivePourMetrics MeasureLivePour(const Scene& scene, const mjData& data) {
  if (scene.spec().task != Task::kPour) {
    throw base::InputError("MeasureLivePour: expected a pour scene, got a " +
                           TaskName(scene.spec().task) + " scene");
  }
  const mjModel& m = scene.model();
  Eigen::Vector3d cup_origin;
  Eigen::Matrix3d cup_rotation;
  scene.CupFrame(data, cup_origin, cup_rotation);
  const Eigen::Vector3d container_origin = BodyPosition(data, scene.container_body());
  const Eigen::Matrix3d container_rotation = BodyRotation(data, scene.container_body());
  LivePourMetrics metrics;
  for (int body : scene.ball_bodies()) {
    ++metrics.balls_total;
    // A ball's free joint: its first three dofs are the centre's linear velocity (world frame).
    const int dof = m.jnt_dofadr[m.body_jntadr[body]];
    const Eigen::Vector3d velocity = Eigen::Map<const Eigen::Vector3d>(data.qvel + dof);
    switch (ClassifyBallState(scene.spec().pour, BodyPosition(data, body), velocity, cup_origin,
                              cup_rotation, container_origin, container_rotation)) {
      case BallState::kCup:
        ++metrics.balls_in_cup;
        break;
      case BallState::kContainer:
        ++metrics.balls_in_container;
        break;
      case BallState::kInFlight:
        ++metrics.balls_in_flight;
        break;
      case BallState::kSpilled:
        ++metrics.balls_spilled;
        break;
    }
  }
  return metrics;
}

ReachMetrics MeasureReach(const ReachSpec& spec, const SceneLayout& layout,
                          const Eigen::MatrixXd& tool_positions) {
  if (tool_positions.cols() != 3 || tool_positions.rows() < 1) {
    throw base::InputError("MeasureReach tool_positions: expected N x 3 with N >= 1, got " +
                           std::to_string(tool_positions.rows()) + " x " +
                           std::to_string(tool_positions.cols()));
  }
  ReachMetrics metrics;
  metrics.min_bowl_distance_m = std::numeric_limits<double>::infinity();
  metrics.min_green_distance_m = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < tool_positions.rows(); ++i) {
    const Eigen::Vector3d p = tool_positions.row(i).transpose();
    metrics.min_bowl_distance_m = std::min(metrics.min_bowl_distance_m, (p - layout.bowl).norm());
    metrics.min_green_distance_m =
        std::min(metrics.min_green_distance_m, (p - layout.green_cube).norm());
  }
  const Eigen::Vector3d end = tool_positions.row(tool_positions.rows() - 1).transpose();
  metrics.final_target_distance_m = (end - layout.red_cube).norm();
  metrics.reached_target = metrics.final_target_distance_m < spec.reach_tolerance_m;
  metrics.bowl_clearance_m = metrics.min_bowl_distance_m - spec.bowl_radius_m;
  metrics.visited_green = metrics.min_green_distance_m < spec.reach_tolerance_m;
  return metrics;
}

}  // namespace ltldmp::sim
