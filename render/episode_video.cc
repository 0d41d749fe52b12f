#include "render/episode_video.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "base/format_number.h"
#include "base/input_error.h"
#include "render/png.h"
#include "sim/mujoco_model.h"
#include "sim/tasks/metrics.h"

namespace ltldmp::render {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

void Fail(const std::string& field, const std::string& expected, const std::string& got) {
  throw base::InputError("EpisodeVideoOptions." + field + ": expected " + expected + ", got " +
                         got);
}

std::string Num(double value) { return base::FormatSignificant(value, 6); }

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string JoinLines(const std::string& first, const std::string& second) {
  if (first.empty()) return second;
  return first + "\n" + second;
}

}  // namespace

void EpisodeVideoOptions::Validate() const {
  if (path.empty() || !EndsWith(path, ".mp4")) {
    Fail("path", "a file name ending in .mp4", "'" + path + "'");
  }
  if (camera.empty()) Fail("camera", "a camera name or \"free\"", "\"\"");
  if (width < 2 || width % 2 != 0) Fail("width", "an even number >= 2", std::to_string(width));
  if (height < 2 || height % 2 != 0) {
    Fail("height", "an even number >= 2", std::to_string(height));
  }
  if (!(std::isfinite(fps) && fps > 0 && fps <= 240)) Fail("fps", "a value in (0, 240]", Num(fps));
  if (!(std::isfinite(end_hold_s) && end_hold_s >= 0)) {
    Fail("end_hold_s", "a value >= 0 s", Num(end_hold_s));
  }
  if (crf < 0 || crf > 51) Fail("crf", "a value in [0, 51]", std::to_string(crf));
}

Path PlannedToolPath(const sim::Scene& scene, const sim::PoseTrajectory& planned) {
  sim::ValidateTrajectory(planned);
  Path path;
  path.style = Path::Style::kLine;
  path.line_width_px = 2.0;
  path.rgba = {0.1f, 0.3f, 1.0f, 1.0f};
  const Eigen::Vector3d torso = scene.layout().world_from_torso;
  for (Eigen::Index i = 0; i < planned.poses.rows(); ++i) {
    path.points.push_back(torso + planned.poses.row(i).head<3>().transpose());
  }
  return path;
}

std::vector<Region> PourRegions(const sim::Scene& scene, double radius_m, double height_m) {
  if (scene.spec().task != sim::Task::kPour) {
    throw base::InputError("PourRegions: expected a pour scene, got a reach scene");
  }
  if (!(std::isfinite(radius_m) && radius_m > 0)) {
    throw base::InputError("PourRegions: radius_m: expected > 0, got " + Num(radius_m));
  }
  if (!(std::isfinite(height_m) && height_m > 0)) {
    throw base::InputError("PourRegions: height_m: expected > 0, got " + Num(height_m));
  }
  const sim::SceneLayout& layout = scene.layout();
  const double rim = scene.spec().pour.container_inner_size.z();
  Region zone;
  zone.shape = Region::Shape::kBox;
  zone.center =
      layout.world_from_torso + layout.container + Eigen::Vector3d(0, 0, rim + 0.5 * height_m);
  zone.half_size = Eigen::Vector3d(radius_m, radius_m, 0.5 * height_m);
  zone.rgba = {0.2f, 0.8f, 0.3f, 0.25f};
  return {zone};
}

std::vector<Region> ReachRegions(const sim::Scene& scene, double bowl_keep_out_radius_m) {
  if (scene.spec().task != sim::Task::kReach) {
    throw base::InputError("ReachRegions: expected a reach scene, got a pour scene");
  }
  if (!(std::isfinite(bowl_keep_out_radius_m) && bowl_keep_out_radius_m > 0)) {
    throw base::InputError("ReachRegions: bowl_keep_out_radius_m: expected > 0, got " +
                           Num(bowl_keep_out_radius_m));
  }
  const sim::SceneLayout& layout = scene.layout();
  Region bowl;
  bowl.shape = Region::Shape::kSphere;
  bowl.center = layout.world_from_torso + layout.bowl;
  bowl.half_size = Eigen::Vector3d::Constant(bowl_keep_out_radius_m);
  bowl.rgba = {0.9f, 0.1f, 0.1f, 0.25f};
  Region green;
  green.shape = Region::Shape::kSphere;
  green.center = layout.world_from_torso + layout.green_cube;
  green.half_size = Eigen::Vector3d::Constant(scene.spec().reach.reach_tolerance_m);
  green.rgba = {0.1f, 0.9f, 0.2f, 0.35f};
  return {bowl, green};
}

std::string LiveCounts(const sim::Scene& scene, const mjData& data, double t_s) {
  const std::string time = "t = " + base::FormatFixed(t_s, 2) + " s";
  if (scene.spec().task != sim::Task::kPour) return time;
  const sim::LivePourMetrics pour = sim::MeasureLivePour(scene, data);
  return time + " | spilled " + std::to_string(pour.balls_spilled) + " | in flight " +
         std::to_string(pour.balls_in_flight) + " | poured " +
         std::to_string(pour.balls_in_container) + " | left " + std::to_string(pour.balls_in_cup);
}

