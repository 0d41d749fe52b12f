#include "experiments/runner/run_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "base/input_error.h"
#include "experiments/runner/demo_kind.h"
#include "tests/experiments/runner/fake_kind.h"
#include "tests/experiments/runner/registered_command.h"
#include "tests/support/csv_fields.h"

namespace ltldmp::experiments::runner {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

using CliResult = test::CommandResult;

constexpr char kSweep[] = R"(name: cli_sweep
kind: fake
grid:
  task: [avoid, slow]
  seed: {from: 1, count: 3}
table:
  group_by: [task]
  columns: [score]
  reference:
    - {task: slow, score: 4.5}
)";

class RunCommandTest : public ::testing::Test {
 protected:
  // The real command line of `ltldmp run`, registered on an app the way experiments/cli.cc
  // registers its subcommands, and handled the way RunCommandLine handles them.
  CliResult Cli(std::vector<std::string> args) {
    return test::RunRegisteredCommand(
        "run", std::move(args),
        [this](CLI::App& app, CommandRunner* runner) { AddRunCommand(app, runner, &kinds_); });
  }

  std::string Yaml(const std::string& text = kSweep) {
    return scratch_.Write("exp.yaml", text).string();
  }
  std::string Dir(const std::string& name) const { return (scratch_.path() / name).string(); }

  static std::vector<std::vector<std::string>> ResultsWithoutSeconds(const std::string& dir) {
    auto rows =
        ::ltldmp::test::CsvFields(test::ReadFile(fs::path(dir) / "results.csv"), "results.csv");
    size_t seconds = 0;
    while (seconds < rows[0].size() && rows[0][seconds] != "seconds") ++seconds;
    for (auto& row : rows) row.erase(row.begin() + static_cast<long>(seconds));
    return rows;
  }

  ::ltldmp::test::ScratchDir scratch_;
  std::shared_ptr<test::FakeProbe> probe_ = std::make_shared<test::FakeProbe>();
  const std::vector<ExperimentKind> kinds_ = {test::FakeKind(probe_), DemoKind()};
};

TEST_F(RunCommandTest, HelpDescribesTheFileTheFolderShardsAndTheKinds) {
  const CliResult result = Cli({"--help"});
  EXPECT_EQ(result.exit_code, kExitSuccess);
  EXPECT_THAT(result.out, AllOf(HasSubstr("FILE.yaml REQUIRED"), HasSubstr("--out"),
                                HasSubstr("--jobs"), HasSubstr("--shard K/N"),
                                HasSubstr("--retry-failed"), HasSubstr("--merge-only"),
                                HasSubstr("--list"), HasSubstr("seed: {from: 1, count: 5}"),
                                HasSubstr("reference:"), HasSubstr("--shard auto"), HasSubstr("afterok"),
                                HasSubstr("kill -9"), HasSubstr("Exit status: 0 done")));
  EXPECT_THAT(result.out, HasSubstr("  fake: a fake kind for tests\n"));
  EXPECT_THAT(result.out,
              HasSubstr("    task                   string  default avoid      the task "
                        "(one of avoid, patrol, slow)\n"));
  EXPECT_THAT(result.out, HasSubstr("    metrics: final_loss slope_error intercept_error\n"));
}

TEST_F(RunCommandTest, RunsASweepEndToEnd) {
  const CliResult result = Cli({Yaml(), "--out", Dir("out"), "--jobs", "2"});
  ASSERT_EQ(result.exit_code, kExitSuccess) << result.err;
  EXPECT_EQ(probe_->Calls().size(), 6u);
  EXPECT_EQ(result.out, test::ReadFile(fs::path(Dir("out")) / "table.md"));
  EXPECT_THAT(result.out, HasSubstr("| task | n | failed | score | score (reference) |\n"));
  EXPECT_THAT(result.out, HasSubstr("| avoid | 3 | 0 | 4 ± 0.5 |  |\n"));
  EXPECT_THAT(result.out, HasSubstr("| slow | 3 | 0 | 4 ± 0.5 | 4.5 |\n"));
  EXPECT_THAT(result.err, HasSubstr("[6/6] ok"));
  EXPECT_THAT(result.err, HasSubstr("timing: 6 runs in"));
  EXPECT_EQ(ResultsWithoutSeconds(Dir("out")).size(), 7u);

  // The same command again resumes: nothing left to run.
  probe_->calls.clear();
  const CliResult again = Cli({Yaml(), "--out", Dir("out")});
  EXPECT_EQ(again.exit_code, kExitSuccess);
  EXPECT_TRUE(probe_->Calls().empty());
  EXPECT_EQ(again.out, result.out);
}

