# Paper Table II: generalisation to unseen scenes (section IV-B).
#   ltldmp run experiments/paper/table2_generalized.yaml
# Per task and seed: 100 generated training demonstrations and 20 unseen test scenes, batch
# 32, 200 epochs, Adam 1e-3, eta 1, gamma 0.005; modes unconstrained, constrained (the paper's
# train-only) and adversarial (epsilon 0.01, 10 real projected-gradient steps per batch;
# `adversary: random`
# is the authors' code's single uniform draw). The table reports the test set: Lc =
# test_constraint_soft (the paper's number), plus the exact loss and the share of test scenes
# whose motion satisfies the specification, which the paper does not report.
name: table2_generalized
description: Paper Table II, 4 specs x 3 modes x 5 seeds, 100 train / 20 test scenes.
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
  log_every: 5
grid:
  task: [avoid, patrol, steady, slow]
  mode: [unconstrained, constrained, adversarial]
  seed: {from: 0, count: 5}
table:
  group_by: [task, mode]
  columns: [test_constraint_soft, test_constraint_exact, test_satisfied, test_imitation]
  reference:
    - {task: avoid, mode: unconstrained, test_constraint_soft: 0.0605}
    - {task: avoid, mode: constrained, test_constraint_soft: 0.0272}
    - {task: avoid, mode: adversarial, test_constraint_soft: 0.0192}
    - {task: patrol, mode: unconstrained, test_constraint_soft: 0.1390}
    - {task: patrol, mode: constrained, test_constraint_soft: 0.0413}
    - {task: patrol, mode: adversarial, test_constraint_soft: 0.0369}
    - {task: steady, mode: unconstrained, test_constraint_soft: 0.0286}
    - {task: steady, mode: constrained, test_constraint_soft: 0.0022}
    - {task: steady, mode: adversarial, test_constraint_soft: 0.0002}
    - {task: slow, mode: unconstrained, test_constraint_soft: 0.0089}
    - {task: slow, mode: constrained, test_constraint_soft: 0.0070}
    - {task: slow, mode: adversarial, test_constraint_soft: 0.0069}
