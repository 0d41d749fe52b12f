#include "learn/demos/demo_folder.h"

#include <array>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>

#include "base/format_number.h"
#include "base/input_error.h"
#include "base/numeric_table.h"
#include "base/quote.h"

namespace ltldmp::learn::demos {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kStartPrefix = "start-state-";
constexpr std::string_view kRolloutPrefix = "rollout-";
constexpr std::string_view kSuffix = ".txt";

std::string StartName(std::size_t i) {
  return std::string(kStartPrefix) + std::to_string(i) + ".txt";
}
std::string RolloutName(std::size_t i) {
  return std::string(kRolloutPrefix) + std::to_string(i) + ".txt";
}

// Paths are shown whole (a cut path names no file), but escaped like any found text.
std::string Quote(const fs::path& path) {
  const std::string text = path.string();
  return base::Quote(text, text.size());
}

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
};

FolderListing ListFolder(const fs::path& folder) {
  FolderListing listing;
  std::error_code error;
  fs::directory_iterator it(folder, error);
  if (error) {
    throw std::runtime_error("demo folder " + Quote(folder) + ": cannot list it (" +
                             error.message() + ")");
  }
  for (const fs::directory_entry& entry : it) {
    const std::string name = entry.path().filename().string();
    if (const auto i = IndexOf(name, kStartPrefix)) listing.starts[*i] = entry.path();
    if (const auto i = IndexOf(name, kRolloutPrefix)) listing.rollouts[*i] = entry.path();
  }
  return listing;
}

// The numbers of a file, line by line (blank and comment-only lines skipped), as
// base::ParseNumericTable reads them; its errors name the file, line and column.
base::NumericTable ReadNumberFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + Quote(path) + " for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::runtime_error("error while reading " + Quote(path));
  base::NumericTableFormat format;
  format.separator = base::NumericTableFormat::Separator::kBlanks;
  base::NumericTable file = base::ParseNumericTable(text.str(), path.string(), format);
  if (file.rows.empty()) {
    throw std::runtime_error(path.string() + ": no numbers (the file is empty or only comments)");
  }
  return file;
}

std::string FormatNumber(double value) { return base::FormatShortest(value); }

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("cannot open " + Quote(path) + " for writing");
  out << text;
  out.close();
  if (!out) throw std::runtime_error("error while writing " + Quote(path));
}

void CheckRecordFinite(const DemoRecord& record, std::size_t i) {
  if (!record.inputs.allFinite()) {
    throw base::InputError("WriteDemoFolder: record " + std::to_string(i) +
                           " has a non-finite input");
  }
  if (!record.trajectory.allFinite()) {
    throw base::InputError("WriteDemoFolder: record " + std::to_string(i) +
                           " has a non-finite trajectory value");
  }
}

std::string Shape(const Eigen::MatrixXd& m) {
  return std::to_string(m.rows()) + " x " + std::to_string(m.cols());
}

}  // namespace

