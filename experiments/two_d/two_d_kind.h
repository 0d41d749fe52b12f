#pragma once
// The experiment kind `two_d` for `ltldmp run`: one run of the paper's 2-D experiments
// (RunTwoD) from YAML settings, with its metrics and per-epoch log as CSV columns.

#include "experiments/runner/experiment_kind.h"

namespace ltldmp::experiments {

runner::ExperimentKind TwoDKind();

}  // namespace ltldmp::experiments
