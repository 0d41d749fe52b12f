#pragma once
// Enums as they are spelled in files, on the command line and in Python: one table of
// {name, value} pairs per enum, next to the enum, is the only place that says which names
// exist. Reading a name, listing the valid ones in an error, offering them as a setting's
// choices and writing a value back all use it, so they cannot disagree. An unknown name is an
// error, never a silent default.
//
//   inline constexpr base::Named<Carrier> kCarrierNames[] = {{"pr2", Carrier::kPr2}, ...};

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "base/input_error.h"

namespace ltldmp::base {

template <typename Enum>
struct Named {
  std::string_view name;
  Enum value;
};

/// The entry called `name`, or nullptr.
template <typename Enum, std::size_t N>
constexpr const Named<Enum>* FindNamed(const Named<Enum> (&table)[N], std::string_view name) {
  for (const Named<Enum>& entry : table) {
    if (entry.name == name) return &entry;
  }
  return nullptr;
}

/// The name of `value` ("?" for a value the table lacks, which only a bug can give).
template <typename Enum, std::size_t N>
constexpr std::string_view NameOf(const Named<Enum> (&table)[N], Enum value) {
  for (const Named<Enum>& entry : table) {
    if (entry.value == value) return entry.name;
  }
  return "?";
}

/// The names in table order, e.g. as a setting's choices.
template <typename Enum, std::size_t N>
std::vector<std::string> NamesOf(const Named<Enum> (&table)[N]) {
  std::vector<std::string> names;
  for (const Named<Enum>& entry : table) names.emplace_back(entry.name);
  return names;
}

/// "one of a, b, c": the `expected` part of an error about a name not in the table.
template <typename Enum, std::size_t N>
std::string OneOfNames(const Named<Enum> (&table)[N]) {
  std::string text = "one of ";
  for (std::size_t i = 0; i < N; ++i) text += (i == 0 ? "" : ", ") + std::string(table[i].name);
  return text;
}

/// "'a' or 'b'" ("'a', 'b' or 'c'"): the names quoted, as the command line's messages list
/// them.
template <typename Enum, std::size_t N>
std::string QuotedNames(const Named<Enum> (&table)[N]) {
  std::string text;
  for (std::size_t i = 0; i < N; ++i) {
    text += (i == 0 ? "" : i + 1 == N ? " or " : ", ") + ("'" + std::string(table[i].name) + "'");
  }
  return text;
}

/// The value called `name`; throws InputError "<what>: expected 'a' or 'b', got 'x'".
template <typename Enum, std::size_t N>
Enum ValueOf(const Named<Enum> (&table)[N], std::string_view name, std::string_view what) {
  if (const Named<Enum>* entry = FindNamed(table, name)) return entry->value;
  throw InputError(std::string(what) + ": expected " + QuotedNames(table) + ", got '" +
                   std::string(name) + "'");
}

}  // namespace ltldmp::base
