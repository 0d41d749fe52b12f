#include "render/figures/figures.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "base/input_error.h"

namespace ltldmp::figures {
namespace {

std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Checks a T x cols matrix; `required` = false accepts 0 rows (the series is absent).
void CheckMatrix(const std::string& where, const std::string& name, const Eigen::MatrixXd& m,
                 Eigen::Index cols, bool required) {
  if (m.rows() == 0 && !required) return;
  if (m.rows() == 0) {
    throw base::InputError(where + ": " + name + " is empty; expected at least 1 row, got 0");
  }
  if (m.cols() != cols) {
    throw base::InputError(where + ": " + name + " has " + std::to_string(m.cols()) +
                           " columns; expected " + std::to_string(cols));
  }
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      if (!std::isfinite(m(i, j))) {
        throw base::InputError(where + ": " + name + "(" + std::to_string(i) + ", " +
                               std::to_string(j) + ") is " + Num(m(i, j)) +
                               "; expected a finite number");
      }
    }
  }
}

void CheckValues(const std::string& where, const std::string& name, const std::vector<double>& v) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      throw base::InputError(where + ": " + name + "[" + std::to_string(i) + "] is " + Num(v[i]) +
                             "; expected a finite number");
    }
  }
}

std::string PanelName(const std::string& figure, std::size_t index, const std::string& title) {
  std::string s = figure + ": panel " + std::to_string(index);
  if (!title.empty()) s += " '" + title + "'";
  return s;
}

void ValidatePanel(const std::string& where, const TrajectoryPanel& p) {
  CheckMatrix(where, "demonstration", p.demonstration, 2, true);
  CheckMatrix(where, "unconstrained", p.unconstrained, 2, false);
  CheckMatrix(where, "learned", p.learned, 2, false);
  for (std::size_t i = 0; i < p.keep_out.size(); ++i) {
    const Disc& d = p.keep_out[i];
    if (!d.center.allFinite() || !std::isfinite(d.radius) || !(d.radius > 0)) {
      throw base::InputError(where + ": keep_out[" + std::to_string(i) + "] has centre (" +
                             Num(d.center.x()) + ", " + Num(d.center.y()) + ") and radius " +
                             Num(d.radius) + "; expected a finite centre and radius > 0");
    }
  }
  for (std::size_t i = 0; i < p.visit.size(); ++i) {
    if (!p.visit[i].allFinite()) {
      throw base::InputError(where + ": visit[" + std::to_string(i) + "] is (" +
                             Num(p.visit[i].x()) + ", " + Num(p.visit[i].y()) +
                             "); expected finite numbers");
    }
  }
  if (p.y_bounds && (!std::isfinite(p.y_bounds->lower) || !std::isfinite(p.y_bounds->upper) ||
                     p.y_bounds->lower > p.y_bounds->upper)) {
    throw base::InputError(where + ": y_bounds is [" + Num(p.y_bounds->lower) + ", " +
                           Num(p.y_bounds->upper) + "]; expected finite lower <= upper");
  }
  if (!std::isfinite(p.x_min) || !std::isfinite(p.x_max) || !(p.x_min < p.x_max) ||
      !std::isfinite(p.y_min) || !std::isfinite(p.y_max) || !(p.y_min < p.y_max)) {
    throw base::InputError(where + ": range x [" + Num(p.x_min) + ", " + Num(p.x_max) + "], y [" +
                           Num(p.y_min) + ", " + Num(p.y_max) +
                           "] is invalid; expected finite min < max");
  }
}

