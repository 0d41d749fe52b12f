#include "experiments/trace_csv.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "experiments/parse_text.h"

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

bool IsBlank(char c) { return c == ' ' || c == '\t'; }

std::string_view Trim(std::string_view text) {
  while (!text.empty() && IsBlank(text.front())) text.remove_prefix(1);
  while (!text.empty() && (IsBlank(text.back()) || text.back() == '\r')) text.remove_suffix(1);
  return text;
}

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      fields.push_back(Trim(line.substr(start)));
      return fields;
    }
    fields.push_back(Trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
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
  return "column " + std::to_string(index + 1) + " ('" + std::string(name) + "')";
}

[[noreturn]] void Fail(const std::string& message) { throw std::invalid_argument(message); }

HeaderColumns ParseHeader(std::string_view line, const std::string& source) {
  const std::string where = Location(source, 1);
  HeaderColumns header;
  std::unordered_map<std::string, int> signal_of_name;
  const std::vector<std::string_view> fields = SplitFields(line);
  for (int i = 0; i < static_cast<int>(fields.size()); ++i) {
    const std::string_view field = fields[i];
    if (field.empty()) {
      Fail(where + "column " + std::to_string(i + 1) +
           ": expected a column name, got an empty field (header: '" + std::string(Trim(line)) +
           "')");
    }
    const size_t dot = field.find('.');
    const std::string name(field.substr(0, dot));
    const bool is_vector = dot != std::string_view::npos;
    const int component = is_vector ? ParseComponent(field.substr(dot + 1)) : 0;
    if (!internal::IsIdentifier(name) || component < 0) {
      Fail(where + ColumnLabel(i, field) +
           ": expected a column name NAME (a scalar signal) or NAME.INDEX (component INDEX = 0, "
           "1, ... of a vector signal), NAME a letter or '_' followed by letters, digits or '_', "
           "got '" +
           std::string(field) + "'");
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
      Fail(where + ColumnLabel(i, field) + ": duplicate column, expected each name once, got '" +
           std::string(field) + "' again after " + ColumnLabel(previous->second, field));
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
  std::string line;
  int line_number = 0;
  if (!std::getline(in, line)) {
    Fail(source + ": empty file: expected a header row naming the columns (e.g. 'p.0,p.1')");
  }
  ++line_number;
  // A byte order mark, as spreadsheet programs write, is not part of the first name.
  if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
  if (Trim(line).empty()) {
    Fail(Location(source, 1) +
         "expected a header row naming the columns (e.g. 'p.0,p.1'), got a blank line");
  }
  const HeaderColumns header = ParseHeader(line, source);
  const int width = static_cast<int>(header.columns.size());

  std::vector<double> values;  // row-major, `width` per sample
  int length = 0;
  int first_blank_line = 0;  // a blank line is allowed only if nothing follows it
  while (std::getline(in, line)) {
    ++line_number;
    const std::string_view text = Trim(line);
    if (text.empty()) {
      if (first_blank_line == 0) first_blank_line = line_number;
      continue;
    }
    if (first_blank_line != 0) {
      Fail(Location(source, first_blank_line) +
           "blank line inside the data: expected blank lines only after the last row, got one "
           "before the data on line " +
           std::to_string(line_number));
    }
    const std::vector<std::string_view> fields = SplitFields(text);
    if (static_cast<int>(fields.size()) != width) {
      Fail(Location(source, line_number) + "expected " + std::to_string(width) +
           " fields as in the header, got " + std::to_string(fields.size()));
    }
    for (int i = 0; i < width; ++i) {
      double value = 0;
      const std::string problem = internal::ParseFiniteNumber(fields[i], &value);
      if (!problem.empty()) {
        Fail(Location(source, line_number) + ColumnLabel(i, header.columns[i].name) + ": " +
             problem);
      }
      values.push_back(value);
    }
    ++length;
  }
  if (in.bad()) Fail(source + ": read error after line " + std::to_string(line_number));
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
