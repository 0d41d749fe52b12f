#include "experiments/figures/results_folder.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "experiments/runner/config_error.h"
#include "experiments/runner/csv.h"
#include "experiments/runner/grid.h"

namespace ltldmp::experiments::figures {
namespace {

std::vector<std::vector<std::string>> ReadCsvFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw runner::ConfigError(file.string() + ": cannot read the file");
  std::stringstream text;
  text << in.rdbuf();
  auto rows = runner::ParseCsv(text.str(), file.string());
  if (rows.empty()) throw runner::ConfigError(file.string() + ": empty file, expected a header");
  return rows;
}

int FindColumn(const std::vector<std::string>& header, const std::string& name,
               const std::filesystem::path& file) {
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  throw runner::ConfigError(file.string() + ": no column '" + name + "'");
}

double ParseNumber(const std::string& text, const std::filesystem::path& file, size_t line,
                   const std::string& column) {
  try {
    size_t used = 0;
    const double value = std::stod(text, &used);
    if (used == text.size()) return value;
  } catch (const std::exception&) {
  }
  throw runner::ConfigError(file.string() + ":" + std::to_string(line) + ": column '" + column +
                            "': expected a number, got " + runner::Quote(text));
}

}  // namespace

ResultsFolder::ResultsFolder(std::filesystem::path dir) : dir_(std::move(dir)) {
  auto rows = ReadCsvFile(dir_ / "results.csv");
  header_ = std::move(rows.front());
  rows_.assign(std::make_move_iterator(rows.begin() + 1), std::make_move_iterator(rows.end()));
}

int ResultsFolder::Column(const std::string& name) const {
  return FindColumn(header_, name, dir_ / "results.csv");
}

std::vector<int> ResultsFolder::Select(const std::map<std::string, std::string>& filters) const {
  std::vector<std::pair<int, std::string>> wanted;
  for (const auto& [column, value] : filters) wanted.push_back({Column(column), value});
  const int status = Column("status");
  std::vector<int> selected;
  for (size_t r = 0; r < rows_.size(); ++r) {
    if (rows_[r][status] != "ok") continue;
    bool match = true;
    for (const auto& [column, value] : wanted) match = match && rows_[r][column] == value;
    if (match) selected.push_back(static_cast<int>(r));
  }
  return selected;
}

const std::string& ResultsFolder::Value(int row, const std::string& column) const {
  return rows_.at(row)[Column(column)];
}

double ResultsFolder::Number(int row, const std::string& column) const {
  return ParseNumber(Value(row, column), dir_ / "results.csv", row + 2, column);
}

std::filesystem::path ResultsFolder::LogFile(int row) const {
  return dir_ / "logs" / (runner::FileSafeName(Value(row, "run")) + ".csv");
}

std::filesystem::path ResultsFolder::FilesDir(int row) const {
  return dir_ / "files" / runner::FileSafeName(Value(row, "run"));
}

Eigen::MatrixXd ReadCsvColumns(const std::filesystem::path& file,
                               const std::vector<std::string>& columns,
                               const std::map<std::string, std::string>& filters) {
  const auto rows = ReadCsvFile(file);
  const std::vector<std::string>& header = rows.front();
  std::vector<int> index;
  for (const std::string& column : columns) index.push_back(FindColumn(header, column, file));
  std::vector<std::pair<int, std::string>> wanted;
  for (const auto& [column, value] : filters) {
    wanted.push_back({FindColumn(header, column, file), value});
  }
  std::vector<size_t> kept;
  for (size_t r = 1; r < rows.size(); ++r) {
    bool match = rows[r].size() == header.size();
    for (const auto& [column, value] : wanted) match = match && rows[r][column] == value;
    if (match) kept.push_back(r);
  }
  Eigen::MatrixXd values(static_cast<Eigen::Index>(kept.size()),
                         static_cast<Eigen::Index>(columns.size()));
  for (size_t k = 0; k < kept.size(); ++k) {
    for (size_t c = 0; c < columns.size(); ++c) {
      values(k, c) = ParseNumber(rows[kept[k]][index[c]], file, kept[k] + 1, columns[c]);
    }
  }
  return values;
}

}  // namespace ltldmp::experiments::figures
