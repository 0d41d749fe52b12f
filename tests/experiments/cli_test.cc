#include "experiments/cli.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <string>

#include "base/build_info.h"
#include "tests/experiments/run_cli.h"

namespace ltldmp::experiments {
namespace {

using test::CliResult;
using test::RunCli;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

TEST(RunCommandLine, HelpListsTheSubcommands) {
  for (const char* flag : {"--help", "-h"}) {
    const CliResult result = RunCli({flag});
    EXPECT_EQ(result.exit_code, kExitSuccess) << flag;
    EXPECT_EQ(result.err, "");
    EXPECT_THAT(result.out, AllOf(HasSubstr("ltldmp"), HasSubstr("check"),
                                  HasSubstr("Evaluate a temporal-logic formula"),
                                  HasSubstr("slurm"), HasSubstr("on a Slurm cluster"),
                                  HasSubstr("Run 'ltldmp SUBCOMMAND --help'")));
  }
}

TEST(RunCommandLine, VersionNamesTheCommitTheBuildAndTheCpu) {
  const CliResult result = RunCli({"--version"});
  EXPECT_EQ(result.exit_code, kExitSuccess);
  EXPECT_EQ(result.err, "");
  const base::BuildInfo& build = base::ThisBuild();
  EXPECT_EQ(result.out, "ltldmp " + build.version + "\ncommit " + build.commit + "\nbuild " +
                            build.flags + "\ncpu " + base::CpuModel() + "\n");
  EXPECT_THAT(build.version, ::testing::MatchesRegex("[0-9]+\\.[0-9]+\\.[0-9]+"));
}

TEST(RunCommandLine, NoSubcommandIsAUsageError) {
  const CliResult result = RunCli({});
  EXPECT_EQ(result.exit_code, kExitUsageError);
  EXPECT_EQ(result.out, "");
  EXPECT_EQ(result.err,
            "error: expected a subcommand (check, sim, demo, record, run, slurm, figures), got "
            "none\nRun 'ltldmp --help' for the usage.\n");
}

TEST(RunCommandLine, UnknownSubcommandIsAUsageError) {
  const CliResult result = RunCli({"frobnicate"});
  EXPECT_EQ(result.exit_code, kExitUsageError);
  EXPECT_THAT(result.err, AllOf(StartsWith("error: "), HasSubstr("frobnicate")));
}

TEST(RunCommandLine, UnknownTopLevelOptionIsAUsageError) {
  const CliResult result = RunCli({"--bogus"});
  EXPECT_EQ(result.exit_code, kExitUsageError);
  EXPECT_THAT(result.err, AllOf(StartsWith("error: "), HasSubstr("--bogus"),
                                HasSubstr("Run 'ltldmp --help' for the usage.")));
}

TEST(RunCommandLine, MisspeltOptionIsNamedEvenWhenARequiredOneIsMissing) {
  const CliResult result = RunCli({"check", "--formul", "true", "--trace", "t.csv"});
  EXPECT_EQ(result.exit_code, kExitUsageError);
  EXPECT_EQ(result.err,
            "error: The following arguments were not expected: --formul true (and --formula is "
            "required)\nRun 'ltldmp --help' for the usage.\n");
}

TEST(MakeApp, RegistersCheckAndRunsNothingUntilParsed) {
  CommandRunner runner;
  const auto app = MakeApp(&runner);
  EXPECT_NE(app->get_subcommand("check"), nullptr);
  EXPECT_FALSE(runner);
}

}  // namespace
}  // namespace ltldmp::experiments
