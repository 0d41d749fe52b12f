#include "render/figures/plot.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "tests/render/figures/image_checks.h"
#include "tests/support/error_message.h"
#include "tests/support/scratch_dir.h"

namespace ltldmp::figures {
namespace {

using ::ltldmp::test::ScratchDir;
using ::ltldmp::test::ThrowMessage;
using testing::CountDrawnPaths;
using testing::CountNear;
using testing::CountOccurrences;
using testing::DiagonalFigure;
using ::testing::HasSubstr;
using testing::Image;
using testing::ReadFileText;
using testing::ReadPng;
using testing::Region;

TEST(Figure, LineIsDrawnWhereItsDataAre) {
  ScratchDir dir;
  DiagonalFigure(dir.File("d.png"));
  const Image image = ReadPng(dir.File("d.png"));
  ASSERT_TRUE(image.ok) << image.error;
  // The diagonal crosses the lower-left and upper-right of the axes, never the other corners.
  EXPECT_GT(CountNear(image, colors::kLearned, 30, Region{0.1, 0.65, 0.4, 0.95}), 100);
  EXPECT_GT(CountNear(image, colors::kLearned, 30, Region{0.6, 0.05, 0.95, 0.35}), 100);
  EXPECT_EQ(CountNear(image, colors::kLearned, 30, Region{0.0, 0.0, 0.3, 0.3}), 0);
  EXPECT_EQ(CountNear(image, colors::kLearned, 30, Region{0.7, 0.7, 1.0, 1.0}), 0);
  EXPECT_EQ(CountNear(image, colors::kDemo), 0);
}

TEST(Figure, SvgHasOnePathPerAddedPolyline) {
  ScratchDir dir;
  auto paths_with = [&](int lines) {
    Figure figure(1, 1);
    Axes& ax = figure.At(0, 0);
    ax.SetXRange(0, 1);
    ax.SetYRange(0, 1);
    ax.SetLegend(LegendPosition::kNone);
    for (int i = 0; i < lines; ++i) {
      ax.AddLine(std::vector<double>{0, 1}, std::vector<double>{0.1 * i, 0.5}, {colors::kLearned});
    }
    const std::string path = dir.File("p" + std::to_string(lines) + ".svg");
    figure.Save(path);
    return CountDrawnPaths(ReadFileText(path));
  };
  const int none = paths_with(0);
  EXPECT_EQ(paths_with(1), none + 1);
  EXPECT_EQ(paths_with(4), none + 4);
}

TEST(Figure, SvgHasOneGlyphUsePerCharacterOfAddedText) {
  ScratchDir dir;
  auto uses_with = [&](const std::string& text) {
    Figure figure(1, 1);
    Axes& ax = figure.At(0, 0);
    ax.SetXRange(0, 1);
    ax.SetYRange(0, 1);
    if (!text.empty()) ax.AddText(0.5, 0.5, text);
    const std::string path = dir.File("t" + std::to_string(text.size()) + ".svg");
    figure.Save(path);
    return CountOccurrences(ReadFileText(path), "<use");
  };
  const int none = uses_with("");
  EXPECT_EQ(uses_with("ABC"), none + 3);
  EXPECT_EQ(uses_with("spilled"), none + 7);
}

TEST(Figure, LogAxisWithNonPositiveValueNamesTheSeriesAndWritesNothing) {
  ScratchDir dir;
  Figure figure(1, 1);
  Axes& ax = figure.At(0, 0);
  ax.SetTitle("loss");
  ax.SetYScale(Scale::kLog);
  ax.AddLine(std::vector<double>{1, 2, 3}, std::vector<double>{1, 0.1, -0.01}, {}, "train-only");
  const std::string message =
      ThrowMessage<base::InputError>([&] { figure.Save(dir.File("log.png")); });
  EXPECT_THAT(message, HasSubstr("axes (0, 0) 'loss': the log y-axis cannot show series "
                                 "'train-only': y[2] is -0.01; expected > 0"));
  EXPECT_TRUE(dir.List().empty());
}

TEST(Figure, LogAxisShowsDecadesOfLoss) {
  ScratchDir dir;
  Figure figure(1, 1);
  Axes& ax = figure.At(0, 0);
  ax.SetYScale(Scale::kLog);
  std::vector<double> x, y;
  for (int e = 0; e < 50; ++e) {
    x.push_back(e);
    y.push_back(0.1 * std::pow(10.0, -e / 12.0));
  }
  ax.AddLine(x, y, {colors::kLearned, 2.0}, "loss");
  figure.Save(dir.File("log.png"));
  const Image image = ReadPng(dir.File("log.png"));
  ASSERT_TRUE(image.ok) << image.error;
  // Exponential decay is a straight line on a log axis: blue in the upper left and lower right.
  EXPECT_GT(CountNear(image, colors::kLearned, 30, Region{0.1, 0.0, 0.4, 0.4}), 50);
  EXPECT_GT(CountNear(image, colors::kLearned, 30, Region{0.6, 0.6, 1.0, 1.0}), 50);
}

TEST(Figure, BestLegendDoesNotCoverTheData) {
  ScratchDir dir;
  auto blue_pixels = [&](LegendPosition position) {
    Figure figure(1, 1);
    Axes& ax = figure.At(0, 0);
    ax.SetXRange(0, 1);
    ax.SetYRange(0, 1);
    ax.SetLegend(position);
    ax.AddCircle(0.8, 0.8, 0.18, colors::kLearned, {{0, 0, 0, 0}}, "blue disc in the corner");
    const std::string path = dir.File("legend.png");
    figure.Save(path);
    return CountNear(ReadPng(path), colors::kLearned);
  };
  const int none = blue_pixels(LegendPosition::kNone);
  EXPECT_GE(blue_pixels(LegendPosition::kBest), none);  // plus the legend's own swatch
  EXPECT_LT(blue_pixels(LegendPosition::kUpperRight), none);
}

TEST(Figure, OutsideLegendShrinksTheAxesToTheLeftOfIt) {
  ScratchDir dir;
  auto blue_at_right = [&](LegendPosition position) {
    Figure figure(1, 1);
    Axes& ax = figure.At(0, 0);
    ax.SetXRange(0, 1);
    ax.SetYRange(0, 1);
    ax.SetLegend(position);
    ax.AddLine(std::vector<double>{0, 1}, std::vector<double>{0.5, 0.5}, {colors::kLearned, 2.0},
               "a horizontal line with a long legend label");
    const std::string path = dir.File("outside.png");
    figure.Save(path);
    return CountNear(ReadPng(path), colors::kLearned, 30, Region{0.85, 0.4, 1.0, 0.6});
  };
  EXPECT_GT(blue_at_right(LegendPosition::kNone), 50);
  EXPECT_EQ(blue_at_right(LegendPosition::kOutsideRight), 0);
}

// The leftmost column of `image` whose pixels in rows [y0, y1) are mostly dark: an axes frame.
int LeftFrameColumn(const Image& image, int y0, int y1) {
  for (int x = 0; x < image.width; ++x) {
    int dark = 0;
    for (int y = y0; y < y1; ++y) {
      const std::uint8_t* p = &image.rgb[(static_cast<std::size_t>(y) * image.width + x) * 3];
      if (p[0] < 80 && p[1] < 80 && p[2] < 80) ++dark;
    }
    if (dark > (y1 - y0) / 2) return x;
  }
  return -1;
}

TEST(Figure, StackedPanelsShareTheirLeftEdge) {
  ScratchDir dir;
  Figure figure(2, 1);
  figure.At(0, 0).AddLine({0, 1}, {0, 1}, {colors::kLearned}, "narrow tick labels");
  figure.At(1, 0).AddLine({0, 1}, {-12345.5, 23456.5}, {colors::kDemo}, "wide tick labels");
  figure.At(1, 0).SetYLabel("value");
  figure.Save(dir.File("stacked.png"));
  const Image image = ReadPng(dir.File("stacked.png"));
  ASSERT_TRUE(image.ok) << image.error;
  const int top = LeftFrameColumn(image, 0, image.height / 2);
  const int bottom = LeftFrameColumn(image, image.height / 2, image.height);
  ASSERT_GT(top, 0);
  EXPECT_EQ(top, bottom);
}

TEST(Figure, BarsAndBandsAreDrawnInTheirColours) {
  ScratchDir dir;
  Figure figure(1, 2);
  figure.At(0, 0).AddBars({"a", "b"}, {{"red", {3, 4}, {0.5, 0.5}, colors::kConstraint},
                                       {"green", {1, 2}, {}, colors::kGreen}});
  figure.At(0, 1).AddBand({0, 1, 2}, {0, 0, 0}, {1, 2, 1}, colors::kPurple, "band");
  figure.Save(dir.File("bars.png"));
  const Image image = ReadPng(dir.File("bars.png"));
  ASSERT_TRUE(image.ok) << image.error;
  EXPECT_GT(CountNear(image, colors::kConstraint, 20, Region{0, 0, 0.5, 1}), 1000);
  EXPECT_GT(CountNear(image, colors::kGreen, 20, Region{0, 0, 0.5, 1}), 500);
  EXPECT_GT(CountNear(image, colors::kPurple, 20, Region{0.5, 0, 1, 1}), 1000);
  EXPECT_EQ(CountNear(image, colors::kPurple, 20, Region{0, 0, 0.5, 1}), 0);
}

TEST(Figure, BadGridAndOptionsNameTheField) {
  EXPECT_THAT(ThrowMessage<base::InputError>([] { Figure f(0, 2); }),
              HasSubstr("grid is 0 x 2; expected 1..16 rows and columns"));
  FigureOptions options;
  options.png_scale = 0;
  EXPECT_THAT(ThrowMessage<base::InputError>([&] { Figure f(1, 1, options); }),
              HasSubstr("FigureOptions.png_scale is 0"));
  Figure figure(2, 3);
  EXPECT_THAT(ThrowMessage<std::out_of_range>([&] { figure.At(2, 0); }),
              HasSubstr("(2, 0) is outside the 2 x 3 grid"));
  BarChartOptions bars;
  bars.group_width = 1.5;
  EXPECT_THAT(ThrowMessage<base::InputError>([&] { bars.Validate(); }),
              HasSubstr("BarChartOptions.group_width is 1.5; expected (0, 1]"));
}

TEST(Figure, TooSmallPanelIsReportedNotDrawnGarbled) {
  ScratchDir dir;
  FigureOptions options;
  options.width = 60;
  options.height = 40;
  Figure figure(3, 3, options);
  figure.At(0, 0).AddLine({0, 1}, {0, 1}, {});
  EXPECT_THAT(ThrowMessage<base::InputError>([&] { figure.Save(dir.File("small.png")); }),
              HasSubstr("leaves no room for the plot"));
  EXPECT_TRUE(dir.List().empty());
}

}  // namespace
}  // namespace ltldmp::figures