TEST_F(RunCommandTest, ShardsThenMergeOnlyEqualAnUnshardedRun) {
  const std::string yaml = Yaml();
  ASSERT_EQ(Cli({yaml, "--out", Dir("all")}).exit_code, kExitSuccess);
  for (const char* shard : {"1/3", "2/3", "3/3"}) {
    const CliResult result = Cli({yaml, "--out", Dir("shards"), "--shard", shard, "-j", "1"});
    ASSERT_EQ(result.exit_code, kExitSuccess) << result.err;
    EXPECT_THAT(result.err, HasSubstr(std::string("shard ") + shard + " has 2"));
  }
  const CliResult merged = Cli({yaml, "--merge-only", "--out", Dir("shards")});
  ASSERT_EQ(merged.exit_code, kExitSuccess) << merged.err;
  EXPECT_THAT(merged.err, HasSubstr("merged 6 of 6 runs into"));
  EXPECT_EQ(ResultsWithoutSeconds(Dir("shards")), ResultsWithoutSeconds(Dir("all")));
}

TEST_F(RunCommandTest, ListShowsEachRunsState) {
  const std::string yaml = Yaml();
  ASSERT_EQ(Cli({yaml, "--out", Dir("out"), "--shard", "1/2"}).exit_code, kExitSuccess);
  probe_->calls.clear();
  const CliResult result = Cli({yaml, "--out", Dir("out"), "--list"});
  EXPECT_EQ(result.exit_code, kExitSuccess);
  EXPECT_TRUE(probe_->Calls().empty());
  EXPECT_EQ(result.out,
            "    0  done    task=avoid,seed=1\n"
            "    1  pending task=avoid,seed=2\n"
            "    2  done    task=avoid,seed=3\n"
            "    3  pending task=slow,seed=1\n"
            "    4  done    task=slow,seed=2\n"
            "    5  pending task=slow,seed=3\n"
            "6 runs of 6: 3 done, 0 failed, 3 pending (in " +
                Dir("out") + ")\n");
  const CliResult shard = Cli({yaml, "--out", Dir("out"), "--list", "--shard", "2/2"});
  EXPECT_THAT(shard.out, HasSubstr("3 runs in shard 2/2 of 6: 0 done, 0 failed, 3 pending"));
}

TEST_F(RunCommandTest, DefaultFolderIsResultsSlashName) {
  const std::string yaml = Yaml();
  struct InFolder {  // restores the working directory even when an assertion throws
    fs::path previous = fs::current_path();
    explicit InFolder(const fs::path& folder) { fs::current_path(folder); }
    ~InFolder() { fs::current_path(previous); }
  };
  CliResult result;
  {
    const InFolder in_scratch(scratch_.path());
    result = Cli({yaml, "-j", "1"});
  }
  EXPECT_EQ(result.exit_code, kExitSuccess) << result.err;
  EXPECT_TRUE(fs::exists(scratch_.path() / "results" / "cli_sweep" / "results.csv"));
}

TEST_F(RunCommandTest, BadCommandLinesExitWithUsageError) {
  const std::string yaml = Yaml();
  for (const char* shard : {"0/3", "4/3", "3", "a/b", "1/0", "-1/2", "1/3/4"}) {
    const CliResult result = Cli({yaml, "--shard", shard});
    EXPECT_EQ(result.exit_code, kExitUsageError) << shard;
    EXPECT_THAT(result.err, HasSubstr("expected K/N with 1 <= K <= N")) << shard;
  }
  const CliResult jobs = Cli({yaml, "--jobs", "0"});
  EXPECT_EQ(jobs.exit_code, kExitUsageError);
  EXPECT_THAT(jobs.err, HasSubstr("expected an integer >= 1, got '0'"));
  const CliResult merge_shard = Cli({yaml, "--merge-only", "--shard", "1/2"});
  EXPECT_EQ(merge_shard.exit_code, kExitUsageError);
  EXPECT_THAT(merge_shard.err, HasSubstr("--shard excludes --merge-only"));
  EXPECT_EQ(Cli({yaml, "--list", "--retry-failed"}).exit_code, kExitUsageError);
  EXPECT_EQ(Cli({}).exit_code, kExitUsageError);
  EXPECT_TRUE(probe_->Calls().empty());
}

TEST_F(RunCommandTest, BadInputExitsWithInputErrorAndTheMessage) {
  const CliResult yaml =
      Cli({Yaml("name: x\nkind: fake\ngrid:\n  sed: [1]\n"), "--out", Dir("out")});
  EXPECT_EQ(yaml.exit_code, kExitInputError);
  EXPECT_THAT(yaml.err,
              StartsWith("error: " + (scratch_.path() / "exp.yaml").string() +
                         ":4:3: unknown setting of kind 'fake' in grid: expected one of "));
  const CliResult missing = Cli({Dir("nothere.yaml")});
  EXPECT_EQ(missing.exit_code, kExitInputError);
  EXPECT_THAT(missing.err, HasSubstr("cannot read the experiment file"));
  EXPECT_TRUE(probe_->Calls().empty());
}

