#include "experiments/runner/slurm_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "experiments/runner/run_command.h"
#include "experiments/runner/slurm_script.h"
#include "tests/experiments/runner/fake_kind.h"
#include "tests/experiments/runner/registered_command.h"

namespace ltldmp::experiments::runner {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Not;

using Result = test::CommandResult;

constexpr char kSweep[] = R"(name: slurm_sweep
kind: fake
grid:
  task: [avoid, slow]
  seed: {from: 1, count: 3}
)";

class SlurmCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    yaml_ = scratch_.Write("exp.yaml", kSweep).string();
    out_dir_ = scratch_.File("results");
    fs::create_directories(scratch_.path() / "bin");
  }

  // A fake sbatch in bin/: records each call's arguments (one per line) in calls/<n>, prints
  // `printed_id(n)` and exits 0, or fails on call `fail_call` with a message on stderr.
  void FakeSbatch(int fail_call = 0, const std::string& suffix = "") {
    const std::string calls = scratch_.File("calls");
    fs::create_directories(calls);
    const std::string script =
        "#!/bin/sh\n"
        "n=$(ls '" +
        calls +
        "' | wc -l); n=$((n + 1))\n"
        "printf '%s\\n' \"$@\" > '" +
        calls +
        "'/$n\n"
        "if [ $n -eq " +
        std::to_string(fail_call) +
        " ]; then\n"
        "  echo 'sbatch: error: Batch job submission failed: Invalid partition name specified' "
        ">&2\n"
        "  exit 1\n"
        "fi\n"
        "echo \"$((4100 + n))" +
        suffix + "\"\n";
    const fs::path file = scratch_.Write("bin/sbatch", script);
    chmod(file.c_str(), 0755);
  }

  // The arguments of the n-th sbatch call (from 1); empty when there was none.
  std::vector<std::string> Call(int n) const {
    std::vector<std::string> args;
    std::istringstream lines(test::ReadFile(scratch_.path() / "calls" / std::to_string(n)));
    for (std::string line; std::getline(lines, line);) args.push_back(line);
    return args;
  }

  SlurmArgs Args(int shards = 3) const {
    SlurmArgs args;
    args.experiment_file = yaml_;
    args.out_dir = out_dir_;
    args.shards = shards;
    args.binary = "/opt/bin/ltldmp";
    args.path = scratch_.File("nothing") + ":" + scratch_.File("bin");
    return args;
  }

  Result Submit(const SlurmArgs& args) {
    std::ostringstream out, err;
    Result result;
    result.exit_code = SubmitSlurmSweep(args, kinds_, out, err);
    result.out = out.str();
    result.err = err.str();
    return result;
  }

  // The registered command line, parsed and run the way RunCommandLine does it.
  Result Cli(std::vector<std::string> args) {
    return test::RunRegisteredCommand(
        "slurm", std::move(args),
        [this](CLI::App& app, CommandRunner* runner) { AddSlurmCommand(app, runner, &kinds_); });
  }

  std::string ArrayScriptPath() const { return out_dir_ + "/slurm/array.sbatch"; }
  std::string MergeScriptPath() const { return out_dir_ + "/slurm/merge.sbatch"; }

  ::ltldmp::test::ScratchDir scratch_;
  std::shared_ptr<test::FakeProbe> probe_ = std::make_shared<test::FakeProbe>();
  const std::vector<ExperimentKind> kinds_ = {test::FakeKind(probe_)};
  std::string yaml_;
  std::string out_dir_;
};

