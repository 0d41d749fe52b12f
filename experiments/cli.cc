#include "experiments/cli.h"

#include <exception>

#include <CLI/CLI.hpp>

#include "experiments/check_command.h"

namespace ltldmp::experiments {

std::unique_ptr<CLI::App> MakeApp(CommandRunner* runner) {
  auto app = std::make_unique<CLI::App>(
      "ltldmp: learning robot motions (dynamic movement primitives) from demonstrations under "
      "temporal-logic constraints.",
      "ltldmp");
  app->require_subcommand(1);
  app->footer("Run 'ltldmp SUBCOMMAND --help' for the options of a subcommand.");
  // One registration call per subcommand.
  AddCheckCommand(*app, runner);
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
    } catch (const CLI::ParseError& e) {
      err << "error: " << e.what() << "\nRun 'ltldmp --help' for the usage.\n";
      return kExitUsageError;
    }
    if (!runner) {  // require_subcommand(1) makes this unreachable; be safe anyway
      err << "error: expected a subcommand, got none\n";
      return kExitUsageError;
    }
    return runner(out, err);
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n";
    return kExitInputError;
  } catch (...) {
    err << "error: unknown exception\n";
    return kExitInputError;
  }
}

}  // namespace ltldmp::experiments
