#include "render/figures/plot.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/render/figures/image_checks.h"

namespace ltldmp::figures {
namespace {

using testing::CountDrawnPaths;
using testing::CountNear;
using testing::CountOccurrences;
using ::testing::HasSubstr;
using testing::Image;
using testing::IsWellFormedXml;
using testing::ReadFileText;
using testing::ReadPng;
using testing::Region;
using testing::ScratchDir;

// Runs `f`, expects an exception of type E and returns its message ("" if none was thrown).
template <typename E, typename F>
std::string MessageOf(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "no exception was thrown";
  return "";
}

bool IsRoundStep(double step) {
  const double e = std::floor(std::log10(step));
  const double m = step / std::pow(10.0, e);
  for (double nice : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (std::abs(m - nice) < 1e-6) return true;
  }
  return false;
}

TEST(NiceTicks, UnitRangeGivesTenths) {
  const std::vector<double> ticks = NiceTicks(0.0, 1.0);
  ASSERT_EQ(ticks.size(), 6u);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(ticks[i], 0.2 * i, 1e-12);
}

TEST(NiceTicks, RandomRangesGiveThreeToTenRoundTicksInside) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> exponent(-7.0, 7.0);
  std::uniform_int_distribution<int> target(3, 8);
  constexpr int kNumTrials = 20000;
  for (int trial = 0; trial < kNumTrials; ++trial) {
    const double span = std::pow(10.0, exponent(rng));
    const double centre = unit(rng) * std::pow(10.0, exponent(rng));
    const double lo = centre - span / 2, hi = centre + span / 2;
    // Ranges narrower than a millionth of their magnitude lose the step to rounding; a plot of
    // such data needs an offset, which is out of scope.
    if (span < 1e-6 * std::abs(centre)) continue;
    const int t = target(rng);
    const std::vector<double> ticks = NiceTicks(lo, hi, t);
    SCOPED_TRACE("range [" + std::to_string(lo) + ", " + std::to_string(hi) + "] target " +
                 std::to_string(t));
    ASSERT_GE(ticks.size(), 3u);
    ASSERT_LE(ticks.size(), 10u);
    const double tol = 1e-9 * (hi - lo);
    for (double v : ticks) {
      EXPECT_GE(v, lo - tol);
      EXPECT_LE(v, hi + tol);
    }
    const double step = ticks[1] - ticks[0];
    EXPECT_TRUE(IsRoundStep(step)) << "step " << step;
    for (std::size_t i = 1; i < ticks.size(); ++i) {
      EXPECT_NEAR(ticks[i] - ticks[i - 1], step, 1e-6 * step);
    }
    // Ticks are whole multiples of the step (up to rounding of the range's magnitude).
    const double k = ticks[0] / step;
    EXPECT_NEAR(k, std::round(k), 1e-6 * std::max(1.0, std::abs(k)));
  }
}

TEST(NiceTicks, BadRangeNamesTheRange) {
  EXPECT_THAT(MessageOf<std::invalid_argument>([] { NiceTicks(1.0, 1.0); }),
              HasSubstr("NiceTicks: range [1, 1] is invalid; expected finite lo < hi"));
  EXPECT_THAT(MessageOf<std::invalid_argument>([] { NiceTicks(0.0, std::nan("")); }),
              HasSubstr("range [0, nan]"));
  EXPECT_THAT(MessageOf<std::invalid_argument>([] { NiceTicks(0.0, 1.0, 11); }),
              HasSubstr("target is 11; expected 2..10"));
}

TEST(LogTicks, DecadesInsideTheRange) {
  const std::vector<double> ticks = LogTicks(1e-4, 1.0);
  ASSERT_EQ(ticks.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(ticks[i], std::pow(10.0, i - 4), 1e-15);
  const std::vector<double> inner = LogTicks(3e-5, 0.5);
  ASSERT_EQ(inner.size(), 4u);
  EXPECT_NEAR(inner.front(), 1e-4, 1e-16);
  EXPECT_NEAR(inner.back(), 1e-1, 1e-15);
}

TEST(LogTicks, ManyDecadesAreThinnedToAtMostEight) {
  const std::vector<double> ticks = LogTicks(1e-12, 1e3);
  EXPECT_LE(ticks.size(), 8u);
  EXPECT_GE(ticks.size(), 3u);
  for (std::size_t i = 1; i < ticks.size(); ++i) {
    EXPECT_NEAR(std::log10(ticks[i] / ticks[i - 1]), 2.0, 1e-9);
  }
}

TEST(LogTicks, LessThanTwoDecadesAddsTwoAndFiveMultiples) {
  const std::vector<double> ticks = LogTicks(0.3, 4.0);
  ASSERT_EQ(ticks.size(), 3u);
  EXPECT_DOUBLE_EQ(ticks[0], 0.5);
  EXPECT_DOUBLE_EQ(ticks[1], 1.0);
  EXPECT_DOUBLE_EQ(ticks[2], 2.0);
}

TEST(LogTicks, RandomRangesGiveAtLeastTwoTicksInside) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> exponent(-10.0, 10.0);
  std::uniform_real_distribution<double> decades(0.05, 14.0);
  for (int trial = 0; trial < 5000; ++trial) {
    const double lo = std::pow(10.0, exponent(rng));
    const double hi = lo * std::pow(10.0, decades(rng));
    const std::vector<double> ticks = LogTicks(lo, hi);
    ASSERT_GE(ticks.size(), 2u) << lo << " " << hi;
    ASSERT_LE(ticks.size(), 10u) << lo << " " << hi;
    for (double v : ticks) {
      EXPECT_GE(v, lo * (1 - 1e-9));
      EXPECT_LE(v, hi * (1 + 1e-9));
    }
  }
}

TEST(LogTicks, NonPositiveRangeIsRejected) {
  EXPECT_THAT(MessageOf<std::invalid_argument>([] { LogTicks(0.0, 1.0); }),
              HasSubstr("LogTicks: range [0, 1] is invalid; expected 0 < lo < hi"));
}

TEST(FormatTick, UsesTheDecimalsTheStepNeeds) {
  EXPECT_EQ(FormatTick(0.30000000000000004, 0.1), "0.3");
  EXPECT_EQ(FormatTick(-0.0, 0.2), "0.0");
  EXPECT_EQ(FormatTick(-1e-17, 0.2), "0.0");
  EXPECT_EQ(FormatTick(-0.0, 1.0), "0");
  EXPECT_EQ(FormatTick(0.25, 0.25), "0.25");
  EXPECT_EQ(FormatTick(2.5, 0.5), "2.5");
  EXPECT_EQ(FormatTick(1000, 200), "1000");
  EXPECT_EQ(FormatTick(-0.05, 0.05), "-0.05");
  EXPECT_EQ(FormatTick(1e7, 1e6), "1e+07");
}

// A figure with one blue diagonal from the lower-left to the upper-right corner of its axes.
void DiagonalFigure(const std::string& path, const FigureOptions& options = {}) {
  Figure figure(1, 1, options);
  Axes& ax = figure.At(0, 0);
  ax.SetXRange(0, 1);
  ax.SetYRange(0, 1);
  ax.AddLine(std::vector<double>{0, 1}, std::vector<double>{0, 1},
             {colors::kLearned, 2.0, Dash::kSolid}, "diagonal");
  figure.Save(path);
}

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
  const std::string message = MessageOf<std::invalid_argument>([&] { DiagonalFigure(path); });
  EXPECT_THAT(message, HasSubstr("'" + path + "' has extension '.bmp'"));
  EXPECT_THAT(message, HasSubstr("expected .png, .svg or .pdf"));
  EXPECT_THAT(MessageOf<std::invalid_argument>([&] { DiagonalFigure(dir.File("noext")); }),
              HasSubstr("has extension ''"));
}

