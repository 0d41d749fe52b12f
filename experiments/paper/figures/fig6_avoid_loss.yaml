# The runs behind Fig. 6: Table II's avoid setting (100 train / 20 test scenes), train-only vs
# adversarial over 5 seeds, the test constraint loss logged every 5 epochs.
name: fig6_avoid_loss
description: Test constraint loss per epoch for avoid, train-only vs adversarial (Fig. 6).
kind: two_d
settings:
  task: avoid
  train_count: 100
  test_count: 20
  epochs: 200
  batch_size: 32
  eta: 1
  gamma: 0.005
  epsilon: 0.01
  iterations: 10
  log_every: 5
grid:
  mode: [train, adversarial]
  seed: {from: 0, count: 5}
table:
  group_by: [mode]
  columns: [test_constraint_soft, test_constraint_exact, test_satisfied]
