#include "render/figures/plot.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace ltldmp::figures {

// ---------------------------------------------------------------------------------------------
// Series storage
// ---------------------------------------------------------------------------------------------
namespace internal {

struct LineSeries {
  std::vector<double> x, y;
  LineStyle style;
};
struct MarkerSeries {
  std::vector<double> x, y;
  MarkerStyle style;
};
struct CircleSeries {
  double cx, cy, r;
  Color fill;
  LineStyle edge;
};
struct BandSeries {
  std::vector<double> x, lo, hi;
  Color fill;
};
struct HLineSeries {
  double y;
  LineStyle style;
};
struct BarGroup {
  std::vector<std::string> categories;
  std::vector<BarSeries> series;
  BarChartOptions options;
};
struct TextItem {
  double x, y;
  std::string text;
  Coords coords;
  TextAnchor anchor;
  double size;
  Color color;
};
enum class LegendKind { kLine, kMarker, kPatch, kCircle };
struct LegendEntry {
  LegendKind kind;
  std::string label;
  LineStyle line;
  MarkerStyle marker;
  Color fill;
};

}  // namespace internal

struct Axes::Impl {
  std::string title, xlabel, ylabel;
  bool fixed_x = false, fixed_y = false;
  double xlo = 0, xhi = 1, ylo = 0, yhi = 1;
  double padding = 0.05;
  bool equal_aspect = false;
  Scale yscale = Scale::kLinear;
  LegendPosition legend = LegendPosition::kBest;
  bool grid = false;
  bool xtick_labels = true;
  int series_count = 0;
  std::vector<internal::LineSeries> lines;
  std::vector<internal::MarkerSeries> markers;
  std::vector<internal::CircleSeries> circles;
  std::vector<internal::BandSeries> bands;
  std::vector<internal::HLineSeries> hlines;
  std::vector<internal::BarGroup> bars;
  std::vector<internal::TextItem> texts;
  std::vector<internal::LegendEntry> legend_entries;
  // Names of the series, in the order added, for messages about the log axis.
  std::vector<std::string> line_names, marker_names, band_names;
};

namespace {

std::string NumberText(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string SeriesName(const std::string& label, int index) {
  if (!label.empty()) return "series '" + label + "'";
  return "series #" + std::to_string(index) + " (unlabelled)";
}

void CheckFinite(const std::string& where, const std::string& series, const char* name,
                 const std::vector<double>& v) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      throw std::invalid_argument(where + ": " + series + ": " + name + "[" + std::to_string(i) +
                                  "] is " + NumberText(v[i]) + "; expected a finite number");
    }
  }
}

void CheckXY(const std::string& where, const std::string& series, const std::vector<double>& x,
             const std::vector<double>& y) {
  if (x.empty() && y.empty()) {
    throw std::invalid_argument(where + ": " + series +
                                " is empty; expected at least 1 point, got 0");
  }
  if (x.size() != y.size()) {
    throw std::invalid_argument(where + ": " + series + ": x has " + std::to_string(x.size()) +
                                " values but y has " + std::to_string(y.size()) +
                                "; expected equal lengths");
  }
  CheckFinite(where, series, "x", x);
  CheckFinite(where, series, "y", y);
}

void CheckStyle(const std::string& where, const std::string& series, const LineStyle& style) {
  if (!(style.width > 0.0) || !std::isfinite(style.width)) {
    throw std::invalid_argument(where + ": " + series + ": line width is " +
                                NumberText(style.width) + "; expected a finite value > 0");
  }
}

void CheckRange(const char* where, double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi)) {
    throw std::invalid_argument(std::string(where) + ": range [" + NumberText(lo) + ", " +
                                NumberText(hi) + "] is invalid; expected finite lo < hi");
  }
}

// A nice step is kMantissa[index] * 10^exponent.
constexpr std::array<double, 4> kMantissa = {1.0, 2.0, 2.5, 5.0};
struct Step {
  int index;
  int exponent;
  double value() const { return kMantissa[index] * std::pow(10.0, exponent); }
  Step Smaller() const { return index == 0 ? Step{3, exponent - 1} : Step{index - 1, exponent}; }
  Step Larger() const { return index == 3 ? Step{0, exponent + 1} : Step{index + 1, exponent}; }
};

Step NiceStepAtLeast(double raw) {
  const int e = static_cast<int>(std::floor(std::log10(raw)));
  const double r = raw / std::pow(10.0, e);
  constexpr double kTol = 1e-9;
  for (int i = 0; i < 4; ++i) {
    if (r <= kMantissa[i] * (1 + kTol)) return Step{i, e};
  }
  return Step{0, e + 1};
}

std::vector<double> TicksWithStep(double lo, double hi, double step) {
  std::vector<double> ticks;
  const double k0 = std::ceil(lo / step - 1e-9);
  const double k1 = std::floor(hi / step + 1e-9);
  for (double k = k0; k <= k1; k += 1.0) {
    double v = k * step;
    if (std::abs(v) < step * 1e-9) v = 0.0;
    ticks.push_back(v);
    if (ticks.size() > 1000) break;  // unreachable for the steps below; guards the loop
  }
  return ticks;
}

bool IsPowerOfTen(double v) {
  if (!(v > 0)) return false;
  const double e = std::round(std::log10(v));
  return std::abs(v / std::pow(10.0, e) - 1.0) < 1e-9;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Ticks
// ---------------------------------------------------------------------------------------------
std::vector<double> NiceTicks(double lo, double hi, int target) {
  CheckRange("NiceTicks", lo, hi);
  if (target < 2 || target > 10) {
    throw std::invalid_argument("NiceTicks: target is " + std::to_string(target) +
                                "; expected 2..10");
  }
  Step step = NiceStepAtLeast((hi - lo) / target);
  std::vector<double> ticks = TicksWithStep(lo, hi, step.value());
  // Floating-point edge cases and small targets: walk the nice sequence until 3..10 fit.
  for (int guard = 0; guard < 16 && ticks.size() < 3; ++guard) {
    step = step.Smaller();
    ticks = TicksWithStep(lo, hi, step.value());
  }
  for (int guard = 0; guard < 16 && ticks.size() > 10; ++guard) {
    step = step.Larger();
    ticks = TicksWithStep(lo, hi, step.value());
  }
  return ticks;
}

std::vector<double> LogTicks(double lo, double hi) {
  CheckRange("LogTicks", lo, hi);
  if (!(lo > 0)) {
    throw std::invalid_argument("LogTicks: range [" + NumberText(lo) + ", " + NumberText(hi) +
                                "] is invalid; expected 0 < lo < hi");
  }
  const int e0 = static_cast<int>(std::ceil(std::log10(lo) - 1e-9));
  const int e1 = static_cast<int>(std::floor(std::log10(hi) + 1e-9));
  std::vector<double> ticks;
  if (e1 - e0 + 1 >= 2) {
    const int n = e1 - e0 + 1;
    const int stride = (n + 7) / 8;
    for (int e = e0; e <= e1; e += stride) ticks.push_back(std::pow(10.0, e));
    return ticks;
  }
  const int f0 = static_cast<int>(std::floor(std::log10(lo)));
  const int f1 = static_cast<int>(std::ceil(std::log10(hi)));
  for (int e = f0; e <= f1; ++e) {
    for (double m : {1.0, 2.0, 5.0}) {
      const double v = m * std::pow(10.0, e);
      if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) ticks.push_back(v);
    }
  }
  if (ticks.size() < 2) return NiceTicks(lo, hi);
  return ticks;
}

