#pragma once
// Checking the message of an exception: ThrowMessage runs code that must throw and returns the
// message, so a test can compare it exactly or look for parts of it; ExpectContainsAll looks
// for several parts at once. Needs gtest only, so every test folder can use it.

#include <gtest/gtest.h>

#include <exception>
#include <initializer_list>
#include <string>

namespace ltldmp::test {

namespace internal {

// The message of the exception being handled (call only inside a catch block).
inline std::string CurrentExceptionMessage() {
  try {
    throw;
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "(not a std::exception)";
  }
}

}  // namespace internal

// Runs `f` and returns the what() of the E it throws. If `f` throws nothing, or throws an
// exception that is not an E, the test fails (the failure shows the other exception's message)
// and the result is "", which no expected message equals.
template <typename E = std::exception, typename F>
std::string ThrowMessage(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (...) {
    ADD_FAILURE() << "expected an exception of another type, got one with the message: "
                  << internal::CurrentExceptionMessage();
    return "";
  }
  ADD_FAILURE() << "expected an exception, but nothing was thrown";
  return "";
}

// Expects `text` to contain every one of `parts`; each missing part is a failure that shows
// the part and the whole text.
inline void ExpectContainsAll(const std::string& text, std::initializer_list<std::string> parts) {
  for (const std::string& part : parts) {
    EXPECT_NE(text.find(part), std::string::npos)
        << "expected to contain: " << part << "\nbut the text is: " << text;
  }
}

}  // namespace ltldmp::test
