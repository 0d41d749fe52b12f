# The run behind Fig. 5: one steady-task demonstration (a wobbling curve) elaborated with three
# specifications at once: keep 0.1 away from its attractor point o1, which the curve passes
# through; visit the point o2; keep p_y within [0.25, 0.75]. Refinement makes the one scene
# satisfy the combination exactly.
name: fig5_elaboration
description: One demonstration elaborated with avoid + patrol + steady at once (Fig. 5).
kind: two_d
settings:
  task: steady
  train_count: 1
  epochs: 200
  eta: 1
  gamma: 0.005
  log_every: 50
  save_scenes: 1
  spec: "G(norm(p - o1) >= 0.1) & F(norm(p - o2) <= 0.01) & G(p[1] >= 0.25 & p[1] <= 0.75)"
grid:
  mode: [unconstrained, refine]
  seed: [0]
table:
  group_by: [mode]
  columns: [train_imitation, train_constraint_soft, train_constraint_exact, train_satisfied]
