#include "experiments/trace_csv.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "base/csv.h"
#include "base/input_error.h"
#include "base/parse_number.h"
#include "base/quote.h"

namespace ltldmp::experiments {
namespace {

namespace ltl = learn::ltl;

// Where one CSV column goes: component `component` of signal `signal`.
struct ColumnTarget {
  std::string name;  // as written in the header, for messages
  int signal = 0;
  int component = 0;
};

// The columns that make up one signal while the header is read.
struct SignalColumns {
  std::string name;
  bool is_vector = false;
  std::map<int, int> column_of_component;  // component -> 0-based column; ordered for messages
};

struct HeaderColumns {
  std::vector<ColumnTarget> columns;   // one per header field
  std::vector<SignalColumns> signals;  // in order of first appearance
};

// Whether a parsed row is a line holding nothing but blanks.
bool IsBlankRow(const base::CsvRow& row) {
  return row.fields.size() == 1 && base::TrimBlanks(row.fields[0]).empty();
}

// A component index as written after the dot: decimal digits without a leading zero, so that
// `p.1` and `p.01` cannot both name component 1. Returns -1 when `text` is not one.
int ParseComponent(std::string_view text) {
  constexpr int kMaxComponent = 1'000'000;  // far above any real signal; keeps int math safe
  if (text.empty() || text.size() > 7 || (text.size() > 1 && text[0] == '0')) return -1;
  int value = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return -1;
    value = value * 10 + (c - '0');
  }
  return value <= kMaxComponent ? value : -1;
}

std::string Location(const std::string& source, int line) {
  return source + ":" + std::to_string(line) + ": ";
}

std::string ColumnLabel(int index, std::string_view name) {
  return "column " + std::to_string(index + 1) + " (" + base::Quote(name) + ")";
}

[[noreturn]] void Fail(const std::string& message) { throw base::InputError(message); }

HeaderColumns ParseHeader(const base::CsvRow& row, const std::string& source) {
  const std::string where = Location(source, row.line);
  HeaderColumns header;
  std::unordered_map<std::string, int> signal_of_name;
  std::vector<std::string_view> fields;
  for (const std::string& field : row.fields) fields.push_back(base::TrimBlanks(field));
  for (int i = 0; i < static_cast<int>(fields.size()); ++i) {
    const std::string_view field = fields[i];
    if (field.empty()) {
      std::string line;
      for (const std::string_view name : fields)
        line += (line.empty() ? "" : ",") + std::string(name);
      Fail(where + "column " + std::to_string(i + 1) +
           ": expected a column name, got an empty field (header: " + base::Quote(line) + ")");
    }
    const size_t dot = field.find('.');
    const std::string name(field.substr(0, dot));
    const bool is_vector = dot != std::string_view::npos;
    const int component = is_vector ? ParseComponent(field.substr(dot + 1)) : 0;
    if (!base::IsIdentifier(name) || component < 0) {
      Fail(where + ColumnLabel(i, field) +
           ": expected a column name NAME (a scalar signal) or NAME.INDEX (component INDEX = 0, "
           "1, ... of a vector signal), NAME a letter or '_' followed by letters, digits or '_', "
           "got " +
           base::Quote(field));
    }
    auto [it, inserted] = signal_of_name.try_emplace(name, static_cast<int>(header.signals.size()));
    if (inserted) header.signals.push_back(SignalColumns{name, is_vector, {}});
    SignalColumns& signal = header.signals[it->second];
    if (signal.is_vector != is_vector) {
      const int other = signal.column_of_component.begin()->second;
      Fail(where + ColumnLabel(i, field) + ": signal '" + name +
           "' is used both as a scalar and as a vector (" +
           ColumnLabel(other, header.columns[other].name) + "); expected either one column '" +
           name + "' or columns '" + name + ".0', '" + name + ".1', ...");
    }
    const auto [previous, fresh] = signal.column_of_component.try_emplace(component, i);
    if (!fresh) {
      Fail(where + ColumnLabel(i, field) + ": duplicate column, expected each name once, got " +
           base::Quote(field) + " again after " + ColumnLabel(previous->second, field));
    }
    header.columns.push_back(ColumnTarget{std::string(field), it->second, component});
  }
  for (const SignalColumns& signal : header.signals) {
    const int count = static_cast<int>(signal.column_of_component.size());
    const int last = signal.column_of_component.rbegin()->first;
    if (last + 1 == count) continue;  // components 0..count-1, since the keys are distinct
    int missing = 0;
    while (signal.column_of_component.count(missing) != 0) ++missing;
    std::string got;
    for (const auto& [component, column] : signal.column_of_component) {
      got += (got.empty() ? "" : ", ") + signal.name + "." + std::to_string(component);
    }
    Fail(where + "vector signal '" + signal.name + "' has no column '" + signal.name + "." +
         std::to_string(missing) + "': expected components contiguous from 0 (" + signal.name +
         ".0 to " + signal.name + "." + std::to_string(last) + "), got " + got);
  }
  return header;
}

}  // namespace

