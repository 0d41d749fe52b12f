#include "render/figures/ticks.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "base/input_error.h"
#include "render/figures/checks.h"
#include "render/figures/plot.h"

namespace ltldmp::figures {
namespace {

// A nice step is kMantissa[index] * 10^exponent.
constexpr std::array<double, 4> kMantissa = {1.0, 2.0, 2.5, 5.0};
struct Step {
  int index;
  int exponent;
  double value() const { return kMantissa[index] * std::pow(10.0, exponent); }
  Step Smaller() const { return index == 0 ? Step{3, exponent - 1} : Step{index - 1, exponent}; }
  Step Larger() const { return index == 3 ? Step{0, exponent + 1} : Step{index + 1, exponent}; }
};

Step NiceStepAtLeast(double raw) {
  const int e = static_cast<int>(std::floor(std::log10(raw)));
  const double r = raw / std::pow(10.0, e);
  constexpr double kTol = 1e-9;
  for (int i = 0; i < 4; ++i) {
    if (r <= kMantissa[i] * (1 + kTol)) return Step{i, e};
  }
  return Step{0, e + 1};
}

std::vector<double> TicksWithStep(double lo, double hi, double step) {
  std::vector<double> ticks;
  const double k0 = std::ceil(lo / step - 1e-9);
  const double k1 = std::floor(hi / step + 1e-9);
  for (double k = k0; k <= k1; k += 1.0) {
    double v = k * step;
    if (std::abs(v) < step * 1e-9) v = 0.0;
    ticks.push_back(v);
    if (ticks.size() > 1000) break;  // unreachable for the steps below; guards the loop
  }
  return ticks;
}

bool IsPowerOfTen(double v) {
  if (!(v > 0)) return false;
  const double e = std::round(std::log10(v));
  return std::abs(v / std::pow(10.0, e) - 1.0) < 1e-9;
}

}  // namespace

using internal::CheckRange;
using internal::NumberText;

std::vector<double> NiceTicks(double lo, double hi, int target) {
  CheckRange("NiceTicks", lo, hi);
  if (target < 2 || target > 10) {
    throw base::InputError("NiceTicks: target is " + std::to_string(target) + "; expected 2..10");
  }
  Step step = NiceStepAtLeast((hi - lo) / target);
  std::vector<double> ticks = TicksWithStep(lo, hi, step.value());
  // Floating-point edge cases and small targets: walk the nice sequence until 3..10 fit.
  for (int guard = 0; guard < 16 && ticks.size() < 3; ++guard) {
    step = step.Smaller();
    ticks = TicksWithStep(lo, hi, step.value());
  }
  for (int guard = 0; guard < 16 && ticks.size() > 10; ++guard) {
    step = step.Larger();
    ticks = TicksWithStep(lo, hi, step.value());
  }
  return ticks;
}

std::vector<double> LogTicks(double lo, double hi) {
  CheckRange("LogTicks", lo, hi);
  if (!(lo > 0)) {
    throw base::InputError("LogTicks: range [" + NumberText(lo) + ", " + NumberText(hi) +
                           "] is invalid; expected 0 < lo < hi");
  }
  const int e0 = static_cast<int>(std::ceil(std::log10(lo) - 1e-9));
  const int e1 = static_cast<int>(std::floor(std::log10(hi) + 1e-9));
  std::vector<double> ticks;
  if (e1 - e0 + 1 >= 2) {
    const int n = e1 - e0 + 1;
    const int stride = (n + 7) / 8;
    for (int e = e0; e <= e1; e += stride) ticks.push_back(std::pow(10.0, e));
    return ticks;
  }
  const int f0 = static_cast<int>(std::floor(std::log10(lo)));
  const int f1 = static_cast<int>(std::ceil(std::log10(hi)));
  for (int e = f0; e <= f1; ++e) {
    for (double m : {1.0, 2.0, 5.0}) {
      const double v = m * std::pow(10.0, e);
      if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) ticks.push_back(v);
    }
  }
  if (ticks.size() < 2) return NiceTicks(lo, hi);
  return ticks;
}

std::string FormatTick(double value, double step) {
  if (!std::isfinite(value) || !std::isfinite(step) || !(step > 0)) return NumberText(value);
  if (std::abs(value) < step * 1e-9) value = 0.0;
  char buffer[64];
  const double magnitude = std::max(std::abs(value), step);
  if (magnitude >= 1e6 || step < 1e-4) {
    std::snprintf(buffer, sizeof(buffer), "%.3g", value);
  } else {
    int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
    while (decimals < 8) {
      const double scaled = step * std::pow(10.0, decimals);
      if (std::abs(scaled - std::round(scaled)) < 1e-6 * std::max(1.0, scaled)) break;
      ++decimals;
    }
    std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  }
  std::string text = buffer;
  if (text.find_first_not_of("-0.") == std::string::npos && text[0] == '-') text.erase(0, 1);
  return text;
}

namespace internal {

AxisTicks LinearTicks(double lo, double hi, int target) {
  AxisTicks t;
  t.major = NiceTicks(lo, hi, target);
  const double step = t.major.size() > 1 ? t.major[1] - t.major[0] : (hi - lo);
  for (double v : t.major) t.labels.push_back({FormatTick(v, step), ""});
  return t;
}

AxisTicks LogAxisTicks(double lo, double hi) {
  AxisTicks t;
  t.major = LogTicks(lo, hi);
  bool decades = std::all_of(t.major.begin(), t.major.end(), IsPowerOfTen);
  for (double v : t.major) {
    if (IsPowerOfTen(v) && (decades || v >= 1e4 || v < 1e-2)) {
      t.labels.push_back({"10", std::to_string(static_cast<int>(std::lround(std::log10(v))))});
    } else {
      char buffer[32];
      std::snprintf(buffer, sizeof(buffer), "%g", v);
      t.labels.push_back({buffer, ""});
    }
  }
  // Minor ticks 2..9 x 10^k when the major ticks are consecutive decades.
  if (decades && t.major.size() >= 2 && t.major[1] / t.major[0] < 10.5) {
    const int e0 = static_cast<int>(std::floor(std::log10(lo)));
    const int e1 = static_cast<int>(std::ceil(std::log10(hi)));
    for (int e = e0; e <= e1; ++e) {
      for (int m = 2; m <= 9; ++m) {
        const double v = m * std::pow(10.0, e);
        if (v >= lo && v <= hi) t.minor.push_back(v);
      }
    }
  }
  return t;
}

}  // namespace internal
}  // namespace ltldmp::figures