TEST_F(SlurmCommandTest, SubmitsTheArrayThenTheMergeAfterIt) {
  FakeSbatch();
  SlurmArgs args = Args(3);
  args.parallel = 2;
  const Result result = Submit(args);
  ASSERT_EQ(result.exit_code, kExitSuccess) << result.err;
  EXPECT_EQ(result.err, "");
  EXPECT_THAT(Call(1), ElementsAre("--parsable", ArrayScriptPath()));
  EXPECT_THAT(Call(2), ElementsAre("--parsable", "--dependency=afterok:4101",
                                   "--kill-on-invalid-dep=yes", MergeScriptPath()));
  EXPECT_TRUE(Call(3).empty());
  EXPECT_THAT(result.out, AllOf(HasSubstr("\narray job 4101: shards 1-3, logs " + out_dir_ +
                                          "/slurm/logs/array-4101_<shard>.out\n"),
                                HasSubstr("\nmerge job 4102: runs when every shard succeeded"),
                                HasSubstr("\nwatch:    squeue -j 4101,4102\n"),
                                HasSubstr("sacct -X -j 4101,4102"), HasSubstr("--list"),
                                HasSubstr("\nresume:   /opt/bin/ltldmp slurm " + yaml_ + " --out " +
                                          out_dir_ + " --shards 3 --parallel 2\n")));
  EXPECT_THAT(result.out, HasSubstr("3 shards of the 6 runs of slurm_sweep, at most 2 at a time"));
  EXPECT_THAT(result.out, Not(HasSubstr("resuming")));

  // The scripts on disk are exactly the ones slurm_script.h makes, with absolute paths.
  SlurmJobOptions options;
  options.binary = "/opt/bin/ltldmp";
  options.experiment_file = yaml_;
  options.out_dir = out_dir_;
  options.name = "slurm_sweep";
  options.shards = 3;
  options.parallel = 2;
  EXPECT_EQ(test::ReadFile(ArrayScriptPath()), ArrayScript(options));
  EXPECT_EQ(test::ReadFile(MergeScriptPath()), MergeScript(options));
  EXPECT_TRUE(fs::is_directory(out_dir_ + "/slurm/logs"));  // sbatch would not create it
  EXPECT_TRUE(probe_->Calls().empty());                     // nothing ran here
}

TEST_F(SlurmCommandTest, RelativePathsBecomeAbsoluteAndTheDefaultFolderIsResultsSlashName) {
  FakeSbatch();
  struct InFolder {  // restores the working directory even when an assertion throws
    fs::path previous = fs::current_path();
    explicit InFolder(const fs::path& folder) { fs::current_path(folder); }
    ~InFolder() { fs::current_path(previous); }
  };
  SlurmArgs args = Args(2);
  args.experiment_file = "./exp.yaml";
  args.out_dir = "";
  Result result;
  {
    const InFolder in_scratch(scratch_.path());
    result = Submit(args);
  }
  ASSERT_EQ(result.exit_code, kExitSuccess) << result.err;
  const std::string folder = scratch_.File("results/slurm_sweep");
  EXPECT_THAT(Call(1), ElementsAre("--parsable", folder + "/slurm/array.sbatch"));
  const std::string script = test::ReadFile(folder + "/slurm/array.sbatch");
  EXPECT_THAT(script, HasSubstr(" run " + yaml_ + " --out " + folder + " --shard auto\n"));
  EXPECT_THAT(script, HasSubstr("#SBATCH --output=" + folder + "/slurm/logs/array-%A_%a.out\n"));
}

