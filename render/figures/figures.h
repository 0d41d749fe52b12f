#pragma once
// The paper's figures, drawn with plot.h from plain data: Fig. 3 (one-shot 2-D trajectories for
// avoid, patrol, steady, slow), Fig. 5 (one demonstration elaborated with several specs), Fig. 6
// (test constraint loss per epoch, train-only vs adversarial, mean +- std over seeds), Fig. 8
// (the six end-effector pose dimensions over time) and a grouped bar chart of the pour task's
// ball counts. Colours follow the paper: demonstration orange, learned blue, constraints red.
// Every function validates its data (the message names the panel and series) and writes the
// file through Figure::Save (format by extension, atomic).

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "render/figures/plot.h"

namespace ltldmp::figures {

/// A keep-out disc (the "avoid" constraint), in the panel's data units.
struct Disc {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius = 0.1;
};

/// Bounds on one coordinate (the "steady" constraint: lower <= p_y <= upper).
struct Bounds {
  double lower = 0.25;
  double upper = 0.75;
};

/// One 2-D panel: trajectories are T x 2 matrices (column 0 = x, column 1 = y); an empty (0-row)
/// matrix means "not shown". The demonstration is required.
struct TrajectoryPanel {
  std::string title;
  Eigen::MatrixXd demonstration;  // T x 2, orange
  Eigen::MatrixXd unconstrained;  // T x 2 or empty: learned without the spec, light dashed blue
  Eigen::MatrixXd learned;        // T x 2 or empty: learned with the spec, blue
  std::vector<Disc> keep_out;     // avoid: red translucent discs
  std::vector<Eigen::Vector2d> visit;  // patrol: red points to visit
  std::optional<Bounds> y_bounds;      // steady: red dashed lines at lower/upper
  std::string note;                    // e.g. "G(norm(d(p)) <= 0.015)", bottom of panel
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;  // the panel's fixed range
};

struct OneShotFigureData {
  std::vector<TrajectoryPanel>
      panels;       // 1..8 panels; the paper has 4 (avoid, patrol, steady, slow)
  int columns = 2;  // panels per row, 1..8
  LegendPosition legend = LegendPosition::kBest;  // in every panel
  FigureOptions figure{520.0, 520.0};
};

/// Fig. 3. Throws base::InputError (naming "panel <i> '<title>'" and the series) for an empty
/// demonstration, a matrix without 2 columns, non-finite values or bad options; std::runtime_error
/// if `path` cannot be written.
void OneShotFigure(const OneShotFigureData& data, const std::string& path);

struct ElaborationFigureData {
  TrajectoryPanel panel;  // typically keep_out + visit + y_bounds together
  LegendPosition legend = LegendPosition::kOutsideRight;  // several constraints fill the panel
  FigureOptions figure{480.0, 340.0};
};

/// Fig. 5: one panel drawn like a Fig. 3 panel, with all its constraints. Throws as OneShotFigure.
void ElaborationFigure(const ElaborationFigureData& data, const std::string& path);

/// One loss curve over seeds: losses(s, e) is the loss of seed s after epoch e.
struct LossCurve {
  std::string label;           // e.g. "train-only", "adversarial"
  Eigen::MatrixXd losses;      // seeds x epochs
  std::optional<Color> color;  // default: blue, orange, green, purple by position
};

struct LossCurveFigureData {
  std::string title = "Test constraint loss";
  std::vector<LossCurve> curves;  // at least 1
  std::vector<double> epochs;     // empty: 1..E; else E increasing values
  bool log_y = true;              // losses span decades
  std::string y_label = "constraint loss";
  FigureOptions figure{420.0, 280.0};
};

/// Fig. 6: mean over seeds as a line, mean +- std as a band (with more than one seed; on a log
/// axis the band's lower edge is clipped at a tenth of the mean). Throws base::InputError
/// naming the curve for empty or mismatched data, non-finite values, or (log_y) a mean <= 0.
void LossCurveFigure(const LossCurveFigureData& data, const std::string& path);

/// A trajectory of poses: time (T) and pose (T x D).
struct PoseSeries {
  Eigen::VectorXd time;  // seconds or normalised time, T values
  Eigen::MatrixXd pose;  // T x D; rotations typically normalised to [-1, 1] as in the paper
};

struct PoseDimensionsFigureData {
  PoseSeries demonstration;  // required, orange
  PoseSeries learned;        // optional (pose with 0 rows = absent), blue
  PoseSeries unconstrained;  // optional, light dashed blue
  std::vector<std::string> names = {"x", "y", "z", "roll", "pitch", "yaw"};  // one per column
  std::string time_label = "t";
  FigureOptions figure{420.0, 560.0};
};

/// Fig. 8: one stacked panel per pose dimension sharing the time axis. Throws
/// base::InputError naming the series when the column count differs from names.size(), the
/// time and pose lengths differ, or values are not finite.
void PoseDimensionsFigure(const PoseDimensionsFigureData& data, const std::string& path);

/// Counts of one mode over seeds (each vector: one value per seed, all of the same length >= 1).
struct SpillMode {
  std::string name;  // e.g. "unconstrained", "constrained", "refined"
  std::vector<double> spilled;
  std::vector<double> poured;
  std::vector<double> in_cup;
};

struct SpillChartData {
  std::string title = "Pour task: where the balls ended";
  std::vector<SpillMode> modes;  // at least 1
  std::string y_label = "balls";
  FigureOptions figure{420.0, 280.0};
};

/// Grouped bars per mode (spilled red, poured green, left in cup grey): mean over seeds with a
/// std error bar and the mean printed above each bar. Throws base::InputError naming the
/// mode for empty, mismatched or non-finite counts.
void SpillChart(const SpillChartData& data, const std::string& path);

/// Mean and (population) standard deviation of each column of `samples` (rows = seeds).
void ColumnMeanStd(const Eigen::MatrixXd& samples, Eigen::VectorXd* mean, Eigen::VectorXd* std);

}  // namespace ltldmp::figures
