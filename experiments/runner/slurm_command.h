#pragma once
// The `ltldmp slurm` subcommand: runs an experiment file as a Slurm job array on a cluster
// whose nodes share the results folder.
//   ltldmp slurm FILE.yaml --shards N [--out DIR] [--parallel M] [--partition P] [--time T]
//                [--cpus-per-task C] [--sbatch-arg ARG ...] [--retry-failed] [--dry-run]
// It writes DIR/slurm/array.sbatch (task K runs `ltldmp run FILE --out DIR --shard auto`, so
// shard K of N) and DIR/slurm/merge.sbatch (`--merge-only`), submits the array and then the
// merge with --dependency=afterok:<array> --kill-on-invalid-dep=yes, and prints the job ids
// and the commands to watch and to resume. The same command again resubmits: the tasks skip
// the runs already recorded, so only the missing ones run (and no row is ever duplicated).

#include <ostream>
#include <string>
#include <vector>

#include "experiments/command.h"
#include "experiments/runner/experiment_kind.h"

namespace CLI {
class App;
}  // namespace CLI

namespace ltldmp::experiments::runner {

struct SlurmArgs {
  std::string experiment_file;           // the YAML file
  std::string out_dir;                   // results folder; empty: results/<name>
  int shards = 0;                        // array tasks, 1 to the grid's number of runs
  int parallel = 0;                      // at most this many tasks at a time; 0: no limit
  std::string partition;                 // empty: the cluster's default partition
  std::string time;                      // per job, Slurm's format; empty: the default
  int cpus_per_task = 0;                 // 0: Slurm's default (1)
  std::vector<std::string> sbatch_args;  // more #SBATCH options for both jobs
  bool retry_failed = false;             // the tasks rerun runs recorded as failed
  bool dry_run = false;                  // write the scripts, print the commands, submit nothing
  std::string binary;  // the ltldmp program the tasks run; the CLI passes its own path
  std::string path;    // where to look for sbatch (PATH's syntax); the CLI passes $PATH
};

// Runs the command. Returns kExitSuccess when both jobs were submitted (or, with dry_run, the
// scripts were written); kExitUsageError for invalid arguments (shards outside 1..runs, a bad
// --time, ...); kExitInputError for a bad experiment file or results folder, sbatch not on the
// path, or sbatch failing (its stderr is shown). Writes the job ids and the follow-up commands
// to `out`, "error: <message>" to `err`; never throws for bad input.
int SubmitSlurmSweep(const SlurmArgs& args, const std::vector<ExperimentKind>& kinds,
                     std::ostream& out, std::ostream& err);

// Registers `slurm` on `app`; like AddRunCommand (run_command.h).
void AddSlurmCommand(CLI::App& app, CommandRunner* runner,
                     const std::vector<ExperimentKind>* kinds);

}  // namespace ltldmp::experiments::runner
