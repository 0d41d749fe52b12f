# Paper Table III in physics: for pour and reach, 20 seeds; per seed a new scene and a scripted
# demonstration (pour: tips the cup early; reach: straight past the bowl), a network trained on
# that one demonstration, executed on the simulated PR-2 (IK + joint trajectory controller +
# MuJoCo) and, beside it, by floating hands that follow the plan exactly, so the table shows
# what the arm changes. Modes: demo (the demonstration itself), unconstrained, constrained,
# refined (constrained, then Ceres).
#   ltldmp run experiments/robot/table3_robot.yaml --jobs 2
# Specs (experiments/robot/robot_learning.cc DefaultSpec; learned space: metres, angles / pi):
#   pour  G((norm(p[0:2] - container[0:2]) > 0.06 | p[2] < container[2] + 0.15) -> p[3] <= 0.1)
#         & G(norm(p[0:2] - container[0:2]) < 0.2 -> p[2] >= container[2] + 0.12)
#         & G(norm(d(p[0:3])) <= 0.02) & G(abs(d(p[3])) <= 0.03)
#   reach G(norm(p[0:3] - bowl) >= 0.15) & F(norm(p[0:3] - green) <= 0.01)
name: table3_robot
description: Paper Table III on the simulated PR-2 and on floating hands, 2 tasks x 4 modes x 20 seeds x 2 carriers x 2 executions.
kind: robot
settings:
  epochs: 200
  learning_rate: 0.001
  eta: 1
  gamma: 0.005
  soft: mean
  log_every: 20
  # Refinement asks every order of the spec to hold by 1 cm (0.01 pi for angles). The margin is
  # not for tracking lag (the joint trajectory controller tracks within millimetres) but for the
  # optimiser: Ceres stops where the imitation loss balances a small LTL loss, so with margin
  # 1e-3 the refined plans keep exact losses of 0.003-0.006 (pour, 0 of 5 seeds satisfied) and
  # 0.0004-0.005 (reach, 2 of 5); with 0.01 every plan of those seeds satisfies its spec
  # (measured on seeds 0-4 with the PR-2).
  refine_margin: 0.01
  video_seeds: "0"   # files/<run>/episode.mp4 for every mode of seed 0
grid:
  task: [pour, reach]
  mode: [demo, unconstrained, constrained, refined]
  seed: {from: 0, count: 20}
  carrier: [pr2, floating_hands]
  # retimed (the default): the path re-timed within the arm's velocity and torque limits, as a
  # real robot stack does, and floating hands on the same timing; as_planned: the plan's own
  # 20 Hz timing, torques clamped at the limits (for comparison).
  execution: [retimed, as_planned]
table:
  group_by: [task, mode, carrier, execution]
  columns: [planned_imitation, planned_constraint_soft, planned_constraint_exact, executed_exact,
            executed_satisfied, balls_spilled, balls_in_container, balls_in_cup, bowl_distance_m,
            green_distance_m, visited, target_distance_m, tracking_error_m,
            tracking_error_mean_m, saturated_steps, peak_effort_ratio, duration_ratio,
            realtime_factor]
  reference:
    - {task: pour, mode: unconstrained, carrier: pr2, execution: retimed, planned_imitation: 0.0033, planned_constraint_soft: 0.0833}
    - {task: pour, mode: constrained, carrier: pr2, execution: retimed, planned_imitation: 0.0293, planned_constraint_soft: 0.0038}
    - {task: reach, mode: unconstrained, carrier: pr2, execution: retimed, planned_imitation: 0.0059, planned_constraint_soft: 0.1143}
    - {task: reach, mode: constrained, carrier: pr2, execution: retimed, planned_imitation: 0.0710, planned_constraint_soft: 0.0104}
