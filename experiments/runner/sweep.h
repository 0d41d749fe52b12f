#pragma once
// Runs an experiment into a results folder: expands the grid, keeps the runs of this shard,
// skips those that already have a result (resume), runs the rest on a thread pool, records
// every run (failed ones with their reason), then merges all results in the folder into
// results.csv and table.md. Interrupting it at any moment loses at most the runs in progress;
// running it again finishes the rest without duplicating anything.

#include <atomic>
#include <filesystem>
#include <ostream>

#include "base/input_error.h"
#include "experiments/runner/config.h"
#include "experiments/runner/progress.h"

namespace ltldmp::experiments::runner {

struct SweepOptions {
  std::filesystem::path out_dir;  // the results folder (created)
  int jobs = 1;                   // runs in parallel, >= 1
  int shard_index = 1;            // K of --shard K/N: runs with index % N == K - 1
  int shard_count = 1;            // N, >= 1
  bool retry_failed = false;      // recompute runs recorded as failed
  bool merge_only = false;        // run nothing; only merge what the folder holds
  ProgressReporter::Options progress;
  // When set, read before each run starts: once it is true no further run starts (the runs in
  // progress finish and are recorded, and the merge happens as usual). ltldmp.run sets it on
  // Ctrl-C. Must outlive RunSweep.
  const std::atomic<bool>* stop = nullptr;

  // Throws base::InputError naming the bad field.
  void Validate() const;
};

struct SweepSummary {
  int grid_runs = 0;            // runs in the whole grid
  int shard_runs = 0;           // runs of this shard
  int skipped = 0;              // of those, already recorded
  int ran = 0;                  // computed now
  int failed = 0;               // of those computed now, recorded as failed
  int failed_before = 0;        // of those already recorded, failed ones kept as they were
  int merged_failed = 0;        // rows of results.csv whose run failed
  int merged = 0;               // rows in results.csv
  int missing = 0;              // grid runs without a result in the folder
  int removed_temporaries = 0;  // leftovers of interrupted writes
  int not_started = 0;          // runs left out because SweepOptions::stop was set
  double wall_seconds = 0;
  double run_seconds = 0;  // summed over the runs computed now

  // Whether the work asked for is complete without failures: for a sweep, every run of the
  // shard has an ok result; for a merge, every run of the grid does. A scheduler must learn
  // otherwise (the command's exit status), or a dependent merge would build an incomplete table.
  bool Complete(bool merge_only) const {
    return merge_only ? missing == 0 && merged_failed == 0 : failed == 0 && failed_before == 0;
  }
};

// Does the sweep (or, with merge_only, only the merge). Writes the table to `out` and progress,
// warnings and the timing summary to `err`. Throws ConfigError for bad input (including a
// results folder that holds another experiment's runs), base::InputError for bad options,
// std::filesystem::filesystem_error when the folder cannot be written. Exceptions thrown by
// runs do not escape: they are recorded as failed runs.
SweepSummary RunSweep(const ExperimentConfig& config, const SweepOptions& options,
                      std::ostream& out, std::ostream& err);

}  // namespace ltldmp::experiments::runner
