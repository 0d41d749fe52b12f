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

namespace {

// The controller steps with mj_step1/mj_step2, which only Euler supports.
void RequireEulerIntegrator(const mjModel& model) {
  if (model.opt.integrator != mjINT_EULER) {
    throw base::InputError(
        "ExecuteTrajectory: expected a model with the Euler integrator (the controller "
        "uses mj_step1/mj_step2), got integrator " +
        std::to_string(model.opt.integrator));
  }
}

// The spline's knots sit at the plan's steps, so sample t is planned exactly where the
// executed pose is read as planned.
Schedule PlanSchedule(const PoseTrajectory& trajectory, const ExecutionOptions& options,
                      double dt) {
  Schedule schedule;
  schedule.plan_step = PlanSteps(trajectory, options, dt);
  schedule.period_s = options.substeps > 0 ? static_cast<double>(options.substeps) * dt
                                           : trajectory.duration_s /
                                                 static_cast<double>(trajectory.poses.rows() - 1);
  return schedule;
}

// Retimed execution: the timing of the joint spline into `schedule`, the scratch's arm back
// at the start. False if the path cannot be retimed: then `result` says why and holds no
// executed samples.
bool RetimeSchedule(const mjData& data, const ExecutionOptions& options, const JointSpline& spline,
                    DynamicsScratch& scratch, Schedule& schedule, ExecutionResult& result) {
  try {
    schedule.timing = RetimeArmPath(scratch, options.arm, spline, options.retiming);
  } catch (const RetimingInfeasible& e) {
    result.issues.push_back({-1, e.what()});
    result.executed = Eigen::MatrixXd(0, 6);
    result.tracking_error_m.resize(0);
    result.path_time_s.resize(0);
    result.completed = false;
    return false;
  }
  scratch.CopyPositions(data);  // the retiming moved the scratch's arm
  result.executed_duration_s = schedule.timing->duration();
  return true;
}

// Step 3 of ExecuteTrajectory: the feed-forward + PID controller (or the servo) at every
// physics step, the executed pose recorded at the schedule's steps, and saturation, MuJoCo
// errors and warnings turned into issues. The state the steps share lives here.
class ControlLoop {
 public:
  ControlLoop(const mjModel& model, mjData& data, const PoseTrajectory& trajectory,
              const ExecutionOptions& options, const ArmIk& ik, const Schedule& schedule,
              const Eigen::VectorXd& knot_times, const JointSpline& spline,
              DynamicsScratch& scratch, const SampleObserver& observer, ExecutionResult& result)
      : model_(model),
        data_(data),
        trajectory_(trajectory),
        options_(options),
        ik_(ik),
        schedule_(schedule),
        knot_times_(knot_times),
        observer_(observer),
        result_(result),
        dt_(model.opt.timestep),
        setpoints_(spline, schedule.timing),
        // The commanded tool pose between samples (retimed): the C2 spline of the plan's
        // poses, the same path the joint spline follows through the IK solutions.
        pose_spline_(knot_times, trajectory.poses),
        warnings_before_(WarningCount(data)),
        start_time_(data.time),
        servo_(options.control.mode == ArmControl::kPositionServo),
        controller_(model, options.arm,
                    servo_ ? ServoGains(options.control) : options.control.gains),
        other_(model, OtherArm(options.arm)),
        feedforward_(scratch, options.arm) {
    for (int i = 0; i < 7; ++i) damping_(i) = model.dof_damping[controller_.dof_index(i)];
  }

  // Settles at the first sample, then runs every segment, and fills in `result`.
  void Run() {
    const Eigen::Index records = static_cast<Eigen::Index>(schedule_.record_step.size());
    result_.executed.resize(records, 6);
    result_.tracking_error_m = Eigen::VectorXd::Zero(records);
    result_.path_time_s.resize(records);
    for (Eigen::Index k = 0; k < records; ++k) result_.path_time_s(k) = schedule_.record_s[k];

    bool ok = Settle();
    if (Trouble(-1)) ok = false;
    if (ok) Record(0);
    for (Eigen::Index k = 1; k < records && ok; ++k) {
      const long substeps = schedule_.record_step[k] - schedule_.record_step[k - 1];
      ok = (servo_ && !schedule_.timing) ? LinearServoSegment(k, substeps) : TimedSegment(substeps);
      if (Trouble(static_cast<int>(k))) ok = false;
      if (ok) Record(k);
    }
    // From now on the arm holds the last sample's joints.
    controller_.SetHoldTarget(data_,
                              result_.joint_targets.row(trajectory_.poses.rows() - 1).transpose());
    FillUnreached(records);
    result_.max_tracking_error_m = result_.tracking_error_m.maxCoeff();
    result_.completed = ok;
    result_.sim_seconds = data_.time - start_time_;
  }

