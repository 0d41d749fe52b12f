#include "experiments/robot/robot_run.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "base/input_error.h"
#include "experiments/robot/scene_config.h"
#include "tests/experiments/run_cli.h"
#include "tests/support/episode_equality.h"
#include "tests/support/scratch_dir.h"

namespace ltldmp::experiments::robot {
namespace {

using ::testing::HasSubstr;

// A small pour (20 balls, 40 samples over 2 s) on floating hands, so a run takes a second.
RobotConfig SmallPour(RobotMode mode) {
  RobotConfig config;
  config.scene = LoadSceneConfig(std::filesystem::path(LTLDMP_SCENES_DIR) / "pour.yaml");
  config.scene.pour.ball_count = 20;
  config.scene.episode_samples = 40;
  config.scene.episode_duration_s = 2.0;
  config.carrier = sim::Carrier::kFloatingHands;
  config.mode = mode;
  config.seed = 3;
  config.hidden = {32, 32};
  config.dmp.samples = 40;
  config.train.epochs = 60;
  config.train.log_every = 20;
  config.episode.hold_after_s = 0.3;
  return config;
}

TEST(RunRobot, DemoModeExecutesTheDemonstrationItself) {
  const RobotResult result = RunRobot(SmallPour(RobotMode::kDemo));
  ASSERT_TRUE(result.failure.empty()) << result.failure;
  ASSERT_EQ(result.executed.size(), 1u);
  const ExecutedScene& scene = result.executed[0];
  EXPECT_EQ(scene.imitation, 0.0);
  EXPECT_EQ(scene.planned.poses, scene.demonstration.poses);
  EXPECT_TRUE(result.training.log.empty());
  EXPECT_EQ(scene.episode.pour.balls_total, 20);
  EXPECT_EQ(scene.episode.pour.balls_spilled + scene.episode.pour.balls_in_container +
                scene.episode.pour.balls_in_cup,
            20);
  // The demonstrator tips the cup before it is over the container: the spec is violated.
  EXPECT_FALSE(scene.satisfied);
  EXPECT_GT(scene.constraint_exact, 0.0);
}

TEST(RunRobot, TheConstraintLowersTheLossOfThePlannedPour) {
  const RobotResult unconstrained = RunRobot(SmallPour(RobotMode::kUnconstrained));
  const RobotResult constrained = RunRobot(SmallPour(RobotMode::kConstrained));
  ASSERT_EQ(constrained.executed.size(), 1u);
  EXPECT_LT(constrained.executed[0].constraint_soft, 0.5 * unconstrained.executed[0].constraint_soft);
  EXPECT_GT(constrained.executed[0].imitation, unconstrained.executed[0].imitation);
  // The learned motion starts where the demonstration does (the DMP's y0).
  EXPECT_LT((constrained.executed[0].planned.poses.row(0) -
             constrained.executed[0].demonstration.poses.row(0)).norm(), 1e-12);
}

TEST(RunRobot, RefinementLowersTheExactLossOfThePlannedPour) {
  const RobotResult constrained = RunRobot(SmallPour(RobotMode::kConstrained));
  const RobotResult refined = RunRobot(SmallPour(RobotMode::kRefined));
  ASSERT_EQ(refined.executed.size(), 1u);
  EXPECT_LT(refined.executed[0].constraint_exact, 0.5 * constrained.executed[0].constraint_exact);
  EXPECT_GT(refined.refine_seconds, 0.0);
}

TEST(RunRobot, SameSeedGivesBitIdenticalMetricsAndPaths) {
  const RobotResult a = RunRobot(SmallPour(RobotMode::kConstrained));
  const RobotResult b = RunRobot(SmallPour(RobotMode::kConstrained));
  ASSERT_EQ(a.executed.size(), 1u);
  EXPECT_EQ(a.executed[0].planned.poses, b.executed[0].planned.poses);
  EXPECT_TRUE(::ltldmp::test::EpisodesBitEqual(a.executed[0].episode, b.executed[0].episode));
  EXPECT_EQ(a.executed[0].executed_exact, b.executed[0].executed_exact);
}

TEST(RunRobot, UnseenScenesAreExecutedWhenRequested) {
  RobotConfig config = SmallPour(RobotMode::kConstrained);
  config.train_scenes = 3;
  config.test_scenes = 2;
  config.train.epochs = 10;
  const RobotResult result = RunRobot(config);
  ASSERT_EQ(result.executed.size(), 2u);
  EXPECT_NE(result.executed[0].layout_seed, result.executed[1].layout_seed);
  EXPECT_EQ(result.training.test.count, 2);
}

TEST(RunRobot, BadSettingsAreRejectedWithTheirName) {
  RobotConfig config = SmallPour(RobotMode::kConstrained);
  config.dmp.samples = 100;
  EXPECT_THAT([&] { RunRobot(config); },
              ::testing::ThrowsMessage<base::InputError>(HasSubstr("episode_samples")));
  config = SmallPour(RobotMode::kConstrained);
  config.train_scenes = 0;
  EXPECT_THAT([&] { RunRobot(config); },
              ::testing::ThrowsMessage<base::InputError>(HasSubstr("train_scenes")));
}

TEST(RunRobot, CameraInputsFindTheReachObjectsWithinACentimetre) {
  RobotConfig config;
  config.scene = LoadSceneConfig(std::filesystem::path(LTLDMP_SCENES_DIR) / "reach.yaml");
  config.carrier = sim::Carrier::kPr2;
  config.mode = RobotMode::kDemo;
  config.camera_inputs = true;
  config.seed = 1;
  config.episode.hold_after_s = 0.1;
  const RobotResult result = RunRobot(config);
  ASSERT_EQ(result.executed.size(), 1u);
  EXPECT_GT(result.executed[0].perception_error_m, 0.0);  // estimated, not copied
  EXPECT_LT(result.executed[0].perception_error_m, 0.01);
}

TEST(ParseRobotMode, ListsTheModesForAnUnknownOne) {
  EXPECT_EQ(ParseRobotMode("refined"), RobotMode::kRefined);
  EXPECT_THAT(
      [] { ParseRobotMode("careful"); },
      ::testing::ThrowsMessage<base::InputError>(HasSubstr("expected one of demo, unconstrained")));
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(RobotKind, RunWritesMetricsAndTheThreeTrajectories) {
  const ::ltldmp::test::ScratchDir scratch;
  std::string scene = ReadFile(std::filesystem::path(LTLDMP_SCENES_DIR) / "pour.yaml");
  scene.replace(scene.find("ball_count: 100"), 15, "ball_count: 10");
  scene.replace(scene.find("episode_samples: 100"), 20, "episode_samples: 30");
  scene.replace(scene.find("episode_duration_s: 5.0"), 23, "episode_duration_s: 1.5");
  const auto scene_file = scratch.Write("small_pour.yaml", scene);
  const auto config = scratch.Write("exp.yaml", "name: small\nkind: robot\nsettings:\n  scene: " +
                                                    scene_file.string() +
                                                    "\n  carrier: floating_hands\n  epochs: 5\n"
                                                    "  hidden: \"8,8\"\n  hold_after_s: 0.2\n"
                                                    "grid:\n  mode: [constrained]\n");
  const auto out = scratch.path() / "out";
  const test::CliResult cli = test::RunCli({"run", config.string(), "--out", out.string()});
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  const std::string results = ReadFile(out / "results.csv");
  for (const char* column : {"planned_imitation", "balls_spilled", "executed_satisfied",
                             "realtime_factor", "tracking_error_m"}) {
    EXPECT_THAT(results, HasSubstr(column));
  }
  int found = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(out / "files")) {
    const std::string name = entry.path().filename().string();
    if (name == "demonstration.csv" || name == "planned.csv" || name == "executed.csv") {
      ++found;
      EXPECT_THAT(ReadFile(entry.path()), HasSubstr("t,x,y,z,roll,pitch,yaw"));
    }
  }
  EXPECT_EQ(found, 3);
}

TEST(RobotKind, ASceneFileOfTheOtherTaskIsRejected) {
  const ::ltldmp::test::ScratchDir scratch;
  const auto config = scratch.Write(
      "exp.yaml", "name: mismatch\nkind: robot\nsettings:\n  task: pour\n  scene: " +
                      (std::filesystem::path(LTLDMP_SCENES_DIR) / "reach.yaml").string() +
                      "\ngrid:\n  mode: [demo]\n");
  const test::CliResult cli =
      test::RunCli({"run", config.string(), "--out", (scratch.path() / "out").string()});
  EXPECT_NE(cli.exit_code, 0);
  EXPECT_THAT(cli.err, HasSubstr("exp.yaml:5"));
  EXPECT_THAT(cli.err, HasSubstr("a pour scene file for task pour"));
}

TEST(RobotKind, VideoSeedsWriteAnEpisodeVideoForTheirRunsOnly) {
  const ::ltldmp::test::ScratchDir scratch;
  std::string scene = ReadFile(std::filesystem::path(LTLDMP_SCENES_DIR) / "pour.yaml");
  scene.replace(scene.find("ball_count: 100"), 15, "ball_count: 6");
  scene.replace(scene.find("episode_samples: 100"), 20, "episode_samples: 20");
  scene.replace(scene.find("episode_duration_s: 5.0"), 23, "episode_duration_s: 1.0");
  const auto scene_file = scratch.Write("small_pour.yaml", scene);
  const auto config = scratch.Write("exp.yaml", "name: videos\nkind: robot\nsettings:\n  scene: " +
                                                    scene_file.string() +
                                                    "\n  carrier: floating_hands\n  mode: demo\n"
                                                    "  hold_after_s: 0.1\n  video_seeds: \"1\"\n"
                                                    "grid:\n  seed: [0, 1]\n");
  const auto out = scratch.path() / "out";
  const test::CliResult cli = test::RunCli({"run", config.string(), "--out", out.string()});
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  std::vector<std::string> videos;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(out / "files")) {
    if (entry.path().extension() == ".mp4") {
      videos.push_back(entry.path().parent_path().filename().string());
      EXPECT_GT(std::filesystem::file_size(entry.path()), 1000u);
    }
  }
  ASSERT_EQ(videos.size(), 1u);
  EXPECT_THAT(videos[0], HasSubstr("seed=1"));
}

TEST(RobotKind, AMalformedVideoSeedListIsRejected) {
  const ::ltldmp::test::ScratchDir scratch;
  const auto config = scratch.Write(
      "exp.yaml", "name: bad\nkind: robot\nsettings:\n  video_seeds: \"0,x\"\ngrid:\n  mode: [demo]\n");
  const test::CliResult cli =
      test::RunCli({"run", config.string(), "--out", (scratch.path() / "out").string()});
  EXPECT_NE(cli.exit_code, 0);
  EXPECT_THAT(cli.err, HasSubstr("video_seeds"));
  EXPECT_THAT(cli.err, HasSubstr("a comma-separated list of seeds"));
}

}  // namespace
}  // namespace ltldmp::experiments::robot
