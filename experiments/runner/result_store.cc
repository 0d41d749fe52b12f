#include "experiments/runner/result_store.h"

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <unordered_map>

#include "base/atomic_file.h"
#include "base/build_info.h"
#include "base/csv.h"
#include "base/format_number.h"
#include "experiments/runner/config_error.h"

namespace ltldmp::experiments::runner {
namespace {

namespace fs = std::filesystem;

bool IsMetricName(const std::string& name) {
  if (name.empty()) return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '.' || c == '-';
    if (!ok) return false;
  }
  return true;
}

// Why `output` breaks the rules of RunOutput, or "" when it does not.
std::string OutputProblem(const RunSpec& run, const RunOutput& output) {
  std::set<std::string> names;
  for (const Settings::Entry& entry : run.settings.entries()) names.insert(entry.name);
  std::set<std::string> metrics;
  for (const auto& [name, value] : output.metrics) {
    if (!IsMetricName(name)) return "metric name " + base::Quote(name) + " is not [A-Za-z0-9_.-]+";
    if (IsReservedColumn(name)) return "metric '" + name + "' is a column the runner adds";
    if (names.count(name) > 0) return "metric '" + name + "' has the name of a setting";
    if (!metrics.insert(name).second) return "metric '" + name + "' is returned twice";
  }
  if (output.log_header.empty() && !output.log_rows.empty()) {
    return "the log has rows but no header";
  }
  for (size_t r = 0; r < output.log_rows.size(); ++r) {
    if (output.log_rows[r].size() != output.log_header.size()) {
      return "log row " + std::to_string(r + 1) + " has " +
             std::to_string(output.log_rows[r].size()) + " fields, the header " +
             std::to_string(output.log_header.size());
    }
  }
  return "";
}

std::string ReadWholeFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ConfigError(path.string() + ": cannot read the run record: expected a readable file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

bool IsCsvFile(const fs::directory_entry& entry) {
  const std::string name = entry.path().filename().string();
  return entry.is_regular_file() && !base::IsTemporaryFile(name) &&
         entry.path().extension() == ".csv";
}

}  // namespace

const char* RunStatusName(RunStatus status) { return status == RunStatus::kOk ? "ok" : "failed"; }

RunRecord MakeRunRecord(const RunSpec& run, const RunOutput& output, double seconds) {
  RunRecord record;
  record.columns.push_back(kRunColumn);
  record.values.push_back(run.id);
  for (const Settings::Entry& entry : run.settings.entries()) {
    record.columns.push_back(entry.name);
    record.values.push_back(FormatSettingValue(entry.value));
  }
  const std::string problem = OutputProblem(run, output);
  if (problem.empty()) {
    for (const auto& [name, value] : output.metrics) {
      record.columns.push_back(name);
      record.values.push_back(value);
    }
  }
  record.failure = output.failure;
  if (!problem.empty()) {
    record.failure += (record.failure.empty() ? "" : "; ") +
                      std::string("invalid output of the experiment kind: ") + problem;
  }
  record.status = record.failure.empty() ? RunStatus::kOk : RunStatus::kFailed;
  record.columns.insert(record.columns.end(), {kSecondsColumn, kStatusColumn, kFailureColumn,
                                               kCommitColumn, kBuildColumn, kCpuColumn});
  record.values.insert(record.values.end(),
                       {base::FormatFixed(seconds, 3), RunStatusName(record.status), record.failure,
                        base::ThisBuild().commit, base::ThisBuild().flags, base::CpuModel()});
  return record;
}

int MergedResults::ColumnIndex(const std::string& column) const {
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == column) return static_cast<int>(i);
  }
  return -1;
}

ResultStore::ResultStore(fs::path dir) : dir_(std::move(dir)) {}

fs::path ResultStore::RunFile(const RunSpec& run) const {
  return dir_ / "runs" / (run.name + ".csv");
}
fs::path ResultStore::LogFile(const RunSpec& run) const {
  return dir_ / "logs" / (run.name + ".csv");
}
fs::path ResultStore::FilesDir(const RunSpec& run) const { return dir_ / "files" / run.name; }

std::optional<RunRecord> ResultStore::Read(const RunSpec& run) const {
  const fs::path path = RunFile(run);
  if (!fs::exists(path)) return std::nullopt;
  const std::string file = path.string();
  const std::vector<base::CsvRow> rows = base::ParseCsv(ReadWholeFile(path), file);
  if (rows.size() != 2 || rows[0].fields.size() != rows[1].fields.size()) {
    throw ConfigError(file + ": not a run record: expected a header and one row of the same " +
                      "width, got " + std::to_string(rows.size()) +
                      " rows; delete the file to recompute the run");
  }
  RunRecord record{rows[0].fields, rows[1].fields, RunStatus::kOk, ""};
  auto value_of = [&record](const std::string& column) -> const std::string* {
    for (size_t i = 0; i < record.columns.size(); ++i) {
      if (record.columns[i] == column) return &record.values[i];
    }
    return nullptr;
  };
  const std::string* id = value_of(kRunColumn);
  const std::string* status = value_of(kStatusColumn);
  if (id == nullptr || status == nullptr || (*status != "ok" && *status != "failed")) {
    throw ConfigError(file + ": not a run record: expected columns 'run' and 'status' (ok or " +
                      "failed); delete the file to recompute the run");
  }
  if (*id != run.id) {
    throw ConfigError(file + ": run record of another run: expected run " + base::Quote(run.id) +
                      ", got " + base::Quote(*id));
  }
  // A folder reused for a changed experiment would otherwise mix old and new values silently.
  // Settings the record lacks (added to the kind later) are not held against it.
  for (const Settings::Entry& entry : run.settings.entries()) {
    const std::string* recorded = value_of(entry.name);
    const std::string wanted = FormatSettingValue(entry.value);
    if (recorded != nullptr && *recorded != wanted) {
      throw ConfigError(file + ": recorded with " + entry.name + "=" + *recorded +
                        ", but the experiment gives " + entry.name + "=" + wanted + " (" +
                        entry.location.ToString() + "): expected the results of this " +
                        "experiment, got those of another; use another --out, or delete the " +
                        "file to recompute the run");
    }
  }
  record.status = *status == "ok" ? RunStatus::kOk : RunStatus::kFailed;
  if (const std::string* failure = value_of(kFailureColumn)) record.failure = *failure;
  return record;
}

