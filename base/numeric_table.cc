#include "base/numeric_table.h"

#include "base/csv.h"
#include "base/input_error.h"
#include "base/parse_number.h"
#include "base/quote.h"

namespace ltldmp::base {
namespace {

// One field as found: its text and the 1-based byte column it starts at.
struct Field {
  std::string_view text;
  std::size_t column = 0;
};

struct Line {
  int number = 0;
  std::vector<Field> fields;
};

bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// The lines of `text` split at blanks, comments removed, blank lines left out.
std::vector<Line> SplitAtBlanks(std::string_view text) {
  std::vector<Line> lines;
  int number = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    start = end + 1;
    ++number;
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) {
      line = line.substr(0, hash);
    }
    Line split{number, {}};
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && IsBlank(line[i])) ++i;
      if (i >= line.size()) break;
      const std::size_t begin = i;
      while (i < line.size() && !IsBlank(line[i])) ++i;
      split.fields.push_back(Field{line.substr(begin, i - begin), begin + 1});
    }
    if (!split.fields.empty()) lines.push_back(std::move(split));
  }
  return lines;
}

// The rows of CSV `text` with blanks around fields trimmed, blank lines left out. The fields
// point into `rows`, which must outlive them.
std::vector<Line> SplitAtCommas(const std::vector<CsvRow>& rows) {
  std::vector<Line> lines;
  for (const CsvRow& row : rows) {
    if (row.fields.size() == 1 && TrimBlanks(row.fields[0]).empty()) continue;
    Line split{row.line, {}};
    std::size_t column = 1;
    for (const std::string& field : row.fields) {
      const std::string_view trimmed = TrimBlanks(field);
      const std::size_t leading = trimmed.empty() ? 0 : field.find_first_not_of(" \t");
      split.fields.push_back(Field{trimmed, column + leading});
      column += field.size() + 1;
    }
    lines.push_back(std::move(split));
  }
  return lines;
}

std::string Joined(const std::vector<Field>& fields) {
  std::string text;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) text += ',';
    text += fields[i].text;
  }
  return text;
}

std::string Joined(const std::vector<std::string>& names) {
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) text += ',';
    text += TrimBlanks(names[i]);
  }
  return text;
}

}  // namespace

NumericTable ParseNumericTable(std::string_view text, const std::string& source,
                               const NumericTableFormat& format) {
  const bool comma = format.separator == NumericTableFormat::Separator::kComma;
  std::vector<CsvRow> csv_rows;
  if (comma) csv_rows = ParseCsv(text, source);
  const std::vector<Line> lines = comma ? SplitAtCommas(csv_rows) : SplitAtBlanks(text);

  NumericTable table;
  std::size_t first = 0;
  int width_line = 0;  // the line whose field count the others must match, without a header
  if (!format.header.empty()) {
    const std::string expected = Joined(format.header);
    if (lines.empty()) {
      throw InputError(source + ":1: header: expected " + Quote(expected, expected.size()) +
                       ", got an empty file");
    }
    const std::string got = Joined(lines[0].fields);
    if (got != expected) {
      throw InputError(source + ":" + std::to_string(lines[0].number) + ": header: expected " +
                       Quote(expected, expected.size()) + ", got " + Quote(got));
    }
    table.columns = format.header.size();
    first = 1;
  } else if (!lines.empty()) {
    table.columns = lines[0].fields.size();
    width_line = lines[0].number;
  }

  for (std::size_t k = first; k < lines.size(); ++k) {
    const Line& line = lines[k];
    const std::string where = source + ":" + std::to_string(line.number);
    if (line.fields.size() != table.columns) {
      const std::string like = format.header.empty()
                                   ? " numbers like line " + std::to_string(width_line)
                                   : " fields like the header";
      throw InputError(where + ": expected " + std::to_string(table.columns) + like + ", got " +
                       std::to_string(line.fields.size()));
    }
    std::vector<double> row(table.columns);
    for (std::size_t j = 0; j < table.columns; ++j) {
      const Field& field = line.fields[j];
      const std::string problem = ParseFiniteNumber(field.text, &row[j]);
      if (problem.empty()) continue;
      const std::string name = format.header.empty()
                                   ? "field " + std::to_string(j + 1)
                                   : "column " + Quote(TrimBlanks(format.header[j]));
      throw InputError(where + ":" + std::to_string(field.column) + ": " + name + ": " + problem);
    }
    table.rows.push_back(std::move(row));
    table.lines.push_back(line.number);
  }
  return table;
}

}  // namespace ltldmp::base
