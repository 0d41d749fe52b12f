#include "base/parse_number.h"

#include <gtest/gtest.h>

#include <clocale>
#include <cmath>
#include <cstring>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

namespace ltldmp::base {
namespace {

TEST(ParseFiniteNumber, ReadsWholeNumbers) {
  double value = 0;
  EXPECT_EQ(ParseFiniteNumber("1.5", &value), "");
  EXPECT_EQ(value, 1.5);
  EXPECT_EQ(ParseFiniteNumber("+2e-3", &value), "");
  EXPECT_EQ(value, 2e-3);
  EXPECT_EQ(ParseFiniteNumber("-0", &value), "");
  EXPECT_TRUE(std::signbit(value));
}

TEST(ParseFiniteNumber, RoundTripsRandomDoublesExactly) {
  std::mt19937_64 random(5);
  for (int trial = 0; trial < 5000; ++trial) {
    double original;
    do {
      const std::uint64_t bits = random();
      std::memcpy(&original, &bits, sizeof(original));
    } while (!std::isfinite(original));
    char text[32];
    std::snprintf(text, sizeof(text), "%.17g", original);
    double parsed = 0;
    ASSERT_EQ(ParseFiniteNumber(text, &parsed), "") << text;
    ASSERT_EQ(parsed, original) << text;
  }
}

TEST(ParseFiniteNumber, RejectsWithTheReason) {
  double value = 7;
  EXPECT_EQ(ParseFiniteNumber("", &value), "expected a number, got an empty field");
  EXPECT_EQ(ParseFiniteNumber("1.5abc", &value), "expected a number, got '1.5abc'");
  EXPECT_EQ(ParseFiniteNumber(" 1", &value), "expected a number, got ' 1'");
  EXPECT_EQ(ParseFiniteNumber("+-1", &value), "expected a number, got '+-1'");
  EXPECT_EQ(ParseFiniteNumber("nan", &value), "expected a finite number (no NaN or Inf), got 'nan'");
  EXPECT_EQ(ParseFiniteNumber("-inf", &value),
            "expected a finite number (no NaN or Inf), got '-inf'");
  EXPECT_NE(ParseFiniteNumber("1e999", &value).find("within the range of a double"),
            std::string::npos);
  EXPECT_EQ(ParseFiniteNumber("\x01\xff", &value), "expected a number, got '\\x01\\xff'");
  EXPECT_EQ(value, 7) << "a failed parse leaves the value";
}

TEST(ParseFiniteNumber, IgnoresTheLocale) {
  // A locale with a decimal comma, where installed; "C" otherwise, and the test still holds.
  const char* previous = std::setlocale(LC_NUMERIC, nullptr);
  const std::string saved = previous != nullptr ? previous : "C";
  std::setlocale(LC_NUMERIC, "de_DE.UTF-8");
  double value = 0;
  EXPECT_EQ(ParseFiniteNumber("0.25", &value), "");
  EXPECT_EQ(value, 0.25);
  EXPECT_NE(ParseFiniteNumber("0,25", &value), "");
  std::setlocale(LC_NUMERIC, saved.c_str());
}

TEST(ParseInteger, ReadsWithinTheRange) {
  std::int64_t value = 0;
  EXPECT_EQ(ParseInteger("42", 0, 100, &value), "");
  EXPECT_EQ(value, 42);
  EXPECT_EQ(ParseInteger("+7", 0, 100, &value), "");
  EXPECT_EQ(value, 7);
  EXPECT_EQ(ParseInteger("-3", -5, 5, &value), "");
  EXPECT_EQ(value, -3);
  const std::int64_t big = std::numeric_limits<std::int64_t>::max();
  EXPECT_EQ(ParseInteger(std::to_string(big), 0, big, &value), "");
  EXPECT_EQ(value, big);
}

TEST(ParseInteger, RejectsWithTheRange) {
  std::int64_t value = 9;
  EXPECT_EQ(ParseInteger("101", 0, 100, &value),
            "expected an integer from 0 to 100, got '101'");
  EXPECT_EQ(ParseInteger("1.5", 0, 100, &value), "expected an integer from 0 to 100, got '1.5'");
  EXPECT_EQ(ParseInteger("99999999999999999999", 0, 100, &value),
            "expected an integer from 0 to 100, got '99999999999999999999'");
  EXPECT_EQ(ParseInteger("", 1, 2, &value), "expected an integer from 1 to 2, got an empty field");
  EXPECT_EQ(value, 9);
}

TEST(IsIdentifier, LettersDigitsAndUnderscores) {
  EXPECT_TRUE(IsIdentifier("o2"));
  EXPECT_TRUE(IsIdentifier("_x"));
  EXPECT_FALSE(IsIdentifier("2o"));
  EXPECT_FALSE(IsIdentifier(""));
  EXPECT_FALSE(IsIdentifier("a-b"));
}

TEST(TrimBlanks, RemovesSpacesAndTabsAtTheEnds) {
  EXPECT_EQ(TrimBlanks(" \t1.5 \t"), "1.5");
  EXPECT_EQ(TrimBlanks("a b"), "a b");
  EXPECT_EQ(TrimBlanks("  "), "");
}

}  // namespace
}  // namespace ltldmp::base