int ResultStore::RemoveTemporaryFiles(const std::vector<const RunSpec*>& runs) const {
  std::set<std::string> targets;
  for (const RunSpec* run : runs) targets.insert(run->name + ".csv");
  int removed = 0;
  for (const char* folder : {"runs", "logs"}) {
    const fs::path path = dir_ / folder;
    if (!fs::is_directory(path)) continue;
    for (const fs::directory_entry& entry : fs::directory_iterator(path)) {
      std::string target;
      if (base::IsTemporaryFile(entry.path().filename().string(), &target) &&
          targets.count(target) > 0) {
        std::error_code ignored;  // another process may have removed it meanwhile
        if (fs::remove(entry.path(), ignored)) ++removed;
      }
    }
  }
  return removed;
}

void ResultStore::ClearFiles(const RunSpec& run) const { fs::remove_all(FilesDir(run)); }

void ResultStore::Write(const RunSpec& run, const RunRecord& record,
                        const RunOutput& output) const {
  // Log first: once the record exists the run counts as done, so everything else must be there.
  const bool has_log = !output.log_header.empty() && OutputProblem(run, output).empty();
  if (has_log) {
    std::string log = base::FormatCsvRow(output.log_header);
    for (const std::vector<std::string>& row : output.log_rows) log += base::FormatCsvRow(row);
    base::WriteFileAtomically(LogFile(run), log);
  } else {
    std::error_code ignored;  // a log of an earlier, failed attempt would be misleading
    fs::remove(LogFile(run), ignored);
  }
  base::WriteFileAtomically(RunFile(run),
                            base::FormatCsvRow(record.columns) + base::FormatCsvRow(record.values));
}

MergedResults ResultStore::Merge(const std::vector<RunSpec>& runs) const {
  MergedResults merged;
  std::vector<RunRecord> records;
  std::set<std::string> names;
  for (const RunSpec& run : runs) {
    names.insert(run.name + ".csv");
    std::optional<RunRecord> record = Read(run);
    if (!record) {
      merged.missing.push_back(&run);
      continue;
    }
    merged.runs.push_back(&run);
    merged.statuses.push_back(record->status);
    records.push_back(std::move(*record));
  }
  // Columns: run and the settings in the kind's order, then metrics in order of first
  // appearance in grid order (so the result does not depend on which runs ran where), then
  // the runner's own trailing columns.
  const std::vector<std::string> trailing = {kSecondsColumn, kStatusColumn, kFailureColumn,
                                             kCommitColumn,  kBuildColumn,  kCpuColumn};
  std::unordered_map<std::string, int> index;  // column -> position; linear lookups would make
                                               // the merge quadratic in the number of columns
  auto add_column = [&merged, &index](const std::string& column) {
    if (index.emplace(column, static_cast<int>(merged.columns.size())).second) {
      merged.columns.push_back(column);
    }
  };
  add_column(kRunColumn);
  if (!runs.empty()) {
    for (const Settings::Entry& entry : runs.front().settings.entries()) add_column(entry.name);
  }
  std::set<std::string> fixed(trailing.begin(), trailing.end());
  for (const RunRecord& record : records) {
    for (const std::string& column : record.columns) {
      if (fixed.count(column) == 0) add_column(column);
    }
  }
  for (const std::string& column : trailing) add_column(column);
  merged.rows.reserve(records.size());
  for (RunRecord& record : records) {
    std::vector<std::string> row(merged.columns.size());
    for (size_t i = 0; i < record.columns.size(); ++i) {
      row[index.at(record.columns[i])] = std::move(record.values[i]);
    }
    merged.rows.push_back(std::move(row));
  }
  const fs::path folder = dir_ / "runs";
  if (fs::is_directory(folder)) {
    for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
      const std::string name = entry.path().filename().string();
      if (IsCsvFile(entry) && names.count(name) == 0) merged.stray_files.push_back(name);
    }
    std::sort(merged.stray_files.begin(), merged.stray_files.end());
  }
  return merged;
}

void ResultStore::WriteResultsCsv(const MergedResults& merged) const {
  std::string text = base::FormatCsvRow(merged.columns);
  for (const std::vector<std::string>& row : merged.rows) text += base::FormatCsvRow(row);
  base::WriteFileAtomically(ResultsCsv(), text);
}

}  // namespace ltldmp::experiments::runner
