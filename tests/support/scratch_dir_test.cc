#include "tests/support/scratch_dir.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace ltldmp::test {
namespace {

std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(ScratchDir, IsAFreshEmptyDirectoryRemovedWithItsContents) {
  std::filesystem::path kept;
  {
    const ScratchDir dir;
    kept = dir.path();
    ASSERT_TRUE(std::filesystem::is_directory(kept));
    EXPECT_TRUE(dir.List().empty());
    std::filesystem::create_directories(kept / "sub");
    dir.Write("sub/file.txt", "x");
  }
  EXPECT_FALSE(std::filesystem::exists(kept));
}

TEST(ScratchDir, TwoInOneTestAreDifferentAndNamedAfterTheTest) {
  const ScratchDir a;
  const ScratchDir b;
  EXPECT_NE(a.path(), b.path());
  EXPECT_NE(a.path().filename().string().find("ScratchDir.TwoInOneTestAreDifferentAndNamedAfter"),
            std::string::npos)
      << a.path();
}

TEST(ScratchDir, WriteKeepsEveryByteAndFileAndListNameTheEntries) {
  const ScratchDir dir;
  const std::string bytes = std::string("a\r\nb\0c", 6);
  const std::filesystem::path file = dir.Write("b.bin", bytes);
  EXPECT_EQ(file, dir.path() / "b.bin");
  EXPECT_EQ(ReadAll(file), bytes);
  EXPECT_EQ(dir.File("b.bin"), (dir.path() / "b.bin").string());
  dir.Write("a.txt", "");
  EXPECT_EQ(dir.List(), (std::vector<std::string>{"a.txt", "b.bin"}));  // sorted
}

}  // namespace
}  // namespace ltldmp::test
