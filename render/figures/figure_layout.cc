#include "render/figures/figure_layout.h"

#include <algorithm>
#include <cstddef>

#include "render/figures/axes_drawing.h"
#include "render/figures/draw.h"

namespace ltldmp::figures::internal {
namespace {

std::string AxesName(int row, int col, const Axes::Impl& a) {
  std::string s = "axes (" + std::to_string(row) + ", " + std::to_string(col) + ")";
  if (!a.title.empty()) s += " '" + a.title + "'";
  return s;
}

}  // namespace

void DrawFigure(cairo_t* cr, const FigureOptions& options, const std::string& title, int rows,
                int cols, const std::vector<const Axes::Impl*>& panels) {
  const double W = options.width, H = options.height;
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_rectangle(cr, 0, 0, W, H);
  cairo_fill(cr);
  const double fs = options.font_size;
  const double m = options.margin;
  double title_h = 0;
  if (!title.empty()) {
    title_h = fs * 1.3 + 6;
    DrawText(cr, W / 2, m + fs * 1.3 * 0.72 + 1, title, fs * 1.3, TextAnchor::kCenter,
             VAlign::kBaseline, colors::kBlack, true);
  }
  const double cw = (W - 2 * m) / cols, ch = (H - 2 * m - title_h) / rows;
  // Two passes. The first measures each panel's margins; a column shares its widest left and
  // right margins and a row its tallest top and bottom ones, and the cells are sized so that
  // every axes box has the same size: stacked panels line up and are equally tall.
  std::vector<Margins> need(static_cast<std::size_t>(rows * cols));
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const Rect nominal{m + c * cw, m + title_h + r * ch, cw, ch};
      const Axes::Impl& a = *panels[r * cols + c];
      DrawAxes(cr, a, AxesName(r, c, a), nominal, nominal, fs, &need[r * cols + c], false);
    }
  }
  std::vector<double> left(cols, 0.0), right(cols, 0.0), top(rows, 0.0), bottom(rows, 0.0);
  double margin_w = 0, margin_h = 0;
  for (int c = 0; c < cols; ++c) {
    for (int r = 0; r < rows; ++r) {
      left[c] = std::max(left[c], need[r * cols + c].left);
      right[c] = std::max(right[c], need[r * cols + c].right);
    }
    margin_w += left[c] + right[c];
  }
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      top[r] = std::max(top[r], need[r * cols + c].top);
      bottom[r] = std::max(bottom[r], need[r * cols + c].bottom);
    }
    margin_h += top[r] + bottom[r];
  }
  const double plot_w = (W - 2 * m - margin_w) / cols;
  const double plot_h = (H - 2 * m - title_h - margin_h) / rows;
  double y = m + title_h;
  for (int r = 0; r < rows; ++r) {
    double x = m;
    const double cell_h = top[r] + plot_h + bottom[r];
    for (int c = 0; c < cols; ++c) {
      const double cell_w = left[c] + plot_w + right[c];
      const Rect nominal{m + c * cw, m + title_h + r * ch, cw, ch};
      const Rect cell{x, y, cell_w, cell_h};
      Margins shared{left[c], right[c], top[r], bottom[r]};
      const Axes::Impl& a = *panels[r * cols + c];
      DrawAxes(cr, a, AxesName(r, c, a), nominal, cell, fs, &shared, true);
      x += cell_w;
    }
    y += cell_h;
  }
}

}  // namespace ltldmp::figures::internal
