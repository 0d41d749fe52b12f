#pragma once
// Task metrics. Pour: every ball is classified by its centre against the interior volumes of
// the cup and of the container, each in its own frame (so a tipped cup still counts what it
// holds). Reach: distances of the executed tool path to the red cube (target), the purple bowl
// (avoid) and the green cube (visit). Pure functions of positions; no MuJoCo stepping here.

#include <mujoco/mujoco.h>

#include <Eigen/Core>

#include "sim/tasks/scene.h"
#include "sim/tasks/scene_spec.h"

namespace ltldmp::sim {

enum class BallPlace { kCup, kContainer, kSpilled };

/// Where a ball centre is. Cup interior (cup frame): radial distance <= inner radius and
/// 0 <= z <= cup height. Container interior (container frame): |x|, |y| <= half the inner size
/// and 0 <= z <= inner height. Anything else is spilled.
BallPlace ClassifyBall(const PourSpec& spec, const Eigen::Vector3d& ball_world,
                       const Eigen::Vector3d& cup_origin, const Eigen::Matrix3d& cup_rotation,
                       const Eigen::Vector3d& container_origin,
                       const Eigen::Matrix3d& container_rotation);

struct PourMetrics {
  int balls_total = 0;
  int balls_in_container = 0;
  int balls_spilled = 0;  // neither in the cup nor in the container
  int balls_in_cup = 0;
};

/// Classifies every ball of a pour scene in `data` (positions as of the last mj_forward/step).
PourMetrics MeasurePour(const Scene& scene, const mjData& data);

struct ReachMetrics {
  double final_target_distance_m = 0;  // tool to red cube centre at the end
  bool reached_target = false;         // final_target_distance_m < spec.reach_tolerance_m
  double min_bowl_distance_m = 0;      // closest approach of the tool to the bowl's centre
  double bowl_clearance_m = 0;         // min_bowl_distance_m - bowl radius (< 0: inside)
  double min_green_distance_m = 0;     // closest approach to the green cube's centre
  bool visited_green = false;          // min_green_distance_m < spec.reach_tolerance_m
};

/// Reach metrics of a tool path: `tool_positions` is N x 3 (N >= 1), positions in the torso
/// frame, in time order (the last row is the end). Throws std::invalid_argument for a bad shape.
ReachMetrics MeasureReach(const ReachSpec& spec, const SceneLayout& layout,
                          const Eigen::MatrixXd& tool_positions);

}  // namespace ltldmp::sim
