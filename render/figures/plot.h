#pragma once
// A small plotting layer on cairo for the paper's figures: a Figure of W x H points holds a grid
// of Axes; each Axes has x/y ranges (automatic with padding, or fixed), an optional equal aspect,
// "nice" linear ticks or decade ticks on a log y-axis, axis labels, a title and a legend; series
// are polylines, markers, translucent filled circles, shaded bands (mean +- std), grouped
// vertical bars with error bars, horizontal lines and text. Figure::Save writes PNG, SVG or PDF
// chosen by the file extension, atomically (base::AtomicFile: a temporary file in the same
// folder, then rename). Series are checked when added (sizes, finiteness) and the message names
// the series.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "base/input_error.h"

namespace ltldmp::figures {

/// An sRGB colour with alpha, every channel in [0, 1].
struct Color {
  double r = 0.0;
  double g = 0.0;
  double b = 0.0;
  double a = 1.0;
};

/// The paper's palette: demonstration orange, learned blue, constraints red.
namespace colors {
inline constexpr Color kDemo{0.90, 0.50, 0.05, 1.0};           // orange, #E6800D
inline constexpr Color kLearned{0.05, 0.30, 0.75, 1.0};        // blue, #0D4DBF
inline constexpr Color kUnconstrained{0.45, 0.70, 0.95, 1.0};  // light blue, #73B3F2
inline constexpr Color kConstraint{0.80, 0.08, 0.08, 1.0};     // red, #CC1414
inline constexpr Color kGreen{0.10, 0.55, 0.25, 1.0};
inline constexpr Color kGrey{0.45, 0.45, 0.45, 1.0};
inline constexpr Color kPurple{0.50, 0.25, 0.65, 1.0};
inline constexpr Color kBlack{0.0, 0.0, 0.0, 1.0};
}  // namespace colors

enum class Dash { kSolid, kDashed, kDotted };
enum class Scale { kLinear, kLog };
enum class MarkerShape { kCircle, kSquare, kTriangle, kCross, kStar };
/// Where the legend goes: kBest picks the inside corner covering the fewest data points;
/// kOutsideRight reserves room right of the axes (the axes shrink).
enum class LegendPosition {
  kBest,
  kUpperRight,
  kUpperLeft,
  kLowerRight,
  kLowerLeft,
  kOutsideRight,
  kNone
};
/// Which point of a text's box sits at the anchor position.
enum class TextAnchor { kLeft, kCenter, kRight };
/// Coordinates of a text position: data units, or fractions of the axes box (0..1, y up).
enum class Coords { kData, kAxes };

struct LineStyle {
  Color color = colors::kBlack;
  double width = 1.5;  // points
  Dash dash = Dash::kSolid;
};

struct MarkerStyle {
  Color color = colors::kBlack;
  MarkerShape shape = MarkerShape::kCircle;
  double size = 6.0;                  // points, the marker's diameter
  Color edge = {0.0, 0.0, 0.0, 0.0};  // alpha 0: no outline
};

/// One bar series of a grouped bar chart: one value (and optional error) per category.
struct BarSeries {
  std::string label;
  std::vector<double> values;  // one per category
  std::vector<double> errors;  // empty, or one non-negative half-length per category
  Color color = colors::kGrey;
};

struct BarChartOptions {
  double group_width = 0.8;  // fraction of the category spacing that a group fills, (0, 1]
  bool value_labels = true;  // print each bar's value above it
  int value_decimals = 1;    // digits after the point in the value labels, 0..6
  void Validate() const;     // throws base::InputError naming the field
};

/// "Nice" ticks for [lo, hi]: multiples of a step 1, 2, 2.5 or 5 times a power of ten, all
/// inside [lo, hi], between 3 and 10 of them for target in [3, 8]. Throws base::InputError
/// if lo or hi is not finite, lo >= hi, or target is outside [2, 10].
std::vector<double> NiceTicks(double lo, double hi, int target = 6);

/// Ticks of a log axis over [lo, hi] (0 < lo < hi): the powers of ten inside the range (every
/// k-th decade if there are more than 8); when fewer than 2 decades fall inside, also 2x and 5x
/// multiples. Throws base::InputError for non-positive, non-finite or empty ranges.
std::vector<double> LogTicks(double lo, double hi);

/// A tick label for `value` on an axis whose ticks are `step` apart: as many decimals as the
/// step needs, "-0" printed as "0", scientific notation for very large or small magnitudes.
std::string FormatTick(double value, double step);

class Figure;

/// One panel of a Figure. Obtained from Figure::At; the Figure owns it.
class Axes {
 public:
  Axes();
  ~Axes();
  Axes(const Axes&) = delete;
  Axes& operator=(const Axes&) = delete;

