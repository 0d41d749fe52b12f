#include "learn/demos/demo_folder.h"

#include <array>
#include <stdexcept>
#include <string>

#include "base/demo_folder.h"
#include "base/input_error.h"

namespace ltldmp::learn::demos {
namespace {

namespace fs = std::filesystem;

std::string Shape(const Eigen::MatrixXd& m) {
  return std::to_string(m.rows()) + " x " + std::to_string(m.cols());
}

// base's row-major numbers <-> Eigen (column-major) records.
DemoRecord RecordOf(const base::DemoPair& pair) {
  DemoRecord record;
  record.inputs = Eigen::Map<const Eigen::VectorXd>(pair.inputs.data(),
                                                    static_cast<Eigen::Index>(pair.inputs.size()));
  record.trajectory =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          pair.trajectory.data(), static_cast<Eigen::Index>(pair.rows),
          static_cast<Eigen::Index>(pair.cols));
  return record;
}

base::DemoPair PairOf(const DemoRecord& record) {
  base::DemoPair pair;
  pair.inputs.assign(record.inputs.data(), record.inputs.data() + record.inputs.size());
  pair.rows = static_cast<std::size_t>(record.trajectory.rows());
  pair.cols = static_cast<std::size_t>(record.trajectory.cols());
  pair.trajectory.resize(pair.rows * pair.cols);
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      pair.trajectory.data(), record.trajectory.rows(), record.trajectory.cols()) =
      record.trajectory;
  return pair;
}

}  // namespace

std::vector<DemoRecord> ReadDemoFolder(const fs::path& folder) {
  const std::vector<base::DemoPair> pairs = base::ReadDemoFolder(folder);
  std::vector<DemoRecord> records;
  records.reserve(pairs.size());
  for (const base::DemoPair& pair : pairs) records.push_back(RecordOf(pair));
  return records;
}

void WriteDemoFolder(const fs::path& folder, const std::vector<DemoRecord>& records,
                     bool overwrite) {
  std::vector<base::DemoPair> pairs;
  pairs.reserve(records.size());
  for (const DemoRecord& record : records) pairs.push_back(PairOf(record));
  base::WriteDemoFolder(folder, pairs, overwrite);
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
    throw base::InputError((folder / base::DemoStartStateName(0)).string() + ": expected " +
                           std::to_string(Scene2d::kNumInputs) +
                           " values (start, goal, o1, o2, o3 as x y pairs), got " +
                           std::to_string(first.inputs.size()) +
                           " (start states of the authors' scripts list task-specific points: see "
                           "SceneFromAuthorsInputs)");
  }
  if (first.trajectory.cols() != 2) {
    throw base::InputError((folder / base::DemoRolloutName(0)).string() +
                           ": expected 2 coordinates per line (x y), got " +
                           std::to_string(first.trajectory.cols()));
  }
  std::vector<Demonstration> demos;
  demos.reserve(records.size());
  for (const DemoRecord& record : records) demos.push_back(FromRecord(record));
  return demos;
}

void WriteDemonstrations2d(const fs::path& folder, const std::vector<Demonstration>& demos,
                           bool overwrite) {
  std::vector<DemoRecord> records;
  records.reserve(demos.size());
  for (const Demonstration& demo : demos) records.push_back(ToRecord(demo));
  WriteDemoFolder(folder, records, overwrite);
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
    throw base::InputError(
        "SceneFromAuthorsInputs: the authors' " + std::string(TaskName(task)) +
        " start state has " + std::to_string(expected) + " values (" +
        std::to_string(expected / 2) + " points), got " + std::to_string(inputs.size()));
  }
  Eigen::VectorXd ours(Scene2d::kNumInputs);
  for (int k = 0; k < 5; ++k) ours.segment<2>(2 * k) = inputs.segment<2>(2 * points[k]);
  return Scene2d::FromInputs(ours);
}

}  // namespace ltldmp::learn::demos
