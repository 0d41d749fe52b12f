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

// The mocap hand's motion (every carrier but the PR-2): at each physics step the hand is
// commanded to the plan's pose at the end of the step, and the tool pose is recorded at the
// plan's sample period of executed time. The hand follows the same kind of path as the PR-2's
// joints: a C2 cubic spline through the samples (here of the 6-D pose), starting and ending at
// rest. Piecewise-linear motion would jerk the cup at every 20 Hz sample and throw balls the arm
// never throws.
class HandMotion {
 public:
  HandMotion(const Scene& scene, mjData* d, const PoseTrajectory& trajectory,
             const std::optional<RetimedPath>& timing, double duration,
             const StepObserver& observer, EpisodeResult& result)
      : scene_(scene),
        m_(scene.model()),
        d_(d),
        poses_(trajectory.poses),
        samples_(poses_.rows()),
        dt_sample_(trajectory.duration_s / static_cast<double>(samples_ - 1)),
        timestep_(m_.opt.timestep),
        timing_(timing),
        duration_(duration),
        mocap_(scene.hand_mocap()),
        torso_(scene.layout().world_from_torso),
        hand_path_(SampleTimes(samples_, dt_sample_), poses_),
        observer_(observer),
        result_(result),
        commanded_(poses_.row(0).head<3>().transpose()),
        commanded_pose_(poses_.row(0).transpose()) {}

  // Moves the hand along the plan for `move_steps` steps, recording `records` samples; the
  // tool positions of every step into `path`. False (with a reason) on a MuJoCo warning.
  bool Move(long move_steps, Eigen::Index records, std::vector<Eigen::Vector3d>& path) {
    result_.executed.resize(records, 6);
    RecordSample(0);
    path.push_back(ToolPose(scene_, *d_).head<3>());
    if (observer_) observer_(m_, *d_);

    for (long s = 1; s <= move_steps; ++s) {
      const double u = CommandStep(s);
      const Clock::time_point step_start = Clock::now();
      mj_step(&m_, d_);
      result_.step_seconds += Seconds(step_start);
      result_.sim_seconds += timestep_;
      mj_kinematics(&m_, d_);  // site positions of the state after the step, for recording
      path.push_back(ToolPose(scene_, *d_).head<3>());
      if (observer_) observer_(m_, *d_);

      const std::string warnings = DescribeWarnings(*d_);
      if (!warnings.empty()) {
        const int sample =
            static_cast<int>(std::min<double>(std::round(u), static_cast<double>(samples_ - 1)));
        result_.issues.push_back({sample, "MuJoCo warning: " + warnings});
        result_.stop_reason =
            "MuJoCo warning at t = " + base::FormatFixed(d_->time, 6) + " s: " + warnings;
        return false;
      }
      // Record at the sample times.
      if (recorded_ < records &&
          static_cast<double>(s) * timestep_ >=
              static_cast<double>(recorded_) * dt_sample_ - 0.5 * timestep_) {
        RecordSample(recorded_);
      }
    }
    return true;
  }

  Eigen::Index recorded() const { return recorded_; }

 private:
  static Eigen::VectorXd SampleTimes(Eigen::Index samples, double dt_sample) {
    Eigen::VectorXd sample_times(samples);
    for (Eigen::Index i = 0; i < samples; ++i) sample_times(i) = static_cast<double>(i) * dt_sample;
    return sample_times;
  }

  // Commands the hand for the end of step s: the trajectory at time s * timestep, clamped
  // (retimed: at the path parameter s(t) of that time). Returns that time in samples.
  double CommandStep(long s) {
    const double t_exec = std::min(static_cast<double>(s) * timestep_, duration_);
    const double t = timing_ ? SamplePathTime(*timing_, t_exec).s : t_exec;
    const double u = t / dt_sample_;
    hand_path_.Evaluate(t, hand_, hand_velocity_, hand_acceleration_);
    commanded_pose_ = hand_;
    commanded_s_ = t;
    const Eigen::Vector3d p = hand_.head<3>();
    const Eigen::Quaterniond q = QuatFromRpy(hand_(3), hand_(4), hand_(5));
    const Eigen::Vector3d pw = torso_ + p;
    commanded_ = p;
    for (int c = 0; c < 3; ++c) d_->mocap_pos[3 * mocap_ + c] = pw[c];
    d_->mocap_quat[4 * mocap_ + 0] = q.w();
    d_->mocap_quat[4 * mocap_ + 1] = q.x();
    d_->mocap_quat[4 * mocap_ + 2] = q.y();
    d_->mocap_quat[4 * mocap_ + 3] = q.z();
    return u;
  }

  void RecordSample(Eigen::Index i) {
    // Angles near the plan's (as the PR-2 executor records them), not wrapped to (-pi, pi].
    const XyzRpy raw = ToolPose(scene_, *d_);
    const XyzRpy near = timing_ ? commanded_pose_ : XyzRpy(poses_.row(i).transpose());
    const XyzRpy pose = XyzRpyNear(PoseFromXyzRpy(raw), near);
    result_.executed.row(i) = pose.transpose();
    const double error = (pose.head<3>() - commanded_).norm();
    result_.tracking_error_m.push_back(error);
    result_.max_tracking_error_m = std::max(result_.max_tracking_error_m, error);
    result_.path_time_s.push_back(timing_ ? commanded_s_ : static_cast<double>(i) * dt_sample_);
    recorded_ = i + 1;
  }

  const Scene& scene_;
  const mjModel& m_;
  mjData* d_;
  const Eigen::MatrixXd& poses_;
  const Eigen::Index samples_;
  const double dt_sample_;
  const double timestep_;
  const std::optional<RetimedPath>& timing_;
  const double duration_;
  const int mocap_;
  const Eigen::Vector3d torso_;
  const JointSpline hand_path_;
  const StepObserver& observer_;
  EpisodeResult& result_;
  Eigen::VectorXd hand_ = Eigen::VectorXd(6), hand_velocity_ = Eigen::VectorXd(6),
                  hand_acceleration_ = Eigen::VectorXd(6);
  Eigen::Index recorded_ = 0;
  // The command of the current step: the sample time falls between physics steps, so the
  // executed pose is compared with what was commanded at the step it is recorded after.
  Eigen::Vector3d commanded_;
  XyzRpy commanded_pose_;
  double commanded_s_ = 0.0;
};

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
  mjData* d = data_ptr.get();

  const Eigen::Index samples = trajectory.poses.rows();
  const double dt_sample = trajectory.duration_s / static_cast<double>(samples - 1);
  const double timestep = scene.model().opt.timestep;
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

  HandMotion motion(scene, d, trajectory, timing, duration, options.step_observer, result);
  std::vector<Eigen::Vector3d> path;  // tool position (torso frame) at every step
  path.reserve(static_cast<size_t>(move_steps + hold_steps + 1));
  result.completed = motion.Move(move_steps, records, path);
  result.executed.conservativeResize(motion.recorded(), 6);
  result.motion_completed = result.completed && motion.recorded() == records;
  if (result.completed) {
    result.completed = Hold(scene, d, hold_steps, static_cast<int>(samples - 1), &path,
                            options.step_observer, result);
  }
  Measure(scene, *d, path, result);
  result.wall_seconds = Seconds(start);
  return result;
}

}  // namespace ltldmp::sim
