#pragma once
// One episode of a tool trajectory in a scene file's scene, as `ltldmp sim` and
// ltldmp.sim.run_episode run it, and the scripted demonstration of `ltldmp demo` and
// ltldmp.sim.demonstration: the work both front ends share, so they run the same thing.

#include <cstdint>
#include <string>

#include "base/input_error.h"
#include "sim/robot/arm_controller.h"
#include "sim/robot/arm_retiming.h"
#include "sim/tasks/demonstrator.h"
#include "sim/tasks/episode.h"
#include "sim/tasks/scene.h"
#include "sim/tasks/scene_spec.h"

namespace ltldmp::experiments {

struct SimEpisodeArgs {
  std::string scene_path;       // scene YAML (experiments/robot/scene_config.h)
  std::string trajectory_path;  // trajectory CSV `t,x,y,z,roll,pitch,yaw`; any T >= 2 samples,
                                // the duration is the last t
  std::uint64_t seed = 0;       // layout seed (sim::SampleLayout)
  sim::Carrier carrier = sim::Carrier::kPr2;
  sim::Timing execution = sim::Timing::kRetimed;  // retimed within the arm's limits or as planned
  sim::ArmControl controller = sim::ArmControl::kJointTrajectory;  // how the PR-2 arm follows
  double hold_s = 1.0;                // time the last pose is held before the metrics (s, >= 0)
  std::string video_path;             // non-empty: also write an MP4 of the episode
  std::string camera = "overview";    // the video's camera
};

// What ran: the scene file's spec, the seed's layout, the trajectory and the result.
struct SimEpisode {
  sim::SceneSpec spec;
  sim::SceneLayout layout;
  sim::PoseTrajectory trajectory;
  sim::EpisodeResult result;
};

// The episode (and its video when args.video_path is set). `trajectory`, if given, is run
// instead of the file args.trajectory_path (whose file name then only appears in the video's
// caption). Throws for bad input: base::InputError for bad options, runner::ConfigError
// for the scene file, sim::TrajectoryFormatError for the trajectory file, sim::MujocoError for
// a scene that cannot be built or settled, std::runtime_error if the video cannot be written.
SimEpisode RunSimEpisode(const SimEpisodeArgs& args,
                         const sim::PoseTrajectory* trajectory = nullptr);

// The scripted demonstration of the scene file's scene of `seed` (sim/tasks/demonstrator.h).
// Throws runner::ConfigError for a bad scene file.
sim::PoseTrajectory DemonstrationOf(const std::string& scene_path, std::uint64_t seed,
                                    sim::PourStyle style);

}  // namespace ltldmp::experiments
