#pragma once
// Episodes as robomimic datasets (robomimic/dataset.h, docs/hdf5.md) and back: a tool
// trajectory stepped through the scene one sample per control period, as ltldmp.sim.PourEnv /
// ReachEnv step it, recorded with the environments' observations (split into named keys),
// rewards, the simulator state before every action and optional camera frames; and the
// demonstrations such a file holds, for training (`ltldmp run` with the robot kind's
// `demonstrations` setting). `ltldmp record`, the robot kind's `record` setting and
// ltldmp.sim.export_hdf5 / load_hdf5 all go through here and robomimic/.
//
// Why stepping and not sim::RunEpisode: a robomimic dataset is replayed action by action in
// an environment, so its actions must be the targets of environment steps from the recorded
// states. RunEpisode plans the whole path ahead (its spline looks ahead, retiming may slow it),
// so its execution has no per-step actions; the recorded episode of a plan is therefore the
// plan's samples sent to a sim::SteppedEpisode one per step (what PourEnv.step does), which
// follows the plan closely but not bit-identically to RunEpisode.

#include <mujoco/mujoco.h>

#include <cstdint>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "robomimic/dataset.h"
#include "sim/tasks/scene.h"
#include "sim/tasks/scene_spec.h"
#include "sim/tasks/stepped_episode.h"

namespace ltldmp::experiments {

/// The observation keys of a task's environment, in the order of the environment's flat
/// observation vector, with their sizes (pour: tool_pose 6, tool_velocity 3, container 3,
/// ball_fractions 3; reach: tool_pose 6, tool_velocity 3, red_cube 3, bowl 3, green_cube 3).
std::vector<std::pair<std::string, int>> ObservationKeys(sim::Task task);

/// The simulator state robomimic calls `states`: MuJoCo's time, qpos, qvel, act, mocap_pos and
/// mocap_quat, one flat float64 vector (StateSize(model) values).
std::vector<double> SimulatorState(const mjModel& model, const mjData& data);
int StateSize(const mjModel& model);

struct RecordOptions {
  /// Control period and PR-2 settling (the environments' defaults: the scene's sample period).
  sim::SteppedEpisodeOptions stepping;
  /// Time the last pose is held after the trajectory, in whole steps (s >= 0; the default, as
  /// run_episode's hold, lets flying balls land before the last rewards).
  double hold_s = 1.0;
  /// Non-empty: also record this camera's frames as obs/<camera>_image, uint8 H x W x 3.
  std::string camera;
  int image_width = 84;
  int image_height = 84;
  /// Throws base::InputError naming the bad field.
  void Validate() const;
};

/// Steps `trajectory` through a SteppedEpisode of `scene` from its reset: one step per sample
/// (the first targets sample 0, the start pose), then the hold. Returns the demo: actions = the
/// targets (N x 6, N = samples + hold steps), obs / next_obs before / after each step
/// (ObservationKeys; the pour's ball fractions in the cup, in the container, spilled), rewards
/// as the environments' (pour: the change of balls_in_container - balls_spilled; reach:
/// -distance to the red cube, -1 more inside the bowl's radius), dones (1 at the last step),
/// states before each step, and the attributes layout_seed (the scene's) and plan_samples (the
/// trajectory's T). A step that stops the simulation (a MuJoCo warning) ends the demo there.
/// Throws base::InputError for bad options or a trajectory of fewer than 2 samples,
/// sim::MujocoError when the scene cannot be reset.
robomimic::Demo RecordTrajectory(const sim::Scene& scene, const sim::PoseTrajectory& trajectory,
                                 const RecordOptions& options = {});

/// data/env_args for episodes of `spec`'s task: {"env_name": "pour"|"reach", "type": 2 (robomimic's
/// gym-like type), "env_kwargs": {scene, carrier, control_period_s, settle_s}, "ltldmp":
/// {"state": the layout of states, "observation": ObservationKeys, "version"}}.
std::string EnvArgsJson(const sim::SceneSpec& spec, const std::string& scene_path,
                        sim::Carrier carrier, const RecordOptions& options,
                        const sim::Scene& example);

/// One demonstration of a dataset, for training: the tool trajectory and the layout it was
/// recorded in.
struct DatasetDemonstration {
  std::string name;  // "demo_<i>"
  std::uint64_t layout_seed = 0;
  sim::PoseTrajectory trajectory;  // spec.episode_samples samples over spec.episode_duration_s
};

/// The demonstrations of `dataset` (read from `path`, named in messages) for scenes of `spec`:
/// those of mask/train when the file has a mask, else every demo, in order. The trajectory of a
/// demo is its first plan_samples actions (all of them without the attribute), which must be 6-D
/// tool poses (torso frame), resampled linearly in time to spec.episode_samples when their count
/// differs; the layout is that of the attribute layout_seed. Throws base::InputError naming the
/// file and the demo for a missing layout_seed, actions that are not N x 6, fewer than 2 plan
/// samples, a plan_samples beyond N, an observation of the other task, or no demo to train on.
std::vector<DatasetDemonstration> DemonstrationsOf(const robomimic::Dataset& dataset,
                                                   const sim::SceneSpec& spec,
                                                   const std::string& path);

}  // namespace ltldmp::experiments
