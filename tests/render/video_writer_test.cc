#include "render/video_writer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "render/renderer.h"
#include "sim/mujoco_model.h"
#include "tests/render/test_scenes.h"
#include "tests/support/ffprobe.h"
#include "tests/support/scratch_dir.h"

namespace ltldmp::render {
namespace {

using ::ltldmp::test::ProbeVideo;
using ::ltldmp::test::ScratchDir;
using ::testing::HasSubstr;

bool Exists(const std::string& path) { return ::access(path.c_str(), F_OK) == 0; }

VideoOptions Small(int width, int height, double fps) {
  VideoOptions options;
  options.width = width;
  options.height = height;
  options.fps = fps;
  return options;
}

std::vector<uint8_t> Solid(int width, int height, int k) {
  std::vector<uint8_t> rgb(static_cast<size_t>(width) * height * 3);
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<uint8_t>((i + 17 * k) % 251);
  return rgb;
}

TEST(VideoWriter, VideoDecodesWithTheFrameCountSizeAndDuration) {
  const ScratchDir dir;
  const std::string path = dir.File("count.mp4");
  VideoWriter writer(path, Small(160, 120, 30.0));
  for (int k = 0; k < 45; ++k) writer.AddFrame(Solid(160, 120, k));
  EXPECT_FALSE(Exists(path)) << "final name appears only on Close()";
  writer.Close();
  EXPECT_EQ(writer.frames_written(), 45);
  ASSERT_TRUE(Exists(path));
  const auto fields = ProbeVideo(path);
  EXPECT_EQ(fields.at("codec_name"), "h264");
  EXPECT_EQ(fields.at("pix_fmt"), "yuv420p");
  EXPECT_EQ(fields.at("width"), "160");
  EXPECT_EQ(fields.at("height"), "120");
  EXPECT_EQ(fields.at("nb_read_frames"), "45");
  EXPECT_EQ(fields.at("r_frame_rate"), "30/1");
  EXPECT_NEAR(std::stod(fields.at("duration")), 1.5, 0.05);
}

TEST(VideoWriter, RecordsRenderedFramesOfASimulation) {
  const ScratchDir dir;
  sim::MjModelPtr model = sim::LoadMjcfString(testing::CubesScene(), "scene");
  sim::MjDataPtr data = sim::MakeData(*model);
  RenderOptions render_options;
  render_options.width = 128;
  render_options.height = 96;
  render_options.depth = false;
  Renderer renderer(*model, render_options);
  const std::string path = dir.File("sim.mp4");
  VideoWriter writer(path, Small(128, 96, 25.0));
  FrameClock clock(25.0);
  mj_forward(model.get(), data.get());
  while (data->time < 1.0 - 1e-9) {
    for (int n = clock.FramesDue(data->time); n > 0; --n) {
      writer.AddFrame(renderer.Render(*data, "oblique"));
    }
    mj_step(model.get(), data.get());
  }
  writer.Close();
  EXPECT_EQ(sim::DescribeWarnings(*data), "");
  EXPECT_EQ(ProbeVideo(path).at("nb_read_frames"), std::to_string(writer.frames_written()));
  EXPECT_EQ(writer.frames_written(), 25);
}

TEST(VideoWriter, DestroyedWithoutCloseLeavesNoFile) {
  const ScratchDir dir;
  const std::string path = dir.File("abandoned.mp4");
  {
    VideoWriter writer(path, Small(32, 32, 10.0));
    writer.AddFrame(Solid(32, 32, 0));
  }
  EXPECT_FALSE(Exists(path));
  // No temporary file left beside it either.
  EXPECT_EQ(dir.List(), std::vector<std::string>{});
}

TEST(VideoOptions, OddSizeIsRejectedWithTheReason) {
  const ScratchDir dir;
  try {
    VideoWriter writer(dir.File("odd.mp4"), Small(641, 480, 30.0));
    FAIL() << "no exception";
  } catch (const base::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("VideoOptions.width"));
    EXPECT_THAT(e.what(), HasSubstr("even"));
    EXPECT_THAT(e.what(), HasSubstr("got 641"));
  }
  EXPECT_THROW(Small(640, 481, 30.0).Validate(), base::InputError);
  EXPECT_THROW(Small(640, 480, 0.0).Validate(), base::InputError);
}

TEST(VideoWriter, UnwritablePathNamesThePath) {
  // Below a regular file: no folder can be created there, not even by root.
  const ScratchDir dir;
  const std::string file = dir.Write("plain", "not a folder\n").string();
  const std::string path = file + "/run.mp4";
  try {
    VideoWriter writer(path, Small(32, 32, 30.0));
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot write '" + path + "'"));
    EXPECT_THAT(e.what(), HasSubstr("Not a directory"));
  }
}

TEST(VideoWriter, WrongFrameSizeSaysExpectedAndGot) {
  const ScratchDir dir;
  VideoWriter writer(dir.File("wrong.mp4"), Small(32, 32, 30.0));
  try {
    writer.AddFrame(std::vector<uint8_t>(10, 0));
    FAIL() << "no exception";
  } catch (const base::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected 3072 bytes (32x32 RGB), got 10"));
  }
}

TEST(VideoWriter, FailingEncoderReportsItsStatusAndErrorOutput) {
  const ScratchDir dir;
  // A stand-in for ffmpeg that reads nothing, complains and fails.
  const std::string script = dir.File("fake_ffmpeg.sh");
  std::ofstream(script) << "#!/bin/sh\necho 'Unknown encoder libx264' >&2\nexit 3\n";
  ::chmod(script.c_str(), 0755);
  VideoOptions options = Small(32, 32, 30.0);
  options.ffmpeg = script;
  const std::string path = dir.File("failing.mp4");
  try {
    VideoWriter writer(path, options);
    // The fake exits at once; writing may already fail or Close() reports it.
    for (int k = 0; k < 200; ++k) writer.AddFrame(Solid(32, 32, k));
    writer.Close();
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("Unknown encoder libx264"));
    EXPECT_THAT(e.what(), HasSubstr(path));
  }
  EXPECT_FALSE(Exists(path));
}

