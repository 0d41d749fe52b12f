#pragma once
// The experiment kind `robot` for `ltldmp run`: one PR-2 run (RunRobot) from YAML settings —
// the scene file, task, mode, seed and the shared learning settings — with the planned and the
// executed motion's losses and the physical outcome as CSV columns, and the demonstration, the
// planned and the executed trajectories as files of the run.

#include "experiments/runner/experiment_kind.h"

namespace ltldmp::experiments::robot {

runner::ExperimentKind RobotKind();

}  // namespace ltldmp::experiments::robot
