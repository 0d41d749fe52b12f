# Table I with every constraint semantics side by side (docs/ltl.md, "Robustness semantics").
#   ltldmp run experiments/paper/table1_semantics.yaml
# The settings of table1_one_shot.yaml (one demonstration, 200 epochs, Adam 1e-3, eta 1, the
# paper's formulas), constrained and refined, with `semantics` and `margin` in the grid: the
# loss semantics is the paper's; the signed ones train the hinge max(0, margin - rho) of their
# robustness, and refinement asks rho >= refine_margin (1e-4, the default). train_satisfied
# and train_constraint_exact are the same Boolean verdict and exact loss for every semantics,
# so they compare across rows; train_constraint_soft is each semantics' own loss and does not.
name: table1_semantics
description: Table I per semantics, 4 specs x 2 modes x 6 semantics x 2 margins x 10 repeats.
kind: two_d
settings:
  train_count: 1
  test_count: 0
  epochs: 200
  learning_rate: 0.001
  eta: 1
  gamma: 0.005
  soft: mean
  imitation: squared
  spec_variant: paper
  hidden: "256,256"
  log_every: 10
grid:
  task: [avoid, patrol, steady, slow]
  mode: [constrained, refined]
  semantics: [loss, classical, lse, agm, dgmsr, cumulative]
  margin: [0, 0.01]
  seed: {from: 0, count: 10}
table:
  group_by: [task, mode, semantics, margin]
  columns: [train_satisfied, train_constraint_exact, train_imitation]
