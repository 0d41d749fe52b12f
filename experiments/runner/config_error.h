#pragma once
// Where a setting value or a config entry came from, and the exception for input a user got
// wrong in an experiment, scene or figures file. Every message has the shape
//   <file>:<line>:<col>: <what>: expected <expected>, got <got>
// so an editor can jump to the place and the user sees both what was wanted and what was there.

#include <string>
#include <utility>

#include "base/input_error.h"
#include "base/quote.h"

namespace ltldmp::experiments::runner {

// A place in a YAML file (line and column 1-based), or, when line == 0, a description of where
// a value came from that has no place in a file, e.g. "the default of setting 'epochs'".
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;
  std::string description;

  // "exp.yaml:3:9", or the description when there is no line.
  std::string ToString() const;
};

// Bad input in an experiment file, a scene or figures file, or a results folder. The message is
// complete (see the file comment); callers print it after "error: ". `field()` is the path of
// the value that is wrong, as data, so a caller can act on it without reading the message:
// "settings.epochs" (a run's setting, given under settings or grid), "grid.seed",
// "pour.ball_count", "figures[2].seed"; empty when the error is about no single value (an
// unreadable file, invalid YAML).
class ConfigError : public base::InputError {
 public:
  explicit ConfigError(const std::string& message, std::string field = "")
      : base::InputError(message), field_(std::move(field)) {}

  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

// Throws ConfigError("<where>: <what>: expected <expected>, got <got>") for `field`.
[[noreturn]] void ThrowConfigError(const SourceLocation& where, const std::string& what,
                                   const std::string& expected, const std::string& got,
                                   const std::string& field = "");

// How the "got" part of a message shows text from the file: in single quotes, escaped, long
// text cut (base/quote.h).
using base::Quote;

}  // namespace ltldmp::experiments::runner
