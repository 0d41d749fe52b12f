#pragma once
// Reading a table of numbers from text, one row per line: the tool trajectories and the
// authors' demonstration folders are such tables, read by folders (sim/, learn/) that may not
// depend on each other. Rows are comma-separated (base/csv.h's dialect, usually under a header
// row) or separated by blanks (numpy.savetxt, '#' starting a comment as in numpy.loadtxt).
// Every number is read by ParseFiniteNumber, and every error names the file, the line and the
// column where the bad field starts, so an editor can jump there.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace ltldmp::base {

struct NumericTableFormat {
  enum class Separator {
    kComma,   // base/csv.h's dialect; blanks around a field are ignored
    kBlanks,  // runs of spaces, tabs, '\r', '\v' or '\f'; '#' to the end of the line is a comment
  };
  Separator separator = Separator::kComma;
  // The row the text must start with, field by field (blanks around a name ignored); empty
  // when the text has no header.
  std::vector<std::string> header;
};

struct NumericTable {
  std::size_t columns = 0;                // numbers per row: the header's, else the first row's
  std::vector<std::vector<double>> rows;  // each of `columns` finite numbers
  std::vector<int> lines;                 // the 1-based line each row is on
};

// Reads every line after the header that is not blank (or only a comment) as one row. `source`
// (usually the path) names the text in messages. Throws InputError:
//   "<source>:1: header: expected 't,x', got 'x,t'"      (or "got an empty file")
//   "<source>:<line>: expected 7 fields like the header, got 6"
//   "<source>:<line>: expected 2 numbers like line 1, got 3"          (no header)
//   "<source>:<line>:<column>: <field>: expected a number, got 'x'"   (ParseFiniteNumber's reason)
// where <field> is "column 'name'" under a header, else "field <k>" (1-based), and <column> is
// the 1-based byte column the field starts at (for CSV counted as if no field before it on the
// line was quoted); and as ParseCsv for malformed CSV. Found text is shown through Quote. A
// table without rows is not an error: callers say how many they need.
NumericTable ParseNumericTable(std::string_view text, const std::string& source,
                               const NumericTableFormat& format);

}  // namespace ltldmp::base
