#include "experiments/json_output.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "base/parse_number.h"

namespace ltldmp::experiments {
namespace {

TEST(JsonNumber, IsTheShortestTextOfTheSameDouble) {
  EXPECT_EQ(JsonNumber(0.1), "0.1");
  EXPECT_EQ(JsonNumber(5), "5");
  EXPECT_EQ(JsonNumber(-0.0), "-0");
  EXPECT_EQ(JsonNumber(-2.5e-7), "-2.5e-07");
  EXPECT_EQ(JsonNumber(6.199999999999539), "6.199999999999539");
  std::mt19937_64 random(17);
  std::uniform_real_distribution<double> uniform(-1e6, 1e6);
  for (int trial = 0; trial < 1000; ++trial) {
    const double value = uniform(random) * std::pow(10.0, static_cast<int>(random() % 40) - 20);
    double parsed = 0;
    ASSERT_EQ(base::ParseFiniteNumber(JsonNumber(value), &parsed), "") << JsonNumber(value);
    ASSERT_EQ(parsed, value) << JsonNumber(value);
  }
}

TEST(JsonNumber, NonFiniteIsNull) {
  EXPECT_EQ(JsonNumber(std::numeric_limits<double>::quiet_NaN()), "null");
  EXPECT_EQ(JsonNumber(std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(JsonNumber(-std::numeric_limits<double>::infinity()), "null");
}

TEST(JsonString, EscapesQuotesBackslashesAndControlCharacters) {
  EXPECT_EQ(JsonString("plain"), "\"plain\"");
  EXPECT_EQ(JsonString(""), "\"\"");
  EXPECT_EQ(JsonString("a \"b\" \\c"), R"("a \"b\" \\c")");
  EXPECT_EQ(JsonString("line\nnext\ttab\rret"), R"("line\nnext\ttab\rret")");
  EXPECT_EQ(JsonString(std::string("\x01\x1f", 2)), R"("\u0001\u001f")");
  EXPECT_EQ(JsonString(std::string("nul\0end", 7)), R"("nul\u0000end")");
  EXPECT_EQ(JsonString("t = 1.25 s \u00b1 0.5"), "\"t = 1.25 s \u00b1 0.5\"");  // UTF-8 as is
}

TEST(FormatJson, WritesEveryKindCompactlyWithMembersInOrder) {
  const JsonValue value = JsonObject{
      {"z", nullptr},
      {"a", true},
      {"n", -9223372036854775807LL - 1},
      {"u", 18446744073709551615ULL},
      {"x", 0.1},
      {"nan", std::numeric_limits<double>::quiet_NaN()},
      {"s", "say \"hi\"\n"},
      {"list", JsonArray{1, false, JsonArray{}, JsonObject{}}},
      {"key \"quoted\"", JsonObject{{"inner", 2.5e-7}}}};
  EXPECT_EQ(FormatJson(value),
            R"({"z":null,"a":true,"n":-9223372036854775808,"u":18446744073709551615,"x":0.1,)"
            R"("nan":null,"s":"say \"hi\"\n","list":[1,false,[],{}],)"
            R"("key \"quoted\"":{"inner":2.5e-07}})");
  EXPECT_EQ(FormatJson(JsonArray{}), "[]");
  EXPECT_EQ(FormatJson(JsonValue()), "null");
}

TEST(FormatJson, NumbersAreJsonNumbersAtAnyDepth) {
  std::mt19937_64 random(23);
  std::uniform_real_distribution<double> uniform(-1e3, 1e3);
  for (int trial = 0; trial < 200; ++trial) {
    const double value = uniform(random) * std::pow(10.0, static_cast<int>(random() % 20) - 10);
    EXPECT_EQ(FormatJson(JsonArray{JsonObject{{"v", value}}}),
              "[{\"v\":" + JsonNumber(value) + "}]");
  }
}

}  // namespace
}  // namespace ltldmp::experiments
