#include "render/episode_video.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "render/png.h"
#include "sim/tasks/demonstrator.h"
#include "tests/support/episode_equality.h"
#include "tests/support/ffprobe.h"
#include "tests/support/place_ball.h"
#include "tests/support/scratch_dir.h"

namespace ltldmp::render {
namespace {

using ::ltldmp::test::EpisodesBitEqual;
using ::ltldmp::test::PlaceBall;
using ::ltldmp::test::ProbeVideo;
using ::ltldmp::test::ScratchDir;
using ::testing::AllOf;
using ::testing::HasSubstr;

// A 1 s pour with 10 balls and floating hands: fast enough for a unit test.
struct ShortPour {
  sim::SceneSpec spec;
  sim::SceneLayout layout;
  std::unique_ptr<sim::Scene> scene;
  sim::PoseTrajectory planned;
  ShortPour() {
    spec.pour.ball_count = 10;
    spec.episode_duration_s = 1.0;
    spec.episode_samples = 21;
    layout = sim::SampleLayout(spec, 3);
    scene = std::make_unique<sim::Scene>(spec, layout);
    sim::DemonstratorOptions demo;
    demo.pour_style = sim::PourStyle::kCareful;
    planned = sim::ScriptedDemonstration(spec, layout, 3, demo);
  }
};

EpisodeVideoOptions SmallVideo(const std::string& path) {
  EpisodeVideoOptions video;
  video.path = path;
  video.width = 320;
  video.height = 240;
  video.fps = 30;
  video.caption = "pour | test | seed 3";
  video.speed = VideoOptions::Speed::kUltrafast;
  return video;
}

TEST(RecordEpisode, ShortPourGivesAnH264VideoWithOneFramePerPeriodAndTheSameResult) {
  const ScratchDir dir;
  const ShortPour pour;
  sim::EpisodeOptions episode;
  episode.hold_after_s = 0.5;
  const std::string path = dir.File("short.mp4");
  EpisodeVideoOptions video = SmallVideo(path);
  int verdict_calls = 0;
  video.verdict = [&](const sim::EpisodeResult&) {
    ++verdict_calls;
    return std::string("ok");
  };
  EpisodeVideoStats stats;
  const sim::EpisodeResult recorded = RecordEpisode(*pour.scene, pour.planned, episode, video,
                                                    PourRegions(*pour.scene, 0.08), &stats);
  const sim::EpisodeResult plain = sim::RunEpisode(*pour.scene, pour.planned, episode);

  EXPECT_TRUE(recorded.completed) << recorded.stop_reason;
  EXPECT_TRUE(EpisodesBitEqual(recorded, plain));
  EXPECT_EQ(verdict_calls, 1);

  // The video's time axis is executed time: retimed (the default), the motion lasts until
  // its last executed sample, which may be later than the plan's 1 s.
  const double move_s = static_cast<double>(recorded.executed.rows() - 1) / 20.0;
  EXPECT_GE(move_s, 1.0 - 1e-12);
  const int expected_frames = static_cast<int>(std::floor((move_s + 0.5) * 30)) + 1;
  EXPECT_NEAR(stats.frames, expected_frames, 1);
  const std::map<std::string, std::string> probe = ProbeVideo(path);
  ASSERT_EQ(probe.count("nb_read_frames"), 1u) << "ffprobe could not read " << path;
  EXPECT_NEAR(std::stoi(probe.at("nb_read_frames")), expected_frames, 1);
  EXPECT_EQ(std::stoi(probe.at("nb_read_frames")), stats.frames);
  EXPECT_EQ(probe.at("codec_name"), "h264");
  EXPECT_EQ(probe.at("width"), "320");
  EXPECT_EQ(probe.at("height"), "240");
  EXPECT_GT(stats.render_s, 0);
  EXPECT_GT(stats.physics_s, 0);
}

TEST(RecordEpisode, EndHoldRepeatsTheLastFrame) {
  const ScratchDir dir;
  const ShortPour pour;
  sim::EpisodeOptions episode;
  episode.hold_after_s = 0;
  const std::string path = dir.File("end_hold.mp4");
  EpisodeVideoOptions video = SmallVideo(path);
  video.fps = 10;
  video.end_hold_s = 1.0;
  EpisodeVideoStats stats;
  const sim::EpisodeResult recorded =
      RecordEpisode(*pour.scene, pour.planned, episode, video, {}, &stats);
  // floor(motion s * 10 fps) + 1, then 1 s at 10 fps (the motion as executed, see above).
  const double move_s = static_cast<double>(recorded.executed.rows() - 1) / 20.0;
  const int expected_frames = static_cast<int>(std::floor(move_s * 10)) + 1 + 10;
  EXPECT_NEAR(stats.frames, expected_frames, 1);
  const std::map<std::string, std::string> probe = ProbeVideo(path);
  ASSERT_EQ(probe.count("nb_read_frames"), 1u) << "ffprobe could not read " << path;
  EXPECT_EQ(std::stoi(probe.at("nb_read_frames")), stats.frames);
}

TEST(EpisodeVideoOptions, NegativeEndHoldIsRejected) {
  EpisodeVideoOptions video = SmallVideo("/tmp/x.mp4");
  video.end_hold_s = -1;
  EXPECT_THAT([&] { video.Validate(); },
              ::testing::ThrowsMessage<base::InputError>(
                  "EpisodeVideoOptions.end_hold_s: expected a value >= 0 s, got -1"));
}

// Pixel (column, row) where world point `p` appears through camera `camera_id`; MuJoCo cameras
// look along their -z axis with +y up.
Eigen::Vector2d Project(const mjModel& model, const mjData& data, int camera_id, int width,
                        int height, const Eigen::Vector3d& p) {
  const Eigen::Vector3d position(data.cam_xpos + 3 * camera_id);
  const Eigen::Matrix3d rotation =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data.cam_xmat + 9 * camera_id);
  const Eigen::Vector3d c = rotation.transpose() * (p - position);
  const double f = 0.5 * height / std::tan(0.5 * model.cam_fovy[camera_id] * M_PI / 180.0);
  return Eigen::Vector2d(0.5 * width + f * c.x() / -c.z(), 0.5 * height - f * c.y() / -c.z());
}

TEST(WriteEpisodeStill, PlannedPathIsBlueWhereItsPointsProject) {
  const ScratchDir dir;
  const ShortPour pour;
  const sim::MjDataPtr data = pour.scene->MakeInitialState();
  const Path planned = PlannedToolPath(*pour.scene, pour.planned);
  ASSERT_EQ(planned.points.size(), static_cast<size_t>(pour.planned.poses.rows()));
  Decorations decorations;
  decorations.paths.push_back(planned);
  const std::string with_path = dir.File("with_path.png");
  const std::string without_path = dir.File("without_path.png");
  WriteEpisodeStill(*pour.scene, *data, "overview", with_path, decorations);
  WriteEpisodeStill(*pour.scene, *data, "overview", without_path);
  const RgbImage a = ReadPng(with_path);
  const RgbImage b = ReadPng(without_path);
  ASSERT_EQ(a.width, 640);
  ASSERT_EQ(a.height, 480);

  const mjModel& model = pour.scene->model();
  const int camera = FindCamera(model, "overview");
  int checked = 0;
  int blue = 0;
  // Points of the second half of the plan: away from the hand that starts at the first one.
  for (size_t i = planned.points.size() / 2; i < planned.points.size(); ++i) {
    const Eigen::Vector2d pixel =
        Project(model, *data, camera, a.width, a.height, planned.points[i]);
    const int u = static_cast<int>(std::lround(pixel.x()));
    const int v = static_cast<int>(std::lround(pixel.y()));
    if (u < 2 || v < 2 || u >= a.width - 2 || v >= a.height - 2) continue;
    ++checked;
    bool found = false;
    for (int dv = -2; dv <= 2 && !found; ++dv) {
      for (int du = -2; du <= 2 && !found; ++du) {
        const size_t k = 3 * (static_cast<size_t>(v + dv) * a.width + (u + du));
        const int r = a.rgb[k], g = a.rgb[k + 1], bl = a.rgb[k + 2];
        const bool changed =
            a.rgb[k] != b.rgb[k] || a.rgb[k + 1] != b.rgb[k + 1] || a.rgb[k + 2] != b.rgb[k + 2];
        found = changed && bl > r + 60 && bl > g + 30;
      }
    }
    if (found) ++blue;
  }
  ASSERT_GT(checked, 5);
  EXPECT_GE(blue, checked * 3 / 4) << blue << " of " << checked << " projected points are blue";
}

TEST(EpisodeVideoOptions, OddWidthIsRejectedWithTheField) {
  EpisodeVideoOptions video = SmallVideo("/tmp/x.mp4");
  video.width = 321;
  EXPECT_THAT([&] { video.Validate(); },
              ::testing::ThrowsMessage<base::InputError>(
                  "EpisodeVideoOptions.width: expected an even number >= 2, got 321"));
}

TEST(EpisodeVideoOptions, PathWithoutMp4IsRejected) {
  EpisodeVideoOptions video = SmallVideo("/tmp/x.avi");
  EXPECT_THAT([&] { video.Validate(); },
              ::testing::ThrowsMessage<base::InputError>(
                  "EpisodeVideoOptions.path: expected a file name ending in .mp4, got "
                  "'/tmp/x.avi'"));
}

TEST(RecordEpisode, UnknownCameraIsRejectedWithTheSceneCameras) {
  const ScratchDir dir;
  const ShortPour pour;
  EpisodeVideoOptions video = SmallVideo(dir.File("camera.mp4"));
  video.camera = "side";
  EXPECT_THAT(
      [&] { RecordEpisode(*pour.scene, pour.planned, {}, video); },
      ::testing::ThrowsMessage<base::InputError>(AllOf(
          HasSubstr("EpisodeVideoOptions.camera"), HasSubstr("'side'"), HasSubstr("overview"))));
}

TEST(RecordEpisode, UnwritablePathIsRejectedWithThePath) {
  const ShortPour pour;
  // Below a regular file: no folder can be created there, not even by root.
  const ScratchDir dir;
  const std::string file = dir.Write("plain", "not a folder\n").string();
  const std::string path = file + "/episode.mp4";
  const EpisodeVideoOptions video = SmallVideo(path);
  EXPECT_THAT([&] { RecordEpisode(*pour.scene, pour.planned, {}, video); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr(path)));
}

TEST(ResultCounts, PourCountsNameSpilledPouredAndLeft) {
  const ShortPour pour;
  sim::EpisodeResult result;
  result.completed = true;
  result.pour.balls_spilled = 1;
  result.pour.balls_in_container = 8;
  result.pour.balls_in_cup = 1;
  EXPECT_EQ(ResultCounts(*pour.scene, result), "spilled 1 | poured 8 | left 1");
  result.completed = false;
  result.stop_reason = "MuJoCo warning";
  EXPECT_EQ(ResultCounts(*pour.scene, result),
            "spilled 1 | poured 8 | left 1 | stopped: MuJoCo warning");
}

TEST(LiveCounts, PourCaptionTellsInFlightFromSpilled) {
  const ShortPour pour;
  const sim::Scene& scene = *pour.scene;
  sim::MjDataPtr data = scene.MakeInitialState();
  mj_forward(&scene.model(), data.get());
  EXPECT_EQ(LiveCounts(scene, *data, 0),
            "t = 0.00 s | spilled 0 | in flight 0 | poured 0 | left 10");
  const double r = pour.spec.pour.ball_radius_m;
  const Eigen::Vector3d container(data->xpos + 3 * scene.container_body());
  // Ball 0 falls beside the container, above its rim; ball 1 lies on the floor; ball 2 lies in
  // the container.
  PlaceBall(scene, *data, 0, container + Eigen::Vector3d(0.3, 0, 0.4), Eigen::Vector3d(0, 0, -2));
  PlaceBall(scene, *data, 1, Eigen::Vector3d(1.5, 1.0, r - 1e-4), Eigen::Vector3d::Zero());
  PlaceBall(scene, *data, 2, container + Eigen::Vector3d(0, 0, r), Eigen::Vector3d::Zero());
  mj_forward(&scene.model(), data.get());
  EXPECT_EQ(LiveCounts(scene, *data, 3.0),
            "t = 3.00 s | spilled 1 | in flight 1 | poured 1 | left 7");

  sim::SceneSpec reach_spec;
  reach_spec.task = sim::Task::kReach;
  const sim::Scene reach(reach_spec, sim::SampleLayout(reach_spec, 0));
  sim::MjDataPtr reach_data = reach.MakeInitialState();
  EXPECT_EQ(LiveCounts(reach, *reach_data, 1.5), "t = 1.50 s");
}

// The running counts of a caption line: spilled, in flight, poured, left.
struct CaptionCounts {
  int spilled = -1, in_flight = -1, poured = -1, left = -1;
};
CaptionCounts ParseCounts(const std::string& line) {
  CaptionCounts c;
  double t = 0;
  EXPECT_EQ(std::sscanf(line.c_str(), "t = %lf s | spilled %d | in flight %d | poured %d | left %d",
                        &t, &c.spilled, &c.in_flight, &c.poured, &c.left),
            5)
      << line;
  return c;
}

TEST(RecordEpisode, SpilledCountOfTheCaptionEndsAtTheResults) {
  // The early-tipping pour (balls fly towards the container and some miss it) with 20 balls
  // and floating hands, recorded; the caption line of every physics step's state is kept.
  const ScratchDir dir;
  sim::SceneSpec spec;
  spec.pour.ball_count = 20;
  const sim::SceneLayout layout = sim::SampleLayout(spec, 5);
  const sim::Scene scene(spec, layout);
  const sim::PoseTrajectory planned = sim::ScriptedDemonstration(spec, layout, 5);
  std::vector<std::string> lines;
  sim::EpisodeOptions episode;
  episode.step_observer = [&](const mjModel&, const mjData& data) {
    lines.push_back(LiveCounts(scene, data, data.time));
  };
  EpisodeVideoOptions video = SmallVideo(dir.File("tip_early.mp4"));
  video.fps = 10;
  const sim::EpisodeResult result = RecordEpisode(scene, planned, episode, video);
  ASSERT_TRUE(result.completed) << result.stop_reason;
  ASSERT_FALSE(lines.empty());
  ASSERT_GT(result.pour.balls_spilled, 0) << "expected an early-tipping pour to spill";

  // The last state is the one the result was measured in: every ball has landed, and the
  // caption says what the result says.
  const CaptionCounts end = ParseCounts(lines.back());
  EXPECT_EQ(end.in_flight, 0) << lines.back();
  EXPECT_EQ(end.spilled, result.pour.balls_spilled) << lines.back();
  EXPECT_EQ(end.poured, result.pour.balls_in_container) << lines.back();
  EXPECT_EQ(end.left, result.pour.balls_in_cup) << lines.back();
  EXPECT_THAT(ResultCounts(scene, result),
              HasSubstr("spilled " + std::to_string(result.pour.balls_spilled) + " |"));
  // On the way, balls were in flight (counted as spilled by the final rule), and the spilled
  // count never fell: a ball counted spilled has landed outside and stays there.
  int most_in_flight = 0, spilled_before = 0;
  for (const std::string& line : lines) {
    const CaptionCounts c = ParseCounts(line);
    EXPECT_EQ(c.spilled + c.in_flight + c.poured + c.left, 20) << line;
    most_in_flight = std::max(most_in_flight, c.in_flight);
    EXPECT_GE(c.spilled, spilled_before) << line;
    spilled_before = c.spilled;
  }
  EXPECT_GT(most_in_flight, 0);
}

TEST(PourRegions, ZoneSitsAboveTheContainerRim) {
  const ShortPour pour;
  const std::vector<Region> regions = PourRegions(*pour.scene, 0.08, 0.2);
  ASSERT_EQ(regions.size(), 1u);
  const Eigen::Vector3d container = pour.layout.world_from_torso + pour.layout.container;
  const double rim = pour.spec.pour.container_inner_size.z();
  EXPECT_EQ(regions[0].shape, Region::Shape::kBox);
  EXPECT_NEAR((regions[0].center - (container + Eigen::Vector3d(0, 0, rim + 0.1))).norm(), 0,
              1e-12);
  EXPECT_NEAR((regions[0].half_size - Eigen::Vector3d(0.08, 0.08, 0.1)).norm(), 0, 1e-12);
  EXPECT_THAT([&] { ReachRegions(*pour.scene, 0.1); },
              ::testing::ThrowsMessage<base::InputError>(
                  "ReachRegions: expected a reach scene, got a pour scene"));
}

}  // namespace
}  // namespace ltldmp::render
