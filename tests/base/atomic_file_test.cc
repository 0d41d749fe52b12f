#include "base/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/support/scratch_dir.h"

namespace ltldmp::base {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Names(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) {
    names.push_back(entry.path().filename().string());
  }
  return names;
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(WriteFileAtomically, WritesCreatesFoldersAndReplacesLeavingNoTemporary) {
  test::ScratchDir scratch;
  const fs::path path = scratch.path() / "runs" / "seed=1.csv";
  WriteFileAtomically(path, "a,b\n1,2\n");
  EXPECT_EQ(ReadFile(path), "a,b\n1,2\n");
  WriteFileAtomically(path, std::string("new\0bytes\n", 10));
  EXPECT_EQ(ReadFile(path), std::string("new\0bytes\n", 10));
  EXPECT_EQ(Names(scratch.path() / "runs"), std::vector<std::string>{"seed=1.csv"});
}

TEST(WriteFileAtomically, FailsWithThePathWhenTheFolderIsAFile) {
  test::ScratchDir scratch;
  scratch.Write("blocker", "x");
  try {
    WriteFileAtomically(scratch.path() / "blocker" / "f.csv", "x");
    FAIL() << "no error";
  } catch (const fs::filesystem_error& e) {
    EXPECT_NE(std::string(e.what()).find("blocker"), std::string::npos) << e.what();
  }
}

TEST(WriteFileAtomically, RefusesAFolderPath) {
  test::ScratchDir scratch;
  try {
    WriteFileAtomically(scratch.path() / "sub" / "", "x");
    FAIL() << "no error";
  } catch (const fs::filesystem_error& e) {
    EXPECT_NE(std::string(e.what()).find("expected a file name"), std::string::npos) << e.what();
  }
}

TEST(AtomicFile, CommitReplacesTheTargetWithWhatWasWritten) {
  test::ScratchDir scratch;
  const fs::path target = scratch.Write("figure.png", "old");
  {
    AtomicFile file(target);
    EXPECT_EQ(file.target(), target);
    EXPECT_EQ(file.temporary_path().parent_path(), target.parent_path());
    std::ofstream(file.temporary_path(), std::ios::binary) << "new";
    EXPECT_EQ(ReadFile(target), "old") << "the target changes only at Commit";
    file.Commit();
  }
  EXPECT_EQ(ReadFile(target), "new");
  EXPECT_EQ(Names(scratch.path()), std::vector<std::string>{"figure.png"});
}

TEST(AtomicFile, WithoutCommitTheTargetStaysAndTheTemporaryIsRemoved) {
  test::ScratchDir scratch;
  const fs::path target = scratch.Write("video.mp4", "old");
  try {
    AtomicFile file(target);
    std::ofstream(file.temporary_path(), std::ios::binary) << "half an encod";
    throw std::runtime_error("the encoder failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(ReadFile(target), "old");
  EXPECT_EQ(Names(scratch.path()), std::vector<std::string>{"video.mp4"});
}

TEST(AtomicFile, CommitWithoutAFileWrittenFailsNamingIt) {
  test::ScratchDir scratch;
  AtomicFile file(scratch.path() / "out" / "never.png");
  EXPECT_TRUE(fs::is_directory(scratch.path() / "out")) << "parent folders are made up front";
  try {
    file.Commit();
    FAIL() << "no error";
  } catch (const fs::filesystem_error& e) {
    EXPECT_NE(std::string(e.what()).find("never.png"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(scratch.path() / "out" / "never.png"));
}

TEST(AtomicFile, TemporaryNamesAreUniqueAndRecognised) {
  test::ScratchDir scratch;
  AtomicFile a(scratch.path() / "x.csv");
  AtomicFile b(scratch.path() / "x.csv");
  EXPECT_NE(a.temporary_path(), b.temporary_path());
  std::string target;
  EXPECT_TRUE(IsTemporaryFile(a.temporary_path().filename().string(), &target));
  EXPECT_EQ(target, "x.csv");
}

TEST(IsTemporaryFile, RecognisesTemporariesAndTheirTargets) {
  std::string target;
  EXPECT_TRUE(IsTemporaryFile(".seed=1.csv.tmp-host-12-0", &target));
  EXPECT_EQ(target, "seed=1.csv");
  EXPECT_TRUE(IsTemporaryFile(".x.tmp-1.csv.tmp-node7-99-3", &target));
  EXPECT_EQ(target, "x.tmp-1.csv");
  EXPECT_FALSE(IsTemporaryFile("seed=1.csv"));
  EXPECT_FALSE(IsTemporaryFile(".hidden.csv"));
}

}  // namespace
}  // namespace ltldmp::base
