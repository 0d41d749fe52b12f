#pragma once
// Internal to render/figures/: draws the series of an Axes inside its box (clipped to it), in
// a fixed order so that lines and markers lie on top of bands, circles and bars; texts last,
// unclipped.

#include <cairo.h>

#include "render/figures/axes_impl.h"
#include "render/figures/ranges.h"

namespace ltldmp::figures::internal {

/// Draws every series and text of `a` through `f`; `fs` is the figure's font size.
void DrawSeries(cairo_t* cr, const Axes::Impl& a, const Frame& f, double fs);

}  // namespace ltldmp::figures::internal