TEST(VideoWriter, MissingProgramIsNamed) {
  const ScratchDir dir;
  VideoOptions options = Small(32, 32, 30.0);
  options.ffmpeg = "/nonexistent-ltldmp-dir/ffmpeg";
  try {
    VideoWriter writer(dir.File("noprog.mp4"), options);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot run ffmpeg '/nonexistent-ltldmp-dir/ffmpeg'"));
  }
}

TEST(VideoWriter, CloseWithoutFramesIsAnError) {
  const ScratchDir dir;
  const std::string path = dir.File("empty.mp4");
  VideoWriter writer(path, Small(32, 32, 30.0));
  EXPECT_THROW(
      {
        try {
          writer.Close();
        } catch (const std::runtime_error& e) {
          EXPECT_THAT(e.what(), HasSubstr("no frames"));
          throw;
        }
      },
      std::runtime_error);
  EXPECT_FALSE(Exists(path));
}

TEST(FrameClock, FrameCountFollowsTheVideoRateNotThePhysicsStep) {
  for (double dt : {0.002, 0.01, 0.05, 0.1}) {
    FrameClock clock(30.0);
    int frames = 0;
    const int steps = static_cast<int>(std::lround(2.0 / dt));
    for (int i = 0; i <= steps; ++i) frames += clock.FramesDue(i * dt);
    EXPECT_EQ(frames, 61) << "dt " << dt;  // frames at k/30 for k = 0..60
  }
}

TEST(FrameClock, NextFrameTimeAdvances) {
  FrameClock clock(10.0);
  EXPECT_EQ(clock.FramesDue(0.0), 1);
  EXPECT_DOUBLE_EQ(clock.next_frame_time_s(), 0.1);
  EXPECT_EQ(clock.FramesDue(0.05), 0);
  EXPECT_EQ(clock.FramesDue(0.35), 3);
  EXPECT_EQ(clock.frames_emitted(), 4);
  EXPECT_THROW(FrameClock(0.0), base::InputError);
}

TEST(FrameTimes, FiveSecondsAtThirtyFpsIs150Frames) {
  const std::vector<double> times = FrameTimes(5.0, 30.0);
  ASSERT_EQ(times.size(), 150u);
  EXPECT_DOUBLE_EQ(times.front(), 0.0);
  EXPECT_NEAR(times.back(), 149.0 / 30.0, 1e-12);
  EXPECT_TRUE(FrameTimes(0.0, 30.0).empty());
  EXPECT_THROW(FrameTimes(1.0, -1.0), base::InputError);
}

// Reported, never asserted: a 5 s, 30 fps, 640x480 video of 100 falling spheres, physics
// included. Run with --gtest_also_run_disabled_tests --gtest_filter='VideoWriterSpeed.*'.
TEST(VideoWriterSpeed, DISABLED_ReportsTheTimeOfAFiveSecondVideo) {
  const ScratchDir dir;
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  sim::MjModelPtr model = sim::LoadMjcfString(testing::SpheresInABox(100), "spheres");
  sim::MjDataPtr data = sim::MakeData(*model);
  RenderOptions render_options;
  render_options.depth = false;
  Renderer renderer(*model, render_options);
  const double setup_s = std::chrono::duration<double>(Clock::now() - start).count();
  const std::string path = dir.File("speed.mp4");
  VideoWriter writer(path, VideoOptions());
  FrameClock clock(30.0);
  double physics_s = 0.0;
  double render_s = 0.0;
  double encode_s = 0.0;
  mj_forward(model.get(), data.get());
  while (writer.frames_written() < 150) {
    for (int n = clock.FramesDue(data->time); n > 0 && writer.frames_written() < 150; --n) {
      const Clock::time_point a = Clock::now();
      const Frame frame = renderer.Render(*data, "view");
      const Clock::time_point b = Clock::now();
      writer.AddFrame(frame);
      encode_s += std::chrono::duration<double>(Clock::now() - b).count();
      render_s += std::chrono::duration<double>(b - a).count();
    }
    const Clock::time_point a = Clock::now();
    mj_step(model.get(), data.get());
    physics_s += std::chrono::duration<double>(Clock::now() - a).count();
  }
  const Clock::time_point c = Clock::now();
  writer.Close();
  encode_s += std::chrono::duration<double>(Clock::now() - c).count();
  const double total = std::chrono::duration<double>(Clock::now() - start).count();
  const auto fields = ProbeVideo(path);
  std::cout << "[ measured ] 150 frames 640x480 30 fps, " << model->ngeom << " geoms, sim time "
            << data->time << " s: total " << total << " s (model + renderer set-up " << setup_s
            << " s, physics " << physics_s << " s, render " << render_s << " s, pipe+encode "
            << encode_s << " s); ffprobe: " << fields.at("nb_read_frames") << " frames, "
            << fields.at("duration") << " s\n";
  EXPECT_EQ(fields.at("nb_read_frames"), "150");
  EXPECT_EQ(sim::DescribeWarnings(*data), "");
}

}  // namespace
}  // namespace ltldmp::render
