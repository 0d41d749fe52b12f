#include "base/demo_folder.h"

#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string_view>
#include <system_error>
#include <utility>

#include "base/atomic_file.h"
#include "base/check.h"
#include "base/format_number.h"
#include "base/input_error.h"
#include "base/numeric_table.h"
#include "base/quote.h"

namespace ltldmp::base {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kStartPrefix = "start-state-";
constexpr std::string_view kRolloutPrefix = "rollout-";
constexpr std::string_view kSuffix = ".txt";

// Paths are shown whole (a cut path names no file), but escaped like any found text.
std::string QuotePath(const fs::path& path) {
  const std::string text = path.string();
  return Quote(text, text.size());
}

std::string FolderPrefix(const fs::path& folder) { return "demo folder " + QuotePath(folder); }

// The index of "<prefix><index>.txt", or nothing for any other name (leading zeros and
// indices over 9 digits do not count).
std::optional<std::size_t> IndexOf(std::string_view name, std::string_view prefix) {
  if (name.size() <= prefix.size() + kSuffix.size()) return std::nullopt;
  if (name.substr(0, prefix.size()) != prefix) return std::nullopt;
  if (name.substr(name.size() - kSuffix.size()) != kSuffix) return std::nullopt;
  const std::string_view digits =
      name.substr(prefix.size(), name.size() - prefix.size() - kSuffix.size());
  if (digits.size() > 9 || (digits.size() > 1 && digits[0] == '0')) return std::nullopt;
  std::size_t index = 0;
  for (char c : digits) {
    if (c < '0' || c > '9') return std::nullopt;
    index = index * 10 + static_cast<std::size_t>(c - '0');
  }
  return index;
}

struct FolderListing {
  std::map<std::size_t, fs::path> starts;
  std::map<std::size_t, fs::path> rollouts;
  bool empty() const { return starts.empty() && rollouts.empty(); }
};

FolderListing ListFolder(const fs::path& folder) {
  FolderListing listing;
  std::error_code error;
  fs::directory_iterator it(folder, error);
  if (error) {
    throw InputError(FolderPrefix(folder) + ": cannot list it (" + error.message() + ")");
  }
  for (const fs::directory_entry& entry : it) {
    const std::string name = entry.path().filename().string();
    if (const auto i = IndexOf(name, kStartPrefix)) listing.starts[*i] = entry.path();
    if (const auto i = IndexOf(name, kRolloutPrefix)) listing.rollouts[*i] = entry.path();
  }
  return listing;
}

// Throws unless `folder` is an existing directory.
void RequireFolder(const fs::path& folder) {
  std::error_code error;
  if (!fs::is_directory(folder, error)) {
    throw InputError(FolderPrefix(folder) +
                     (fs::exists(folder, error) ? ": not a directory" : ": does not exist"));
  }
}

// The numbers of a file, line by line (blank and comment-only lines skipped), as
// ParseNumericTable reads them; its errors name the file, line and column.
NumericTable ReadNumberFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path.string() + ": error while reading");
  NumericTableFormat format;
  format.separator = NumericTableFormat::Separator::kBlanks;
  NumericTable file = ParseNumericTable(text.str(), path.string(), format);
  if (file.rows.empty()) {
    throw InputError(path.string() + ": no numbers (the file is empty or only comments)");
  }
  return file;
}

DemoPair ReadPairFiles(const fs::path& start_path, const fs::path& rollout_path) {
  const NumericTable start = ReadNumberFile(start_path);
  const NumericTable rollout = ReadNumberFile(rollout_path);
  DemoPair pair;
  pair.inputs.reserve(start.rows.size() * start.columns);
  for (const std::vector<double>& row : start.rows) {
    pair.inputs.insert(pair.inputs.end(), row.begin(), row.end());
  }
  pair.rows = rollout.rows.size();
  pair.cols = rollout.columns;
  pair.trajectory.reserve(pair.rows * pair.cols);
  for (const std::vector<double>& row : rollout.rows) {
    pair.trajectory.insert(pair.trajectory.end(), row.begin(), row.end());
  }
  pair.inputs_line = start.lines.front();
  pair.trajectory_line = rollout.lines.front();
  return pair;
}

