#include "experiments/runner/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/experiments/runner/fake_kind.h"

namespace ltldmp::experiments::runner {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Names(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) {
    names.push_back(entry.path().filename().string());
  }
  return names;
}

TEST(WriteFileAtomically, WritesCreatesFoldersAndReplacesLeavingNoTemporary) {
  ::ltldmp::test::ScratchDir scratch;
  const fs::path path = scratch.path() / "runs" / "seed=1.csv";
  WriteFileAtomically(path, "a,b\n1,2\n");
  EXPECT_EQ(test::ReadFile(path), "a,b\n1,2\n");
  WriteFileAtomically(path, "new\n");
  EXPECT_EQ(test::ReadFile(path), "new\n");
  EXPECT_EQ(Names(scratch.path() / "runs"), std::vector<std::string>{"seed=1.csv"});
}

TEST(WriteFileAtomically, FailsWithThePathWhenTheFolderIsAFile) {
  ::ltldmp::test::ScratchDir scratch;
  scratch.Write("blocker", "x");
  try {
    WriteFileAtomically(scratch.path() / "blocker" / "f.csv", "x");
    FAIL() << "no error";
  } catch (const fs::filesystem_error& e) {
    EXPECT_NE(std::string(e.what()).find("blocker"), std::string::npos) << e.what();
  }
}

TEST(IsTemporaryFile, RecognisesTemporariesAndTheirTargets) {
  ::ltldmp::test::ScratchDir scratch;
  std::string target;
  EXPECT_TRUE(IsTemporaryFile(".seed=1.csv.tmp-host-12-0", &target));
  EXPECT_EQ(target, "seed=1.csv");
  EXPECT_TRUE(IsTemporaryFile(".x.tmp-1.csv.tmp-node7-99-3", &target));
  EXPECT_EQ(target, "x.tmp-1.csv");
  EXPECT_FALSE(IsTemporaryFile("seed=1.csv"));
  EXPECT_FALSE(IsTemporaryFile(".hidden.csv"));
}

}  // namespace
}  // namespace ltldmp::experiments::runner
