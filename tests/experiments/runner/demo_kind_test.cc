#include "experiments/runner/demo_kind.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "experiments/runner/config.h"
#include "experiments/runner/grid.h"
#include "experiments/runner/sweep.h"
#include "tests/experiments/runner/fake_kind.h"

namespace ltldmp::experiments::runner {
namespace {

using ::testing::HasSubstr;

TEST(DemoKind, TheCommittedExampleRunsAndRecordsTheDivergedRuns) {
  const std::vector<ExperimentKind> kinds = {DemoKind()};
  const ExperimentConfig config =
      LoadExperimentConfig(LTLDMP_RUNNER_EXAMPLES_DIR "/demo.yaml", kinds);
  EXPECT_EQ(ExpandGrid(config).size(), 24u);
  ::ltldmp::test::ScratchDir scratch;
  SweepOptions options;
  options.out_dir = scratch.path();
  options.jobs = 2;
  std::ostringstream out, err;
  const SweepSummary summary = RunSweep(config, options, out, err);
  EXPECT_EQ(summary.ran, 24);
  EXPECT_EQ(summary.failed, 4) << "plain gradient descent at learning rate 1.5 diverges";
  EXPECT_THAT(err.str(), HasSubstr("loss diverged at epoch"));
  EXPECT_THAT(out.str(), HasSubstr("| gd | 1.5 | 0 | 4 | – |  | – |\n"));
  EXPECT_THAT(out.str(), HasSubstr("| gd | 0.3 | 4 | 0 | "));
  EXPECT_THAT(out.str(), HasSubstr(" | 0.0133 |"));
}

TEST(DemoKind, IsDeterministicPerSeedAndConverges) {
  const ExperimentKind kind = DemoKind();
  const std::vector<ExperimentKind> kinds = {kind};
  const std::vector<RunSpec> runs = ExpandGrid(ParseExperimentConfig(
      "name: d\nkind: demo\nsettings: {noise: 0, epochs: 300}\ngrid: {seed: [1, 2]}\n", "d.yaml",
      kinds));
  const RunContext context("seed=1", 0, "unused", nullptr);
  const RunOutput first = kind.run(runs[0].settings, context);
  const RunOutput again = kind.run(runs[0].settings, context);
  const RunOutput other = kind.run(runs[1].settings, context);
  EXPECT_EQ(first.metrics, again.metrics);
  EXPECT_EQ(first.log_rows, again.log_rows);
  EXPECT_NE(first.log_rows[0], other.log_rows[0]) << "another seed, other samples";
  EXPECT_TRUE(first.failure.empty());
  ASSERT_EQ(first.metrics.size(), 3u);
  EXPECT_EQ(first.metrics[1].first, "slope_error");
  EXPECT_LT(std::stod(first.metrics[1].second), 1e-3) << "noise-free data: the exact line";
  EXPECT_EQ(first.log_rows.size(), 300u);
}

TEST(DemoKind, ValidateRejectsOutOfRangeSettingsBeforeRunning) {
  const std::vector<ExperimentKind> kinds = {DemoKind()};
  try {
    ExpandGrid(ParseExperimentConfig("name: d\nkind: demo\ngrid:\n  learning_rate: [0.1, -1]\n",
                                     "d.yaml", kinds));
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "d.yaml:4:24: setting 'learning_rate': expected a number > 0, got '-1' (in run "
              "learning_rate=-1)");
  }
}

}  // namespace
}  // namespace ltldmp::experiments::runner