std::string FormatTick(double value, double step) {
  if (!std::isfinite(value) || !std::isfinite(step) || !(step > 0)) return NumberText(value);
  if (std::abs(value) < step * 1e-9) value = 0.0;
  char buffer[64];
  const double magnitude = std::max(std::abs(value), step);
  if (magnitude >= 1e6 || step < 1e-4) {
    std::snprintf(buffer, sizeof(buffer), "%.3g", value);
  } else {
    int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
    while (decimals < 8) {
      const double scaled = step * std::pow(10.0, decimals);
      if (std::abs(scaled - std::round(scaled)) < 1e-6 * std::max(1.0, scaled)) break;
      ++decimals;
    }
    std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  }
  std::string text = buffer;
  if (text.find_first_not_of("-0.") == std::string::npos && text[0] == '-') text.erase(0, 1);
  return text;
}

void BarChartOptions::Validate() const {
  if (!(group_width > 0.0 && group_width <= 1.0)) {
    throw std::invalid_argument("BarChartOptions.group_width is " + NumberText(group_width) +
                                "; expected (0, 1]");
  }
  if (value_decimals < 0 || value_decimals > 6) {
    throw std::invalid_argument("BarChartOptions.value_decimals is " +
                                std::to_string(value_decimals) + "; expected 0..6");
  }
}

void FigureOptions::Validate() const {
  auto positive = [](const char* field, double v, double max) {
    if (!std::isfinite(v) || !(v > 0.0) || v > max) {
      throw std::invalid_argument(std::string("FigureOptions.") + field + " is " + NumberText(v) +
                                  "; expected a value in (0, " + NumberText(max) + "]");
    }
  };
  positive("width", width, 10000.0);
  positive("height", height, 10000.0);
  positive("png_scale", png_scale, 8.0);
  positive("font_size", font_size, 100.0);
  if (!std::isfinite(margin) || margin < 0.0 || 2 * margin >= std::min(width, height)) {
    throw std::invalid_argument("FigureOptions.margin is " + NumberText(margin) +
                                "; expected >= 0 and less than half the width and height");
  }
}

// ---------------------------------------------------------------------------------------------
// Axes
// ---------------------------------------------------------------------------------------------
Axes::Axes() : impl_(std::make_unique<Impl>()) {}
Axes::~Axes() = default;

void Axes::SetTitle(const std::string& title) { impl_->title = title; }
void Axes::SetXLabel(const std::string& label) { impl_->xlabel = label; }
void Axes::SetYLabel(const std::string& label) { impl_->ylabel = label; }
void Axes::SetXRange(double lo, double hi) {
  CheckRange("Axes::SetXRange", lo, hi);
  impl_->fixed_x = true;
  impl_->xlo = lo;
  impl_->xhi = hi;
}
void Axes::SetYRange(double lo, double hi) {
  CheckRange("Axes::SetYRange", lo, hi);
  impl_->fixed_y = true;
  impl_->ylo = lo;
  impl_->yhi = hi;
}
void Axes::SetPadding(double fraction) {
  if (!std::isfinite(fraction) || fraction < 0.0 || fraction > 1.0) {
    throw std::invalid_argument("Axes::SetPadding: fraction is " + NumberText(fraction) +
                                "; expected 0..1");
  }
  impl_->padding = fraction;
}
void Axes::SetEqualAspect(bool equal) { impl_->equal_aspect = equal; }
void Axes::SetYScale(Scale scale) { impl_->yscale = scale; }
void Axes::SetLegend(LegendPosition position) { impl_->legend = position; }
void Axes::SetGrid(bool grid) { impl_->grid = grid; }
void Axes::SetXTickLabelsVisible(bool visible) { impl_->xtick_labels = visible; }

void Axes::AddLine(const std::vector<double>& x, const std::vector<double>& y,
                   const LineStyle& style, const std::string& label) {
  const std::string name = SeriesName(label, impl_->series_count);
  CheckXY("Axes::AddLine", name, x, y);
  CheckStyle("Axes::AddLine", name, style);
  ++impl_->series_count;
  impl_->lines.push_back({x, y, style});
  impl_->line_names.push_back(name);
  if (!label.empty()) {
    impl_->legend_entries.push_back({internal::LegendKind::kLine, label, style, {}, {}});
  }
}

void Axes::AddLinePoints(const Eigen::MatrixXd& xy, const LineStyle& style,
                         const std::string& label) {
  if (xy.cols() != 2) {
    throw std::invalid_argument("Axes::AddLinePoints: " + SeriesName(label, impl_->series_count) +
                                ": matrix has " + std::to_string(xy.cols()) +
                                " columns; expected 2 (x, y)");
  }
  std::vector<double> x(xy.rows()), y(xy.rows());
  for (Eigen::Index i = 0; i < xy.rows(); ++i) {
    x[i] = xy(i, 0);
    y[i] = xy(i, 1);
  }
  AddLine(x, y, style, label);
}

void Axes::AddMarkers(const std::vector<double>& x, const std::vector<double>& y,
                      const MarkerStyle& style, const std::string& label) {
  const std::string name = SeriesName(label, impl_->series_count);
  CheckXY("Axes::AddMarkers", name, x, y);
  if (!(style.size > 0.0) || !std::isfinite(style.size)) {
    throw std::invalid_argument("Axes::AddMarkers: " + name + ": marker size is " +
                                NumberText(style.size) + "; expected a finite value > 0");
  }
  ++impl_->series_count;
  impl_->markers.push_back({x, y, style});
  impl_->marker_names.push_back(name);
  if (!label.empty()) {
    impl_->legend_entries.push_back({internal::LegendKind::kMarker, label, {}, style, {}});
  }
}

void Axes::AddCircle(double cx, double cy, double radius, const Color& fill, const LineStyle& edge,
                     const std::string& label) {
  const std::string name = SeriesName(label, impl_->series_count);
  if (!std::isfinite(cx) || !std::isfinite(cy)) {
    throw std::invalid_argument("Axes::AddCircle: " + name + ": centre (" + NumberText(cx) + ", " +
                                NumberText(cy) + ") is not finite; expected finite numbers");
  }
  if (!std::isfinite(radius) || !(radius > 0.0)) {
    throw std::invalid_argument("Axes::AddCircle: " + name + ": radius is " + NumberText(radius) +
                                "; expected a finite value > 0");
  }
  if (edge.color.a > 0) CheckStyle("Axes::AddCircle", name, edge);
  ++impl_->series_count;
  impl_->circles.push_back({cx, cy, radius, fill, edge});
  if (!label.empty()) {
    impl_->legend_entries.push_back({internal::LegendKind::kCircle, label, edge, {}, fill});
  }
}

