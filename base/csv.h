#pragma once
// The one CSV dialect of ltldmp, for every file it reads or writes (results tables, traces,
// trajectories, demonstrations): RFC 4180. Fields are separated by ',' and quoted with '"'
// when they contain a comma, a quote, a line break or leading/trailing blanks; '""' is a quote
// inside quotes; rows end with '\n' ("\r\n" is accepted when reading, and so is a UTF-8 byte
// order mark at the start, which spreadsheet programs write). Blanks around an unquoted field
// are part of it: readers of numbers trim them (TrimBlanks in parse_number.h).

#include <string>
#include <string_view>
#include <vector>

namespace ltldmp::base {

// One row, with the trailing '\n'.
std::string FormatCsvRow(const std::vector<std::string>& fields);

// One parsed row and the 1-based line of the file it starts on (quoted fields can span lines).
struct CsvRow {
  int line = 0;
  std::vector<std::string> fields;
};

// All rows of `text`. An empty line is a row with one empty field, so readers can tell a blank
// line from the end of the file; a last row without its line end still counts. Throws
// InputError "<source>:<line>: malformed CSV: expected ..., got ..." when a quoted field is not
// closed or a closing quote is followed by something other than ',' or a line end.
std::vector<CsvRow> ParseCsv(std::string_view text, const std::string& source);

}  // namespace ltldmp::base
