#include "render/figures/axes_drawing.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "base/input_error.h"
#include "render/figures/checks.h"
#include "render/figures/legend.h"
#include "render/figures/ranges.h"
#include "render/figures/series_drawing.h"
#include "render/figures/ticks.h"

namespace ltldmp::figures::internal {

namespace {

constexpr double kTickLength = 3.5;  // points

double LabelFontSize(double fs) { return fs * 1.05; }
double TitleFontSize(double fs) { return fs * 1.15; }

// The x ticks: one per category of a bar chart, else about one per 4.5 font sizes (3 to 6).
AxisTicks XTicks(const Axes::Impl& a, double xlo, double xhi, const Rect& nominal, double fs) {
  AxisTicks xt;
  if (!a.bars.empty()) {
    const auto& cats = a.bars.front().categories;
    for (std::size_t i = 0; i < cats.size(); ++i) {
      xt.major.push_back(static_cast<double>(i));
      xt.labels.push_back({cats[i], ""});
    }
  } else {
    xt = LinearTicks(xlo, xhi, std::clamp(static_cast<int>(nominal.w / (4.5 * fs)), 3, 6));
  }
  return xt;
}

// Room around the plot box for the tick labels, axis labels, title and an outside legend.
Margins AxesMargins(cairo_t* cr, const Axes::Impl& a, const AxisTicks& xt, const AxisTicks& yt,
                    double fs) {
  const double label_fs = LabelFontSize(fs);
  const double title_fs = TitleFontSize(fs);
  double ytick_w = 0;
  for (const auto& l : yt.labels) ytick_w = std::max(ytick_w, TickLabelWidth(cr, l, fs));
  const double left = kTickLength + 3 + ytick_w + (a.ylabel.empty() ? 2 : label_fs + 6);
  const double bottom =
      kTickLength + (a.xtick_labels ? fs + 4 : 1) + (a.xlabel.empty() ? 2 : label_fs + 5);
  const double top = a.title.empty() ? fs * 0.6 : title_fs + 7;
  double right = 4;
  if (a.xtick_labels && !xt.labels.empty()) {
    right = std::max(right, TickLabelWidth(cr, xt.labels.back(), fs) / 2 + 2);
  }
  if (a.legend == LegendPosition::kOutsideRight && !a.legend_entries.empty()) {
    right = std::max(right, LegendSize(cr, a, fs).first + kLegendGap + 2);
  }
  return {left, right, top, bottom};
}

// The plot box inside the cell's margins and the data ranges it maps; with equal_aspect,
// shrunk so that one unit is as long on both axes.
Frame PlotFrame(const Axes::Impl& a, const std::string& name, const Rect& cell, const Margins& m,
                double xlo, double xhi, double ylo, double yhi) {
  const bool log_y = a.yscale == Scale::kLog;
  Frame f;
  f.box = {cell.x + m.left, cell.y + m.top, cell.w - m.left - m.right, cell.h - m.top - m.bottom};
  if (f.box.w < 10 || f.box.h < 10) {
    throw base::InputError(name + ": a panel of " + NumberText(cell.w) + " x " +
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
  return f;
}

// Light lines at the major ticks (vertical ones only without bars).
void DrawGrid(cairo_t* cr, const Frame& f, const AxisTicks& xt, const AxisTicks& yt, bool bars) {
  const Rect& b = f.box;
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

// The box and its tick marks (minor y ticks shorter).
void DrawBoxAndTicks(cairo_t* cr, const Frame& f, const AxisTicks& xt, const AxisTicks& yt) {
  const Rect& b = f.box;
  cairo_set_dash(cr, nullptr, 0, 0);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 0.8);
  cairo_rectangle(cr, b.x, b.y, b.w, b.h);
  cairo_stroke(cr);
  for (std::size_t i = 0; i < xt.major.size(); ++i) {
    const double x = f.X(xt.major[i]);
    cairo_move_to(cr, x, b.y + b.h);
    cairo_line_to(cr, x, b.y + b.h + kTickLength);
  }
  for (double v : yt.major) {
    cairo_move_to(cr, b.x, f.Y(v));
    cairo_line_to(cr, b.x - kTickLength, f.Y(v));
  }
  for (double v : yt.minor) {
    cairo_move_to(cr, b.x, f.Y(v));
    cairo_line_to(cr, b.x - kTickLength * 0.55, f.Y(v));
  }
  cairo_stroke(cr);
}

// Tick labels, axis labels and the title.
void DrawAxisText(cairo_t* cr, const Axes::Impl& a, const Frame& f, const Rect& cell,
                  const AxisTicks& xt, const AxisTicks& yt, double fs) {
  const Rect& b = f.box;
  const double label_fs = LabelFontSize(fs);
  if (a.xtick_labels) {
    for (std::size_t i = 0; i < xt.major.size(); ++i) {
      DrawTickLabel(cr, f.X(xt.major[i]), b.y + b.h + kTickLength + 2, xt.labels[i], fs,
                    TextAnchor::kCenter, VAlign::kTop);
    }
  }
  for (std::size_t i = 0; i < yt.major.size(); ++i) {
    DrawTickLabel(cr, b.x - kTickLength - 2.5, f.Y(yt.major[i]), yt.labels[i], fs,
                  TextAnchor::kRight, VAlign::kCenter);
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
    DrawText(cr, b.x + b.w / 2, b.y - 5, a.title, TitleFontSize(fs), TextAnchor::kCenter,
             VAlign::kBottom, colors::kBlack, true);
  }
}

}  // namespace

void DrawAxes(cairo_t* cr, const Axes::Impl& a, const std::string& name, const Rect& nominal,
              const Rect& cell, double fs, Margins* margins, bool draw) {
  double xlo, xhi, ylo, yhi;
  ComputeRanges(name, a, &xlo, &xhi, &ylo, &yhi);
  const bool log_y = a.yscale == Scale::kLog;
  const AxisTicks xt = XTicks(a, xlo, xhi, nominal, fs);
  const int y_target = std::clamp(static_cast<int>(nominal.h / (3.2 * fs)), 3, 6);
  const AxisTicks yt = log_y ? LogAxisTicks(ylo, yhi) : LinearTicks(ylo, yhi, y_target);
  // Measured in both passes, as the text measurement sets the cairo font that the drawing
  // pass then starts from.
  const Margins measured = AxesMargins(cr, a, xt, yt, fs);
  if (!draw) {
    *margins = measured;
    return;
  }
  const Frame f = PlotFrame(a, name, cell, *margins, xlo, xhi, ylo, yhi);
  // Grid, series, frame, ticks, labels, legend.
  if (a.grid) DrawGrid(cr, f, xt, yt, !a.bars.empty());
  DrawSeries(cr, a, f, fs);
  cairo_save(cr);
  DrawBoxAndTicks(cr, f, xt, yt);
  DrawAxisText(cr, a, f, cell, xt, yt, fs);
  cairo_restore(cr);
  DrawLegend(cr, a, f, fs);
}

}  // namespace ltldmp::figures::internal
