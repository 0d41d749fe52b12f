#include "experiments/runner/table.h"

#include <cmath>
#include <map>
#include <set>

#include "base/format_number.h"
#include "base/parse_number.h"
#include "base/quote.h"
#include "experiments/runner/config_error.h"

namespace ltldmp::experiments::runner {
namespace {

struct Group {
  std::vector<std::string> key;  // values of group_by
  std::vector<size_t> rows;      // indices into results.rows
  int ok = 0;
  int failed = 0;
  const ReferenceRow* reference = nullptr;
};

std::string Number(double value) { return base::FormatSignificant(value, 4); }

// A metric that is not finite (a diverged loss) would poison the mean: it is counted among
// the "not numbers" instead.
bool ParseNumber(const std::string& text, double* value) {
  return base::ParseFiniteNumber(base::TrimBlanks(text), value).empty();
}

// Markdown cells end at '|'.
std::string Cell(const std::string& text) {
  std::string cell;
  for (const char c : text) {
    if (c == '|') cell += '\\';
    cell += c == '\n' ? ' ' : c;
  }
  return cell;
}

std::string Row(const std::vector<std::string>& cells) {
  std::string row = "|";
  for (const std::string& cell : cells) row += " " + Cell(cell) + " |";
  return row + "\n";
}

// "mean ± std" over the ok runs of `group` that have a number in `column`.
std::string Statistic(const MergedResults& results, const Group& group, int column) {
  std::vector<double> values;
  int not_numbers = 0;
  for (const size_t row : group.rows) {
    if (results.statuses[row] != RunStatus::kOk || column < 0) continue;
    const std::string& text = results.rows[row][column];
    double value = 0;
    if (ParseNumber(text, &value)) {
      values.push_back(value);
    } else if (!text.empty()) {
      ++not_numbers;
    }
  }
  std::string cell;
  if (values.empty()) {
    cell = "–";
  } else {
    double mean = 0;
    for (const double value : values) mean += value;
    mean /= static_cast<double>(values.size());
    cell = Number(mean);
    if (values.size() > 1) {
      double squares = 0;
      for (const double value : values) squares += (value - mean) * (value - mean);
      cell += " ± " + Number(std::sqrt(squares / static_cast<double>(values.size() - 1)));
    }
  }
  // Say so when fewer runs stand behind the number than the group's n.
  if (!values.empty() && static_cast<int>(values.size()) < group.ok) {
    cell += " (n=" + std::to_string(values.size()) + ")";
  }
  if (not_numbers > 0) cell += " (" + std::to_string(not_numbers) + " not numbers)";
  return cell;
}

// Which builds and CPUs the runs came from: one line when they share one, otherwise a warning
// listing each combination with its number of runs (numbers of different builds or CPUs need
// not agree bit for bit, so a mixed sweep is not one reproducible experiment).
std::string ProvenanceNote(const MergedResults& results) {
  const int commit = results.ColumnIndex(kCommitColumn);
  const int build = results.ColumnIndex(kBuildColumn);
  const int cpu = results.ColumnIndex(kCpuColumn);
  std::map<std::vector<std::string>, int> runs_of;
  std::vector<std::vector<std::string>> order;  // first appearance in grid order
  int unrecorded = 0;
  for (const std::vector<std::string>& row : results.rows) {
    auto value = [&row](int column) { return column >= 0 ? row[column] : std::string(); };
    std::vector<std::string> key = {value(commit), value(build), value(cpu)};
    if (key[0].empty() && key[1].empty() && key[2].empty()) {
      ++unrecorded;
      continue;
    }
    if (runs_of[key]++ == 0) order.push_back(key);
  }
  auto describe = [](const std::vector<std::string>& key) {
    return "commit " + key[0] + ", build `" + key[1] + "`, CPU " + key[2];
  };
  std::string note;
  if (order.size() == 1 && unrecorded == 0) {
    note = "\nAll runs: " + describe(order.front()) + ".\n";
  } else if (!order.empty()) {
    note = "\n**Mixed builds:** these runs come from " + std::to_string(order.size()) +
           " combinations of commit, build and CPU" +
           (unrecorded > 0 ? " (and " + std::to_string(unrecorded) + " runs recorded none)" : "") +
           "; numbers from different builds or CPUs need not agree bit for bit.\n\n";
    for (const std::vector<std::string>& key : order) {
      const int n = runs_of[key];
      note += "- " + std::to_string(n) + (n == 1 ? " run: " : " runs: ") + describe(key) + "\n";
    }
  }
  return note;
}

// The metric columns in results.csv: neither run, setting nor the runner's trailing columns.
std::vector<std::string> MetricColumns(const ExperimentKind& kind, const MergedResults& results) {
  std::set<std::string> settings;
  for (const SettingSpec& spec : kind.settings) settings.insert(spec.name);
  std::vector<std::string> metrics;
  for (const std::string& column : results.columns) {
    if (settings.count(column) == 0 && !IsReservedColumn(column)) metrics.push_back(column);
  }
  return metrics;
}

// The columns the table shows: the file's, by default every metric that has numbers (a mean
// of labels means nothing).
std::vector<std::string> TableColumns(const TableSpec& table,
                                      const std::vector<std::string>& metrics,
                                      const MergedResults& results) {
  std::vector<std::string> columns = table.columns;
  if (columns.empty()) {
    for (const std::string& metric : metrics) {
      const int column = results.ColumnIndex(metric);
      bool numeric = false;
      for (const std::vector<std::string>& row : results.rows) {
        double value = 0;
        numeric = numeric || ParseNumber(row[column], &value);
      }
      if (numeric) columns.push_back(metric);
    }
  }
  return columns;
}

// Once some run is ok, results.csv has every metric: a column the file names that is not one
// is a mistake in the file (at its line and column).
void CheckTableColumns(const TableSpec& table, const std::vector<std::string>& metrics,
                       const MergedResults& results) {
  bool any_ok = false;
  for (const RunStatus status : results.statuses) any_ok = any_ok || status == RunStatus::kOk;
  for (size_t c = 0; c < table.columns.size(); ++c) {
    if (any_ok && results.ColumnIndex(table.columns[c]) < 0) {
      std::string returned;
      for (const std::string& metric : metrics) returned += (returned.empty() ? "" : ", ") + metric;
      ThrowConfigError(table.column_locations[c], "table column",
                       "a metric the runs return (" + returned + ") or 'seconds'",
                       base::Quote(table.columns[c]) +
                           "; results.csv is complete, so fix the name " +
                           "and rerun with --merge-only");
    }
  }
}

// The rows grouped by the values of group_by, in the order of first appearance, and the
// reference rows attached to their groups (a reference of a group without runs makes one).
std::vector<Group> GroupRows(const TableSpec& table, const MergedResults& results) {
  std::vector<int> group_columns;
  for (const std::string& name : table.group_by) group_columns.push_back(results.ColumnIndex(name));
  std::vector<Group> groups;
  std::map<std::vector<std::string>, size_t> group_of_key;  // a linear search per row would
                                                            // make large sweeps quadratic
  auto group_for = [&groups, &group_of_key](const std::vector<std::string>& key) -> Group& {
    const auto [it, added] = group_of_key.emplace(key, groups.size());
    if (added) groups.push_back(Group{key, {}, 0, 0, nullptr});
    return groups[it->second];
  };
  for (size_t r = 0; r < results.rows.size(); ++r) {
    std::vector<std::string> key;
    for (const int column : group_columns)
      key.push_back(column >= 0 ? results.rows[r][column] : "");
    Group& group = group_for(key);
    group.rows.push_back(r);
    (results.statuses[r] == RunStatus::kOk ? group.ok : group.failed) += 1;
  }
  for (const ReferenceRow& reference : table.reference) {
    group_for(reference.group_values).reference = &reference;
  }
  return groups;
}

// Whether some reference row gives a number for each column.
std::vector<bool> HasReference(const TableSpec& table, const std::vector<std::string>& columns) {
  std::vector<bool> has_reference(columns.size(), false);
  for (size_t c = 0; c < columns.size(); ++c) {
    for (const ReferenceRow& reference : table.reference) {
      for (const auto& [name, value] : reference.values) {
        has_reference[c] = has_reference[c] || name == columns[c];
      }
    }
  }
  return has_reference;
}

// The header row and the alignment rule below it.
std::string HeaderRows(const TableSpec& table, const std::vector<std::string>& columns,
                       const std::vector<bool>& has_reference) {
  std::vector<std::string> header = table.group_by;
  std::vector<std::string> rule(table.group_by.size(), "---");
  header.insert(header.end(), {"n", "failed"});
  rule.insert(rule.end(), {"---:", "---:"});
  for (size_t c = 0; c < columns.size(); ++c) {
    header.push_back(columns[c]);
    rule.push_back("---:");
    if (has_reference[c]) {
      header.push_back(columns[c] + " (reference)");
      rule.push_back("---:");
    }
  }
  std::string rows = Row(header);
  std::string rule_row = "|";
  for (const std::string& cell : rule) rule_row += cell + "|";
  return rows + rule_row + "\n";
}

// One group's row: its key, n, failed, and each column's statistic (and reference).
std::string GroupRow(const MergedResults& results, const Group& group,
                     const std::vector<std::string>& columns,
                     const std::vector<bool>& has_reference) {
  std::vector<std::string> cells = group.key;
  cells.push_back(std::to_string(group.ok));
  cells.push_back(std::to_string(group.failed));
  for (size_t c = 0; c < columns.size(); ++c) {
    cells.push_back(Statistic(results, group, results.ColumnIndex(columns[c])));
    if (!has_reference[c]) continue;
    std::string value = "";
    if (group.reference != nullptr) {
      for (const auto& [name, text_value] : group.reference->values) {
        if (name == columns[c]) value = text_value;
      }
    }
    cells.push_back(value);
  }
  return Row(cells);
}

// How many runs finished and what a cell means.
std::string FinishedNote(const ExperimentKind& kind, const MergedResults& results) {
  int ok = 0;
  for (const RunStatus status : results.statuses) ok += status == RunStatus::kOk ? 1 : 0;
  const size_t total = results.runs.size() + results.missing.size();
  return "\nKind `" + kind.name + "`; " + std::to_string(results.runs.size()) + " of " +
         std::to_string(total) + " runs finished (" + std::to_string(ok) + " ok, " +
         std::to_string(results.runs.size() - ok) + " failed" +
         (results.missing.empty()
              ? ""
              : ", " + std::to_string(results.missing.size()) + " not run yet") +
         "). Cells: mean ± sample standard deviation over the group's n successful runs "
         "(with (n=k) when only k of them have the value).\n";
}

}  // namespace

std::string FormatTable(const ExperimentConfig& config, const MergedResults& results) {
  const TableSpec& table = config.table;
  const ExperimentKind& kind = *config.kind;
  const std::vector<std::string> metrics = MetricColumns(kind, results);
  const std::vector<std::string> columns = TableColumns(table, metrics, results);
  CheckTableColumns(table, metrics, results);
  const std::vector<Group> groups = GroupRows(table, results);
  const std::vector<bool> has_reference = HasReference(table, columns);

  std::string text = "# " + config.name + "\n\n";
  if (!config.description.empty()) text += config.description + "\n\n";
  text += HeaderRows(table, columns, has_reference);
  for (const Group& group : groups) text += GroupRow(results, group, columns, has_reference);
  text += FinishedNote(kind, results);
  text += ProvenanceNote(results);
  return text;
}

}  // namespace ltldmp::experiments::runner
