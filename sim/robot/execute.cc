#include "sim/robot/execute.h"

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sim/mujoco_model.h"

namespace ltldmp::sim {
namespace {

Arm OtherArm(Arm arm) { return arm == Arm::kLeft ? Arm::kRight : Arm::kLeft; }

MjDataPtr CopyOf(const mjModel& model, const mjData& data) {
  MjDataPtr copy = MakeData(model);
  mj_copyData(copy.get(), &model, &data);
  return copy;
}

// Sum of the warning counters, to notice new warnings during a run.
long long WarningCount(const mjData& data) {
  long long total = 0;
  for (int i = 0; i < mjNWARNING; ++i) total += data.warning[i].number;
  return total;
}

}  // namespace

void ExecutionOptions::Validate() const {
  ik.Validate();
  if (substeps < 0) {
    throw std::invalid_argument("ExecutionOptions.substeps: expected a value >= 0, got " +
                                std::to_string(substeps));
  }
  if (!std::isfinite(settle_s) || settle_s < 0.0) {
    std::ostringstream message;
    message << "ExecutionOptions.settle_s: expected a value >= 0 s, got " << settle_s;
    throw std::invalid_argument(message.str());
  }
}

void ValidateTrajectory(const PoseTrajectory& trajectory) {
  if (!std::isfinite(trajectory.duration_s) || trajectory.duration_s <= 0.0) {
    std::ostringstream message;
    message << "PoseTrajectory.duration_s: expected a value > 0 s, got " << trajectory.duration_s;
    throw std::invalid_argument(message.str());
  }
  if (trajectory.poses.cols() != 6) {
    throw std::invalid_argument(
        "PoseTrajectory.poses: expected 6 columns (x y z roll pitch "
        "yaw), got " +
        std::to_string(trajectory.poses.cols()));
  }
  if (trajectory.poses.rows() < 2) {
    throw std::invalid_argument("PoseTrajectory.poses: expected at least 2 samples, got " +
                                std::to_string(trajectory.poses.rows()));
  }
  static constexpr const char* kColumn[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  for (Eigen::Index t = 0; t < trajectory.poses.rows(); ++t) {
    for (int k = 0; k < 6; ++k) {
      if (!std::isfinite(trajectory.poses(t, k))) {
        std::ostringstream message;
        message << "PoseTrajectory.poses: sample " << t << " column " << k << " (" << kColumn[k]
                << "): expected a finite value, got " << trajectory.poses(t, k);
        throw std::invalid_argument(message.str());
      }
    }
  }
}

void SetArmJoints(const mjModel& model, mjData& data, Arm arm, const Eigen::VectorXd& q) {
  if (q.size() != 7 || !q.allFinite()) {
    throw std::invalid_argument("SetArmJoints: expected 7 finite joint angles, got " +
                                std::to_string(q.size()) + " values" +
                                (q.allFinite() ? "" : " (not all finite)"));
  }
  const ArmIk ik(model, arm);
  for (int i = 0; i < 7; ++i) {
    data.qpos[ik.qpos_index(i)] = q(i);
    data.ctrl[ik.actuator_index(i)] = q(i);
  }
  mju_zero(data.qvel, model.nv);
  mj_forward(&model, &data);
}

std::optional<SimIssue> MoveArmTo(const mjModel& model, mjData& data, const XyzRpy& pose,
                                  const ExecutionOptions& options) {
  options.Validate();
  if (!pose.allFinite()) {
    throw std::invalid_argument("MoveArmTo: expected a finite pose");
  }
  const ArmIk ik(model, options.arm, options.ik);
  MjDataPtr scratch = CopyOf(model, data);
  const IkResult result = ik.Solve(PoseFromXyzRpy(pose), ik.ArmQpos(data), *scratch);
  SetArmJoints(model, data, options.arm, result.q);
  if (!result.converged) return SimIssue{0, result.reason};
  return std::nullopt;
}

ExecutionResult ExecuteTrajectory(const mjModel& model, mjData& data,
                                  const PoseTrajectory& trajectory, const ExecutionOptions& options,
                                  const SampleObserver& observer) {
  ValidateTrajectory(trajectory);
  options.Validate();
  if (model.opt.integrator != mjINT_EULER) {
    throw std::invalid_argument(
        "ExecuteTrajectory: expected a model with the Euler integrator (gravity compensation "
        "uses mj_step1/mj_step2), got integrator " +
        std::to_string(model.opt.integrator));
  }
  const auto wall_start = std::chrono::steady_clock::now();
  const ArmIk ik(model, options.arm, options.ik);
  const ArmIk other(model, OtherArm(options.arm));
  const Eigen::Index samples = trajectory.poses.rows();

  ExecutionResult result;
  result.joint_targets.resize(samples, 7);
  {
    MjDataPtr scratch = CopyOf(model, data);
    Eigen::VectorXd q = ik.ArmQpos(data);
    for (Eigen::Index t = 0; t < samples; ++t) {
      const XyzRpy pose = trajectory.poses.row(t).transpose();
      const IkResult solved = ik.Solve(PoseFromXyzRpy(pose), q, *scratch);
      if (!solved.converged) result.issues.push_back({static_cast<int>(t), solved.reason});
      q = solved.q;
      result.joint_targets.row(t) = q.transpose();
    }
  }

  const double dt = model.opt.timestep;
  // Physics step at which sample t is recorded (after settling): a fixed number per segment if
  // options.substeps is set, else the step nearest t * duration / (T - 1), so the samples sit
  // within half a time step of their times (at least one step per segment).
  std::vector<long> sample_step(samples, 0);
  for (Eigen::Index t = 1; t < samples; ++t) {
    const long nearest = options.substeps > 0
                             ? static_cast<long>(t) * options.substeps
                             : std::lround(static_cast<double>(t) * trajectory.duration_s /
                                           static_cast<double>(samples - 1) / dt);
    sample_step[t] = std::max(nearest, sample_step[t - 1] + 1);
  }
  const double start_time = data.time;
  long long warnings = WarningCount(data);

  // One physics step towards q_des with planned velocity qd_des; false on a MuJoCo error.
  std::string error;
  auto step = [&](const Eigen::VectorXd& q_des, const Eigen::VectorXd& qd_des) {
    for (int i = 0; i < 7; ++i) data.ctrl[ik.actuator_index(i)] = q_des(i);
    try {
      mj_step1(&model, &data);
      for (int i = 0; i < 7; ++i) {
        const int dof = ik.dof_index(i);
        data.qfrc_applied[dof] = data.qfrc_bias[dof];
        if (options.damping_feedforward)
          data.qfrc_applied[dof] += model.dof_damping[dof] * qd_des(i);
        const int other_dof = other.dof_index(i);
        data.qfrc_applied[other_dof] = data.qfrc_bias[other_dof];
      }
      mj_step2(&model, &data);
    } catch (const MujocoError& e) {
      error = e.what();
      return false;
    }
    if (options.step_observer) options.step_observer(model, data);
    return true;
  };
  // After a stretch of steps: record a MuJoCo error or new warning as an issue at `sample`.
  auto trouble = [&](int sample) {
    if (!error.empty()) {
      result.issues.push_back({sample, "MuJoCo error: " + error});
      return true;
    }
    if (WarningCount(data) != warnings) {
      result.issues.push_back({sample, "MuJoCo warning: " + DescribeWarnings(data)});
      return true;
    }
    return false;
  };

  result.executed.resize(samples, 6);
  result.tracking_error_m = Eigen::VectorXd::Zero(samples);
  Eigen::Index recorded = 0;
  auto record = [&](Eigen::Index t) {
    const XyzRpy planned = trajectory.poses.row(t).transpose();
    const XyzRpy done = XyzRpyNear(ik.ToolPoseInTorso(data), planned);
    result.executed.row(t) = done.transpose();
    result.tracking_error_m(t) = (done.head<3>() - planned.head<3>()).norm();
    recorded = t + 1;
    if (observer) observer(static_cast<int>(t), model, data);
  };

  bool ok = true;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
  const Eigen::VectorXd first = result.joint_targets.row(0).transpose();
  const long settle_steps = std::lround(options.settle_s / dt);
  for (long s = 0; s < settle_steps && ok; ++s) ok = step(first, zero);
  if (trouble(-1)) ok = false;
  if (ok) record(0);
  for (Eigen::Index t = 1; t < samples && ok; ++t) {
    const Eigen::VectorXd from = result.joint_targets.row(t - 1).transpose();
    const Eigen::VectorXd to = result.joint_targets.row(t).transpose();
    const long substeps = sample_step[t] - sample_step[t - 1];
    const Eigen::VectorXd velocity = (to - from) / (static_cast<double>(substeps) * dt);
    for (long s = 1; s <= substeps && ok; ++s) {
      const double alpha = static_cast<double>(s) / static_cast<double>(substeps);
      ok = step((1.0 - alpha) * from + alpha * to, velocity);
    }
    if (trouble(static_cast<int>(t))) ok = false;
    if (ok) record(t);
  }
  // Rows never reached repeat the last recorded pose (or the plan if nothing was recorded).
  for (Eigen::Index t = recorded; t < samples; ++t) {
    if (recorded > 0) {
      result.executed.row(t) = result.executed.row(recorded - 1);
    } else {
      result.executed.row(t) = trajectory.poses.row(t);
    }
    result.tracking_error_m(t) = recorded > 0 ? result.tracking_error_m(recorded - 1) : 0.0;
  }
  result.max_tracking_error_m = result.tracking_error_m.maxCoeff();
  result.completed = ok;
  result.sim_seconds = data.time - start_time;
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace ltldmp::sim
