#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "render/figures/plot.h"
#include "tests/render/figures/image_checks.h"
#include "tests/support/error_message.h"
#include "tests/support/scratch_dir.h"

namespace ltldmp::figures {
namespace {

using ::ltldmp::test::ScratchDir;
using ::ltldmp::test::ThrowMessage;
using testing::DiagonalFigure;
using ::testing::HasSubstr;
using testing::Image;
using testing::IsWellFormedXml;
using testing::ReadFileText;
using testing::ReadPng;

TEST(Figure, PngHasTheRequestedSizeTimesTheScale) {
  ScratchDir dir;
  FigureOptions options;
  options.width = 300;
  options.height = 200;
  DiagonalFigure(dir.File("a.png"), options);
  Image image = ReadPng(dir.File("a.png"));
  ASSERT_TRUE(image.ok) << image.error;
  EXPECT_EQ(image.width, 600);
  EXPECT_EQ(image.height, 400);
  options.png_scale = 1.0;
  DiagonalFigure(dir.File("b.png"), options);
  image = ReadPng(dir.File("b.png"));
  ASSERT_TRUE(image.ok) << image.error;
  EXPECT_EQ(image.width, 300);
  EXPECT_EQ(image.height, 200);
}

TEST(Figure, SvgIsWellFormedXml) {
  ScratchDir dir;
  Figure figure(2, 2);
  for (int i = 0; i < 4; ++i) {
    Axes& ax = figure.At(i / 2, i % 2);
    ax.SetTitle("panel <" + std::to_string(i) + "> & co");
    ax.SetXLabel("x");
    ax.AddLine(std::vector<double>{0, 1, 2}, std::vector<double>{1, 0, 1}, {colors::kDemo}, "demo");
    ax.AddCircle(1, 0.5, 0.2, {1, 0, 0, 0.3}, {colors::kConstraint, 1.0});
  }
  figure.Save(dir.File("f.svg"));
  const std::string svg = ReadFileText(dir.File("f.svg"));
  std::string error;
  EXPECT_TRUE(IsWellFormedXml(svg, &error)) << error;
  EXPECT_THAT(svg, HasSubstr("<svg"));
}

TEST(Figure, PdfStartsWithPdfHeader) {
  ScratchDir dir;
  DiagonalFigure(dir.File("d.pdf"));
  const std::string pdf = ReadFileText(dir.File("d.pdf"));
  EXPECT_EQ(pdf.substr(0, 5), "%PDF-");
  EXPECT_THAT(pdf, HasSubstr("%%EOF"));
}

TEST(Figure, ExtensionIsCaseInsensitive) {
  ScratchDir dir;
  DiagonalFigure(dir.File("upper.PNG"));
  EXPECT_TRUE(ReadPng(dir.File("upper.PNG")).ok);
}

TEST(Figure, SaveReplacesAnExistingFileAndLeavesNoTemporary) {
  ScratchDir dir;
  {
    std::ofstream old(dir.File("x.png"));
    old << "not a png";
  }
  DiagonalFigure(dir.File("x.png"));
  EXPECT_TRUE(ReadPng(dir.File("x.png")).ok);
  EXPECT_EQ(dir.List(), std::vector<std::string>{"x.png"});
}

TEST(Figure, UnknownExtensionIsRejectedWithThePath) {
  ScratchDir dir;
  const std::string path = dir.File("figure.bmp");
  const std::string message = ThrowMessage<base::InputError>([&] { DiagonalFigure(path); });
  EXPECT_THAT(message, HasSubstr("'" + path + "' has extension '.bmp'"));
  EXPECT_THAT(message, HasSubstr("expected .png, .svg or .pdf"));
  EXPECT_THAT(ThrowMessage<base::InputError>([&] { DiagonalFigure(dir.File("noext")); }),
              HasSubstr("has extension ''"));
}

TEST(Figure, SaveCreatesMissingParentFolders) {
  ScratchDir dir;
  const std::string path = dir.File("new/sub/figure.png");
  DiagonalFigure(path);
  EXPECT_TRUE(ReadPng(path).ok);
  EXPECT_EQ(dir.List(), std::vector<std::string>{"new"});
}

TEST(Figure, UnwritablePathIsNamedInTheError) {
  // A regular file where a folder should be: no folder can be created there, not even by root.
  ScratchDir dir;
  dir.Write("blocker", "a file, not a folder");
  const std::string path = dir.File("blocker/sub/figure.png");
  const std::string message = ThrowMessage<std::runtime_error>([&] { DiagonalFigure(path); });
  EXPECT_THAT(message, HasSubstr("Figure::Save: cannot write '" + path + "'"));
  EXPECT_THAT(message, HasSubstr("Not a directory"));
  EXPECT_EQ(dir.List(), std::vector<std::string>{"blocker"});
}

}  // namespace
}  // namespace ltldmp::figures
