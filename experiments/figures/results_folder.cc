#include "experiments/figures/results_folder.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "base/csv.h"
#include "base/parse_number.h"
#include "base/quote.h"
#include "experiments/runner/config_error.h"
#include "experiments/runner/grid.h"

namespace ltldmp::experiments::figures {
namespace {

std::vector<base::CsvRow> ReadCsvFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw runner::ConfigError(file.string() + ": cannot read the file");
  std::stringstream text;
  text << in.rdbuf();
  auto rows = base::ParseCsv(text.str(), file.string());
  if (rows.empty()) throw runner::ConfigError(file.string() + ": empty file, expected a header");
  return rows;
}

int FindColumn(const std::vector<std::string>& header, const std::string& name,
               const std::filesystem::path& file) {
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  throw runner::ConfigError(file.string() + ": no column " + base::Quote(name));
}

double ParseNumber(const std::string& text, const std::filesystem::path& file, int line,
                   const std::string& column) {
  double value = 0;
  const std::string problem = base::ParseFiniteNumber(base::TrimBlanks(text), &value);
  if (problem.empty()) return value;
  throw runner::ConfigError(file.string() + ":" + std::to_string(line) + ": column " +
                            base::Quote(column) + ": " + problem);
}

}  // namespace

ResultsFolder::ResultsFolder(std::filesystem::path dir) : dir_(std::move(dir)) {
  auto rows = ReadCsvFile(dir_ / "results.csv");
  header_ = std::move(rows.front().fields);
  for (size_t r = 1; r < rows.size(); ++r) {
    rows_.push_back(std::move(rows[r].fields));
    lines_.push_back(rows[r].line);
  }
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
  return ParseNumber(Value(row, column), dir_ / "results.csv", lines_.at(row), column);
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
  const std::vector<std::string>& header = rows.front().fields;
  std::vector<int> index;
  for (const std::string& column : columns) index.push_back(FindColumn(header, column, file));
  std::vector<std::pair<int, std::string>> wanted;
  for (const auto& [column, value] : filters) {
    wanted.push_back({FindColumn(header, column, file), value});
  }
  std::vector<size_t> kept;
  for (size_t r = 1; r < rows.size(); ++r) {
    const std::vector<std::string>& fields = rows[r].fields;
    bool match = fields.size() == header.size();
    for (const auto& [column, value] : wanted) match = match && fields[column] == value;
    if (match) kept.push_back(r);
  }
  Eigen::MatrixXd values(static_cast<Eigen::Index>(kept.size()),
                         static_cast<Eigen::Index>(columns.size()));
  for (size_t k = 0; k < kept.size(); ++k) {
    for (size_t c = 0; c < columns.size(); ++c) {
      const base::CsvRow& row = rows[kept[k]];
      values(k, c) = ParseNumber(row.fields[index[c]], file, row.line, columns[c]);
    }
  }
  return values;
}

}  // namespace ltldmp::experiments::figures
