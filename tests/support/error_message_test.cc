#include "tests/support/error_message.h"

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "base/input_error.h"

namespace ltldmp::test {
namespace {

TEST(ThrowMessage, ReturnsTheMessageOfTheExpectedType) {
  EXPECT_EQ(ThrowMessage<base::InputError>([] { throw base::InputError("bad x"); }), "bad x");
  // A derived type is an E too; without E any std::exception counts.
  EXPECT_EQ(ThrowMessage<std::logic_error>([] { throw std::out_of_range("index 3"); }), "index 3");
  EXPECT_EQ(ThrowMessage([] { throw std::runtime_error("disk full"); }), "disk full");
}

TEST(ThrowMessage, NothingThrownIsAFailure) {
  std::string message = "unset";
  EXPECT_NONFATAL_FAILURE(message = ThrowMessage<base::InputError>([] {}),
                          "expected an exception, but nothing was thrown");
  EXPECT_EQ(message, "");
}

TEST(ThrowMessage, AnotherTypeIsAFailureThatShowsItsMessage) {
  std::string message = "unset";
  EXPECT_NONFATAL_FAILURE(
      message = ThrowMessage<base::InputError>([] { throw std::runtime_error("disk full"); }),
      "expected an exception of another type, got one with the message: disk full");
  EXPECT_EQ(message, "");
  EXPECT_NONFATAL_FAILURE(ThrowMessage([] { throw 42; }), "(not a std::exception)");
}

TEST(ExpectContainsAll, PassesWhenEveryPartIsThere) {
  ExpectContainsAll("column 3: unknown name 'foo'", {"column 3", "'foo'", ""});
}

TEST(ExpectContainsAll, EachMissingPartIsAFailureNamingIt) {
  EXPECT_NONFATAL_FAILURE(ExpectContainsAll("column 3: unknown name", {"column 3", "'bar'"}),
                          "expected to contain: 'bar'");
  EXPECT_NONFATAL_FAILURE(ExpectContainsAll("", {"x"}), "but the text is: ");
}

}  // namespace
}  // namespace ltldmp::test
