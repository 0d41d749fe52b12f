#include "base/format_number.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "base/parse_number.h"
#include "tests/support/decimal_comma_locale.h"

namespace ltldmp::base {
namespace {

constexpr int kNumTrials = 20000;

std::uint64_t Bits(double value) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof(bits));
  return bits;
}

double FromBits(std::uint64_t bits) {
  double value = 0;
  std::memcpy(&value, &bits, sizeof(value));
  return value;
}

// Finite doubles of every kind: random bit patterns (every exponent, subnormals included),
// subnormals and values near the ends of the range, short decimals, halves and eighths (exact
// ties for rounding), both zeros.
std::vector<double> SampleDoubles(std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::vector<double> values = {0.0,
                                -0.0,
                                0.1,
                                1.0 / 3,
                                std::numeric_limits<double>::denorm_min(),
                                -std::numeric_limits<double>::denorm_min(),
                                std::numeric_limits<double>::min(),
                                std::numeric_limits<double>::max(),
                                -std::numeric_limits<double>::max(),
                                1e300,
                                1e-300,
                                123456789012345678.0};
  while (values.size() < static_cast<size_t>(kNumTrials)) {
    const double any = FromBits(random());
    if (std::isfinite(any)) values.push_back(any);
    values.push_back(FromBits(random() % (std::uint64_t{1} << 52)));  // subnormal
    values.push_back(static_cast<double>(static_cast<std::int64_t>(random() % 2000001) - 1000000) /
                     1000);
    values.push_back(
        std::ldexp(static_cast<double>(random() % 100000), -static_cast<int>(random() % 12)));
  }
  return values;
}

std::string Printf(const char* format, int precision, double value) {
  char buffer[512];
  std::snprintf(buffer, sizeof(buffer), format, precision, value);
  return buffer;
}

TEST(FormatShortest, ReadsBackAsTheSameBits) {
  for (const double value : SampleDoubles(1)) {
    const std::string text = FormatShortest(value);
    double parsed = 1;
    ASSERT_EQ(ParseFiniteNumber(text, &parsed), "") << text;
    ASSERT_EQ(Bits(parsed), Bits(value)) << text;  // bits: -0 stays -0
  }
}

// The fewest significant digits whose %g form reads back as `value`.
int FewestDigits(double value) {
  for (int digits = 1; digits < 17; ++digits) {
    double parsed = 0;
    if (ParseFiniteNumber(FormatSignificant(value, digits), &parsed).empty() &&
        Bits(parsed) == Bits(value)) {
      return digits;
    }
  }
  return 17;
}

TEST(FormatShortest, IsNoLongerThanTheShortestPrintfForm) {
  // Shorter when fixed notation beats %g's exponent ("100", not "1e+02"); whole numbers up to
  // 2^64 may be written in full ("-2367059428408176128") when that is shorter.
  for (const double value : SampleDoubles(2)) {
    const std::string printf_form = FormatSignificant(value, FewestDigits(value));
    ASSERT_LE(FormatShortest(value).size(), printf_form.size())
        << FormatShortest(value) << " vs " << printf_form;
  }
}

TEST(FormatShortest, WritesTheseExactly) {
  EXPECT_EQ(FormatShortest(0.1), "0.1");
  EXPECT_EQ(FormatShortest(0.05), "0.05");
  EXPECT_EQ(FormatShortest(1.0 / 3), "0.3333333333333333");
  EXPECT_EQ(FormatShortest(-0.0), "-0");
  EXPECT_EQ(FormatShortest(0.0), "0");
  EXPECT_EQ(FormatShortest(123456), "123456");
  EXPECT_EQ(FormatShortest(1e20), "1e+20");
  EXPECT_EQ(FormatShortest(-2.5e-7), "-2.5e-07");
  EXPECT_EQ(FormatShortest(std::numeric_limits<double>::denorm_min()), "5e-324");
  EXPECT_EQ(FormatShortest(std::numeric_limits<double>::max()), "1.7976931348623157e+308");
}

