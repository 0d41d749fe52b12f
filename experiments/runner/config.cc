#include "experiments/runner/config.h"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

namespace ltldmp::experiments::runner {
namespace {

// A sweep larger than this is a typo (count: 10000000), not an experiment; refusing it early
// beats running out of memory while expanding the grid.
constexpr std::int64_t kMaxRuns = 1000000;

const std::vector<std::string> kTopLevelKeys = {"name",     "description", "kind",
                                                "settings", "grid",        "table"};
const std::vector<std::string> kTableKeys = {"group_by", "columns", "reference"};

std::string Join(const std::vector<std::string>& items) {
  std::string text;
  for (const std::string& item : items) text += (text.empty() ? "" : ", ") + item;
  return text;
}

std::string Position(const SourceLocation& location) {
  return "line " + std::to_string(location.line) + ", column " + std::to_string(location.column);
}

// One key: value pair of a YAML map, with where each part is.
struct Entry {
  std::string key;
  YAML::Node value;
  SourceLocation key_at;
  // Where the value is; for an empty value (`key:`) yaml-cpp marks the next token, so the
  // key's place is used instead.
  SourceLocation value_at;
};

class Parser {
 public:
  Parser(std::string file, const std::vector<ExperimentKind>& kinds)
      : file_(std::move(file)), kinds_(kinds) {}

  ExperimentConfig Parse(const std::string& text);

 private:
  SourceLocation At(const YAML::Node& node) const {
    const YAML::Mark mark = node.Mark();
    if (mark.is_null()) return SourceLocation{file_, 1, 1, ""};
    return SourceLocation{file_, mark.line + 1, mark.column + 1, ""};
  }

  static std::string Describe(const YAML::Node& node) {
    switch (node.Type()) {
      case YAML::NodeType::Scalar:
        return Quote(node.Scalar());
      case YAML::NodeType::Sequence:
        return node.size() == 0 ? "an empty list" : "a list";
      case YAML::NodeType::Map:
        return node.size() == 0 ? "an empty map" : "a map";
      default:
        return "nothing";
    }
  }

  // The entries of `node`, which must be a map with scalar keys, each key once.
  std::vector<Entry> MapEntries(const YAML::Node& node, const SourceLocation& where,
                                const std::string& what, const std::string& expected) const;
  // Throws for the first key not in `allowed`.
  void CheckKeys(const std::vector<Entry>& entries, const std::vector<std::string>& allowed,
                 const std::string& what) const;
  // The value of `entry`, which must be a scalar.
  std::string ScalarOf(const Entry& entry, const std::string& what,
                       const std::string& expected) const;
  // A list of names, each once.
  std::vector<std::pair<std::string, SourceLocation>> NameList(const Entry& entry,
                                                               const std::string& what) const;

  const ExperimentKind& ParseKind(const Entry& entry) const;
  // The setting `name` of the kind; `section` (settings, grid, ...) is named in the error.
  const SettingSpec& SpecOf(const std::string& name, const SourceLocation& where,
                            const std::string& section) const;
  std::vector<FixedSetting> ParseSettings(const Entry& entry) const;
  std::vector<GridAxis> ParseGrid(const Entry& entry,
                                  const std::vector<FixedSetting>& settings) const;
  GridAxis ParseAxis(const Entry& entry) const;
  TableSpec ParseTable(const Entry& entry, const std::vector<GridAxis>& grid) const;
  ReferenceRow ParseReferenceRow(const YAML::Node& node, const TableSpec& table) const;