std::string Shape(const DemoPair& pair) {
  return std::to_string(pair.rows) + " x " + std::to_string(pair.cols);
}

// `what` names the pair in messages ("WriteDemoFolder: record 3").
void CheckPairToWrite(const DemoPair& pair, const std::string& what) {
  LTLDMP_DEMAND_EQ(pair.trajectory.size(), pair.rows * pair.cols);
  if (pair.inputs.empty() || pair.rows < 1 || pair.cols < 1) {
    throw InputError(what + " needs at least one input and a trajectory of at least 1 x 1, got " +
                     std::to_string(pair.inputs.size()) + " inputs and " + Shape(pair));
  }
  for (double v : pair.inputs) {
    if (!std::isfinite(v)) throw InputError(what + " has a non-finite input");
  }
  for (double v : pair.trajectory) {
    if (!std::isfinite(v)) throw InputError(what + " has a non-finite trajectory value");
  }
}

// Creates `folder` if missing; throws if it cannot be created or is not a directory.
void PrepareFolder(const fs::path& folder) {
  std::error_code error;
  if (fs::exists(folder, error)) {
    if (!fs::is_directory(folder, error)) {
      throw InputError(FolderPrefix(folder) + ": exists and is not a directory");
    }
    return;
  }
  fs::create_directories(folder, error);
  if (error) {
    throw InputError(FolderPrefix(folder) + ": cannot create it (" + error.message() + ")");
  }
}

// The numbers of `values` as lines of `cols` numbers each.
std::string FormatLines(const std::vector<double>& values, std::size_t cols) {
  std::string text;
  for (std::size_t k = 0; k < values.size(); ++k) {
    text += FormatShortest(values[k]);
    text += (k + 1) % cols == 0 ? '\n' : ' ';
  }
  return text;
}

void WriteFile(const fs::path& folder, const std::string& name, const std::string& text) {
  try {
    WriteFileAtomically(folder / name, text);
  } catch (const fs::filesystem_error& error) {
    throw InputError(FolderPrefix(folder) + ": cannot write " + name + " (" +
                     error.code().message() + ")");
  }
}

// Writes the two files of a checked pair.
void WritePairFiles(const fs::path& folder, std::size_t index, const DemoPair& pair) {
  WriteFile(folder, DemoStartStateName(index), FormatLines(pair.inputs, pair.inputs.size()));
  WriteFile(folder, DemoRolloutName(index), FormatLines(pair.trajectory, pair.cols));
}

}  // namespace

std::string DemoStartStateName(std::size_t index) {
  return std::string(kStartPrefix) + std::to_string(index) + std::string(kSuffix);
}

std::string DemoRolloutName(std::size_t index) {
  return std::string(kRolloutPrefix) + std::to_string(index) + std::string(kSuffix);
}

DemoPair ReadDemoPair(const fs::path& folder, std::size_t index) {
  RequireFolder(folder);
  for (const std::string& name : {DemoStartStateName(index), DemoRolloutName(index)}) {
    std::error_code error;
    if (!fs::exists(folder / name, error)) {
      throw InputError(FolderPrefix(folder) + ": missing " + name);
    }
  }
  return ReadPairFiles(folder / DemoStartStateName(index), folder / DemoRolloutName(index));
}

