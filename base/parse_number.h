#pragma once
// Reading numbers from text the user wrote (CSV fields, command-line values, YAML scalars),
// the same way everywhere: the whole text must be the number, a leading '+' is allowed, the
// locale is ignored (std::stod follows LC_NUMERIC and accepts "1.5abc"), and what went wrong
// comes back as text of the form "expected ..., got '...'" to follow a location.

#include <cstdint>
#include <string>
#include <string_view>

namespace ltldmp::base {

// Parses all of `text` (no surrounding spaces) as a finite double. On success stores it in
// `*value` and returns an empty string; otherwise returns the reason and leaves `*value`.
std::string ParseFiniteNumber(std::string_view text, double* value);

// Parses all of `text` as a decimal integer in [minimum, maximum]. Same contract.
std::string ParseInteger(std::string_view text, std::int64_t minimum, std::int64_t maximum,
                         std::int64_t* value);

// Whether `name` is an identifier: a letter or '_' followed by letters, digits or '_'.
bool IsIdentifier(std::string_view name);

// `text` without leading and trailing spaces and tabs.
std::string_view TrimBlanks(std::string_view text);

}  // namespace ltldmp::base
