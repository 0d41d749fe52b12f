#include "render/video_writer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/renderer.h"
#include "sim/mujoco_model.h"
#include "tests/render/test_scenes.h"

#ifndef LTLDMP_FFPROBE
#error "LTLDMP_FFPROBE must be defined by the build"
#endif

namespace ltldmp::render {
namespace {

using ::testing::HasSubstr;

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "ltldmp_video_test_" + std::to_string(::getpid()) + "_" + name;
}

bool Exists(const std::string& path) { return ::access(path.c_str(), F_OK) == 0; }

// Fields of `ffprobe -count_frames` for the first video stream and the container.
std::map<std::string, std::string> Probe(const std::string& path) {
  const std::string command = std::string(LTLDMP_FFPROBE) +
                              " -v error -count_frames -select_streams v:0 -show_entries "
                              "stream=codec_name,pix_fmt,width,height,nb_read_frames,r_frame_rate"
                              " -show_entries format=duration -of default=noprint_wrappers=1 '" +
                              path + "' 2>&1";
  std::map<std::string, std::string> fields;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return fields;
  std::array<char, 512> line;
  while (std::fgets(line.data(), line.size(), pipe.get()) != nullptr) {
    std::string text(line.data());
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
    const size_t eq = text.find('=');
    if (eq != std::string::npos) fields[text.substr(0, eq)] = text.substr(eq + 1);
  }
  return fields;
}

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
  const std::string path = TempPath("count.mp4");
  VideoWriter writer(path, Small(160, 120, 30.0));
  for (int k = 0; k < 45; ++k) writer.AddFrame(Solid(160, 120, k));
  EXPECT_FALSE(Exists(path)) << "final name appears only on Close()";
  writer.Close();
  EXPECT_EQ(writer.frames_written(), 45);
  ASSERT_TRUE(Exists(path));
  const auto fields = Probe(path);
  EXPECT_EQ(fields.at("codec_name"), "h264");
  EXPECT_EQ(fields.at("pix_fmt"), "yuv420p");
  EXPECT_EQ(fields.at("width"), "160");
  EXPECT_EQ(fields.at("height"), "120");
  EXPECT_EQ(fields.at("nb_read_frames"), "45");
  EXPECT_EQ(fields.at("r_frame_rate"), "30/1");
  EXPECT_NEAR(std::stod(fields.at("duration")), 1.5, 0.05);
  std::remove(path.c_str());
}

TEST(VideoWriter, RecordsRenderedFramesOfASimulation) {
  sim::MjModelPtr model = sim::LoadMjcfString(testing::CubesScene(), "scene");
  sim::MjDataPtr data = sim::MakeData(*model);
  RenderOptions render_options;
  render_options.width = 128;
  render_options.height = 96;
  render_options.depth = false;
  Renderer renderer(*model, render_options);
  const std::string path = TempPath("sim.mp4");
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
  EXPECT_EQ(Probe(path).at("nb_read_frames"), std::to_string(writer.frames_written()));
  EXPECT_EQ(writer.frames_written(), 25);
  std::remove(path.c_str());
}

TEST(VideoWriter, DestroyedWithoutCloseLeavesNoFile) {
  const std::string path = TempPath("abandoned.mp4");
  {
    VideoWriter writer(path, Small(32, 32, 10.0));
    writer.AddFrame(Solid(32, 32, 0));
  }
  EXPECT_FALSE(Exists(path));
  // No temporary file left beside it either.
  const std::string dir = ::testing::TempDir();
  const std::string command =
      "ls '" + dir + "' | grep -c 'ltldmp_video_test_" + std::to_string(::getpid()) + "_abandoned'";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  char count[16] = {0};
  ASSERT_NE(std::fgets(count, sizeof(count), pipe.get()), nullptr);
  EXPECT_EQ(std::string(count), "0\n");
}

TEST(VideoOptions, OddSizeIsRejectedWithTheReason) {
  try {
    VideoWriter writer(TempPath("odd.mp4"), Small(641, 480, 30.0));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("VideoOptions.width"));
    EXPECT_THAT(e.what(), HasSubstr("even"));
    EXPECT_THAT(e.what(), HasSubstr("got 641"));
  }
  EXPECT_THROW(Small(640, 481, 30.0).Validate(), std::invalid_argument);
  EXPECT_THROW(Small(640, 480, 0.0).Validate(), std::invalid_argument);
}

