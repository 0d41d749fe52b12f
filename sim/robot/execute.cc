#include "sim/robot/execute.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "base/input_error.h"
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
  retiming.Validate();
  if (substeps < 0) {
    throw base::InputError("ExecutionOptions.substeps: expected a value >= 0, got " +
                           std::to_string(substeps));
  }
  if (!std::isfinite(settle_s) || settle_s < 0.0) {
    std::ostringstream message;
    message << "ExecutionOptions.settle_s: expected a value >= 0 s, got " << settle_s;
    throw base::InputError(message.str());
  }
}

void ValidateTrajectory(const PoseTrajectory& trajectory) {
  if (!std::isfinite(trajectory.duration_s) || trajectory.duration_s <= 0.0) {
    std::ostringstream message;
    message << "PoseTrajectory.duration_s: expected a value > 0 s, got " << trajectory.duration_s;
    throw base::InputError(message.str());
  }
  if (trajectory.poses.cols() != 6) {
    throw base::InputError(
        "PoseTrajectory.poses: expected 6 columns (x y z roll pitch "
        "yaw), got " +
        std::to_string(trajectory.poses.cols()));
  }
  if (trajectory.poses.rows() < 2) {
    throw base::InputError("PoseTrajectory.poses: expected at least 2 samples, got " +
                           std::to_string(trajectory.poses.rows()));
  }
  static constexpr const char* kColumn[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  for (Eigen::Index t = 0; t < trajectory.poses.rows(); ++t) {
    for (int k = 0; k < 6; ++k) {
      if (!std::isfinite(trajectory.poses(t, k))) {
        std::ostringstream message;
        message << "PoseTrajectory.poses: sample " << t << " column " << k << " (" << kColumn[k]
                << "): expected a finite value, got " << trajectory.poses(t, k);
        throw base::InputError(message.str());
      }
    }
  }
}

void SetArmJoints(const mjModel& model, mjData& data, Arm arm, const Eigen::VectorXd& q) {
  if (q.size() != 7 || !q.allFinite()) {
    throw base::InputError("SetArmJoints: expected 7 finite joint angles, got " +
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
    throw base::InputError("MoveArmTo: expected a finite pose");
  }
  DynamicsScratch scratch(model);
  scratch.CopyPositions(data);
  const ArmIk ik(scratch.model(), options.arm, options.ik);
  const IkResult result = ik.Solve(PoseFromXyzRpy(pose), ik.ArmQpos(data), scratch.data());
  SetArmJoints(model, data, options.arm, result.q);
  if (!result.converged) return SimIssue{0, result.reason};
  return std::nullopt;
}

JointPlan SolveJointPlan(const mjModel& model, const mjData& data,
                         const PoseTrajectory& trajectory, const ExecutionOptions& options) {
  ValidateTrajectory(trajectory);
  options.Validate();
  const Eigen::Index samples = trajectory.poses.rows();
  JointPlan plan;
  plan.joint_targets.resize(samples, 7);
  DynamicsScratch scratch(model);
  scratch.CopyPositions(data);
  const ArmIk scratch_ik(scratch.model(), options.arm, options.ik);
  Eigen::VectorXd q = scratch_ik.ArmQpos(data);
  for (Eigen::Index t = 0; t < samples; ++t) {
    const XyzRpy pose = trajectory.poses.row(t).transpose();
    const IkResult solved = scratch_ik.Solve(PoseFromXyzRpy(pose), q, scratch.data());
    if (!solved.converged) plan.issues.push_back({static_cast<int>(t), solved.reason});
    q = solved.q;
    plan.joint_targets.row(t) = q.transpose();
  }
  return plan;
}

namespace {

// When each sample is commanded and recorded: physics steps since the first sample, and the
// plan time (path parameter) of each recorded sample.
struct Schedule {
  std::vector<long> plan_step;  // T: the step at which sample t is planned (the spline's knots)
  std::vector<long> record_step;  // K + 1: steps at which the executed samples are recorded
  std::vector<double> record_s;   // K + 1: the path parameter commanded at those steps
  std::optional<RetimedPath> timing;  // retimed; empty: s(t) = t
  double period_s = 0.0;  // the plan's sample period (s)
};

// The step of each sample in plan time: a fixed number per segment if options.substeps is set,
// else the step nearest t * duration / (T - 1), so the samples sit within half a time step of
// their times (at least one step per segment).
std::vector<long> PlanSteps(const PoseTrajectory& trajectory, const ExecutionOptions& options,
                            double dt) {
  const Eigen::Index samples = trajectory.poses.rows();
  std::vector<long> steps(static_cast<size_t>(samples), 0);
  for (Eigen::Index t = 1; t < samples; ++t) {
    const long nearest = options.substeps > 0
                             ? static_cast<long>(t) * options.substeps
                             : std::lround(static_cast<double>(t) * trajectory.duration_s /
                                           static_cast<double>(samples - 1) / dt);
    steps[t] = std::max(nearest, steps[t - 1] + 1);
  }
  return steps;
}

Eigen::VectorXd KnotTimes(const std::vector<long>& plan_steps, double dt) {
  Eigen::VectorXd times(static_cast<Eigen::Index>(plan_steps.size()));
  for (size_t t = 0; t < plan_steps.size(); ++t) {
    times(static_cast<Eigen::Index>(t)) = static_cast<double>(plan_steps[t]) * dt;
  }
  return times;
}

// Retimed: the executed samples keep the plan's sample period in executed time until the
// retimed path has ended (the last one at or after its end).
void ScheduleRecording(const PoseTrajectory& trajectory, double dt, Schedule& schedule) {
  if (!schedule.timing) {
    schedule.record_step = schedule.plan_step;
    for (long step : schedule.plan_step) schedule.record_s.push_back(static_cast<double>(step) * dt);
    return;
  }
  const double period = schedule.period_s;
  const double duration = schedule.timing->duration();
  const long intervals = std::max<long>(
      static_cast<long>(std::ceil(duration / period - 1e-9)),
      static_cast<long>(trajectory.poses.rows() - 1));
  long previous = 0;
  for (long k = 0; k <= intervals; ++k) {
    const long step = k == 0 ? 0
                             : std::max(std::lround(static_cast<double>(k) * period / dt),
                                        previous + 1);
    schedule.record_step.push_back(step);
    schedule.record_s.push_back(SamplePathTime(*schedule.timing, static_cast<double>(step) * dt).s);
    previous = step;
  }
}

// The arm's setpoint at executed time t: the joint spline at s(t), with the chain rule.
class Setpoints {
 public:
  Setpoints(const JointSpline& spline, const std::optional<RetimedPath>& timing)
      : spline_(spline), timing_(timing) {}

  void At(double t, Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& qdd) const {
    if (!timing_) {
      spline_.Evaluate(t, q, qd, qdd);
      return;
    }
    const PathTimeSample st = SamplePathTime(*timing_, t);
    spline_.Evaluate(st.s, q, qd, qdd);
    qdd = qdd * (st.s_dot * st.s_dot) + qd * st.s_ddot;
    qd *= st.s_dot;
  }
  // The path parameter, its rate and acceleration at executed time t (s = t as planned).
  PathTimeSample PathAt(double t) const {
    return timing_ ? SamplePathTime(*timing_, t) : PathTimeSample{t, 1.0, 0.0};
  }

 private:
  const JointSpline& spline_;
  const std::optional<RetimedPath>& timing_;
};

// The position servo's target at plan time s: the IK solutions interpolated linearly.
Eigen::VectorXd LinearTarget(const Eigen::VectorXd& knot_times, const Eigen::MatrixXd& targets,
                             double s, Eigen::VectorXd* segment_velocity) {
  const Eigen::Index last = knot_times.size() - 1;
  const double* begin = knot_times.data();
  Eigen::Index i = std::upper_bound(begin, begin + last + 1, s) - begin - 1;
  i = std::clamp<Eigen::Index>(i, 0, last - 1);
  const double h = knot_times(i + 1) - knot_times(i);
  const double alpha = std::clamp((s - knot_times(i)) / h, 0.0, 1.0);
  *segment_velocity = (targets.row(i + 1) - targets.row(i)).transpose() / h;
  return ((1.0 - alpha) * targets.row(i) + alpha * targets.row(i + 1)).transpose();
}

}  // namespace

RetimedPath RetimeTrajectory(const mjModel& model, const mjData& data,
                             const PoseTrajectory& trajectory, const ExecutionOptions& options) {
  const JointPlan plan = SolveJointPlan(model, data, trajectory, options);
  const JointSpline spline(KnotTimes(PlanSteps(trajectory, options, model.opt.timestep),
                                     model.opt.timestep),
                           plan.joint_targets);
  DynamicsScratch scratch(model);
  scratch.CopyPositions(data);
  return RetimeArmPath(scratch, options.arm, spline, options.retiming);
}

ExecutionResult ExecuteTrajectory(const mjModel& model, mjData& data,
                                  const PoseTrajectory& trajectory, const ExecutionOptions& options,
                                  const SampleObserver& observer) {
  ValidateTrajectory(trajectory);
  options.Validate();
  if (model.opt.integrator != mjINT_EULER) {
    throw base::InputError(
        "ExecuteTrajectory: expected a model with the Euler integrator (the controller "
        "uses mj_step1/mj_step2), got integrator " +
        std::to_string(model.opt.integrator));
  }
  const auto wall_start = std::chrono::steady_clock::now();
  const ArmIk ik(model, options.arm, options.ik);
  const Eigen::Index samples = trajectory.poses.rows();
  const double dt = model.opt.timestep;

  // 1. IK: the joint path through the samples.
  ExecutionResult result;
  JointPlan plan = SolveJointPlan(model, data, trajectory, options);
  result.joint_targets = std::move(plan.joint_targets);
  result.issues = std::move(plan.issues);

  // 2. Timing: the spline's knots sit at the plan's steps, so sample t is planned exactly where
  // the executed pose is read as planned; retimed, the same spline is followed at s(t).
  Schedule schedule;
  schedule.plan_step = PlanSteps(trajectory, options, dt);
  schedule.period_s = options.substeps > 0
                          ? static_cast<double>(options.substeps) * dt
                          : trajectory.duration_s / static_cast<double>(samples - 1);
  const Eigen::VectorXd knot_times = KnotTimes(schedule.plan_step, dt);
  const JointSpline spline(knot_times, result.joint_targets);
  DynamicsScratch scratch(model);
  scratch.CopyPositions(data);
  result.planned_duration_s = knot_times(samples - 1);
  result.executed_duration_s = result.planned_duration_s;
  if (options.timing == Timing::kRetimed) {
    try {
      schedule.timing = RetimeArmPath(scratch, options.arm, spline, options.retiming);
    } catch (const RetimingInfeasible& e) {
      result.issues.push_back({-1, e.what()});
      result.executed = Eigen::MatrixXd(0, 6);
      result.tracking_error_m.resize(0);
      result.path_time_s.resize(0);
      result.completed = false;
      result.wall_seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
      return result;
    }
    scratch.CopyPositions(data);  // the retiming moved the scratch's arm
    result.executed_duration_s = schedule.timing->duration();
  }
  ScheduleRecording(trajectory, dt, schedule);
  const Setpoints setpoints(spline, schedule.timing);
  // The commanded tool pose between samples (retimed): the C2 spline of the plan's poses, the
  // same path the joint spline follows through the IK solutions.
  const JointSpline pose_spline(knot_times, trajectory.poses);

  // 3. Control: the feed-forward + PID controller (or the servo) at every physics step.
  const long long warnings_before = WarningCount(data);
  const double start_time = data.time;
  const bool servo = options.control.mode == ArmControl::kPositionServo;
  const ArmController controller(model, options.arm,
                                 servo ? ServoGains(options.control)
                                       : options.control.gains);
  const ArmController other(model, OtherArm(options.arm));
  ArmFeedforward feedforward(scratch, options.arm);
  Eigen::VectorXd q(7), qd(7), qdd(7), torque(7), velocity(7);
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
    if (WarningCount(data) != warnings_before) {
      result.issues.push_back({sample, "MuJoCo warning: " + DescribeWarnings(data)});
      return true;
    }
    return false;
  };

  const Eigen::Index records = static_cast<Eigen::Index>(schedule.record_step.size());
  result.executed.resize(records, 6);
  result.tracking_error_m = Eigen::VectorXd::Zero(records);
  result.path_time_s.resize(records);
  for (Eigen::Index k = 0; k < records; ++k) result.path_time_s(k) = schedule.record_s[k];
  Eigen::Index recorded = 0;
  auto commanded_pose = [&](Eigen::Index k) -> XyzRpy {
    if (!schedule.timing) return trajectory.poses.row(k).transpose();
    Eigen::VectorXd pose(6), unused_velocity(6), unused_acceleration(6);
    pose_spline.Evaluate(schedule.record_s[k], pose, unused_velocity, unused_acceleration);
    return pose;
  };
  auto record = [&](Eigen::Index k) {
    // mj_step2 leaves the kinematics of the state the step started from; the pose of the state
    // it reached is one step further along (at 1 m/s, 2 mm). mj_step1 recomputes all of it, so
    // this changes nothing in the simulation.
    mj_kinematics(&model, &data);
    const XyzRpy planned = commanded_pose(k);
    const XyzRpy done = XyzRpyNear(ik.ToolPoseInTorso(data), planned);
    result.executed.row(k) = done.transpose();
    result.tracking_error_m(k) = (done.head<3>() - planned.head<3>()).norm();
    recorded = k + 1;
    if (observer) observer(static_cast<int>(k), model, data);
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
  for (Eigen::Index k = 1; k < records && ok; ++k) {
    const long substeps = schedule.record_step[k] - schedule.record_step[k - 1];
    if (servo && !schedule.timing) {
      // As planned, the servo moves linearly from one IK solution to the next in each segment.
      const Eigen::VectorXd from = result.joint_targets.row(k - 1).transpose();
      const Eigen::VectorXd to = result.joint_targets.row(k).transpose();
      velocity = (to - from) / (static_cast<double>(substeps) * dt);
      torque = damping.cwiseProduct(velocity);  // the servo's damping feed-forward
      for (long s = 1; s <= substeps && ok; ++s, ++step_index) {
        // As a MuJoCo position actuator: the target at the end of the step.
        const double alpha = static_cast<double>(s) / static_cast<double>(substeps);
        q = (1.0 - alpha) * from + alpha * to;
        ok = step([&] { return controller.Apply(q, velocity, torque, data); });
      }
    } else {
      for (long s = 1; s <= substeps && ok; ++s, ++step_index) {
        const double t = static_cast<double>(step_index) * dt;
        if (servo) {
          // Retimed servo: the linear target at the end of the step, at s(t + dt).
          const PathTimeSample at = setpoints.PathAt(t + dt);
          q = LinearTarget(knot_times, result.joint_targets, at.s, &velocity);
          velocity *= at.s_dot;
          torque = damping.cwiseProduct(velocity);
          ok = step([&] { return controller.Apply(q, velocity, torque, data); });
        } else {
          // The setpoint of the state the step starts from (time t); Euler then lands on the
          // plan at the step's end up to O(dt^2) per step.
          setpoints.At(t, q, qd, qdd);
          feedforward.MotorTorques(q, qd, qdd, torque);
          ok = step([&] { return controller.Apply(q, qd, torque, data); });
        }
      }
    }
    if (trouble(static_cast<int>(k))) ok = false;
    if (ok) record(k);
  }
  // From now on the arm holds the last sample's joints.
  controller.SetHoldTarget(data, result.joint_targets.row(samples - 1).transpose());
  // Rows never reached repeat the last recorded pose (or the plan if nothing was recorded).
  for (Eigen::Index k = recorded; k < records; ++k) {
    if (recorded > 0) {
      result.executed.row(k) = result.executed.row(recorded - 1);
    } else {
      result.executed.row(k) = commanded_pose(k).transpose();
    }
    result.tracking_error_m(k) = recorded > 0 ? result.tracking_error_m(recorded - 1) : 0.0;
  }
  result.max_tracking_error_m = result.tracking_error_m.maxCoeff();
  result.completed = ok;
  result.sim_seconds = data.time - start_time;
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace ltldmp::sim
