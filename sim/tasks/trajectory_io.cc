#include "sim/tasks/trajectory_io.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "base/check.h"
#include "base/demo_folder.h"
#include "base/format_number.h"
#include "base/input_error.h"
#include "base/numeric_table.h"

namespace ltldmp::sim {
namespace {

constexpr char kHeader[] = "t,x,y,z,roll,pitch,yaw";

[[noreturn]] void Fail(const std::string& where, const std::string& what,
                       const std::string& expected, const std::string& got) {
  throw TrajectoryFormatError(where + ": " + what + ": expected " + expected + ", got " + got);
}

std::string Where(const std::string& name, int line) { return name + ":" + std::to_string(line); }

void CheckShape(const PoseTrajectory& trajectory) {
  const Eigen::MatrixXd& p = trajectory.poses;
  if (p.cols() != 6 || p.rows() < 2) {
    throw base::InputError("trajectory poses: expected T x 6 with T >= 2, got " +
                           std::to_string(p.rows()) + " x " + std::to_string(p.cols()));
  }
  if (!p.allFinite())
    throw base::InputError("trajectory poses: expected finite values, got NaN or inf");
  if (!(std::isfinite(trajectory.duration_s) && trajectory.duration_s > 0)) {
    std::ostringstream got;
    got << trajectory.duration_s;
    throw base::InputError("trajectory duration_s: expected > 0, got " + got.str());
  }
}

// `text` as a table (base/numeric_table.h), its errors as TrajectoryFormatError.
base::NumericTable ParseTable(const std::string& text, const std::string& name,
                              const base::NumericTableFormat& format) {
  try {
    return base::ParseNumericTable(text, name, format);
  } catch (const base::InputError& error) {
    throw TrajectoryFormatError(error.what());
  }
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TrajectoryFormatError(path.string() + ": cannot open for reading");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void WriteFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw TrajectoryFormatError(path.string() + ": cannot open for writing");
  out << text;
  if (!out) throw TrajectoryFormatError(path.string() + ": write failed");
}

std::string FormatRow(const Eigen::VectorXd& row, char separator) {
  std::string out;
  for (int j = 0; j < row.size(); ++j) {
    if (j > 0) out += separator;
    out += base::FormatShortest(row[j]);
  }
  return out;
}

}  // namespace

std::string FormatTrajectoryCsv(const PoseTrajectory& trajectory) {
  CheckShape(trajectory);
  const Eigen::Index rows = trajectory.poses.rows();
  std::string text = std::string(kHeader) + "\n";
  for (Eigen::Index i = 0; i < rows; ++i) {
    Eigen::VectorXd row(7);
    row[0] = trajectory.duration_s * static_cast<double>(i) / static_cast<double>(rows - 1);
    row.tail<6>() = trajectory.poses.row(i).transpose();
    text += FormatRow(row, ',') + "\n";
  }
  return text;
}

PoseTrajectory ParseTrajectoryCsv(const std::string& text, const std::string& name) {
  base::NumericTableFormat format;
  format.header = {"t", "x", "y", "z", "roll", "pitch", "yaw"};
  const base::NumericTable table = ParseTable(text, name, format);
  std::vector<double> times;
  std::vector<Eigen::Matrix<double, 6, 1>> poses;
  for (size_t k = 0; k < table.rows.size(); ++k) {
    const std::vector<double>& values = table.rows[k];
    const int line_number = table.lines[k];
    if (times.empty() && values[0] != 0) {
      Fail(Where(name, line_number), "column 't'", "0 in the first row",
           FormatRow(Eigen::VectorXd::Constant(1, values[0]), ','));
    }
    if (!times.empty() && !(values[0] > times.back())) {
      Fail(Where(name, line_number), "column 't'", "strictly increasing times",
           base::FormatSignificant(values[0], 6) + " after " +
               base::FormatSignificant(times.back(), 6));
    }
    times.push_back(values[0]);
    Eigen::Matrix<double, 6, 1> pose;
    for (int j = 0; j < 6; ++j) pose[j] = values[j + 1];
    poses.push_back(pose);
  }
  if (poses.size() < 2) {
    Fail(name, "rows", "at least 2 samples", std::to_string(poses.size()));
  }
  const double duration = times.back();
  const size_t n = times.size();
  for (size_t i = 0; i < n; ++i) {
    const double expected = duration * static_cast<double>(i) / static_cast<double>(n - 1);
    if (std::abs(times[i] - expected) > 1e-6) {
      Fail(name, "column 't'", "evenly spaced samples within 1e-6 s",
           base::FormatSignificant(times[i], 10) + " for sample " + std::to_string(i) +
               " (expected " + base::FormatSignificant(expected, 10) + ")");
    }
  }
  PoseTrajectory trajectory;
  trajectory.duration_s = duration;
  trajectory.poses.resize(static_cast<Eigen::Index>(n), 6);
  for (size_t i = 0; i < n; ++i)
    trajectory.poses.row(static_cast<Eigen::Index>(i)) = poses[i].transpose();
  return trajectory;
}

void WriteTrajectoryCsv(const PoseTrajectory& trajectory, const std::filesystem::path& path) {
  WriteFile(path, FormatTrajectoryCsv(trajectory));
}

PoseTrajectory ReadTrajectoryCsv(const std::filesystem::path& path) {
  return ParseTrajectoryCsv(ReadFile(path), path.string());
}

void WriteAuthorsDemo(const PoseTrajectory& trajectory, const std::filesystem::path& directory,
                      int index, bool overwrite) {
  LTLDMP_DEMAND_GE(index, 0);
  CheckShape(trajectory);
  // Row-major, as base::DemoPair holds it; the start state is the first pose.
  const Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor> poses = trajectory.poses;
  base::DemoPair pair;
  pair.inputs.assign(poses.data(), poses.data() + 6);
  pair.rows = static_cast<std::size_t>(poses.rows());
  pair.cols = 6;
  pair.trajectory.assign(poses.data(), poses.data() + poses.size());
  try {
    base::WriteDemoPair(directory, static_cast<std::size_t>(index), pair, overwrite);
  } catch (const base::InputError& error) {
    throw TrajectoryFormatError(error.what());
  }
}

PoseTrajectory ReadAuthorsDemo(const std::filesystem::path& directory, int index,
                               double duration_s) {
  LTLDMP_DEMAND_GE(index, 0);
  const std::size_t i = static_cast<std::size_t>(index);
  const std::string rollout_path = (directory / base::DemoRolloutName(i)).string();
  const std::string start_path = (directory / base::DemoStartStateName(i)).string();
  base::DemoPair pair;
  try {
    pair = base::ReadDemoPair(directory, i);
  } catch (const base::InputError& error) {
    throw TrajectoryFormatError(error.what());
  }
  if (pair.cols != 6) {
    Fail(Where(rollout_path, pair.trajectory_line), "row", "6 numbers",
         std::to_string(pair.cols) + " numbers");
  }
  if (pair.rows < 2) Fail(rollout_path, "rows", "at least 2 samples", std::to_string(pair.rows));
  const std::string start_where = Where(start_path, pair.inputs_line);
  if (pair.inputs.size() != 6) {
    Fail(start_where, "start state", "6 numbers", std::to_string(pair.inputs.size()) + " numbers");
  }
  for (std::size_t j = 0; j < 6; ++j) {
    if (std::abs(pair.inputs[j] - pair.trajectory[j]) > 1e-9) {
      Fail(start_where, "field " + std::to_string(j + 1),
           "the first row of " + base::DemoRolloutName(i),
           FormatRow(Eigen::VectorXd::Constant(1, pair.inputs[j]), ' '));
    }
  }
  PoseTrajectory trajectory;
  trajectory.duration_s = duration_s;
  trajectory.poses = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>>(
      pair.trajectory.data(), static_cast<Eigen::Index>(pair.rows), 6);
  return trajectory;
}

}  // namespace ltldmp::sim
