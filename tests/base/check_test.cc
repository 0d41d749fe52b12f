#include "base/check.h"

#include <gtest/gtest.h>

#include <string>

#include "base/uniform.h"

namespace ltldmp::base {
namespace {

int CallCount(int* calls) { return ++*calls; }

TEST(Demand, PassingChecksDoNothingAndEvaluateOnce) {
  int calls = 0;
  LTLDMP_DEMAND(CallCount(&calls) == 1);
  LTLDMP_DEMAND_EQ(CallCount(&calls), 2);
  LTLDMP_DEMAND_LT(1, CallCount(&calls));
  EXPECT_EQ(calls, 3);
}

TEST(DemandDeathTest, NamesTheFileTheLineAndTheCondition) {
  const int rows = 3;
  EXPECT_DEATH(LTLDMP_DEMAND(rows == 4),
               "internal error at .*check_test.cc:[0-9]+: check 'rows == 4' failed");
}

TEST(DemandDeathTest, ComparisonsPrintBothValues) {
  const int rows = 3;
  const double limit = 2.5;
  EXPECT_DEATH(LTLDMP_DEMAND_EQ(rows, 4), "check 'rows == 4' failed: left is 3, right is 4");
  EXPECT_DEATH(LTLDMP_DEMAND_LE(rows, limit),
               "check 'rows <= limit' failed: left is 3, right is 2.5");
}

TEST(Uniform, DrawsAreMultiplesOfTwoToTheMinus53InTheUnitInterval) {
  EXPECT_EQ(UnitFromBits(0), 0.0);
  EXPECT_EQ(UnitFromBits(~std::uint64_t{0}), 1.0 - 0x1.0p-53);
  EXPECT_EQ(UnitFromBits(std::uint64_t{1} << 11), 0x1.0p-53);
  std::mt19937_64 a(42), b(42);
  for (int i = 0; i < 1000; ++i) {
    const double u = UniformUnit(a);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    ASSERT_EQ(u, UnitFromBits(b()));
  }
}

// The standard fixes mt19937_64's 10000th output, so this pins the draws on every platform.
TEST(Uniform, TheSameSeedGivesTheSameDrawsOnEveryPlatform) {
  std::mt19937_64 random;
  random.discard(9999);
  EXPECT_EQ(UniformUnit(random), UnitFromBits(9981545732273789042ull));
}

}  // namespace
}  // namespace ltldmp::base
