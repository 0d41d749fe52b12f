# Paper Table I: one-shot elaboration of a single demonstration (section IV-A).
#   ltldmp run experiments/paper/table1_one_shot.yaml
# Per task and repeat (seed): one generated demonstration, a fresh network trained on it for
# 200 epochs (Adam 1e-3, eta 1, gamma 0.005: the paper's settings), unconstrained (imitation
# only), constrained (imitation + eta * constraint) and refined (constrained followed by Ceres
# refinement of the scene's DMP weights). Specifications: the paper's formulas
# (spec_variant: paper), the authors' `mean` soft-max normalisation (soft: mean), the paper's
# squared imitation loss (eq. 4). Ld = train_imitation, Lc = train_constraint_soft.
name: table1_one_shot
description: Paper Table I, one-shot 2-D elaboration, 4 specs x 3 modes x 20 repeats.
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