void Axes::AddBand(const std::vector<double>& x, const std::vector<double>& lo,
                   const std::vector<double>& hi, const Color& fill, const std::string& label) {
  const std::string name = SeriesName(label, impl_->series_count);
  CheckXY("Axes::AddBand", name, x, lo);
  if (hi.size() != x.size()) {
    throw std::invalid_argument("Axes::AddBand: " + name + ": x has " + std::to_string(x.size()) +
                                " values but hi has " + std::to_string(hi.size()) +
                                "; expected equal lengths");
  }
  CheckFinite("Axes::AddBand", name, "hi", hi);
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (lo[i] > hi[i]) {
      throw std::invalid_argument("Axes::AddBand: " + name + ": lo[" + std::to_string(i) +
                                  "] = " + NumberText(lo[i]) + " is above hi[" + std::to_string(i) +
                                  "] = " + NumberText(hi[i]) + "; expected lo <= hi");
    }
  }
  ++impl_->series_count;
  impl_->bands.push_back({x, lo, hi, fill});
  impl_->band_names.push_back(name);
  if (!label.empty()) {
    impl_->legend_entries.push_back({internal::LegendKind::kPatch, label, {}, {}, fill});
  }
}

void Axes::AddHLine(double y, const LineStyle& style, const std::string& label) {
  const std::string name = SeriesName(label, impl_->series_count);
  if (!std::isfinite(y)) {
    throw std::invalid_argument("Axes::AddHLine: " + name + ": y is " + NumberText(y) +
                                "; expected a finite number");
  }
  CheckStyle("Axes::AddHLine", name, style);
  ++impl_->series_count;
  impl_->hlines.push_back({y, style});
  if (!label.empty()) {
    impl_->legend_entries.push_back({internal::LegendKind::kLine, label, style, {}, {}});
  }
}

void Axes::AddBars(const std::vector<std::string>& categories, const std::vector<BarSeries>& series,
                   const BarChartOptions& options) {
  options.Validate();
  if (categories.empty()) {
    throw std::invalid_argument("Axes::AddBars: no categories; expected at least 1");
  }
  if (series.empty()) {
    throw std::invalid_argument("Axes::AddBars: no bar series; expected at least 1");
  }
  if (!impl_->bars.empty()) {
    throw std::invalid_argument(
        "Axes::AddBars: these axes already hold a bar chart; expected one "
        "AddBars call per axes");
  }
  for (std::size_t s = 0; s < series.size(); ++s) {
    const std::string name = SeriesName(series[s].label, impl_->series_count + static_cast<int>(s));
    if (series[s].values.size() != categories.size()) {
      throw std::invalid_argument("Axes::AddBars: " + name + " has " +
                                  std::to_string(series[s].values.size()) + " values; expected " +
                                  std::to_string(categories.size()) + " (one per category)");
    }
    if (!series[s].errors.empty() && series[s].errors.size() != categories.size()) {
      throw std::invalid_argument("Axes::AddBars: " + name + " has " +
                                  std::to_string(series[s].errors.size()) + " errors; expected " +
                                  std::to_string(categories.size()) + " (one per category) or 0");
    }
    CheckFinite("Axes::AddBars", name, "values", series[s].values);
    CheckFinite("Axes::AddBars", name, "errors", series[s].errors);
    for (std::size_t i = 0; i < series[s].errors.size(); ++i) {
      if (series[s].errors[i] < 0) {
        throw std::invalid_argument("Axes::AddBars: " + name + ": errors[" + std::to_string(i) +
                                    "] is " + NumberText(series[s].errors[i]) + "; expected >= 0");
      }
    }
  }
  impl_->series_count += static_cast<int>(series.size());
  impl_->bars.push_back({categories, series, options});
  for (const BarSeries& s : series) {
    if (!s.label.empty()) {
      impl_->legend_entries.push_back({internal::LegendKind::kPatch, s.label, {}, {}, s.color});
    }
  }
}

void Axes::AddText(double x, double y, const std::string& text, Coords coords, TextAnchor anchor,
                   double size, const Color& color) {
  if (!std::isfinite(x) || !std::isfinite(y)) {
    throw std::invalid_argument("Axes::AddText: position of '" + text + "' is (" + NumberText(x) +
                                ", " + NumberText(y) + "); expected finite numbers");
  }
  if (!std::isfinite(size) || !(size > 0)) {
    throw std::invalid_argument("Axes::AddText: size of '" + text + "' is " + NumberText(size) +
                                "; expected a finite value > 0");
  }
  impl_->texts.push_back({x, y, text, coords, anchor, size, color});
}

