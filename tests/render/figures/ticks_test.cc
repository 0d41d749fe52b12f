#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "render/figures/plot.h"
#include "tests/support/error_message.h"

namespace ltldmp::figures {
namespace {

using ::ltldmp::test::ThrowMessage;
using ::testing::HasSubstr;

bool IsRoundStep(double step) {
  const double e = std::floor(std::log10(step));
  const double m = step / std::pow(10.0, e);
  for (double nice : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (std::abs(m - nice) < 1e-6) return true;
  }
  return false;
}

TEST(NiceTicks, UnitRangeGivesTenths) {
  const std::vector<double> ticks = NiceTicks(0.0, 1.0);
  ASSERT_EQ(ticks.size(), 6u);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(ticks[i], 0.2 * i, 1e-12);
}

TEST(NiceTicks, RandomRangesGiveThreeToTenRoundTicksInside) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> exponent(-7.0, 7.0);
  std::uniform_int_distribution<int> target(3, 8);
  constexpr int kNumTrials = 20000;
  for (int trial = 0; trial < kNumTrials; ++trial) {
    const double span = std::pow(10.0, exponent(rng));
    const double centre = unit(rng) * std::pow(10.0, exponent(rng));
    const double lo = centre - span / 2, hi = centre + span / 2;
    // Ranges narrower than a millionth of their magnitude lose the step to rounding; a plot of
    // such data needs an offset, which is out of scope.
    if (span < 1e-6 * std::abs(centre)) continue;
    const int t = target(rng);
    const std::vector<double> ticks = NiceTicks(lo, hi, t);
    SCOPED_TRACE("range [" + std::to_string(lo) + ", " + std::to_string(hi) + "] target " +
                 std::to_string(t));
    ASSERT_GE(ticks.size(), 3u);
    ASSERT_LE(ticks.size(), 10u);
    const double tol = 1e-9 * (hi - lo);
    for (double v : ticks) {
      EXPECT_GE(v, lo - tol);
      EXPECT_LE(v, hi + tol);
    }
    const double step = ticks[1] - ticks[0];
    EXPECT_TRUE(IsRoundStep(step)) << "step " << step;
    for (std::size_t i = 1; i < ticks.size(); ++i) {
      EXPECT_NEAR(ticks[i] - ticks[i - 1], step, 1e-6 * step);
    }
    // Ticks are whole multiples of the step (up to rounding of the range's magnitude).
    const double k = ticks[0] / step;
    EXPECT_NEAR(k, std::round(k), 1e-6 * std::max(1.0, std::abs(k)));
  }
}

TEST(NiceTicks, BadRangeNamesTheRange) {
  EXPECT_THAT(ThrowMessage<base::InputError>([] { NiceTicks(1.0, 1.0); }),
              HasSubstr("NiceTicks: range [1, 1] is invalid; expected finite lo < hi"));
  EXPECT_THAT(ThrowMessage<base::InputError>([] { NiceTicks(0.0, std::nan("")); }),
              HasSubstr("range [0, nan]"));
  EXPECT_THAT(ThrowMessage<base::InputError>([] { NiceTicks(0.0, 1.0, 11); }),
              HasSubstr("target is 11; expected 2..10"));
}

TEST(LogTicks, DecadesInsideTheRange) {
  const std::vector<double> ticks = LogTicks(1e-4, 1.0);
  ASSERT_EQ(ticks.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(ticks[i], std::pow(10.0, i - 4), 1e-15);
  const std::vector<double> inner = LogTicks(3e-5, 0.5);
  ASSERT_EQ(inner.size(), 4u);
  EXPECT_NEAR(inner.front(), 1e-4, 1e-16);
  EXPECT_NEAR(inner.back(), 1e-1, 1e-15);
}

TEST(LogTicks, ManyDecadesAreThinnedToAtMostEight) {
  const std::vector<double> ticks = LogTicks(1e-12, 1e3);
  EXPECT_LE(ticks.size(), 8u);
  EXPECT_GE(ticks.size(), 3u);
  for (std::size_t i = 1; i < ticks.size(); ++i) {
    EXPECT_NEAR(std::log10(ticks[i] / ticks[i - 1]), 2.0, 1e-9);
  }
}

TEST(LogTicks, LessThanTwoDecadesAddsTwoAndFiveMultiples) {
  const std::vector<double> ticks = LogTicks(0.3, 4.0);
  ASSERT_EQ(ticks.size(), 3u);
  EXPECT_DOUBLE_EQ(ticks[0], 0.5);
  EXPECT_DOUBLE_EQ(ticks[1], 1.0);
  EXPECT_DOUBLE_EQ(ticks[2], 2.0);
}

TEST(LogTicks, RandomRangesGiveAtLeastTwoTicksInside) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> exponent(-10.0, 10.0);
  std::uniform_real_distribution<double> decades(0.05, 14.0);
  for (int trial = 0; trial < 5000; ++trial) {
    const double lo = std::pow(10.0, exponent(rng));
    const double hi = lo * std::pow(10.0, decades(rng));
    const std::vector<double> ticks = LogTicks(lo, hi);
    ASSERT_GE(ticks.size(), 2u) << lo << " " << hi;
    ASSERT_LE(ticks.size(), 10u) << lo << " " << hi;
    for (double v : ticks) {
      EXPECT_GE(v, lo * (1 - 1e-9));
      EXPECT_LE(v, hi * (1 + 1e-9));
    }
  }
}

TEST(LogTicks, NonPositiveRangeIsRejected) {
  EXPECT_THAT(ThrowMessage<base::InputError>([] { LogTicks(0.0, 1.0); }),
              HasSubstr("LogTicks: range [0, 1] is invalid; expected 0 < lo < hi"));
}

TEST(FormatTick, UsesTheDecimalsTheStepNeeds) {
  EXPECT_EQ(FormatTick(0.30000000000000004, 0.1), "0.3");
  EXPECT_EQ(FormatTick(-0.0, 0.2), "0.0");
  EXPECT_EQ(FormatTick(-1e-17, 0.2), "0.0");
  EXPECT_EQ(FormatTick(-0.0, 1.0), "0");
  EXPECT_EQ(FormatTick(0.25, 0.25), "0.25");
  EXPECT_EQ(FormatTick(2.5, 0.5), "2.5");
  EXPECT_EQ(FormatTick(1000, 200), "1000");
  EXPECT_EQ(FormatTick(-0.05, 0.05), "-0.05");
  EXPECT_EQ(FormatTick(1e7, 1e6), "1e+07");
}

}  // namespace
}  // namespace ltldmp::figures
