// The `ltldmp` executable: everything is in RunCommandLine (cli.h) so tests can run it
// in-process; this file only adapts argv and keeps any exception from escaping.
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "experiments/cli.h"

int main(int argc, char** argv) {
  try {
    const std::vector<std::string> args(argc > 0 ? argv + 1 : argv, argv + argc);
    return ltldmp::experiments::RunCommandLine(args, std::cout, std::cerr);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
  } catch (...) {
    std::cerr << "error: unknown exception\n";
  }
  return ltldmp::experiments::kExitInputError;
}