// ---------------------------------------------------------------------------------------------
// Drawing
// ---------------------------------------------------------------------------------------------
namespace {

struct Rect {
  double x, y, w, h;
  bool Contains(double px, double py) const {
    return px >= x && px <= x + w && py >= y && py <= y + h;
  }
};

void SetColor(cairo_t* cr, const Color& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

void SetLineStyle(cairo_t* cr, const LineStyle& style) {
  SetColor(cr, style.color);
  cairo_set_line_width(cr, style.width);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  const double w = std::max(1.0, style.width);
  switch (style.dash) {
    case Dash::kSolid:
      cairo_set_dash(cr, nullptr, 0, 0);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
      break;
    case Dash::kDashed: {
      const double d[] = {4.0 * w, 2.5 * w};
      cairo_set_dash(cr, d, 2, 0);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
      break;
    }
    case Dash::kDotted: {
      const double d[] = {0.0, 2.2 * w};
      cairo_set_dash(cr, d, 2, 0);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      break;
    }
  }
}

void SetFont(cairo_t* cr, double size, bool bold) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

double TextWidth(cairo_t* cr, const std::string& text, double size, bool bold = false) {
  SetFont(cr, size, bold);
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  return e.x_advance;
}

enum class VAlign { kBaseline, kCenter, kTop, kBottom };

// Draws text with its anchor at (x, y); vertical alignment uses the size (cap height ~0.72 em)
// rather than the ink so that labels of one row line up.
void DrawText(cairo_t* cr, double x, double y, const std::string& text, double size,
              TextAnchor anchor, VAlign valign, const Color& color, bool bold = false,
              double angle = 0.0) {
  if (text.empty()) return;
  const double w = TextWidth(cr, text, size, bold);
  double dx = 0;
  if (anchor == TextAnchor::kCenter) dx = -w / 2;
  if (anchor == TextAnchor::kRight) dx = -w;
  double dy = 0;
  const double cap = 0.72 * size;
  if (valign == VAlign::kCenter) dy = cap / 2;
  if (valign == VAlign::kTop) dy = cap;
  if (valign == VAlign::kBottom) dy = -0.22 * size;
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, angle);
  cairo_move_to(cr, dx, dy);
  SetColor(cr, color);
  cairo_show_text(cr, text.c_str());
  cairo_new_path(cr);
  cairo_restore(cr);
}

// A tick label: base text and an optional superscript (for 10^k).
struct TickLabel {
  std::string base, sup;
};

double TickLabelWidth(cairo_t* cr, const TickLabel& t, double size) {
  double w = TextWidth(cr, t.base, size);
  if (!t.sup.empty()) w += TextWidth(cr, t.sup, 0.72 * size) + 0.5;
  return w;
}

void DrawTickLabel(cairo_t* cr, double x, double y, const TickLabel& t, double size,
                   TextAnchor anchor, VAlign valign) {
  const double w = TickLabelWidth(cr, t, size);
  double left = x;
  if (anchor == TextAnchor::kCenter) left = x - w / 2;
  if (anchor == TextAnchor::kRight) left = x - w;
  DrawText(cr, left, y, t.base, size, TextAnchor::kLeft, valign, colors::kBlack);
  if (!t.sup.empty()) {
    const double bw = TextWidth(cr, t.base, size);
    double baseline = y;
    if (valign == VAlign::kCenter) baseline = y + 0.36 * size;
    if (valign == VAlign::kTop) baseline = y + 0.72 * size;
    DrawText(cr, left + bw + 0.5, baseline - 0.45 * size, t.sup, 0.72 * size, TextAnchor::kLeft,
             VAlign::kBaseline, colors::kBlack);
  }
}

void DrawMarker(cairo_t* cr, double x, double y, const MarkerStyle& m) {
  const double r = m.size / 2;
  cairo_new_path(cr);
  switch (m.shape) {
    case MarkerShape::kCircle:
      cairo_arc(cr, x, y, r, 0, 2 * M_PI);
      break;
    case MarkerShape::kSquare:
      cairo_rectangle(cr, x - r * 0.9, y - r * 0.9, 1.8 * r, 1.8 * r);
      break;
    case MarkerShape::kTriangle:
      cairo_move_to(cr, x, y - r * 1.1);
      cairo_line_to(cr, x + r, y + r * 0.75);
      cairo_line_to(cr, x - r, y + r * 0.75);
      cairo_close_path(cr);
      break;
    case MarkerShape::kStar:
      for (int i = 0; i < 10; ++i) {
        const double a = -M_PI / 2 + i * M_PI / 5;
        const double rr = (i % 2 == 0) ? r * 1.2 : r * 0.5;
        if (i == 0) {
          cairo_move_to(cr, x + rr * std::cos(a), y + rr * std::sin(a));
        } else {
          cairo_line_to(cr, x + rr * std::cos(a), y + rr * std::sin(a));
        }
      }
      cairo_close_path(cr);
      break;
    case MarkerShape::kCross:
      cairo_move_to(cr, x - r, y - r);
      cairo_line_to(cr, x + r, y + r);
      cairo_move_to(cr, x - r, y + r);
      cairo_line_to(cr, x + r, y - r);
      SetColor(cr, m.color);
      cairo_set_dash(cr, nullptr, 0, 0);
      cairo_set_line_width(cr, std::max(1.0, m.size / 5));
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      cairo_stroke(cr);
      return;
  }
  SetColor(cr, m.color);
  if (m.edge.a > 0) {
    cairo_fill_preserve(cr);
    SetColor(cr, m.edge);
    cairo_set_dash(cr, nullptr, 0, 0);
    cairo_set_line_width(cr, std::max(0.6, m.size / 8));
    cairo_stroke(cr);
  } else {
    cairo_fill(cr);
  }
}

// Data ranges and the mapping to the page for one Axes.
struct Frame {
  Rect box;
  double xlo, xhi, ylo, yhi;  // data units (y in data units also on a log axis)
  bool log_y;
  double X(double x) const { return box.x + (x - xlo) / (xhi - xlo) * box.w; }
  double Ty(double y) const { return log_y ? std::log10(y) : y; }
  double Y(double y) const {
    return box.y + box.h - (Ty(y) - Ty(ylo)) / (Ty(yhi) - Ty(ylo)) * box.h;
  }
};

struct Extent {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool Empty() const { return !(lo <= hi); }
};

std::string AxesName(int row, int col, const Axes::Impl& a) {
  std::string s = "axes (" + std::to_string(row) + ", " + std::to_string(col) + ")";
  if (!a.title.empty()) s += " '" + a.title + "'";
  return s;
}

void CheckLogValues(const std::string& axes, const std::string& series, const char* name,
                    const std::vector<double>& v) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!(v[i] > 0)) {
      throw std::invalid_argument(axes + ": the log y-axis cannot show " + series + ": " + name +
                                  "[" + std::to_string(i) + "] is " + NumberText(v[i]) +
                                  "; expected > 0");
    }
  }
}

void PadRange(double* lo, double* hi, double padding) {
  double span = *hi - *lo;
  if (span <= 0) {
    const double half = std::max(std::abs(*lo) * 0.1, 0.5);
    *lo -= half;
    *hi += half;
    return;
  }
  *lo -= span * padding;
  *hi += span * padding;
}

// The data ranges of an Axes (fixed, or from its series with padding).
void ComputeRanges(const std::string& name, const Axes::Impl& a, double* xlo, double* xhi,
                   double* ylo, double* yhi) {
  const bool log_y = a.yscale == Scale::kLog;
  if (log_y) {
    for (std::size_t i = 0; i < a.lines.size(); ++i) {
      CheckLogValues(name, a.line_names[i], "y", a.lines[i].y);
    }
    for (std::size_t i = 0; i < a.markers.size(); ++i) {
      CheckLogValues(name, a.marker_names[i], "y", a.markers[i].y);
    }
    for (std::size_t i = 0; i < a.bands.size(); ++i) {
      CheckLogValues(name, a.band_names[i], "lo", a.bands[i].lo);
    }
    if (!a.bars.empty()) {
      throw std::invalid_argument(name +
                                  ": bars on a log y-axis are not supported; expected a "
                                  "linear y-axis");
    }
    if (a.fixed_y && !(a.ylo > 0)) {
      throw std::invalid_argument(name + ": the log y-axis range [" + NumberText(a.ylo) + ", " +
                                  NumberText(a.yhi) + "] is invalid; expected 0 < lo < hi");
    }
  }
  Extent ex, ey;
  for (const auto& s : a.lines) {
    for (double v : s.x) ex.Add(v);
    for (double v : s.y) ey.Add(v);
  }
  for (const auto& s : a.markers) {
    for (double v : s.x) ex.Add(v);
    for (double v : s.y) ey.Add(v);
  }
  for (const auto& c : a.circles) {
    ex.Add(c.cx - c.r);
    ex.Add(c.cx + c.r);
    ey.Add(c.cy - c.r);
    ey.Add(c.cy + c.r);
  }
  for (const auto& b : a.bands) {
    for (double v : b.x) ex.Add(v);
    for (double v : b.lo) ey.Add(v);
    for (double v : b.hi) ey.Add(v);
  }
  for (const auto& h : a.hlines) {
    if (!log_y || h.y > 0) ey.Add(h.y);
  }
  bool bars = !a.bars.empty();
  double bar_top = 0;
  if (bars) {
    const auto& g = a.bars.front();
    for (const auto& s : g.series) {
      for (std::size_t i = 0; i < s.values.size(); ++i) {
        const double e = s.errors.empty() ? 0.0 : s.errors[i];
        ey.Add(s.values[i] + e);
        ey.Add(s.values[i] - e);
        bar_top = std::max(bar_top, s.values[i] + e);
      }
    }
    ey.Add(0.0);
  }
  if (a.fixed_x) {
    *xlo = a.xlo;
    *xhi = a.xhi;
  } else if (bars) {
    *xlo = -0.5;
    *xhi = static_cast<double>(a.bars.front().categories.size()) - 0.5;
  } else if (ex.Empty()) {
    *xlo = 0;
    *xhi = 1;
  } else {
    *xlo = ex.lo;
    *xhi = ex.hi;
    PadRange(xlo, xhi, a.padding);
  }
  if (a.fixed_y) {
    *ylo = a.ylo;
    *yhi = a.yhi;
  } else if (ey.Empty()) {
    *ylo = log_y ? 1.0 : 0.0;
    *yhi = log_y ? 10.0 : 1.0;
  } else if (log_y) {
    double l = std::log10(ey.lo), h = std::log10(ey.hi);
    PadRange(&l, &h, a.padding);
    *ylo = std::pow(10.0, l);
    *yhi = std::pow(10.0, h);
  } else if (bars && ey.lo >= 0) {
    // Bars stand on the axis; leave room above for the value labels.
    *ylo = 0;
    *yhi = ey.hi > 0 ? ey.hi * 1.15 : 1.0;
    (void)bar_top;
  } else {
    *ylo = ey.lo;
    *yhi = ey.hi;
    PadRange(ylo, yhi, a.padding);
  }
}

