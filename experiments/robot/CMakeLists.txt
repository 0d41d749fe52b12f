# experiments/robot/: the PR-2 experiments (issue 4); sources join ltldmp_experiments.
