#pragma once
// The results folder of an experiment and the one-row CSV file each finished run leaves in it.
// Layout (README.md, "The results folder"):
//   DIR/experiment.yaml     copy of the experiment file (provenance)
//   DIR/runs/<run>.csv      header + one row per finished run: the commit record of the run
//   DIR/logs/<run>.csv      the run's per-epoch log, if it returned one
//   DIR/files/<run>/        extra files a run wrote (RunContext::output_dir)
//   DIR/results.csv         every run's row, merged in grid order
//   DIR/table.md            the aggregated Markdown table
// A run counts as done exactly when DIR/runs/<run>.csv exists. That file is written last and
// atomically, so after an interruption a run is either complete or absent, never half there,
// and shards can write into one folder or into separate ones that are copied together.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "experiments/runner/experiment_kind.h"
#include "experiments/runner/grid.h"

namespace ltldmp::experiments::runner {

enum class RunStatus { kOk, kFailed };

// "ok" or "failed", as written in the status column.
const char* RunStatusName(RunStatus status);

// One run's row: columns run, <every setting>, <metrics>, seconds, status, failure, commit,
// build, cpu.
struct RunRecord {
  std::vector<std::string> columns;
  std::vector<std::string> values;  // parallel to `columns`
  RunStatus status = RunStatus::kOk;
  std::string failure;  // the reason when status is kFailed
};

// The record of `run` after it returned `output` in `seconds`. Output that breaks the rules of
// RunOutput (a metric named like a setting, log rows of the wrong width, ...) makes the run
// failed with a reason saying so, rather than being written half-right.
RunRecord MakeRunRecord(const RunSpec& run, const RunOutput& output, double seconds);

// Every run's row in grid order, over the union of columns.
struct MergedResults {
  std::vector<std::string> columns;  // run, settings (kind order), metrics (first appearance),
                                     // seconds, status, failure, commit, build, cpu
  std::vector<std::vector<std::string>> rows;  // parallel to `runs`; "" where a run lacks a column
  std::vector<const RunSpec*> runs;            // the runs that have a result, grid order
  std::vector<RunStatus> statuses;             // parallel to `runs`
  std::vector<const RunSpec*> missing;         // runs without a result, grid order
  std::vector<std::string> stray_files;        // runs/*.csv that belong to no run of the grid

  // Index of `column` in `columns`, or -1.
  int ColumnIndex(const std::string& column) const;
};

class ResultStore {
 public:
  explicit ResultStore(std::filesystem::path dir);

  const std::filesystem::path& dir() const { return dir_; }
  std::filesystem::path RunFile(const RunSpec& run) const;
  std::filesystem::path LogFile(const RunSpec& run) const;
  std::filesystem::path FilesDir(const RunSpec& run) const;
  std::filesystem::path ResultsCsv() const { return dir_ / "results.csv"; }
  std::filesystem::path TableMd() const { return dir_ / "table.md"; }
  std::filesystem::path ExperimentYaml() const { return dir_ / "experiment.yaml"; }

  // The record of `run`, or nullopt when the run has not finished. Throws ConfigError when the
  // file is not a run record, or records other setting values than `run` has (results of
  // another experiment in this folder must not be mixed in).
  std::optional<RunRecord> Read(const RunSpec& run) const;

  // Removes the temporary files that interrupted writes of `runs` left in runs/ and logs/ (only
  // of these runs: other shards may be writing theirs into the same folder right now). Returns
  // how many were removed.
  int RemoveTemporaryFiles(const std::vector<const RunSpec*>& runs) const;

  // Removes the files/ folder of `run`, so that files of an interrupted attempt never mix with
  // those of the attempt about to start.
  void ClearFiles(const RunSpec& run) const;

  // Writes the run's log (when it has one), then its record; each atomically, the record last.
  void Write(const RunSpec& run, const RunRecord& record, const RunOutput& output) const;

  // Reads the records of all `runs` that have one.
  MergedResults Merge(const std::vector<RunSpec>& runs) const;

  // Writes results.csv (atomically).
  void WriteResultsCsv(const MergedResults& merged) const;

 private:
  std::filesystem::path dir_;
};

}  // namespace ltldmp::experiments::runner
