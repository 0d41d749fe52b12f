#pragma once
// Reading a results folder of `ltldmp run` (experiments/runner/README.md, "The results
// folder") for figures: the rows of results.csv selected by setting values, and the numeric CSV
// files runs leave in logs/ and files/.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace ltldmp::experiments::figures {

class ResultsFolder {
 public:
  /// Reads DIR/results.csv. Throws runner::ConfigError naming the file if it is missing or
  /// malformed.
  explicit ResultsFolder(std::filesystem::path dir);

  const std::filesystem::path& dir() const { return dir_; }

  /// Indices of the rows with status ok whose columns equal `filters` (column -> value), in
  /// file order. Throws runner::ConfigError when a filter names no column.
  std::vector<int> Select(const std::map<std::string, std::string>& filters) const;

  /// The row's value in `column`; throws runner::ConfigError naming the column if absent.
  const std::string& Value(int row, const std::string& column) const;
  double Number(int row, const std::string& column) const;

  /// DIR/logs/<run>.csv and DIR/files/<run>/ of a row.
  std::filesystem::path LogFile(int row) const;
  std::filesystem::path FilesDir(int row) const;

 private:
  int Column(const std::string& name) const;

  std::filesystem::path dir_;
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
  std::vector<int> lines_;  // the line of results.csv each row starts on
};

/// Reads the named numeric columns of a CSV file with a header, keeping only rows whose
/// columns equal `filters`. Returns rows x columns.size(). Throws runner::ConfigError with
/// file:line for a missing file or column, or a non-numeric value.
Eigen::MatrixXd ReadCsvColumns(const std::filesystem::path& file,
                               const std::vector<std::string>& columns,
                               const std::map<std::string, std::string>& filters = {});

}  // namespace ltldmp::experiments::figures