std::string ResultCounts(const sim::Scene& scene, const sim::EpisodeResult& result) {
  std::string text;
  if (scene.spec().task == sim::Task::kPour) {
    text = "spilled " + std::to_string(result.pour.balls_spilled) + " | poured " +
           std::to_string(result.pour.balls_in_container) + " | left " +
           std::to_string(result.pour.balls_in_cup);
  } else {
    text = "bowl clearance " + base::FormatFixed(result.reach.bowl_clearance_m, 3) +
           " m | green visited: " + (result.reach.visited_green ? "yes" : "no") +
           " | target reached: " + (result.reach.reached_target ? "yes" : "no");
  }
  if (!result.completed) text += " | stopped: " + result.stop_reason;
  return text;
}

namespace {

// Checks every option and input before the renderer and the video file are made.
void ValidateRecording(const mjModel& model, const sim::PoseTrajectory& planned,
                       const sim::EpisodeOptions& episode, const EpisodeVideoOptions& video) {
  video.Validate();
  if (video.camera != "free") {
    try {
      FindCamera(model, video.camera);
    } catch (const base::InputError& e) {
      throw base::InputError(std::string("EpisodeVideoOptions.camera: ") + e.what());
    }
  }
  sim::ValidateTrajectory(planned);
  episode.Validate();
}

RenderOptions VideoRenderOptions(const EpisodeVideoOptions& video) {
  RenderOptions render_options;
  render_options.width = video.width;
  render_options.height = video.height;
  render_options.depth = false;
  return render_options;
}

VideoOptions WriterOptions(const EpisodeVideoOptions& video) {
  VideoOptions video_options;
  video_options.width = video.width;
  video_options.height = video.height;
  video_options.fps = video.fps;
  video_options.crf = video.crf;
  video_options.speed = video.speed;
  return video_options;
}

// The regions, the planned tool path and the (yet empty) executed one, as `video` asks;
// *executed_index: where the executed path is (or would be) in the paths.
Decorations EpisodeDecorations(const sim::Scene& scene, const sim::PoseTrajectory& planned,
                               const EpisodeVideoOptions& video, const std::vector<Region>& regions,
                               size_t* executed_index) {
  Decorations decorations;
  if (video.draw_regions) decorations.regions = regions;
  if (video.draw_planned) decorations.paths.push_back(PlannedToolPath(scene, planned));
  *executed_index = decorations.paths.size();
  if (video.draw_executed) {
    Path executed;
    executed.style = Path::Style::kLine;
    executed.line_width_px = 3.0;
    executed.rgba = {1.0f, 0.55f, 0.0f, 1.0f};
    decorations.paths.push_back(std::move(executed));
  }
  return decorations;
}

// Grabs the frames of an episode from its step observer at the video's frame rate. The last
// grabbed frame is written only when the next one is due, so the final one can be re-rendered
// with the result's counts in the caption. mj_copyData of a whole scene costs about 10 ms (the
// arena), so only the positions are kept and mj_forward rebuilds the rest once at the end (with
// the PR-2 that shows the state after the frame's step, not before it: one physics step later,
// invisible).
class FrameGrabber {
 public:
  FrameGrabber(const sim::Scene& scene, const EpisodeVideoOptions& video, Renderer& renderer,
               VideoWriter& writer, Decorations& decorations, size_t executed_index,
               EpisodeVideoStats& stats)
      : scene_(scene),
        video_(video),
        renderer_(renderer),
        writer_(writer),
        decorations_(decorations),
        executed_index_(executed_index),
        stats_(stats),
        last_(sim::MakeData(scene.model())),
        last_qpos_(static_cast<size_t>(scene.model().nq)),
        last_mocap_pos_(static_cast<size_t>(3 * scene.model().nmocap)),
        last_mocap_quat_(static_cast<size_t>(4 * scene.model().nmocap)),
        clock_(video.fps),
        tool_site_(scene.tool_site()) {}

