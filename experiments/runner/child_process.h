#pragma once
// Running another program and capturing what it prints, for commands that drive external tools
// (`ltldmp slurm` calls sbatch). No shell is involved: arguments are passed as they are, so no
// text needs quoting.

#include <optional>
#include <string>
#include <vector>

namespace ltldmp::experiments::runner {

struct ProgramResult {
  int exit_code = -1;  // the program's exit status; 128 + N when signal N ended it
  std::string out;     // all it wrote to stdout
  std::string err;     // all it wrote to stderr
};

// The first executable regular file named `name` in the folders of `path_list` (the syntax of
// PATH: folders separated by ':', an empty entry meaning the working directory), or nothing.
std::optional<std::string> FindProgram(const std::string& name, const std::string& path_list);

// Runs `program` (a path) with `args` (without the program name), stdin from /dev/null, and
// waits for it. Throws std::system_error naming the program when it cannot be started.
ProgramResult RunProgram(const std::string& program, const std::vector<std::string>& args);

}  // namespace ltldmp::experiments::runner
