#pragma once
// Small checks shared by the CSV reader and the command line, so that numbers and names are
// accepted and reported the same way everywhere. Numbers use std::from_chars because it
// ignores the locale and reports exactly how much of the text it read (std::stod accepts
// "1.5abc" and depends on LC_NUMERIC).

#include <string>
#include <string_view>

namespace ltldmp::experiments::internal {

// Parses all of `text` (no surrounding spaces) as a finite double, an optional leading '+'
// allowed. On success stores the value in `*value` and returns an empty string; otherwise
// returns what went wrong in the form "expected ..., got '...'", ready to follow a location.
std::string ParseFiniteNumber(std::string_view text, double* value);

// Whether `name` can name a signal or constant in a formula: a letter or '_' followed by
// letters, digits or '_'.
bool IsIdentifier(std::string_view name);

}  // namespace ltldmp::experiments::internal