struct AxisTicks {
  std::vector<double> major;
  std::vector<TickLabel> labels;
  std::vector<double> minor;
};

AxisTicks LinearTicks(double lo, double hi, int target) {
  AxisTicks t;
  t.major = NiceTicks(lo, hi, target);
  const double step = t.major.size() > 1 ? t.major[1] - t.major[0] : (hi - lo);
  for (double v : t.major) t.labels.push_back({FormatTick(v, step), ""});
  return t;
}

AxisTicks LogAxisTicks(double lo, double hi) {
  AxisTicks t;
  t.major = LogTicks(lo, hi);
  bool decades = std::all_of(t.major.begin(), t.major.end(), IsPowerOfTen);
  for (double v : t.major) {
    if (IsPowerOfTen(v) && (decades || v >= 1e4 || v < 1e-2)) {
      t.labels.push_back({"10", std::to_string(static_cast<int>(std::lround(std::log10(v))))});
    } else {
      char buffer[32];
      std::snprintf(buffer, sizeof(buffer), "%g", v);
      t.labels.push_back({buffer, ""});
    }
  }
  // Minor ticks 2..9 x 10^k when the major ticks are consecutive decades.
  if (decades && t.major.size() >= 2 && t.major[1] / t.major[0] < 10.5) {
    const int e0 = static_cast<int>(std::floor(std::log10(lo)));
    const int e1 = static_cast<int>(std::ceil(std::log10(hi)));
    for (int e = e0; e <= e1; ++e) {
      for (int m = 2; m <= 9; ++m) {
        const double v = m * std::pow(10.0, e);
        if (v >= lo && v <= hi) t.minor.push_back(v);
      }
    }
  }
  return t;
}

// Sample points (page coordinates) that the legend should avoid covering.
std::vector<std::pair<double, double>> DataPoints(const Axes::Impl& a, const Frame& f) {
  std::vector<std::pair<double, double>> pts;
  auto add_polyline = [&](const std::vector<double>& x, const std::vector<double>& y) {
    for (std::size_t i = 0; i < x.size(); ++i) {
      pts.emplace_back(f.X(x[i]), f.Y(y[i]));
      if (i + 1 < x.size()) {
        for (int k = 1; k < 8; ++k) {
          const double s = k / 8.0;
          pts.emplace_back(f.X(x[i] + s * (x[i + 1] - x[i])), f.Y(y[i] + s * (y[i + 1] - y[i])));
        }
      }
    }
  };
  for (const auto& s : a.lines) add_polyline(s.x, s.y);
  for (const auto& s : a.markers) {
    for (int rep = 0; rep < 4; ++rep) add_polyline(s.x, s.y);  // markers weigh more
  }
  for (const auto& b : a.bands) {
    add_polyline(b.x, b.lo);
    add_polyline(b.x, b.hi);
  }
  for (const auto& h : a.hlines) {
    for (int k = 0; k <= 40; ++k) pts.emplace_back(f.box.x + f.box.w * k / 40.0, f.Y(h.y));
  }
  for (const auto& c : a.circles) {
    for (int k = 0; k < 24; ++k) {
      const double t = 2 * M_PI * k / 24;
      for (double rr : {0.0, 0.5, 1.0}) {
        pts.emplace_back(f.X(c.cx + rr * c.r * std::cos(t)), f.Y(c.cy + rr * c.r * std::sin(t)));
      }
    }
  }
  for (const auto& g : a.bars) {
    const std::size_t n = g.series.size();
    for (std::size_t s = 0; s < n; ++s) {
      for (std::size_t i = 0; i < g.categories.size(); ++i) {
        const double w = g.options.group_width / n;
        const double x = i - g.options.group_width / 2 + (s + 0.5) * w;
        const double v =
            g.series[s].values[i] + (g.series[s].errors.empty() ? 0 : g.series[s].errors[i]);
        for (int k = 0; k <= 10; ++k) {
          pts.emplace_back(f.X(x), f.Y(v * k / 10.0));
        }
        pts.emplace_back(f.X(x), f.Y(v) - 12);  // the value label
      }
    }
  }
  return pts;
}

constexpr double kLegendSample = 20.0;  // length of a legend's line sample, points
constexpr double kLegendPad = 5.0;
constexpr double kLegendGap = 8.0;  // between the axes and an outside legend

// Width and height of the legend box of `a` (0 x 0 without entries).
std::pair<double, double> LegendSize(cairo_t* cr, const Axes::Impl& a, double fs) {
  if (a.legend_entries.empty()) return {0.0, 0.0};
  const double size = fs * 0.9;
  double label_w = 0;
  for (const auto& e : a.legend_entries) label_w = std::max(label_w, TextWidth(cr, e.label, size));
  return {kLegendPad + kLegendSample + 5 + label_w + kLegendPad,
          kLegendPad * 0.8 * 2 + size * 1.45 * a.legend_entries.size()};
}

