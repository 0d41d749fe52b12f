#pragma once
// Command-line options whose value is one of an enum's names, through the enum's own table
// (base/name_table.h), so the command line spells, lists and checks the names as files and
// Python do.

#include <CLI/CLI.hpp>
#include <cstddef>
#include <string>

#include "base/name_table.h"

namespace ltldmp::experiments {

// A --flag whose value is one of an enum's names (its table, next to the enum): stores the
// value, lists the names as its type and its current value as the default, and refuses any
// other name with "expected 'a' or 'b', got 'x'".
template <typename Enum, std::size_t N>
inline void AddEnumOption(CLI::App* app, const std::string& flag, Enum* out,
                          const base::Named<Enum> (&table)[N], const std::string& help) {
  std::string type;
  for (const base::Named<Enum>& entry : table) {
    type += (type.empty() ? "" : "|") + std::string(entry.name);
  }
  app->add_option_function<std::string>(
         flag,
         [out, &table](const std::string& name) { *out = base::FindNamed(table, name)->value; },
         help)
      ->type_name(type)
      ->default_str(std::string(base::NameOf(table, *out)))
      ->check(
          [&table](const std::string& name) -> std::string {
            if (base::FindNamed(table, name) != nullptr) return {};
            return "expected " + base::QuotedNames(table) + ", got '" + name + "'";
          },
          "");
}

}  // namespace ltldmp::experiments
