#include "render/figures/figures.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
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
using ::testing::HasSubstr;
using testing::Image;
using testing::IsWellFormedXml;
using testing::OverWhite;
using testing::ReadFileText;
using testing::ReadPng;
using testing::Region;

// T x 2 points from (0.1, 0.2) to (0.9, 0.8), bowed by `bow`.
Eigen::MatrixXd Curve(double bow, int T = 50) {
  Eigen::MatrixXd p(T, 2);
  for (int t = 0; t < T; ++t) {
    const double s = t / (T - 1.0);
    p(t, 0) = 0.1 + 0.8 * s;
    p(t, 1) = 0.2 + 0.6 * s + bow * std::sin(M_PI * s);
  }
  return p;
}

TrajectoryPanel Panel(const std::string& title, bool learned) {
  TrajectoryPanel p;
  p.title = title;
  p.demonstration = Curve(0.0);
  if (learned) {
    p.unconstrained = Curve(0.03);
    p.learned = Curve(-0.2);
  }
  return p;
}

OneShotFigureData FourPanels(bool learned) {
  OneShotFigureData data;
  data.panels = {Panel("avoid", learned), Panel("patrol", learned), Panel("steady", learned),
                 Panel("slow", learned)};
  data.panels[0].keep_out = {{Eigen::Vector2d(0.6, 0.4), 0.1}};
  data.panels[1].visit = {Eigen::Vector2d(0.3, 0.6), Eigen::Vector2d(0.7, 0.3)};
  data.panels[2].y_bounds = Bounds{0.25, 0.75};
  data.panels[3].note = "G(norm(d(p)) <= 0.015)";
  return data;
}

Color KeepOutFill() {
  Color c = colors::kConstraint;
  c.a = 0.22;
  return OverWhite(c);
}

TEST(OneShotFigure, PngHasTheSizeAndEveryPanelShowsDemoAndLearned) {
  ScratchDir dir;
  const OneShotFigureData data = FourPanels(true);
  OneShotFigure(data, dir.File("fig3.png"));
  const Image image = ReadPng(dir.File("fig3.png"));
  ASSERT_TRUE(image.ok) << image.error;
  EXPECT_EQ(image.width, static_cast<int>(data.figure.width * data.figure.png_scale));
  EXPECT_EQ(image.height, static_cast<int>(data.figure.height * data.figure.png_scale));
  const Region quadrants[] = {
      {0, 0, 0.5, 0.5}, {0.5, 0, 1, 0.5}, {0, 0.5, 0.5, 1}, {0.5, 0.5, 1, 1}};
  for (const Region& q : quadrants) {
    EXPECT_GT(CountNear(image, colors::kDemo, 30, q), 200);
    EXPECT_GT(CountNear(image, colors::kLearned, 30, q), 200);
    EXPECT_GT(CountNear(image, colors::kUnconstrained, 30, q), 50);
  }
  // The keep-out disc is in the avoid panel only; the patrol points are red in the second.
  EXPECT_GT(CountNear(image, KeepOutFill(), 12, quadrants[0]), 1000);
  EXPECT_EQ(CountNear(image, KeepOutFill(), 12, quadrants[3]), 0);
  EXPECT_GT(CountNear(image, colors::kConstraint, 30, quadrants[1]), 100);
  EXPECT_GT(CountNear(image, colors::kConstraint, 30, quadrants[2]), 100);  // the bounds
  EXPECT_EQ(CountNear(image, colors::kConstraint, 30, quadrants[3]), 0);    // slow: no region
}

TEST(OneShotFigure, WithoutLearnedSeriesThereIsNoBlue) {
  ScratchDir dir;
  OneShotFigure(FourPanels(false), dir.File("demo_only.png"));
  const Image image = ReadPng(dir.File("demo_only.png"));
  ASSERT_TRUE(image.ok) << image.error;
  EXPECT_GT(CountNear(image, colors::kDemo), 1000);
  EXPECT_EQ(CountNear(image, colors::kLearned), 0);
  EXPECT_EQ(CountNear(image, colors::kUnconstrained), 0);
}

