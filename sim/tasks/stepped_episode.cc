#include "sim/tasks/stepped_episode.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "base/check.h"
#include "base/input_error.h"
#include "sim/robot/execute.h"

namespace ltldmp::sim {
namespace {

// A cubic Hermite segment over [0, duration] from (p0, v0) to (p1, v1): value, first and second
// derivative at time s.
struct HermiteSegment {
  Eigen::VectorXd p0, v0, p1, v1;
  double duration = 1;

  void Evaluate(double s, Eigen::VectorXd& p, Eigen::VectorXd& v, Eigen::VectorXd& a) const {
    const double T = duration;
    const double h = s / T;
    const double h2 = h * h, h3 = h2 * h;
    p = (2 * h3 - 3 * h2 + 1) * p0 + (h3 - 2 * h2 + h) * T * v0 + (-2 * h3 + 3 * h2) * p1 +
        (h3 - h2) * T * v1;
    v = ((6 * h2 - 6 * h) * p0 + (3 * h2 - 4 * h + 1) * T * v0 + (-6 * h2 + 6 * h) * p1 +
         (3 * h2 - 2 * h) * T * v1) /
        T;
    a = ((12 * h - 6) * p0 + (6 * h - 4) * T * v0 + (-12 * h + 6) * p1 + (6 * h - 2) * T * v1) /
        (T * T);
  }
};

// The segment from the current setpoint to `target`, ending with the mean velocity of the
// segment (so a constant target comes to rest and a steadily moving one is followed smoothly).
HermiteSegment SegmentTo(const Eigen::VectorXd& setpoint, const Eigen::VectorXd& velocity,
                         const Eigen::VectorXd& target, double duration) {
  return HermiteSegment{setpoint, velocity, target, (target - setpoint) / duration, duration};
}

// Angles of `target` moved by whole turns to within half a turn of `reference`'s, so a target
// given with wrapped angles does not spin the hand around.
XyzRpy AnglesNear(const XyzRpy& target, const Eigen::VectorXd& reference) {
  XyzRpy near = target;
  for (int k = 3; k < 6; ++k) {
    near(k) = reference(k) + std::remainder(target(k) - reference(k), 2 * M_PI);
  }
  return near;
}

std::string Number(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

}  // namespace

void SteppedEpisodeOptions::Validate() const {
  if (!(std::isfinite(control_period_s) && control_period_s >= 0)) {
    throw base::InputError(
        "SteppedEpisodeOptions.control_period_s: expected >= 0 s (0: the scene's sample "
        "period), got " +
        Number(control_period_s));
  }
  if (!(std::isfinite(settle_s) && settle_s >= 0)) {
    throw base::InputError("SteppedEpisodeOptions.settle_s: expected >= 0 s, got " +
                           Number(settle_s));
  }
  ik.Validate();
}

SteppedEpisode::SteppedEpisode(const Scene& scene, SteppedEpisodeOptions options)
    : scene_(scene), options_(std::move(options)) {
  options_.Validate();
  const SceneSpec& spec = scene.spec();
  const double period =
      options_.control_period_s > 0
          ? options_.control_period_s
          : spec.episode_duration_s / static_cast<double>(spec.episode_samples - 1);
  const double timestep = scene.model().opt.timestep;
  physics_steps_ = std::max(1L, std::lround(period / timestep));
  // A given period is kept exactly or refused: rounding it silently would change the dynamics
  // the caller asked for (0.001 s would become one 2 ms step).
  const double steps = options_.control_period_s / timestep;
  if (options_.control_period_s > 0 &&
      (steps < 1 - 1e-9 || std::abs(steps - std::round(steps)) > 1e-9 * std::max(1.0, steps))) {
    const double below = std::max(1.0, std::floor(steps)) * timestep;
    const double above = std::max(1.0, std::ceil(steps)) * timestep;
    throw base::InputError(
        "SteppedEpisodeOptions.control_period_s: expected a whole multiple of the scene's "
        "physics step (timestep_s " +
        Number(timestep) + " s), got " + Number(options_.control_period_s) + " s (nearest: " +
        (below == above ? Number(below) : Number(below) + " or " + Number(above)) + " s)");
  }
}

SteppedEpisode::~SteppedEpisode() = default;

double SteppedEpisode::control_period_s() const {
  return static_cast<double>(physics_steps_) * scene_.model().opt.timestep;
}

const mjData& SteppedEpisode::data() const {
  if (!data_) throw base::UsageError("SteppedEpisode: call Reset() first");
  return *data_;
}

double SteppedEpisode::time_s() const { return data().time - start_time_; }

XyzRpy SteppedEpisode::ToolPose() const { return scene_.ToolPoseInTorso(data()); }

PourMetrics SteppedEpisode::Pour() const {
  LTLDMP_DEMAND(scene_.spec().task == Task::kPour);  // callers ask for their scene's task
  return MeasurePour(scene_, data());
}

LivePourMetrics SteppedEpisode::LivePour() const {
  LTLDMP_DEMAND(scene_.spec().task == Task::kPour);
  return MeasureLivePour(scene_, data());
}

ReachMetrics SteppedEpisode::Reach() const {
  LTLDMP_DEMAND(scene_.spec().task == Task::kReach);
  data();  // throws before Reset()
  Eigen::MatrixXd positions(static_cast<Eigen::Index>(path_.size()), 3);
  for (size_t i = 0; i < path_.size(); ++i) {
    positions.row(static_cast<Eigen::Index>(i)) = path_[i].transpose();
  }
  return MeasureReach(scene_.spec().reach, scene_.layout(), positions);
}

void SteppedEpisode::Reset() {
  // The new state and parts are made in locals and swapped in only when all of them are ready,
  // so a Reset that throws (the start pose out of reach, a warning while settling) leaves the
  // episode as it was: still running, or still waiting for its first Reset.
  MjDataPtr data = scene_.MakeInitialState();
  const mjModel& m = scene_.model();
  mjData& d = *data;
  Eigen::VectorXd setpoint;
  Eigen::VectorXd setpoint_velocity;
  std::unique_ptr<ArmIk> ik, scratch_ik;
  std::unique_ptr<DynamicsScratch> scratch;
  std::unique_ptr<ArmFeedforward> feedforward;
  std::unique_ptr<ArmController> controller, other;
  if (scene_.carrier() == Carrier::kFloatingHands) {
    setpoint = scene_.layout().left_start;
    setpoint_velocity = Eigen::VectorXd::Zero(6);
  } else {
    // The executor's parts, built once per state (the scratch copies the settled balls, as
    // ExecuteTrajectory's does at its start).
    ik = std::make_unique<ArmIk>(m, Arm::kLeft, options_.ik);
    scratch = std::make_unique<DynamicsScratch>(m);
    scratch->CopyPositions(d);
    scratch_ik = std::make_unique<ArmIk>(scratch->model(), Arm::kLeft, options_.ik);
    feedforward = std::make_unique<ArmFeedforward>(*scratch, Arm::kLeft);
    controller = std::make_unique<ArmController>(m, Arm::kLeft, options_.gains);
    other = std::make_unique<ArmController>(m, Arm::kRight);
    // MakeInitialState put the arm at the start pose by IK; hold those joints while settling,
    // as the executor holds its first sample.
    setpoint = ik->ArmQpos(d);
    setpoint_velocity = Eigen::VectorXd::Zero(7);
    controller->SetHoldTarget(d, setpoint);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
    const long settle_steps = std::lround(options_.settle_s / m.opt.timestep);
    for (long s = 0; s < settle_steps; ++s) {
      mj_step1(&m, &d);
      controller->Apply(setpoint, zero, zero, d);
      other->Hold(d);
      mj_step2(&m, &d);
    }
    const std::string warnings = DescribeWarnings(d);
    if (!warnings.empty()) {
      throw MujocoError("SteppedEpisode::Reset: MuJoCo warning while settling the arm: " +
                        warnings);
    }
  }
  mj_kinematics(&m, &d);
  std::vector<Eigen::Vector3d> path{scene_.ToolPoseInTorso(d).head<3>()};

  // Nothing below throws.
  data_ = std::move(data);
  start_time_ = data_->time;
  steps_ = 0;
  stopped_ = false;
  path_.swap(path);
  setpoint_.swap(setpoint);
  setpoint_velocity_.swap(setpoint_velocity);
  ik_ = std::move(ik);
  scratch_ik_ = std::move(scratch_ik);
  feedforward_ = std::move(feedforward);  // before the scratch it refers to is replaced
  scratch_ = std::move(scratch);
  controller_ = std::move(controller);
  other_ = std::move(other);
}

StepOutcome SteppedEpisode::Step(const XyzRpy& target) {
  if (!data_) throw base::UsageError("SteppedEpisode::Step: call Reset() first");
  if (stopped_) {
    throw base::UsageError(
        "SteppedEpisode::Step: the episode stopped (a MuJoCo warning or error, or an exception "
        "in an earlier step); call Reset() to start a new one");
  }
  if (!target.allFinite()) {
    throw base::InputError("SteppedEpisode::Step: expected a finite target pose");
  }
  StepOutcome outcome;
  try {
    outcome = scene_.carrier() == Carrier::kPr2 ? StepPr2(target) : StepHands(target);
  } catch (...) {
    // The physics may have run part of the step without the setpoint, the path and the step
    // count following it; such a state is not continued.
    stopped_ = true;
    throw;
  }
  outcome.tracking_error_m = (outcome.tool.head<3>() - target.head<3>()).norm();
  if (!outcome.ok) stopped_ = true;
  ++steps_;
  return outcome;
}

StepOutcome SteppedEpisode::StepPr2(const XyzRpy& target) {
  const mjModel& m = scene_.model();
  mjData& d = *data_;
  StepOutcome outcome;
  const IkResult solved = scratch_ik_->Solve(PoseFromXyzRpy(target), setpoint_, scratch_->data());
  if (!solved.converged) {
    outcome.ik_converged = false;
    outcome.issues.push_back({steps_, solved.reason});
  }
  const double dt = m.opt.timestep;
  const HermiteSegment segment =
      SegmentTo(setpoint_, setpoint_velocity_, solved.q, static_cast<double>(physics_steps_) * dt);
  Eigen::VectorXd q(7), qd(7), qdd(7), torque(7);
  long saturated = 0;
  std::string worst;
  double worst_ratio = 0;
  for (long s = 0; s < physics_steps_; ++s) {
    // The setpoint of the state the physics step starts from, as the executor's.
    segment.Evaluate(static_cast<double>(s) * dt, q, qd, qdd);
    try {
      mj_step1(&m, &d);
      feedforward_->MotorTorques(q, qd, qdd, torque);
      const ControlStep applied = controller_->Apply(q, qd, torque, d);
      if (applied.saturated_joint >= 0) {
        ++saturated;
        const double ratio = std::abs(applied.demanded) / applied.limit;
        if (ratio > worst_ratio) {
          worst_ratio = ratio;
          worst = ArmJointNames(Arm::kLeft)[static_cast<size_t>(applied.saturated_joint)] +
                  " asked " + Number(applied.demanded) + " N m (effort limit " +
                  Number(applied.limit) + " N m)";
        }
      }
      other_->Hold(d);
      mj_step2(&m, &d);
    } catch (const MujocoError& e) {
      outcome.ok = false;
      outcome.stop_reason = std::string("MuJoCo error: ") + e.what();
      break;
    }
    const std::string warnings = DescribeWarnings(d);
    if (!warnings.empty()) {
      outcome.ok = false;
      outcome.stop_reason = "MuJoCo warning: " + warnings;
      break;
    }
  }
  if (saturated > 0) {
    outcome.saturated_steps = saturated;
    outcome.issues.push_back({steps_, "torque limit: " + worst + " in " +
                                          std::to_string(saturated) + " of " +
                                          std::to_string(physics_steps_) + " steps"});
  }
  if (!outcome.ok) outcome.issues.push_back({steps_, outcome.stop_reason});
  setpoint_ = segment.p1;
  setpoint_velocity_ = segment.v1;
  // Between steps (and once the policy stops stepping) the arm holds the target's joints.
  controller_->SetHoldTarget(d, setpoint_);
  mj_kinematics(&m, &d);
  outcome.tool = XyzRpyNear(ik_->ToolPoseInTorso(d), target);
  path_.push_back(ToolPose().head<3>());
  return outcome;
}

StepOutcome SteppedEpisode::StepHands(const XyzRpy& target) {
  const mjModel& m = scene_.model();
  mjData& d = *data_;
  StepOutcome outcome;
  const double dt = m.opt.timestep;
  const HermiteSegment segment =
      SegmentTo(setpoint_, setpoint_velocity_, AnglesNear(target, setpoint_),
                static_cast<double>(physics_steps_) * dt);
  const int mocap = scene_.hand_mocap();
  const Eigen::Vector3d torso = scene_.layout().world_from_torso;
  Eigen::VectorXd hand(6), velocity(6), acceleration(6);
  for (long s = 1; s <= physics_steps_; ++s) {
    // The command for the end of the physics step, as RunEpisode's hand.
    segment.Evaluate(static_cast<double>(s) * dt, hand, velocity, acceleration);
    const Eigen::Vector3d pw = torso + hand.head<3>();
    const Eigen::Quaterniond quat = QuatFromRpy(hand(3), hand(4), hand(5));
    for (int c = 0; c < 3; ++c) d.mocap_pos[3 * mocap + c] = pw[c];
    d.mocap_quat[4 * mocap + 0] = quat.w();
    d.mocap_quat[4 * mocap + 1] = quat.x();
    d.mocap_quat[4 * mocap + 2] = quat.y();
    d.mocap_quat[4 * mocap + 3] = quat.z();
    try {
      mj_step(&m, &d);
    } catch (const MujocoError& e) {
      outcome.ok = false;
      outcome.stop_reason = std::string("MuJoCo error: ") + e.what();
      break;
    }
    mj_kinematics(&m, &d);
    path_.push_back(ToolPose().head<3>());
    const std::string warnings = DescribeWarnings(d);
    if (!warnings.empty()) {
      outcome.ok = false;
      outcome.stop_reason = "MuJoCo warning: " + warnings;
      break;
    }
  }
  if (!outcome.ok) outcome.issues.push_back({steps_, outcome.stop_reason});
  setpoint_ = segment.p1;
  setpoint_velocity_ = segment.v1;
  mj_kinematics(&m, &d);
  outcome.tool = XyzRpyNear(PoseFromXyzRpy(ToolPose()), target);
  return outcome;
}

}  // namespace ltldmp::sim
