#pragma once
// Scalars as the user wrote them in a file (a YAML value, a setting's text), checked the same
// way everywhere: numbers parsed locale-free (base/parse_number.h) within a range, Booleans
// from the YAML 1.2 core schema, and every error a ConfigError "<where>: <what>: expected
// <expected>, got <got>" that carries the value's field path. No yaml-cpp here: settings.h and
// the experiment kinds use it too (yaml_input.h reads nodes with it).

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "experiments/runner/config_error.h"

namespace ltldmp::experiments::runner {

// Where a value is and how errors about it name it.
struct FieldAt {
  SourceLocation at;
  std::string field;  // path as data, e.g. "table.columns"; "" for a whole document
  std::string label;  // how messages name it, e.g. "setting 'epochs'"; empty: `field`

  // The label, or the field when there is none, or "the top level" for the document.
  std::string Name() const;
  // Throws ConfigError("<at>: <Name()>: expected <expected>, got <got>") with field().
  [[noreturn]] void Reject(const std::string& expected, const std::string& got) const;
};

// "a, b, c": allowed names in an `expected` part.
std::string JoinNames(const std::vector<std::string>& names);

// "line 3, column 5": where an earlier entry was, for "got 'x' again (first at ...)".
std::string LineAndColumn(const SourceLocation& location);

// A closed range of numbers, or half-open when `exclude_minimum`. The defaults allow every
// finite number.
struct NumberRange {
  double minimum = -std::numeric_limits<double>::infinity();
  double maximum = std::numeric_limits<double>::infinity();
  bool exclude_minimum = false;

  bool Contains(double value) const;
  // "a finite number", "a number from 0 to 10", "a number > 0 and <= 10", "a number >= 0".
  std::string Describe() const;
};

// A closed range of integers; the defaults allow every int64.
struct IntegerRange {
  std::int64_t minimum = std::numeric_limits<std::int64_t>::min();
  std::int64_t maximum = std::numeric_limits<std::int64_t>::max();

  // "an integer", "an integer from 1 to 100000", "an integer >= 0".
  std::string Describe() const;
};

// Scalars as text: `plain` says whether the YAML scalar was unquoted, and numbers and
// Booleans must be (a quoted "3" is text). Each throws ConfigError at `place` naming what was
// expected, e.g. "setting 'epochs': expected an integer from 1 to 100000, got '0'".
double ParseNumberText(std::string_view text, bool plain, const NumberRange& range,
                       const FieldAt& place);
std::int64_t ParseIntegerText(std::string_view text, bool plain, const IntegerRange& range,
                              const FieldAt& place);
// The YAML 1.2 core schema Booleans true/True/TRUE, false/False/FALSE; yes/on are refused as
// ambiguous (YAML 1.1 reads them as true).
bool ParseBoolText(std::string_view text, bool plain, const FieldAt& place);
// What "got" shows for a scalar: Quote(text), and for a quoted one a hint to drop the quotes.
std::string DescribeScalar(std::string_view text, bool plain);

}  // namespace ltldmp::experiments::runner
