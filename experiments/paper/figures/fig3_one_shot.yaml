# The runs behind Fig. 3: one demonstration per spec, learned without and with the spec, the
# first scene's motions saved for drawing (save_scenes: 1). Table I's settings.
name: fig3_one_shot
description: One-shot motions of the four 2-D specs, unconstrained and constrained (Fig. 3).
kind: two_d
settings:
  train_count: 1
  test_count: 0
  epochs: 200
  eta: 1
  gamma: 0.005
  spec_variant: paper
  log_every: 50
  save_scenes: 1
grid:
  task: [avoid, patrol, steady, slow]
  mode: [unconstrained, train]
  seed: [0]
table:
  group_by: [task, mode]
  columns: [train_imitation, train_constraint_soft, train_constraint_exact, train_satisfied]