TEST_F(RunCommandTest, FailedRunsAreRecordedAndTheExitStatusSaysSo) {
  const std::string yaml =
      Yaml("name: f\nkind: fake\nsettings: {fail_seed: 1}\ngrid:\n  seed: [1, 2]\n");
  const CliResult result = Cli({yaml, "--out", Dir("out")});
  EXPECT_EQ(result.exit_code, kExitRunsFailed);
  EXPECT_THAT(result.out, HasSubstr("| 1 | 0 | 1 | – | – |\n| 2 | 1 | 0 | 4 | 3 |\n"));
  EXPECT_THAT(result.err, HasSubstr("failed 0.0 s  seed=1: fake divergence"));
  EXPECT_TRUE(fs::exists(fs::path(Dir("out")) / "runs" / "seed=2.csv"))
      << "the other runs are recorded before the command fails";

  // A rerun keeps the failure (a result) and still reports it, so a scheduler's afterok merge
  // is not released by a resubmission that had nothing to do.
  probe_->calls.clear();
  const CliResult again = Cli({yaml, "--out", Dir("out")});
  EXPECT_EQ(again.exit_code, kExitRunsFailed);
  EXPECT_TRUE(probe_->Calls().empty());
  EXPECT_THAT(again.err, HasSubstr("1 runs of this shard were recorded as failed before"));

  // The shard without the failing run succeeds.
  const CliResult shard = Cli({yaml, "--out", Dir("out2"), "--shard", "2/2"});
  EXPECT_EQ(shard.exit_code, kExitSuccess) << shard.err;

  // The merge of a folder with a failed run reports it.
  const CliResult merged = Cli({yaml, "--out", Dir("out"), "--merge-only"});
  EXPECT_EQ(merged.exit_code, kExitRunsFailed);
  EXPECT_THAT(merged.err, HasSubstr("1 of the 2 merged runs failed"));
}

TEST_F(RunCommandTest, MergingAnIncompleteFolderExitsWithRunsFailed) {
  const std::string yaml = Yaml();
  ASSERT_EQ(Cli({yaml, "--out", Dir("out"), "--shard", "1/2"}).exit_code, kExitSuccess);
  const CliResult partial = Cli({yaml, "--out", Dir("out"), "--merge-only"});
  EXPECT_EQ(partial.exit_code, kExitRunsFailed);
  EXPECT_THAT(partial.err, HasSubstr("3 of 6 runs have no result"));
  ASSERT_EQ(Cli({yaml, "--out", Dir("out"), "--shard", "2/2"}).exit_code, kExitSuccess);
  EXPECT_EQ(Cli({yaml, "--out", Dir("out"), "--merge-only"}).exit_code, kExitSuccess);
}

// Sets environment variables for one test and restores them after it.
class ScopedEnvironment {
 public:
  void Set(const std::string& name, const char* value) {
    const char* old = std::getenv(name.c_str());
    saved_.emplace_back(name, old != nullptr ? std::optional<std::string>(old) : std::nullopt);
    if (value != nullptr) {
      ::setenv(name.c_str(), value, 1);
    } else {
      ::unsetenv(name.c_str());
    }
  }
  ~ScopedEnvironment() {
    for (auto it = saved_.rbegin(); it != saved_.rend(); ++it) {
      if (it->second) {
        ::setenv(it->first.c_str(), it->second->c_str(), 1);
      } else {
        ::unsetenv(it->first.c_str());
      }
    }
  }

 private:
  std::vector<std::pair<std::string, std::optional<std::string>>> saved_;
};

TEST_F(RunCommandTest, ShardAutoTakesKAndNFromSlurmsArrayVariables) {
  const std::string yaml = Yaml();
  ScopedEnvironment environment;
  environment.Set("SLURM_ARRAY_TASK_ID", "3");
  environment.Set("SLURM_ARRAY_TASK_MIN", "2");
  environment.Set("SLURM_ARRAY_TASK_COUNT", "2");
  environment.Set("SLURM_ARRAY_TASK_STEP", nullptr);
  const CliResult result = Cli({yaml, "--out", Dir("auto"), "--shard", "auto"});
  ASSERT_EQ(result.exit_code, kExitSuccess) << result.err;
  EXPECT_THAT(result.err, HasSubstr("shard 2/2 has 3"));
  EXPECT_THAT(Cli({yaml, "--out", Dir("auto"), "--list", "--shard", "auto"}).out,
              HasSubstr("3 runs in shard 2/2 of 6: 3 done, 0 failed, 0 pending"));

  environment.Set("SLURM_ARRAY_TASK_ID", nullptr);
  const CliResult outside = Cli({yaml, "--out", Dir("auto"), "--shard", "auto"});
  EXPECT_EQ(outside.exit_code, kExitUsageError);
  EXPECT_THAT(outside.err, HasSubstr("--shard auto: expected Slurm's array variables"));
  EXPECT_THAT(outside.err, HasSubstr("got no SLURM_ARRAY_TASK_ID"));
}

