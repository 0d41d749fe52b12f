#include "experiments/runner/grid.h"

#include <cstdint>
#include <cstdio>
#include <map>

namespace ltldmp::experiments::runner {
namespace {

constexpr size_t kMaxNameLength = 120;

bool IsNameChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
         c == '_' || c == ',' || c == '=' || c == '+' || c == '-';
}

// FNV-1a: tiny, and the same on every platform and run (std::hash is neither guaranteed).
std::uint64_t Fnv1a(const std::string& text) {
  std::uint64_t hash = 14695981039346656037ull;
  for (const char c : text) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ull;
  }
  return hash;
}

}  // namespace

std::string FileSafeName(const std::string& id) {
  bool safe = !id.empty() && id.size() <= kMaxNameLength && id.front() != '.' && id.front() != '-';
  for (const char c : id) safe = safe && IsNameChar(c);
  if (safe) return id;
  std::string name;
  for (size_t i = 0; i < id.size() && name.size() < kMaxNameLength - 10; ++i) {
    name += IsNameChar(id[i]) ? id[i] : '_';
  }
  if (!name.empty() && (name.front() == '.' || name.front() == '-')) name.front() = '_';
  char hash[16];
  std::snprintf(hash, sizeof(hash), "%08llx",
                static_cast<unsigned long long>(Fnv1a(id) & 0xffffffffull));
  return name + "~" + hash;
}

std::vector<RunSpec> ExpandGrid(const ExperimentConfig& config) {
  const ExperimentKind& kind = *config.kind;
  // Every setting of the kind, in the kind's order: fixed value, else default.
  std::vector<Settings::Entry> base;
  for (const SettingSpec& spec : kind.settings) {
    Settings::Entry entry = DefaultEntry(kind, spec);
    for (const FixedSetting& fixed : config.settings) {
      if (fixed.name == spec.name) {
        entry.value = fixed.value.value;
        entry.location = fixed.value.location;
      }
    }
    base.push_back(std::move(entry));
  }
  std::vector<size_t> slot;  // index in `base` of each grid axis
  size_t total = 1;
  for (const GridAxis& axis : config.grid) {
    size_t i = 0;
    while (base[i].name != axis.name) ++i;  // the parser checked the name exists
    slot.push_back(i);
    total *= axis.values.size();
  }

  std::vector<RunSpec> runs;
  runs.reserve(total);
  std::map<std::string, std::string> id_of_name;
  std::vector<size_t> digit(config.grid.size(), 0);  // odometer, last axis fastest
  for (size_t index = 0; index < total; ++index) {
    std::vector<Settings::Entry> entries = base;
    std::string id;
    for (size_t a = 0; a < config.grid.size(); ++a) {
      const LocatedValue& value = config.grid[a].values[digit[a]];
      entries[slot[a]].value = value.value;
      entries[slot[a]].location = value.location;
      id += (a == 0 ? "" : ",") + config.grid[a].name + "=" + FormatSettingValue(value.value);
    }
    if (id.empty()) id = "single";
    RunSpec run{static_cast<int>(index), id, FileSafeName(id), Settings(std::move(entries))};
    const auto [existing, inserted] = id_of_name.emplace(run.name, run.id);
    if (!inserted) {
      // Only a hash collision between two shortened names can get here.
      throw ConfigError(config.file + ": runs '" + existing->second + "' and '" + run.id +
                        "' would share the file name '" + run.name +
                        "': expected distinct names, got a collision; shorten the values");
    }
    if (kind.validate) {
      try {
        kind.validate(run.settings);
      } catch (const ConfigError& e) {
        throw ConfigError(std::string(e.what()) + " (in run " + run.id + ")", e.field());
      }
    }
    runs.push_back(std::move(run));
    for (size_t a = config.grid.size(); a-- > 0;) {
      if (++digit[a] < config.grid[a].values.size()) break;
      digit[a] = 0;
    }
  }
  return runs;
}

}  // namespace ltldmp::experiments::runner