TEST_F(SlurmCommandTest, EveryOptionReachesTheScriptsAndTheResumeCommand) {
  // Through the command line (--dry-run: the CLI looks for sbatch on the real PATH) ...
  const Result cli =
      Cli({yaml_, "--out", out_dir_, "--shards", "6", "--parallel", "2", "--partition", "cpu",
           "--time", "1-00:00", "--cpus-per-task", "4", "--sbatch-arg=--mem=2G", "--sbatch-arg",
           "--comment=a b", "--retry-failed", "--dry-run"});
  ASSERT_EQ(cli.exit_code, kExitSuccess) << cli.err;
  const std::string cli_array = test::ReadFile(ArrayScriptPath());
  // ... and submitted with the same arguments given directly.
  FakeSbatch();
  SlurmArgs args = Args(6);
  args.parallel = 2;
  args.partition = "cpu";
  args.time = "1-00:00";
  args.cpus_per_task = 4;
  args.sbatch_args = {"--mem=2G", "--comment=a b"};
  args.retry_failed = true;
  const Result direct = Submit(args);
  ASSERT_EQ(direct.exit_code, kExitSuccess) << direct.err;
  // The same script but for the binary (the CLI names the test program itself).
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  std::string expected = test::ReadFile(ArrayScriptPath());
  expected.replace(expected.find("/opt/bin/ltldmp"), std::string("/opt/bin/ltldmp").size(),
                   ShellQuote(self));
  EXPECT_EQ(cli_array, expected);
  const std::string array = test::ReadFile(ArrayScriptPath());
  EXPECT_THAT(array,
              AllOf(HasSubstr("#SBATCH --array=1-6%2\n"), HasSubstr("#SBATCH --cpus-per-task=4\n"),
                    HasSubstr("#SBATCH --partition=cpu\n"), HasSubstr("#SBATCH --time=1-00:00\n"),
                    HasSubstr("#SBATCH --mem=2G\n"), HasSubstr("#SBATCH \"--comment=a b\"\n"),
                    HasSubstr("--shard auto --retry-failed\n")));
  const std::string merge = test::ReadFile(MergeScriptPath());
  EXPECT_THAT(merge, AllOf(HasSubstr("#SBATCH --partition=cpu\n"), HasSubstr("#SBATCH --mem=2G\n"),
                           Not(HasSubstr("cpus-per-task")), HasSubstr("--merge-only\n")));
  EXPECT_THAT(direct.out,
              HasSubstr("resume:   /opt/bin/ltldmp slurm " + yaml_ + " --out " + out_dir_ +
                        " --shards 6 --parallel 2 --partition cpu --time 1-00:00 "
                        "--cpus-per-task 4 --sbatch-arg=--mem=2G '--sbatch-arg=--comment=a b' "
                        "--retry-failed\n"));
}

TEST_F(SlurmCommandTest, TheCommandLineRunsThisProgram) {
  // The tasks must run the very binary that wrote the scripts: here the test program.
  const Result result = Cli({yaml_, "--out", out_dir_, "--shards", "2", "--dry-run"});
  ASSERT_EQ(result.exit_code, kExitSuccess) << result.err;
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  EXPECT_THAT(test::ReadFile(ArrayScriptPath()), HasSubstr("\nexec " + ShellQuote(self) + " run "));
}

TEST_F(SlurmCommandTest, ClusterNameAfterTheIdIsDropped) {
  FakeSbatch(0, ";cluster_a");
  const Result result = Submit(Args());
  ASSERT_EQ(result.exit_code, kExitSuccess) << result.err;
  EXPECT_THAT(Call(2), ElementsAre("--parsable", "--dependency=afterok:4101",
                                   "--kill-on-invalid-dep=yes", MergeScriptPath()));
}

TEST_F(SlurmCommandTest, DryRunWritesTheScriptsAndSubmitsNothing) {
  FakeSbatch();
  SlurmArgs args = Args();
  args.dry_run = true;
  args.path = scratch_.File("nothing");  // no sbatch needed
  const Result result = Submit(args);
  ASSERT_EQ(result.exit_code, kExitSuccess) << result.err;
  EXPECT_TRUE(Call(1).empty());
  EXPECT_TRUE(fs::exists(ArrayScriptPath()));
  EXPECT_TRUE(fs::exists(MergeScriptPath()));
  EXPECT_THAT(result.out, HasSubstr("dry run, nothing submitted; to submit:\n"
                                    "  sbatch --parsable " +
                                    ArrayScriptPath() +
                                    "\n  sbatch --parsable --dependency=afterok:<array job id> "
                                    "--kill-on-invalid-dep=yes " +
                                    MergeScriptPath() + "\n"));
}

