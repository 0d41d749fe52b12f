# Paper Table I in the setting of the authors' code, which the paper's numbers appear to come
# from (docs/specs.md): avoid G(norm(p - o2) > 0.1) and slow G(norm(d(p)) < 0.01)
# (spec_variant: authors), mean-distance imitation loss, 1024 hidden units, 300 epochs, eta 1.
#   ltldmp run experiments/paper/table1_one_shot_authors.yaml
name: table1_one_shot_authors
description: Paper Table I in the authors' code's setting (authors' specs, mean-distance imitation, 1024 hidden units, 300 epochs).
kind: two_d
settings:
  train_count: 1
  test_count: 0
  epochs: 300
  learning_rate: 0.001
  eta: 1
  gamma: 0.005
  soft: mean
  imitation: mean_distance
  spec_variant: authors
  hidden: "1024,1024"
  log_every: 10
grid:
  task: [avoid, patrol, steady, slow]
  mode: [unconstrained, constrained, refined]
  seed: {from: 0, count: 20}
table:
  group_by: [task, mode]
  columns: [train_imitation, train_constraint_soft, train_constraint_exact, train_satisfied]
  reference:
    - {task: avoid, mode: unconstrained, train_imitation: 0.0046, train_constraint_soft: 0.0695}
    - {task: avoid, mode: constrained, train_imitation: 0.0127, train_constraint_soft: 0.0003}
    - {task: patrol, mode: unconstrained, train_imitation: 0.0035, train_constraint_soft: 0.1257}
    - {task: patrol, mode: constrained, train_imitation: 0.0228, train_constraint_soft: 0.0228}
    - {task: steady, mode: unconstrained, train_imitation: 0.0048, train_constraint_soft: 0.0272}
    - {task: steady, mode: constrained, train_imitation: 0.0079, train_constraint_soft: 0.0002}
    - {task: slow, mode: unconstrained, train_imitation: 0.0040, train_constraint_soft: 0.0098}
    - {task: slow, mode: constrained, train_imitation: 0.0045, train_constraint_soft: 0.0090}
