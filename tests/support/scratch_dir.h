#pragma once
// A fresh directory under the system temp directory for the files of one test (fixtures it
// writes, outputs of the code under test), removed with its contents when the object goes. The
// name holds the process id, a counter and the test's name, so tests that ctest runs in parallel
// never share files.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

namespace ltldmp::test {

class ScratchDir {
 public:
  ScratchDir() {
    static int counter = 0;
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string test =
        info != nullptr ? std::string(info->test_suite_name()) + "." + info->name() : "no_test";
    // Parameterised tests have '/' in their names; the directory must stay one level deep.
    std::replace(test.begin(), test.end(), '/', '_');
    path_ = std::filesystem::temp_directory_path() /
            ("ltldmp_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) +
             "_" + test);
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ignored;  // a leftover temp file must not fail the test
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

  // The path of `name` in the directory, as text (for APIs that take a std::string path).
  std::string File(const std::string& name) const { return (path_ / name).string(); }

  // The names of the entries in the directory, sorted.
  std::vector<std::string> List() const {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(path_)) {
      names.push_back(entry.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }

  // Writes `content` byte for byte (no newline translation) to `name` in the directory.
  std::filesystem::path Write(const std::string& name, const std::string& content) const {
    const std::filesystem::path file = path_ / name;
    std::ofstream out(file, std::ios::binary);
    out << content;
    out.close();
    EXPECT_TRUE(out) << "could not write fixture " << file;
    return file;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace ltldmp::test
