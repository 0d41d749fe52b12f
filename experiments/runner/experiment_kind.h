#pragma once
// What an experiment kind is: the settings it understands and the function that performs one
// run. The runner knows nothing about training, simulation or rendering; a kind (e.g. "train
// one network on one 2-D task") registers by being put in the list handed to AddRunCommand,
// and the YAML file picks it with `kind: NAME`. A kind sees only typed Settings and a
// RunContext; it returns its metrics as already formatted text, so the runner never decides how
// many digits a number deserves.

#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "experiments/runner/settings.h"

namespace ltldmp::experiments::runner {

// What one run produced.
struct RunOutput {
  // Ordered columns for results.csv: (metric name, formatted value). Names are
  // [A-Za-z0-9_.-]+, unique, and differ from the setting names and from the columns the
  // runner adds (run, seconds, status, failure, commit, build, cpu).
  std::vector<std::pair<std::string, std::string>> metrics;
  // Per-epoch log written to DIR/logs/<run>.csv: a header and rows of the same width. Both
  // empty: no log file.
  std::vector<std::string> log_header;
  std::vector<std::vector<std::string>> log_rows;
  // Non-empty: the run failed with this reason (diverged, NaN loss, ...). The row is recorded
  // with status=failed and this reason, and the metrics given so far; nothing is dropped.
  std::string failure;
};

// Fraction done in [0, 1] and a short text such as "epoch 50/200".
using ProgressCallback = std::function<void(double fraction, const std::string& text)>;

// What a run may know about itself beyond its settings.
class RunContext {
 public:
  // `output_dir` is created on the first call of output_dir(); `progress` may be empty.
  RunContext(std::string id, int index, std::filesystem::path output_dir,
             ProgressCallback progress);

  // Deterministic id from the grid values, e.g. "task=avoid,mode=train,seed=3".
  const std::string& id() const { return id_; }
  // Position of the run in grid order, from 0.
  int index() const { return index_; }
  // Folder for the run's extra files (figures, trajectories): DIR/files/<run name>/. It is
  // emptied before the run starts, so files of an interrupted attempt never mix in. Created
  // on first use, so runs that write nothing leave no empty folders. Throws
  // std::filesystem::filesystem_error when it cannot be created.
  const std::filesystem::path& output_dir() const;
  // Reports progress; cheap, may be called every epoch. Thread-safe with respect to other
  // runs (each run calls only its own context).
  void ReportProgress(double fraction, const std::string& text) const;

 private:
  std::string id_;
  int index_ = 0;
  std::filesystem::path output_dir_;
  ProgressCallback progress_;
  mutable bool created_ = false;
};

struct ExperimentKind {
  std::string name;                   // [a-z][a-z0-9_]*, what `kind:` names in YAML
  std::vector<SettingSpec> settings;  // every setting the kind reads; order = CSV column order
  // Performs one run. Must be deterministic given the settings (randomness only from seeds in
  // the settings) and single-threaded: the runner runs --jobs of them in parallel. May throw;
  // an exception is recorded as a failed run with the exception's message.
  std::function<RunOutput(const Settings&, const RunContext&)> run;
  // One paragraph for --help.
  std::string help;
  // Optional: the metric names `run` returns, so `table.columns` is checked when the file is
  // loaded instead of after the sweep. Empty: not declared.
  std::vector<std::string> metrics;
  // Optional: checks one run's settings beyond type and choices (ranges, combinations) before
  // anything runs; throws ConfigError, typically through Settings::Reject.
  std::function<void(const Settings&)> validate;
};

// The columns the runner adds to every row; no setting or metric may use these names.
inline constexpr const char* kRunColumn = "run";
inline constexpr const char* kSecondsColumn = "seconds";
inline constexpr const char* kStatusColumn = "status";
inline constexpr const char* kFailureColumn = "failure";
// Provenance, after the failure: what built the binary that ran the run and on which CPU
// (base/build_info.h), so that a table can say when its runs do not share one build.
inline constexpr const char* kCommitColumn = "commit";
inline constexpr const char* kBuildColumn = "build";
inline constexpr const char* kCpuColumn = "cpu";
bool IsReservedColumn(const std::string& name);

// Checks a kind's own declaration (names, defaults parse and are among the choices, `run` is
// set). A bad kind is a programming error: LTLDMP_DEMAND fails (abort), naming the kind and field.
void ValidateKind(const ExperimentKind& kind);
// ValidateKind for each, and the names are unique.
void ValidateKinds(const std::vector<ExperimentKind>& kinds);

// The kind called `name`, or nullptr.
const ExperimentKind* FindKind(const std::vector<ExperimentKind>& kinds, const std::string& name);
// The setting called `name` of `kind`, or nullptr.
const SettingSpec* FindSetting(const ExperimentKind& kind, const std::string& name);
// The entry of `spec` holding its default value, located as "the default of setting ... of kind
// ..." (ValidateKind guarantees the default parses).
Settings::Entry DefaultEntry(const ExperimentKind& kind, const SettingSpec& spec);

}  // namespace ltldmp::experiments::runner