void DrawLegend(cairo_t* cr, const Axes::Impl& a, const Frame& f, double fs) {
  if (a.legend == LegendPosition::kNone || a.legend_entries.empty()) return;
  const double size = fs * 0.9;
  const double row = size * 1.45;
  const double sample = kLegendSample;
  const double pad = kLegendPad;
  const auto [w, h] = LegendSize(cr, a, fs);
  const double inset = 5.0;
  const Rect& b = f.box;
  const std::array<std::pair<LegendPosition, Rect>, 4> candidates = {{
      {LegendPosition::kUpperRight, {b.x + b.w - inset - w, b.y + inset, w, h}},
      {LegendPosition::kUpperLeft, {b.x + inset, b.y + inset, w, h}},
      {LegendPosition::kLowerRight, {b.x + b.w - inset - w, b.y + b.h - inset - h, w, h}},
      {LegendPosition::kLowerLeft, {b.x + inset, b.y + b.h - inset - h, w, h}},
  }};
  Rect box = candidates[0].second;
  if (a.legend == LegendPosition::kOutsideRight) {
    box = {b.x + b.w + kLegendGap, b.y, w, h};
  } else if (a.legend == LegendPosition::kBest) {
    const auto pts = DataPoints(a, f);
    std::size_t best = std::numeric_limits<std::size_t>::max();
    for (const auto& c : candidates) {
      Rect grown{c.second.x - 3, c.second.y - 3, c.second.w + 6, c.second.h + 6};
      const std::size_t n =
          static_cast<std::size_t>(std::count_if(pts.begin(), pts.end(), [&](const auto& p) {
            return grown.Contains(p.first, p.second);
          }));
      if (n < best) {
        best = n;
        box = c.second;
      }
    }
  } else {
    for (const auto& c : candidates) {
      if (c.first == a.legend) box = c.second;
    }
  }
  cairo_save(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
  cairo_rectangle(cr, box.x, box.y, box.w, box.h);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.88);
  cairo_fill_preserve(cr);
  cairo_set_source_rgba(cr, 0.6, 0.6, 0.6, 1);
  cairo_set_line_width(cr, 0.6);
  cairo_stroke(cr);
  for (std::size_t i = 0; i < a.legend_entries.size(); ++i) {
    const auto& e = a.legend_entries[i];
    const double cy = box.y + pad * 0.8 + row * (i + 0.5);
    const double x0 = box.x + pad;
    switch (e.kind) {
      case internal::LegendKind::kLine:
        SetLineStyle(cr, e.line);
        cairo_move_to(cr, x0, cy);
        cairo_line_to(cr, x0 + sample, cy);
        cairo_stroke(cr);
        break;
      case internal::LegendKind::kMarker:
        DrawMarker(cr, x0 + sample / 2, cy, e.marker);
        break;
      case internal::LegendKind::kPatch:
        cairo_set_dash(cr, nullptr, 0, 0);
        cairo_rectangle(cr, x0, cy - row * 0.3, sample, row * 0.6);
        SetColor(cr, e.fill);
        cairo_fill(cr);
        break;
      case internal::LegendKind::kCircle:
        cairo_arc(cr, x0 + sample / 2, cy, row * 0.33, 0, 2 * M_PI);
        SetColor(cr, e.fill);
        if (e.line.color.a > 0) {
          cairo_fill_preserve(cr);
          LineStyle edge = e.line;
          edge.width = std::min(edge.width, 1.2);
          SetLineStyle(cr, edge);
          cairo_set_dash(cr, nullptr, 0, 0);
          cairo_stroke(cr);
        } else {
          cairo_fill(cr);
        }
        break;
    }
    DrawText(cr, x0 + sample + 5, cy, e.label, size, TextAnchor::kLeft, VAlign::kCenter,
             colors::kBlack);
  }
  cairo_restore(cr);
}

void DrawSeries(cairo_t* cr, const Axes::Impl& a, const Frame& f, double fs) {
  cairo_save(cr);
  cairo_rectangle(cr, f.box.x, f.box.y, f.box.w, f.box.h);
  cairo_clip(cr);
  for (const auto& b : a.bands) {
    cairo_new_path(cr);
    for (std::size_t i = 0; i < b.x.size(); ++i) cairo_line_to(cr, f.X(b.x[i]), f.Y(b.hi[i]));
    for (std::size_t i = b.x.size(); i-- > 0;) cairo_line_to(cr, f.X(b.x[i]), f.Y(b.lo[i]));
    cairo_close_path(cr);
    SetColor(cr, b.fill);
    cairo_fill(cr);
  }
  for (const auto& c : a.circles) {
    cairo_new_path(cr);
    // An ellipse in page space when the aspect is not equal.
    cairo_save(cr);
    cairo_translate(cr, f.X(c.cx), f.Y(c.cy));
    cairo_scale(cr, f.X(c.cx + c.r) - f.X(c.cx), f.Y(c.cy - c.r) - f.Y(c.cy));
    cairo_arc(cr, 0, 0, 1, 0, 2 * M_PI);
    cairo_restore(cr);
    SetColor(cr, c.fill);
    if (c.edge.color.a > 0) {
      cairo_fill_preserve(cr);
      SetLineStyle(cr, c.edge);
      cairo_stroke(cr);
    } else {
      cairo_fill(cr);
    }
  }
  for (const auto& h : a.hlines) {
    SetLineStyle(cr, h.style);
    cairo_move_to(cr, f.box.x, f.Y(h.y));
    cairo_line_to(cr, f.box.x + f.box.w, f.Y(h.y));
    cairo_stroke(cr);
  }
  for (const auto& g : a.bars) {
    const std::size_t n = g.series.size();
    const double w = g.options.group_width / n;
    for (std::size_t s = 0; s < n; ++s) {
      const BarSeries& bs = g.series[s];
      for (std::size_t i = 0; i < g.categories.size(); ++i) {
        const double x0 = i - g.options.group_width / 2 + s * w;
        const double v = bs.values[i];
        const double px0 = f.X(x0 + 0.04 * w), px1 = f.X(x0 + 0.96 * w);
        const double py0 = f.Y(std::max(0.0, f.ylo)), py1 = f.Y(v);
        cairo_new_path(cr);
        cairo_rectangle(cr, px0, std::min(py0, py1), px1 - px0, std::abs(py1 - py0));
        SetColor(cr, bs.color);
        cairo_fill(cr);
        double top = v;
        if (!bs.errors.empty() && bs.errors[i] > 0) {
          const double e = bs.errors[i];
          const double cx = (px0 + px1) / 2, cap = (px1 - px0) * 0.22;
          cairo_set_dash(cr, nullptr, 0, 0);
          cairo_set_line_width(cr, 0.9);
          cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
          cairo_move_to(cr, cx, f.Y(v - e));
          cairo_line_to(cr, cx, f.Y(v + e));
          cairo_move_to(cr, cx - cap, f.Y(v + e));
          cairo_line_to(cr, cx + cap, f.Y(v + e));
          cairo_move_to(cr, cx - cap, f.Y(v - e));
          cairo_line_to(cr, cx + cap, f.Y(v - e));
          cairo_stroke(cr);
          top = v + e;
        }
        if (g.options.value_labels) {
          char buffer[32];
          std::snprintf(buffer, sizeof(buffer), "%.*f", g.options.value_decimals, v);
          DrawText(cr, (px0 + px1) / 2, f.Y(std::max(top, v)) - 2.5, buffer, fs * 0.75,
                   TextAnchor::kCenter, VAlign::kBottom, colors::kBlack);
        }
      }
    }
  }
  for (const auto& s : a.lines) {
    cairo_new_path(cr);
    for (std::size_t i = 0; i < s.x.size(); ++i) cairo_line_to(cr, f.X(s.x[i]), f.Y(s.y[i]));
    SetLineStyle(cr, s.style);
    cairo_stroke(cr);
  }
  for (const auto& s : a.markers) {
    for (std::size_t i = 0; i < s.x.size(); ++i) DrawMarker(cr, f.X(s.x[i]), f.Y(s.y[i]), s.style);
  }
  cairo_restore(cr);
  for (const auto& t : a.texts) {
    double x, y;
    if (t.coords == Coords::kData) {
      x = f.X(t.x);
      y = f.Y(t.y);
    } else {
      x = f.box.x + t.x * f.box.w;
      y = f.box.y + (1 - t.y) * f.box.h;
    }
    DrawText(cr, x, y, t.text, t.size, t.anchor, VAlign::kCenter, t.color);
  }
}

// Space between a panel's cell and its axes box, in points.
struct Margins {
  double left = 0, right = 0, top = 0, bottom = 0;
};