  std::string file_;
  const std::vector<ExperimentKind>& kinds_;
  const ExperimentKind* kind_ = nullptr;
};

std::vector<Entry> Parser::MapEntries(const YAML::Node& node, const SourceLocation& where,
                                      const std::string& what, const std::string& expected) const {
  if (!node.IsMap()) ThrowConfigError(where, what, expected, Describe(node));
  std::vector<Entry> entries;
  std::map<std::string, SourceLocation> seen;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const SourceLocation key_at = At(it->first);
    if (!it->first.IsScalar()) {
      ThrowConfigError(key_at, what, "a name as key", Describe(it->first));
    }
    const std::string key = it->first.Scalar();
    // yaml-cpp keeps both entries of a duplicated key; YAML forbids it and the second would
    // silently win or lose depending on the reader, so it is an error here.
    const auto [previous, inserted] = seen.emplace(key, key_at);
    if (!inserted) {
      ThrowConfigError(key_at, what, "each key once",
                       Quote(key) + " again (first at " + Position(previous->second) + ")");
    }
    const SourceLocation value_at = it->second.IsNull() ? key_at : At(it->second);
    entries.push_back(Entry{key, it->second, key_at, value_at});
  }
  return entries;
}

void Parser::CheckKeys(const std::vector<Entry>& entries, const std::vector<std::string>& allowed,
                       const std::string& what) const {
  for (const Entry& entry : entries) {
    bool known = false;
    for (const std::string& key : allowed) known = known || key == entry.key;
    if (!known) ThrowConfigError(entry.key_at, what, "one of " + Join(allowed), Quote(entry.key));
  }
}

std::string Parser::ScalarOf(const Entry& entry, const std::string& what,
                             const std::string& expected) const {
  if (!entry.value.IsScalar())
    ThrowConfigError(entry.value_at, what, expected, Describe(entry.value));
  return entry.value.Scalar();
}

std::vector<std::pair<std::string, SourceLocation>> Parser::NameList(
    const Entry& entry, const std::string& what) const {
  if (!entry.value.IsSequence()) {
    ThrowConfigError(entry.value_at, what, "a list of names, e.g. [a, b]", Describe(entry.value));
  }
  std::vector<std::pair<std::string, SourceLocation>> names;
  for (const YAML::Node& item : entry.value) {
    const SourceLocation at = At(item);
    if (!item.IsScalar()) ThrowConfigError(at, what, "a name", Describe(item));
    for (const auto& [name, first] : names) {
      if (name == item.Scalar()) {
        ThrowConfigError(at, what, "each name once",
                         Quote(name) + " again (first at " + Position(first) + ")");
      }
    }
    names.emplace_back(item.Scalar(), at);
  }
  return names;
}

const ExperimentKind& Parser::ParseKind(const Entry& entry) const {
  std::vector<std::string> names;
  for (const ExperimentKind& kind : kinds_) names.push_back(kind.name);
  const std::string expected =
      names.empty() ? "a registered kind (none are registered)" : "one of " + Join(names);
  const std::string name = ScalarOf(entry, "kind", expected);
  const ExperimentKind* kind = FindKind(kinds_, name);
  if (kind == nullptr)
    ThrowConfigError(entry.value_at, "unknown experiment kind", expected, Quote(name));
  return *kind;
}

const SettingSpec& Parser::SpecOf(const std::string& name, const SourceLocation& where,
                                  const std::string& section) const {
  const SettingSpec* spec = FindSetting(*kind_, name);
  if (spec == nullptr) {
    std::vector<std::string> names;
    for (const SettingSpec& setting : kind_->settings) names.push_back(setting.name);
    ThrowConfigError(where, "unknown setting of kind '" + kind_->name + "' in " + section,
                     names.empty() ? "no settings (the kind has none)" : "one of " + Join(names),
                     Quote(name));
  }
  return *spec;
}

std::vector<FixedSetting> Parser::ParseSettings(const Entry& entry) const {
  std::vector<FixedSetting> settings;
  for (const Entry& item :
       MapEntries(entry.value, entry.value_at, "settings", "a map of setting: value")) {
    const SettingSpec& spec = SpecOf(item.key, item.key_at, "settings");
    const std::string text = ScalarOf(item, "setting '" + spec.name + "'",
                                      std::string("a single ") + SettingTypeName(spec.type) +
                                          " value (lists of values belong under grid)");
    // Plain (unquoted) scalars carry yaml-cpp's non-specific tag "?".
    const bool plain = item.value.Tag() == "?";
    settings.push_back(FixedSetting{
        spec.name, LocatedValue{ParseSettingValue(spec, text, plain, item.value_at), item.value_at},
        item.key_at});
  }
  return settings;
}

GridAxis Parser::ParseAxis(const Entry& entry) const {
  const SettingSpec& spec = SpecOf(entry.key, entry.key_at, "grid");
  const std::string what = "grid setting '" + spec.name + "'";
  const std::string expected_values = spec.type == SettingType::kInt
                                          ? "a non-empty list of values or {from: A, count: N}"
                                          : "a non-empty list of values";
  GridAxis axis{spec.name, entry.key_at, {}};
  if (entry.value.IsSequence()) {
    for (const YAML::Node& item : entry.value) {
      const SourceLocation at = At(item);
      if (!item.IsScalar()) ThrowConfigError(at, what, "a single value", Describe(item));
      axis.values.push_back(
          LocatedValue{ParseSettingValue(spec, item.Scalar(), item.Tag() == "?", at), at});
    }
  } else if (entry.value.IsMap() && spec.type == SettingType::kInt) {
    const std::vector<Entry> range =
        MapEntries(entry.value, entry.value_at, what, "{from: A, count: N}");
    CheckKeys(range, {"from", "count"}, "unknown key in " + what);
    std::int64_t bounds[2] = {0, 0};
    const char* keys[2] = {"from", "count"};
    for (int k = 0; k < 2; ++k) {
      const Entry* found = nullptr;
      for (const Entry& item : range) found = item.key == keys[k] ? &item : found;
      if (found == nullptr) {
        ThrowConfigError(entry.value_at, what, "{from: A, count: N}",
                         std::string("no '") + keys[k] + "'");
      }
      const std::string text = ScalarOf(*found, what + " " + keys[k], "an integer");
      try {
        const SettingSpec integer{keys[k], SettingType::kInt, "0", "", {}};
        bounds[k] = std::get<std::int64_t>(
            ParseSettingValue(integer, text, found->value.Tag() == "?", found->value_at));
      } catch (const ConfigError&) {
        // Reworded: `from` and `count` are not settings.
        ThrowConfigError(found->value_at, what + " " + keys[k], "an integer", Quote(text));
      }
    }
    const auto& [from, count] = bounds;
    if (count < 1 || count > kMaxRuns) {
      ThrowConfigError(entry.value_at, what + " count", "1 <= count <= " + std::to_string(kMaxRuns),
                       std::to_string(count));
    }
    if (from > std::numeric_limits<std::int64_t>::max() - (count - 1)) {
      ThrowConfigError(entry.value_at, what, "from + count - 1 to fit in a 64-bit integer",
                       "from " + std::to_string(from) + ", count " + std::to_string(count));
    }
    for (std::int64_t i = 0; i < count; ++i) {
      // Through ParseSettingValue so that the choices, if any, are checked for every value.
      const std::string text = std::to_string(from + i);
      axis.values.push_back(
          LocatedValue{ParseSettingValue(spec, text, true, entry.value_at), entry.value_at});
    }
  } else {
    ThrowConfigError(entry.value_at, what, expected_values, Describe(entry.value));
  }
  if (axis.values.empty()) ThrowConfigError(entry.value_at, what, expected_values, "an empty list");
  for (size_t i = 0; i < axis.values.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      const std::string text = FormatSettingValue(axis.values[i].value);
      if (text == FormatSettingValue(axis.values[j].value)) {
        // Two equal values would be two runs with the same id and result file.
        ThrowConfigError(
            axis.values[i].location, what, "distinct values",
            Quote(text) + " again (first at " + Position(axis.values[j].location) + ")");
      }
    }
  }
  return axis;
}

