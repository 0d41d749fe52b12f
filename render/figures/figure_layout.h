#pragma once
// Internal to render/figures/: lays a figure out on the page and draws it: a white page, the
// super-title, and the grid of panels, whose margins are shared so that the axes boxes of a
// column line up and all have one size.

#include <cairo.h>

#include <string>
#include <vector>

#include "base/input_error.h"
#include "render/figures/axes_impl.h"
#include "render/figures/plot.h"

namespace ltldmp::figures::internal {

/// Draws the figure onto `cr` in points (a PNG surface is scaled by the caller). `panels` are
/// the rows x cols Axes in row-major order. Throws base::InputError for data an Axes
/// cannot show or a panel too small for a plot.
void DrawFigure(cairo_t* cr, const FigureOptions& options, const std::string& title, int rows,
                int cols, const std::vector<const Axes::Impl*>& panels);

}  // namespace ltldmp::figures::internal
