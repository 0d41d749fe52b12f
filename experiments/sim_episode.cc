#include "experiments/sim_episode.h"

#include <filesystem>
#include <vector>

#include "experiments/robot/robot_learning.h"
#include "experiments/robot/scene_config.h"
#include "render/episode_video.h"
#include "sim/tasks/trajectory_io.h"

namespace ltldmp::experiments {
namespace {

sim::EpisodeResult RecordEpisode(const SimEpisodeArgs& args, const sim::Scene& scene,
                                 const SimEpisode& episode, const sim::EpisodeOptions& options) {
  render::EpisodeVideoOptions video;
  video.path = args.video_path;
  video.camera = args.camera;
  video.caption = sim::TaskName(episode.spec.task) + " | seed " + std::to_string(args.seed) +
                  " | " + std::filesystem::path(args.trajectory_path).filename().string();
  video.end_hold_s = 1.0;
  const std::vector<render::Region> regions =
      episode.spec.task == sim::Task::kPour
          ? render::PourRegions(scene, robot::kPourOverContainerRadiusM)
          : render::ReachRegions(scene, robot::kReachBowlClearanceM);
  return render::RecordEpisode(scene, episode.trajectory, options, video, regions);
}

}  // namespace

SimEpisode RunSimEpisode(const SimEpisodeArgs& args, const sim::PoseTrajectory* trajectory) {
  sim::EpisodeOptions options;
  options.hold_after_s = args.hold_s;
  options.execution.control.mode = args.controller;
  options.execution.timing = args.execution;
  options.Validate();
  SimEpisode episode;
  episode.spec = robot::LoadSceneConfig(args.scene_path);
  // Read before the scene is built (which takes a while), so a typo fails fast.
  episode.trajectory =
      trajectory != nullptr ? *trajectory : sim::ReadTrajectoryCsv(args.trajectory_path);
  sim::ValidateTrajectory(episode.trajectory);
  episode.layout = sim::SampleLayout(episode.spec, args.seed);
  const sim::Scene scene(episode.spec, episode.layout, args.carrier);
  episode.result = args.video_path.empty()
                       ? sim::RunEpisode(scene, episode.trajectory, options)
                       : RecordEpisode(args, scene, episode, options);
  return episode;
}

sim::PoseTrajectory DemonstrationOf(const std::string& scene_path, std::uint64_t seed,
                                    sim::PourStyle style) {
  const sim::SceneSpec spec = robot::LoadSceneConfig(scene_path);
  const sim::SceneLayout layout = sim::SampleLayout(spec, seed);
  sim::DemonstratorOptions options;
  options.pour_style = style;
  return sim::ScriptedDemonstration(spec, layout, seed, options);
}

}  // namespace ltldmp::experiments
