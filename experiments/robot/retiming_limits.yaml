# How the retiming's two free choices were made (docs/retiming.md): the share eta of each
# motor's effort limit the retimed feed-forward may use (effort_fraction; the rest is the PID's
# headroom for tracking errors) and whether the PR-2 MoveIt configuration's joint acceleration
# limits are added (acceleration_limits). The constrained and refined pours and the refined
# reach of Table III (seeds 0-9, the PR-2), the modes whose plans ask the most of the motors.
#   ltldmp run experiments/robot/retiming_limits.yaml --jobs 2
name: retiming_limits
description: Retimed PR-2 execution under effort fractions 0.6 / 0.8 / 0.95 and with and without the PR-2 MoveIt acceleration limits.
kind: robot
settings:
  carrier: pr2
  execution: retimed
  epochs: 200
  learning_rate: 0.001
  eta: 1
  gamma: 0.005
  soft: mean
  log_every: 50
  refine_margin: 0.01
grid:
  task: [pour, reach]
  mode: [constrained, refined]
  seed: {from: 0, count: 10}
  effort_fraction: [0.6, 0.8, 0.95]
  acceleration_limits: [none, pr2_moveit]
table:
  group_by: [task, mode, effort_fraction, acceleration_limits]
  columns: [executed_satisfied, balls_spilled, balls_in_container, bowl_distance_m, visited,
            tracking_error_m, tracking_error_mean_m, saturated_steps, peak_effort_ratio,
            duration_ratio]