std::vector<DemoPair> ReadDemoFolder(const fs::path& folder) {
  RequireFolder(folder);
  const FolderListing listing = ListFolder(folder);
  if (listing.empty()) {
    throw InputError(FolderPrefix(folder) +
                     ": no demonstrations (expected start-state-0.txt and "
                     "rollout-0.txt, start-state-1.txt and rollout-1.txt, ...)");
  }
  // n is one more than the highest index of either kind; every index below it needs both.
  std::size_t count = 0;
  fs::path highest;
  for (const auto* files : {&listing.starts, &listing.rollouts}) {
    if (!files->empty() && files->rbegin()->first + 1 > count) {
      count = files->rbegin()->first + 1;
      highest = files->rbegin()->second.filename();
    }
  }
  for (std::size_t i = 0; i < count; ++i) {
    for (const auto& [files, name] : {std::pair{&listing.starts, DemoStartStateName(i)},
                                      std::pair{&listing.rollouts, DemoRolloutName(i)}}) {
      if (files->count(i) == 0) {
        throw InputError(FolderPrefix(folder) + ": missing " + name +
                         " (pairs must be numbered 0.." + std::to_string(count - 1) +
                         " without gaps, since the folder has " + highest.string() + ")");
      }
    }
  }

  std::vector<DemoPair> pairs;
  pairs.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const fs::path& start_path = listing.starts.at(i);
    const fs::path& rollout_path = listing.rollouts.at(i);
    pairs.push_back(ReadPairFiles(start_path, rollout_path));
    const DemoPair& pair = pairs.back();
    const DemoPair& first = pairs.front();
    if (pair.inputs.size() != first.inputs.size()) {
      throw InputError(start_path.string() + ": " + std::to_string(pair.inputs.size()) +
                       " values, expected " + std::to_string(first.inputs.size()) + " like " +
                       DemoStartStateName(0));
    }
    if (pair.cols != first.cols) {
      throw InputError(rollout_path.string() + ": " + std::to_string(pair.cols) +
                       " coordinates per line, expected " + std::to_string(first.cols) + " like " +
                       DemoRolloutName(0));
    }
    if (pair.rows != first.rows) {
      throw InputError(rollout_path.string() + ": " + std::to_string(pair.rows) +
                       " samples (lines), expected " + std::to_string(first.rows) + " like " +
                       DemoRolloutName(0));
    }
  }
  return pairs;
}

void WriteDemoPair(const fs::path& folder, std::size_t index, const DemoPair& pair,
                   bool overwrite) {
  CheckPairToWrite(pair, "WriteDemoPair: pair " + std::to_string(index));
  PrepareFolder(folder);
  if (!overwrite) {
    for (const std::string& name : {DemoStartStateName(index), DemoRolloutName(index)}) {
      std::error_code error;
      if (fs::exists(folder / name, error)) {
        throw InputError(FolderPrefix(folder) + ": " + name +
                         " already exists; refusing to overwrite the pair (pass --overwrite, "
                         "or overwrite = true, to replace it)");
      }
    }
  }
  WritePairFiles(folder, index, pair);
}

void WriteDemoFolder(const fs::path& folder, const std::vector<DemoPair>& pairs, bool overwrite) {
  if (pairs.empty()) throw InputError("WriteDemoFolder: no records to write");
  const DemoPair& first = pairs.front();
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const DemoPair& pair = pairs[i];
    const std::string what = "WriteDemoFolder: record " + std::to_string(i);
    if (i > 0 && pair.inputs.size() != first.inputs.size()) {
      throw InputError(what + " has " + std::to_string(pair.inputs.size()) + " inputs, expected " +
                       std::to_string(first.inputs.size()) + " like record 0");
    }
    if (i > 0 && (pair.rows != first.rows || pair.cols != first.cols)) {
      throw InputError(what + " has a " + Shape(pair) + " trajectory, expected " + Shape(first) +
                       " like record 0");
    }
    CheckPairToWrite(pair, what);
  }

  PrepareFolder(folder);
  const FolderListing listing = ListFolder(folder);
  if (!listing.empty()) {
    if (!overwrite) {
      const fs::path& existing = !listing.starts.empty() ? listing.starts.begin()->second
                                                         : listing.rollouts.begin()->second;
      throw InputError(FolderPrefix(folder) + ": already holds demonstrations (" +
                       existing.filename().string() +
                       "); write into a new or empty folder, or pass overwrite = true to "
                       "replace them");
    }
    for (const auto* files : {&listing.starts, &listing.rollouts}) {
      for (const auto& [i, path] : *files) {
        std::error_code error;
        fs::remove(path, error);
        if (error) {
          throw InputError(FolderPrefix(folder) + ": cannot remove " + path.filename().string() +
                           " (" + error.message() + ")");
        }
      }
    }
  }
  for (std::size_t i = 0; i < pairs.size(); ++i) WritePairFiles(folder, i, pairs[i]);
}

}  // namespace ltldmp::base
