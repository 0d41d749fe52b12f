// Tests of `ltldmp record` and experiments/episode_recording.h, in-process: the recorded demo's
// shapes and attributes, its actions being the scripted demonstration, a small pour's rewards
// summing to its ball counts, the demonstrations read back for training, and the messages for
// bad options and files. Reach scenes (a step takes about 1 ms) and a small pour keep it fast.

#include "experiments/record_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "base/input_error.h"
#include "experiments/episode_recording.h"
#include "experiments/robot/scene_config.h"
#include "robomimic/dataset.h"
#include "sim/tasks/demonstrator.h"
#include "sim/tasks/scene.h"
#include "tests/experiments/run_cli.h"
#include "tests/support/error_message.h"
#include "tests/support/scratch_dir.h"

namespace ltldmp::experiments {
namespace {

using ::ltldmp::test::ScratchDir;
using ::ltldmp::test::ThrowMessage;
using test::CliResult;
using test::RunCli;
using ::testing::HasSubstr;

const std::string kReachScene = LTLDMP_SCENES_DIR "/reach.yaml";

constexpr char kSmallPour[] =
    "task: pour\n"
    "episode_duration_s: 3.0\n"
    "episode_samples: 60\n"
    "pour:\n"
    "  ball_count: 16\n"
    "  settle_s: 0.3\n";

TEST(RecordCommand, WritesTheScriptedDemonstrationsAsARobomimicDataset) {
  ScratchDir dir;
  const std::string out = dir.File("reach.hdf5");
  const CliResult result =
      RunCli({"record", "--scene", kReachScene, "--seed", "4", "--count", "2", "--out", out,
              "--carrier", "floating_hands", "--hold", "0.5", "--valid-fraction", "0.5"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_THAT(result.out, HasSubstr("demo_1: seed 5, 110 steps"));
  EXPECT_THAT(result.out,
              HasSubstr("wrote " + out + ": 2 reach demonstrations (1 train, 1 valid)"));
  const robomimic::Dataset dataset = robomimic::ReadDataset(out);
  ASSERT_EQ(dataset.demos.size(), 2u);
  EXPECT_THAT(dataset.env_args, HasSubstr("\"env_name\":\"reach\""));
  EXPECT_THAT(dataset.env_args, HasSubstr("\"carrier\":\"floating_hands\""));
  const sim::SceneSpec spec = robot::LoadSceneConfig(kReachScene);
  for (std::size_t i = 0; i < 2; ++i) {
    const robomimic::Demo& demo = dataset.demos[i];
    EXPECT_EQ(demo.samples(), 110u);  // 100 samples and 0.5 s of hold
    EXPECT_EQ(demo.attributes.at("layout_seed"), 4 + static_cast<int>(i));
    EXPECT_EQ(demo.attributes.at("plan_samples"), 100);
    const sim::PoseTrajectory scripted = sim::ScriptedDemonstration(
        spec, sim::SampleLayout(spec, 4 + i), 4 + i, sim::DemonstratorOptions{});
    for (int t = 0; t < 110; ++t) {
      for (int c = 0; c < 6; ++c) {
        ASSERT_EQ(demo.actions.row(t)[c], scripted.poses(std::min(t, 99), c)) << t;
      }
    }
    EXPECT_EQ(demo.obs.at("tool_pose").shape, (std::vector<std::size_t>{110, 6}));
    EXPECT_EQ(demo.next_obs.at("green_cube").shape, (std::vector<std::size_t>{110, 3}));
    EXPECT_EQ(demo.dones.back(), 1);
  }
  // The demonstrations for training are the scripted ones again.
  const std::vector<DatasetDemonstration> demos =
      DemonstrationsOf(robomimic::Dataset{dataset.env_args, dataset.demos, {}, {}}, spec, out);
  ASSERT_EQ(demos.size(), 2u);
  EXPECT_EQ(demos[1].layout_seed, 5u);
  EXPECT_EQ(demos[1].trajectory.poses,
            sim::ScriptedDemonstration(spec, sim::SampleLayout(spec, 5), 5, {}).poses);
  // With the mask, only mask/train's demo.
  EXPECT_EQ(DemonstrationsOf(dataset, spec, out).size(), 1u);
}

TEST(RecordCommand, PourRewardsAddUpToTheBallCounts) {
  ScratchDir dir;
  dir.Write("pour.yaml", kSmallPour);
  const sim::SceneSpec spec = robot::LoadSceneConfig(dir.File("pour.yaml"));
  const sim::Scene scene(spec, sim::SampleLayout(spec, 1), sim::Carrier::kFloatingHands);
  const sim::PoseTrajectory demo =
      sim::ScriptedDemonstration(spec, scene.layout(), 1, sim::DemonstratorOptions{});
  RecordOptions options;
  options.hold_s = 0.5;
  const robomimic::Demo recorded = RecordTrajectory(scene, demo, options);
  ASSERT_EQ(recorded.samples(), 70u);
  double total = 0;
  for (double r : recorded.rewards) total += r;
  // The last ball fractions say where the balls ended: the return is in - spilled.
  const robomimic::FloatArray& fractions = recorded.next_obs.at("ball_fractions");
  const double* last = fractions.row(fractions.rows() - 1);
  EXPECT_DOUBLE_EQ(total, 16 * (last[1] - last[2]));
  EXPECT_EQ(recorded.obs.at("ball_fractions").row(0)[0], 1.0);  // all in the cup at first
  EXPECT_EQ(recorded.states.shape[1], static_cast<std::size_t>(StateSize(scene.model())));
}

TEST(RecordCommand, RefusesBadOptionsAndAnExistingFile) {
  ScratchDir dir;
  const std::string out = dir.File("a.hdf5");
  auto run = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = {"record", "--scene",   kReachScene,     "--out",
                                     out,      "--carrier", "floating_hands"};
    args.insert(args.end(), extra.begin(), extra.end());
    return RunCli(args);
  };
  CliResult result = run({"--count", "0"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.err, "error: --count: expected >= 1, got 0\n");
  result = run({"--image-size", "84"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.err, "error: --image-size: expected WIDTHxHEIGHT (1 to 4096 each), got '84'\n");
  result = run({"--valid-fraction", "1"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.err,
            "error: --valid-fraction: valid_fraction: expected a number in [0, 1), got 1\n");
  ASSERT_EQ(run({}).exit_code, 0);
  result = run({});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.err, "error: " + out + ": exists; pass --overwrite to replace it\n");
  EXPECT_EQ(run({"--overwrite"}).exit_code, 0);
}

TEST(RecordCommand, DemonstrationsOfNamesTheFileAndTheDemo) {
  const sim::SceneSpec spec = robot::LoadSceneConfig(kReachScene);
  robomimic::Dataset dataset;
  robomimic::Demo demo;
  demo.actions.shape = {3, 6};
  demo.actions.values.assign(18, 0.1);
  demo.name = "demo_0";
  dataset.demos.push_back(demo);
  EXPECT_EQ(ThrowMessage<base::InputError>([&] { DemonstrationsOf(dataset, spec, "f.hdf5"); }),
            "f.hdf5: data/demo_0: expected the attribute layout_seed (the scene layout's seed, an "
            "integer >= 0; ltldmp record writes it)");
  dataset.demos[0].attributes["layout_seed"] = 3;
  dataset.demos[0].attributes["plan_samples"] = 4;
  EXPECT_EQ(ThrowMessage<base::InputError>([&] { DemonstrationsOf(dataset, spec, "f.hdf5"); }),
            "f.hdf5: data/demo_0: attribute plan_samples is 4, expected 2 to 3 (the rows of "
            "actions)");
  dataset.demos[0].attributes.erase("plan_samples");
  dataset.demos[0].actions.shape = {2, 9};
  EXPECT_EQ(ThrowMessage<base::InputError>([&] { DemonstrationsOf(dataset, spec, "f.hdf5"); }),
            "f.hdf5: data/demo_0/actions: expected N x 6 tool poses (x, y, z, roll, pitch, yaw, "
            "torso frame), got 9 columns");
  dataset.demos[0].actions.shape = {3, 6};
  dataset.train = {"demo_5"};
  EXPECT_EQ(ThrowMessage<base::InputError>([&] { DemonstrationsOf(dataset, spec, "f.hdf5"); }),
            "f.hdf5: mask/train: lists no demo to train on");
  dataset.train.clear();
  const std::vector<DatasetDemonstration> demos = DemonstrationsOf(dataset, spec, "f.hdf5");
  ASSERT_EQ(demos.size(), 1u);
  EXPECT_EQ(demos[0].trajectory.poses.rows(), spec.episode_samples);  // 3 samples resampled
  EXPECT_EQ(demos[0].trajectory.poses(57, 2), 0.1);
}

}  // namespace
}  // namespace ltldmp::experiments
