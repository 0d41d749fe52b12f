#include "experiments/runner/sweep.h"

#include <algorithm>
#include <chrono>
#include <exception>
#include <mutex>
#include <optional>
#include <stdexcept>

#include "base/atomic_file.h"
#include "base/format_number.h"
#include "base/input_error.h"
#include "experiments/runner/grid.h"
#include "experiments/runner/parallel_for.h"
#include "experiments/runner/result_store.h"
#include "experiments/runner/table.h"

namespace ltldmp::experiments::runner {
namespace {

double Seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string Fixed(double value, int digits) { return base::FormatFixed(value, digits); }

// Performs one run; exceptions of the kind become the failure reason.
RunOutput Perform(const ExperimentKind& kind, const RunSpec& run, const RunContext& context) {
  try {
    RunOutput output = kind.run(run.settings, context);
    return output;
  } catch (const std::exception& e) {
    RunOutput output;
    output.failure = std::string("exception: ") + (e.what()[0] != '\0' ? e.what() : "(no message)");
    return output;
  } catch (...) {
    RunOutput output;
    output.failure = "exception of a type that is not std::exception";
    return output;
  }
}

void PrintTiming(const SweepSummary& summary, int jobs, std::ostream& err) {
  if (summary.ran == 0) {
    err << "timing: nothing to run, " << summary.skipped << " of " << summary.shard_runs
        << " runs had results already";
    if (summary.skipped > 0) err << " (--retry-failed recomputes failed ones)";
    err << "; merge took " << Fixed(summary.wall_seconds, 2) << " s\n";
    return;
  }
  const double wall = summary.wall_seconds > 0 ? summary.wall_seconds : 1e-9;
  err << "timing: " << summary.ran << " runs in " << Fixed(summary.wall_seconds, 2) << " s wall on "
      << jobs << (jobs == 1 ? " thread" : " threads") << ", " << Fixed(summary.run_seconds, 2)
      << " s summed over runs (" << Fixed(summary.run_seconds / wall, 1) << "x parallel), "
      << Fixed(summary.ran / wall, 2) << " runs/s";
  if (summary.failed > 0) err << "; " << summary.failed << " failed";
  err << "\n";
}

// The runs of this shard without a record (or, with retry_failed, with a failed one), after
// the partial files of interrupted runs are removed; counts the shard into `summary`.
std::vector<const RunSpec*> PendingRuns(const std::vector<RunSpec>& runs,
                                        const SweepOptions& options, const ResultStore& store,
                                        SweepSummary& summary) {
  std::vector<const RunSpec*> shard;
  for (const RunSpec& run : runs) {
    if (run.index % options.shard_count == options.shard_index - 1) shard.push_back(&run);
  }
  summary.shard_runs = static_cast<int>(shard.size());
  summary.removed_temporaries = store.RemoveTemporaryFiles(shard);
  std::vector<const RunSpec*> pending;
  for (const RunSpec* run : shard) {
    const std::optional<RunRecord> record = store.Read(*run);
    if (!record || (options.retry_failed && record->status == RunStatus::kFailed)) {
      pending.push_back(run);
    } else if (record->status == RunStatus::kFailed) {
      ++summary.failed_before;
    }
  }
  summary.skipped = summary.shard_runs - static_cast<int>(pending.size());
  return pending;
}

// The line that says what is about to run.
void PrintPlan(const ExperimentConfig& config, const SweepOptions& options,
               const SweepSummary& summary, size_t pending, int jobs, std::ostream& err) {
  err << "run " << config.name << ": " << summary.grid_runs << " runs";
  if (options.shard_count > 1) {
    err << ", shard " << options.shard_index << "/" << options.shard_count << " has "
        << summary.shard_runs;
  }
  err << "; " << summary.skipped << " done before, " << pending << " to run on " << jobs
      << (jobs == 1 ? " thread" : " threads") << " into " << options.out_dir.string();
  if (summary.removed_temporaries > 0) {
    err << " (removed " << summary.removed_temporaries << " partial files of interrupted runs)";
  }
  err << "\n" << std::flush;
}

// Performs the pending runs on `jobs` threads, each recorded in the store as it finishes.
void RunPending(const ExperimentKind& kind, const std::vector<const RunSpec*>& pending, int jobs,
                const SweepOptions& options, const ResultStore& store, SweepSummary& summary,
                std::ostream& err) {
  ProgressReporter progress(err, options.progress, summary.shard_runs, summary.skipped);
  std::mutex mutex;  // guards the summary's counters
  auto perform_one = [&](size_t i) {
    if (options.stop != nullptr && options.stop->load()) {
      std::lock_guard<std::mutex> lock(mutex);
      ++summary.not_started;
      return;
    }
    const RunSpec& run = *pending[i];
    store.ClearFiles(run);
    progress.Started(run.index, run.id);
    const RunContext context(run.id, run.index, store.FilesDir(run),
                             [&progress, &run](double fraction, const std::string& text) {
                               progress.Progress(run.index, fraction, text);
                             });
    const double run_start = Seconds();
    const RunOutput output = Perform(kind, run, context);
    const double seconds = Seconds() - run_start;
    const RunRecord record = MakeRunRecord(run, output, seconds);
    store.Write(run, record, output);
    progress.Finished(run.index, run.id, record.status, record.failure, seconds);
    std::lock_guard<std::mutex> lock(mutex);
    ++summary.ran;
    summary.run_seconds += seconds;
    if (record.status == RunStatus::kFailed) ++summary.failed;
  };
  try {
    ParallelFor(pending.size(), jobs, perform_one);
  } catch (...) {
    progress.Close();  // the error message must not land on a half-drawn status line
    throw;
  }
  progress.Close();
}

// Merges every run's record into results.csv and table.md (the table also to `out`), with a
// note on runs without a result and a warning on files that belong to no run.
void MergeResults(const ExperimentConfig& config, const std::vector<RunSpec>& runs,
                  const SweepOptions& options, const ResultStore& store, SweepSummary& summary,
                  std::ostream& out, std::ostream& err) {
  const MergedResults merged = store.Merge(runs);
  if (options.merge_only) base::WriteFileAtomically(store.ExperimentYaml(), config.text);
  summary.merged = static_cast<int>(merged.rows.size());
  summary.missing = static_cast<int>(merged.missing.size());
  summary.merged_failed = static_cast<int>(
      std::count(merged.statuses.begin(), merged.statuses.end(), RunStatus::kFailed));
  store.WriteResultsCsv(merged);
  if (!merged.missing.empty()) {
    err << "note: " << merged.missing.size() << " of " << runs.size() << " runs have no result in "
        << options.out_dir.string() << " yet (first: " << merged.missing.front()->id
        << "); results.csv and table.md hold the other " << merged.rows.size() << "\n";
  }
  if (!merged.stray_files.empty()) {
    err << "warning: " << merged.stray_files.size() << " files in "
        << (options.out_dir / "runs").string() << " belong to no run of " << config.file
        << " and were not merged (first: " << merged.stray_files.front() << ")\n";
  }
  const std::string table = FormatTable(config, merged);
  base::WriteFileAtomically(store.TableMd(), table);
  out << table << std::flush;
}

// The closing lines: timing (or what was merged) and notes on failed runs.
void PrintSummary(const SweepOptions& options, const ResultStore& store,
                  const SweepSummary& summary, std::ostream& err) {
  if (!options.merge_only) {
    PrintTiming(summary, std::max(1, std::min(options.jobs, summary.ran)), err);
  } else {
    err << "merged " << summary.merged << " of " << summary.grid_runs << " runs into "
        << store.ResultsCsv().string() << " and " << store.TableMd().string() << "\n";
  }
  if (summary.not_started > 0) {
    err << "note: stopped: " << summary.not_started << " runs of this shard were not started; "
        << "running the experiment again does them\n";
  }
  if (summary.failed_before > 0) {
    err << "note: " << summary.failed_before << " runs of this shard were recorded as failed "
        << "before and kept (--retry-failed recomputes them)\n";
  }
  if (options.merge_only && summary.merged_failed > 0) {
    err << "note: " << summary.merged_failed << " of the " << summary.merged
        << " merged runs failed (status and reason in results.csv)\n";
  }
}

}  // namespace

void SweepOptions::Validate() const {
  if (out_dir.empty()) throw base::InputError("SweepOptions.out_dir: expected a folder, got ''");
  if (jobs < 1) {
    throw base::InputError("SweepOptions.jobs: expected >= 1, got " + std::to_string(jobs));
  }
  if (shard_count < 1 || shard_index < 1 || shard_index > shard_count) {
    throw base::InputError("SweepOptions.shard_index/shard_count: expected 1 <= K <= N, got " +
                           std::to_string(shard_index) + "/" + std::to_string(shard_count));
  }
}

SweepSummary RunSweep(const ExperimentConfig& config, const SweepOptions& options,
                      std::ostream& out, std::ostream& err) {
  options.Validate();
  const double start = Seconds();
  const std::vector<RunSpec> runs = ExpandGrid(config);
  const ResultStore store(options.out_dir);
  SweepSummary summary;
  summary.grid_runs = static_cast<int>(runs.size());

  if (!options.merge_only) {
    const std::vector<const RunSpec*> pending = PendingRuns(runs, options, store, summary);
    // Only now: Read() has refused a folder holding another experiment's runs, whose
    // experiment.yaml must then stay as it is.
    base::WriteFileAtomically(store.ExperimentYaml(), config.text);
    const int jobs = std::max(1, std::min(options.jobs, static_cast<int>(pending.size())));
    PrintPlan(config, options, summary, pending.size(), jobs, err);
    RunPending(*config.kind, pending, jobs, options, store, summary, err);
  }
  MergeResults(config, runs, options, store, summary, out, err);
  summary.wall_seconds = Seconds() - start;
  PrintSummary(options, store, summary, err);
  return summary;
}

}  // namespace ltldmp::experiments::runner
