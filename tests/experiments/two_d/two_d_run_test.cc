#include "experiments/two_d/two_d_run.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "base/input_error.h"
#include "base/name_table.h"
#include "experiments/robot/robot_run.h"
#include "experiments/two_d/two_d_kind.h"
#include "tests/experiments/run_cli.h"
#include "tests/support/scratch_dir.h"

namespace ltldmp::experiments {
namespace {

using ::testing::HasSubstr;

TwoDConfig SmallConfig(learn::demos::Task task, TwoDMode mode) {
  TwoDConfig config;
  config.task = task;
  config.mode = mode;
  config.train_count = 4;
  config.test_count = 3;
  config.seed = 7;
  config.hidden = {16, 16};
  config.train.epochs = 30;
  config.train.batch_size = 4;
  config.train.log_every = 10;
  return config;
}

TEST(RunTwoD, SameSeedGivesBitIdenticalMetrics) {
  for (TwoDMode mode : {TwoDMode::kUnconstrained, TwoDMode::kConstrained, TwoDMode::kAdversarial}) {
    SCOPED_TRACE(std::string(TwoDModeName(mode)));
    const TwoDConfig config = SmallConfig(learn::demos::Task::kAvoid, mode);
    const TwoDResult a = RunTwoD(config);
    const TwoDResult b = RunTwoD(config);
    ASSERT_TRUE(a.training.failure.empty()) << a.training.failure;
    EXPECT_EQ(a.test.imitation, b.test.imitation);
    EXPECT_EQ(a.test.constraint_soft, b.test.constraint_soft);
    EXPECT_EQ(a.train.constraint_exact, b.train.constraint_exact);
    EXPECT_EQ(a.training.log.size(), 3u);  // epochs 10, 20, 30
  }
}

TEST(RunTwoD, ConstrainedTrainingLowersTheConstraintLossOfTheTrainingSet) {
  const TwoDResult unconstrained =
      RunTwoD(SmallConfig(learn::demos::Task::kAvoid, TwoDMode::kUnconstrained));
  const TwoDResult constrained =
      RunTwoD(SmallConfig(learn::demos::Task::kAvoid, TwoDMode::kConstrained));
  EXPECT_LT(constrained.train.constraint_soft, unconstrained.train.constraint_soft);
}

TEST(RunTwoD, RefineModeSatisfiesAvoidOnEveryScene) {
  TwoDConfig config = SmallConfig(learn::demos::Task::kAvoid, TwoDMode::kRefined);
  config.train_count = 2;
  config.test_count = 1;
  const TwoDResult result = RunTwoD(config);
  EXPECT_EQ(result.refined_satisfied, 3);
  EXPECT_EQ(result.train.satisfied, 1.0);
  EXPECT_EQ(result.test.constraint_exact, 0.0);
}

TEST(RunTwoD, SavesTheRequestedScenesWithTheirMotions) {
  TwoDConfig config = SmallConfig(learn::demos::Task::kPatrol, TwoDMode::kConstrained);
  config.save_scenes = 2;
  const TwoDResult result = RunTwoD(config);
  ASSERT_EQ(result.saved.size(), 4u);  // 2 train + 2 test
  EXPECT_EQ(result.saved[0].set, "train");
  EXPECT_EQ(result.saved[3].set, "test");
  EXPECT_EQ(result.saved[3].index, 1);
  for (const SavedScene& scene : result.saved) {
    EXPECT_EQ(scene.inputs.size(), 10);
    EXPECT_EQ(scene.demonstration.rows(), config.dmp.samples);
    EXPECT_EQ(scene.learned.rows(), config.dmp.samples);
    // The learned motion starts where the scene's start input says.
    EXPECT_NEAR((scene.learned.row(0).transpose() - scene.inputs.head(2)).norm(), 0, 1e-12);
  }
}

TEST(RunTwoD, RejectsAnEmptyTrainingSet) {
  TwoDConfig config = SmallConfig(learn::demos::Task::kAvoid, TwoDMode::kConstrained);
  config.train_count = 0;
  EXPECT_THAT([&] { RunTwoD(config); },
              ::testing::ThrowsMessage<base::InputError>(HasSubstr("train_count")));
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

int CountLines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

TEST(TwoDKind, RunWritesResultsAndSavedScenesThroughTheRunner) {
  const ::ltldmp::test::ScratchDir scratch;
  const auto config = scratch.Write("small.yaml", R"(name: small
kind: two_d
settings:
  train_count: 1
  epochs: 5
  hidden: "8,8"
  log_every: 5
  save_scenes: 1
grid:
  task: [slow]
  mode: [train]
  seed: [3]
)");
  const auto out = scratch.path() / "out";
  const test::CliResult cli = test::RunCli({"run", config.string(), "--out", out.string()});
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  const std::string results = ReadFile(out / "results.csv");
  EXPECT_THAT(results, HasSubstr("train_constraint_exact"));
  EXPECT_THAT(results, HasSubstr("save_scenes"));
  bool found = false;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(out)) {
    if (entry.path().filename() != "trajectories.csv") continue;
    found = true;
    const std::string trajectories = ReadFile(entry.path());
    EXPECT_EQ(CountLines(trajectories), 1 + 100);  // header + 100 samples of one scene
    EXPECT_THAT(trajectories, HasSubstr("set,scene,sample,demo_x,demo_y,learned_x,learned_y\n"));
    const std::string scenes = ReadFile(entry.path().parent_path() / "scenes.csv");
    EXPECT_EQ(CountLines(scenes), 2);
    EXPECT_THAT(scenes, HasSubstr("set,scene,start_x,start_y,goal_x,goal_y,o1_x"));
  }
  EXPECT_TRUE(found) << "no trajectories.csv under " << out;
}

TEST(TwoDKind, NegativeSaveScenesIsRejectedWithFileAndLine) {
  const ::ltldmp::test::ScratchDir scratch;
  const auto config = scratch.Write("bad.yaml", R"(name: bad
kind: two_d
settings:
  save_scenes: -1
grid:
  task: [slow]
)");
  const test::CliResult cli =
      test::RunCli({"run", config.string(), "--out", (scratch.path() / "out").string()});
  EXPECT_NE(cli.exit_code, 0);
  EXPECT_THAT(cli.err, HasSubstr("save_scenes"));
  EXPECT_THAT(cli.err, HasSubstr("bad.yaml:4"));
}

TEST(RunTwoD, ACustomSpecReplacesTheTasks) {
  TwoDConfig config = SmallConfig(learn::demos::Task::kAvoid, TwoDMode::kConstrained);
  config.spec = "G(norm(p - o2)^2 >= 0.1) & G(p[1] <= 1.1)";
  const TwoDResult result = RunTwoD(config);
  EXPECT_EQ(result.spec, config.spec);
}

TEST(TwoDKind, AMalformedSpecIsRejectedBeforeAnythingRuns) {
  const ::ltldmp::test::ScratchDir scratch;
  const auto config = scratch.Write("bad_spec.yaml", R"yaml(name: bad_spec
kind: two_d
settings:
  spec: "G(norm(p - o9) >= 0.1)"
grid:
  task: [avoid]
)yaml");
  const test::CliResult cli =
      test::RunCli({"run", config.string(), "--out", (scratch.path() / "out").string()});
  EXPECT_NE(cli.exit_code, 0);
  EXPECT_THAT(cli.err, HasSubstr("bad_spec.yaml:4"));
  EXPECT_THAT(cli.err, HasSubstr("o9"));
}

// One word per concept across both kinds: the robot kind's constrained and refined. The old
// names still read, as the same modes, and are written as the new ones.
TEST(TwoDModeNames, OldNamesReadAsTheModesOfTheRobotKindsWords) {
  EXPECT_EQ(base::ValueOf(kTwoDModeNames, "constrained", "mode"), TwoDMode::kConstrained);
  EXPECT_EQ(base::ValueOf(kTwoDModeNames, "train", "mode"), TwoDMode::kConstrained);
  EXPECT_EQ(base::ValueOf(kTwoDModeNames, "refined", "mode"), TwoDMode::kRefined);
  EXPECT_EQ(base::ValueOf(kTwoDModeNames, "refine", "mode"), TwoDMode::kRefined);
  EXPECT_EQ(TwoDModeName(TwoDMode::kConstrained), "constrained");
  EXPECT_EQ(TwoDModeName(TwoDMode::kRefined), "refined");
  for (const robot::RobotMode mode :
       {robot::RobotMode::kUnconstrained, robot::RobotMode::kConstrained,
        robot::RobotMode::kAdversarial, robot::RobotMode::kRefined}) {
    EXPECT_NE(base::FindNamed(kTwoDModeNames, base::NameOf(robot::kRobotModeNames, mode)), nullptr)
        << base::NameOf(robot::kRobotModeNames, mode);
  }
}

}  // namespace
}  // namespace ltldmp::experiments
