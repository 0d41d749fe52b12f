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

sim::EpisodeResult RecordEpisode(const sim::Scene& scene, const sim::PoseTrajectory& planned,
                                 const sim::EpisodeOptions& episode,
                                 const EpisodeVideoOptions& video,
                                 const std::vector<Region>& regions, EpisodeVideoStats* stats) {
  const Clock::time_point start = Clock::now();
  video.Validate();
  const mjModel& model = scene.model();
  if (video.camera != "free") {
    try {
      FindCamera(model, video.camera);
    } catch (const base::InputError& e) {
      throw base::InputError(std::string("EpisodeVideoOptions.camera: ") + e.what());
    }
  }
  sim::ValidateTrajectory(planned);
  episode.Validate();

  RenderOptions render_options;
  render_options.width = video.width;
  render_options.height = video.height;
  render_options.depth = false;
  Renderer renderer(model, render_options);
  VideoOptions video_options;
  video_options.width = video.width;
  video_options.height = video.height;
  video_options.fps = video.fps;
  video_options.crf = video.crf;
  video_options.speed = video.speed;
  VideoWriter writer(video.path, video_options);

  Decorations decorations;
  if (video.draw_regions) decorations.regions = regions;
  if (video.draw_planned) decorations.paths.push_back(PlannedToolPath(scene, planned));
  const size_t executed_index = decorations.paths.size();
  if (video.draw_executed) {
    Path executed;
    executed.style = Path::Style::kLine;
    executed.line_width_px = 3.0;
    executed.rgba = {1.0f, 0.55f, 0.0f, 1.0f};
    decorations.paths.push_back(std::move(executed));
  }

  EpisodeVideoStats local;
  local.setup_s = Seconds(start);
  // The last grabbed frame is written only when the next one is due, so the final one can be
  // re-rendered with the result's counts in the caption. mj_copyData of a whole scene costs
  // about 10 ms (the arena), so only the positions are kept and mj_forward rebuilds the rest
  // once at the end (with the PR-2 that shows the state after the frame's step, not before it:
  // one physics step later, invisible).
  sim::MjDataPtr last = sim::MakeData(model);
  std::vector<mjtNum> last_qpos(static_cast<size_t>(model.nq));
  std::vector<mjtNum> last_mocap_pos(static_cast<size_t>(3 * model.nmocap));
  std::vector<mjtNum> last_mocap_quat(static_cast<size_t>(4 * model.nmocap));
  double last_time = 0;
  Frame pending;
  int pending_count = 0;
  double grabber_s = 0;
  double t0 = 0;
  bool first = true;
  FrameClock clock(video.fps);
  const int tool_site = scene.tool_site();

  sim::EpisodeOptions options = episode;
  options.step_observer = [&](const mjModel& m, const mjData& data) {
    if (episode.step_observer) episode.step_observer(m, data);
    const Clock::time_point grab_start = Clock::now();
    if (first) {
      t0 = data.time;
      first = false;
    }
    const double t = data.time - t0;
    const int due = clock.FramesDue(t);
    if (due > 0) {
      if (video.draw_executed) {
        decorations.paths[executed_index].points.emplace_back(data.site_xpos[3 * tool_site],
                                                              data.site_xpos[3 * tool_site + 1],
                                                              data.site_xpos[3 * tool_site + 2]);
      }
      Clock::time_point phase = Clock::now();
      for (int k = 0; k < pending_count; ++k) writer.AddFrame(pending);
      local.encode_s += Seconds(phase);
      decorations.caption = JoinLines(video.caption, LiveCounts(scene, data, t));
      phase = Clock::now();
      pending = renderer.Render(data, video.camera, decorations);
      local.render_s += Seconds(phase);
      pending_count = due;
      phase = Clock::now();
      std::copy(data.qpos, data.qpos + m.nq, last_qpos.begin());
      std::copy(data.mocap_pos, data.mocap_pos + 3 * m.nmocap, last_mocap_pos.begin());
      std::copy(data.mocap_quat, data.mocap_quat + 4 * m.nmocap, last_mocap_quat.begin());
      last_time = data.time;
      local.copy_s += Seconds(phase);
    }
    grabber_s += Seconds(grab_start);
  };
  sim::EpisodeResult result = sim::RunEpisode(scene, planned, options);
  local.physics_s = result.wall_seconds - grabber_s;

  if (pending_count > 0) {
    std::string final_line = ResultCounts(scene, result);
    if (video.verdict) final_line += " | " + video.verdict(result);
    decorations.caption = JoinLines(video.caption, final_line);
    Clock::time_point phase = Clock::now();
    std::copy(last_qpos.begin(), last_qpos.end(), last->qpos);
    std::copy(last_mocap_pos.begin(), last_mocap_pos.end(), last->mocap_pos);
    std::copy(last_mocap_quat.begin(), last_mocap_quat.end(), last->mocap_quat);
    last->time = last_time;
    mj_forward(&model, last.get());
    local.copy_s += Seconds(phase);
    phase = Clock::now();
    pending = renderer.Render(*last, video.camera, decorations);
    local.render_s += Seconds(phase);
    phase = Clock::now();
    const long repeats = pending_count + std::lround(video.end_hold_s * video.fps);
    for (long k = 0; k < repeats; ++k) writer.AddFrame(pending);
    local.encode_s += Seconds(phase);
  }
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
