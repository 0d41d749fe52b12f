#include "sim/robot/execute.h"

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sim/mujoco_model.h"
#include "sim/robot/dynamics_scratch.h"
#include "sim/robot/joint_spline.h"

namespace ltldmp::sim {
namespace {

Arm OtherArm(Arm arm) { return arm == Arm::kLeft ? Arm::kRight : Arm::kLeft; }

// Gains of the position servo: stiffness and the damping it adds to the joints.
ArmGains ServoGains(const ArmControllerOptions& options) {
  ArmGains gains;
  for (JointGains& g : gains) g = JointGains{options.servo_kp, options.servo_kd, 0.0, 0.0};
  return gains;
}

// The worst torque saturation of a stretch of steps, for one SimIssue.
struct Saturation {
  long steps = 0;
  int joint = -1;
  double demanded = 0.0;
  double limit = 0.0;
  void Add(const ControlStep& step) {
    if (step.saturated_joint < 0) return;
    ++steps;
    if (joint < 0 || std::abs(step.demanded) / step.limit > std::abs(demanded) / limit) {
      joint = step.saturated_joint;
      demanded = step.demanded;
      limit = step.limit;
    }
  }
  std::string Describe(Arm arm, long of_steps) const {
    std::ostringstream text;
    text << "torque limit: " << ArmJointNames(arm)[static_cast<size_t>(joint)] << " asked "
         << demanded << " N m (effort limit " << limit << " N m) in " << steps << " of "
         << of_steps << " steps";
    return text.str();
  }
};

// Sum of the warning counters, to notice new warnings during a run.
long long WarningCount(const mjData& data) {
  long long total = 0;
  for (int i = 0; i < mjNWARNING; ++i) total += data.warning[i].number;
  return total;
}

}  // namespace

void ExecutionOptions::Validate() const {
  ik.Validate();
  control.Validate();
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
  const ArmController controller(model, arm);
  for (int i = 0; i < 7; ++i) {
    data.qpos[ik.qpos_index(i)] = q(i);
    data.ctrl[ik.actuator_index(i)] = 0.0;
  }
  controller.Reset(data, q);
  mju_zero(data.qvel, model.nv);
  mj_forward(&model, &data);
}

std::optional<SimIssue> MoveArmTo(const mjModel& model, mjData& data, const XyzRpy& pose,
                                  const ExecutionOptions& options) {
  options.Validate();
  if (!pose.allFinite()) {
    throw std::invalid_argument("MoveArmTo: expected a finite pose");
  }
  DynamicsScratch scratch(model);
  scratch.CopyPositions(data);
  const ArmIk ik(scratch.model(), options.arm, options.ik);
  const IkResult result = ik.Solve(PoseFromXyzRpy(pose), ik.ArmQpos(data), scratch.data());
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
        "ExecuteTrajectory: expected a model with the Euler integrator (the controller "
        "uses mj_step1/mj_step2), got integrator " +
        std::to_string(model.opt.integrator));
  }
  const auto wall_start = std::chrono::steady_clock::now();
  const ArmIk ik(model, options.arm, options.ik);
  const Eigen::Index samples = trajectory.poses.rows();

  ExecutionResult result;
  result.joint_targets.resize(samples, 7);
  DynamicsScratch scratch(model);
  scratch.CopyPositions(data);
  {
    const ArmIk scratch_ik(scratch.model(), options.arm, options.ik);
    Eigen::VectorXd q = ik.ArmQpos(data);
    for (Eigen::Index t = 0; t < samples; ++t) {
      const XyzRpy pose = trajectory.poses.row(t).transpose();
      const IkResult solved = scratch_ik.Solve(PoseFromXyzRpy(pose), q, scratch.data());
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

  const bool servo = options.control.mode == ArmControl::kPositionServo;
  const ArmController controller(model, options.arm,
                                 servo ? ServoGains(options.control)
                                       : options.control.gains);
  const ArmController other(model, OtherArm(options.arm));
  ArmFeedforward feedforward(scratch, options.arm);
  // The spline's knots sit at the recorded steps, so sample t is planned exactly where the
  // executed pose is read.
  Eigen::VectorXd knot_times(samples);
  for (Eigen::Index t = 0; t < samples; ++t) knot_times(t) = static_cast<double>(sample_step[t]) * dt;
  const JointSpline spline(knot_times, result.joint_targets);
  Eigen::VectorXd q(7), qd(7), qdd(7), torque(7);
  Eigen::VectorXd damping(7);
  for (int i = 0; i < 7; ++i) damping(i) = model.dof_damping[controller.dof_index(i)];

  // One physics step; `control` (called between mj_step1 and mj_step2) sets the executing
  // arm's torques. False on a MuJoCo error.
  std::string error;
  Saturation saturation;
  long steps_in_stretch = 0;
  auto step = [&](auto&& control) {
    try {
      mj_step1(&model, &data);
      const ControlStep applied = control();
      saturation.Add(applied);
      if (applied.saturated_joint >= 0) {
        ++result.saturated_steps;
        result.peak_effort_ratio =
            std::max(result.peak_effort_ratio, std::abs(applied.demanded) / applied.limit);
      }
      for (int i = 0; i < 7; ++i) {
        result.peak_effort_ratio = std::max(
            result.peak_effort_ratio, std::abs(applied.torque(i)) / controller.effort_limit(i));
      }
      other.Hold(data);
      mj_step2(&model, &data);
    } catch (const MujocoError& e) {
      error = e.what();
      return false;
    }
    ++steps_in_stretch;
    if (options.step_observer) options.step_observer(model, data);
    return true;
  };
  // After a stretch of steps: record saturation, then a MuJoCo error or new warning as issues
  // at `sample`; true if the run must stop.
  auto trouble = [&](int sample) {
    if (saturation.steps > 0) {
      result.issues.push_back({sample, saturation.Describe(options.arm, steps_in_stretch)});
    }
    saturation = Saturation();
    steps_in_stretch = 0;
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
    // mj_step2 leaves the kinematics of the state the step started from; the pose of the state
    // it reached is one step further along (at 1 m/s, 2 mm). mj_step1 recomputes all of it, so
    // this changes nothing in the simulation.
    mj_kinematics(&model, &data);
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
  controller.SetHoldTarget(data, first);
  const long settle_steps = std::lround(options.settle_s / dt);
  for (long s = 0; s < settle_steps && ok; ++s) {
    ok = step([&] { return controller.Apply(first, zero, zero, data); });
  }
  if (trouble(-1)) ok = false;
  if (ok) record(0);
  long step_index = 0;  // steps since the first sample
  for (Eigen::Index t = 1; t < samples && ok; ++t) {
    const Eigen::VectorXd from = result.joint_targets.row(t - 1).transpose();
    const Eigen::VectorXd to = result.joint_targets.row(t).transpose();
    const long substeps = sample_step[t] - sample_step[t - 1];
    const Eigen::VectorXd velocity = (to - from) / (static_cast<double>(substeps) * dt);
    if (servo) torque = damping.cwiseProduct(velocity);  // the servo's damping feed-forward
    for (long s = 1; s <= substeps && ok; ++s, ++step_index) {
      if (servo) {
        // As a MuJoCo position actuator: the target at the end of the step.
        const double alpha = static_cast<double>(s) / static_cast<double>(substeps);
        q = (1.0 - alpha) * from + alpha * to;
        ok = step([&] { return controller.Apply(q, velocity, torque, data); });
      } else {
        // The setpoint of the state the step starts from (time step_index * dt); Euler then
        // lands on the plan at the step's end up to O(dt^2) per step.
        spline.Evaluate(static_cast<double>(step_index) * dt, q, qd, qdd);
        feedforward.MotorTorques(q, qd, qdd, torque);
        ok = step([&] { return controller.Apply(q, qd, torque, data); });
      }
    }
    if (trouble(static_cast<int>(t))) ok = false;
    if (ok) record(t);
  }
  // From now on the arm holds the last sample's joints.
  controller.SetHoldTarget(data, result.joint_targets.row(samples - 1).transpose());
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
