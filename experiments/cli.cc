#include "experiments/cli.h"

#include <CLI/CLI.hpp>
#include <exception>

#include "base/build_info.h"
#include "experiments/check_command.h"
#include "experiments/figures/figures_command.h"
#include "experiments/record_command.h"
#include "experiments/robot/robot_kind.h"
#include "experiments/runner/demo_kind.h"
#include "experiments/runner/run_command.h"
#include "experiments/runner/slurm_command.h"
#include "experiments/sim_command.h"
#include "experiments/two_d/two_d_kind.h"

namespace ltldmp::experiments {
namespace {

// CLI11 checks required options before unknown ones, so `check --formul x` would only say
// "--formula is required"; name the misspelt argument too, since that is the real mistake.
std::string UsageMessage(const CLI::App& app, const CLI::ParseError& error) {
  std::string message = error.what();
  if (dynamic_cast<const CLI::RequiredError*>(&error) == nullptr) return message;
  const std::vector<std::string> unknown = app.remaining(true);
  if (unknown.empty()) return message;
  std::string list;
  for (const std::string& argument : unknown) list += " " + argument;
  return std::string(unknown.size() > 1 ? "The following arguments were not expected:"
                                        : "The following argument was not expected:") +
         list + " (and " + message + ")";
}

// `ltldmp --version`: what a run record's provenance columns say, for this binary.
std::string VersionText() {
  const base::BuildInfo& build = base::ThisBuild();
  return "ltldmp " + build.version + "\ncommit " + build.commit + "\nbuild " + build.flags +
         "\ncpu " + base::CpuModel();
}

}  // namespace

const std::vector<runner::ExperimentKind>& ExperimentKinds() {
  static const std::vector<runner::ExperimentKind> kinds = {TwoDKind(), robot::RobotKind(),
                                                            runner::DemoKind()};
  return kinds;
}

std::unique_ptr<CLI::App> MakeApp(CommandRunner* runner) {
  auto app = std::make_unique<CLI::App>(
      "ltldmp: learning robot motions (dynamic movement primitives) from demonstrations under "
      "temporal-logic constraints.",
      "ltldmp");
  // At most one subcommand, but none required here: with require_subcommand(1) CLI11 answers a
  // misspelt subcommand with "A subcommand is required"; this way the stray word is named, and
  // RunCommandLine reports a missing subcommand itself.
  app->require_subcommand(0, 1);
  app->footer("Run 'ltldmp SUBCOMMAND --help' for the options of a subcommand.");
  app->set_version_flag("--version", VersionText(),
                        "Print the version, the source commit, the build flags and the CPU model");
  // One registration call per subcommand.
  AddCheckCommand(*app, runner);
  AddSimCommands(*app, runner);
  AddRecordCommand(*app, runner);
  runner::AddRunCommand(*app, runner, &ExperimentKinds());
  runner::AddSlurmCommand(*app, runner, &ExperimentKinds());
  figures::AddFiguresCommand(*app, runner, &ExperimentKinds());
  return app;
}

int RunCommandLine(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  try {
    CommandRunner runner;
    const std::unique_ptr<CLI::App> app = MakeApp(&runner);
    try {
      std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 wants it reversed
      app->parse(reversed);
    } catch (const CLI::CallForHelp& e) {
      return app->exit(e, out, err);
    } catch (const CLI::CallForAllHelp& e) {
      return app->exit(e, out, err);
    } catch (const CLI::CallForVersion& e) {
      return app->exit(e, out, err);
    } catch (const CLI::ParseError& e) {
      err << "error: " << UsageMessage(*app, e) << "\nRun 'ltldmp --help' for the usage.\n";
      return kExitUsageError;
    }
    if (!runner) {
      err << "error: expected a subcommand (";
      const char* separator = "";
      for (const CLI::App* command : app->get_subcommands({})) {
        err << separator << command->get_name();
        separator = ", ";
      }
      err << "), got none\nRun 'ltldmp --help' for the usage.\n";
      return kExitUsageError;
    }
    return runner(out, err);
  } catch (const std::exception& e) {
    return ReportError(err, e);
  } catch (...) {
    err << "error: unknown exception\n";
    return kExitInputError;
  }
}

}  // namespace ltldmp::experiments
