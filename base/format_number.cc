#include "base/format_number.h"

#include <charconv>
#include <cmath>
#include <system_error>

#include "base/check.h"

namespace ltldmp::base {
namespace {

// Fixed notation of the largest double (309 integer digits), its sign, the point and
// kMaxFormatDigits decimals fit; so does every shortest or %g form.
constexpr int kBufferSize = 1 + 309 + 1 + kMaxFormatDigits + 8;

std::string NonFinite(double value) {
  if (std::isnan(value)) return "nan";
  return value < 0 ? "-inf" : "inf";
}

template <typename... Format>
std::string ToChars(double value, Format... format) {
  if (!std::isfinite(value)) return NonFinite(value);
  char buffer[kBufferSize];
  const std::to_chars_result written =
      std::to_chars(buffer, buffer + sizeof(buffer), value, format...);
  LTLDMP_DEMAND(written.ec == std::errc());
  return std::string(buffer, written.ptr);
}

}  // namespace

std::string FormatShortest(double value) { return ToChars(value); }

std::string FormatSignificant(double value, int digits) {
  LTLDMP_DEMAND(digits >= 1 && digits <= kMaxFormatDigits);
  return ToChars(value, std::chars_format::general, digits);
}

std::string FormatFixed(double value, int decimals) {
  LTLDMP_DEMAND(decimals >= 0 && decimals <= kMaxFormatDigits);
  return ToChars(value, std::chars_format::fixed, decimals);
}

}  // namespace ltldmp::base
