#pragma once
// Internal to render/figures/: the cairo drawing primitives of the plotting layer, in page
// units (points, y down): colours and line styles, text (cairo's toy API, "sans-serif"), tick
// labels with a superscript, and markers.

#include <cairo.h>

#include <string>

#include "render/figures/plot.h"
#include "render/figures/ticks.h"

namespace ltldmp::figures::internal {

/// A box on the page: top-left corner (x, y), width and height, in points.
struct Rect {
  double x, y, w, h;
  bool Contains(double px, double py) const {
    return px >= x && px <= x + w && py >= y && py <= y + h;
  }
};

void SetColor(cairo_t* cr, const Color& c);
/// Colour, width, round joins and the dash pattern (scaled with the width) of `style`.
void SetLineStyle(cairo_t* cr, const LineStyle& style);

/// The advance width of `text` at font size `size`, in points.
double TextWidth(cairo_t* cr, const std::string& text, double size, bool bold = false);

enum class VAlign { kBaseline, kCenter, kTop, kBottom };

/// Draws text with its anchor at (x, y), rotated by `angle` (radians) about it; vertical
/// alignment uses the size (cap height ~0.72 em) rather than the ink so that labels of one row
/// line up.
void DrawText(cairo_t* cr, double x, double y, const std::string& text, double size,
              TextAnchor anchor, VAlign valign, const Color& color, bool bold = false,
              double angle = 0.0);

double TickLabelWidth(cairo_t* cr, const TickLabel& t, double size);
/// A tick label in black, its superscript (if any) raised and smaller.
void DrawTickLabel(cairo_t* cr, double x, double y, const TickLabel& t, double size,
                   TextAnchor anchor, VAlign valign);

/// One marker centred at (x, y).
void DrawMarker(cairo_t* cr, double x, double y, const MarkerStyle& m);

}  // namespace ltldmp::figures::internal
