#pragma once
// Evaluation videos and stills of simulated episodes: RecordEpisode runs an episode exactly as
// sim::RunEpisode does (same result, bit-identical metrics and executed path) while grabbing
// frames at the video's own rate (FrameClock, independent of the physics step) through
// EpisodeOptions::step_observer, and writes an MP4 with the planned tool path (thin blue line),
// the executed tool path so far (orange), translucent constraint regions and a caption with the
// running counts (pour: spilled / in flight / poured / left in the cup, LiveCounts) that ends
// with the episode's result (pour: spilled / poured / left; reach: bowl clearance / green
// visited / target reached, ResultCounts) and the caller's verdict. WriteEpisodeStill writes one
// PNG of a state with the same decorations (README pictures).
//
// Frames: trajectories are torso-frame tool poses (sim/tasks/scene_spec.h); everything drawn is
// converted to the world frame with scene.layout().world_from_torso (the torso is not rotated).

#include <mujoco/mujoco.h>

#include <functional>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "render/renderer.h"
#include "render/video_writer.h"
#include "sim/robot/execute.h"
#include "sim/tasks/episode.h"
#include "sim/tasks/scene.h"

namespace ltldmp::render {

struct EpisodeVideoOptions {
  /// Output file; must end in ".mp4".
  std::string path;
  /// A camera of the scene ("overview"; with the PR-2 also "head_camera"), or "free".
  std::string camera = "overview";
  /// Frame size in pixels: even, >= 2, at most the scene's offscreen buffer (640 x 480).
  int width = 640;
  int height = 480;
  /// Video frames per second, in (0, 240]. Frame k shows sim time k / fps after the initial
  /// state, so a run of T simulated seconds (PR-2: executor settling + trajectory + hold) gives
  /// floor(T * fps) + 1 frames.
  double fps = 30.0;
  /// First caption line, e.g. "pour | constrained | seed 3"; the running time and (pour) the
  /// running ball counts follow on the next line, and the last frame shows the result's counts.
  std::string caption;
  /// Optional: the verdict shown on the last frame after the counts (e.g. "satisfied").
  std::function<std::string(const sim::EpisodeResult&)> verdict;
  /// The last frame (with the result's counts) is repeated for this long after the run (s,
  /// >= 0), so the counts can be read; adds round(end_hold_s * fps) frames.
  double end_hold_s = 0.0;
  bool draw_planned = true;
  bool draw_executed = true;
  bool draw_regions = true;
  /// Encoder settings (video_writer.h).
  int crf = 23;
  VideoOptions::Speed speed = VideoOptions::Speed::kVeryfast;

  /// Throws base::InputError naming the bad field ("EpisodeVideoOptions.width: ...").
  void Validate() const;
};

/// Where the wall time of RecordEpisode went (s).
struct EpisodeVideoStats {
  int frames = 0;        // frames written
  double total_s = 0;    // whole call, incl. set-up and closing the file
  double physics_s = 0;  // the episode without the time spent in the frame grabber
  double render_s = 0;   // Renderer::Render calls (incl. the re-rendered last frame)
  double encode_s = 0;   // VideoWriter::AddFrame (pipe writes, waits for ffmpeg) and Close
  double copy_s = 0;     // positions kept to re-render the last frame, and its mj_forward
  double setup_s = 0;    // checks, Renderer construction (meshes, textures), ffmpeg start
};

/// Runs `planned` in `scene` like sim::RunEpisode(scene, planned, episode) and writes the video
/// to video.path (the file appears only when complete). Draws `regions` (world frame; see
/// PourRegions / ReachRegions) if video.draw_regions. Returns the episode result. Throws
/// base::InputError for bad options (message names the field), an unknown camera (message
/// lists the scene's cameras) or a bad trajectory, std::runtime_error naming the path if it
/// cannot be written or encoding fails. If `stats` is not null it receives the timings.
sim::EpisodeResult RecordEpisode(const sim::Scene& scene, const sim::PoseTrajectory& planned,
                                 const sim::EpisodeOptions& episode,
                                 const EpisodeVideoOptions& video,
                                 const std::vector<Region>& regions = {},
                                 EpisodeVideoStats* stats = nullptr);

/// The planned tool positions in the world frame as a thin blue line.
Path PlannedToolPath(const sim::Scene& scene, const sim::PoseTrajectory& planned);

/// Pour: the "close to the container" zone, a translucent box of half-width `radius_m` in x and
/// y around the container's axis, from the container's rim up to `height_m` above it.
/// Throws base::InputError for a reach scene or sizes that are not > 0.
std::vector<Region> PourRegions(const sim::Scene& scene, double radius_m, double height_m = 0.2);

/// Reach: the bowl's keep-out sphere of radius `bowl_keep_out_radius_m` (red) and the green
/// cube's visit zone, a sphere of spec.reach.reach_tolerance_m (green). Throws
/// base::InputError for a pour scene or a radius that is not > 0.
std::vector<Region> ReachRegions(const sim::Scene& scene, double bowl_keep_out_radius_m);

/// The running caption line of a frame at sim time `t_s` (s) of `data` (positions and
/// velocities current): pour "t = 3.00 s | spilled 1 | in flight 7 | poured 85 | left 7",
/// counted by sim::MeasureLivePour, so a ball falling from the cup to the container is in
/// flight, not spilled, and spilled + in flight is what the result would count as spilled in
/// this state; reach "t = 3.00 s".
std::string LiveCounts(const sim::Scene& scene, const mjData& data, double t_s);

/// The counts of a result as one caption line: pour "spilled 3 | poured 90 | left 7", reach
/// "bowl clearance -0.012 m | green visited: no | target reached: yes".
std::string ResultCounts(const sim::Scene& scene, const sim::EpisodeResult& result);

/// Renders `data` (positions current) of `scene` from `camera` with `decorations` and writes a
/// PNG to `path`. Same exceptions as Renderer and WritePng.
void WriteEpisodeStill(const sim::Scene& scene, const mjData& data, const std::string& camera,
                       const std::string& path, const Decorations& decorations = {},
                       int width = 640, int height = 480);

}  // namespace ltldmp::render
