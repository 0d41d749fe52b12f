#include "sim/data_dir.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "base/input_error.h"
#include "tests/support/error_message.h"
#include "tests/support/scratch_dir.h"

namespace ltldmp::sim {
namespace {

namespace fs = std::filesystem;
using test::ExpectContainsAll;
using test::ScratchDir;
using test::ThrowMessage;

// Makes `dir` a data folder (scenes/ and models/) and returns it.
fs::path MakeDataDir(const fs::path& dir) {
  fs::create_directories(dir / "scenes");
  fs::create_directories(dir / "models");
  return dir;
}

// An empty file at `path` (its folders made), standing for a program or shared object.
fs::path MakeFile(const fs::path& path) {
  fs::create_directories(path.parent_path());
  std::ofstream{path};
  EXPECT_TRUE(fs::is_regular_file(path)) << "could not write " << path;
  return path;
}

// The scratch folder with symbolic links resolved, as FindDataDir reports paths.
fs::path Root(const ScratchDir& scratch) { return fs::canonical(scratch.path()); }

TEST(FindDataDir, TheVariableWinsOverAnInstallPrefix) {
  const ScratchDir scratch;
  const fs::path override_dir = MakeDataDir(Root(scratch) / "mine");
  MakeDataDir(Root(scratch) / "prefix" / "share" / "ltldmp");
  const fs::path program = MakeFile(Root(scratch) / "prefix" / "bin" / "ltldmp");
  EXPECT_EQ(FindDataDir(override_dir.c_str(), program), override_dir);
  // Set but empty counts as unset.
  EXPECT_EQ(FindDataDir("", program), Root(scratch) / "prefix" / "share" / "ltldmp");
}

TEST(FindDataDir, AWrongVariableIsAnErrorNamingItAndWhatIsMissing) {
  const ScratchDir scratch;
  MakeDataDir(Root(scratch) / "prefix" / "share" / "ltldmp");
  const fs::path program = MakeFile(Root(scratch) / "prefix" / "bin" / "ltldmp");
  const std::string missing = (Root(scratch) / "nowhere").string();
  EXPECT_EQ(ThrowMessage<base::InputError>([&] { FindDataDir(missing.c_str(), program); }),
            "LTLDMP_DATA_DIR=" + missing +
                ": expected a folder holding ltldmp's data (scenes/ and models/), got no such "
                "folder");
  fs::create_directories(Root(scratch) / "half" / "scenes");
  const std::string half = (Root(scratch) / "half").string();
  EXPECT_THAT(ThrowMessage<base::InputError>([&] { FindDataDir(half.c_str(), program); }),
              ::testing::EndsWith("got a folder without models/"));
  fs::create_directories(Root(scratch) / "other" / "models");
  const std::string other = (Root(scratch) / "other").string();
  EXPECT_THAT(ThrowMessage<base::InputError>([&] { FindDataDir(other.c_str(), program); }),
              ::testing::EndsWith("got a folder without scenes/"));
}

TEST(FindDataDir, CodeAtAnyDepthBelowAPrefixFindsItsShareFolder) {
  const ScratchDir scratch;
  const fs::path data = MakeDataDir(Root(scratch) / "prefix" / "share" / "ltldmp");
  // The program (bin/), the Python extension (lib/python3.11/dist-packages/ltldmp/) and
  // deeper, up to a file directly in the prefix.
  fs::path folder = Root(scratch) / "prefix";
  for (int depth = 0; depth <= 6; ++depth) {
    const fs::path code = MakeFile(folder / "code.so");
    EXPECT_EQ(FindDataDir(nullptr, code), data) << code;
    folder /= "level" + std::to_string(depth);
  }
}

TEST(FindDataDir, TheNearestShareFolderWins) {
  const ScratchDir scratch;
  MakeDataDir(Root(scratch) / "prefix" / "share" / "ltldmp");
  const fs::path build = Root(scratch) / "prefix" / "src" / "build";
  const fs::path nearer = MakeDataDir(build / "share" / "ltldmp");
  EXPECT_EQ(FindDataDir(nullptr, MakeFile(build / "tests" / "sim" / "test")), nearer);
}

TEST(FindDataDir, AShareFolderWithoutTheDataIsPassedOver) {
  const ScratchDir scratch;
  const fs::path data = MakeDataDir(Root(scratch) / "prefix" / "share" / "ltldmp");
  fs::create_directories(Root(scratch) / "prefix" / "opt" / "share" / "ltldmp" / "scenes");
  const fs::path program = MakeFile(Root(scratch) / "prefix" / "opt" / "bin" / "ltldmp");
  EXPECT_EQ(FindDataDir(nullptr, program), data);
}

TEST(FindDataDir, AProgramReachedThroughALinkFindsTheDataBesideItsRealFile) {
  const ScratchDir scratch;
  const fs::path data = MakeDataDir(Root(scratch) / "prefix" / "share" / "ltldmp");
  const fs::path program = MakeFile(Root(scratch) / "prefix" / "bin" / "ltldmp");
  fs::create_directories(Root(scratch) / "home" / "bin");
  const fs::path link = Root(scratch) / "home" / "bin" / "ltldmp";
  fs::create_symlink(program, link);
  EXPECT_EQ(FindDataDir(nullptr, link), data);
}

TEST(FindDataDir, NothingFoundNamesEveryPlaceLookedIn) {
  const ScratchDir scratch;
  const fs::path program = MakeFile(Root(scratch) / "prefix" / "bin" / "ltldmp");
  const std::string message =
      ThrowMessage<base::InputError>([&] { FindDataDir(nullptr, program); });
  ExpectContainsAll(message,
                    {"ltldmp's data (scenes/ and models/) not found: LTLDMP_DATA_DIR is not set",
                     "the running code is " + program.string(),
                     (Root(scratch) / "prefix" / "bin" / "share" / "ltldmp").string() + ", " +
                         (Root(scratch) / "prefix" / "share" / "ltldmp").string() + ", " +
                         (Root(scratch) / "share" / "ltldmp").string() + ", ",
                     ", /share/ltldmp. Install ltldmp with `cmake --install",
                     "or set LTLDMP_DATA_DIR to a folder holding scenes/ and models/"});
  EXPECT_EQ(ThrowMessage<base::InputError>([] { FindDataDir(nullptr, fs::path()); }),
            "ltldmp's data (scenes/ and models/) not found: LTLDMP_DATA_DIR is not set and the "
            "file of the running program is unknown; looked for share/ltldmp holding scenes/ "
            "and models/ in no folder. Install ltldmp with `cmake --install <build> --prefix "
            "<prefix>` (the data goes to <prefix>/share/ltldmp) or set LTLDMP_DATA_DIR to a "
            "folder holding scenes/ and models/");
}

TEST(CodeFile, IsThisTestProgram) {
  const fs::path code = CodeFile();
  EXPECT_TRUE(code.is_absolute()) << code;
  EXPECT_EQ(code.filename(), "ltldmp_sim_test");
  EXPECT_TRUE(fs::is_regular_file(code)) << code;
}

TEST(FindDataDir, TheBuildTreeLinksToTheCheckoutsScenes) {
  const fs::path data = FindDataDir(nullptr, CodeFile());
  EXPECT_TRUE(IsDataDir(data)) << data;
  EXPECT_TRUE(
      fs::equivalent(data / "scenes" / "pour.xml", fs::path(LTLDMP_SCENES_DIR) / "pour.xml"))
      << data;
}

}  // namespace
}  // namespace ltldmp::sim
