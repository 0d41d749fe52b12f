#pragma once
// The pieces of the JSON that `ltldmp check --json` and `ltldmp sim --json` print: numbers and
// strings, locale-free (base/format_number.h), for Python's json, jq and the tests to read.

#include <string>
#include <string_view>

namespace ltldmp::experiments {

/// `value` as a JSON number: the shortest text that reads back as the same double
/// (base::FormatShortest: "0.1", "-2.5e-07", "5"), or null when it is not finite (JSON has no
/// NaN or Infinity).
std::string JsonNumber(double value);

/// `text` as a JSON string: between double quotes, with '"', '\\' and control characters
/// escaped (\n, \t, \r, else \u00XX). Bytes from 0x80 up pass as they are (UTF-8 stays UTF-8).
std::string JsonString(std::string_view text);

}  // namespace ltldmp::experiments