TEST(OneShotFigure, SvgIsWellFormedAndPdfHasItsHeader) {
  ScratchDir dir;
  OneShotFigure(FourPanels(true), dir.File("fig3.svg"));
  OneShotFigure(FourPanels(true), dir.File("fig3.pdf"));
  const std::string svg = ReadFileText(dir.File("fig3.svg"));
  std::string error;
  EXPECT_TRUE(IsWellFormedXml(svg, &error)) << error;
  // At least the 3 trajectories of each of the 4 panels are paths.
  EXPECT_GE(CountDrawnPaths(svg), 12);
  EXPECT_EQ(ReadFileText(dir.File("fig3.pdf")).substr(0, 5), "%PDF-");
}

TEST(OneShotFigure, BadPanelDataNamesPanelAndSeries) {
  ScratchDir dir;
  OneShotFigureData data = FourPanels(true);
  data.panels[1].learned(3, 1) = std::nan("");
  EXPECT_THAT(ThrowMessage<base::InputError>([&] { OneShotFigure(data, dir.File("x.png")); }),
              HasSubstr("OneShotFigure: panel 1 'patrol': learned(3, 1) is nan; expected a finite "
                        "number"));
  data = FourPanels(true);
  data.panels[2].demonstration.resize(0, 2);
  EXPECT_THAT(ThrowMessage<base::InputError>([&] { OneShotFigure(data, dir.File("x.png")); }),
              HasSubstr("panel 2 'steady': demonstration is empty; expected at least 1 row"));
  data = FourPanels(true);
  data.panels[0].unconstrained = Eigen::MatrixXd::Zero(10, 3);
  EXPECT_THAT(ThrowMessage<base::InputError>([&] { OneShotFigure(data, dir.File("x.png")); }),
              HasSubstr("panel 0 'avoid': unconstrained has 3 columns; expected 2"));
  data = FourPanels(true);
  data.panels[0].keep_out[0].radius = 0;
  EXPECT_THAT(ThrowMessage<base::InputError>([&] { OneShotFigure(data, dir.File("x.png")); }),
              HasSubstr("panel 0 'avoid': keep_out[0] has centre (0.6, 0.4) and radius 0"));
  data.panels.clear();
  EXPECT_THAT(ThrowMessage<base::InputError>([&] { OneShotFigure(data, dir.File("x.png")); }),
              HasSubstr("0 panels; expected 1..8"));
  EXPECT_TRUE(dir.List().empty());
}

TEST(OneShotFigure, UnwritablePathIsNamed) {
  ScratchDir dir;
  dir.Write("blocker", "a file, not a folder");
  const std::string path = dir.File("blocker/fig3.png");
  EXPECT_THAT(ThrowMessage<std::runtime_error>([&] { OneShotFigure(FourPanels(true), path); }),
              HasSubstr("cannot write '" + path + "'"));
}

TEST(ElaborationFigure, DrawsAllConstraintsWithDemoAndLearned) {
  ScratchDir dir;
  ElaborationFigureData data;
  data.panel = Panel("avoid + steady + patrol", true);
  data.panel.keep_out = {{Eigen::Vector2d(0.5, 0.5), 0.12}};
  data.panel.visit = {Eigen::Vector2d(0.3, 0.3)};
  data.panel.y_bounds = Bounds{0.25, 0.75};
  ElaborationFigure(data, dir.File("fig5.png"));
  const Image image = ReadPng(dir.File("fig5.png"));
  ASSERT_TRUE(image.ok) << image.error;
  EXPECT_EQ(image.width, static_cast<int>(data.figure.width * data.figure.png_scale));
  EXPECT_EQ(image.height, static_cast<int>(data.figure.height * data.figure.png_scale));
  EXPECT_GT(CountNear(image, colors::kDemo), 300);
  EXPECT_GT(CountNear(image, colors::kLearned), 300);
  EXPECT_GT(CountNear(image, KeepOutFill(), 12), 2000);
  EXPECT_GT(CountNear(image, colors::kConstraint), 300);
}

LossCurveFigureData TwoCurves(int seeds, int epochs) {
  LossCurveFigureData data;
  for (int c = 0; c < 2; ++c) {
    LossCurve curve;
    curve.label = c == 0 ? "train-only" : "adversarial";
    curve.color = c == 0 ? colors::kDemo : colors::kLearned;
    curve.losses.resize(seeds, epochs);
    for (int s = 0; s < seeds; ++s) {
      for (int e = 0; e < epochs; ++e) {
        curve.losses(s, e) = 0.1 * std::exp(-e / (10.0 + 10 * c)) * (1 + 0.1 * s) + 1e-4;
      }
    }
    data.curves.push_back(curve);
  }
  return data;
}

