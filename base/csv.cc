#include "base/csv.h"

#include "base/input_error.h"
#include "base/quote.h"

namespace ltldmp::base {
namespace {

bool NeedsQuotes(const std::string& field) {
  if (field.empty()) return false;
  const auto blank = [](char c) { return c == ' ' || c == '\t'; };
  if (blank(field.front()) || blank(field.back())) return true;  // spreadsheets trim them
  return field.find_first_of(",\"\n\r") != std::string::npos;
}

[[noreturn]] void ThrowMalformed(const std::string& source, int line, const std::string& what) {
  throw InputError(source + ":" + std::to_string(line) + ": malformed CSV: " + what);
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

std::vector<CsvRow> ParseCsv(std::string_view text, const std::string& source) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  std::vector<CsvRow> rows;
  CsvRow row{1, {}};
  std::string field;
  int line = 1;
  size_t i = 0;
  const size_t n = text.size();
  auto end_row = [&] {
    row.fields.push_back(std::move(field));
    field.clear();
    rows.push_back(std::move(row));
    row = CsvRow{line, {}};
  };
  while (i < n) {
    if (text[i] == '"' && field.empty()) {
      const int start_line = line;
      ++i;
      for (;;) {
        if (i >= n) {
          ThrowMalformed(source, start_line,
                         "expected a closing '\"', got the end of the file");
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
        ThrowMalformed(source, line,
                       "expected ',' or a line end after a quoted field, got " +
                           Quote(text.substr(i, 1)));
      }
      continue;
    }
    const char c = text[i++];
    if (c == ',') {
      row.fields.push_back(std::move(field));
      field.clear();
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i < n && text[i] == '\n') ++i;
      ++line;
      end_row();
    } else {
      field += c;
    }
  }
  if (!field.empty() || !row.fields.empty()) end_row();
  return rows;
}

}  // namespace ltldmp::base
