#pragma once
// Internal to render/figures/: what an Axes holds, its settings and its series as they were
// added (already checked), until Figure::Save lays it out and draws it.

#include <string>
#include <vector>

#include "render/figures/plot.h"

namespace ltldmp::figures {
namespace internal {

struct LineSeries {
  std::vector<double> x, y;
  LineStyle style;
};
struct MarkerSeries {
  std::vector<double> x, y;
  MarkerStyle style;
};
struct CircleSeries {
  double cx, cy, r;
  Color fill;
  LineStyle edge;
};
struct BandSeries {
  std::vector<double> x, lo, hi;
  Color fill;
};
struct HLineSeries {
  double y;
  LineStyle style;
};
struct BarGroup {
  std::vector<std::string> categories;
  std::vector<BarSeries> series;
  BarChartOptions options;
};
struct TextItem {
  double x, y;
  std::string text;
  Coords coords;
  TextAnchor anchor;
  double size;
  Color color;
};
enum class LegendKind { kLine, kMarker, kPatch, kCircle };
struct LegendEntry {
  LegendKind kind;
  std::string label;
  LineStyle line;
  MarkerStyle marker;
  Color fill;
};

}  // namespace internal

struct Axes::Impl {
  std::string title, xlabel, ylabel;
  bool fixed_x = false, fixed_y = false;
  double xlo = 0, xhi = 1, ylo = 0, yhi = 1;
  double padding = 0.05;
  bool equal_aspect = false;
  Scale yscale = Scale::kLinear;
  LegendPosition legend = LegendPosition::kBest;
  bool grid = false;
  bool xtick_labels = true;
  int series_count = 0;
  std::vector<internal::LineSeries> lines;
  std::vector<internal::MarkerSeries> markers;
  std::vector<internal::CircleSeries> circles;
  std::vector<internal::BandSeries> bands;
  std::vector<internal::HLineSeries> hlines;
  std::vector<internal::BarGroup> bars;
  std::vector<internal::TextItem> texts;
  std::vector<internal::LegendEntry> legend_entries;
  // Names of the series, in the order added, for messages about the log axis.
  std::vector<std::string> line_names, marker_names, band_names;
};

}  // namespace ltldmp::figures
