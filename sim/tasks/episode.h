#pragma once
// One run of a trajectory in a scene: the scene's initial state (balls settled in the cup), the
// trajectory executed, a hold at the last pose while flying balls land, then the task metrics.
// A Scene describes; RunEpisode produces an EpisodeResult. Same scene, trajectory and options:
// bit-identical metrics and executed path (only the wall-clock fields differ).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "sim/robot/execute.h"
#include "sim/tasks/metrics.h"
#include "sim/tasks/scene.h"

namespace ltldmp::sim {

struct EpisodeOptions {
  /// Time the last pose is held after the trajectory ends, before the metrics (s, >= 0).
  double hold_after_s = 1.0;
  /// How the PR-2 executes the trajectory (Carrier::kPr2; the arm is always the left one).
  /// execution.timing applies to both carriers: retimed, floating hands follow the s(t) the
  /// PR-2's retiming gives for the same trajectory in the same layout (RetimeTrajectory from
  /// the arms' start pose), so both carriers run the same timing and differ only in the body.
  ExecutionOptions execution;
  /// If set, called once for the initial state and after every physics step of the trajectory
  /// and of the hold (with the PR-2 also of the executor's settling, through
  /// execution.step_observer, which is called too if set), e.g. to grab video frames. It only
  /// sees const data: metrics and executed path are bit-identical with and without it.
  StepObserver step_observer;
  /// Throws base::InputError naming the bad field.
  void Validate() const;
};

/// Something that went wrong at a trajectory sample (e.g. a MuJoCo warning).
struct EpisodeIssue {
  int sample = 0;
  std::string what;
};

struct EpisodeResult {
  /// False if the run stopped early (stop_reason says why); the metrics then describe the
  /// state where it stopped.
  bool completed = false;
  std::string stop_reason;
  /// Executed tool poses, torso frame, K + 1 x 6 (rows up to the stop): at the plan's sample
  /// period in executed time until the path has ended (ExecutionResult::executed; K = T - 1
  /// as planned, K >= T - 1 retimed).
  Eigen::MatrixXd executed;
  /// The motion ran to its end (every executed sample recorded), even if the hold after it
  /// stopped; only then is `executed` the whole executed path.
  bool motion_completed = false;
  /// The plan time (path parameter, s) commanded at each executed sample.
  std::vector<double> path_time_s;
  double planned_duration_s = 0;   ///< the trajectory's duration (s)
  double executed_duration_s = 0;  ///< how long the (retimed) motion took (s)
  /// PR-2: largest |motor torque| / effort limit the controller asked for (1 = at the limit).
  double peak_effort_ratio = 0;
  /// Distance between commanded and executed tool position per executed sample (m).
  std::vector<double> tracking_error_m;
  double max_tracking_error_m = 0;
  /// PR-2: physics steps in which the arm's controller asked more than an effort limit (each
  /// stretch is also an issue at its sample); 0 with floating hands.
  long saturated_steps = 0;
  std::vector<EpisodeIssue> issues;
  double sim_seconds = 0;     // simulated time, incl. the hold
  double wall_seconds = 0;    // whole run, incl. the initial state
  double step_seconds = 0;    // wall time inside mj_step (floating hands: all of it; PR-2: the
                              // hold only, the executor's steps are inside wall_seconds)
  double settle_seconds = 0;  // wall time of MakeInitialState (balls settling)
  PourMetrics pour;           // pour scenes
  ReachMetrics reach;         // reach scenes (from the tool position at every physics step)
};

/// Runs `trajectory` (torso-frame tool poses, scene_spec.h) in `scene`. With floating hands the
/// hand follows the trajectory exactly (a C2 cubic spline of the 6-D pose through the samples,
/// starting and ending at rest, as the PR-2's joints follow theirs); the cup follows it through its
/// weld; reach metrics use the tool at every physics step. With the PR-2 the left arm runs it
/// through ExecuteTrajectory (IK, joint trajectory controller by default,
/// options.execution.control); reach metrics use the tool at the samples. Bad trajectories or
/// options throw base::InputError; MuJoCo warnings stop the run with a reason (completed =
/// false).
EpisodeResult RunEpisode(const Scene& scene, const PoseTrajectory& trajectory,
                         const EpisodeOptions& options = {});

}  // namespace ltldmp::sim
