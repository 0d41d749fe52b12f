#include "base/parse_number.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <system_error>

#include "base/quote.h"

namespace ltldmp::base {
namespace {

// from_chars rejects a leading '+', which people do write; "+-1" and "++1" stay errors.
std::string_view WithoutPlus(std::string_view text) {
  if (text.size() > 1 && text[0] == '+' && text[1] != '-' && text[1] != '+') {
    text.remove_prefix(1);
  }
  return text;
}

}  // namespace

std::string ParseFiniteNumber(std::string_view text, double* value) {
  if (text.empty()) return "expected a number, got an empty field";
  const std::string_view digits = WithoutPlus(text);
  double parsed = 0;
  const char* end = digits.data() + digits.size();
  const auto [stop, error] = std::from_chars(digits.data(), end, parsed);
  if (error == std::errc::result_out_of_range) {
    return "expected a number within the range of a double (magnitude 2.2e-308 to 1.8e308 "
           "or 0), got " +
           Quote(text);
  }
  if (error != std::errc() || stop != end) return "expected a number, got " + Quote(text);
  if (!std::isfinite(parsed)) {
    return "expected a finite number (no NaN or Inf), got " + Quote(text);
  }
  *value = parsed;
  return {};
}

std::string ParseInteger(std::string_view text, std::int64_t minimum, std::int64_t maximum,
                         std::int64_t* value) {
  const std::string range =
      "an integer from " + std::to_string(minimum) + " to " + std::to_string(maximum);
  if (text.empty()) return "expected " + range + ", got an empty field";
  const std::string_view digits = WithoutPlus(text);
  std::int64_t parsed = 0;
  const char* end = digits.data() + digits.size();
  const auto [stop, error] = std::from_chars(digits.data(), end, parsed);
  if (error == std::errc() && stop == end && parsed >= minimum && parsed <= maximum) {
    *value = parsed;
    return {};
  }
  return "expected " + range + ", got " + Quote(text);
}

bool IsIdentifier(std::string_view name) {
  const auto is_alpha = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
  };
  const auto is_alnum = [&](char c) { return is_alpha(c) || (c >= '0' && c <= '9'); };
  return !name.empty() && is_alpha(name[0]) && std::all_of(name.begin(), name.end(), is_alnum);
}

std::string_view TrimBlanks(std::string_view text) {
  const size_t first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const size_t last = text.find_last_not_of(" \t");
  return text.substr(first, last - first + 1);
}

}  // namespace ltldmp::base
