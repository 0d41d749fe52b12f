#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "render/figures/axes_impl.h"
#include "render/figures/checks.h"
#include "render/figures/plot.h"

namespace ltldmp::figures {

using internal::CheckFinite;
using internal::CheckRange;
using internal::CheckStyle;
using internal::CheckXY;
using internal::NumberText;
using internal::SeriesName;

void BarChartOptions::Validate() const {
  if (!(group_width > 0.0 && group_width <= 1.0)) {
    throw base::InputError("BarChartOptions.group_width is " + NumberText(group_width) +
                           "; expected (0, 1]");
  }
  if (value_decimals < 0 || value_decimals > 6) {
    throw base::InputError("BarChartOptions.value_decimals is " + std::to_string(value_decimals) +
                           "; expected 0..6");
  }
}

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
    throw base::InputError("Axes::SetPadding: fraction is " + NumberText(fraction) +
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
    throw base::InputError("Axes::AddLinePoints: " + SeriesName(label, impl_->series_count) +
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
    throw base::InputError("Axes::AddMarkers: " + name + ": marker size is " +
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
    throw base::InputError("Axes::AddCircle: " + name + ": centre (" + NumberText(cx) + ", " +
                           NumberText(cy) + ") is not finite; expected finite numbers");
  }
  if (!std::isfinite(radius) || !(radius > 0.0)) {
    throw base::InputError("Axes::AddCircle: " + name + ": radius is " + NumberText(radius) +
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
    throw base::InputError("Axes::AddBand: " + name + ": x has " + std::to_string(x.size()) +
                           " values but hi has " + std::to_string(hi.size()) +
                           "; expected equal lengths");
  }
  CheckFinite("Axes::AddBand", name, "hi", hi);
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (lo[i] > hi[i]) {
      throw base::InputError("Axes::AddBand: " + name + ": lo[" + std::to_string(i) +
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
    throw base::InputError("Axes::AddHLine: " + name + ": y is " + NumberText(y) +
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
    throw base::InputError("Axes::AddBars: no categories; expected at least 1");
  }
  if (series.empty()) {
    throw base::InputError("Axes::AddBars: no bar series; expected at least 1");
  }
  if (!impl_->bars.empty()) {
    throw base::InputError(
        "Axes::AddBars: these axes already hold a bar chart; expected one "
        "AddBars call per axes");
  }
  for (std::size_t s = 0; s < series.size(); ++s) {
    const std::string name = SeriesName(series[s].label, impl_->series_count + static_cast<int>(s));
    if (series[s].values.size() != categories.size()) {
      throw base::InputError("Axes::AddBars: " + name + " has " +
                             std::to_string(series[s].values.size()) + " values; expected " +
                             std::to_string(categories.size()) + " (one per category)");
    }
    if (!series[s].errors.empty() && series[s].errors.size() != categories.size()) {
      throw base::InputError("Axes::AddBars: " + name + " has " +
                             std::to_string(series[s].errors.size()) + " errors; expected " +
                             std::to_string(categories.size()) + " (one per category) or 0");
    }
    CheckFinite("Axes::AddBars", name, "values", series[s].values);
    CheckFinite("Axes::AddBars", name, "errors", series[s].errors);
    for (std::size_t i = 0; i < series[s].errors.size(); ++i) {
      if (series[s].errors[i] < 0) {
        throw base::InputError("Axes::AddBars: " + name + ": errors[" + std::to_string(i) +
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
    throw base::InputError("Axes::AddText: position of '" + text + "' is (" + NumberText(x) + ", " +
                           NumberText(y) + "); expected finite numbers");
  }
  if (!std::isfinite(size) || !(size > 0)) {
    throw base::InputError("Axes::AddText: size of '" + text + "' is " + NumberText(size) +
                           "; expected a finite value > 0");
  }
  impl_->texts.push_back({x, y, text, coords, anchor, size, color});
}

}  // namespace ltldmp::figures
