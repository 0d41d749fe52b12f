#include "experiments/runner/table.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "base/build_info.h"
#include "experiments/runner/config.h"
#include "experiments/runner/grid.h"
#include "experiments/runner/result_store.h"
#include "tests/experiments/runner/fake_kind.h"

namespace ltldmp::experiments::runner {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// The line table.md ends with when every run comes from this binary.
std::string ProvenanceLine() {
  return "\nAll runs: commit " + base::ThisBuild().commit + ", build `" + base::ThisBuild().flags +
         "`, CPU " + base::CpuModel() + ".\n";
}

class TableTest : public ::testing::Test {
 protected:
  void Load(const std::string& table) {
    config_ = ParseExperimentConfig(
        "name: t\ndescription: A test table.\nkind: fake\ngrid:\n  task: [avoid, patrol]\n"
        "  seed: [1, 2, 3]\n" +
            table,
        "exp.yaml", kinds_);
    runs_ = ExpandGrid(config_);
  }
  void Record(int index, std::vector<std::pair<std::string, std::string>> metrics,
              const std::string& failure = "") {
    RunOutput output;
    output.metrics = std::move(metrics);
    output.failure = failure;
    store_.Write(runs_[index], MakeRunRecord(runs_[index], output, 0.5), output);
  }

  ::ltldmp::test::ScratchDir scratch_;
  const std::vector<ExperimentKind> kinds_ = {test::FakeKind(std::make_shared<test::FakeProbe>())};
  ExperimentConfig config_;
  std::vector<RunSpec> runs_;
  ResultStore store_{scratch_.path()};
};

TEST_F(TableTest, MeanStdNAndReferenceValuesBesideOurs) {
  Load(
      "table:\n  group_by: [task]\n  columns: [score]\n  reference:\n"
      "    - {task: avoid, score: 0.0272}\n    - {task: slow, score: 0.03}\n");
  Record(0, {{"score", "1"}});
  Record(1, {{"score", "2"}});
  Record(2, {{"score", "3"}});
  Record(3, {{"score", "10"}});
  Record(4, {}, "diverged");  // run 5 (patrol, seed 3) has not run
  const std::string table = FormatTable(config_, store_.Merge(runs_));
  EXPECT_EQ(table,
            "# t\n\nA test table.\n\n"
            "| task | n | failed | score | score (reference) |\n"
            "|---|---:|---:|---:|---:|\n"
            "| avoid | 3 | 0 | 2 ± 1 | 0.0272 |\n"
            "| patrol | 1 | 1 | 10 |  |\n"
            "| slow | 0 | 0 | – | 0.03 |\n"
            "\nKind `fake`; 5 of 6 runs finished (4 ok, 1 failed, 1 not run yet). Cells: mean ± "
            "sample standard deviation over the group's n successful runs (with (n=k) when only "
            "k of them have the value).\n" +
                ProvenanceLine());
}

TEST_F(TableTest, DefaultsToTheGridAndTheNumericMetrics) {
  Load("");
  for (int i = 0; i < 6; ++i) {
    Record(i, {{"score", std::to_string(i)}, {"label", "x"}, {"loss", "0.125"}});
  }
  const std::string table = FormatTable(config_, store_.Merge(runs_));
  EXPECT_THAT(table, HasSubstr("| task | seed | n | failed | score | loss |\n"));
  EXPECT_THAT(table, HasSubstr("| patrol | 3 | 1 | 0 | 5 | 0.125 |\n"));
}

TEST_F(TableTest, SaysWhenFewerRunsHaveAValue) {
  Load("table:\n  group_by: [task]\n  columns: [score, seconds]\n");
  Record(0, {{"score", "1.5"}});
  Record(1, {{"score", "2.5"}});
  Record(2, {{"other", "1"}});
  const std::string table = FormatTable(config_, store_.Merge(runs_));
  EXPECT_THAT(table, HasSubstr("| avoid | 3 | 0 | 2 ± 0.7071 (n=2) | 0.5 ± 0 |\n"));
}

TEST_F(TableTest, AColumnNoRunReturnsIsAnError) {
  Load("table:\n  group_by: [task]\n  columns: [scroe]\n");
  Record(0, {{"score", "1"}});
  try {
    FormatTable(config_, store_.Merge(runs_));
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "exp.yaml:9:13: table column: expected a metric the runs return (score) or "
              "'seconds', got 'scroe'; results.csv is complete, so fix the name and rerun with "
              "--merge-only");
  }
}

TEST_F(TableTest, ListsEachBuildAndCpuWhenTheRunsMixedThem) {
  Load("table:\n  group_by: [task]\n  columns: [score]\n");
  for (int i = 0; i < 4; ++i) Record(i, {{"score", "1"}});
  // Run 2 as another node would have recorded it: same columns, another CPU and build.
  RunOutput output;
  output.metrics = {{"score", "1"}};
  RunRecord other = MakeRunRecord(runs_[2], output, 0.5);
  const auto set = [&other](const std::string& column, const std::string& value) {
    for (size_t i = 0; i < other.columns.size(); ++i) {
      if (other.columns[i] == column) other.values[i] = value;
    }
  };
  set("build", "GNU 12.2.0 Release -O3 -DNDEBUG -march=native");
  set("cpu", "Some Older CPU");
  store_.Write(runs_[2], other, output);
  // Run 3 without the provenance columns.
  scratch_.Write(
      "runs/" + runs_[3].name + ".csv",
      "run,task,seed,score,seconds,status,failure\n\"" + runs_[3].id + "\",patrol,1,1,0.5,ok,\n");

  const std::string table = FormatTable(config_, store_.Merge(runs_));
  EXPECT_THAT(table, HasSubstr("\n**Mixed builds:** these runs come from 2 combinations of "
                               "commit, build and CPU (and 1 runs recorded none); numbers from "
                               "different builds or CPUs need not agree bit for bit.\n\n"));
  EXPECT_THAT(table, HasSubstr("- 2 runs: commit " + base::ThisBuild().commit + ", build `" +
                               base::ThisBuild().flags + "`, CPU " + base::CpuModel() + "\n"));
  EXPECT_THAT(table, HasSubstr("- 1 run: commit " + base::ThisBuild().commit +
                               ", build `GNU 12.2.0 Release -O3 -DNDEBUG -march=native`, CPU "
                               "Some Older CPU\n"));
  EXPECT_THAT(table, Not(HasSubstr("All runs:")));
}

TEST_F(TableTest, GroupsOfALargeSweepKeepGridOrder) {
  // Many groups: the lookup of a row's group is a map, and the order must still be the grid's.
  config_ = ParseExperimentConfig(
      "name: t\nkind: fake\ngrid:\n  seed: {from: 0, count: 300}\n  task: [patrol, avoid]\n"
      "table:\n  group_by: [seed]\n  columns: [score]\n",
      "exp.yaml", kinds_);
  runs_ = ExpandGrid(config_);
  for (size_t i = 0; i < runs_.size(); ++i) {
    Record(static_cast<int>(i), {{"score", std::to_string(i % 2)}});
  }
  const std::string table = FormatTable(config_, store_.Merge(runs_));
  size_t previous = 0;
  for (const int seed : {0, 1, 2, 150, 299}) {
    const std::string row = "| " + std::to_string(seed) + " | 2 | 0 | 0.5 ± 0.7071 |\n";
    const size_t at = table.find(row);
    ASSERT_NE(at, std::string::npos) << row;
    EXPECT_GT(at, previous) << row;
    previous = at;
  }
}

}  // namespace
}  // namespace ltldmp::experiments::runner
