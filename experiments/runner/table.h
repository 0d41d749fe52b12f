#pragma once
// table.md: the merged results aggregated for reading, one row per group of runs that share
// the values of table.group_by, and for each table column the mean ± sample standard deviation
// over the group's successful runs, with published reference values (table.reference) printed
// beside ours.

#include <string>

#include "experiments/runner/config.h"
#include "experiments/runner/result_store.h"

namespace ltldmp::experiments::runner {

// The Markdown text of table.md. Without table.columns, the columns are the metrics that have a
// number in some run. Groups appear in grid order (of their first run), then
// reference groups that have no runs. Throws ConfigError at the column's place in the file when
// a table column is returned by none of the runs although some succeeded (a typo).
std::string FormatTable(const ExperimentConfig& config, const MergedResults& results);

}  // namespace ltldmp::experiments::runner