TEST_F(SlurmCommandTest, SaysHowMuchIsDoneWhenResuming) {
  // Shard 1 of 2 ran before (3 of the 6 runs), one of its runs failed.
  const std::string yaml =
      scratch_.Write("exp.yaml", std::string(kSweep) + "settings: {fail_seed: 3}\n").string();
  RunArgs run;
  run.experiment_file = yaml;
  run.out_dir = out_dir_;
  run.shard = "1/2";
  std::ostringstream ignored;
  ASSERT_EQ(RunExperiment(run, kinds_, ignored, ignored, {}), kExitRunsFailed);
  FakeSbatch();
  const Result result = Submit(Args(3));
  ASSERT_EQ(result.exit_code, kExitSuccess) << result.err;
  EXPECT_THAT(result.out, HasSubstr("\nresuming: 3 of 6 runs have a record in " + out_dir_ +
                                    " (1 failed; --retry-failed reruns them); the tasks run only "
                                    "the other 3\n"));
  SlurmArgs retry = Args(3);
  retry.retry_failed = true;
  EXPECT_THAT(Submit(retry).out, HasSubstr("(1 failed, rerun because of --retry-failed); the "
                                           "tasks run only the other 4\n"));
}

TEST_F(SlurmCommandTest, SbatchMissingIsAClearErrorAndWritesNothing) {
  SlurmArgs args = Args();
  args.path = scratch_.File("nothing") + ":" + scratch_.File("bin");  // bin/ has no sbatch
  const Result result = Submit(args);
  EXPECT_EQ(result.exit_code, kExitInputError);
  EXPECT_EQ(result.err, "error: sbatch was not found on PATH (" + args.path +
                            "); run `ltldmp slurm` where Slurm's commands are installed (a login "
                            "node), or add --dry-run to only write the scripts\n");
  EXPECT_FALSE(fs::exists(out_dir_));
}

TEST_F(SlurmCommandTest, SbatchFailingShowsItsMessage) {
  FakeSbatch(1);
  const Result result = Submit(Args());
  EXPECT_EQ(result.exit_code, kExitInputError);
  EXPECT_EQ(result.err, "error: submitting the array: `sbatch --parsable " + ArrayScriptPath() +
                            "` failed with exit status 1:\nsbatch: error: Batch job submission "
                            "failed: Invalid partition name specified\n");
  EXPECT_TRUE(Call(2).empty());  // no merge without an array
  EXPECT_EQ(result.out.find("array job"), std::string::npos);
}

TEST_F(SlurmCommandTest, MergeFailingSaysTheArrayIsQueued) {
  FakeSbatch(2);
  const Result result = Submit(Args());
  EXPECT_EQ(result.exit_code, kExitInputError);
  EXPECT_THAT(result.err,
              AllOf(HasSubstr("error: the array is submitted as job 4101 but submitting the merge "
                              "failed: `sbatch --parsable --dependency=afterok:4101 "
                              "--kill-on-invalid-dep=yes " +
                              MergeScriptPath() + "` failed with exit status 1:\nsbatch: error:"),
                    HasSubstr("(`scancel 4101`)")));
}

TEST_F(SlurmCommandTest, SbatchPrintingNoJobIdIsAnError) {
  const fs::path file = scratch_.Write("bin/sbatch", "#!/bin/sh\necho 'Submitted batch job 17'\n");
  chmod(file.c_str(), 0755);
  const Result result = Submit(Args());
  EXPECT_EQ(result.exit_code, kExitInputError);
  EXPECT_THAT(result.err, HasSubstr("printed 'Submitted batch job 17\n', expected a job id "
                                    "(sbatch --parsable prints ID or ID;CLUSTER)"));
}

TEST_F(SlurmCommandTest, ShardsMustBeBetweenOneAndTheRuns) {
  FakeSbatch();
  const Result many = Submit(Args(7));
  EXPECT_EQ(many.exit_code, kExitUsageError);
  EXPECT_EQ(many.err,
            "error: --shards: expected 1 to 6, the runs of slurm_sweep (a shard without runs "
            "would do nothing), got 7\n");
  EXPECT_EQ(Submit(Args(6)).exit_code, kExitSuccess);
  const Result none = Cli({yaml_, "--shards", "0", "--dry-run"});
  EXPECT_EQ(none.exit_code, kExitUsageError);
  EXPECT_THAT(none.err, HasSubstr("expected an integer >= 1, got '0'"));
  const Result missing = Cli({yaml_, "--dry-run"});
  EXPECT_EQ(missing.exit_code, kExitUsageError);
  EXPECT_THAT(missing.err, HasSubstr("--shards is required"));
}

