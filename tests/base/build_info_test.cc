#include "base/build_info.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <regex>
#include <string>

namespace ltldmp::base {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

TEST(BuildInfoTest, CommitIsTwelveHexDigitsMaybeDirtyOrUnknown) {
  const std::string& commit = ThisBuild().commit;
  EXPECT_TRUE(std::regex_match(commit, std::regex("([0-9a-f]{12}(\\+dirty|\\+unknown)?|unknown)")))
      << commit;
}

TEST(BuildInfoTest, FlagsNameTheCompilerBuildTypeAndArchitecture) {
  const std::string& flags = ThisBuild().flags;
  EXPECT_THAT(flags, StartsWith(LTLDMP_TEST_COMPILER " "));
  EXPECT_THAT(flags, HasSubstr(" " LTLDMP_TEST_BUILD_TYPE " "));
  // The CPU baseline decides numbers; it must be in the record whenever one was chosen.
  EXPECT_THAT(flags, HasSubstr(LTLDMP_TEST_ARCH_FLAGS));
  EXPECT_EQ(flags.find("  "), std::string::npos) << flags;
  EXPECT_EQ(flags.find('"'), std::string::npos) << flags;
}

TEST(BuildInfoTest, CpuModelIsTheKernelsName) {
  const std::string& model = CpuModel();
  EXPECT_FALSE(model.empty());
  EXPECT_EQ(model, CpuModel()) << "read once";
  EXPECT_EQ(model.find('\n'), std::string::npos);
  EXPECT_NE(model.front(), ' ');
  EXPECT_NE(model.back(), ' ');
}

TEST(BuildInfoTest, ThisCpuHasTheBaselineAndAnOlderOneIsToldWhatItLacks) {
  // The test runs, so the check before main passed; it must agree.
  EXPECT_THAT(MissingCpuFeatures(), ::testing::IsEmpty());
  const std::string message = CpuBaselineMessage({"avx2", "fma"});
  EXPECT_THAT(message,
              StartsWith("error: this ltldmp was built for a CPU with avx2, fma (build `" +
                         ThisBuild().flags + "`), which this CPU (" + CpuModel() + ") lacks; "));
  EXPECT_THAT(message, HasSubstr("-DLTLDMP_ARCH=x86-64-v2"));
}

}  // namespace
}  // namespace ltldmp::base