TEST(ShardFromSlurm, CountsFromTheArraysFirstIdInSteps) {
  const auto shard = [](std::map<std::string, std::string> values) {
    return ShardFromSlurm([values](const char* name) -> const char* {
      const auto it = values.find(name);
      return it == values.end() ? nullptr : it->second.c_str();
    });
  };
  const auto check = [&](std::map<std::string, std::string> values, int k, int n) {
    const Shard s = shard(values);
    EXPECT_EQ(s.index, k);
    EXPECT_EQ(s.count, n);
  };
  // --array=1-8, task 1 and task 8; --array=0-7, task 0; --array=3-11:4 (3, 7, 11), task 7.
  check({{"SLURM_ARRAY_TASK_ID", "1"}, {"SLURM_ARRAY_TASK_MIN", "1"},
         {"SLURM_ARRAY_TASK_COUNT", "8"}}, 1, 8);
  check({{"SLURM_ARRAY_TASK_ID", "8"}, {"SLURM_ARRAY_TASK_MIN", "1"},
         {"SLURM_ARRAY_TASK_COUNT", "8"}}, 8, 8);
  check({{"SLURM_ARRAY_TASK_ID", "0"}, {"SLURM_ARRAY_TASK_MIN", "0"},
         {"SLURM_ARRAY_TASK_COUNT", "8"}}, 1, 8);
  check({{"SLURM_ARRAY_TASK_ID", "7"}, {"SLURM_ARRAY_TASK_MIN", "3"},
         {"SLURM_ARRAY_TASK_STEP", "4"}, {"SLURM_ARRAY_TASK_COUNT", "3"}}, 2, 3);
  const auto fails = [&](std::map<std::string, std::string> values, const std::string& message) {
    try {
      shard(values);
      ADD_FAILURE() << "no error, expected: " << message;
    } catch (const base::InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(message));
    }
  };
  fails({{"SLURM_ARRAY_TASK_MIN", "1"}, {"SLURM_ARRAY_TASK_COUNT", "8"}},
        "got no SLURM_ARRAY_TASK_ID");
  fails({{"SLURM_ARRAY_TASK_ID", "1"}, {"SLURM_ARRAY_TASK_COUNT", "8"}},
        "got no SLURM_ARRAY_TASK_MIN");
  fails({{"SLURM_ARRAY_TASK_ID", "1"}, {"SLURM_ARRAY_TASK_MIN", "1"}},
        "got no SLURM_ARRAY_TASK_COUNT");
  fails({{"SLURM_ARRAY_TASK_ID", "x1"}, {"SLURM_ARRAY_TASK_MIN", "1"},
         {"SLURM_ARRAY_TASK_COUNT", "8"}},
        "expected SLURM_ARRAY_TASK_ID to be an integer >= 0, got 'x1'");
  // --array=1,5,9 (a list): ids do not fit COUNT with step 1.
  fails({{"SLURM_ARRAY_TASK_ID", "9"}, {"SLURM_ARRAY_TASK_MIN", "1"},
         {"SLURM_ARRAY_TASK_COUNT", "3"}},
        "expected an array task id in an evenly spaced range (e.g. --array=1-8 or 0-15:1), got "
        "SLURM_ARRAY_TASK_ID=9, SLURM_ARRAY_TASK_MIN=1, SLURM_ARRAY_TASK_STEP=1, "
        "SLURM_ARRAY_TASK_COUNT=3");
  fails({{"SLURM_ARRAY_TASK_ID", "0"}, {"SLURM_ARRAY_TASK_MIN", "1"},
         {"SLURM_ARRAY_TASK_COUNT", "3"}},
        "evenly spaced range");
}

TEST(ParseShard, AcceptsKOfNFromOne) {
  EXPECT_EQ(ParseShard("1/1").index, 1);
  EXPECT_EQ(ParseShard("3/10").index, 3);
  EXPECT_EQ(ParseShard("3/10").count, 10);
  try {
    ParseShard("11/10");
    FAIL() << "no error";
  } catch (const base::InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--shard: expected K/N with 1 <= K <= N, e.g. 2/8, got '11/10'");
  }
}

}  // namespace
}  // namespace ltldmp::experiments::runner
