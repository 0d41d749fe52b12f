# Table II with every constraint semantics side by side (docs/ltl.md, "Robustness semantics").
#   ltldmp run experiments/paper/table2_semantics.yaml
# The settings of table2_generalized.yaml (100 training demonstrations, 20 unseen test scenes,
# 200 epochs, batch 32), constrained (the paper's train-only) and adversarial (PGD, epsilon 0.01,
# 10 steps), with `semantics` and `margin` in the grid. test_satisfied (share of unseen test
# scenes whose motion satisfies the spec) and test_constraint_exact are the same measure for
# every semantics; test_constraint_soft is each semantics' own training loss.
name: table2_semantics
description: Table II per semantics, 4 specs x 2 modes x 6 semantics x 2 margins x 3 seeds.
kind: two_d
settings:
  train_count: 100
  test_count: 20
  epochs: 200
  batch_size: 32
  learning_rate: 0.001
  eta: 1
  gamma: 0.005
  soft: mean
  imitation: squared
  spec_variant: paper
  epsilon: 0.01
  iterations: 10
  adversary: pgd
  hidden: "256,256"
  log_every: 20
grid:
  task: [avoid, patrol, steady, slow]
  mode: [constrained, adversarial]
  semantics: [loss, classical, lse, agm, dgmsr, cumulative]
  margin: [0, 0.01]
  seed: {from: 0, count: 3}
table:
  group_by: [task, mode, semantics, margin]
  columns: [test_satisfied, test_constraint_exact, test_imitation, train_satisfied]
