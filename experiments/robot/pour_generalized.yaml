# Generalisation of the pour in physics (the paper never measured this): train on 50 seeded
# scenes with their scripted (early-tipping) demonstrations, execute on 20 unseen scenes;
# train-only vs adversarial. Metrics are means over the 20 executed scenes.
#   ltldmp run experiments/robot/pour_generalized.yaml --jobs 2
name: pour_generalized
description: Pour on 20 unseen scenes after training on 50, train-only vs adversarial.
kind: robot
settings:
  task: pour
  train_scenes: 50
  test_scenes: 20
  epochs: 200
  batch_size: 32
  eta: 1
  gamma: 0.005
  epsilon: 0.01
  iterations: 10
  log_every: 10
  save_trajectories: false
grid:
  mode: [unconstrained, constrained, adversarial]
  seed: {from: 0, count: 3}
table:
  group_by: [mode]
  columns: [balls_spilled, balls_in_container, balls_in_cup, planned_constraint_soft, planned_constraint_exact,
            planned_satisfied, executed_satisfied, planned_imitation]
