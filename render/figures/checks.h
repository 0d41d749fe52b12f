#pragma once
// Internal to render/figures/: the argument checks of the plotting layer and the wording of
// their messages ("Axes::AddLine: series 'demo': y[3] is nan; expected a finite number"), shared
// by the tick functions, the Axes and the Figure. Every check throws base::InputError.

#include <string>
#include <vector>

#include "base/input_error.h"
#include "render/figures/plot.h"

namespace ltldmp::figures::internal {

/// `v` as a message shows it (the stream's default format: "0.5", "1e-07", "nan").
std::string NumberText(double v);

/// How messages name a series: "series '<label>'", or "series #<index> (unlabelled)".
std::string SeriesName(const std::string& label, int index);

/// Throws unless every v[i] is finite; the message names `where`, the series, `name` and i.
void CheckFinite(const std::string& where, const std::string& series, const char* name,
                 const std::vector<double>& v);

/// Throws unless x and y are non-empty, equally long and finite.
void CheckXY(const std::string& where, const std::string& series, const std::vector<double>& x,
             const std::vector<double>& y);

/// Throws unless the line width is finite and > 0.
void CheckStyle(const std::string& where, const std::string& series, const LineStyle& style);

/// Throws unless lo and hi are finite and lo < hi.
void CheckRange(const char* where, double lo, double hi);

}  // namespace ltldmp::figures::internal