TEST(LossCurveFigure, DrawsBothCurvesOnALogAxis) {
  ScratchDir dir;
  const LossCurveFigureData data = TwoCurves(4, 100);
  LossCurveFigure(data, dir.File("fig6.png"));
  const Image image = ReadPng(dir.File("fig6.png"));
  ASSERT_TRUE(image.ok) << image.error;
  EXPECT_EQ(image.width, 840);
  EXPECT_EQ(image.height, 560);
  EXPECT_GT(CountNear(image, colors::kDemo), 300);
  EXPECT_GT(CountNear(image, colors::kLearned), 300);
  LossCurveFigure(data, dir.File("fig6.svg"));
  std::string error;
  EXPECT_TRUE(IsWellFormedXml(ReadFileText(dir.File("fig6.svg")), &error)) << error;
}

TEST(LossCurveFigure, BadCurvesAreNamed) {
  ScratchDir dir;
  LossCurveFigureData data = TwoCurves(3, 20);
  data.curves[1].losses = Eigen::MatrixXd::Ones(3, 19);
  EXPECT_THAT(ThrowMessage<base::InputError>([&] { LossCurveFigure(data, dir.File("x.png")); }),
              HasSubstr("curve 'adversarial': losses has 19 epochs (columns); expected 20"));
  data = TwoCurves(3, 20);
  data.curves[0].losses.setConstant(-1.0);
  EXPECT_THAT(ThrowMessage<base::InputError>([&] { LossCurveFigure(data, dir.File("x.png")); }),
              HasSubstr("curve 'train-only': the mean loss at epoch index 0 is -1; a log y-axis "
                        "expects > 0"));
  data.log_y = false;
  EXPECT_NO_THROW(LossCurveFigure(data, dir.File("linear.png")));
  data = TwoCurves(3, 20);
  data.curves[0].losses(2, 5) = INFINITY;
  EXPECT_THAT(ThrowMessage<base::InputError>([&] { LossCurveFigure(data, dir.File("x.png")); }),
              HasSubstr("curve 'train-only': losses(2, 5) is inf"));
  data = TwoCurves(3, 20);
  data.epochs = {1, 2, 3};
  EXPECT_THAT(ThrowMessage<base::InputError>([&] { LossCurveFigure(data, dir.File("x.png")); }),
              HasSubstr("epochs has 3 values; expected 20"));
}

PoseDimensionsFigureData Poses(bool learned) {
  PoseDimensionsFigureData data;
  auto make = [](int n, double shift) {
    PoseSeries s;
    s.time = Eigen::VectorXd::LinSpaced(n, 0.0, 1.0);
    s.pose.resize(n, 6);
    for (int i = 0; i < n; ++i) {
      for (int d = 0; d < 6; ++d) s.pose(i, d) = std::sin(3 * s.time[i] + d) + shift * d;
    }
    return s;
  };
  data.demonstration = make(40, 0.0);
  if (learned) data.learned = make(100, 0.05);
  return data;
}

TEST(PoseDimensionsFigure, EveryDimensionShowsDemoAndLearned) {
  ScratchDir dir;
  PoseDimensionsFigure(Poses(true), dir.File("fig8.png"));
  const Image image = ReadPng(dir.File("fig8.png"));
  ASSERT_TRUE(image.ok) << image.error;
  EXPECT_EQ(image.width, 840);
  EXPECT_EQ(image.height, 1120);
  // Six stacked panels: each sixth of the height holds both colours.
  for (int d = 0; d < 6; ++d) {
    const Region strip{0, d / 6.0, 1, (d + 1) / 6.0};
    EXPECT_GT(CountNear(image, colors::kDemo, 30, strip), 100) << "dimension " << d;
    EXPECT_GT(CountNear(image, colors::kLearned, 30, strip), 100) << "dimension " << d;
  }
}

TEST(PoseDimensionsFigure, DemonstrationOnlyHasNoBlue) {
  ScratchDir dir;
  PoseDimensionsFigure(Poses(false), dir.File("demo.png"));
  const Image image = ReadPng(dir.File("demo.png"));
  ASSERT_TRUE(image.ok) << image.error;
  EXPECT_GT(CountNear(image, colors::kDemo), 600);
  EXPECT_EQ(CountNear(image, colors::kLearned), 0);
}

