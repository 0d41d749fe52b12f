#include "render/figures/series_drawing.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>

#include "render/figures/draw.h"

namespace ltldmp::figures::internal {

namespace {

void DrawBand(cairo_t* cr, const Frame& f, const BandSeries& b) {
  cairo_new_path(cr);
  for (std::size_t i = 0; i < b.x.size(); ++i) cairo_line_to(cr, f.X(b.x[i]), f.Y(b.hi[i]));
  for (std::size_t i = b.x.size(); i-- > 0;) cairo_line_to(cr, f.X(b.x[i]), f.Y(b.lo[i]));
  cairo_close_path(cr);
  SetColor(cr, b.fill);
  cairo_fill(cr);
}

void DrawCircle(cairo_t* cr, const Frame& f, const CircleSeries& c) {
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

// An error bar of +-e around v at page x cx, with caps of half-width cap.
void DrawErrorBar(cairo_t* cr, const Frame& f, double cx, double cap, double v, double e) {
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
}

// The bars of a group side by side in each category, with error bars and value labels.
void DrawBarGroup(cairo_t* cr, const Frame& f, const BarGroup& g, double fs) {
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
        DrawErrorBar(cr, f, (px0 + px1) / 2, (px1 - px0) * 0.22, v, e);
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

void DrawTextItem(cairo_t* cr, const Frame& f, const TextItem& t) {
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

}  // namespace

void DrawSeries(cairo_t* cr, const Axes::Impl& a, const Frame& f, double fs) {
  cairo_save(cr);
  cairo_rectangle(cr, f.box.x, f.box.y, f.box.w, f.box.h);
  cairo_clip(cr);
  for (const auto& b : a.bands) DrawBand(cr, f, b);
  for (const auto& c : a.circles) DrawCircle(cr, f, c);
  for (const auto& h : a.hlines) {
    SetLineStyle(cr, h.style);
    cairo_move_to(cr, f.box.x, f.Y(h.y));
    cairo_line_to(cr, f.box.x + f.box.w, f.Y(h.y));
    cairo_stroke(cr);
  }
  for (const auto& g : a.bars) DrawBarGroup(cr, f, g, fs);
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
  for (const auto& t : a.texts) DrawTextItem(cr, f, t);
}

}  // namespace ltldmp::figures::internal