// Without `draw`: the margins one Axes needs, in *margins. With `draw`: draws it in `cell` with
// the given *margins (the grid's shared ones, at least as large). Tick counts follow `nominal`,
// the cell size before sharing, so both passes choose the same ticks.
void DrawAxes(cairo_t* cr, const Axes::Impl& a, const std::string& name, const Rect& nominal,
              const Rect& cell, double fs, Margins* margins, bool draw) {
  double xlo, xhi, ylo, yhi;
  ComputeRanges(name, a, &xlo, &xhi, &ylo, &yhi);
  const bool log_y = a.yscale == Scale::kLog;
  const bool bars = !a.bars.empty();
  AxisTicks xt;
  if (bars) {
    const auto& cats = a.bars.front().categories;
    for (std::size_t i = 0; i < cats.size(); ++i) {
      xt.major.push_back(static_cast<double>(i));
      xt.labels.push_back({cats[i], ""});
    }
  } else {
    xt = LinearTicks(xlo, xhi, std::clamp(static_cast<int>(nominal.w / (4.5 * fs)), 3, 6));
  }
  const int y_target = std::clamp(static_cast<int>(nominal.h / (3.2 * fs)), 3, 6);
  AxisTicks yt = log_y ? LogAxisTicks(ylo, yhi) : LinearTicks(ylo, yhi, y_target);
  const double label_fs = fs * 1.05;
  const double title_fs = fs * 1.15;
  const double tick_len = 3.5;
  double ytick_w = 0;
  for (const auto& l : yt.labels) ytick_w = std::max(ytick_w, TickLabelWidth(cr, l, fs));
  const double left = tick_len + 3 + ytick_w + (a.ylabel.empty() ? 2 : label_fs + 6);
  const double bottom =
      tick_len + (a.xtick_labels ? fs + 4 : 1) + (a.xlabel.empty() ? 2 : label_fs + 5);
  const double top = a.title.empty() ? fs * 0.6 : title_fs + 7;
  double right = 4;
  if (a.xtick_labels && !xt.labels.empty()) {
    right = std::max(right, TickLabelWidth(cr, xt.labels.back(), fs) / 2 + 2);
  }
  if (a.legend == LegendPosition::kOutsideRight && !a.legend_entries.empty()) {
    right = std::max(right, LegendSize(cr, a, fs).first + kLegendGap + 2);
  }
  if (!draw) {
    *margins = {left, right, top, bottom};
    return;
  }
  const Margins& m = *margins;
  Frame f;
  f.box = {cell.x + m.left, cell.y + m.top, cell.w - m.left - m.right, cell.h - m.top - m.bottom};
  if (f.box.w < 10 || f.box.h < 10) {
    throw std::invalid_argument(name + ": a panel of " + NumberText(cell.w) + " x " +
                                NumberText(cell.h) +
                                " points leaves no room for the plot; expected a larger figure or "
                                "a smaller font");
  }
  f.xlo = xlo;
  f.xhi = xhi;
  f.ylo = ylo;
  f.yhi = yhi;
  f.log_y = log_y;
  if (a.equal_aspect && !log_y) {
    const double sx = f.box.w / (xhi - xlo), sy = f.box.h / (yhi - ylo);
    const double s = std::min(sx, sy);
    const double w = s * (xhi - xlo), h = s * (yhi - ylo);
    // An outside legend stays next to the axes: the box keeps its left edge then.
    if (a.legend != LegendPosition::kOutsideRight) f.box.x += (f.box.w - w) / 2;
    f.box.y += (f.box.h - h) / 2;
    f.box.w = w;
    f.box.h = h;
  }
  const Rect& b = f.box;
  // Grid, series, frame, ticks, labels, legend.
  if (a.grid) {
    cairo_save(cr);
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_set_line_width(cr, 0.5);
    for (double v : yt.major) {
      cairo_move_to(cr, b.x, f.Y(v));
      cairo_line_to(cr, b.x + b.w, f.Y(v));
    }
    if (!bars) {
      for (double v : xt.major) {
        cairo_move_to(cr, f.X(v), b.y);
        cairo_line_to(cr, f.X(v), b.y + b.h);
      }
    }
    cairo_stroke(cr);
    cairo_restore(cr);
  }
  DrawSeries(cr, a, f, fs);
  cairo_save(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 0.8);
  cairo_rectangle(cr, b.x, b.y, b.w, b.h);
  cairo_stroke(cr);
  for (std::size_t i = 0; i < xt.major.size(); ++i) {
    const double x = f.X(xt.major[i]);
    cairo_move_to(cr, x, b.y + b.h);
    cairo_line_to(cr, x, b.y + b.h + tick_len);
  }
  for (double v : yt.major) {
    cairo_move_to(cr, b.x, f.Y(v));
    cairo_line_to(cr, b.x - tick_len, f.Y(v));
  }
  for (double v : yt.minor) {
    cairo_move_to(cr, b.x, f.Y(v));
    cairo_line_to(cr, b.x - tick_len * 0.55, f.Y(v));
  }
  cairo_stroke(cr);
  if (a.xtick_labels) {
    for (std::size_t i = 0; i < xt.major.size(); ++i) {
      DrawTickLabel(cr, f.X(xt.major[i]), b.y + b.h + tick_len + 2, xt.labels[i], fs,
                    TextAnchor::kCenter, VAlign::kTop);
    }
  }
  for (std::size_t i = 0; i < yt.major.size(); ++i) {
    DrawTickLabel(cr, b.x - tick_len - 2.5, f.Y(yt.major[i]), yt.labels[i], fs, TextAnchor::kRight,
                  VAlign::kCenter);
  }
  if (!a.xlabel.empty()) {
    DrawText(cr, b.x + b.w / 2, cell.y + cell.h - 1, a.xlabel, label_fs, TextAnchor::kCenter,
             VAlign::kBottom, colors::kBlack);
  }
  if (!a.ylabel.empty()) {
    DrawText(cr, cell.x + 1 + 0.78 * label_fs, b.y + b.h / 2, a.ylabel, label_fs,
             TextAnchor::kCenter, VAlign::kBaseline, colors::kBlack, false, -M_PI / 2);
  }
  if (!a.title.empty()) {
    DrawText(cr, b.x + b.w / 2, b.y - 5, a.title, title_fs, TextAnchor::kCenter, VAlign::kBottom,
             colors::kBlack, true);
  }
  cairo_restore(cr);
  DrawLegend(cr, a, f, fs);
}

std::string Lowercase(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

cairo_status_t WriteToFile(void* closure, const unsigned char* data, unsigned int length) {
  std::FILE* file = static_cast<std::FILE*>(closure);
  return std::fwrite(data, 1, length, file) == length ? CAIRO_STATUS_SUCCESS
                                                      : CAIRO_STATUS_WRITE_ERROR;
}

// Owns the temporary file and the cairo objects of one Save; removes the file unless committed.
struct SaveState {
  std::string tmp;
  std::FILE* file = nullptr;
  cairo_surface_t* surface = nullptr;
  cairo_t* cr = nullptr;
  bool committed = false;
  ~SaveState() {
    if (cr) cairo_destroy(cr);
    if (surface) cairo_surface_destroy(surface);
    if (file) std::fclose(file);
    if (!committed && !tmp.empty()) std::remove(tmp.c_str());
  }
};

}  // namespace

// ---------------------------------------------------------------------------------------------
// Figure
// ---------------------------------------------------------------------------------------------
Figure::Figure(int rows, int cols, const FigureOptions& options)
    : rows_(rows), cols_(cols), options_(options) {
  if (rows < 1 || rows > 16 || cols < 1 || cols > 16) {
    throw std::invalid_argument("Figure: grid is " + std::to_string(rows) + " x " +
                                std::to_string(cols) + "; expected 1..16 rows and columns");
  }
  options_.Validate();
  for (int i = 0; i < rows * cols; ++i) axes_.push_back(std::make_unique<Axes>());
}