TEST(PoseDimensionsFigure, BadShapesAreNamed) {
  ScratchDir dir;
  PoseDimensionsFigureData data = Poses(true);
  data.learned.pose.conservativeResize(Eigen::NoChange, 5);
  EXPECT_THAT(
      ThrowMessage<base::InputError>([&] { PoseDimensionsFigure(data, dir.File("x.png")); }),
      HasSubstr("PoseDimensionsFigure: learned pose has 5 columns; expected 6"));
  data = Poses(true);
  data.demonstration.time.conservativeResize(39);
  EXPECT_THAT(
      ThrowMessage<base::InputError>([&] { PoseDimensionsFigure(data, dir.File("x.png")); }),
      HasSubstr("demonstration has 39 times but 40 poses; expected equal lengths"));
}

SpillChartData ThreeModes() {
  SpillChartData data;
  data.modes = {{"unconstrained", {4, 5, 3}, {5, 4, 6}, {1, 1, 1}},
                {"constrained", {1, 0, 2}, {9, 10, 7}, {0, 0, 1}},
                {"refined", {0, 0, 1}, {10, 10, 9}, {0, 0, 0}}};
  return data;
}

TEST(SpillChart, DrawsTheThreeCountsInTheirColours) {
  ScratchDir dir;
  SpillChart(ThreeModes(), dir.File("spill.png"));
  const Image image = ReadPng(dir.File("spill.png"));
  ASSERT_TRUE(image.ok) << image.error;
  EXPECT_GT(CountNear(image, colors::kConstraint, 20), 1000);
  EXPECT_GT(CountNear(image, colors::kGreen, 20), 3000);
  EXPECT_GT(CountNear(image, colors::kGrey, 20), 300);
  EXPECT_EQ(CountNear(image, colors::kLearned), 0);
  // The mean of each bar is printed: "4.0", "8.7", "9.7" among others, as glyphs in the SVG.
  SpillChart(ThreeModes(), dir.File("spill.svg"));
  std::string error;
  EXPECT_TRUE(IsWellFormedXml(ReadFileText(dir.File("spill.svg")), &error)) << error;
}

TEST(SpillChart, BadCountsNameTheMode) {
  ScratchDir dir;
  SpillChartData data = ThreeModes();
  data.modes[2].poured.pop_back();
  EXPECT_THAT(ThrowMessage<base::InputError>([&] { SpillChart(data, dir.File("x.png")); }),
              HasSubstr("SpillChart: mode 'refined': spilled, poured, in_cup have 3, 2, 3 values"));
  data = ThreeModes();
  data.modes[0].in_cup[1] = std::nan("");
  EXPECT_THAT(ThrowMessage<base::InputError>([&] { SpillChart(data, dir.File("x.png")); }),
              HasSubstr("mode 'unconstrained': in_cup[1] is nan"));
  data.modes.clear();
  EXPECT_THAT(ThrowMessage<base::InputError>([&] { SpillChart(data, dir.File("x.png")); }),
              HasSubstr("SpillChart: no modes"));
}

TEST(ColumnMeanStd, MatchesHandComputedValues) {
  Eigen::MatrixXd samples(2, 3);
  samples << 1, 2, 3, 3, 2, 7;
  Eigen::VectorXd mean, sd;
  ColumnMeanStd(samples, &mean, &sd);
  EXPECT_DOUBLE_EQ(mean[0], 2.0);
  EXPECT_DOUBLE_EQ(mean[1], 2.0);
  EXPECT_DOUBLE_EQ(mean[2], 5.0);
  EXPECT_DOUBLE_EQ(sd[0], 1.0);
  EXPECT_DOUBLE_EQ(sd[1], 0.0);
  EXPECT_DOUBLE_EQ(sd[2], 2.0);
  EXPECT_THAT(ThrowMessage<base::InputError>([] {
                Eigen::VectorXd m, s;
                ColumnMeanStd(Eigen::MatrixXd(0, 3), &m, &s);
              }),
              HasSubstr("samples has 0 rows"));
}

}  // namespace
}  // namespace ltldmp::figures