// Draws a Fig. 3 panel (validated) into `ax`.
void DrawTrajectoryPanel(const TrajectoryPanel& p, double font_size, LegendPosition legend,
                         Axes* ax) {
  ax->SetTitle(p.title);
  ax->SetLegend(legend);
  ax->SetXRange(p.x_min, p.x_max);
  ax->SetYRange(p.y_min, p.y_max);
  ax->SetEqualAspect(true);
  for (std::size_t i = 0; i < p.keep_out.size(); ++i) {
    const Disc& d = p.keep_out[i];
    Color fill = colors::kConstraint;
    fill.a = 0.22;
    ax->AddCircle(d.center.x(), d.center.y(), d.radius, fill, {colors::kConstraint, 1.0},
                  i == 0 ? "keep-out" : "");
  }
  if (p.y_bounds) {
    const LineStyle bound{colors::kConstraint, 1.2, Dash::kDashed};
    ax->AddHLine(p.y_bounds->lower, bound, "bounds");
    ax->AddHLine(p.y_bounds->upper, bound);
  }
  ax->AddLinePoints(p.demonstration, {colors::kDemo, 2.0, Dash::kSolid}, "demonstration");
  if (p.unconstrained.rows() > 0) {
    ax->AddLinePoints(p.unconstrained, {colors::kUnconstrained, 1.6, Dash::kDashed},
                      "unconstrained");
  }
  if (p.learned.rows() > 0) {
    ax->AddLinePoints(p.learned, {colors::kLearned, 2.0, Dash::kSolid}, "learned");
  }
  if (!p.visit.empty()) {
    std::vector<double> x, y;
    for (const auto& v : p.visit) {
      x.push_back(v.x());
      y.push_back(v.y());
    }
    ax->AddMarkers(x, y, {colors::kConstraint, MarkerShape::kCircle, 7.0, {1, 1, 1, 1}},
                   "patrol points");
  }
  const Eigen::Index last = p.demonstration.rows() - 1;
  ax->AddMarkers({p.demonstration(0, 0)}, {p.demonstration(0, 1)},
                 {colors::kBlack, MarkerShape::kSquare, 6.0, {1, 1, 1, 1}}, "start");
  ax->AddMarkers({p.demonstration(last, 0)}, {p.demonstration(last, 1)},
                 {colors::kBlack, MarkerShape::kStar, 8.0, {1, 1, 1, 1}}, "goal");
  if (!p.note.empty()) {
    ax->AddText(0.03, 0.05, p.note, Coords::kAxes, TextAnchor::kLeft, font_size * 0.8,
                colors::kGrey);
  }
}

// Rethrows an exception from plot.h with the figure/panel prefix.
template <typename F>
void WithContext(const std::string& where, F&& f) {
  try {
    f();
  } catch (const base::InputError& e) {
    throw base::InputError(where + ": " + e.what());
  }
}

Color DefaultColor(std::size_t i) {
  const Color palette[] = {colors::kLearned, colors::kDemo, colors::kGreen, colors::kPurple};
  return palette[i % 4];
}

}  // namespace

void ColumnMeanStd(const Eigen::MatrixXd& samples, Eigen::VectorXd* mean, Eigen::VectorXd* std) {
  if (samples.rows() == 0) {
    throw base::InputError("ColumnMeanStd: samples has 0 rows; expected at least 1");
  }
  *mean = samples.colwise().mean().transpose();
  const Eigen::MatrixXd centred = samples.rowwise() - mean->transpose();
  *std = (centred.array().square().colwise().sum() / static_cast<double>(samples.rows()))
             .sqrt()
             .transpose();
}

void OneShotFigure(const OneShotFigureData& data, const std::string& path) {
  const std::string fig = "OneShotFigure";
  if (data.panels.empty() || data.panels.size() > 8) {
    throw base::InputError(fig + ": " + std::to_string(data.panels.size()) +
                           " panels; expected 1..8");
  }
  if (data.columns < 1 || data.columns > 8) {
    throw base::InputError(fig + ": columns is " + std::to_string(data.columns) +
                           "; expected 1..8");
  }
  for (std::size_t i = 0; i < data.panels.size(); ++i) {
    ValidatePanel(PanelName(fig, i, data.panels[i].title), data.panels[i]);
  }
  const int n = static_cast<int>(data.panels.size());
  const int cols = std::min(n, data.columns);
  const int rows = (n + cols - 1) / cols;
  Figure figure(rows, cols, data.figure);
  for (int i = 0; i < n; ++i) {
    const auto& p = data.panels[i];
    WithContext(PanelName(fig, i, p.title), [&] {
      DrawTrajectoryPanel(p, data.figure.font_size, data.legend, &figure.At(i / cols, i % cols));
    });
  }
  figure.Save(path);
}

void ElaborationFigure(const ElaborationFigureData& data, const std::string& path) {
  const std::string where = PanelName("ElaborationFigure", 0, data.panel.title);
  ValidatePanel(where, data.panel);
  Figure figure(1, 1, data.figure);
  WithContext(where, [&] {
    DrawTrajectoryPanel(data.panel, data.figure.font_size, data.legend, &figure.At(0, 0));
  });
  figure.Save(path);
}

