#pragma once
// The `ltldmp run` subcommand: runs an experiment file (a sweep over settings and seeds) into
// a results folder, resumable and shardable:
//   ltldmp run FILE.yaml [--out DIR] [--jobs N] [--shard K/N|auto] [--retry-failed]
//   ltldmp run FILE.yaml --merge-only [--out DIR]
//   ltldmp run FILE.yaml --list [--out DIR] [--shard K/N]
// The experiment kinds it can run are handed in, so this file knows none of them.

#include <atomic>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "base/input_error.h"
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
  std::string shard;            // "K/N" or "auto" (from Slurm's array variables); empty: all runs
  bool retry_failed = false;    // recompute runs recorded as failed
  bool merge_only = false;      // only merge the folder's results into results.csv, table.md
  bool list = false;            // print the runs and whether each is done; run nothing
  // SweepOptions::stop: when it turns true, no further run starts (ltldmp.run's Ctrl-C).
  const std::atomic<bool>* stop = nullptr;
};

struct Shard {
  int index = 1;  // K, 1-based
  int count = 1;  // N
};

// A CLI11 check of a count option: empty when `text` is an integer >= 1 of at most 9 digits,
// else the message "expected an integer >= 1, got '<text>'".
std::string CheckPositiveInteger(const std::string& text);

// Parses "K/N" with 1 <= K <= N (e.g. "3/10"). Throws base::InputError with a message
// "--shard: expected K/N with 1 <= K <= N, got '...'".
Shard ParseShard(const std::string& text);

// The shard of a Slurm array task (`--shard auto`): K = (SLURM_ARRAY_TASK_ID -
// SLURM_ARRAY_TASK_MIN) / SLURM_ARRAY_TASK_STEP + 1 (step 1 when unset) and
// N = SLURM_ARRAY_TASK_COUNT, so `sbatch --array=0-7` and `--array=1-8` both give shards 1..8 of
// 8. `environment` looks a variable up (std::getenv in the program; a map in tests) and returns
// nullptr when it is unset. Throws base::InputError "--shard auto: ..." naming the variable
// that is missing or malformed, or the values that do not fit together (an array given as a
// list such as 1,5,9 whose ids are not an evenly spaced range).
Shard ShardFromSlurm(const std::function<const char*(const char*)>& environment);

// Runs the command. Returns kExitSuccess when the sweep (or merge, or list) completed and every
// run of the shard (for --merge-only: of the grid) has an ok result; kExitRunsFailed when all
// was recorded but some runs failed (now or before) or, for --merge-only, have no result;
// kExitUsageError for invalid arguments (including --shard auto outside a Slurm array task);
// kExitInputError for a bad experiment file or results folder. Writes the table to `out`, progress and "error: <message>" to `err`; never throws for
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
