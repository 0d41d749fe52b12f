#pragma once
// Internal to render/figures/: the data ranges of an Axes (fixed, or from its series with
// padding; decades on a log y-axis) and the Frame that maps data onto the axes box on the page.

#include <cmath>
#include <string>

#include "base/input_error.h"
#include "render/figures/axes_impl.h"
#include "render/figures/draw.h"

namespace ltldmp::figures::internal {

// Data ranges and the mapping to the page for one Axes.
struct Frame {
  Rect box;
  double xlo, xhi, ylo, yhi;  // data units (y in data units also on a log axis)
  bool log_y;
  double X(double x) const { return box.x + (x - xlo) / (xhi - xlo) * box.w; }
  double Ty(double y) const { return log_y ? std::log10(y) : y; }
  double Y(double y) const {
    return box.y + box.h - (Ty(y) - Ty(ylo)) / (Ty(yhi) - Ty(ylo)) * box.h;
  }
};

/// The data ranges of `a`: fixed, or from its series with padding. `name` names the axes in
/// messages: throws base::InputError if a log y-axis cannot show a series, holds bars, or
/// has a fixed range that is not positive.
void ComputeRanges(const std::string& name, const Axes::Impl& a, double* xlo, double* xhi,
                   double* ylo, double* yhi);

}  // namespace ltldmp::figures::internal
