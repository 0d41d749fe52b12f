#include "experiments/runner/grid.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <set>
#include <string>
#include <vector>

#include "experiments/runner/config.h"
#include "tests/experiments/runner/fake_kind.h"

namespace ltldmp::experiments::runner {
namespace {

class GridTest : public ::testing::Test {
 protected:
  std::vector<RunSpec> Expand(const std::string& yaml) {
    config_ = ParseExperimentConfig(yaml, "exp.yaml", kinds_);
    return ExpandGrid(config_);
  }

  const std::vector<ExperimentKind> kinds_ = {test::FakeKind(std::make_shared<test::FakeProbe>())};
  ExperimentConfig config_;
};

TEST_F(GridTest, CartesianProductInFileOrderLastSettingFastest) {
  const std::vector<RunSpec> runs = Expand(
      "name: g\nkind: fake\ngrid:\n  task: [avoid, patrol]\n  mode: [train, adversarial]\n"
      "  seed: {from: 1, count: 2}\n");
  const std::vector<std::string> expected = {
      "task=avoid,mode=train,seed=1",        "task=avoid,mode=train,seed=2",
      "task=avoid,mode=adversarial,seed=1",  "task=avoid,mode=adversarial,seed=2",
      "task=patrol,mode=train,seed=1",       "task=patrol,mode=train,seed=2",
      "task=patrol,mode=adversarial,seed=1", "task=patrol,mode=adversarial,seed=2"};
  ASSERT_EQ(runs.size(), expected.size());
  for (size_t i = 0; i < runs.size(); ++i) {
    EXPECT_EQ(runs[i].index, static_cast<int>(i));
    EXPECT_EQ(runs[i].id, expected[i]);
    EXPECT_EQ(runs[i].name, expected[i]) << "ids of plain values are already file-safe";
  }
  // Grid order follows the file, not the kind's declaration order.
  const std::vector<RunSpec> swapped =
      Expand("name: g\nkind: fake\ngrid:\n  seed: [2, 1]\n  task: [slow, avoid]\n");
  ASSERT_EQ(swapped.size(), 4u);
  EXPECT_EQ(swapped[0].id, "seed=2,task=slow");
  EXPECT_EQ(swapped[1].id, "seed=2,task=avoid");
  EXPECT_EQ(swapped[3].id, "seed=1,task=avoid");
}

TEST_F(GridTest, EveryRunHasEverySettingFromGridFixedOrDefault) {
  const std::vector<RunSpec> runs =
      Expand("name: g\nkind: fake\nsettings:\n  epochs: 7\n  lr: 0.25\ngrid:\n  seed: [5, 6]\n");
  ASSERT_EQ(runs.size(), 2u);
  const Settings& settings = runs[1].settings;
  EXPECT_EQ(settings.GetInt("seed"), 6);
  EXPECT_EQ(settings.GetInt("epochs"), 7);
  EXPECT_EQ(settings.GetDouble("lr"), 0.25);
  EXPECT_EQ(settings.GetString("task"), "avoid");  // default
  EXPECT_FALSE(settings.GetBool("verbose"));       // default
  EXPECT_EQ(settings.Location("seed").ToString(), "exp.yaml:7:13");
  EXPECT_EQ(settings.Location("epochs").ToString(), "exp.yaml:4:11");
  EXPECT_EQ(settings.Location("task").ToString(), "the default of setting 'task' of kind 'fake'");
  ASSERT_EQ(settings.entries().size(), 8u);
  EXPECT_EQ(settings.entries()[0].name, "task");  // the kind's order
}

TEST_F(GridTest, NoGridIsOneRun) {
  const std::vector<RunSpec> runs = Expand("name: g\nkind: fake\n");
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].id, "single");
  EXPECT_EQ(runs[0].settings.GetInt("epochs"), 3);
}

TEST_F(GridTest, CanonicalValuesMakeTheIds) {
  const std::vector<RunSpec> runs = Expand("name: g\nkind: fake\ngrid:\n  lr: [0.50, 1e-3, 2.0]\n");
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[0].id, "lr=0.5");
  EXPECT_EQ(runs[1].id, "lr=0.001");
  EXPECT_EQ(runs[2].id, "lr=2");
}

TEST_F(GridTest, KindValidationNamesTheValueAndTheRun) {
  try {
    Expand("name: g\nkind: fake\ngrid:\n  epochs: [2, 0]\n");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "exp.yaml:4:15: setting 'epochs': expected at least 1, got '0' (in run epochs=0)");
  }
}

TEST(FileSafeName, KeepsSafeIdsAndHashesTheRest) {
  EXPECT_EQ(FileSafeName("task=avoid,seed=3"), "task=avoid,seed=3");
  EXPECT_EQ(FileSafeName("lr=-0.5,x=1e+3"), "lr=-0.5,x=1e+3");
  const std::string a = FileSafeName("spec=G(x > 0)");
  const std::string b = FileSafeName("spec=G(x < 0)");
  EXPECT_NE(a, b);
  EXPECT_EQ(a.substr(0, 14), "spec=G_x___0_~");
  EXPECT_EQ(a.size(), 14u + 8u);
  EXPECT_EQ(a, FileSafeName("spec=G(x > 0)")) << "deterministic";
  EXPECT_EQ(FileSafeName("path=a/b").find('/'), std::string::npos);
  const std::string long_name = FileSafeName("note=" + std::string(300, 'a'));
  EXPECT_LE(long_name.size(), 120u);
  EXPECT_NE(long_name, FileSafeName("note=" + std::string(301, 'a')));
}

TEST_F(GridTest, StringValuesWithUnsafeCharactersGetDistinctNames) {
  ExperimentKind kind = test::FakeKind(std::make_shared<test::FakeProbe>());
  kind.settings[0].choices.clear();  // free-text task
  const std::vector<ExperimentKind> kinds = {kind};
  const ExperimentConfig config = ParseExperimentConfig(
      "name: g\nkind: fake\ngrid:\n  task: ['a/b', 'a_b', 'a b', 'a:b']\n", "exp.yaml", kinds);
  const std::vector<RunSpec> runs = ExpandGrid(config);
  std::set<std::string> names;
  for (const RunSpec& run : runs) names.insert(run.name);
  EXPECT_EQ(names.size(), 4u);
  EXPECT_EQ(runs[1].name, "task=a_b");
  EXPECT_EQ(runs[0].id, "task=a/b");
}

}  // namespace
}  // namespace ltldmp::experiments::runner
