#pragma once
// The `ltldmp figures` subcommand: regenerates the paper's figures from our own results.
//   ltldmp figures FILE.yaml [--out DIR] [--jobs N]
// For every figure of the file (figures_config.h) it runs the figure's experiment into
// DIR/results/<experiment name>/ (resuming: runs finished before are kept, so a second call
// only draws), then writes DIR/<figure name>.<format> for each format.

#include <vector>

#include "experiments/command.h"
#include "experiments/runner/experiment_kind.h"

namespace CLI {
class App;
}  // namespace CLI

namespace ltldmp::experiments::figures {

/// Registers `figures` on `app`; `kinds` are the experiment kinds the figures' experiments may
/// use, and must outlive the parse and the run.
void AddFiguresCommand(CLI::App& app, CommandRunner* runner,
                       const std::vector<runner::ExperimentKind>* kinds);

}  // namespace ltldmp::experiments::figures