TraceData ParseTraceCsv(std::istream& in, const std::string& source) {
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) Fail(source + ": read error");
  std::vector<base::CsvRow> rows;
  try {
    rows = base::ParseCsv(text.str(), source);
  } catch (const base::InputError& error) {
    Fail(error.what());
  }
  if (rows.empty()) {
    Fail(source + ": empty file: expected a header row naming the columns (e.g. 'p.0,p.1')");
  }
  if (IsBlankRow(rows[0])) {
    Fail(Location(source, rows[0].line) +
         "expected a header row naming the columns (e.g. 'p.0,p.1'), got a blank line");
  }
  const HeaderColumns header = ParseHeader(rows[0], source);
  const int width = static_cast<int>(header.columns.size());

  std::vector<double> values;  // row-major, `width` per sample
  int length = 0;
  int first_blank_line = 0;  // a blank line is allowed only if nothing follows it
  for (size_t r = 1; r < rows.size(); ++r) {
    const base::CsvRow& row = rows[r];
    if (IsBlankRow(row)) {
      if (first_blank_line == 0) first_blank_line = row.line;
      continue;
    }
    if (first_blank_line != 0) {
      Fail(Location(source, first_blank_line) +
           "blank line inside the data: expected blank lines only after the last row, got one "
           "before the data on line " +
           std::to_string(row.line));
    }
    if (static_cast<int>(row.fields.size()) != width) {
      Fail(Location(source, row.line) + "expected " + std::to_string(width) +
           " fields as in the header, got " + std::to_string(row.fields.size()));
    }
    for (int i = 0; i < width; ++i) {
      double value = 0;
      const std::string problem = base::ParseFiniteNumber(base::TrimBlanks(row.fields[i]), &value);
      if (!problem.empty()) {
        Fail(Location(source, row.line) + ColumnLabel(i, header.columns[i].name) + ": " + problem);
      }
      values.push_back(value);
    }
    ++length;
  }
  if (length == 0) {
    Fail(source + ": empty trace: expected at least one data row after the header, got none");
  }

  TraceData data;
  for (const SignalColumns& signal : header.signals) {
    data.signature.AddSignal(signal.name, static_cast<int>(signal.column_of_component.size()));
  }
  data.trace = ltl::MakeZeroTrace(data.signature, length);
  for (int t = 0; t < length; ++t) {
    for (int i = 0; i < width; ++i) {
      const ColumnTarget& column = header.columns[i];
      data.trace.signals[column.signal](t, column.component) =
          values[static_cast<size_t>(t) * width + i];
    }
  }
  return data;
}

TraceData ReadTraceCsv(const std::filesystem::path& path) {
  const std::string source = path.string();
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    Fail("cannot read trace file '" + source + "': expected a CSV file, got a directory");
  }
  std::ifstream in(path, std::ios::binary);  // binary: CRLF is handled by the parser
  if (!in) {
    Fail("cannot read trace file '" + source + "': " + std::strerror(errno));
  }
  return ParseTraceCsv(in, source);
}

}  // namespace ltldmp::experiments
