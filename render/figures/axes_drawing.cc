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

}  // namespace ltldmp::figures::internal
