#pragma once
// Task metrics. Pour: every ball is classified by its centre against the interior volumes of
// the cup and of the container, each in its own frame (so a tipped cup still counts what it
// holds); while an episode runs, a ball outside both is told apart as in flight or spilled
// (MeasureLivePour, the video's running counts). Reach: distances of the executed tool path to the
// red cube (target), the purple bowl (avoid) and the green cube (visit). Pure functions of
// positions (and, for in flight, velocities); no MuJoCo stepping here.

#include <mujoco/mujoco.h>

#include <Eigen/Core>

#include "base/input_error.h"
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

/// Where a ball is while an episode runs. A ball outside the cup and the container
/// (BallPlace::kSpilled) is in flight while it may still end up in one of them and is moving:
/// above the container's rim (falling from the cup's lip towards the container, flying past it)
/// or at the cup's lip (within one ball diameter of the cup's interior: sloshing out of the cup,
/// it may fall back in). Otherwise it is spilled: below the rim away from the cup (beside or
/// under the container; the contacts are critically damped, so nothing bounces back up over
/// the rim), or at rest (perched on the container's wall, the robot or the cup's outside). So a
/// ball that misses the container counts as spilled from the moment it drops past the rim,
/// before it lands; the episode's result (MeasurePour after the hold) counts every ball outside
/// as spilled, and by then every ball is below the rim or at rest.
///
/// Not contacts: a ball rolling on the floor leaves and touches it every few milliseconds (it
/// hovers within 1.5 mm of it), and so does one sliding down the container's outside, so a
/// "has landed" test by contact flickers between in flight and spilled.
enum class BallState { kCup, kContainer, kInFlight, kSpilled };

/// Speed of a ball's centre below which a ball outside is at rest (m/s). Balls leave a tipping
/// cup at 0.25 m/s and more; the slowest one in flight in 30 scripted pours (seeds 0-9 tip-early
/// on both carriers, 0-4 careful) moved at 0.047 m/s; a ball lying still moves far slower.
inline constexpr double kBallRestSpeedMps = 0.02;

/// Where a ball is and where it can still go (see BallState): ClassifyBall's place from the
/// same arguments, then for a ball outside both its height above the container's rim (in the
/// container frame), its distance from the cup's interior (in the cup frame) and its speed
/// (`ball_velocity`, world frame, m/s).
BallState ClassifyBallState(const PourSpec& spec, const Eigen::Vector3d& ball_world,
                            const Eigen::Vector3d& ball_velocity, const Eigen::Vector3d& cup_origin,
                            const Eigen::Matrix3d& cup_rotation,
                            const Eigen::Vector3d& container_origin,
                            const Eigen::Matrix3d& container_rotation);

struct LivePourMetrics {
  int balls_total = 0;
  int balls_in_container = 0;
  int balls_in_cup = 0;
  int balls_in_flight = 0;  // outside, moving, above the rim or at the cup's lip
  int balls_spilled = 0;    // outside, below the rim away from the cup, or at rest
};

/// Classifies every ball of a pour scene in `data` (ClassifyBallState): positions and
/// velocities as of the last mj_step / mj_forward.
/// balls_in_flight + balls_spilled is MeasurePour's balls_spilled of the same state; the other
/// counts are MeasurePour's. Throws base::InputError for a reach scene.
LivePourMetrics MeasureLivePour(const Scene& scene, const mjData& data);

struct ReachMetrics {
  double final_target_distance_m = 0;  // tool to red cube centre at the end
  bool reached_target = false;         // final_target_distance_m < spec.reach_tolerance_m
  double min_bowl_distance_m = 0;      // closest approach of the tool to the bowl's centre
  double bowl_clearance_m = 0;         // min_bowl_distance_m - bowl radius (< 0: inside)
  double min_green_distance_m = 0;     // closest approach to the green cube's centre
  bool visited_green = false;          // min_green_distance_m < spec.reach_tolerance_m
};

/// Reach metrics of a tool path: `tool_positions` is N x 3 (N >= 1), positions in the torso
/// frame, in time order (the last row is the end). Throws base::InputError for a bad shape.
ReachMetrics MeasureReach(const ReachSpec& spec, const SceneLayout& layout,
                          const Eigen::MatrixXd& tool_positions);

}  // namespace ltldmp::sim
