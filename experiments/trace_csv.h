#pragma once
// Reading a trace (the time-varying signals a formula is checked on) from a CSV file, for the
// `check` command and for tests. The header row names the columns: a column `p` is a scalar
// signal p, columns `p.0, p.1, ...` together make the vector signal p (components contiguous
// from 0, in any column order). Every following row is one sample. Every bad input throws
// base::InputError naming the file, the 1-based line, the column (name and 1-based
// number), what was expected and what was got.

#include <filesystem>
#include <istream>
#include <string>

#include "base/input_error.h"
#include "learn/ltl/compile.h"

namespace ltldmp::experiments {

// A trace together with the signature that names its signals. Signals appear in the
// signature in the order of their first column in the header; `trace.constants` is empty.
struct TraceData {
  learn::ltl::Signature signature;
  learn::ltl::Trace trace;  // trace.signals[k] is T x signature.signals()[k].dim, T >= 1
};

// Reads `path`. Throws base::InputError when the file cannot be read or its content is
// malformed (see ParseTraceCsv).
TraceData ReadTraceCsv(const std::filesystem::path& path);

// Parses CSV text from `in`; `source` names the input in error messages (usually the path).
// The dialect is base/csv.h's (fields may be quoted); accepted besides: optional spaces or tabs
// around a field, blank lines at the end. Text found in the file is shown escaped
// (base::Quote), so a binary file gives a printable message. Throws base::InputError for
// malformed CSV, an empty input, a header column that is not `name` or `name.index`, a duplicate or
// missing vector component, a name used both as a scalar and as a vector, a data row with the wrong
// number of fields, an empty field, text that is not a number, a NaN or infinite value, a blank
// line followed by more data, and a header without data rows.
TraceData ParseTraceCsv(std::istream& in, const std::string& source);

}  // namespace ltldmp::experiments