TEST(Figure, UnwritablePathIsNamedInTheError) {
  const std::string path = "/nonexistent-ltldmp-dir/sub/figure.png";
  const std::string message = MessageOf<std::runtime_error>([&] { DiagonalFigure(path); });
  EXPECT_THAT(message, HasSubstr("cannot write '" + path + "'"));
  EXPECT_THAT(message, HasSubstr("No such file or directory"));
}

TEST(Figure, LogAxisWithNonPositiveValueNamesTheSeriesAndWritesNothing) {
  ScratchDir dir;
  Figure figure(1, 1);
  Axes& ax = figure.At(0, 0);
  ax.SetTitle("loss");
  ax.SetYScale(Scale::kLog);
  ax.AddLine(std::vector<double>{1, 2, 3}, std::vector<double>{1, 0.1, -0.01}, {}, "train-only");
  const std::string message =
      MessageOf<std::invalid_argument>([&] { figure.Save(dir.File("log.png")); });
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

TEST(Axes, EmptySeriesIsRejectedByName) {
  Figure figure(1, 1);
  EXPECT_THAT(MessageOf<std::invalid_argument>([&] {
                figure.At(0, 0).AddLine(std::vector<double>{}, std::vector<double>{}, {}, "demo");
              }),
              HasSubstr("Axes::AddLine: series 'demo' is empty; expected at least 1 point, got 0"));
}

TEST(Axes, MismatchedSizesAreRejectedByName) {
  Figure figure(1, 1);
  EXPECT_THAT(
      MessageOf<std::invalid_argument>([&] {
        figure.At(0, 0).AddMarkers({1, 2, 3}, {1, 2}, {}, "patrol points");
      }),
      HasSubstr("series 'patrol points': x has 3 values but y has 2; expected equal lengths"));
  EXPECT_THAT(MessageOf<std::invalid_argument>([&] {
                figure.At(0, 0).AddLinePoints(Eigen::MatrixXd::Zero(4, 3), {}, "learned");
              }),
              HasSubstr("series 'learned': matrix has 3 columns; expected 2 (x, y)"));
  EXPECT_THAT(MessageOf<std::invalid_argument>([&] {
                figure.At(0, 0).AddBars({"a", "b"}, {{"spilled", {1}, {}, colors::kGrey}});
              }),
              HasSubstr("series 'spilled' has 1 values; expected 2 (one per category)"));
}

TEST(Axes, NonFiniteValueIsRejectedByNameAndIndex) {
  Figure figure(1, 1);
  EXPECT_THAT(MessageOf<std::invalid_argument>([&] {
                figure.At(0, 0).AddLine({0, 1, 2}, {0, std::nan(""), 2}, {}, "demonstration");
              }),
              HasSubstr("series 'demonstration': y[1] is nan; expected a finite number"));
  EXPECT_THAT(MessageOf<std::invalid_argument>([&] {
                figure.At(0, 0).AddLine({0, INFINITY}, {0, 1}, {});
              }),
              HasSubstr("series #0 (unlabelled): x[1] is inf"));
  EXPECT_THAT(MessageOf<std::invalid_argument>([&] {
                figure.At(0, 0).AddBand({0, 1}, {0, 2}, {1, 1}, {}, "std");
              }),
              HasSubstr("series 'std': lo[1] = 2 is above hi[1] = 1; expected lo <= hi"));
  EXPECT_THAT(MessageOf<std::invalid_argument>(
                  [&] { figure.At(0, 0).AddCircle(0, 0, -1, {}, {}, "keep-out"); }),
              HasSubstr("series 'keep-out': radius is -1; expected a finite value > 0"));
}

TEST(Figure, BadGridAndOptionsNameTheField) {
  EXPECT_THAT(MessageOf<std::invalid_argument>([] { Figure f(0, 2); }),
              HasSubstr("grid is 0 x 2; expected 1..16 rows and columns"));
  FigureOptions options;
  options.png_scale = 0;
  EXPECT_THAT(MessageOf<std::invalid_argument>([&] { Figure f(1, 1, options); }),
              HasSubstr("FigureOptions.png_scale is 0"));
  Figure figure(2, 3);
  EXPECT_THAT(MessageOf<std::out_of_range>([&] { figure.At(2, 0); }),
              HasSubstr("(2, 0) is outside the 2 x 3 grid"));
  BarChartOptions bars;
  bars.group_width = 1.5;
  EXPECT_THAT(MessageOf<std::invalid_argument>([&] { bars.Validate(); }),
              HasSubstr("BarChartOptions.group_width is 1.5; expected (0, 1]"));
}

TEST(Figure, TooSmallPanelIsReportedNotDrawnGarbled) {
  ScratchDir dir;
  FigureOptions options;
  options.width = 60;
  options.height = 40;
  Figure figure(3, 3, options);
  figure.At(0, 0).AddLine({0, 1}, {0, 1}, {});
  EXPECT_THAT(MessageOf<std::invalid_argument>([&] { figure.Save(dir.File("small.png")); }),
              HasSubstr("leaves no room for the plot"));
  EXPECT_TRUE(dir.List().empty());
}

}  // namespace
}  // namespace ltldmp::figures
