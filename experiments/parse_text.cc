#include "experiments/parse_text.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <system_error>

namespace ltldmp::experiments::internal {

std::string ParseFiniteNumber(std::string_view text, double* value) {
  const std::string quoted = "'" + std::string(text) + "'";
  if (text.empty()) return "expected a number, got an empty field";
  std::string_view digits = text;
  // from_chars rejects a leading '+', which people do write; "+-1" stays an error.
  if (digits.size() > 1 && digits[0] == '+' && digits[1] != '-' && digits[1] != '+') {
    digits.remove_prefix(1);
  }
  double parsed = 0;
  const char* end = digits.data() + digits.size();
  const auto [stop, error] = std::from_chars(digits.data(), end, parsed);
  if (error == std::errc::result_out_of_range) {
    return "expected a number within the range of a double (magnitude 2.2e-308 to 1.8e308 "
           "or 0), got " +
           quoted;
  }
  if (error != std::errc() || stop != end) return "expected a number, got " + quoted;
  if (!std::isfinite(parsed)) return "expected a finite number (no NaN or Inf), got " + quoted;
  *value = parsed;
  return {};
}

bool IsIdentifier(std::string_view name) {
  const auto is_alpha = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
  };
  const auto is_alnum = [&](char c) { return is_alpha(c) || (c >= '0' && c <= '9'); };
  return !name.empty() && is_alpha(name[0]) && std::all_of(name.begin(), name.end(), is_alnum);
}

}  // namespace ltldmp::experiments::internal