void LossCurveFigure(const LossCurveFigureData& data, const std::string& path) {
  const std::string fig = "LossCurveFigure";
  if (data.curves.empty()) {
    throw base::InputError(fig + ": no curves; expected at least 1");
  }
  const Eigen::Index epochs = data.curves.front().losses.cols();
  for (std::size_t c = 0; c < data.curves.size(); ++c) {
    const LossCurve& curve = data.curves[c];
    const std::string where = fig + ": curve '" + curve.label + "'";
    CheckMatrix(where, "losses", curve.losses, curve.losses.cols(), true);
    if (curve.losses.cols() == 0) {
      throw base::InputError(where + ": losses has 0 epochs (columns); expected at least 1");
    }
    if (curve.losses.cols() != epochs) {
      throw base::InputError(where + ": losses has " + std::to_string(curve.losses.cols()) +
                             " epochs (columns); expected " + std::to_string(epochs) +
                             " like curve '" + data.curves.front().label + "'");
    }
  }
  if (!data.epochs.empty()) {
    if (static_cast<Eigen::Index>(data.epochs.size()) != epochs) {
      throw base::InputError(fig + ": epochs has " + std::to_string(data.epochs.size()) +
                             " values; expected " + std::to_string(epochs) +
                             " (one per column of losses)");
    }
    CheckValues(fig, "epochs", data.epochs);
  }
  std::vector<double> x(epochs);
  for (Eigen::Index e = 0; e < epochs; ++e) {
    x[e] = data.epochs.empty() ? static_cast<double>(e + 1) : data.epochs[e];
  }
  Figure figure(1, 1, data.figure);
  Axes& ax = figure.At(0, 0);
  ax.SetTitle(data.title);
  ax.SetXLabel("epoch");
  ax.SetYLabel(data.y_label);
  ax.SetGrid(true);
  ax.SetPadding(0.02);
  if (data.log_y) ax.SetYScale(Scale::kLog);
  for (std::size_t c = 0; c < data.curves.size(); ++c) {
    const LossCurve& curve = data.curves[c];
    const std::string where = fig + ": curve '" + curve.label + "'";
    Eigen::VectorXd mean, sd;
    ColumnMeanStd(curve.losses, &mean, &sd);
    std::vector<double> m(epochs), lo(epochs), hi(epochs);
    for (Eigen::Index e = 0; e < epochs; ++e) {
      m[e] = mean[e];
      lo[e] = mean[e] - sd[e];
      hi[e] = mean[e] + sd[e];
      if (data.log_y) {
        if (!(mean[e] > 0)) {
          throw base::InputError(where + ": the mean loss at epoch index " + std::to_string(e) +
                                 " is " + Num(mean[e]) +
                                 "; a log y-axis expects > 0 (set log_y = false)");
        }
        // The band would reach 0 (-inf on the axis) when std >= mean; a tenth of the mean is
        // a decade below the line, which reads as "spread reaches down to here or further".
        lo[e] = std::max(lo[e], mean[e] / 10.0);
      }
    }
    const Color color = curve.color.value_or(DefaultColor(c));
    Color band = color;
    band.a = 0.2;
    const std::string label =
        curve.label + (curve.losses.rows() > 1
                           ? " (" + std::to_string(curve.losses.rows()) + " seeds, mean \u00b1 std)"
                           : "");
    WithContext(where, [&] {
      if (curve.losses.rows() > 1) ax.AddBand(x, lo, hi, band);
      ax.AddLine(x, m, {color, 1.8, Dash::kSolid}, label);
    });
  }
  figure.Save(path);
}

