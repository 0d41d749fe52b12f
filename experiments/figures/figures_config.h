#pragma once
// The figures file read by `ltldmp figures FILE.yaml`: which figures to draw, from which
// experiment's results, in which formats. Each figure names an experiment file (a normal
// `ltldmp run` file); the command runs it first (resuming: finished runs are kept) and draws
// from its results folder, so a fresh clone regenerates every figure with one command.
//
//   name: paper_figures
//   formats: [png, svg]          # any of png, svg, pdf
//   figures:
//     - name: fig3_one_shot      # output file stem
//       type: one_shot           # one_shot | elaboration | loss_curve | pose_dimensions |
//                                # spill_chart
//       experiment: figures/fig3_one_shot.yaml   # relative to this file's folder
//       seed: 0                  # which run (one_shot, elaboration, pose_dimensions)
//       learned_mode: constrained  # mode drawn as "learned" (one_shot, elaboration, pose_dims.)
//       task: avoid              # loss_curve, pose_dimensions
//       metric: test_constraint_soft   # loss_curve: a column of the runs' epoch logs
//       modes: [train, adversarial]    # loss_curve, spill_chart: one curve / bar group each
//       draw: ["avoid:o1:0.1", "patrol:o2", "steady:0.25:0.75"]  # elaboration: constraints
//                                # to draw (keep-out disc, point to visit, band of p_y)
//       title: "..."             # optional
// Unknown keys, a missing key a type needs and bad values are errors with file:line:col.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace ltldmp::experiments::figures {

enum class FigureType { kOneShot, kElaboration, kLossCurve, kPoseDimensions, kSpillChart };

struct FigureEntry {
  std::string name;
  FigureType type = FigureType::kOneShot;
  std::filesystem::path experiment;  // resolved against the figures file's folder
  int seed = 0;
  std::string learned_mode = "constrained";
  std::string task;
  std::string metric = "test_constraint_soft";
  std::vector<std::string> modes;
  std::vector<std::string> draw;
  std::string title;
  std::string where;  // "file:line:col" of the entry, for messages about its data
};

/// One constraint drawn on an elaboration figure, parsed from "avoid:<object>:<radius>",
/// "patrol:<object>" or "steady:<low>:<high>" (objects start, goal, o1, o2, o3).
struct DrawItem {
  enum Kind { kAvoid, kPatrol, kSteady } kind = kAvoid;
  std::string object;
  double a = 0, b = 0;  // avoid: radius a; steady: a <= p_y <= b
};
std::optional<DrawItem> ParseDrawItem(const std::string& text);

struct FiguresConfig {
  std::string name;
  std::vector<std::string> formats = {"png", "svg"};
  std::vector<FigureEntry> figures;
};

/// Parses a figures file's text; `file` is used in messages and to resolve experiment paths.
/// Throws runner::ConfigError("<file>:<line>:<col>: <what>: expected ..., got ...").
FiguresConfig ParseFiguresConfig(const std::string& text, const std::filesystem::path& file);

/// Reads and parses a figures file. Throws runner::ConfigError (also for an unreadable file).
FiguresConfig LoadFiguresConfig(const std::filesystem::path& file);

}  // namespace ltldmp::experiments::figures
