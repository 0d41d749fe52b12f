#pragma once
// The `ltldmp run` subcommand: runs an experiment file (a sweep over settings and seeds) into
// a results folder, resumable and shardable:
//   ltldmp run FILE.yaml [--out DIR] [--jobs N] [--shard K/N] [--retry-failed]
//   ltldmp run FILE.yaml --merge-only [--out DIR]
//   ltldmp run FILE.yaml --list [--out DIR] [--shard K/N]
// The experiment kinds it can run are handed in, so this file knows none of them.

#include <ostream>
#include <string>
#include <vector>

#include "experiments/command.h"
#include "experiments/runner/experiment_kind.h"
#include "experiments/runner/progress.h"

namespace CLI {
class App;
}  // namespace CLI

namespace ltldmp::experiments::runner {

struct RunArgs {
  std::string experiment_file;  // the YAML file
  std::string out_dir;          // results folder; empty: results/<name of the experiment>
  int jobs = 1;                 // runs in parallel, >= 1
  std::string shard;            // "K/N"; empty: all runs
  bool retry_failed = false;    // recompute runs recorded as failed
  bool merge_only = false;      // only merge the folder's results into results.csv, table.md
  bool list = false;            // print the runs and whether each is done; run nothing
};

struct Shard {
  int index = 1;  // K, 1-based
  int count = 1;  // N
};

// Parses "K/N" with 1 <= K <= N (e.g. "3/10"). Throws std::invalid_argument with a message
// "--shard: expected K/N with 1 <= K <= N, got '...'".
Shard ParseShard(const std::string& text);

// Runs the command. Returns kExitSuccess when the sweep (or merge, or list) completed, whether
// or not some runs failed (failures are results: they are in results.csv and table.md);
// kExitUsageError for invalid arguments; kExitInputError for a bad experiment file or results
// folder. Writes the table to `out`, progress and "error: <message>" to `err`; never throws for
// bad input. `progress` says whether `err` is a terminal (the CLI passes isatty).
int RunExperiment(const RunArgs& args, const std::vector<ExperimentKind>& kinds, std::ostream& out,
                  std::ostream& err, const ProgressReporter::Options& progress);

// Help text listing every kind with its settings (type, default, choices, help).
std::string DescribeKinds(const std::vector<ExperimentKind>& kinds);

// Registers `run` on `app`. When the command line selects it, `*runner` is set to run it with
// the parsed arguments and the kinds in `*kinds`. `runner` and `kinds` must outlive `app`'s
// parsing and the runner's call.
void AddRunCommand(CLI::App& app, CommandRunner* runner, const std::vector<ExperimentKind>* kinds);

}  // namespace ltldmp::experiments::runner
