#include "render/figures/ranges.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <vector>

#include "base/input_error.h"
#include "render/figures/checks.h"

namespace ltldmp::figures::internal {
namespace {

struct Extent {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool Empty() const { return !(lo <= hi); }
};

void CheckLogValues(const std::string& axes, const std::string& series, const char* name,
                    const std::vector<double>& v) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!(v[i] > 0)) {
      throw base::InputError(axes + ": the log y-axis cannot show " + series + ": " + name + "[" +
                             std::to_string(i) + "] is " + NumberText(v[i]) + "; expected > 0");
    }
  }
}

void PadRange(double* lo, double* hi, double padding) {
  double span = *hi - *lo;
  if (span <= 0) {
    const double half = std::max(std::abs(*lo) * 0.1, 0.5);
    *lo -= half;
    *hi += half;
    return;
  }
  *lo -= span * padding;
  *hi += span * padding;
}

}  // namespace

void ComputeRanges(const std::string& name, const Axes::Impl& a, double* xlo, double* xhi,
                   double* ylo, double* yhi) {
  const bool log_y = a.yscale == Scale::kLog;
  if (log_y) {
    for (std::size_t i = 0; i < a.lines.size(); ++i) {
      CheckLogValues(name, a.line_names[i], "y", a.lines[i].y);
    }
    for (std::size_t i = 0; i < a.markers.size(); ++i) {
      CheckLogValues(name, a.marker_names[i], "y", a.markers[i].y);
    }
    for (std::size_t i = 0; i < a.bands.size(); ++i) {
      CheckLogValues(name, a.band_names[i], "lo", a.bands[i].lo);
    }
    if (!a.bars.empty()) {
      throw base::InputError(name +
                             ": bars on a log y-axis are not supported; expected a "
                             "linear y-axis");
    }
    if (a.fixed_y && !(a.ylo > 0)) {
      throw base::InputError(name + ": the log y-axis range [" + NumberText(a.ylo) + ", " +
                             NumberText(a.yhi) + "] is invalid; expected 0 < lo < hi");
    }
  }
  Extent ex, ey;
  for (const auto& s : a.lines) {
    for (double v : s.x) ex.Add(v);
    for (double v : s.y) ey.Add(v);
  }
  for (const auto& s : a.markers) {
    for (double v : s.x) ex.Add(v);
    for (double v : s.y) ey.Add(v);
  }
  for (const auto& c : a.circles) {
    ex.Add(c.cx - c.r);
    ex.Add(c.cx + c.r);
    ey.Add(c.cy - c.r);
    ey.Add(c.cy + c.r);
  }
  for (const auto& b : a.bands) {
    for (double v : b.x) ex.Add(v);
    for (double v : b.lo) ey.Add(v);
    for (double v : b.hi) ey.Add(v);
  }
  for (const auto& h : a.hlines) {
    if (!log_y || h.y > 0) ey.Add(h.y);
  }
  bool bars = !a.bars.empty();
  double bar_top = 0;
  if (bars) {
    const auto& g = a.bars.front();
    for (const auto& s : g.series) {
      for (std::size_t i = 0; i < s.values.size(); ++i) {
        const double e = s.errors.empty() ? 0.0 : s.errors[i];
        ey.Add(s.values[i] + e);
        ey.Add(s.values[i] - e);
        bar_top = std::max(bar_top, s.values[i] + e);
      }
    }
    ey.Add(0.0);
  }
  if (a.fixed_x) {
    *xlo = a.xlo;
    *xhi = a.xhi;
  } else if (bars) {
    *xlo = -0.5;
    *xhi = static_cast<double>(a.bars.front().categories.size()) - 0.5;
  } else if (ex.Empty()) {
    *xlo = 0;
    *xhi = 1;
  } else {
    *xlo = ex.lo;
    *xhi = ex.hi;
    PadRange(xlo, xhi, a.padding);
  }
  if (a.fixed_y) {
    *ylo = a.ylo;
    *yhi = a.yhi;
  } else if (ey.Empty()) {
    *ylo = log_y ? 1.0 : 0.0;
    *yhi = log_y ? 10.0 : 1.0;
  } else if (log_y) {
    double l = std::log10(ey.lo), h = std::log10(ey.hi);
    PadRange(&l, &h, a.padding);
    *ylo = std::pow(10.0, l);
    *yhi = std::pow(10.0, h);
  } else if (bars && ey.lo >= 0) {
    // Bars stand on the axis; leave room above for the value labels.
    *ylo = 0;
    *yhi = ey.hi > 0 ? ey.hi * 1.15 : 1.0;
    (void)bar_top;
  } else {
    *ylo = ey.lo;
    *yhi = ey.hi;
    PadRange(ylo, yhi, a.padding);
  }
}

}  // namespace ltldmp::figures::internal
