#pragma once
// Reading YAML files the user wrote (experiment files, scenes/*.yaml, figures files) the same
// way everywhere: every value knows where it is (file:line:col) and its field path
// ("pour.ball_count", "figures[1].seed"); maps are read with unknown and repeated keys as
// errors (yaml-cpp silently keeps both entries of a repeated key, at every level); numbers are
// parsed locale-free (base/parse_number.h) within a range; enums through one name table
// (name_table.h). Every error is a ConfigError "<file>:<line>:<col>: <what>: expected
// <expected>, got <got>" whose field() is the value's path. The files that include this header
// are the only ones that see yaml-cpp.

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "experiments/runner/config_error.h"
#include "experiments/runner/name_table.h"
#include "experiments/runner/scalar_input.h"

namespace ltldmp::experiments::runner {

// One value of a YAML file.
struct YamlValue {
  YAML::Node node;
  FieldAt place;  // for an empty value (`key:`) the place of its key

  // A value inside this one: `node` at its own place, the field path `field`.
  YamlValue Child(const YAML::Node& child, std::string field) const;
};

// Where `node` is in `file` (1-based); line 1, column 1 for a node without a place.
SourceLocation LocationOf(const YAML::Node& node, const std::string& file);

// What a message says was found: a scalar in quotes (base::Quote), "a list", "an empty list",
// "a map", "an empty map" or "nothing".
std::string Describe(const YAML::Node& node);

// Parses `text`, which must hold one YAML document; `file` names it in messages, `what` names
// the document ("experiment file"). An empty text gives a null node. Throws ConfigError for
// invalid YAML ("<file>:<line>:<col>: invalid YAML: ...") and for several documents.
YamlValue LoadYamlDocument(const std::string& text, const std::string& file,
                           const std::string& what);

// The whole file at `path` as text; throws ConfigError "<path>: cannot read the <what>:
// expected a readable YAML file, got <reason>".
std::string ReadYamlFile(const std::string& path, const std::string& what);

// One `key: value` of a map.
struct YamlEntry {
  std::string key;
  SourceLocation key_at;
  YamlValue value;  // field "<map field>.<key>" ("<key>" at the top level)
};

// A map whose keys are scalars, each at most once.
class YamlMap {
 public:
  // Throws ConfigError at the value when it is not a map ("expected <expected>, got a list"),
  // when a key is not a scalar, and at the second of two equal keys.
  YamlMap(const YamlValue& value, const std::string& expected);

  // Throws ConfigError at the first key not in `allowed`: "unknown key in <map>: expected
  // one of <allowed>, got '<key>'" ("unknown key at the top level" for a document).
  void AllowOnly(const std::vector<std::string>& allowed) const;

  // The entry `key`, or nullptr.
  const YamlEntry* Find(std::string_view key) const;

  const std::vector<YamlEntry>& entries() const { return entries_; }
  const YamlValue& value() const { return value_; }

 private:
  YamlValue value_;
  std::vector<YamlEntry> entries_;
};

// The items of a list, named "<field>[i]". Throws ConfigError when `value` is not a list or
// has fewer than `min_items` items ("expected <expected>, got an empty list").
std::vector<YamlValue> ListItems(const YamlValue& value, const std::string& expected,
                                 std::size_t min_items = 0);

// Whether the scalar was written without quotes (yaml-cpp's non-specific tag "?").
bool IsPlain(const YamlValue& value);

// The text of a scalar; throws ConfigError "expected <expected>, got a list" for anything else.
std::string ReadScalar(const YamlValue& value, const std::string& expected);
double ReadNumber(const YamlValue& value, const NumberRange& range);
std::int64_t ReadInteger(const YamlValue& value, const IntegerRange& range);
bool ReadBool(const YamlValue& value);
// A list of exactly `size` numbers, each in `range` (a position, a size, a pose).
std::vector<double> ReadNumbers(const YamlValue& value, std::size_t size, const NumberRange& range);
// A list of at least `min_items` scalars.
std::vector<std::string> ReadTexts(const YamlValue& value, std::size_t min_items);

// The value of the name in `table`; throws ConfigError "expected one of <names>, got '<x>'".
template <typename Enum, std::size_t N>
Enum ReadEnum(const YamlValue& value, const Named<Enum> (&table)[N]) {
  const std::string text = ReadScalar(value, OneOfNames(table));
  const Named<Enum>* found = FindNamed(table, text);
  if (found == nullptr) value.place.Reject(OneOfNames(table), Quote(text));
  return found->value;
}

}  // namespace ltldmp::experiments::runner
