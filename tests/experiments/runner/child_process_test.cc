#include "experiments/runner/child_process.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <string>
#include <system_error>

#include "tests/support/error_message.h"
#include "tests/support/scratch_dir.h"

namespace ltldmp::experiments::runner {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class ChildProcessTest : public ::testing::Test {
 protected:
  // A shell script `name` in `folder` of the scratch folder, executable unless told otherwise.
  std::string Script(const std::string& folder, const std::string& name, const std::string& body,
                     bool executable = true) {
    fs::create_directories(scratch_.path() / folder);
    const fs::path file = scratch_.Write(folder + "/" + name, "#!/bin/sh\n" + body);
    chmod(file.c_str(), executable ? 0755 : 0644);
    return file.string();
  }
  std::string Folder(const std::string& name) const { return scratch_.File(name); }

  ::ltldmp::test::ScratchDir scratch_;
};

TEST_F(ChildProcessTest, FindsTheFirstExecutableOnThePath) {
  Script("a", "tool", "exit 0\n", /*executable=*/false);
  fs::create_directories(scratch_.path() / "b" / "tool");  // a folder of that name
  const std::string wanted = Script("c", "tool", "exit 0\n");
  Script("d", "tool", "exit 0\n");
  const std::string path = Folder("missing") + ":" + Folder("a") + ":" + Folder("b") + ":" +
                           Folder("c") + ":" + Folder("d");
  EXPECT_EQ(FindProgram("tool", path), wanted);
  EXPECT_EQ(FindProgram("other", path), std::nullopt);
  EXPECT_EQ(FindProgram("tool", ""), std::nullopt);
  EXPECT_EQ(FindProgram("c/tool", scratch_.path().string()), std::nullopt);  // names only
}

TEST_F(ChildProcessTest, CapturesOutputErrorsAndTheExitStatus) {
  const std::string program = Script("bin", "talk", R"(printf 'out:%s|' "$@"
echo "to stderr" >&2
read line && echo "stdin was not empty"
exit 7
)");
  const ProgramResult result = RunProgram(program, {"a b", "it's", ""});
  EXPECT_EQ(result.exit_code, 7);
  EXPECT_EQ(result.out, "out:a b|out:it's|out:|");  // arguments arrive unchanged, no shell
  EXPECT_EQ(result.err, "to stderr\n");
}

TEST_F(ChildProcessTest, ReadsLargeOutputOnBothStreams) {
  // More than a pipe holds on each stream: reading only one would block the program forever.
  const std::string program = Script("bin", "flood",
                                     "i=0; while [ $i -lt 3000 ]; do echo 0123456789abcdefghij; "
                                     "echo 0123456789 >&2; i=$((i+1)); done\n");
  const ProgramResult result = RunProgram(program, {});
  EXPECT_EQ(result.exit_code, 0);
  EXPECT_EQ(result.out.size(), 3000u * 21);
  EXPECT_EQ(result.err.size(), 3000u * 11);
}

TEST_F(ChildProcessTest, ASignalIs128PlusItsNumber) {
  const ProgramResult result = RunProgram(Script("bin", "die", "kill -9 $$\n"), {});
  EXPECT_EQ(result.exit_code, 128 + 9);
}

TEST_F(ChildProcessTest, AProgramThatCannotStartThrowsNamingIt) {
  const std::string missing = Folder("nothing/here");
  const std::string message =
      ::ltldmp::test::ThrowMessage<std::system_error>([&] { RunProgram(missing, {}); });
  EXPECT_THAT(message, HasSubstr("cannot start " + missing));
}

}  // namespace
}  // namespace ltldmp::experiments::runner
