#include "experiments/runner/settings.h"

#include <cmath>
#include <stdexcept>

#include "base/check.h"
#include "base/format_number.h"

namespace ltldmp::experiments::runner {
namespace {

const char* GetterName(SettingType type) {
  switch (type) {
    case SettingType::kInt:
      return "GetInt";
    case SettingType::kDouble:
      return "GetDouble";
    case SettingType::kString:
      return "GetString";
    case SettingType::kBool:
      return "GetBool";
  }
  return "?";
}

}  // namespace

const char* SettingTypeName(SettingType type) {
  switch (type) {
    case SettingType::kInt:
      return "int";
    case SettingType::kDouble:
      return "double";
    case SettingType::kString:
      return "string";
    case SettingType::kBool:
      return "bool";
  }
  return "?";
}

std::string FormatSettingValue(const SettingValue& value) {
  if (const auto* i = std::get_if<std::int64_t>(&value)) return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&value)) return base::FormatShortest(*d);
  if (const auto* s = std::get_if<std::string>(&value)) return *s;
  return std::get<bool>(value) ? "true" : "false";
}

SettingValue ParseSettingValue(const SettingSpec& spec, const std::string& text, bool plain,
                               const SourceLocation& where) {
  const FieldAt place{where, "settings." + spec.name, "setting '" + spec.name + "'"};
  SettingValue value;
  switch (spec.type) {
    case SettingType::kInt:
      value = ParseIntegerText(text, plain, IntegerRange{}, place);
      break;
    case SettingType::kDouble:
      // inf and nan are refused: a setting that is not finite is a typo far more often than
      // an intention, and it would poison every mean in the table.
      value = ParseNumberText(text, plain, NumberRange{}, place);
      break;
    case SettingType::kString:
      value = text;
      break;
    case SettingType::kBool:
      value = ParseBoolText(text, plain, place);
      break;
  }
  if (!spec.choices.empty()) {
    // Compare canonical texts so "0.50" matches the choice "0.5".
    const std::string canonical = FormatSettingValue(value);
    bool allowed = false;
    for (const std::string& choice : spec.choices) {
      SettingSpec unrestricted = spec;
      unrestricted.choices.clear();
      const SettingValue choice_value =
          ParseSettingValue(unrestricted, choice, true, SourceLocation{"", 0, 0, "a choice"});
      if (FormatSettingValue(choice_value) == canonical) allowed = true;
    }
    if (!allowed) place.Reject("one of " + JoinNames(spec.choices), Quote(text));
  }
  return value;
}

Settings::Settings(std::vector<Entry> entries) : entries_(std::move(entries)) {}

const Settings::Entry& Settings::Find(const std::string& name) const {
  for (const Entry& entry : entries_) {
    if (entry.name == name) return entry;
  }
  std::string known;
  for (const Entry& entry : entries_) known += (known.empty() ? "" : ", ") + entry.name;
  // The kind's code asked for a name it did not declare: a bug in the kind, not in the file.
  LTLDMP_DEMAND_MSG(false, "the experiment kind asked for setting '" + name +
                               "', which it does not declare (its settings: " + known + ")");
  return entries_.front();  // not reached
}

const Settings::Entry& Settings::FindTyped(const std::string& name, SettingType type,
                                           const char* getter) const {
  const Entry& entry = Find(name);
  LTLDMP_DEMAND_MSG(entry.type == type,
                    entry.location.ToString() + ": setting '" + name + "' is declared " +
                        SettingTypeName(entry.type) +
                        " by its experiment kind, which read it with the wrong getter: " +
                        "expected " + GetterName(entry.type) + ", got " + getter);
  return entry;
}

std::int64_t Settings::GetInt(const std::string& name) const {
  return std::get<std::int64_t>(FindTyped(name, SettingType::kInt, "GetInt").value);
}

double Settings::GetDouble(const std::string& name) const {
  return std::get<double>(FindTyped(name, SettingType::kDouble, "GetDouble").value);
}

const std::string& Settings::GetString(const std::string& name) const {
  return std::get<std::string>(FindTyped(name, SettingType::kString, "GetString").value);
}

bool Settings::GetBool(const std::string& name) const {
  return std::get<bool>(FindTyped(name, SettingType::kBool, "GetBool").value);
}

std::string Settings::Text(const std::string& name) const {
  return FormatSettingValue(Find(name).value);
}

const SourceLocation& Settings::Location(const std::string& name) const {
  return Find(name).location;
}

void Settings::RequireIn(const std::string& name, const IntegerRange& range) const {
  const std::int64_t value = GetInt(name);
  if (value < range.minimum || value > range.maximum) Reject(name, range.Describe());
}

void Settings::RequireIn(const std::string& name, const NumberRange& range) const {
  if (!range.Contains(GetDouble(name))) Reject(name, range.Describe());
}

void Settings::Reject(const std::string& name, const std::string& expected) const {
  const Entry& entry = Find(name);
  ThrowConfigError(entry.location, "setting '" + name + "'", expected,
                   Quote(FormatSettingValue(entry.value)), "settings." + name);
}

}  // namespace ltldmp::experiments::runner
