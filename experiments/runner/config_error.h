#pragma once
// Where a setting value or a config entry came from, and the exception for input a user got
// wrong in an experiment file. Every message has the shape
//   <file>:<line>:<col>: <what>: expected <expected>, got <got>
// so an editor can jump to the place and the user sees both what was wanted and what was there.

#include <string>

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

// Bad input in an experiment file or a results folder. The message is complete (see the file
// comment); callers print it after "error: ".
class ConfigError : public base::InputError {
 public:
  using base::InputError::InputError;
};

// Throws ConfigError("<where>: <what>: expected <expected>, got <got>").
[[noreturn]] void ThrowConfigError(const SourceLocation& where, const std::string& what,
                                   const std::string& expected, const std::string& got);

// `text` in single quotes, escaped and shortened, for the "got" part of a message.
using base::Quote;

}  // namespace ltldmp::experiments::runner