void PoseDimensionsFigure(const PoseDimensionsFigureData& data, const std::string& path) {
  const std::string fig = "PoseDimensionsFigure";
  const auto dims = static_cast<Eigen::Index>(data.names.size());
  if (dims < 1 || dims > 16) {
    throw base::InputError(fig + ": names has " + std::to_string(dims) +
                           " entries; expected 1..16 (one per pose column)");
  }
  struct Named {
    const char* name;
    const PoseSeries* series;
    bool required;
  };
  const Named all[] = {{"demonstration", &data.demonstration, true},
                       {"learned", &data.learned, false},
                       {"unconstrained", &data.unconstrained, false}};
  for (const Named& s : all) {
    CheckMatrix(fig, s.name + std::string(" pose"), s.series->pose, dims, s.required);
    if (s.series->pose.rows() == 0) continue;
    if (s.series->time.size() != s.series->pose.rows()) {
      throw base::InputError(fig + ": " + s.name + " has " + std::to_string(s.series->time.size()) +
                             " times but " + std::to_string(s.series->pose.rows()) +
                             " poses; expected equal lengths");
    }
    if (!s.series->time.allFinite()) {
      throw base::InputError(fig + ": " + s.name +
                             " time has a non-finite value; expected finite numbers");
    }
  }
  Figure figure(static_cast<int>(dims), 1, data.figure);
  auto to_vector = [](const Eigen::VectorXd& v) {
    return std::vector<double>(v.data(), v.data() + v.size());
  };
  for (Eigen::Index d = 0; d < dims; ++d) {
    Axes& ax = figure.At(static_cast<int>(d), 0);
    ax.SetYLabel(data.names[d]);
    ax.SetPadding(0.08);
    const bool bottom = d == dims - 1;
    ax.SetXTickLabelsVisible(bottom);
    if (bottom) ax.SetXLabel(data.time_label);
    ax.SetLegend(d == 0 ? LegendPosition::kBest : LegendPosition::kNone);
    // Shared x-range: the union of all series' times.
    double t0 = data.demonstration.time.minCoeff(), t1 = data.demonstration.time.maxCoeff();
    for (const Named& s : all) {
      if (s.series->pose.rows() == 0) continue;
      t0 = std::min(t0, s.series->time.minCoeff());
      t1 = std::max(t1, s.series->time.maxCoeff());
    }
    if (t1 > t0) ax.SetXRange(t0, t1);
    const std::string where = fig + ": dimension '" + data.names[d] + "'";
    WithContext(where, [&] {
      ax.AddLine(to_vector(data.demonstration.time), to_vector(data.demonstration.pose.col(d)),
                 {colors::kDemo, 1.8, Dash::kSolid}, "demonstration");
      if (data.unconstrained.pose.rows() > 0) {
        ax.AddLine(to_vector(data.unconstrained.time), to_vector(data.unconstrained.pose.col(d)),
                   {colors::kUnconstrained, 1.4, Dash::kDashed}, "unconstrained");
      }
      if (data.learned.pose.rows() > 0) {
        ax.AddLine(to_vector(data.learned.time), to_vector(data.learned.pose.col(d)),
                   {colors::kLearned, 1.8, Dash::kSolid}, "learned");
      }
    });
  }
  figure.Save(path);
}

void SpillChart(const SpillChartData& data, const std::string& path) {
  const std::string fig = "SpillChart";
  if (data.modes.empty()) {
    throw base::InputError(fig + ": no modes; expected at least 1");
  }
  std::vector<std::string> categories;
  BarSeries spilled{"spilled", {}, {}, colors::kConstraint};
  BarSeries poured{"poured", {}, {}, colors::kGreen};
  BarSeries in_cup{"left in cup", {}, {}, colors::kGrey};
  for (const SpillMode& mode : data.modes) {
    const std::string where = fig + ": mode '" + mode.name + "'";
    const std::size_t seeds = mode.spilled.size();
    if (seeds == 0) {
      throw base::InputError(where + ": spilled is empty; expected one count per seed");
    }
    if (mode.poured.size() != seeds || mode.in_cup.size() != seeds) {
      throw base::InputError(where + ": spilled, poured, in_cup have " + std::to_string(seeds) +
                             ", " + std::to_string(mode.poured.size()) + ", " +
                             std::to_string(mode.in_cup.size()) +
                             " values; expected one per seed in each");
    }
    CheckValues(where, "spilled", mode.spilled);
    CheckValues(where, "poured", mode.poured);
    CheckValues(where, "in_cup", mode.in_cup);
    categories.push_back(mode.name);
    for (auto [values, series] :
         {std::pair{&mode.spilled, &spilled}, {&mode.poured, &poured}, {&mode.in_cup, &in_cup}}) {
      Eigen::Map<const Eigen::VectorXd> v(values->data(), static_cast<Eigen::Index>(seeds));
      const double mean = v.mean();
      series->values.push_back(mean);
      series->errors.push_back(std::sqrt((v.array() - mean).square().mean()));
    }
  }
  Figure figure(1, 1, data.figure);
  Axes& ax = figure.At(0, 0);
  ax.SetTitle(data.title);
  ax.SetYLabel(data.y_label);
  ax.SetGrid(true);
  ax.SetLegend(LegendPosition::kBest);
  WithContext(fig, [&] { ax.AddBars(categories, {spilled, poured, in_cup}); });
  figure.Save(path);
}

}  // namespace ltldmp::figures
