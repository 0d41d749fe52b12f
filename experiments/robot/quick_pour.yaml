# The main job's simulated pour: one scene (seed 0), the early-tipping demonstration executed
# as it is, and networks trained on it without and with the spec, all on the simulated PR-2,
# each with a video (files/<run>/). scripts/main.sh runs it through quick_pour_figures.yaml,
# which also draws its figures; on its own:
#   ltldmp run experiments/robot/quick_pour.yaml
name: quick_pour
description: One simulated pour, demo vs unconstrained vs constrained, with spill counts.
kind: robot
settings:
  task: pour
  seed: 0
  epochs: 200
  log_every: 50
  video_seeds: "0"
grid:
  mode: [demo, unconstrained, constrained]
table:
  group_by: [mode]
  columns: [balls_spilled, balls_in_container, balls_in_cup, planned_imitation, planned_constraint_soft,
            executed_satisfied, tracking_error_m]
