#pragma once
// Enums as they are spelled in files: one table of {name, value} pairs per enum is the only
// place that says which names exist, so reading a name, listing the valid ones in an error,
// offering them as a setting's choices and writing a value back all agree. An unknown name is
// an error, never a silent default.
//
//   constexpr runner::Named<DmpForm> kDmpForms[] = {{"modified", DmpForm::kModified},
//                                                   {"ijspeert", DmpForm::kIjspeert}};

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace ltldmp::experiments::runner {

template <typename Enum>
struct Named {
  std::string_view name;
  Enum value;
};

// The entry called `name`, or nullptr.
template <typename Enum, std::size_t N>
const Named<Enum>* FindNamed(const Named<Enum> (&table)[N], std::string_view name) {
  for (const Named<Enum>& entry : table) {
    if (entry.name == name) return &entry;
  }
  return nullptr;
}

// The names in table order, e.g. as a setting's choices.
template <typename Enum, std::size_t N>
std::vector<std::string> NamesOf(const Named<Enum> (&table)[N]) {
  std::vector<std::string> names;
  for (const Named<Enum>& entry : table) names.emplace_back(entry.name);
  return names;
}

// "one of a, b, c": the `expected` part of an error about a name not in the table.
template <typename Enum, std::size_t N>
std::string OneOfNames(const Named<Enum> (&table)[N]) {
  std::string text = "one of ";
  for (std::size_t i = 0; i < N; ++i) text += (i == 0 ? "" : ", ") + std::string(table[i].name);
  return text;
}

}  // namespace ltldmp::experiments::runner