 private:
  // One physics step; `control` (called between mj_step1 and mj_step2) sets the executing
  // arm's torques. False on a MuJoCo error.
  template <typename Control>
  bool Step(Control&& control) {
    try {
      mj_step1(&model_, &data_);
      const ControlStep applied = control();
      saturation_.Add(applied);
      if (applied.saturated_joint >= 0) {
        ++result_.saturated_steps;
        result_.peak_effort_ratio =
            std::max(result_.peak_effort_ratio, std::abs(applied.demanded) / applied.limit);
      }
      for (int i = 0; i < 7; ++i) {
        result_.peak_effort_ratio = std::max(
            result_.peak_effort_ratio, std::abs(applied.torque(i)) / controller_.effort_limit(i));
      }
      other_.Hold(data_);
      mj_step2(&model_, &data_);
    } catch (const MujocoError& e) {
      error_ = e.what();
      return false;
    }
    ++steps_in_stretch_;
    if (options_.step_observer) options_.step_observer(model_, data_);
    return true;
  }

  // After a stretch of steps: record saturation, then a MuJoCo error or new warning as issues
  // at `sample`; true if the run must stop.
  bool Trouble(int sample) {
    if (saturation_.steps > 0) {
      result_.issues.push_back({sample, saturation_.Describe(options_.arm, steps_in_stretch_)});
    }
    saturation_ = Saturation();
    steps_in_stretch_ = 0;
    if (!error_.empty()) {
      result_.issues.push_back({sample, "MuJoCo error: " + error_});
      return true;
    }
    if (WarningCount(data_) != warnings_before_) {
      result_.issues.push_back({sample, "MuJoCo warning: " + DescribeWarnings(data_)});
      return true;
    }
    return false;
  }

  XyzRpy CommandedPose(Eigen::Index k) const {
    if (!schedule_.timing) return trajectory_.poses.row(k).transpose();
    Eigen::VectorXd pose(6), unused_velocity(6), unused_acceleration(6);
    pose_spline_.Evaluate(schedule_.record_s[k], pose, unused_velocity, unused_acceleration);
    return pose;
  }

  void Record(Eigen::Index k) {
    // mj_step2 leaves the kinematics of the state the step started from; the pose of the state
    // it reached is one step further along (at 1 m/s, 2 mm). mj_step1 recomputes all of it, so
    // this changes nothing in the simulation.
    mj_kinematics(&model_, &data_);
    const XyzRpy planned = CommandedPose(k);
    const XyzRpy done = XyzRpyNear(ik_.ToolPoseInTorso(data_), planned);
    result_.executed.row(k) = done.transpose();
    result_.tracking_error_m(k) = (done.head<3>() - planned.head<3>()).norm();
    recorded_ = k + 1;
    if (observer_) observer_(static_cast<int>(k), model_, data_);
  }

  // Holds the first sample's joints for options.settle_s. False on a MuJoCo error.
  bool Settle() {
    bool ok = true;
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
    const Eigen::VectorXd first = result_.joint_targets.row(0).transpose();
    controller_.SetHoldTarget(data_, first);
    const long settle_steps = std::lround(options_.settle_s / dt_);
    for (long s = 0; s < settle_steps && ok; ++s) {
      ok = Step([&] { return controller_.Apply(first, zero, zero, data_); });
    }
    return ok;
  }

  // The servo as planned: it moves linearly from one IK solution to the next in the segment
  // that ends at sample k. False on a MuJoCo error.
  bool LinearServoSegment(Eigen::Index k, long substeps) {
    bool ok = true;
    const Eigen::VectorXd from = result_.joint_targets.row(k - 1).transpose();
    const Eigen::VectorXd to = result_.joint_targets.row(k).transpose();
    velocity_ = (to - from) / (static_cast<double>(substeps) * dt_);
    torque_ = damping_.cwiseProduct(velocity_);  // the servo's damping feed-forward
    for (long s = 1; s <= substeps && ok; ++s, ++step_index_) {
      // As a MuJoCo position actuator: the target at the end of the step.
      const double alpha = static_cast<double>(s) / static_cast<double>(substeps);
      q_ = (1.0 - alpha) * from + alpha * to;
      ok = Step([&] { return controller_.Apply(q_, velocity_, torque_, data_); });
    }
    return ok;
  }

