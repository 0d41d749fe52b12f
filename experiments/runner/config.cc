#include "experiments/runner/config.h"

#include <limits>

#include "experiments/runner/yaml_input.h"

namespace ltldmp::experiments::runner {
namespace {

// A sweep larger than this is a typo (count: 10000000), not an experiment; refusing it early
// beats running out of memory while expanding the grid.
constexpr std::int64_t kMaxRuns = 1000000;

const std::vector<std::string> kTopLevelKeys = {"name",     "description", "kind",
                                                "settings", "grid",        "table"};
const std::vector<std::string> kTableKeys = {"group_by", "columns", "reference"};

// A YAML value that is a setting's value: errors name "setting 'x'", field "settings.x".
FieldAt SettingPlace(const SettingSpec& spec, const SourceLocation& at) {
  return FieldAt{at, "settings." + spec.name, "setting '" + spec.name + "'"};
}

class Parser {
 public:
  Parser(std::string file, const std::vector<ExperimentKind>& kinds)
      : file_(std::move(file)), kinds_(kinds) {}

  ExperimentConfig Parse(const std::string& text);

 private:
  // A list of names, each once.
  std::vector<std::pair<std::string, SourceLocation>> NameList(const YamlValue& value) const;

  const ExperimentKind& ParseKind(const YamlEntry& entry) const;
  // The setting `name` of the kind; `section` (settings, grid, ...) is named in the error.
  const SettingSpec& SpecOf(const std::string& name, const FieldAt& where,
                            const std::string& section) const;
  std::vector<FixedSetting> ParseSettings(const YamlEntry& entry) const;
  std::vector<GridAxis> ParseGrid(const YamlEntry& entry,
                                  const std::vector<FixedSetting>& settings) const;
  GridAxis ParseAxis(const YamlEntry& entry) const;
  TableSpec ParseTable(const YamlEntry& entry, const std::vector<GridAxis>& grid) const;
  ReferenceRow ParseReferenceRow(const YamlValue& value, const TableSpec& table) const;

