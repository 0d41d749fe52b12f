#include "render/png.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/atomic_file.h"
#include "base/input_error.h"
#include "render/renderer.h"
#include "tests/support/scratch_dir.h"

namespace ltldmp::render {
namespace {

using ::ltldmp::test::ScratchDir;
using ::testing::HasSubstr;

// Whether a temporary file that was going to become `path` is left beside it.
bool TemporaryFileLeftFor(const std::string& path) {
  const std::filesystem::path target(path);
  for (const auto& entry : std::filesystem::directory_iterator(target.parent_path())) {
    std::string becomes;
    if (base::IsTemporaryFile(entry.path().filename().string(), &becomes) &&
        becomes == target.filename().string()) {
      return true;
    }
  }
  return false;
}

std::vector<uint8_t> Gradient(int width, int height) {
  std::vector<uint8_t> rgb(static_cast<size_t>(width) * height * 3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      uint8_t* px = &rgb[3 * (static_cast<size_t>(y) * width + x)];
      px[0] = static_cast<uint8_t>(x * 7);
      px[1] = static_cast<uint8_t>(y * 13);
      px[2] = static_cast<uint8_t>((x + y) * 3);
    }
  }
  return rgb;
}

TEST(Png, RoundTripKeepsEveryByte) {
  const ScratchDir dir;
  const std::string path = dir.File("round.png");
  const std::vector<uint8_t> rgb = Gradient(37, 21);
  WritePng(path, 37, 21, rgb);
  const RgbImage image = ReadPng(path);
  EXPECT_EQ(image.width, 37);
  EXPECT_EQ(image.height, 21);
  EXPECT_EQ(image.rgb, rgb);
}

TEST(Png, WritesAFrame) {
  const ScratchDir dir;
  const std::string path = dir.File("frame.png");
  Frame frame;
  frame.width = 4;
  frame.height = 2;
  frame.rgb = Gradient(4, 2);
  WritePng(path, frame);
  EXPECT_EQ(ReadPng(path).rgb, frame.rgb);
}

TEST(Png, OverwritesAtomicallyAndLeavesNoTemporaryFile) {
  const ScratchDir dir;
  const std::string path = dir.File("over.png");
  WritePng(path, 2, 2, std::vector<uint8_t>(12, 10));
  WritePng(path, 3, 1, std::vector<uint8_t>(9, 200));
  const RgbImage image = ReadPng(path);
  EXPECT_EQ(image.width, 3);
  EXPECT_EQ(image.rgb, std::vector<uint8_t>(9, 200));
  EXPECT_FALSE(TemporaryFileLeftFor(path));
}

TEST(Png, UnwritablePathNamesThePath) {
  // Below a regular file: no folder can be created there, not even by root.
  const ScratchDir dir;
  const std::string file = dir.Write("plain", "not a folder\n").string();
  const std::string path = file + "/frame.png";
  try {
    WritePng(path, 2, 2, std::vector<uint8_t>(12, 0));
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot write '" + path + "'"));
    EXPECT_THAT(e.what(), HasSubstr("Not a directory"));
  }
}

TEST(Png, WrongBufferSizeSaysExpectedAndGot) {
  const ScratchDir dir;
  try {
    WritePng(dir.File("bad.png"), 2, 2, std::vector<uint8_t>(11, 0));
    FAIL() << "no exception";
  } catch (const base::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected 12 bytes"));
    EXPECT_THAT(e.what(), HasSubstr("got 11"));
  }
}

TEST(Png, ReadingANonPngNamesThePath) {
  const ScratchDir dir;
  const std::string path = dir.File("not.png");
  std::ofstream(path) << "hello, not a png";
  try {
    ReadPng(path);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
    EXPECT_THAT(e.what(), HasSubstr("not a readable PNG"));
  }
  EXPECT_THROW(ReadPng(dir.File("missing.png")), std::runtime_error);
}

}  // namespace
}  // namespace ltldmp::render
