#include "render/figures/checks.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "base/input_error.h"

namespace ltldmp::figures::internal {

std::string NumberText(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string SeriesName(const std::string& label, int index) {
  if (!label.empty()) return "series '" + label + "'";
  return "series #" + std::to_string(index) + " (unlabelled)";
}

void CheckFinite(const std::string& where, const std::string& series, const char* name,
                 const std::vector<double>& v) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      throw base::InputError(where + ": " + series + ": " + name + "[" + std::to_string(i) +
                             "] is " + NumberText(v[i]) + "; expected a finite number");
    }
  }
}

void CheckXY(const std::string& where, const std::string& series, const std::vector<double>& x,
             const std::vector<double>& y) {
  if (x.empty() && y.empty()) {
    throw base::InputError(where + ": " + series + " is empty; expected at least 1 point, got 0");
  }
  if (x.size() != y.size()) {
    throw base::InputError(where + ": " + series + ": x has " + std::to_string(x.size()) +
                           " values but y has " + std::to_string(y.size()) +
                           "; expected equal lengths");
  }
  CheckFinite(where, series, "x", x);
  CheckFinite(where, series, "y", y);
}

void CheckStyle(const std::string& where, const std::string& series, const LineStyle& style) {
  if (!(style.width > 0.0) || !std::isfinite(style.width)) {
    throw base::InputError(where + ": " + series + ": line width is " + NumberText(style.width) +
                           "; expected a finite value > 0");
  }
}

void CheckRange(const char* where, double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi)) {
    throw base::InputError(std::string(where) + ": range [" + NumberText(lo) + ", " +
                           NumberText(hi) + "] is invalid; expected finite lo < hi");
  }
}

}  // namespace ltldmp::figures::internal
