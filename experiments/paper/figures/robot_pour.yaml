# The runs behind Fig. 8 (the six pose dimensions of the pour, demonstration vs learned) and the
# spill chart: the pour of table3_robot.yaml on its first 5 seeds.
name: robot_pour
description: Simulated pours (5 seeds) for Fig. 8 and the spill chart.
kind: robot
settings:
  task: pour
  epochs: 200
  log_every: 50
  refine_margin: 0.01
grid:
  mode: [demo, unconstrained, constrained, refined]
  seed: {from: 0, count: 5}
table:
  group_by: [mode]
  columns: [balls_spilled, balls_in_container, balls_in_cup, planned_imitation,
            planned_constraint_soft, executed_satisfied]
