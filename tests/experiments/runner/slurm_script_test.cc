#include "experiments/runner/slurm_script.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "base/input_error.h"
#include "tests/support/error_message.h"

namespace ltldmp::experiments::runner {
namespace {

using ::ltldmp::test::ThrowMessage;
using ::testing::HasSubstr;

SlurmJobOptions Options() {
  SlurmJobOptions options;
  options.binary = "/opt/ltldmp/bin/ltldmp";
  options.experiment_file = "/data/me/sweeps/table 3.yaml";
  options.out_dir = "/shared/results/table3";
  options.name = "table3_robot";
  options.shards = 16;
  return options;
}

TEST(SlurmScriptTest, ArrayScriptRunsOneShardPerTask) {
  EXPECT_EQ(ArrayScript(Options()),
            "#!/bin/bash\n"
            "# Written by `ltldmp slurm`: task K of this job array runs shard K of the sweep "
            "(`ltldmp run\n"
            "# --shard auto` reads K and N from Slurm's variables). The runs already recorded "
            "in the\n"
            "# results folder are skipped, so submitting the same script again only runs the "
            "others.\n"
            "#SBATCH --job-name=ltldmp-table3_robot\n"
            "#SBATCH --array=1-16\n"
            "#SBATCH --output=/shared/results/table3/slurm/logs/array-%A_%a.out\n"
            "echo \"ltldmp slurm: array task $SLURM_ARRAY_TASK_ID of $SLURM_ARRAY_TASK_COUNT "
            "(job ${SLURM_ARRAY_JOB_ID}_$SLURM_ARRAY_TASK_ID) on $(hostname)\"\n"
            "exec /opt/ltldmp/bin/ltldmp run '/data/me/sweeps/table 3.yaml' --out "
            "/shared/results/table3 --shard auto\n");
}

TEST(SlurmScriptTest, ArrayScriptWithEveryOption) {
  SlurmJobOptions options = Options();
  options.out_dir = "/shared/my results";
  options.parallel = 4;
  options.partition = "cpu";
  options.time = "2:00:00";
  options.cpus_per_task = 8;
  options.sbatch_args = {"--mem=16G", "--account=robots", "--comment=table 3"};
  options.retry_failed = true;
  const std::string script = ArrayScript(options);
  EXPECT_THAT(script,
              HasSubstr("\n#SBATCH --array=1-16%4\n"
                        "#SBATCH --output=\"/shared/my results/slurm/logs/array-%A_%a.out\"\n"
                        "#SBATCH --cpus-per-task=8\n"
                        "#SBATCH --partition=cpu\n"
                        "#SBATCH --time=2:00:00\n"
                        "#SBATCH --mem=16G\n"
                        "#SBATCH --account=robots\n"
                        "#SBATCH \"--comment=table 3\"\n"
                        "echo "));
  EXPECT_THAT(script, HasSubstr("\nexec /opt/ltldmp/bin/ltldmp run '/data/me/sweeps/table 3.yaml' "
                                "--out '/shared/my results' --shard auto --retry-failed\n"));
}

TEST(SlurmScriptTest, MergeScriptMergesWithTheSameOptionsButOneCpu) {
  SlurmJobOptions options = Options();
  options.parallel = 4;
  options.partition = "cpu";
  options.time = "30";
  options.cpus_per_task = 8;
  options.sbatch_args = {"--mem=16G"};
  options.retry_failed = true;  // the merge runs nothing, so it has no use for it
  EXPECT_EQ(MergeScript(options),
            "#!/bin/bash\n"
            "# Written by `ltldmp slurm`: merges the shards' run records into results.csv and\n"
            "# table.md. Submitted with --dependency=afterok:<array job> "
            "--kill-on-invalid-dep=yes,\n"
            "# so it runs only when every shard succeeded and is cancelled when one did not.\n"
            "#SBATCH --job-name=ltldmp-table3_robot-merge\n"
            "#SBATCH --output=/shared/results/table3/slurm/logs/merge-%j.out\n"
            "#SBATCH --partition=cpu\n"
            "#SBATCH --time=30\n"
            "#SBATCH --mem=16G\n"
            "exec /opt/ltldmp/bin/ltldmp run '/data/me/sweeps/table 3.yaml' --out "
            "/shared/results/table3 --merge-only\n");
}

TEST(SlurmScriptTest, ShellQuoteKeepsPlainWordsAndQuotesTheRest) {
  EXPECT_EQ(ShellQuote("/a/b-c_d.yaml"), "/a/b-c_d.yaml");
  EXPECT_EQ(ShellQuote("a b"), "'a b'");
  EXPECT_EQ(ShellQuote("it's"), "'it'\\''s'");
  EXPECT_EQ(ShellQuote("$HOME;rm"), "'$HOME;rm'");
  EXPECT_EQ(ShellQuote(""), "''");
}

TEST(SlurmScriptTest, AcceptsSlurmsTimeFormats) {
  for (const char* time : {"30", "30:15", "2:00:00", "1-12", "1-12:30", "1-12:30:59", "UNLIMITED",
                           "INFINITE", "10080"}) {
    EXPECT_NO_THROW(CheckSlurmTime(time)) << time;
  }
}

TEST(SlurmScriptTest, RefusesOtherTimes) {
  for (const char* time :
       {"", "1h", "2:60:00", "1:2:3:4", "1-24", "1-2:61", "-5", "1.5", "2 h", "unlimited", ":30"}) {
    EXPECT_EQ(ThrowMessage<base::InputError>([&] { CheckSlurmTime(time); }),
              "--time: expected a Slurm time limit: minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM, "
              "D-HH:MM:SS or UNLIMITED (e.g. 90, 2:00:00, 1-12), got '" +
                  std::string(time) + "'")
        << time;
  }
}

TEST(SlurmScriptTest, RefusesWhatTheScriptsCannotHold) {
  const auto message = [](void (*change)(SlurmJobOptions&)) {
    SlurmJobOptions options = Options();
    change(options);
    return ThrowMessage<base::InputError>([&] { CheckSlurmJobOptions(options); });
  };
  EXPECT_NO_THROW(CheckSlurmJobOptions(Options()));
  EXPECT_EQ(message([](SlurmJobOptions& o) { o.shards = 0; }),
            "--shards: expected an integer >= 1, got 0");
  EXPECT_EQ(message([](SlurmJobOptions& o) { o.parallel = -1; }),
            "--parallel: expected an integer >= 1, got -1");
  EXPECT_EQ(message([](SlurmJobOptions& o) { o.cpus_per_task = -2; }),
            "--cpus-per-task: expected an integer >= 1, got -2");
  EXPECT_THAT(message([](SlurmJobOptions& o) { o.out_dir = "/shared/100%"; }),
              HasSubstr("--out: expected a folder whose path has no newline, '\"', '\\' or '%'"));
  EXPECT_THAT(message([](SlurmJobOptions& o) { o.out_dir = "/shared/a\"b"; }),
              HasSubstr("got '/shared/a\"b'"));
  EXPECT_EQ(message([](SlurmJobOptions& o) { o.partition = "cpu gpu"; }),
            "--partition: expected a partition name without spaces, got 'cpu gpu'");
  EXPECT_THAT(message([](SlurmJobOptions& o) { o.time = "1h"; }), HasSubstr("--time: expected"));
  for (const char* arg : {"mem=4G", "-", "--", "--mem=4G\n#SBATCH --x", "--comment=a \"b\""}) {
    SlurmJobOptions options = Options();
    options.sbatch_args = {"--mem=1G", arg};
    EXPECT_THAT(ThrowMessage<base::InputError>([&] { CheckSlurmJobOptions(options); }),
                HasSubstr("--sbatch-arg: expected one sbatch option on one line, in its long "
                          "form with '=' when it has a value (e.g. --sbatch-arg=--mem=4G "
                          "--sbatch-arg=--account=proj); with spaces, no '\"' or '\\', got '" +
                          std::string(arg) + "'"))
        << arg;
  }
}

TEST(SlurmScriptTest, FoldersAreUnderTheResultsFolder) {
  EXPECT_EQ(SlurmFolder(Options()), "/shared/results/table3/slurm");
  EXPECT_EQ(SlurmLogFolder(Options()), "/shared/results/table3/slurm/logs");
}

}  // namespace
}  // namespace ltldmp::experiments::runner
