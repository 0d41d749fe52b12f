#pragma once
// Internal to render/figures/: the ticks of one axis and their labels. NiceTicks, LogTicks and
// FormatTick (declared in plot.h) choose the values and the text; AxisTicks bundles them for
// drawing, with the superscript a log axis's 10^k label needs and the minor ticks between
// decades.

#include <string>
#include <vector>

namespace ltldmp::figures::internal {

/// A tick label: base text and an optional superscript (for 10^k).
struct TickLabel {
  std::string base, sup;
};

struct AxisTicks {
  std::vector<double> major;
  std::vector<TickLabel> labels;  // one per major tick
  std::vector<double> minor;
};

/// NiceTicks(lo, hi, target), labelled with FormatTick at their step.
AxisTicks LinearTicks(double lo, double hi, int target);

/// LogTicks(lo, hi); decades labelled 10^k, other ticks as "%g"; minor ticks 2..9 x 10^k when
/// the major ticks are consecutive decades.
AxisTicks LogAxisTicks(double lo, double hi);

}  // namespace ltldmp::figures::internal
