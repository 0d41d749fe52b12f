#pragma once
// The small CSV dialect of results folders (RFC 4180): fields separated by ',', quoted with '"'
// when they contain a comma, a quote, a line break or leading/trailing blanks, '""' for a quote
// inside quotes, rows ended by '\n'. Failure reasons and metric texts may hold any of these, so
// quoting is not optional.

#include <string>
#include <vector>

namespace ltldmp::experiments::runner {

// One row, with the trailing '\n'.
std::string FormatCsvRow(const std::vector<std::string>& fields);

// All rows of `text` ("\r\n" accepted). Throws ConfigError naming `file` and the line when a
// quoted field is not closed or a quote is followed by something other than ',' or a line end.
std::vector<std::vector<std::string>> ParseCsv(const std::string& text, const std::string& file);

}  // namespace ltldmp::experiments::runner