std::vector<GridAxis> Parser::ParseGrid(const Entry& entry,
                                        const std::vector<FixedSetting>& settings) const {
  const std::vector<Entry> entries =
      MapEntries(entry.value, entry.value_at, "grid", "a map of setting: [values]");
  if (entries.empty()) {
    ThrowConfigError(entry.value_at, "grid",
                     "at least one setting with a list of values (omit grid for a single run)",
                     "an empty map");
  }
  std::vector<GridAxis> grid;
  std::int64_t runs = 1;
  for (const Entry& item : entries) {
    for (const FixedSetting& fixed : settings) {
      if (fixed.name == item.key) {
        ThrowConfigError(item.key_at, "setting '" + item.key + "'",
                         "each setting in settings or in grid, not both",
                         "it in both (in settings at " + Position(fixed.key_location) + ")");
      }
    }
    grid.push_back(ParseAxis(item));
    runs *= static_cast<std::int64_t>(grid.back().values.size());
    if (runs > kMaxRuns) {
      ThrowConfigError(item.key_at, "grid", "at most " + std::to_string(kMaxRuns) + " runs",
                       "more");
    }
  }
  return grid;
}

ReferenceRow Parser::ParseReferenceRow(const YAML::Node& node, const TableSpec& table) const {
  const SourceLocation at = At(node);
  ReferenceRow row{at, std::vector<std::string>(table.group_by.size()), {}};
  std::vector<bool> given(table.group_by.size(), false);
  std::vector<std::string> allowed = table.group_by;
  allowed.insert(allowed.end(), table.columns.begin(), table.columns.end());
  const std::string what = "table.reference entry";
  for (const Entry& item :
       MapEntries(node, at, what, "a map of group_by settings and column values")) {
    size_t group = 0;
    while (group < table.group_by.size() && table.group_by[group] != item.key) ++group;
    if (group < table.group_by.size()) {
      const SettingSpec& spec = *FindSetting(*kind_, item.key);
      const std::string text = ScalarOf(item, "table.reference setting '" + item.key + "'",
                                        std::string("a ") + SettingTypeName(spec.type));
      row.group_values[group] =
          FormatSettingValue(ParseSettingValue(spec, text, item.value.Tag() == "?", item.value_at));
      given[group] = true;
      continue;
    }
    bool column = false;
    for (const std::string& name : table.columns) column = column || name == item.key;
    if (!column) {
      ThrowConfigError(item.key_at, "unknown key in " + what,
                       table.columns.empty()
                           ? "a group_by setting (" + Join(table.group_by) +
                                 "); reference values need table.columns to name their column"
                           : "a group_by setting or a table column (" + Join(allowed) + ")",
                       Quote(item.key));
    }
    row.values.emplace_back(
        item.key, ScalarOf(item, "table.reference value '" + item.key + "'", "a number or text"));
  }
  for (size_t g = 0; g < given.size(); ++g) {
    if (!given[g]) {
      ThrowConfigError(at, what,
                       "a value for every group_by setting (" + Join(table.group_by) + ")",
                       "no '" + table.group_by[g] + "'");
    }
  }
  return row;
}