TEST_F(SlurmCommandTest, BadOptionsAreUsageErrors) {
  FakeSbatch();
  const auto err = [&](std::vector<std::string> extra) {
    // --dry-run: should an invalid value pass, the real sbatch on PATH must not be called.
    std::vector<std::string> args = {yaml_, "--out", out_dir_, "--shards", "2", "--dry-run"};
    args.insert(args.end(), extra.begin(), extra.end());
    const Result result = Cli(args);
    EXPECT_EQ(result.exit_code, kExitUsageError) << result.err;
    return result.err;
  };
  EXPECT_THAT(err({"--parallel", "0"}), HasSubstr("--parallel: expected an integer >= 1, got '0'"));
  EXPECT_THAT(err({"--cpus-per-task", "two"}), HasSubstr("expected an integer >= 1, got 'two'"));
  EXPECT_THAT(err({"--time", "2h"}), HasSubstr("error: --time: expected a Slurm time limit"));
  EXPECT_THAT(err({"--partition", "a b"}),
              HasSubstr("error: --partition: expected a partition name without spaces"));
  EXPECT_THAT(err({"--sbatch-arg", "mem=4G"}),
              HasSubstr("error: --sbatch-arg: expected one sbatch option on one line"));
  EXPECT_THAT(err({"--bogus"}), HasSubstr("--bogus"));
  EXPECT_FALSE(fs::exists(out_dir_));
  const Result percent = Cli({yaml_, "--out", scratch_.File("100%"), "--shards", "2", "--dry-run"});
  EXPECT_EQ(percent.exit_code, kExitUsageError);
  EXPECT_THAT(percent.err, HasSubstr("error: --out: expected a folder whose path has no newline"));
}

TEST_F(SlurmCommandTest, BadExperimentFileIsAnInputError) {
  FakeSbatch();
  SlurmArgs args = Args();
  args.experiment_file = scratch_.Write("bad.yaml", "name: x\nkind: fake\nsetings: {}\n").string();
  const Result result = Submit(args);
  EXPECT_EQ(result.exit_code, kExitInputError);
  EXPECT_THAT(result.err, HasSubstr("bad.yaml:3:1: "));
  EXPECT_TRUE(Call(1).empty());
}

TEST_F(SlurmCommandTest, AFolderOfAnotherExperimentIsRefusedBeforeSubmitting) {
  RunArgs run;
  run.experiment_file = yaml_;
  run.out_dir = out_dir_;
  std::ostringstream ignored;
  ASSERT_EQ(RunExperiment(run, kinds_, ignored, ignored, {}), kExitSuccess);
  FakeSbatch();
  SlurmArgs args = Args();
  args.experiment_file =
      scratch_.Write("other.yaml", std::string(kSweep) + "settings: {epochs: 9}\n").string();
  const Result result = Submit(args);
  EXPECT_EQ(result.exit_code, kExitInputError);
  EXPECT_THAT(result.err, HasSubstr("error: "));
  EXPECT_THAT(result.err, HasSubstr("epochs"));
  EXPECT_TRUE(Call(1).empty());
}

TEST_F(SlurmCommandTest, HelpNamesTheOptionsAndTheContract) {
  const Result result = Cli({"--help"});
  EXPECT_EQ(result.exit_code, kExitSuccess);
  EXPECT_THAT(result.out,
              AllOf(HasSubstr("FILE.yaml REQUIRED"), HasSubstr("--shards N REQUIRED"),
                    HasSubstr("--parallel M"), HasSubstr("--partition P"), HasSubstr("--time T"),
                    HasSubstr("--cpus-per-task C"), HasSubstr("--sbatch-arg ARG"),
                    HasSubstr("--dry-run"), HasSubstr("--retry-failed"),
                    HasSubstr("--dependency=afterok:<array> --kill-on-invalid-dep=yes"),
                    HasSubstr("--shard auto"), HasSubstr("Resume:"), HasSubstr("Exit status: 0")));
}

}  // namespace
}  // namespace ltldmp::experiments::runner
