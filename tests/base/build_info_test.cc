#include "base/build_info.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

namespace ltldmp::base {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

// 12 lowercase hex digits, then nothing, "+dirty" or "+unknown"; or "unknown". (Checked by hand:
// std::regex trips GCC 12's -Wmaybe-uninitialized in the sanitizer build.)
bool IsCommitStamp(const std::string& commit) {
  if (commit == "unknown") return true;
  if (commit.size() < 12) return false;
  for (size_t i = 0; i < 12; ++i) {
    const char c = commit[i];
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  const std::string rest = commit.substr(12);
  return rest.empty() || rest == "+dirty" || rest == "+unknown";
}

TEST(BuildInfoTest, CommitIsTwelveHexDigitsMaybeDirtyOrUnknown) {
  EXPECT_TRUE(IsCommitStamp(ThisBuild().commit)) << ThisBuild().commit;
  // The check itself can fail.
  EXPECT_FALSE(IsCommitStamp("4bb385df483"));
  EXPECT_FALSE(IsCommitStamp("4bb385df4834+clean"));
  EXPECT_FALSE(IsCommitStamp("4BB385DF4834"));
  EXPECT_TRUE(IsCommitStamp("4bb385df4834+dirty"));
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
