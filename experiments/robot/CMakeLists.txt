# experiments/robot/: the PR-2 experiments (issue 4); sources join ltldmp_experiments.
target_sources(ltldmp_experiments PRIVATE
  robot_learning.cc
)
