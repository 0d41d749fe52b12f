# Why slow stays below 90% satisfied in table2_semantics.yaml: the speed limit
# G(norm(d(p)) <= 0.015) leaves little room (start and goal 1.13-1.41 apart over 99 steps:
# a mean speed of 0.0114-0.0143 per sample, so the peak may exceed the mean by 5-31% at most)
# and the demonstrations move fastest in the middle, which the imitation term pulls toward.
# This grid raises the constraint weight eta to see whether the generalised network can meet
# the limit at all, and at what imitation cost.
#   ltldmp run experiments/paper/table2_semantics_limits.yaml
name: table2_semantics_limits
description: The slow spec on unseen scenes per semantics and constraint weight eta, 3 seeds.
kind: two_d
settings:
  task: slow
  mode: adversarial
  train_count: 100
  test_count: 20
  epochs: 200
  batch_size: 32
  learning_rate: 0.001
  gamma: 0.005
  soft: mean
  imitation: squared
  spec_variant: paper
  epsilon: 0.01
  iterations: 10
  adversary: pgd
  hidden: "256,256"
  log_every: 20
  margin: 0.001
grid:
  semantics: [loss, classical, lse]
  eta: [1, 10, 100]
  seed: {from: 0, count: 3}
table:
  group_by: [semantics, eta]
  columns: [test_satisfied, test_constraint_exact, test_imitation, train_satisfied]