TableSpec Parser::ParseTable(const Entry& entry, const std::vector<GridAxis>& grid) const {
  TableSpec table;
  for (const GridAxis& axis : grid) table.group_by.push_back(axis.name);
  const std::vector<Entry> entries =
      MapEntries(entry.value, entry.value_at, "table", "a map with group_by, columns, reference");
  CheckKeys(entries, kTableKeys, "unknown key in table");
  const Entry* reference = nullptr;
  for (const Entry& item : entries) {
    if (item.key == "group_by") {
      table.group_by.clear();
      for (const auto& [name, at] : NameList(item, "table.group_by")) {
        table.group_by.push_back(SpecOf(name, at, "table.group_by").name);
      }
    } else if (item.key == "columns") {
      for (const auto& [name, at] : NameList(item, "table.columns")) {
        const bool is_setting = FindSetting(*kind_, name) != nullptr;
        if (name != kSecondsColumn && (is_setting || IsReservedColumn(name))) {
          ThrowConfigError(at, "table.columns", "a metric of the runs or 'seconds'",
                           Quote(name) + (is_setting ? " (a setting; group by it instead)" : ""));
        }
        if (!kind_->metrics.empty() && name != kSecondsColumn) {
          bool declared = false;
          for (const std::string& metric : kind_->metrics) declared = declared || metric == name;
          if (!declared) {
            ThrowConfigError(at, "table.columns",
                             "a metric of kind '" + kind_->name + "' (" + Join(kind_->metrics) +
                                 ") or 'seconds'",
                             Quote(name));
          }
        }
        table.columns.push_back(name);
        table.column_locations.push_back(at);
      }
    } else {
      reference = &item;
    }
  }
  // Parsed last: its keys are checked against group_by and columns wherever they appear.
  if (reference != nullptr) {
    if (!reference->value.IsSequence()) {
      ThrowConfigError(reference->value_at, "table.reference",
                       "a list of maps, e.g. [{task: avoid, loss: 0.03}]",
                       Describe(reference->value));
    }
    for (const YAML::Node& node : reference->value) {
      ReferenceRow row = ParseReferenceRow(node, table);
      for (const ReferenceRow& previous : table.reference) {
        if (previous.group_values == row.group_values) {
          ThrowConfigError(row.location, "table.reference", "one entry per group",
                           "a second entry for the group of " + Position(previous.location));
        }
      }
      table.reference.push_back(std::move(row));
    }
  }
  return table;
}