Figure::~Figure() = default;

Axes& Figure::At(int row, int col) {
  if (row < 0 || row >= rows_ || col < 0 || col >= cols_) {
    throw std::out_of_range("Figure::At: (" + std::to_string(row) + ", " + std::to_string(col) +
                            ") is outside the " + std::to_string(rows_) + " x " +
                            std::to_string(cols_) + " grid");
  }
  return *axes_[row * cols_ + col];
}

void Figure::SetTitle(const std::string& title) { title_ = title; }

void Figure::Save(const std::string& path) const {
  const std::size_t dot = path.find_last_of('.');
  const std::size_t slash = path.find_last_of('/');
  const std::string ext = (dot == std::string::npos || (slash != std::string::npos && dot < slash))
                              ? ""
                              : Lowercase(path.substr(dot));
  enum class Format { kPng, kSvg, kPdf };
  Format format;
  if (ext == ".png") {
    format = Format::kPng;
  } else if (ext == ".svg") {
    format = Format::kSvg;
  } else if (ext == ".pdf") {
    format = Format::kPdf;
  } else {
    throw std::invalid_argument("Figure::Save: '" + path + "' has extension '" + ext +
                                "'; expected .png, .svg or .pdf");
  }

  SaveState state;
  std::string pattern = path + ".tmp-XXXXXX";
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  const int fd = mkstemp(buffer.data());
  if (fd < 0) {
    throw std::runtime_error("Figure::Save: cannot write '" + path +
                             "': cannot create a temporary file there: " + std::strerror(errno));
  }
  state.tmp = buffer.data();
  // mkstemp makes the file private (0600); a figure is an ordinary file.
  const mode_t mask = umask(0);
  umask(mask);
  fchmod(fd, 0666 & ~mask);
  state.file = fdopen(fd, "wb");
  if (!state.file) {
    ::close(fd);
    throw std::runtime_error("Figure::Save: cannot write '" + path + "': " + std::strerror(errno));
  }

  const double W = options_.width, H = options_.height;
  switch (format) {
    case Format::kPng:
      state.surface = cairo_image_surface_create(
          CAIRO_FORMAT_ARGB32, static_cast<int>(std::lround(W * options_.png_scale)),
          static_cast<int>(std::lround(H * options_.png_scale)));
      break;
    case Format::kSvg:
      state.surface = cairo_svg_surface_create_for_stream(WriteToFile, state.file, W, H);
      break;
    case Format::kPdf:
      state.surface = cairo_pdf_surface_create_for_stream(WriteToFile, state.file, W, H);
      break;
  }
  auto check = [&](cairo_status_t status, const char* what) {
    if (status != CAIRO_STATUS_SUCCESS) {
      throw std::runtime_error("Figure::Save: cannot write '" + path + "': " + what + ": " +
                               cairo_status_to_string(status));
    }
  };
  check(cairo_surface_status(state.surface), "creating the cairo surface");
  state.cr = cairo_create(state.surface);
  check(cairo_status(state.cr), "creating the cairo context");
  cairo_t* cr = state.cr;
  if (format == Format::kPng) cairo_scale(cr, options_.png_scale, options_.png_scale);

  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_rectangle(cr, 0, 0, W, H);
  cairo_fill(cr);
  const double fs = options_.font_size;
  const double m = options_.margin;
  double title_h = 0;
  if (!title_.empty()) {
    title_h = fs * 1.3 + 6;
    DrawText(cr, W / 2, m + fs * 1.3 * 0.72 + 1, title_, fs * 1.3, TextAnchor::kCenter,
             VAlign::kBaseline, colors::kBlack, true);
  }
  const double cw = (W - 2 * m) / cols_, ch = (H - 2 * m - title_h) / rows_;
  // Two passes. The first measures each panel's margins; a column shares its widest left and
  // right margins and a row its tallest top and bottom ones, and the cells are sized so that
  // every axes box has the same size: stacked panels line up and are equally tall.
  std::vector<Margins> need(static_cast<std::size_t>(rows_ * cols_));
  for (int r = 0; r < rows_; ++r) {
    for (int c = 0; c < cols_; ++c) {
      const Rect nominal{m + c * cw, m + title_h + r * ch, cw, ch};
      const Axes::Impl& a = *axes_[r * cols_ + c]->impl_;
      DrawAxes(cr, a, AxesName(r, c, a), nominal, nominal, fs, &need[r * cols_ + c], false);
    }
  }
  std::vector<double> left(cols_, 0.0), right(cols_, 0.0), top(rows_, 0.0), bottom(rows_, 0.0);
  double margin_w = 0, margin_h = 0;
  for (int c = 0; c < cols_; ++c) {
    for (int r = 0; r < rows_; ++r) {
      left[c] = std::max(left[c], need[r * cols_ + c].left);
      right[c] = std::max(right[c], need[r * cols_ + c].right);
    }
    margin_w += left[c] + right[c];
  }
  for (int r = 0; r < rows_; ++r) {
    for (int c = 0; c < cols_; ++c) {
      top[r] = std::max(top[r], need[r * cols_ + c].top);
      bottom[r] = std::max(bottom[r], need[r * cols_ + c].bottom);
    }
    margin_h += top[r] + bottom[r];
  }
  const double plot_w = (W - 2 * m - margin_w) / cols_;
  const double plot_h = (H - 2 * m - title_h - margin_h) / rows_;
  double y = m + title_h;
  for (int r = 0; r < rows_; ++r) {
    double x = m;
    const double cell_h = top[r] + plot_h + bottom[r];
    for (int c = 0; c < cols_; ++c) {
      const double cell_w = left[c] + plot_w + right[c];
      const Rect nominal{m + c * cw, m + title_h + r * ch, cw, ch};
      const Rect cell{x, y, cell_w, cell_h};
      Margins shared{left[c], right[c], top[r], bottom[r]};
      const Axes::Impl& a = *axes_[r * cols_ + c]->impl_;
      DrawAxes(cr, a, AxesName(r, c, a), nominal, cell, fs, &shared, true);
      x += cell_w;
    }
    y += cell_h;
  }
  check(cairo_status(cr), "drawing");
  cairo_destroy(state.cr);
  state.cr = nullptr;
  if (format == Format::kPng) {
    cairo_surface_flush(state.surface);
    check(cairo_surface_write_to_png_stream(state.surface, WriteToFile, state.file),
          "encoding the PNG");
  } else {
    cairo_surface_finish(state.surface);
    check(cairo_surface_status(state.surface), "finishing the document");
  }
  cairo_surface_destroy(state.surface);
  state.surface = nullptr;
  const bool write_failed = std::fflush(state.file) != 0 || std::ferror(state.file);
  const int close_result = std::fclose(state.file);
  state.file = nullptr;
  if (write_failed || close_result != 0) {
    throw std::runtime_error("Figure::Save: cannot write '" + path + "': " + std::strerror(errno));
  }
  if (std::rename(state.tmp.c_str(), path.c_str()) != 0) {
    throw std::runtime_error("Figure::Save: cannot write '" + path + "': renaming '" + state.tmp +
                             "' failed: " + std::strerror(errno));
  }
  state.committed = true;
}

}  // namespace ltldmp::figures
