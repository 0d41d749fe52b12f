#pragma once
// Reads an experiment file (README.md, "The experiment file") into an ExperimentConfig: the
// kind, the fixed settings, the grid and how table.md aggregates. Everything a user can get
// wrong is checked here, before any run starts: unknown or duplicate keys, unknown settings,
// wrong types, values outside the choices, empty grids, a setting both fixed and swept. Every
// error is a ConfigError "file:line:col: what: expected ..., got ...". This file and its .cc
// are the only place of the runner that sees yaml-cpp.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "experiments/runner/config_error.h"
#include "experiments/runner/experiment_kind.h"
#include "experiments/runner/settings.h"

namespace ltldmp::experiments::runner {

struct LocatedValue {
  SettingValue value;
  SourceLocation location;  // of the YAML scalar
};

// `settings: {name: value}`: one value for every run.
struct FixedSetting {
  std::string name;
  LocatedValue value;
  SourceLocation key_location;
};

// `grid: {name: [values]}`: one dimension of the cartesian product, values in file order.
struct GridAxis {
  std::string name;
  SourceLocation key_location;
  std::vector<LocatedValue> values;  // non-empty, distinct
};

// One `table.reference` entry: a group (values of table.group_by) and published numbers.
struct ReferenceRow {
  SourceLocation location;
  std::vector<std::string> group_values;  // canonical texts, in table.group_by order
  std::vector<std::pair<std::string, std::string>> values;  // (table column, text as written)
};

struct TableSpec {
  // Settings whose values form a group. Defaults to the grid's settings.
  std::vector<std::string> group_by;
  // Metrics to aggregate (mean ± std), in order; may include "seconds". Empty: every metric
  // the runs returned with a number in some run, in order of first appearance.
  std::vector<std::string> columns;
  std::vector<SourceLocation> column_locations;  // parallel to `columns`
  std::vector<ReferenceRow> reference;
};

struct ExperimentConfig {
  std::string file;  // path as given, used in messages
  std::string text;  // the file's bytes, copied to DIR/experiment.yaml
  std::string name;  // [A-Za-z0-9_.-]+, the default results folder is results/<name>
  std::string description;
  const ExperimentKind* kind = nullptr;  // points into the kinds passed to the parser
  std::vector<FixedSetting> settings;
  std::vector<GridAxis> grid;  // empty: a single run
  TableSpec table;
};

// Parses `text`; `file` names it in messages. `kinds` must outlive the result (it keeps a
// pointer to the chosen kind). Throws ConfigError for bad input and LTLDMP_DEMAND (abort) when a
// kind itself is malformed (ValidateKinds).
ExperimentConfig ParseExperimentConfig(const std::string& text, const std::string& file,
                                       const std::vector<ExperimentKind>& kinds);

// Reads and parses the file at `path`; throws ConfigError also when it cannot be read.
ExperimentConfig LoadExperimentConfig(const std::filesystem::path& path,
                                      const std::vector<ExperimentKind>& kinds);

}  // namespace ltldmp::experiments::runner