std::vector<DemoRecord> ReadDemoFolder(const fs::path& folder) {
  std::error_code error;
  if (!fs::is_directory(folder, error)) {
    throw std::runtime_error(
        "demo folder " + Quote(folder) +
        (fs::exists(folder, error) ? ": not a directory" : ": does not exist"));
  }
  const FolderListing listing = ListFolder(folder);
  if (listing.starts.empty() && listing.rollouts.empty()) {
    throw std::runtime_error("demo folder " + Quote(folder) +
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
    for (const auto& [files, name] :
         {std::pair{&listing.starts, StartName(i)}, std::pair{&listing.rollouts, RolloutName(i)}}) {
      if (files->count(i) == 0) {
        throw std::runtime_error("demo folder " + Quote(folder) + ": missing " + name +
                                 " (pairs must be numbered 0.." + std::to_string(count - 1) +
                                 " without gaps, since the folder has " + highest.string() + ")");
      }
    }
  }

  std::vector<DemoRecord> records(count);
  for (std::size_t i = 0; i < count; ++i) {
    const fs::path& start_path = listing.starts.at(i);
    const fs::path& rollout_path = listing.rollouts.at(i);
    const base::NumericTable start = ReadNumberFile(start_path);
    const base::NumericTable rollout = ReadNumberFile(rollout_path);

    DemoRecord& record = records[i];
    record.inputs.resize(static_cast<Eigen::Index>(start.rows.size() * start.columns));
    Eigen::Index k = 0;
    for (const auto& row : start.rows) {
      for (double v : row) record.inputs(k++) = v;
    }
    record.trajectory.resize(static_cast<Eigen::Index>(rollout.rows.size()),
                             static_cast<Eigen::Index>(rollout.columns));
    for (std::size_t t = 0; t < rollout.rows.size(); ++t) {
      for (std::size_t d = 0; d < rollout.columns; ++d) {
        record.trajectory(static_cast<Eigen::Index>(t), static_cast<Eigen::Index>(d)) =
            rollout.rows[t][d];
      }
    }

    if (i == 0) continue;
    const DemoRecord& first = records[0];
    if (record.inputs.size() != first.inputs.size()) {
      throw std::runtime_error(start_path.string() + ": " + std::to_string(record.inputs.size()) +
                               " values, expected " + std::to_string(first.inputs.size()) +
                               " like " + StartName(0));
    }
    if (record.trajectory.cols() != first.trajectory.cols()) {
      throw std::runtime_error(rollout_path.string() + ": " +
                               std::to_string(record.trajectory.cols()) +
                               " coordinates per line, expected " +
                               std::to_string(first.trajectory.cols()) + " like " + RolloutName(0));
    }
    if (record.trajectory.rows() != first.trajectory.rows()) {
      throw std::runtime_error(rollout_path.string() + ": " +
                               std::to_string(record.trajectory.rows()) +
                               " samples (lines), expected " +
                               std::to_string(first.trajectory.rows()) + " like " + RolloutName(0));
    }
  }
  return records;
}

void WriteDemoFolder(const fs::path& folder, const std::vector<DemoRecord>& records) {
  if (records.empty()) throw base::InputError("WriteDemoFolder: no records to write");
  const DemoRecord& first = records[0];
  if (first.inputs.size() < 1 || first.trajectory.rows() < 1 || first.trajectory.cols() < 1) {
    throw base::InputError(
        "WriteDemoFolder: record 0 needs at least one input and a "
        "trajectory of at least 1 x 1, got " +
        std::to_string(first.inputs.size()) + " inputs and " + Shape(first.trajectory));
  }
  for (std::size_t i = 0; i < records.size(); ++i) {
    const DemoRecord& record = records[i];
    if (record.inputs.size() != first.inputs.size()) {
      throw base::InputError("WriteDemoFolder: record " + std::to_string(i) + " has " +
                             std::to_string(record.inputs.size()) + " inputs, expected " +
                             std::to_string(first.inputs.size()) + " like record 0");
    }
    if (record.trajectory.rows() != first.trajectory.rows() ||
        record.trajectory.cols() != first.trajectory.cols()) {
      throw base::InputError("WriteDemoFolder: record " + std::to_string(i) + " has a " +
                             Shape(record.trajectory) + " trajectory, expected " +
                             Shape(first.trajectory) + " like record 0");
    }
    CheckRecordFinite(record, i);
  }

  std::error_code error;
  if (fs::exists(folder, error)) {
    if (!fs::is_directory(folder, error)) {
      throw std::runtime_error("demo folder " + Quote(folder) + ": exists and is not a directory");
    }
    const FolderListing listing = ListFolder(folder);
    if (!listing.starts.empty() || !listing.rollouts.empty()) {
      const fs::path& existing = !listing.starts.empty() ? listing.starts.begin()->second
                                                         : listing.rollouts.begin()->second;
      throw std::runtime_error("demo folder " + Quote(folder) + ": already holds demonstrations (" +
                               existing.filename().string() +
                               "); write into a new or empty folder");
    }
  } else {
    fs::create_directories(folder, error);
    if (error) {
      throw std::runtime_error("demo folder " + Quote(folder) + ": cannot create it (" +
                               error.message() + ")");
    }
  }

  for (std::size_t i = 0; i < records.size(); ++i) {
    const DemoRecord& record = records[i];
    std::string start;
    for (Eigen::Index k = 0; k < record.inputs.size(); ++k) {
      if (k > 0) start += ' ';
      start += FormatNumber(record.inputs(k));
    }
    start += '\n';
    WriteText(folder / StartName(i), start);

    std::string rollout;
    for (Eigen::Index t = 0; t < record.trajectory.rows(); ++t) {
      for (Eigen::Index d = 0; d < record.trajectory.cols(); ++d) {
        if (d > 0) rollout += ' ';
        rollout += FormatNumber(record.trajectory(t, d));
      }
      rollout += '\n';
    }
    WriteText(folder / RolloutName(i), rollout);
  }
}

DemoRecord ToRecord(const Demonstration& demo) { return {demo.scene.Inputs(), demo.trajectory}; }

Demonstration FromRecord(const DemoRecord& record) {
  if (record.trajectory.cols() != 2 || record.trajectory.rows() < 1) {
    throw base::InputError("FromRecord: expected a T x 2 trajectory (T >= 1), got " +
                           Shape(record.trajectory));
  }
  Demonstration demo;
  demo.scene = Scene2d::FromInputs(record.inputs);
  demo.trajectory = record.trajectory;
  return demo;
}

std::vector<Demonstration> ReadDemonstrations2d(const fs::path& folder) {
  const std::vector<DemoRecord> records = ReadDemoFolder(folder);
  // ReadDemoFolder made all records the same shape, so the first tells.
  const DemoRecord& first = records[0];
  if (first.inputs.size() != Scene2d::kNumInputs) {
    throw std::runtime_error(
        (folder / StartName(0)).string() + ": expected " + std::to_string(Scene2d::kNumInputs) +
        " values (start, goal, o1, o2, o3 as x y pairs), got " +
        std::to_string(first.inputs.size()) +
        " (start states of the authors' scripts list task-specific points: see "
        "SceneFromAuthorsInputs)");
  }
  if (first.trajectory.cols() != 2) {
    throw std::runtime_error((folder / RolloutName(0)).string() +
                             ": expected 2 coordinates per line (x y), got " +
                             std::to_string(first.trajectory.cols()));
  }
  std::vector<Demonstration> demos;
  demos.reserve(records.size());
  for (const DemoRecord& record : records) demos.push_back(FromRecord(record));
  return demos;
}

void WriteDemonstrations2d(const fs::path& folder, const std::vector<Demonstration>& demos) {
  std::vector<DemoRecord> records;
  records.reserve(demos.size());
  for (const Demonstration& demo : demos) records.push_back(ToRecord(demo));
  WriteDemoFolder(folder, records);
}

Scene2d SceneFromAuthorsInputs(Task task, const Eigen::VectorXd& inputs) {
  // Point indices (x at 2k) of start, goal, o1, o2, o3 in the authors' order.
  std::array<int, 5> points{};
  int expected = 0;
  switch (task) {
    case Task::kAvoid:
      points = {0, 5, 2, 1, 3};
      expected = 12;
      break;
    case Task::kPatrol:
      points = {0, 7, 3, 1, 2};
      expected = 16;
      break;
    case Task::kSteady:
    case Task::kSlow:
      points = {0, 4, 1, 2, 3};
      expected = 10;
      break;
  }
  if (inputs.size() != expected) {
    throw base::InputError("SceneFromAuthorsInputs: the authors' " + std::string(TaskName(task)) +
                           " start state has " + std::to_string(expected) + " values (" +
                           std::to_string(expected / 2) + " points), got " +
                           std::to_string(inputs.size()));
  }
  Eigen::VectorXd ours(Scene2d::kNumInputs);
  for (int k = 0; k < 5; ++k) ours.segment<2>(2 * k) = inputs.segment<2>(2 * points[k]);
  return Scene2d::FromInputs(ours);
}

}  // namespace ltldmp::learn::demos