  // A segment of `substeps` steps along the plan's timing (retimed or as planned): the
  // feed-forward controller, or the retimed servo. False on a MuJoCo error.
  bool TimedSegment(long substeps) {
    bool ok = true;
    for (long s = 1; s <= substeps && ok; ++s, ++step_index_) {
      const double t = static_cast<double>(step_index_) * dt_;
      if (servo_) {
        // Retimed servo: the linear target at the end of the step, at s(t + dt).
        const PathTimeSample at = setpoints_.PathAt(t + dt_);
        q_ = LinearTarget(knot_times_, result_.joint_targets, at.s, &velocity_);
        velocity_ *= at.s_dot;
        torque_ = damping_.cwiseProduct(velocity_);
        ok = Step([&] { return controller_.Apply(q_, velocity_, torque_, data_); });
      } else {
        // The setpoint of the state the step starts from (time t); Euler then lands on the
        // plan at the step's end up to O(dt^2) per step.
        setpoints_.At(t, q_, qd_, qdd_);
        feedforward_.MotorTorques(q_, qd_, qdd_, torque_);
        ok = Step([&] { return controller_.Apply(q_, qd_, torque_, data_); });
      }
    }
    return ok;
  }

  // Rows never reached repeat the last recorded pose (or the plan if nothing was recorded).
  void FillUnreached(Eigen::Index records) {
    for (Eigen::Index k = recorded_; k < records; ++k) {
      if (recorded_ > 0) {
        result_.executed.row(k) = result_.executed.row(recorded_ - 1);
      } else {
        result_.executed.row(k) = CommandedPose(k).transpose();
      }
      result_.tracking_error_m(k) = recorded_ > 0 ? result_.tracking_error_m(recorded_ - 1) : 0.0;
    }
  }

  const mjModel& model_;
  mjData& data_;
  const PoseTrajectory& trajectory_;
  const ExecutionOptions& options_;
  const ArmIk& ik_;
  const Schedule& schedule_;
  const Eigen::VectorXd& knot_times_;
  const SampleObserver& observer_;
  ExecutionResult& result_;
  const double dt_;
  const Setpoints setpoints_;
  const JointSpline pose_spline_;
  const long long warnings_before_;
  const double start_time_;
  const bool servo_;
  const ArmController controller_;
  const ArmController other_;
  ArmFeedforward feedforward_;
  Eigen::VectorXd q_ = Eigen::VectorXd(7), qd_ = Eigen::VectorXd(7), qdd_ = Eigen::VectorXd(7);
  Eigen::VectorXd torque_ = Eigen::VectorXd(7), velocity_ = Eigen::VectorXd(7);
  Eigen::VectorXd damping_ = Eigen::VectorXd(7);
  std::string error_;  // a MuJoCo error during the last stretch of steps
  Saturation saturation_;
  long steps_in_stretch_ = 0;
  long step_index_ = 0;  // steps since the first sample
  Eigen::Index recorded_ = 0;
};

}  // namespace

ExecutionResult ExecuteTrajectory(const mjModel& model, mjData& data,
                                  const PoseTrajectory& trajectory, const ExecutionOptions& options,
                                  const SampleObserver& observer) {
  ValidateTrajectory(trajectory);
  options.Validate();
  RequireEulerIntegrator(model);
  const auto wall_start = std::chrono::steady_clock::now();
  const ArmIk ik(model, options.arm, options.ik);
  const double dt = model.opt.timestep;

  // 1. IK: the joint path through the samples.
  ExecutionResult result;
  JointPlan plan = SolveJointPlan(model, data, trajectory, options);
  result.joint_targets = std::move(plan.joint_targets);
  result.issues = std::move(plan.issues);

  // 2. Timing: as planned, or retimed: the same spline followed at s(t).
  Schedule schedule = PlanSchedule(trajectory, options, dt);
  const Eigen::VectorXd knot_times = KnotTimes(schedule.plan_step, dt);
  const JointSpline spline(knot_times, result.joint_targets);
  DynamicsScratch scratch(model);
  scratch.CopyPositions(data);
  result.planned_duration_s = knot_times(trajectory.poses.rows() - 1);
  result.executed_duration_s = result.planned_duration_s;
  if (options.timing == Timing::kRetimed &&
      !RetimeSchedule(data, options, spline, scratch, schedule, result)) {
    result.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    return result;
  }
  ScheduleRecording(trajectory, dt, schedule);

  // 3. Control.
  ControlLoop(model, data, trajectory, options, ik, schedule, knot_times, spline, scratch, observer,
              result)
      .Run();
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace ltldmp::sim
