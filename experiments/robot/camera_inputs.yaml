# The network's object inputs from the PR-2 head camera (colour + depth, as the paper took them
# from the real robot's RGB-D camera) against the simulator's ground truth, constrained mode.
#   ltldmp run experiments/robot/camera_inputs.yaml --jobs 2
name: camera_inputs
description: Camera-estimated vs ground-truth object inputs, pour and reach, 5 seeds.
kind: robot
settings:
  mode: constrained
  epochs: 200
  log_every: 50
  save_trajectories: false
grid:
  task: [pour, reach]
  inputs: [ground_truth, camera]
  seed: {from: 0, count: 5}
table:
  group_by: [task, inputs]
  columns: [perception_error_m, planned_constraint_soft, executed_satisfied, balls_spilled,
            balls_in_container, bowl_distance_m, green_distance_m, visited, target_distance_m]
