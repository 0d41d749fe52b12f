#include "experiments/figures/figures_command.h"

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>

#include "experiments/figures/figures_config.h"
#include "experiments/figures/results_folder.h"
#include "experiments/runner/config.h"
#include "experiments/runner/config_error.h"
#include "experiments/runner/run_command.h"
#include "render/figures/figures.h"

namespace ltldmp::experiments::figures {
namespace {

namespace fs = std::filesystem;
using runner::ConfigError;

struct FiguresArgs {
  std::string file;
  std::string out_dir = "results/figures";
  int jobs = 1;
};

// One row of `results` for the filters, or a ConfigError naming the figure and the filters.
int SelectOne(const ResultsFolder& results, const std::map<std::string, std::string>& filters,
              const FigureEntry& entry) {
  const std::vector<int> rows = results.Select(filters);
  if (rows.empty()) {
    std::string text;
    for (const auto& [column, value] : filters) text += " " + column + "=" + value;
    throw ConfigError(entry.where + ": figure '" + entry.name + "': no finished run with" + text +
                      " in " + results.dir().string());
  }
  return rows.front();
}

std::map<std::string, std::string> With(std::map<std::string, std::string> filters,
                                        const std::string& column, const std::string& value) {
  filters[column] = value;
  return filters;
}

// The 2-D motion pair of a two_d run's first training scene, and that scene's inputs.
struct TwoDScene {
  Eigen::MatrixXd demonstration, learned;  // T x 2
  Eigen::VectorXd inputs;                  // start, goal, o1, o2, o3 (x, y each)
};

TwoDScene ReadTwoDScene(const ResultsFolder& results, int row) {
  const fs::path dir = results.FilesDir(row);
  const std::map<std::string, std::string> first = {{"set", "train"}, {"scene", "0"}};
  const Eigen::MatrixXd motion = ReadCsvColumns(
      dir / "trajectories.csv", {"demo_x", "demo_y", "learned_x", "learned_y"}, first);
  const Eigen::MatrixXd scene = ReadCsvColumns(
      dir / "scenes.csv",
      {"start_x", "start_y", "goal_x", "goal_y", "o1_x", "o1_y", "o2_x", "o2_y", "o3_x", "o3_y"},
      first);
  if (motion.rows() < 2 || scene.rows() != 1) {
    throw ConfigError(dir.string() + ": expected the saved train scene 0 (run with save_scenes >= 1)");
  }
  return {motion.leftCols(2), motion.rightCols(2), scene.row(0).transpose()};
}

// Draws the constraint of `task` (paper's formulas) into a panel.
void DrawConstraint(const std::string& task, const std::string& variant,
                    const Eigen::VectorXd& inputs, ltldmp::figures::TrajectoryPanel* panel) {
  const Eigen::Vector2d o2 = inputs.segment<2>(6), o3 = inputs.segment<2>(8);
  if (task == "avoid") {
    // Paper: norm(p - o2)^2 >= 0.1 (radius sqrt 0.1); authors' code: norm(p - o2) > 0.1.
    panel->keep_out.push_back({o2, variant == "authors" ? 0.1 : std::sqrt(0.1)});
  } else if (task == "patrol") {
    panel->visit = {o2, o3};
  } else if (task == "steady") {
    panel->y_bounds = ltldmp::figures::Bounds{0.25, 0.75};
  } else if (task == "slow") {
    panel->note = variant == "authors" ? "G(norm(d(p)) < 0.01)" : "G(norm(d(p)) <= 0.015)";
  }
}

ltldmp::figures::TrajectoryPanel TwoDPanel(const ResultsFolder& results,
                                           const std::map<std::string, std::string>& filters,
                                           const FigureEntry& entry, const std::string& title) {
  ltldmp::figures::TrajectoryPanel panel;
  panel.title = title;
  const int learned_row = SelectOne(results, With(filters, "mode", entry.learned_mode), entry);
  const TwoDScene learned = ReadTwoDScene(results, learned_row);
  panel.demonstration = learned.demonstration;
  panel.learned = learned.learned;
  const std::vector<int> unconstrained = results.Select(With(filters, "mode", "unconstrained"));
  if (!unconstrained.empty()) panel.unconstrained = ReadTwoDScene(results, unconstrained[0]).learned;
  return panel;
}

void DrawOneShot(const ResultsFolder& results, const FigureEntry& entry, const fs::path& out) {
  ltldmp::figures::OneShotFigureData data;
  for (const std::string task : {"avoid", "patrol", "steady", "slow"}) {
    const std::map<std::string, std::string> filters = {{"task", task},
                                                        {"seed", std::to_string(entry.seed)}};
    ltldmp::figures::TrajectoryPanel panel = TwoDPanel(results, filters, entry, task);
    const int row = SelectOne(results, With(filters, "mode", entry.learned_mode), entry);
    DrawConstraint(task, results.Value(row, "spec_variant"), ReadTwoDScene(results, row).inputs,
                   &panel);
    data.panels.push_back(std::move(panel));
  }
  ltldmp::figures::OneShotFigure(data, out.string());
}

void DrawElaboration(const ResultsFolder& results, const FigureEntry& entry, const fs::path& out) {
  const std::map<std::string, std::string> filters = {{"seed", std::to_string(entry.seed)}};
  ltldmp::figures::ElaborationFigureData data;
  data.panel = TwoDPanel(results, filters, entry,
                         entry.title.empty() ? "elaborated demonstration" : entry.title);
  const int row = SelectOne(results, With(filters, "mode", entry.learned_mode), entry);
  const Eigen::VectorXd inputs = ReadTwoDScene(results, row).inputs;
  auto object = [&](const std::string& name) -> Eigen::Vector2d {
    const int index = name == "start" ? 0 : name == "goal" ? 1 : 2 + (name[1] - '1');
    return inputs.segment<2>(2 * index);
  };
  for (const std::string& text : entry.draw) {
    const DrawItem item = *ParseDrawItem(text);  // checked when the file was read
    switch (item.kind) {
      case DrawItem::kAvoid: data.panel.keep_out.push_back({object(item.object), item.a}); break;
      case DrawItem::kPatrol: data.panel.visit.push_back(object(item.object)); break;
      case DrawItem::kSteady: data.panel.y_bounds = ltldmp::figures::Bounds{item.a, item.b}; break;
    }
  }
  ltldmp::figures::ElaborationFigure(data, out.string());
}

void DrawLossCurve(const ResultsFolder& results, const FigureEntry& entry, const fs::path& out) {
  ltldmp::figures::LossCurveFigureData data;
  data.title = entry.title.empty() ? entry.metric + " (" + entry.task + ")" : entry.title;
  data.y_label = entry.metric;
  for (const std::string& mode : entry.modes) {
    const std::vector<int> rows = results.Select({{"task", entry.task}, {"mode", mode}});
    if (rows.empty()) {
      throw ConfigError(entry.where + ": figure '" + entry.name + "': no finished run with task=" +
                        entry.task + " mode=" + mode + " in " + results.dir().string());
    }
    ltldmp::figures::LossCurve curve;
    curve.label = mode;
    for (size_t s = 0; s < rows.size(); ++s) {
      const Eigen::MatrixXd log = ReadCsvColumns(results.LogFile(rows[s]), {"epoch", entry.metric});
      if (s == 0) {
        curve.losses.resize(static_cast<Eigen::Index>(rows.size()), log.rows());
        if (data.epochs.empty()) {
          data.epochs.assign(log.col(0).data(), log.col(0).data() + log.rows());
        }
      }
      if (log.rows() != curve.losses.cols()) {
        throw ConfigError(results.LogFile(rows[s]).string() + ": expected " +
                          std::to_string(curve.losses.cols()) + " logged epochs like the other seeds");
      }
      curve.losses.row(static_cast<Eigen::Index>(s)) = log.col(1).transpose();
    }
    data.curves.push_back(std::move(curve));
  }
  ltldmp::figures::LossCurveFigure(data, out.string());
}

// A robot run's pose file (t, x, y, z, roll, pitch, yaw) with angles divided by pi, as in the
// paper's Fig. 8.
ltldmp::figures::PoseSeries ReadPoses(const fs::path& file) {
  const Eigen::MatrixXd values =
      ReadCsvColumns(file, {"t", "x", "y", "z", "roll", "pitch", "yaw"});
  ltldmp::figures::PoseSeries series;
  series.time = values.col(0);
  series.pose = values.rightCols(6);
  series.pose.rightCols(3) /= M_PI;
  return series;
}

void DrawPoseDimensions(const ResultsFolder& results, const FigureEntry& entry,
                        const fs::path& out) {
  const std::map<std::string, std::string> filters = {{"task", entry.task},
                                                      {"seed", std::to_string(entry.seed)}};
  const int row = SelectOne(results, With(filters, "mode", entry.learned_mode), entry);
  ltldmp::figures::PoseDimensionsFigureData data;
  data.demonstration = ReadPoses(results.FilesDir(row) / "demonstration.csv");
  data.learned = ReadPoses(results.FilesDir(row) / "planned.csv");
  const std::vector<int> unconstrained = results.Select(With(filters, "mode", "unconstrained"));
  if (!unconstrained.empty()) {
    data.unconstrained = ReadPoses(results.FilesDir(unconstrained[0]) / "planned.csv");
  }
  data.names = {"x (m)", "y (m)", "z (m)", "roll / pi", "pitch / pi", "yaw / pi"};
  data.time_label = "t (s)";
  ltldmp::figures::PoseDimensionsFigure(data, out.string());
}

void DrawSpillChart(const ResultsFolder& results, const FigureEntry& entry, const fs::path& out) {
  ltldmp::figures::SpillChartData data;
  if (!entry.title.empty()) data.title = entry.title;
  for (const std::string& mode : entry.modes) {
    std::map<std::string, std::string> filters = {{"mode", mode}};
    if (!entry.task.empty()) filters["task"] = entry.task;
    const std::vector<int> rows = results.Select(filters);
    if (rows.empty()) {
      throw ConfigError(entry.where + ": figure '" + entry.name + "': no finished run with mode=" +
                        mode + " in " + results.dir().string());
    }
    ltldmp::figures::SpillMode bars;
    bars.name = mode;
    for (int row : rows) {
      bars.spilled.push_back(results.Number(row, "balls_spilled"));
      bars.poured.push_back(results.Number(row, "balls_in_container"));
      bars.in_cup.push_back(results.Number(row, "balls_in_cup"));
    }
    data.modes.push_back(std::move(bars));
  }
  ltldmp::figures::SpillChart(data, out.string());
}

int RunFigures(const FiguresArgs& args, const std::vector<runner::ExperimentKind>& kinds,
               std::ostream& out, std::ostream& err) {
  FiguresConfig config;
  try {
    config = LoadFiguresConfig(args.file);
  } catch (const ConfigError& e) {
    return ReportError(err, e);
  }
  const fs::path out_dir = args.out_dir;
  std::map<std::string, fs::path> done;  // experiment file -> results folder
  for (const FigureEntry& entry : config.figures) {
    const std::string key = fs::weakly_canonical(entry.experiment).string();
    if (done.count(key) == 0) {
      runner::ExperimentConfig experiment;
      try {
        experiment = runner::LoadExperimentConfig(entry.experiment, kinds);
      } catch (const std::exception& e) {
        return ReportError(err, e);
      }
      const fs::path results_dir = out_dir / "results" / experiment.name;
      err << "== " << entry.experiment.string() << " -> " << results_dir.string() << "\n";
      runner::RunArgs run;
      run.experiment_file = entry.experiment.string();
      run.out_dir = results_dir.string();
      run.jobs = args.jobs;
      std::ostringstream table;  // the sweep's table is in its folder; keep stdout for figures
      runner::ProgressReporter::Options progress;
      progress.terminal = ::isatty(STDERR_FILENO) != 0;
      const int code = runner::RunExperiment(run, kinds, table, err, progress);
      if (code != kExitSuccess) return code;
      done[key] = results_dir;
    }
    try {
      const ResultsFolder results(done[key]);
      for (const std::string& format : config.formats) {
        const fs::path file = out_dir / (entry.name + "." + format);
        switch (entry.type) {
          case FigureType::kOneShot: DrawOneShot(results, entry, file); break;
          case FigureType::kElaboration: DrawElaboration(results, entry, file); break;
          case FigureType::kLossCurve: DrawLossCurve(results, entry, file); break;
          case FigureType::kPoseDimensions: DrawPoseDimensions(results, entry, file); break;
          case FigureType::kSpillChart: DrawSpillChart(results, entry, file); break;
        }
        out << file.string() << "\n";
      }
    } catch (const std::exception& e) {
      err << "error: figure '" << entry.name << "': " << e.what() << "\n";
      return kExitInputError;
    }
  }
  return kExitSuccess;
}

}  // namespace

void AddFiguresCommand(CLI::App& app, CommandRunner* runner,
                       const std::vector<runner::ExperimentKind>* kinds) {
  auto args = std::make_shared<FiguresArgs>();
  CLI::App* command = app.add_subcommand(
      "figures",
      "Regenerate figures from our own results: run each figure's experiment (resuming) and draw "
      "it as PNG/SVG/PDF.");
  command->add_option("file", args->file, "figures file (YAML)")->required();
  command->add_option("--out", args->out_dir, "output folder (figures and their results)")
      ->capture_default_str();
  command->add_option("--jobs", args->jobs, "runs in parallel")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->callback([args, runner, kinds] {
    *runner = [args, kinds](std::ostream& out, std::ostream& err) {
      return RunFigures(*args, *kinds, out, err);
    };
  });
}

}  // namespace ltldmp::experiments::figures