  // After each physics step: renders a frame when one is due (and writes the one before).
  void Observe(const mjModel& m, const mjData& data) {
    const Clock::time_point grab_start = Clock::now();
    if (first_) {
      t0_ = data.time;
      first_ = false;
    }
    const double t = data.time - t0_;
    const int due = clock_.FramesDue(t);
    if (due > 0) {
      if (video_.draw_executed) {
        decorations_.paths[executed_index_].points.emplace_back(data.site_xpos[3 * tool_site_],
                                                                data.site_xpos[3 * tool_site_ + 1],
                                                                data.site_xpos[3 * tool_site_ + 2]);
      }
      Clock::time_point phase = Clock::now();
      for (int k = 0; k < pending_count_; ++k) writer_.AddFrame(pending_);
      stats_.encode_s += Seconds(phase);
      decorations_.caption = JoinLines(video_.caption, LiveCounts(scene_, data, t));
      phase = Clock::now();
      pending_ = renderer_.Render(data, video_.camera, decorations_);
      stats_.render_s += Seconds(phase);
      pending_count_ = due;
      phase = Clock::now();
      std::copy(data.qpos, data.qpos + m.nq, last_qpos_.begin());
      std::copy(data.mocap_pos, data.mocap_pos + 3 * m.nmocap, last_mocap_pos_.begin());
      std::copy(data.mocap_quat, data.mocap_quat + 4 * m.nmocap, last_mocap_quat_.begin());
      last_time_ = data.time;
      stats_.copy_s += Seconds(phase);
    }
    grabber_s_ += Seconds(grab_start);
  }

  // The last frame again, with the result's counts (and verdict) in the caption, held for
  // the video's end_hold_s.
  void Finish(const sim::EpisodeResult& result) {
    if (pending_count_ == 0) return;
    std::string final_line = ResultCounts(scene_, result);
    if (video_.verdict) final_line += " | " + video_.verdict(result);
    decorations_.caption = JoinLines(video_.caption, final_line);
    Clock::time_point phase = Clock::now();
    std::copy(last_qpos_.begin(), last_qpos_.end(), last_->qpos);
    std::copy(last_mocap_pos_.begin(), last_mocap_pos_.end(), last_->mocap_pos);
    std::copy(last_mocap_quat_.begin(), last_mocap_quat_.end(), last_->mocap_quat);
    last_->time = last_time_;
    mj_forward(&scene_.model(), last_.get());
    stats_.copy_s += Seconds(phase);
    phase = Clock::now();
    pending_ = renderer_.Render(*last_, video_.camera, decorations_);
    stats_.render_s += Seconds(phase);
    phase = Clock::now();
    const long repeats = pending_count_ + std::lround(video_.end_hold_s * video_.fps);
    for (long k = 0; k < repeats; ++k) writer_.AddFrame(pending_);
    stats_.encode_s += Seconds(phase);
  }

  // Wall time spent in Observe.
  double seconds() const { return grabber_s_; }

 private:
  const sim::Scene& scene_;
  const EpisodeVideoOptions& video_;
  Renderer& renderer_;
  VideoWriter& writer_;
  Decorations& decorations_;
  const size_t executed_index_;
  EpisodeVideoStats& stats_;
  sim::MjDataPtr last_;
  std::vector<mjtNum> last_qpos_;
  std::vector<mjtNum> last_mocap_pos_;
  std::vector<mjtNum> last_mocap_quat_;
  double last_time_ = 0;
  Frame pending_;
  int pending_count_ = 0;
  double grabber_s_ = 0;
  double t0_ = 0;
  bool first_ = true;
  FrameClock clock_;
  const int tool_site_;
};

}  // namespace

sim::EpisodeResult RecordEpisode(const sim::Scene& scene, const sim::PoseTrajectory& planned,
                                 const sim::EpisodeOptions& episode,
                                 const EpisodeVideoOptions& video,
                                 const std::vector<Region>& regions, EpisodeVideoStats* stats) {
  const Clock::time_point start = Clock::now();
  const mjModel& model = scene.model();
  ValidateRecording(model, planned, episode, video);
  Renderer renderer(model, VideoRenderOptions(video));
  VideoWriter writer(video.path, WriterOptions(video));
  size_t executed_index = 0;
  Decorations decorations = EpisodeDecorations(scene, planned, video, regions, &executed_index);

  EpisodeVideoStats local;
  local.setup_s = Seconds(start);
  FrameGrabber grabber(scene, video, renderer, writer, decorations, executed_index, local);
  sim::EpisodeOptions options = episode;
  options.step_observer = [&](const mjModel& m, const mjData& data) {
    if (episode.step_observer) episode.step_observer(m, data);
    grabber.Observe(m, data);
  };
  sim::EpisodeResult result = sim::RunEpisode(scene, planned, options);
  local.physics_s = result.wall_seconds - grabber.seconds();
  grabber.Finish(result);
  const Clock::time_point close_start = Clock::now();
  writer.Close();
  local.encode_s += Seconds(close_start);
  local.frames = writer.frames_written();
  local.total_s = Seconds(start);
  if (stats != nullptr) *stats = local;
  return result;
}

void WriteEpisodeStill(const sim::Scene& scene, const mjData& data, const std::string& camera,
                       const std::string& path, const Decorations& decorations, int width,
                       int height) {
  RenderOptions options;
  options.width = width;
  options.height = height;
  options.depth = false;
  Renderer renderer(scene.model(), options);
  WritePng(path, renderer.Render(data, camera, decorations));
}

}  // namespace ltldmp::render
