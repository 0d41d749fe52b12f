# A short one-shot elaboration for the main job (scripts/main.sh): Table I's setting with 2
# repeats instead of 20 (24 runs, a few seconds on two cores).
#   ltldmp run experiments/paper/quick_one_shot.yaml
name: quick_one_shot
description: Short Table I (one-shot elaboration), 4 specs x 3 modes x 2 repeats.
kind: two_d
settings:
  train_count: 1
  test_count: 0
  epochs: 200
  eta: 1
  gamma: 0.005
  spec_variant: paper
  log_every: 10
grid:
  task: [avoid, patrol, steady, slow]
  mode: [unconstrained, constrained, refined]
  seed: {from: 0, count: 2}
table:
  group_by: [task, mode]
  columns: [train_imitation, train_constraint_soft, train_constraint_exact, train_satisfied]
