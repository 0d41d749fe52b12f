#include "experiments/runner/config_error.h"

namespace ltldmp::experiments::runner {

std::string SourceLocation::ToString() const {
  if (line <= 0) return description;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

void ThrowConfigError(const SourceLocation& where, const std::string& what,
                      const std::string& expected, const std::string& got) {
  throw ConfigError(where.ToString() + ": " + what + ": expected " + expected + ", got " + got);
}

}  // namespace ltldmp::experiments::runner