  void SetTitle(const std::string& title);
  void SetXLabel(const std::string& label);
  void SetYLabel(const std::string& label);
  /// Fixed ranges; throws base::InputError unless lo < hi, both finite (and > 0 on a log
  /// axis, checked when drawing).
  void SetXRange(double lo, double hi);
  void SetYRange(double lo, double hi);
  /// Fraction of the data span added on each side of automatic ranges (default 0.05).
  void SetPadding(double fraction);
  /// One data unit is as long on x as on y; the axes box shrinks (centred) to keep it.
  void SetEqualAspect(bool equal);
  void SetYScale(Scale scale);
  void SetLegend(LegendPosition position);
  /// Light grid lines at the major ticks.
  void SetGrid(bool grid);
  /// Draws no tick labels on x (for stacked panels sharing an x-axis); the ticks stay.
  void SetXTickLabelsVisible(bool visible);

  /// A polyline through (x[i], y[i]). `label` names the series in messages and (when non-empty)
  /// in the legend. Throws base::InputError("... series '<label>' ...") if the series is
  /// empty, x and y differ in length, or a value is not finite.
  void AddLine(const std::vector<double>& x, const std::vector<double>& y, const LineStyle& style,
               const std::string& label = "");
  /// The same for a T x 2 matrix of points (column 0 = x, column 1 = y). (A separate name: an
  /// overload of AddLine would make brace-initialised calls ambiguous.)
  void AddLinePoints(const Eigen::MatrixXd& xy, const LineStyle& style,
                     const std::string& label = "");
  /// Markers at (x[i], y[i]); the same checks as AddLine.
  void AddMarkers(const std::vector<double>& x, const std::vector<double>& y,
                  const MarkerStyle& style, const std::string& label = "");
  /// A filled circle in data units (the axes should have an equal aspect for it to look round);
  /// `edge` alpha 0 draws no outline. Throws for a non-finite centre or a radius <= 0.
  void AddCircle(double cx, double cy, double radius, const Color& fill, const LineStyle& edge,
                 const std::string& label = "");
  /// A shaded band between lo[i] and hi[i] over x[i] (fill colour with its alpha). Throws if
  /// sizes differ, values are not finite, or lo[i] > hi[i].
  void AddBand(const std::vector<double>& x, const std::vector<double>& lo,
               const std::vector<double>& hi, const Color& fill, const std::string& label = "");
  /// A horizontal line across the whole axes at height y.
  void AddHLine(double y, const LineStyle& style, const std::string& label = "");
  /// Grouped vertical bars: category i is centred at x = i, its series side by side; the
  /// categories become the x tick labels. Throws if a series has the wrong number of values or
  /// errors, or a non-finite value, or an error < 0.
  void AddBars(const std::vector<std::string>& categories, const std::vector<BarSeries>& series,
               const BarChartOptions& options = {});
  /// Text at (x, y) in `coords`, font size in points.
  void AddText(double x, double y, const std::string& text, Coords coords = Coords::kData,
               TextAnchor anchor = TextAnchor::kLeft, double size = 9.0,
               const Color& color = colors::kBlack);

  struct Impl;

 private:
  friend class Figure;
  std::unique_ptr<Impl> impl_;
};

struct FigureOptions {
  double width = 480.0;     // points (1/72 inch); PNG pixels = width * png_scale
  double height = 360.0;    // points
  double png_scale = 2.0;   // pixels per point in PNG output, (0, 8]
  double font_size = 10.0;  // points: tick labels; titles and axis labels are derived from it
  double margin = 6.0;      // points of blank border around the figure
  /// Throws base::InputError("FigureOptions.<field> ...") for bad values.
  void Validate() const;
};

/// A figure: a rows x cols grid of Axes, an optional super-title, saved as PNG/SVG/PDF.
class Figure {
 public:
  /// Throws base::InputError if rows or cols is outside [1, 16] or options are bad.
  Figure(int rows, int cols, const FigureOptions& options = {});
  ~Figure();
  Figure(const Figure&) = delete;
  Figure& operator=(const Figure&) = delete;

  /// The axes at (row, col), 0-based. Throws std::out_of_range naming the index and grid size.
  Axes& At(int row, int col);
  int rows() const { return rows_; }
  int cols() const { return cols_; }
  const FigureOptions& options() const { return options_; }
  void SetTitle(const std::string& title);

  /// Writes the figure; the format follows the extension of `path` (".png", ".svg", ".pdf",
  /// case-insensitive). Missing parent folders are created. The figure goes to a temporary
  /// file in the same folder first, which is renamed to `path` when complete (base::AtomicFile),
  /// so `path` is either the old file or the complete new one, and a failed save leaves no
  /// temporary file. Throws std::runtime_error naming the path (and cairo's status string or
  /// the system error) if it cannot be written, and base::InputError for an unknown
  /// extension or data a log axis cannot show.
  void Save(const std::string& path) const;

 private:
  int rows_;
  int cols_;
  FigureOptions options_;
  std::string title_;
  std::vector<std::unique_ptr<Axes>> axes_;
};

}  // namespace ltldmp::figures
