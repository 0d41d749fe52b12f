#pragma once
// An episode driven one control period at a time, for closed-loop policies (the Python
// environments ltldmp.sim.PourEnv / ReachEnv): Reset() gives the scene's initial state (balls
// settled in the cup; with the PR-2 also the executor's settling at the start pose), every
// Step(target) moves the tool towards a torso-frame tool pose over one control period, and the
// task metrics can be read at any time.
//
// Why not RunEpisode: RunEpisode plans the whole trajectory before it starts (IK of every
// sample, then a C2 spline through all of them, which looks ahead), so a target that is only
// known now cannot be fed to it. A step here plans only the segment to the new target: a cubic
// Hermite curve (PR-2: in joint space through the target's IK solution; floating hands: in pose
// space) from the current setpoint and velocity to the target, ending with the segment's mean
// velocity, so the setpoint is C1 across steps. The parts are RunEpisode's: Scene's initial
// state, the same IK, controller, inverse-dynamics feed-forward and other-arm hold, the same
// tool pose and the same metrics. Same scene, options and targets: bit-identical states.

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "sim/mujoco_model.h"
#include "sim/robot/arm_controller.h"
#include "sim/robot/arm_ik.h"
#include "sim/robot/dynamics_scratch.h"
#include "sim/robot/pose.h"
#include "sim/tasks/episode.h"
#include "sim/tasks/metrics.h"
#include "sim/tasks/scene.h"

namespace ltldmp::sim {

struct SteppedEpisodeOptions {
  /// Simulated time of one Step (s); 0: the scene's sample period, episode_duration_s /
  /// (episode_samples - 1) (0.05 s, the 20 Hz of the demonstrations), rounded to whole physics
  /// steps. A period given here must be a whole multiple (>= 1) of the scene's physics step
  /// (timestep_s, 2 ms), to 1e-9 relative: the SteppedEpisode constructor throws
  /// base::InputError naming the nearest multiples otherwise.
  double control_period_s = 0;
  /// PR-2: time the start pose is held after Reset (as ExecutionOptions::settle_s), s >= 0.
  double settle_s = 0.2;
  IkOptions ik;
  /// PR-2 feedback gains (the joint trajectory controller's; the position servo is not offered).
  ArmGains gains = Pr2ArmGains();
  /// Throws base::InputError naming the bad field.
  void Validate() const;
};

/// What one Step did.
struct StepOutcome {
  /// False if MuJoCo warned or failed during the step; the episode is then stopped.
  bool ok = true;
  std::string stop_reason;
  /// Tool pose at the end of the step (torso frame; angles near the target's, not wrapped).
  XyzRpy tool = XyzRpy::Zero();
  /// |tool xyz - target xyz| at the end of the step (m).
  double tracking_error_m = 0;
  /// PR-2: physics steps of this step in which a motor asked more than its effort limit.
  long saturated_steps = 0;
  /// PR-2: false if the IK of the target did not converge (the arm went to the best
  /// configuration found; the reason is in `issues`). Always true with floating hands.
  bool ik_converged = true;
  /// IK that did not converge, torque saturation, MuJoCo warnings (sample = step index).
  std::vector<EpisodeIssue> issues;
};

class SteppedEpisode {
 public:
  /// `scene` must outlive this object. Throws base::InputError for bad options. Call
  /// Reset() before the first Step().
  explicit SteppedEpisode(const Scene& scene, SteppedEpisodeOptions options = {});
  ~SteppedEpisode();
  SteppedEpisode(const SteppedEpisode&) = delete;
  SteppedEpisode& operator=(const SteppedEpisode&) = delete;

  /// A fresh initial state (Scene::MakeInitialState; PR-2: then settle_s at the start pose).
  /// Throws MujocoError if the scene cannot be settled or (PR-2) its start pose cannot be
  /// reached; the episode is then unchanged (the state, steps and parts of before the call).
  void Reset();

  /// Moves the tool towards `target` (torso frame) over one control period. Throws
  /// base::InputError for a non-finite target and base::UsageError before Reset() or after
  /// the episode stopped (ok = false), both before anything changes. Any other exception comes
  /// from inside the step, after part of its physics ran: the episode is then stopped.
  StepOutcome Step(const XyzRpy& target);

  const Scene& scene() const { return scene_; }
  const SteppedEpisodeOptions& options() const { return options_; }
  /// Physics steps per Step and the control period they make (s).
  long physics_steps_per_step() const { return physics_steps_; }
  double control_period_s() const;
  /// Steps taken since Reset().
  int steps() const { return steps_; }
  bool stopped() const { return stopped_; }
  /// Reset() has made a state (data(), ToolPose(), Pour(), Reach() and Step() need one; they
  /// throw base::UsageError without).
  bool has_state() const { return data_ != nullptr; }
  /// The simulation state (kinematics current). Valid after Reset().
  const mjData& data() const;
  /// Simulated time since Reset() returned (s).
  double time_s() const;
  /// Tool pose now (torso frame, angles wrapped to (-pi, pi]).
  XyzRpy ToolPose() const;
  /// Pour scenes only (LTLDMP_DEMAND): where the balls are now (a ball in the air counts as spilled
  /// until it lands).
  PourMetrics Pour() const;
  /// Pour scenes only (LTLDMP_DEMAND): where the balls are now and which of them are still in
  /// flight (MeasureLivePour): a pour is over when no ball is in the cup and none in flight.
  LivePourMetrics LivePour() const;
  /// Reach scenes only (LTLDMP_DEMAND): metrics of the tool path since Reset() (PR-2: the tool at
  /// every Step; floating hands: at every physics step, as RunEpisode).
  ReachMetrics Reach() const;

 private:
  StepOutcome StepPr2(const XyzRpy& target);
  StepOutcome StepHands(const XyzRpy& target);

  const Scene& scene_;
  SteppedEpisodeOptions options_;
  long physics_steps_ = 1;
  MjDataPtr data_;
  double start_time_ = 0;
  int steps_ = 0;
  bool stopped_ = false;
  std::vector<Eigen::Vector3d> path_;  // tool positions for the reach metrics
  // The setpoint at the end of the last step and its velocity: joints (PR-2, 7) or pose
  // (floating hands, 6).
  Eigen::VectorXd setpoint_;
  Eigen::VectorXd setpoint_velocity_;
  // PR-2 only.
  std::unique_ptr<ArmIk> ik_;
  std::unique_ptr<DynamicsScratch> scratch_;
  std::unique_ptr<ArmIk> scratch_ik_;
  std::unique_ptr<ArmFeedforward> feedforward_;
  std::unique_ptr<ArmController> controller_;
  std::unique_ptr<ArmController> other_;
};

}  // namespace ltldmp::sim
