# Do AGM and D-GMSR train when their constraint term is weighted up? In table2_semantics.yaml
# (eta 1) they leave avoid at 0% / 55% satisfied: their means give each violated sample about
# 1/n of the gradient that a minimum gives the worst one. This grid raises eta (and, for AGM,
# shrinks the atom scale, which multiplies its robustness) on the two specs that other
# semantics satisfy on >= 90% of unseen scenes.
#   ltldmp run experiments/paper/table2_semantics_means.yaml
name: table2_semantics_means
description: AGM and D-GMSR on avoid and steady with larger eta, adversarial, margin 0.01, 3 seeds.
kind: two_d
settings:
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
  margin: 0.01
grid:
  task: [avoid, steady]
  semantics: [agm, dgmsr]
  eta: [10, 100]
  seed: {from: 0, count: 3}
table:
  group_by: [task, semantics, eta]
  columns: [test_satisfied, test_constraint_exact, test_imitation, train_satisfied]
