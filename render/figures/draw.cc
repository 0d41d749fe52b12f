#include "render/figures/draw.h"

#include <algorithm>
#include <cmath>

namespace ltldmp::figures::internal {
namespace {

void SetFont(cairo_t* cr, double size, bool bold) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

}  // namespace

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

double TextWidth(cairo_t* cr, const std::string& text, double size, bool bold) {
  SetFont(cr, size, bold);
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  return e.x_advance;
}

void DrawText(cairo_t* cr, double x, double y, const std::string& text, double size,
              TextAnchor anchor, VAlign valign, const Color& color, bool bold, double angle) {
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

}  // namespace ltldmp::figures::internal