bool IsFileSafeName(const std::string& name) {
  if (name.empty() || name.front() == '.') return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

ExperimentConfig Parser::Parse(const std::string& text) {
  ValidateKinds(kinds_);
  std::vector<YAML::Node> documents;
  try {
    documents = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    const SourceLocation at = e.mark.is_null()
                                  ? SourceLocation{file_, 1, 1, ""}
                                  : SourceLocation{file_, e.mark.line + 1, e.mark.column + 1, ""};
    throw ConfigError(at.ToString() + ": invalid YAML: " + e.msg);
  }
  const SourceLocation start{file_, 1, 1, ""};
  const std::string expected_top = "a map with keys " + Join(kTopLevelKeys);
  if (documents.empty()) ThrowConfigError(start, "experiment file", expected_top, "an empty file");
  if (documents.size() > 1) {
    ThrowConfigError(At(documents[1]), "experiment file", "one YAML document",
                     std::to_string(documents.size()) + " documents");
  }
  const std::vector<Entry> entries =
      MapEntries(documents[0], start, "experiment file", expected_top);
  CheckKeys(entries, kTopLevelKeys, "unknown key at the top level");
  auto find = [&entries](const char* key) -> const Entry* {
    for (const Entry& entry : entries) {
      if (entry.key == key) return &entry;
    }
    return nullptr;
  };

  ExperimentConfig config;
  config.file = file_;
  config.text = text;
  const Entry* name = find("name");
  if (name == nullptr) {
    ThrowConfigError(start, "experiment file", "a 'name' (it names the results folder)", "none");
  }
  config.name = ScalarOf(*name, "name", "a name of letters, digits, '_', '-', '.'");
  if (!IsFileSafeName(config.name)) {
    ThrowConfigError(name->value_at, "name",
                     "letters, digits, '_', '-', '.' and no leading '.' (it names the results "
                     "folder)",
                     Quote(config.name));
  }
  if (const Entry* description = find("description")) {
    config.description = ScalarOf(*description, "description", "text");
  }
  const Entry* kind = find("kind");
  if (kind == nullptr) {
    std::vector<std::string> names;
    for (const ExperimentKind& k : kinds_) names.push_back(k.name);
    ThrowConfigError(start, "experiment file", "a 'kind' (one of " + Join(names) + ")", "none");
  }
  kind_ = &ParseKind(*kind);
  config.kind = kind_;
  if (const Entry* settings = find("settings")) config.settings = ParseSettings(*settings);
  if (const Entry* grid = find("grid")) config.grid = ParseGrid(*grid, config.settings);
  if (const Entry* table = find("table")) {
    config.table = ParseTable(*table, config.grid);
  } else {
    for (const GridAxis& axis : config.grid) config.table.group_by.push_back(axis.name);
  }
  return config;
}

}  // namespace

ExperimentConfig ParseExperimentConfig(const std::string& text, const std::string& file,
                                       const std::vector<ExperimentKind>& kinds) {
  return Parser(file, kinds).Parse(text);
}

ExperimentConfig LoadExperimentConfig(const std::filesystem::path& path,
                                      const std::vector<ExperimentKind>& kinds) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int error = errno;
    throw ConfigError(path.string() + ": cannot read the experiment file: expected a readable " +
                      "YAML file, got " + std::strerror(error));
  }
  std::ostringstream text;
  text << in.rdbuf();
  return ParseExperimentConfig(text.str(), path.string(), kinds);
}

}  // namespace ltldmp::experiments::runner
