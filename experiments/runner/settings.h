#pragma once
// The settings of one run: every setting an experiment kind declares (SettingSpec), with its
// typed value and where the value came from (a place in the YAML file, or the kind's default).
// Values are parsed and checked against their SettingSpec when the experiment file is loaded,
// so a run only ever sees well-typed values; the typed getters still name the value's location
// when a kind asks for a setting with the wrong type, and Reject() lets a kind turn its own
// range checks into the same "file:line:col: ... expected ..., got ..." messages.

#include <cstddef>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "experiments/runner/config_error.h"
#include "experiments/runner/name_table.h"
#include "experiments/runner/scalar_input.h"

namespace ltldmp::experiments::runner {

enum class SettingType { kInt, kDouble, kString, kBool };

// "int", "double", "string", "bool": how the type is named in messages and --help.
const char* SettingTypeName(SettingType type);

// One setting an experiment kind understands.
struct SettingSpec {
  std::string name;  // [a-z][a-z0-9_]*, unique within the kind; a column of results.csv
  SettingType type = SettingType::kString;
  std::string default_value;         // text, parsed like a plain YAML scalar of `type`
  std::string help;                  // one line for --help
  std::vector<std::string> choices;  // allowed values (as text); empty: any value of `type`
};

// int64 for kInt, double for kDouble, string for kString, bool for kBool.
using SettingValue = std::variant<std::int64_t, double, std::string, bool>;

// Canonical text of a value, the same for every spelling of it: "7" for 007, "0.5" for 0.50
// (shortest text that reads back exactly), "true"/"false". Used in run ids, CSV rows and for
// comparing values.
std::string FormatSettingValue(const SettingValue& value);

// Parses `text` as a value of `spec`, checking the type and the choices. `plain` says
// whether the YAML scalar was unquoted: numbers and Booleans must be plain (a quoted "3" is a
// string). Throws ConfigError at `where` naming the setting, what was expected and what was got,
// with field() "settings.<name>".
SettingValue ParseSettingValue(const SettingSpec& spec, const std::string& text, bool plain,
                               const SourceLocation& where);

class Settings {
 public:
  struct Entry {
    std::string name;
    SettingType type = SettingType::kString;
    SettingValue value;
    SourceLocation location;  // where the value was given, or "the default of ..."
  };

  Settings() = default;
  // `entries`: one per setting of the kind, in the kind's order.
  explicit Settings(std::vector<Entry> entries);

  // The typed value of setting `name`. LTLDMP_DEMAND fails (naming the value's location)
  // when the kind does not declare `name` or declares it with another type: a bug in the kind's
  // code, so the process stops with that message instead of recording a failed run.
  std::int64_t GetInt(const std::string& name) const;
  double GetDouble(const std::string& name) const;
  const std::string& GetString(const std::string& name) const;
  bool GetBool(const std::string& name) const;

  // Canonical text of the value (FormatSettingValue).
  std::string Text(const std::string& name) const;
  // Where the value of `name` came from.
  const SourceLocation& Location(const std::string& name) const;

  // The value of the string setting `name` looked up in `table`. A name missing from the table
  // is a ConfigError through Reject (never a default), so a kind whose choices and table
  // disagree fails loudly; give the setting NamesOf(table) as its choices to keep them one.
  template <typename Enum, std::size_t N>
  Enum GetEnum(const std::string& name, const Named<Enum> (&table)[N]) const {
    const Named<Enum>* found = FindNamed(table, GetString(name));
    if (found == nullptr) Reject(name, OneOfNames(table));
    return found->value;
  }

  // Reject()s unless the value of the int setting `name` is in `range`, e.g. "expected an
  // integer from 1 to 100000, got '0'". Kinds give every number setting a range whose maximum
  // is where a larger value can only be a typo (`epochs: 99999999999999` would run until
  // killed), so the maxima are generous.
  void RequireIn(const std::string& name, const IntegerRange& range) const;
  // The same for the double setting `name`: "expected a number > 0 and <= 10, got '0'".
  void RequireIn(const std::string& name, const NumberRange& range) const;

  // Throws ConfigError "<location of name>: setting 'name': expected <expected>, got <value>"
  // with field() "settings.<name>", for a kind's own checks, e.g.
  // settings.Reject("video_camera", "overview with floating hands").
  [[noreturn]] void Reject(const std::string& name, const std::string& expected) const;

  const std::vector<Entry>& entries() const { return entries_; }

 private:
  const Entry& Find(const std::string& name) const;
  const Entry& FindTyped(const std::string& name, SettingType type, const char* getter) const;

  std::vector<Entry> entries_;
};

}  // namespace ltldmp::experiments::runner