TEST(VideoWriter, UnwritablePathNamesThePath) {
  // Below a regular file: no folder can be created there, not even by root.
  const std::string file = TempPath("plain");
  std::ofstream(file) << "not a folder\n";
  const std::string path = file + "/run.mp4";
  try {
    VideoWriter writer(path, Small(32, 32, 30.0));
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot write '" + path + "'"));
    EXPECT_THAT(e.what(), HasSubstr("Not a directory"));
  }
  std::remove(file.c_str());
}

TEST(VideoWriter, WrongFrameSizeSaysExpectedAndGot) {
  VideoWriter writer(TempPath("wrong.mp4"), Small(32, 32, 30.0));
  try {
    writer.AddFrame(std::vector<uint8_t>(10, 0));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected 3072 bytes (32x32 RGB), got 10"));
  }
}

TEST(VideoWriter, FailingEncoderReportsItsStatusAndErrorOutput) {
  // A stand-in for ffmpeg that reads nothing, complains and fails.
  const std::string script = TempPath("fake_ffmpeg.sh");
  std::ofstream(script) << "#!/bin/sh\necho 'Unknown encoder libx264' >&2\nexit 3\n";
  ::chmod(script.c_str(), 0755);
  VideoOptions options = Small(32, 32, 30.0);
  options.ffmpeg = script;
  const std::string path = TempPath("failing.mp4");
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
  std::remove(script.c_str());
}

TEST(VideoWriter, MissingProgramIsNamed) {
  VideoOptions options = Small(32, 32, 30.0);
  options.ffmpeg = "/nonexistent-ltldmp-dir/ffmpeg";
  try {
    VideoWriter writer(TempPath("noprog.mp4"), options);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot run ffmpeg '/nonexistent-ltldmp-dir/ffmpeg'"));
  }
}

TEST(VideoWriter, CloseWithoutFramesIsAnError) {
  const std::string path = TempPath("empty.mp4");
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
  EXPECT_THROW(FrameClock(0.0), std::invalid_argument);
}

TEST(FrameTimes, FiveSecondsAtThirtyFpsIs150Frames) {
  const std::vector<double> times = FrameTimes(5.0, 30.0);
  ASSERT_EQ(times.size(), 150u);
  EXPECT_DOUBLE_EQ(times.front(), 0.0);
  EXPECT_NEAR(times.back(), 149.0 / 30.0, 1e-12);
  EXPECT_TRUE(FrameTimes(0.0, 30.0).empty());
  EXPECT_THROW(FrameTimes(1.0, -1.0), std::invalid_argument);
}

// Reported, never asserted: a 5 s, 30 fps, 640x480 video of 100 falling spheres, physics
// included. Run with --gtest_also_run_disabled_tests --gtest_filter='VideoWriterSpeed.*'.
TEST(VideoWriterSpeed, DISABLED_ReportsTheTimeOfAFiveSecondVideo) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  sim::MjModelPtr model = sim::LoadMjcfString(testing::SpheresInABox(100), "spheres");
  sim::MjDataPtr data = sim::MakeData(*model);
  RenderOptions render_options;
  render_options.depth = false;
  Renderer renderer(*model, render_options);
  const double setup_s = std::chrono::duration<double>(Clock::now() - start).count();
  const std::string path = TempPath("speed.mp4");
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
  const auto fields = Probe(path);
  std::cout << "[ measured ] 150 frames 640x480 30 fps, " << model->ngeom << " geoms, sim time "
            << data->time << " s: total " << total << " s (model + renderer set-up " << setup_s
            << " s, physics " << physics_s << " s, render " << render_s << " s, pipe+encode "
            << encode_s << " s); ffprobe: " << fields.at("nb_read_frames") << " frames, "
            << fields.at("duration") << " s\n";
  EXPECT_EQ(fields.at("nb_read_frames"), "150");
  EXPECT_EQ(sim::DescribeWarnings(*data), "");
  std::remove(path.c_str());
}

}  // namespace
}  // namespace ltldmp::render
