#pragma once
// The exception for input a user got wrong: a malformed file, a bad option, a value out of its
// range. The message is complete and meant for the user (callers print it after "error: ");
// it says where, what was expected and what was found. Programmer errors are not reported this
// way but by LTLDMP_DEMAND (check.h).

#include <stdexcept>

namespace ltldmp::base {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ltldmp::base
