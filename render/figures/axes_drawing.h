#pragma once
// Internal to render/figures/: one panel of a figure. Measuring it gives the margins its tick
// labels, axis labels, title and an outside legend need around the axes box; drawing it puts
// the grid, the series, the frame, ticks, labels and legend into its cell.

#include <cairo.h>

#include <string>

#include "base/input_error.h"
#include "render/figures/axes_impl.h"
#include "render/figures/draw.h"

namespace ltldmp::figures::internal {

/// Space between a panel's cell and its axes box, in points.
struct Margins {
  double left = 0, right = 0, top = 0, bottom = 0;
};

/// Without `draw`: the margins one Axes needs, in *margins. With `draw`: draws it in `cell` with
/// the given *margins (the grid's shared ones, at least as large). Tick counts follow
/// `nominal`, the cell size before sharing, so both passes choose the same ticks. `name` names
/// the axes in messages; throws base::InputError for data the axes cannot show (see
/// ComputeRanges) or a cell too small for a plot.
void DrawAxes(cairo_t* cr, const Axes::Impl& a, const std::string& name, const Rect& nominal,
              const Rect& cell, double fs, Margins* margins, bool draw);

}  // namespace ltldmp::figures::internal
