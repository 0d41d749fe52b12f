#pragma once
// The two batch scripts `ltldmp slurm` writes into DIR/slurm/: array.sbatch, a job array with
// one task per shard that runs `ltldmp run FILE --out DIR --shard auto`, and merge.sbatch, one
// task that runs `ltldmp run FILE --out DIR --merge-only`. Only text is made here (no files,
// no Slurm), so the scripts' content is tested exactly; slurm_command.h writes and submits
// them. Every option is an #SBATCH line of the script, so a script submitted again by hand
// (`sbatch DIR/slurm/array.sbatch`) is the same job.

#include <string>
#include <vector>

#include "base/input_error.h"

namespace ltldmp::experiments::runner {

struct SlurmJobOptions {
  std::string binary;           // absolute path of the ltldmp program the tasks run
  std::string experiment_file;  // absolute path of the experiment file
  std::string out_dir;          // absolute path of the results folder, shared by every node
  std::string name;             // the experiment's name: job names ltldmp-<name>[-merge]
  int shards = 1;               // array tasks, one shard each: --array=1-<shards>
  int parallel = 0;             // at most this many tasks at a time (%M); 0: no limit
  std::string partition;        // --partition of both jobs; empty: the cluster's default
  std::string time;             // --time of both jobs; empty: the partition's default
  int cpus_per_task = 0;        // --cpus-per-task of the array; 0: Slurm's default (1)
  std::vector<std::string> sbatch_args;  // more #SBATCH options, for both jobs
  bool retry_failed = false;             // the tasks pass --retry-failed to `ltldmp run`
};

// `text` as one word for bash: unchanged when it holds only characters no shell treats
// specially, else in single quotes (a ' inside becomes '\'').
std::string ShellQuote(const std::string& text);

// Checks `text` against Slurm's time formats: minutes, minutes:seconds,
// hours:minutes:seconds, days-hours, days-hours:minutes, days-hours:minutes:seconds (minutes
// and seconds after a ':' below 60), or UNLIMITED / INFINITE. Throws base::InputError
// "--time: expected ... got '...'".
void CheckSlurmTime(const std::string& text);

// Checks what the scripts cannot hold: a results folder whose path has a newline, '"', '\\' or
// '%' (the #SBATCH line and Slurm's log-file patterns give those a meaning), a partition that
// is empty or has white space, an --sbatch-arg that is not an option ("-x" or "--name[=value]")
// or has a newline; shards, parallel and cpus-per-task below their minimum; the time (above).
// Throws base::InputError naming the option, what was expected and what was got.
void CheckSlurmJobOptions(const SlurmJobOptions& options);

// The folder of the scripts (DIR/slurm) and of the tasks' logs (DIR/slurm/logs).
std::string SlurmFolder(const SlurmJobOptions& options);
std::string SlurmLogFolder(const SlurmJobOptions& options);

// The scripts' text (call CheckSlurmJobOptions first).
std::string ArrayScript(const SlurmJobOptions& options);
std::string MergeScript(const SlurmJobOptions& options);

}  // namespace ltldmp::experiments::runner
