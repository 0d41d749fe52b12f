#include "experiments/runner/yaml_input.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace ltldmp::experiments::runner {
YamlValue YamlValue::Child(const YAML::Node& child, std::string child_field) const {
  return YamlValue{child, FieldAt{LocationOf(child, place.at.file), std::move(child_field), ""}};
}

SourceLocation LocationOf(const YAML::Node& node, const std::string& file) {
  const YAML::Mark mark = node.Mark();
  if (mark.is_null()) return SourceLocation{file, 1, 1, ""};
  return SourceLocation{file, mark.line + 1, mark.column + 1, ""};
}

std::string Describe(const YAML::Node& node) {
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

YamlValue LoadYamlDocument(const std::string& text, const std::string& file,
                           const std::string& what) {
  std::vector<YAML::Node> documents;
  try {
    documents = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    const SourceLocation at = e.mark.is_null()
                                  ? SourceLocation{file, 1, 1, ""}
                                  : SourceLocation{file, e.mark.line + 1, e.mark.column + 1, ""};
    throw ConfigError(at.ToString() + ": invalid YAML: " + e.msg);
  }
  const FieldAt start{SourceLocation{file, 1, 1, ""}, "", what};
  if (documents.size() > 1) {
    FieldAt{LocationOf(documents[1], file), "", what}.Reject(
        "one YAML document", std::to_string(documents.size()) + " documents");
  }
  return YamlValue{documents.empty() ? YAML::Node() : documents[0], start};
}

std::string ReadYamlFile(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int error = errno;
    throw ConfigError(path + ": cannot read the " + what + ": expected a readable YAML file, got " +
                      std::strerror(error));
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

YamlMap::YamlMap(const YamlValue& value, const std::string& expected) : value_(value) {
  const FieldAt& place = value.place;
  if (!value.node.IsMap()) {
    place.Reject(expected, value.node.IsNull() && value.node.Mark().is_null() && place.field.empty()
                               ? "an empty file"
                               : Describe(value.node));
  }
  for (auto it = value.node.begin(); it != value.node.end(); ++it) {
    const SourceLocation key_at = LocationOf(it->first, place.at.file);
    const FieldAt key_place{key_at, place.field, place.label};
    if (!it->first.IsScalar()) key_place.Reject("a name as key", Describe(it->first));
    const std::string key = it->first.Scalar();
    // YAML forbids a repeated key, but yaml-cpp keeps both entries and a lookup sees only the
    // first, so the second would silently lose; an error at every level instead.
    for (const YamlEntry& previous : entries_) {
      if (previous.key == key) {
        key_place.Reject("each key once",
                         Quote(key) + " again (first at " + LineAndColumn(previous.key_at) + ")");
      }
    }
    const std::string field = place.field.empty() ? key : place.field + "." + key;
    YamlValue child = value.Child(it->second, field);
    if (it->second.IsNull()) child.place.at = key_at;
    entries_.push_back(YamlEntry{key, key_at, std::move(child)});
  }
}

void YamlMap::AllowOnly(const std::vector<std::string>& allowed) const {
  const std::string what = value_.place.field.empty() ? "unknown key at the top level"
                                                      : "unknown key in " + value_.place.Name();
  for (const YamlEntry& entry : entries_) {
    bool known = false;
    for (const std::string& key : allowed) known = known || key == entry.key;
    if (!known) {
      ThrowConfigError(entry.key_at, what, "one of " + JoinNames(allowed), Quote(entry.key),
                       entry.value.place.field);
    }
  }
}

const YamlEntry* YamlMap::Find(std::string_view key) const {
  for (const YamlEntry& entry : entries_) {
    if (entry.key == key) return &entry;
  }
  return nullptr;
}

std::vector<YamlValue> ListItems(const YamlValue& value, const std::string& expected,
                                 std::size_t min_items) {
  if (!value.node.IsSequence() || value.node.size() < min_items) {
    value.place.Reject(expected, Describe(value.node));
  }
  std::vector<YamlValue> items;
  for (std::size_t i = 0; i < value.node.size(); ++i) {
    items.push_back(value.Child(value.node[i], value.place.field + "[" + std::to_string(i) + "]"));
  }
  return items;
}

bool IsPlain(const YamlValue& value) { return value.node.Tag() == "?"; }

std::string ReadScalar(const YamlValue& value, const std::string& expected) {
  if (!value.node.IsScalar()) value.place.Reject(expected, Describe(value.node));
  return value.node.Scalar();
}

double ReadNumber(const YamlValue& value, const NumberRange& range) {
  return ParseNumberText(ReadScalar(value, range.Describe()), IsPlain(value), range, value.place);
}

std::int64_t ReadInteger(const YamlValue& value, const IntegerRange& range) {
  return ParseIntegerText(ReadScalar(value, range.Describe()), IsPlain(value), range, value.place);
}

bool ReadBool(const YamlValue& value) {
  return ParseBoolText(ReadScalar(value, "true or false"), IsPlain(value), value.place);
}

std::vector<double> ReadNumbers(const YamlValue& value, std::size_t size,
                                const NumberRange& range) {
  const std::string expected = "a list of " + std::to_string(size) + " numbers";
  if (value.node.IsSequence() && value.node.size() != size) {
    value.place.Reject(expected, "a list of " + std::to_string(value.node.size()));
  }
  std::vector<double> numbers;
  for (const YamlValue& item : ListItems(value, expected))
    numbers.push_back(ReadNumber(item, range));
  return numbers;
}

std::vector<std::string> ReadTexts(const YamlValue& value, std::size_t min_items) {
  const std::string expected = min_items > 0 ? "a non-empty list" : "a list";
  std::vector<std::string> texts;
  for (const YamlValue& item : ListItems(value, expected, min_items)) {
    texts.push_back(ReadScalar(item, "a text"));
  }
  return texts;
}

}  // namespace ltldmp::experiments::runner
