#include "sim/tasks/episode.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "base/format_number.h"
#include "base/input_error.h"
#include "sim/robot/joint_spline.h"
#include "sim/robot/pose.h"

namespace ltldmp::sim {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// Tool pose in the torso frame from the l_tool site.
XyzRpy ToolPose(const Scene& scene, const mjData& data) { return scene.ToolPoseInTorso(data); }

// The s(t) the PR-2 would follow retimed for this trajectory in this layout, from the arms'
// start pose (the held balls do not enter the arm's dynamics on the scratch).
RetimedPath HandTiming(const Scene& scene, const PoseTrajectory& trajectory,
                       const ExecutionOptions& execution) {
  const Scene pr2(scene.spec(), scene.layout(), Carrier::kPr2);
  const MjDataPtr start = pr2.MakeStartPose();
  ExecutionOptions options = execution;
  options.arm = Arm::kLeft;
  return RetimeTrajectory(pr2.model(), *start, trajectory, options);
}

}  // namespace

void EpisodeOptions::Validate() const {
  if (!(std::isfinite(hold_after_s) && hold_after_s >= 0)) {
    std::ostringstream got;
    got << hold_after_s;
    throw base::InputError("EpisodeOptions.hold_after_s: expected >= 0, got " + got.str());
  }
}

namespace {

// Metrics of the final state (pour) or of the tool path (reach).
void Measure(const Scene& scene, const mjData& data, const std::vector<Eigen::Vector3d>& path,
             EpisodeResult& result) {
  if (scene.spec().task == Task::kPour) {
    result.pour = MeasurePour(scene, data);
    return;
  }
  Eigen::MatrixXd positions(static_cast<Eigen::Index>(path.size()), 3);
  for (size_t i = 0; i < path.size(); ++i) {
    positions.row(static_cast<Eigen::Index>(i)) = path[i].transpose();
  }
  result.reach = MeasureReach(scene.spec().reach, scene.layout(), positions);
}

// Holds the last pose for `steps` steps; false (with a reason) on a MuJoCo warning.
bool Hold(const Scene& scene, mjData* d, long steps, int last_sample,
          std::vector<Eigen::Vector3d>* path, const StepObserver& observer, EpisodeResult& result) {
  const mjModel& m = scene.model();
  for (long s = 0; s < steps; ++s) {
    const Clock::time_point step_start = Clock::now();
    scene.Step(d);
    result.step_seconds += Seconds(step_start);
    result.sim_seconds += m.opt.timestep;
    if (path != nullptr) {
      mj_kinematics(&m, d);
      path->push_back(ToolPose(scene, *d).head<3>());
    }
    if (observer) observer(m, *d);
    const std::string warnings = DescribeWarnings(*d);
    if (!warnings.empty()) {
      result.issues.push_back({last_sample, "MuJoCo warning: " + warnings});
      result.stop_reason = "MuJoCo warning while holding the last pose: " + warnings;
      return false;
    }
  }
  return true;
}

EpisodeResult RunPr2(const Scene& scene, const PoseTrajectory& trajectory,
                     const EpisodeOptions& options, Clock::time_point start) {
  EpisodeResult result;
  MjDataPtr data_ptr = scene.MakeInitialState();
  result.settle_seconds = Seconds(start);
  const mjModel& m = scene.model();
  mjData* d = data_ptr.get();
  ExecutionOptions execution = options.execution;
  execution.arm = Arm::kLeft;
  if (options.step_observer) {
    options.step_observer(m, *d);
    const StepObserver& own = options.execution.step_observer;
    const StepObserver& episode = options.step_observer;
    execution.step_observer = [&own, &episode](const mjModel& model, const mjData& data) {
      if (own) own(model, data);
      episode(model, data);
    };
  }
  std::vector<Eigen::Vector3d> path;
  const double time_before = d->time;
  const ExecutionResult executed =
      ExecuteTrajectory(m, *d, trajectory, execution, [&](int, const mjModel&, const mjData& data) {
        path.push_back(ToolPose(scene, data).head<3>());
      });
  result.sim_seconds = d->time - time_before;
  result.executed = executed.executed.topRows(static_cast<Eigen::Index>(path.size()));
  for (Eigen::Index i = 0; i < result.executed.rows(); ++i) {
    result.tracking_error_m.push_back(executed.tracking_error_m(i));
  }
  result.max_tracking_error_m = executed.max_tracking_error_m;
  result.saturated_steps = executed.saturated_steps;
  result.peak_effort_ratio = executed.peak_effort_ratio;
  result.planned_duration_s = executed.planned_duration_s;
  result.executed_duration_s = executed.executed_duration_s;
  for (Eigen::Index i = 0; i < result.executed.rows(); ++i) {
    result.path_time_s.push_back(executed.path_time_s(i));
  }
  for (const SimIssue& issue : executed.issues) result.issues.push_back({issue.sample, issue.what});
  result.completed = executed.completed;
  result.motion_completed = executed.completed;
  if (!executed.completed) {
    result.stop_reason =
        executed.issues.empty() ? "the executor stopped" : executed.issues.back().what;
  } else {
    const long hold_steps = std::lround(options.hold_after_s / m.opt.timestep);
    result.completed = Hold(scene, d, hold_steps, static_cast<int>(trajectory.poses.rows() - 1),
                            nullptr, options.step_observer, result);
  }
  if (path.empty()) path.push_back(ToolPose(scene, *d).head<3>());
  Measure(scene, *d, path, result);
  result.wall_seconds = Seconds(start);
  return result;
}

}  // namespace

