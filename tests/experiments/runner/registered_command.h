#pragma once
// Runs one subcommand as the `ltldmp` command line would: registered on an app the way
// experiments/cli.cc registers it, parsed, and run the way RunCommandLine runs it, with what it
// prints captured. For the runner's own commands, whose tests cannot link experiments/cli.cc.

#include <CLI/CLI.hpp>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "experiments/command.h"

namespace ltldmp::experiments::runner::test {

struct CommandResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

// `name` and `args` as typed after `ltldmp`; `add_command` registers the subcommand `name`.
inline CommandResult RunRegisteredCommand(
    const std::string& name, std::vector<std::string> args,
    const std::function<void(CLI::App&, CommandRunner*)>& add_command) {
  args.insert(args.begin(), name);
  CommandRunner runner;
  CLI::App app("ltldmp", "ltldmp");
  app.require_subcommand(0, 1);
  add_command(app, &runner);
  std::ostringstream out, err;
  CommandResult result;
  try {
    std::vector<std::string> reversed(args.rbegin(), args.rend());
    app.parse(reversed);
  } catch (const CLI::CallForHelp& e) {
    result.exit_code = app.exit(e, out, err);
    result.out = out.str();
    return result;
  } catch (const CLI::ParseError& e) {
    result.exit_code = kExitUsageError;
    result.err = std::string("error: ") + e.what();
    return result;
  }
  if (!runner) throw std::logic_error("the " + name + " subcommand did not set the runner");
  result.exit_code = runner(out, err);
  result.out = out.str();
  result.err = err.str();
  return result;
}

}  // namespace ltldmp::experiments::runner::test
