#include "tests/support/decimal_comma_locale.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>
#include <string>

namespace ltldmp::test {
namespace {

std::string Printf(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.2f", value);
  return buffer;
}

std::string Streamed(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

TEST(DecimalCommaLocale, SwitchesPrintfAndNewStreamsAndPutsThemBack) {
  ASSERT_EQ(Printf(0.5), "0.50");
  {
    const DecimalCommaLocale comma;
    if (!comma.active()) GTEST_SKIP() << comma.why_not();
    EXPECT_EQ(Printf(0.5), "0,50");
    EXPECT_EQ(Streamed(0.25), "0,25");
  }
  EXPECT_EQ(Printf(0.5), "0.50");
  EXPECT_EQ(Streamed(0.25), "0.25");
}

}  // namespace
}  // namespace ltldmp::test
