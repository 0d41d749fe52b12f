#pragma once
// Runs the `ltldmp` command line in-process and captures what it prints, so tests check exit
// codes and messages exactly as a user would see them.

#include <sstream>
#include <string>
#include <vector>

#include "experiments/cli.h"

namespace ltldmp::experiments::test {

struct CliResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

// `args` without the program name, e.g. {"check", "--formula", "true", "--trace", "t.csv"}.
inline CliResult RunCli(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  CliResult result;
  result.exit_code = RunCommandLine(args, out, err);
  result.out = out.str();
  result.err = err.str();
  return result;
}

}  // namespace ltldmp::experiments::test
