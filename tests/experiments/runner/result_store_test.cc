#include "experiments/runner/result_store.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "base/build_info.h"
#include "experiments/runner/config.h"
#include "tests/experiments/runner/fake_kind.h"
#include "tests/support/csv_fields.h"

namespace ltldmp::experiments::runner {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class ResultStoreTest : public ::testing::Test {
 protected:
  ResultStoreTest()
      : config_(ParseExperimentConfig("name: r\nkind: fake\ngrid:\n  seed: [1, 2, 3]\n", "exp.yaml",
                                      kinds_)),
        runs_(ExpandGrid(config_)),
        store_(scratch_.path() / "out") {}

  static RunOutput Output(std::vector<std::pair<std::string, std::string>> metrics) {
    RunOutput output;
    output.metrics = std::move(metrics);
    return output;
  }

  ::ltldmp::test::ScratchDir scratch_;
  const std::vector<ExperimentKind> kinds_ = {test::FakeKind(std::make_shared<test::FakeProbe>())};
  ExperimentConfig config_;
  std::vector<RunSpec> runs_;
  ResultStore store_;
};

TEST_F(ResultStoreTest, RecordHasRunSettingsMetricsSecondsStatusFailureAndProvenance) {
  const RunRecord record =
      MakeRunRecord(runs_[1], Output({{"loss", "0.25"}, {"acc", "1"}}), 1.23456);
  EXPECT_EQ(record.columns,
            (std::vector<std::string>{"run", "task", "mode", "seed", "epochs", "lr", "verbose",
                                      "throw_seed", "fail_seed", "loss", "acc", "seconds", "status",
                                      "failure", "commit", "build", "cpu"}));
  EXPECT_EQ(record.values, (std::vector<std::string>{"seed=2", "avoid", "train", "2", "3", "0.5",
                                                     "false", "-1", "-1", "0.25", "1", "1.235",
                                                     "ok", "", base::ThisBuild().commit,
                                                     base::ThisBuild().flags, base::CpuModel()}));
  EXPECT_EQ(record.status, RunStatus::kOk);
}

TEST_F(ResultStoreTest, ProvenanceSurvivesTheMergeAndOldRecordsWithoutItStillRead) {
  store_.Write(runs_[0], MakeRunRecord(runs_[0], Output({{"loss", "1"}}), 0), Output({}));
  // A record without the provenance columns.
  scratch_.Write("out/runs/seed=2.csv",
                 "run,task,mode,seed,epochs,lr,verbose,throw_seed,fail_seed,loss,seconds,"
                 "status,failure\nseed=2,avoid,train,2,3,0.5,false,-1,-1,2,0.5,ok,\n");
  const MergedResults merged = store_.Merge(runs_);
  ASSERT_EQ(merged.rows.size(), 2u);
  const std::vector<std::string> tail(merged.columns.end() - 6, merged.columns.end());
  EXPECT_EQ(tail,
            (std::vector<std::string>{"seconds", "status", "failure", "commit", "build", "cpu"}));
  EXPECT_EQ(merged.rows[0][merged.ColumnIndex("build")], base::ThisBuild().flags);
  EXPECT_EQ(merged.rows[0][merged.ColumnIndex("cpu")], base::CpuModel());
  EXPECT_EQ(merged.rows[1][merged.ColumnIndex("commit")], "");
  EXPECT_EQ(merged.rows[1][merged.ColumnIndex("loss")], "2");
}

TEST_F(ResultStoreTest, FailureAndInvalidOutputAreRecordedNotDropped) {
  RunOutput diverged = Output({{"loss", "nan"}});
  diverged.failure = "loss is nan at epoch 3";
  const RunRecord failed = MakeRunRecord(runs_[0], diverged, 0);
  EXPECT_EQ(failed.status, RunStatus::kFailed);
  auto value_of = [&failed](const std::string& column) {
    const auto it = std::find(failed.columns.begin(), failed.columns.end(), column);
    return it == failed.columns.end() ? std::string("(no column)")
                                      : failed.values[it - failed.columns.begin()];
  };
  EXPECT_EQ(value_of("status"), "failed");
  EXPECT_EQ(value_of("failure"), "loss is nan at epoch 3");
  EXPECT_EQ(failed.columns[9], "loss") << "partial metrics are kept";

  const RunRecord clash = MakeRunRecord(runs_[0], Output({{"seed", "1"}}), 0);
  EXPECT_EQ(clash.status, RunStatus::kFailed);
  EXPECT_EQ(clash.failure,
            "invalid output of the experiment kind: metric 'seed' has the name of a setting");
  EXPECT_EQ(MakeRunRecord(runs_[0], Output({{"a", "1"}, {"a", "2"}}), 0).failure,
            "invalid output of the experiment kind: metric 'a' is returned twice");
  EXPECT_EQ(MakeRunRecord(runs_[0], Output({{"status", "1"}}), 0).failure,
            "invalid output of the experiment kind: metric 'status' is a column the runner adds");
  RunOutput bad_log = Output({});
  bad_log.log_header = {"epoch", "loss"};
  bad_log.log_rows = {{"1", "0.5"}, {"2"}};
  EXPECT_EQ(MakeRunRecord(runs_[0], bad_log, 0).failure,
            "invalid output of the experiment kind: log row 2 has 1 fields, the header 2");
}

TEST_F(ResultStoreTest, WriteThenReadRoundTripsAndWritesTheLog) {
  EXPECT_FALSE(store_.Read(runs_[0]).has_value());
  RunOutput output = Output({{"note", "a, \"quoted\"\nnote"}});
  output.log_header = {"epoch", "loss"};
  output.log_rows = {{"1", "0.5"}, {"2", "0.25"}};
  const RunRecord record = MakeRunRecord(runs_[0], output, 2);
  store_.Write(runs_[0], record, output);
  EXPECT_EQ(store_.RunFile(runs_[0]), scratch_.path() / "out" / "runs" / "seed=1.csv");
  EXPECT_EQ(test::ReadFile(store_.LogFile(runs_[0])), "epoch,loss\n1,0.5\n2,0.25\n");
  const std::optional<RunRecord> read = store_.Read(runs_[0]);
  ASSERT_TRUE(read.has_value());
  EXPECT_EQ(read->columns, record.columns);
  EXPECT_EQ(read->values, record.values);
  EXPECT_EQ(read->status, RunStatus::kOk);
}

TEST_F(ResultStoreTest, ReadRefusesRecordsOfAnotherExperiment) {
  store_.Write(runs_[0], MakeRunRecord(runs_[0], Output({}), 0), Output({}));
  const std::vector<ExperimentKind>& kinds = kinds_;
  const ExperimentConfig changed = ParseExperimentConfig(
      "name: r\nkind: fake\nsettings:\n  epochs: 9\ngrid:\n  seed: [1]\n", "exp2.yaml", kinds);
  const std::vector<RunSpec> changed_runs = ExpandGrid(changed);
  try {
    store_.Read(changed_runs[0]);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              store_.RunFile(runs_[0]).string() +
                  ": recorded with epochs=3, but the experiment gives epochs=9 (exp2.yaml:4:11): "
                  "expected the results of this experiment, got those of another; use another "
                  "--out, or delete the file to recompute the run");
  }
}

