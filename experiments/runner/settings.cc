#include "experiments/runner/settings.h"

#include <charconv>
#include <limits>
#include <stdexcept>
#include <system_error>

#include "base/parse_number.h"
#include "base/quote.h"

namespace ltldmp::experiments::runner {
namespace {

std::string JoinChoices(const std::vector<std::string>& choices) {
  std::string text;
  for (const std::string& choice : choices) text += (text.empty() ? "" : ", ") + choice;
  return text;
}

// The YAML 1.2 core schema Booleans; "yes"/"on" (YAML 1.1) are rejected as ambiguous.
bool ParseBool(const std::string& text, bool* value) {
  if (text == "true" || text == "True" || text == "TRUE") {
    *value = true;
    return true;
  }
  if (text == "false" || text == "False" || text == "FALSE") {
    *value = false;
    return true;
  }
  return false;
}

std::string Got(const std::string& text, bool plain) {
  if (plain) return base::Quote(text);
  return "the quoted string " + base::Quote(text) +
         " (write numbers and true/false without quotes)";
}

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
  if (const auto* d = std::get_if<double>(&value)) {
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof(buffer), *d);
    return std::string(buffer, result.ptr);
  }
  if (const auto* s = std::get_if<std::string>(&value)) return *s;
  return std::get<bool>(value) ? "true" : "false";
}

SettingValue ParseSettingValue(const SettingSpec& spec, const std::string& text, bool plain,
                               const SourceLocation& where) {
  const std::string what = "setting '" + spec.name + "'";
  SettingValue value;
  switch (spec.type) {
    case SettingType::kInt: {
      std::int64_t parsed = 0;
      if (!plain || !base::ParseInteger(text, std::numeric_limits<std::int64_t>::min(),
                                        std::numeric_limits<std::int64_t>::max(), &parsed)
                         .empty()) {
        ThrowConfigError(where, what, "an integer", Got(text, plain));
      }
      value = parsed;
      break;
    }
    case SettingType::kDouble: {
      double parsed = 0;
      if (!plain) ThrowConfigError(where, what, "a number", Got(text, plain));
      // inf and nan are refused: a setting that is not finite is a typo far more often than
      // an intention, and it would poison every mean in the table.
      const std::string problem = base::ParseFiniteNumber(text, &parsed);
      if (!problem.empty()) throw ConfigError(where.ToString() + ": " + what + ": " + problem);
      value = parsed;
      break;
    }
    case SettingType::kString:
      value = text;
      break;
    case SettingType::kBool: {
      bool parsed = false;
      if (!plain || !ParseBool(text, &parsed)) {
        ThrowConfigError(where, what, "true or false", Got(text, plain));
      }
      value = parsed;
      break;
    }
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
    if (!allowed)
      ThrowConfigError(where, what, "one of " + JoinChoices(spec.choices), base::Quote(text));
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
  throw std::logic_error("the experiment kind asked for setting '" + name +
                         "', which it does not declare (its settings: " + known + ")");
}

const Settings::Entry& Settings::FindTyped(const std::string& name, SettingType type,
                                           const char* getter) const {
  const Entry& entry = Find(name);
  if (entry.type != type) {
    throw std::logic_error(entry.location.ToString() + ": setting '" + name + "' is declared " +
                           SettingTypeName(entry.type) +
                           " by its experiment kind, which read it with the wrong getter: " +
                           "expected " + GetterName(entry.type) + ", got " + getter);
  }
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

void Settings::Reject(const std::string& name, const std::string& expected) const {
  const Entry& entry = Find(name);
  ThrowConfigError(entry.location, "setting '" + name + "'", expected,
                   base::Quote(FormatSettingValue(entry.value)));
}

}  // namespace ltldmp::experiments::runner
