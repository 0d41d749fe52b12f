#include "experiments/json_output.h"

#include <cmath>

#include "base/format_number.h"

namespace ltldmp::experiments {

std::string JsonNumber(double value) {
  return std::isfinite(value) ? base::FormatShortest(value) : "null";
}

std::string JsonString(std::string_view text) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string quoted = "\"";
  for (const char c : text) {
    switch (c) {
      case '"':
        quoted += "\\\"";
        break;
      case '\\':
        quoted += "\\\\";
        break;
      case '\n':
        quoted += "\\n";
        break;
      case '\t':
        quoted += "\\t";
        break;
      case '\r':
        quoted += "\\r";
        break;
      default: {
        const auto byte = static_cast<unsigned char>(c);
        if (byte < 0x20) {
          quoted += "\\u00";
          quoted += kHex[byte >> 4];
          quoted += kHex[byte & 0xf];
        } else {
          quoted += c;
        }
      }
    }
  }
  return quoted + "\"";
}

}  // namespace ltldmp::experiments
