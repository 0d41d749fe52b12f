#pragma once
// The exceptions for what a user can fix (base/README.md, "Errors"): input a user got wrong
// (a malformed file, a bad option, a value out of its range) and, a kind of it, a call made in
// a state that does not allow it (stepping an environment before its reset). The message is
// complete and meant for the user (callers print it after "error: "); it says where, what was
// expected and what was found. Programmer errors are not reported this way but by
// LTLDMP_DEMAND (check.h).

#include <stdexcept>

namespace ltldmp::base {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A call the object's state does not allow yet or any more; the message says what to call
/// first. Python raises RuntimeError for it (ValueError for the other input errors).
class UsageError : public InputError {
 public:
  using InputError::InputError;
};

}  // namespace ltldmp::base
