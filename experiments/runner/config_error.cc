#include "experiments/runner/config_error.h"

#include <cstdio>

namespace ltldmp::experiments::runner {

std::string SourceLocation::ToString() const {
  if (line <= 0) return description;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

void ThrowConfigError(const SourceLocation& where, const std::string& what,
                      const std::string& expected, const std::string& got) {
  throw ConfigError(where.ToString() + ": " + what + ": expected " + expected + ", got " + got);
}

std::string Quote(const std::string& text) {
  // A value can be a whole multi-line block; a message line should stay readable.
  constexpr size_t kMaxShown = 60;
  std::string quoted = "'";
  for (size_t i = 0; i < text.size() && i < kMaxShown; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      quoted += "\\n";
    } else if (c == '\t') {
      quoted += "\\t";
    } else if (c < 0x20) {
      char escaped[8];
      std::snprintf(escaped, sizeof(escaped), "\\x%02x", c);
      quoted += escaped;
    } else {
      quoted += static_cast<char>(c);
    }
  }
  if (text.size() > kMaxShown) quoted += "...";
  return quoted + "'";
}

}  // namespace ltldmp::experiments::runner
