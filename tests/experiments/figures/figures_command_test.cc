// `ltldmp figures` end to end on tiny experiments: it runs them, draws from their results, and
// a second call only draws.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/experiments/run_cli.h"
#include "tests/support/scratch_dir.h"

namespace ltldmp::experiments {
namespace {

using ::testing::HasSubstr;

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class FiguresCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_.Write("one_shot.yaml", R"(name: tiny_one_shot
kind: two_d
settings:
  epochs: 5
  hidden: "8,8"
  log_every: 5
  save_scenes: 1
grid:
  task: [avoid, patrol, steady, slow]
  mode: [unconstrained, constrained]
)");
    scratch_.Write("loss.yaml", R"(name: tiny_loss
kind: two_d
settings:
  task: avoid
  train_count: 4
  test_count: 2
  epochs: 4
  batch_size: 2
  hidden: "8,8"
  log_every: 2
grid:
  mode: [constrained, adversarial]
  seed: [0, 1]
)");
    scratch_.Write("figures.yaml", R"(name: tiny
formats: [png, svg]
figures:
  - name: one_shot
    type: one_shot
    experiment: one_shot.yaml
  - name: loss
    type: loss_curve
    experiment: loss.yaml
    task: avoid
    modes: [constrained, adversarial]
)");
  }

  ::ltldmp::test::ScratchDir scratch_;
};

TEST_F(FiguresCommandTest, RunsTheExperimentsAndWritesEveryFigureInEveryFormat) {
  const auto out = scratch_.path() / "out";
  const test::CliResult cli =
      test::RunCli({"figures", (scratch_.path() / "figures.yaml").string(), "--out", out.string()});
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  for (const char* name : {"one_shot", "loss"}) {
    const std::string png = ReadFile(out / (std::string(name) + ".png"));
    ASSERT_GT(png.size(), 1000u) << name;
    EXPECT_EQ(png.substr(1, 3), "PNG");
    EXPECT_THAT(ReadFile(out / (std::string(name) + ".svg")), HasSubstr("<svg"));
    EXPECT_THAT(cli.out, HasSubstr(name + std::string(".png")));
  }
  EXPECT_TRUE(std::filesystem::exists(out / "results" / "tiny_one_shot" / "results.csv"));
  // A second call finds every run done and only draws.
  const test::CliResult again =
      test::RunCli({"figures", (scratch_.path() / "figures.yaml").string(), "--out", out.string()});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_THAT(again.err, HasSubstr("0 to run"));
}

TEST_F(FiguresCommandTest, AFigureWithoutMatchingRunsNamesWhatIsMissing) {
  scratch_.Write("bad.yaml", R"(figures:
  - name: curves
    type: loss_curve
    experiment: loss.yaml
    task: avoid
    modes: [constrained, refined]
)");
  const test::CliResult cli = test::RunCli({"figures", (scratch_.path() / "bad.yaml").string(),
                                            "--out", (scratch_.path() / "out").string()});
  EXPECT_EQ(cli.exit_code, 1);
  EXPECT_THAT(cli.err, HasSubstr("figure 'curves'"));
  EXPECT_THAT(cli.err, HasSubstr("mode=refined"));
}

TEST_F(FiguresCommandTest, AMissingExperimentFileIsAnInputError) {
  scratch_.Write("missing.yaml", "figures:\n  - {name: a, type: one_shot, experiment: nope.yaml}\n");
  const test::CliResult cli = test::RunCli({"figures", (scratch_.path() / "missing.yaml").string(),
                                            "--out", (scratch_.path() / "out").string()});
  EXPECT_EQ(cli.exit_code, 1);
  EXPECT_THAT(cli.err, HasSubstr("nope.yaml"));
}

}  // namespace
}  // namespace ltldmp::experiments