TEST(FormatSignificant, IsPrintfsGInTheCLocale) {
  for (const double value : SampleDoubles(3)) {
    for (int digits = 1; digits <= kMaxFormatDigits; ++digits) {
      ASSERT_EQ(FormatSignificant(value, digits), Printf("%.*g", digits, value))
          << "digits " << digits;
    }
  }
  EXPECT_EQ(FormatSignificant(0.1, 17), "0.10000000000000001");
  EXPECT_EQ(FormatSignificant(1.0 / 3, 12), "0.333333333333");
  EXPECT_EQ(FormatSignificant(1e-9, 17), "1.0000000000000001e-09");
  EXPECT_EQ(FormatSignificant(200000, 6), "200000");
  EXPECT_EQ(FormatSignificant(2000000, 6), "2e+06");
}

TEST(FormatSignificant, SeventeenDigitsReadBackAsTheSameBits) {
  for (const double value : SampleDoubles(4)) {
    double parsed = 1;
    ASSERT_EQ(ParseFiniteNumber(FormatSignificant(value, 17), &parsed), "");
    ASSERT_EQ(Bits(parsed), Bits(value)) << FormatSignificant(value, 17);
  }
}

TEST(FormatFixed, IsPrintfsFInTheCLocale) {
  for (const double value : SampleDoubles(5)) {
    for (int decimals = 0; decimals <= kMaxFormatDigits; ++decimals) {
      ASSERT_EQ(FormatFixed(value, decimals), Printf("%.*f", decimals, value))
          << "decimals " << decimals;
    }
  }
  EXPECT_EQ(FormatFixed(0.125, 2), "0.12");  // a tie: to even
  EXPECT_EQ(FormatFixed(0.375, 2), "0.38");
  EXPECT_EQ(FormatFixed(2.5, 0), "2");
  EXPECT_EQ(FormatFixed(1.5, 3), "1.500");
  EXPECT_EQ(FormatFixed(-0.0004, 3), "-0.000");
  EXPECT_EQ(FormatFixed(1e20, 1), "100000000000000000000.0");
  EXPECT_EQ(FormatFixed(std::numeric_limits<double>::max(), 17).size(), 309u + 1 + 17);
}

TEST(FormatNumber, NonFiniteValuesAreNanAndInfWhichTheParserNamesAsSuch) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const double value : {nan, -nan, inf, -inf}) {
    const std::string expected = std::isnan(value) ? "nan" : value > 0 ? "inf" : "-inf";
    EXPECT_EQ(FormatShortest(value), expected);
    EXPECT_EQ(FormatSignificant(value, 9), expected);
    EXPECT_EQ(FormatFixed(value, 3), expected);
    double parsed = 7;
    EXPECT_EQ(ParseFiniteNumber(expected, &parsed),
              "expected a finite number (no NaN or Inf), got '" + expected + "'");
  }
}

TEST(FormatNumber, BadDigitCountsAreProgrammerErrors) {
  EXPECT_DEATH(FormatSignificant(1, 0), "check 'digits >= 1 && digits <= kMaxFormatDigits'");
  EXPECT_DEATH(FormatSignificant(1, 18), "check 'digits >= 1");
  EXPECT_DEATH(FormatFixed(1, -1), "check 'decimals >= 0");
  EXPECT_DEATH(FormatFixed(1, 18), "check 'decimals >= 0");
}

TEST(FormatNumber, IgnoresADecimalCommaLocale) {
  const std::vector<double> values = SampleDoubles(6);
  std::vector<std::string> in_c;
  for (const double value : values) {
    in_c.push_back(FormatShortest(value) + " " + FormatSignificant(value, 9) + " " +
                   FormatFixed(value, 3));
  }
  const test::DecimalCommaLocale comma;
  if (!comma.active()) GTEST_SKIP() << comma.why_not();
  ASSERT_EQ(Printf("%.*f", 1, 0.5), "0,5") << "printf should write a comma now";
  for (size_t i = 0; i < values.size(); ++i) {
    ASSERT_EQ(FormatShortest(values[i]) + " " + FormatSignificant(values[i], 9) + " " +
                  FormatFixed(values[i], 3),
              in_c[i]);
  }
}

}  // namespace
}  // namespace ltldmp::base
