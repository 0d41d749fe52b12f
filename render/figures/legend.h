#pragma once
// Internal to render/figures/: an Axes' legend, its size (an outside legend needs room beside
// the axes) and where it goes: kBest picks the inside corner that covers the fewest sampled
// data points.

#include <cairo.h>

#include <utility>

#include "render/figures/axes_impl.h"
#include "render/figures/ranges.h"

namespace ltldmp::figures::internal {

inline constexpr double kLegendGap = 8.0;  // between the axes and an outside legend, points

/// Width and height of the legend box of `a` at font size `fs` (0 x 0 without entries).
std::pair<double, double> LegendSize(cairo_t* cr, const Axes::Impl& a, double fs);

/// Draws the legend of `a` (nothing for kNone or without entries) in or beside `f`'s box.
void DrawLegend(cairo_t* cr, const Axes::Impl& a, const Frame& f, double fs);

}  // namespace ltldmp::figures::internal
