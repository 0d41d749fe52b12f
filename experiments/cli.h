#pragma once
// The `ltldmp` command line: builds the CLI11 application with every subcommand, parses,
// runs the selected subcommand and turns every failure into "error: <message>" and an exit
// code (command.h). main() only forwards argv here, so tests drive the real command line
// in-process.

#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "experiments/command.h"
#include "experiments/runner/experiment_kind.h"

namespace CLI {
class App;
}  // namespace CLI

namespace ltldmp::experiments {

// Every experiment kind `ltldmp run` knows, in the order --help lists them (also what the
// Python package's ltldmp.run runs).
const std::vector<runner::ExperimentKind>& ExperimentKinds();

// The application with all subcommands registered. When parsing selects a subcommand, it
// stores its work in `*runner` (which must outlive the app's parsing).
std::unique_ptr<CLI::App> MakeApp(CommandRunner* runner);

// Runs the command line `args` (without the program name). `--help` goes to `out` with exit 0;
// usage errors go to `err` and return kExitUsageError; otherwise returns the subcommand's exit
// code. Never throws.
int RunCommandLine(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace ltldmp::experiments
