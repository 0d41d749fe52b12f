#include "experiments/runner/csv.h"

#include "experiments/runner/config_error.h"

namespace ltldmp::experiments::runner {
namespace {

bool NeedsQuotes(const std::string& field) {
  if (field.empty()) return false;
  if (field.front() == ' ' || field.back() == ' ') return true;  // spreadsheets trim them
  return field.find_first_of(",\"\n\r") != std::string::npos;
}

}  // namespace

std::string FormatCsvRow(const std::vector<std::string>& fields) {
  std::string row;
  for (size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) row += ',';
    const std::string& field = fields[i];
    if (!NeedsQuotes(field)) {
      row += field;
      continue;
    }
    row += '"';
    for (const char c : field) {
      if (c == '"') row += '"';
      row += c;
    }
    row += '"';
  }
  return row + "\n";
}

std::vector<std::vector<std::string>> ParseCsv(const std::string& text, const std::string& file) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  int line = 1;
  size_t i = 0;
  const size_t n = text.size();
  auto end_row = [&] {
    row.push_back(std::move(field));
    field.clear();
    rows.push_back(std::move(row));
    row.clear();
  };
  while (i < n) {
    if (text[i] == '"' && field.empty()) {
      const int start_line = line;
      ++i;
      for (;;) {
        if (i >= n) {
          throw ConfigError(file + ":" + std::to_string(start_line) +
                            ": malformed CSV: expected a closing '\"', got the end of the file");
        }
        if (text[i] == '"') {
          if (i + 1 < n && text[i + 1] == '"') {
            field += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        if (text[i] == '\n') ++line;
        field += text[i++];
      }
      if (i < n && text[i] != ',' && text[i] != '\n' && text[i] != '\r') {
        throw ConfigError(file + ":" + std::to_string(line) +
                          ": malformed CSV: expected ',' or a line end after a quoted field, " +
                          "got '" + text[i] + "'");
      }
      continue;
    }
    const char c = text[i++];
    if (c == ',') {
      row.push_back(std::move(field));
      field.clear();
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i < n && text[i] == '\n') ++i;
      ++line;
      end_row();
    } else {
      field += c;
    }
  }
  // A last row without its line end (hand-edited files) still counts.
  if (!field.empty() || !row.empty()) end_row();
  return rows;
}

}  // namespace ltldmp::experiments::runner
