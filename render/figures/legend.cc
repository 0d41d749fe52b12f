#include "render/figures/legend.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "render/figures/draw.h"

namespace ltldmp::figures::internal {
namespace {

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

}  // namespace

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

}  // namespace ltldmp::figures::internal
