#pragma once
// What the subcommands of the `ltldmp` command line share: exit codes and the way a
// subcommand hands its work to the top level. A subcommand registers itself on the CLI::App
// with one call (AddCheckCommand, ...); when the command line selects it, its parse callback
// stores a CommandRunner, which the top level runs after parsing succeeded. Keeping the work out
// of CLI11's callbacks separates "the command line is wrong" (exit 2) from "the input is
// wrong" (exit 1), and the streams are parameters so tests can capture the output.

#include <exception>
#include <functional>
#include <ostream>
#include <string_view>

#include "base/input_error.h"

namespace ltldmp::experiments {

inline constexpr int kExitSuccess = 0;
// A file, formula or value does not fit the data (unreadable CSV, unknown signal, --at past T).
inline constexpr int kExitInputError = 1;
// The command line itself is wrong (unknown option, bad option value, missing option).
inline constexpr int kExitUsageError = 2;
// `ltldmp run`: everything was recorded, but some runs failed (or, for --merge-only, some runs
// of the grid failed or have no result yet). Schedulers see it as a failed job, so a merge that
// waits for the shards with afterok does not build an incomplete table.
inline constexpr int kExitRunsFailed = 3;

// The command line's one translation of an error (base/README.md, "Errors"): prints
// "error: <message>" to `err` and returns `code`. Every subcommand reports through it.
inline int ReportError(std::ostream& err, std::string_view message, int code) {
  err << "error: " << message << "\n";
  return code;
}
// The same for an exception: `input_code` (kExitInputError, or kExitUsageError where the
// command was checking its options) for base::InputError and its kinds, whose message names
// what to fix; kExitInputError for the rest (a file that cannot be written, a scene MuJoCo
// cannot build, no memory), which no option changes.
inline int ReportError(std::ostream& err, const std::exception& error,
                       int input_code = kExitInputError) {
  const bool input = dynamic_cast<const base::InputError*>(&error) != nullptr;
  return ReportError(err, error.what(), input ? input_code : kExitInputError);
}

// Does a subcommand's work; returns its exit code. Writes results to `out` and messages of the
// form "error: <message>" to `err`.
using CommandRunner = std::function<int(std::ostream& out, std::ostream& err)>;

}  // namespace ltldmp::experiments