  std::string file_;
  const std::vector<ExperimentKind>& kinds_;
  const ExperimentKind* kind_ = nullptr;
};

std::vector<std::pair<std::string, SourceLocation>> Parser::NameList(const YamlValue& value) const {
  std::vector<std::pair<std::string, SourceLocation>> names;
  for (const YamlValue& item : ListItems(value, "a list of names, e.g. [a, b]")) {
    // Items are named by the list: "table.columns: expected a name".
    const FieldAt place{item.place.at, item.place.field, value.place.Name()};
    const std::string name = ReadScalar(YamlValue{item.node, place}, "a name");
    for (const auto& [previous, first] : names) {
      if (previous == name) {
        place.Reject("each name once",
                     Quote(name) + " again (first at " + LineAndColumn(first) + ")");
      }
    }
    names.emplace_back(name, place.at);
  }
  return names;
}

const ExperimentKind& Parser::ParseKind(const YamlEntry& entry) const {
  std::vector<std::string> names;
  for (const ExperimentKind& kind : kinds_) names.push_back(kind.name);
  const std::string expected =
      names.empty() ? "a registered kind (none are registered)" : "one of " + JoinNames(names);
  const std::string name = ReadScalar(entry.value, expected);
  const ExperimentKind* kind = FindKind(kinds_, name);
  if (kind == nullptr) {
    ThrowConfigError(entry.value.place.at, "unknown experiment kind", expected, Quote(name),
                     "kind");
  }
  return *kind;
}

const SettingSpec& Parser::SpecOf(const std::string& name, const FieldAt& where,
                                  const std::string& section) const {
  const SettingSpec* spec = FindSetting(*kind_, name);
  if (spec == nullptr) {
    std::vector<std::string> names;
    for (const SettingSpec& setting : kind_->settings) names.push_back(setting.name);
    ThrowConfigError(
        where.at, "unknown setting of kind '" + kind_->name + "' in " + section,
        names.empty() ? "no settings (the kind has none)" : "one of " + JoinNames(names),
        Quote(name), where.field);
  }
  return *spec;
}

std::vector<FixedSetting> Parser::ParseSettings(const YamlEntry& entry) const {
  std::vector<FixedSetting> settings;
  const YamlMap map(entry.value, "a map of setting: value");
  for (const YamlEntry& item : map.entries()) {
    const SettingSpec& spec =
        SpecOf(item.key, FieldAt{item.key_at, item.value.place.field, ""}, "settings");
    const SourceLocation at = item.value.place.at;
    const std::string text = ReadScalar(YamlValue{item.value.node, SettingPlace(spec, at)},
                                        std::string("a single ") + SettingTypeName(spec.type) +
                                            " value (lists of values belong under grid)");
    settings.push_back(FixedSetting{
        spec.name, LocatedValue{ParseSettingValue(spec, text, IsPlain(item.value), at), at},
        item.key_at});
  }
  return settings;
}

GridAxis Parser::ParseAxis(const YamlEntry& entry) const {
  const SettingSpec& spec =
      SpecOf(entry.key, FieldAt{entry.key_at, entry.value.place.field, ""}, "grid");
  const std::string what = "grid setting '" + spec.name + "'";
  const FieldAt place{entry.value.place.at, entry.value.place.field, what};
  const YamlValue value{entry.value.node, place};
  const std::string expected_values = spec.type == SettingType::kInt
                                          ? "a non-empty list of values or {from: A, count: N}"
                                          : "a non-empty list of values";
  GridAxis axis{spec.name, entry.key_at, {}};
  if (value.node.IsSequence()) {
    for (const YamlValue& item : ListItems(value, expected_values)) {
      const YamlValue named{item.node, FieldAt{item.place.at, item.place.field, what}};
      const std::string text = ReadScalar(named, "a single value");
      axis.values.push_back(
          LocatedValue{ParseSettingValue(spec, text, IsPlain(item), item.place.at), item.place.at});
    }
  } else if (value.node.IsMap() && spec.type == SettingType::kInt) {
    const YamlMap range(value, "{from: A, count: N}");
    range.AllowOnly({"from", "count"});
    std::int64_t bounds[2] = {0, 0};
    const char* keys[2] = {"from", "count"};
    for (int k = 0; k < 2; ++k) {
      const YamlEntry* found = range.Find(keys[k]);
      if (found == nullptr)
        place.Reject("{from: A, count: N}", std::string("no '") + keys[k] + "'");
      // `from` and `count` are not settings: their own names in messages.
      const YamlValue bound{
          found->value.node,
          FieldAt{found->value.place.at, found->value.place.field, what + " " + keys[k]}};
      bounds[k] = ReadInteger(bound, IntegerRange{});
    }
    const auto& [from, count] = bounds;
    if (count < 1 || count > kMaxRuns) {
      ThrowConfigError(place.at, what + " count", "1 <= count <= " + std::to_string(kMaxRuns),
                       std::to_string(count), place.field + ".count");
    }
    if (from > std::numeric_limits<std::int64_t>::max() - (count - 1)) {
      place.Reject("from + count - 1 to fit in a 64-bit integer",
                   "from " + std::to_string(from) + ", count " + std::to_string(count));
    }
    for (std::int64_t i = 0; i < count; ++i) {
      // Through ParseSettingValue so that the range and the choices, if any, are checked for
      // every value.
      const std::string text = std::to_string(from + i);
      axis.values.push_back(LocatedValue{ParseSettingValue(spec, text, true, place.at), place.at});
    }
  } else {
    place.Reject(expected_values, Describe(value.node));
  }
  if (axis.values.empty()) place.Reject(expected_values, "an empty list");
  for (size_t i = 0; i < axis.values.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      const std::string text = FormatSettingValue(axis.values[i].value);
      if (text == FormatSettingValue(axis.values[j].value)) {
        // Two equal values would be two runs with the same id and result file.
        ThrowConfigError(
            axis.values[i].location, what, "distinct values",
            Quote(text) + " again (first at " + LineAndColumn(axis.values[j].location) + ")",
            place.field);
      }
    }
  }
  return axis;
}

std::vector<GridAxis> Parser::ParseGrid(const YamlEntry& entry,
                                        const std::vector<FixedSetting>& settings) const {
  const YamlMap map(entry.value, "a map of setting: [values]");
  if (map.entries().empty()) {
    entry.value.place.Reject(
        "at least one setting with a list of values (omit grid for a single run)", "an empty map");
  }
  std::vector<GridAxis> grid;
  std::int64_t runs = 1;
  for (const YamlEntry& item : map.entries()) {
    for (const FixedSetting& fixed : settings) {
      if (fixed.name == item.key) {
        ThrowConfigError(item.key_at, "setting '" + item.key + "'",
                         "each setting in settings or in grid, not both",
                         "it in both (in settings at " + LineAndColumn(fixed.key_location) + ")",
                         item.value.place.field);
      }
    }
    grid.push_back(ParseAxis(item));
    runs *= static_cast<std::int64_t>(grid.back().values.size());
    if (runs > kMaxRuns) {
      ThrowConfigError(item.key_at, "grid", "at most " + std::to_string(kMaxRuns) + " runs", "more",
                       "grid");
    }
  }
  return grid;
}

ReferenceRow Parser::ParseReferenceRow(const YamlValue& value, const TableSpec& table) const {
  const SourceLocation at = value.place.at;
  ReferenceRow row{at, std::vector<std::string>(table.group_by.size()), {}};
  std::vector<bool> given(table.group_by.size(), false);
  std::vector<std::string> allowed = table.group_by;
  allowed.insert(allowed.end(), table.columns.begin(), table.columns.end());
  const std::string what = "table.reference entry";
  const FieldAt place{at, value.place.field, what};
  const YamlMap map(YamlValue{value.node, place}, "a map of group_by settings and column values");
  for (const YamlEntry& item : map.entries()) {
    size_t group = 0;
    while (group < table.group_by.size() && table.group_by[group] != item.key) ++group;
    const SourceLocation item_at = item.value.place.at;
    if (group < table.group_by.size()) {
      const SettingSpec& spec = *FindSetting(*kind_, item.key);
      const std::string text = ReadScalar(
          YamlValue{item.value.node, FieldAt{item_at, item.value.place.field,
                                             "table.reference setting '" + item.key + "'"}},
          std::string("a ") + SettingTypeName(spec.type));
      row.group_values[group] =
          FormatSettingValue(ParseSettingValue(spec, text, IsPlain(item.value), item_at));
      given[group] = true;
      continue;
    }
    bool column = false;
    for (const std::string& name : table.columns) column = column || name == item.key;
    if (!column) {
      ThrowConfigError(item.key_at, "unknown key in " + what,
                       table.columns.empty()
                           ? "a group_by setting (" + JoinNames(table.group_by) +
                                 "); reference values need table.columns to name their column"
                           : "a group_by setting or a table column (" + JoinNames(allowed) + ")",
                       Quote(item.key), item.value.place.field);
    }
    row.values.emplace_back(
        item.key,
        ReadScalar(YamlValue{item.value.node, FieldAt{item_at, item.value.place.field,
                                                      "table.reference value '" + item.key + "'"}},
                   "a number or text"));
  }
  for (size_t g = 0; g < given.size(); ++g) {
    if (!given[g]) {
      place.Reject("a value for every group_by setting (" + JoinNames(table.group_by) + ")",
                   "no '" + table.group_by[g] + "'");
    }
  }
  return row;
}

TableSpec Parser::ParseTable(const YamlEntry& entry, const std::vector<GridAxis>& grid) const {
  TableSpec table;
  for (const GridAxis& axis : grid) table.group_by.push_back(axis.name);
  const YamlMap map(entry.value, "a map with group_by, columns, reference");
  map.AllowOnly(kTableKeys);
  const YamlEntry* reference = nullptr;
  for (const YamlEntry& item : map.entries()) {
    if (item.key == "group_by") {
      table.group_by.clear();
      for (const auto& [name, at] : NameList(item.value)) {
        table.group_by.push_back(
            SpecOf(name, FieldAt{at, item.value.place.field, ""}, "table.group_by").name);
      }
    } else if (item.key == "columns") {
      const FieldAt place{item.value.place.at, item.value.place.field, ""};
      for (const auto& [name, at] : NameList(item.value)) {
        const FieldAt column_place{at, place.field, ""};
        const bool is_setting = FindSetting(*kind_, name) != nullptr;
        if (name != kSecondsColumn && (is_setting || IsReservedColumn(name))) {
          column_place.Reject(
              "a metric of the runs or 'seconds'",
              Quote(name) + (is_setting ? " (a setting; group by it instead)" : ""));
        }
        if (!kind_->metrics.empty() && name != kSecondsColumn) {
          bool declared = false;
          for (const std::string& metric : kind_->metrics) declared = declared || metric == name;
          if (!declared) {
            column_place.Reject("a metric of kind '" + kind_->name + "' (" +
                                    JoinNames(kind_->metrics) + ") or 'seconds'",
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
    for (const YamlValue& item :
         ListItems(reference->value, "a list of maps, e.g. [{task: avoid, loss: 0.03}]")) {
      ReferenceRow row = ParseReferenceRow(item, table);
      for (const ReferenceRow& previous : table.reference) {
        if (previous.group_values == row.group_values) {
          ThrowConfigError(row.location, "table.reference", "one entry per group",
                           "a second entry for the group of " + LineAndColumn(previous.location),
                           item.place.field);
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
  const YamlValue document = LoadYamlDocument(text, file_, "experiment file");
  const FieldAt& start = document.place;
  const YamlMap top(document, "a map with keys " + JoinNames(kTopLevelKeys));
  top.AllowOnly(kTopLevelKeys);

  ExperimentConfig config;
  config.file = file_;
  config.text = text;
  const YamlEntry* name = top.Find("name");
  if (name == nullptr) start.Reject("a 'name' (it names the results folder)", "none");
  config.name = ReadScalar(name->value, "a name of letters, digits, '_', '-', '.'");
  if (!IsFileSafeName(config.name)) {
    name->value.place.Reject(
        "letters, digits, '_', '-', '.' and no leading '.' (it names the results folder)",
        Quote(config.name));
  }
  if (const YamlEntry* description = top.Find("description")) {
    config.description = ReadScalar(description->value, "text");
  }
  const YamlEntry* kind = top.Find("kind");
  if (kind == nullptr) {
    std::vector<std::string> names;
    for (const ExperimentKind& k : kinds_) names.push_back(k.name);
    start.Reject("a 'kind' (one of " + JoinNames(names) + ")", "none");
  }
  kind_ = &ParseKind(*kind);
  config.kind = kind_;
  if (const YamlEntry* settings = top.Find("settings")) config.settings = ParseSettings(*settings);
  if (const YamlEntry* grid = top.Find("grid")) config.grid = ParseGrid(*grid, config.settings);
  if (const YamlEntry* table = top.Find("table")) {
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
  return ParseExperimentConfig(ReadYamlFile(path.string(), "experiment file"), path.string(),
                               kinds);
}

}  // namespace ltldmp::experiments::runner
