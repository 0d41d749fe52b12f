# The PR-2 tasks with every constraint semantics side by side (docs/ltl.md, "Robustness
# semantics"): the settings of table3_robot.yaml, constrained and refined on the PR-2 with
# retimed execution, `semantics` and the training `margin` in the grid (refinement asks every
# semantics for refine_margin 0.01, in its units). planned_satisfied / executed_satisfied are
# the Boolean verdicts of the planned and the executed tool paths, the same for every semantics;
# planned_constraint_soft is each semantics' own loss.
#   ltldmp run experiments/robot/semantics_robot.yaml --jobs 2
name: semantics_robot
description: Pour and reach on the PR-2 per semantics, 2 tasks x 2 modes x 6 semantics x 2 margins x 5 seeds.
kind: robot
settings:
  epochs: 200
  learning_rate: 0.001
  eta: 1
  gamma: 0.005
  soft: mean
  log_every: 20
  refine_margin: 0.01
  carrier: pr2
  execution: retimed
grid:
  task: [pour, reach]
  mode: [constrained, refined]
  semantics: [loss, classical, lse, agm, dgmsr, cumulative]
  margin: [0, 0.01]
  seed: {from: 0, count: 5}
table:
  group_by: [task, mode, semantics, margin]
  columns: [planned_satisfied, executed_satisfied, planned_constraint_exact, planned_imitation,
            balls_spilled, balls_in_container, bowl_distance_m, green_distance_m]