EpisodeResult RunEpisode(const Scene& scene, const PoseTrajectory& trajectory,
                         const EpisodeOptions& options) {
  ValidateTrajectory(trajectory);
  options.Validate();
  const Clock::time_point start = Clock::now();
  if (scene.carrier() == Carrier::kPr2) return RunPr2(scene, trajectory, options, start);
  EpisodeResult result;
  MjDataPtr data_ptr = scene.MakeInitialState();
  result.settle_seconds = Seconds(start);
  const mjModel& m = scene.model();
  mjData* d = data_ptr.get();

  const Eigen::MatrixXd& poses = trajectory.poses;
  const Eigen::Index samples = poses.rows();
  const double dt_sample = trajectory.duration_s / static_cast<double>(samples - 1);
  const double timestep = m.opt.timestep;
  result.planned_duration_s = trajectory.duration_s;
  std::optional<RetimedPath> timing;
  if (options.execution.timing == Timing::kRetimed) {
    try {
      timing = HandTiming(scene, trajectory, options.execution);
    } catch (const RetimingInfeasible& e) {
      result.issues.push_back({-1, e.what()});
      result.stop_reason = e.what();
      result.completed = false;
      result.executed.resize(0, 6);
      result.wall_seconds = Seconds(start);
      return result;
    }
  }
  const double duration = timing ? timing->duration() : trajectory.duration_s;
  result.executed_duration_s = duration;
  // Executed samples: the plan's period in executed time, until the motion has ended.
  const Eigen::Index records =
      std::max<Eigen::Index>(samples, static_cast<Eigen::Index>(
                                          std::ceil(duration / dt_sample - 1e-9)) + 1);
  // Until the last executed sample (at or after the end; the hand holds the end pose there).
  const long move_steps = std::lround(
      std::max(duration, static_cast<double>(records - 1) * dt_sample) / timestep);
  const long hold_steps = std::lround(options.hold_after_s / timestep);
  const int mocap = scene.hand_mocap();
  const Eigen::Vector3d torso = scene.layout().world_from_torso;

  // The hand follows the same kind of path as the PR-2's joints: a C2 cubic spline through the
  // samples (here of the 6-D pose), starting and ending at rest. Piecewise-linear motion would
  // jerk the cup at every 20 Hz sample and throw balls the arm never throws.
  Eigen::VectorXd sample_times(samples);
  for (Eigen::Index i = 0; i < samples; ++i) sample_times(i) = static_cast<double>(i) * dt_sample;
  const JointSpline hand_path(sample_times, poses);
  Eigen::VectorXd hand(6), hand_velocity(6), hand_acceleration(6);
  std::vector<Eigen::Vector3d> path;  // tool position (torso frame) at every step
  path.reserve(static_cast<size_t>(move_steps + hold_steps + 1));
  result.executed.resize(records, 6);
  Eigen::Index recorded = 0;
  // The command of the current step: the sample time falls between physics steps, so the
  // executed pose is compared with what was commanded at the step it is recorded after.
  Eigen::Vector3d commanded = poses.row(0).head<3>().transpose();
  XyzRpy commanded_pose = poses.row(0).transpose();
  double commanded_s = 0.0;
  auto record_sample = [&](Eigen::Index i) {
    // Angles near the plan's (as the PR-2 executor records them), not wrapped to (-pi, pi].
    const XyzRpy raw = ToolPose(scene, *d);
    const XyzRpy near = timing ? commanded_pose : XyzRpy(poses.row(i).transpose());
    const XyzRpy pose = XyzRpyNear(PoseFromXyzRpy(raw), near);
    result.executed.row(i) = pose.transpose();
    const double error = (pose.head<3>() - commanded).norm();
    result.tracking_error_m.push_back(error);
    result.max_tracking_error_m = std::max(result.max_tracking_error_m, error);
    result.path_time_s.push_back(timing ? commanded_s : static_cast<double>(i) * dt_sample);
    recorded = i + 1;
  };
  record_sample(0);
  path.push_back(ToolPose(scene, *d).head<3>());
  if (options.step_observer) options.step_observer(m, *d);

  result.completed = true;
  for (long s = 1; s <= move_steps; ++s) {
    // Command for the end of this step: the trajectory at time s * timestep, clamped (retimed:
    // at the path parameter s(t) of that time).
    const double t_exec = std::min(static_cast<double>(s) * timestep, duration);
    const double t = timing ? SamplePathTime(*timing, t_exec).s : t_exec;
    const double u = t / dt_sample;
    hand_path.Evaluate(t, hand, hand_velocity, hand_acceleration);
    commanded_pose = hand;
    commanded_s = t;
    const Eigen::Vector3d p = hand.head<3>();
    const Eigen::Quaterniond q = QuatFromRpy(hand(3), hand(4), hand(5));
    const Eigen::Vector3d pw = torso + p;
    commanded = p;
    for (int c = 0; c < 3; ++c) d->mocap_pos[3 * mocap + c] = pw[c];
    d->mocap_quat[4 * mocap + 0] = q.w();
    d->mocap_quat[4 * mocap + 1] = q.x();
    d->mocap_quat[4 * mocap + 2] = q.y();
    d->mocap_quat[4 * mocap + 3] = q.z();

    const Clock::time_point step_start = Clock::now();
    mj_step(&m, d);
    result.step_seconds += Seconds(step_start);
    result.sim_seconds += timestep;
    mj_kinematics(&m, d);  // site positions of the state after the step, for recording
    path.push_back(ToolPose(scene, *d).head<3>());
    if (options.step_observer) options.step_observer(m, *d);

    const std::string warnings = DescribeWarnings(*d);
    if (!warnings.empty()) {
      const int sample =
          static_cast<int>(std::min<double>(std::round(u), static_cast<double>(samples - 1)));
      result.issues.push_back({sample, "MuJoCo warning: " + warnings});
      result.completed = false;
      result.stop_reason =
          "MuJoCo warning at t = " + base::FormatFixed(d->time, 6) + " s: " + warnings;
      break;
    }
    // Record at the sample times.
    if (recorded < records && static_cast<double>(s) * timestep >=
                                  static_cast<double>(recorded) * dt_sample - 0.5 * timestep) {
      record_sample(recorded);
    }
  }
  result.executed.conservativeResize(recorded, 6);
  result.motion_completed = result.completed && recorded == records;
  if (result.completed) {
    result.completed = Hold(scene, d, hold_steps, static_cast<int>(samples - 1), &path,
                            options.step_observer, result);
  }
  Measure(scene, *d, path, result);
  result.wall_seconds = Seconds(start);
  return result;
}

}  // namespace ltldmp::sim