TEST_F(ResultStoreTest, ReadRefusesAFileThatIsNoRecord) {
  fs::create_directories(scratch_.path() / "out" / "runs");
  scratch_.Write("out/runs/seed=2.csv", "just text\n");
  try {
    store_.Read(runs_[1]);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("seed=2.csv: not a run record: expected a header and one row"));
    EXPECT_THAT(e.what(), HasSubstr("delete the file to recompute the run"));
  }
}

TEST_F(ResultStoreTest, RemovesOnlyTheTemporariesOfTheGivenRuns) {
  fs::create_directories(scratch_.path() / "out" / "runs");
  fs::create_directories(scratch_.path() / "out" / "logs");
  scratch_.Write("out/runs/.seed=1.csv.tmp-host-1-0", "run,se");
  scratch_.Write("out/logs/.seed=1.csv.tmp-host-1-1", "epoch");
  scratch_.Write("out/runs/.seed=2.csv.tmp-other-7-0", "run");
  EXPECT_EQ(store_.RemoveTemporaryFiles({&runs_[0]}), 2);
  EXPECT_FALSE(fs::exists(scratch_.path() / "out/runs/.seed=1.csv.tmp-host-1-0"));
  EXPECT_TRUE(fs::exists(scratch_.path() / "out/runs/.seed=2.csv.tmp-other-7-0"))
      << "another shard's run: it may be writing right now";
}

TEST_F(ResultStoreTest, MergeKeepsGridOrderAndTheUnionOfColumns) {
  store_.Write(runs_[2], MakeRunRecord(runs_[2], Output({{"b", "3"}, {"c", "x"}}), 0), Output({}));
  store_.Write(runs_[0], MakeRunRecord(runs_[0], Output({{"a", "1"}, {"b", "2"}}), 0), Output({}));
  scratch_.Write("out/runs/old_run.csv", "run\nold\n");
  scratch_.Write("out/runs/.seed=2.csv.tmp-h-1-0", "partial");
  const MergedResults merged = store_.Merge(runs_);
  ASSERT_EQ(merged.runs.size(), 2u);
  EXPECT_EQ(merged.runs[0]->id, "seed=1");
  EXPECT_EQ(merged.runs[1]->id, "seed=3");
  ASSERT_EQ(merged.missing.size(), 1u);
  EXPECT_EQ(merged.missing[0]->id, "seed=2");
  EXPECT_EQ(merged.stray_files, std::vector<std::string>{"old_run.csv"});
  const std::vector<std::string> tail(merged.columns.begin() + 9, merged.columns.end());
  EXPECT_EQ(tail, (std::vector<std::string>{"a", "b", "c", "seconds", "status", "failure", "commit",
                                            "build", "cpu"}));
  EXPECT_EQ(merged.rows[0][merged.ColumnIndex("c")], "");
  EXPECT_EQ(merged.rows[1][merged.ColumnIndex("a")], "");
  EXPECT_EQ(merged.rows[1][merged.ColumnIndex("c")], "x");
  store_.WriteResultsCsv(merged);
  const auto rows = ::ltldmp::test::CsvFields(test::ReadFile(store_.ResultsCsv()), "results.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0], merged.columns);
  EXPECT_EQ(rows[2][0], "seed=3");
}

}  // namespace
}  // namespace ltldmp::experiments::runner
