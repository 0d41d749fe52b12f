# The reach scene (read by experiments/robot/scene_config.cc into sim::SceneSpec; keys are the
# fields of SceneSpec / ReachSpec in sim/tasks/scene_spec.h). Units: metres, radians, seconds.
# Positions are in the PR-2's base_link; object ranges give the x, y of their centres (z is
# ignored: they stand on the table).
task: reach
torso_lift_m: 0.15
episode_duration_s: 5.0
episode_samples: 100
timestep_s: 0.002
reach:
  table_center_xy: [0.75, 0.0]
  table_size_xy: [0.8, 1.2]
  table_height_m: 0.7
  start_base: [0.5, 0.3, 0.85, 0, 0.7853981633974483, 0]  # table edge, 15 cm up, 45 deg down
  start_jitter: {lo: [-0.02, -0.02, -0.01], hi: [0.02, 0.02, 0.01]}
  red_cube_size_m: 0.04                   # the target
  red_cube_range: {lo: [0.66, -0.16, 0], hi: [0.74, -0.08, 0]}
  bowl_radius_m: 0.1                      # to avoid; placed across the straight path
  bowl_height_m: 0.05
  bowl_range: {lo: [0.57, 0.06, 0], hi: [0.63, 0.12, 0]}
  green_cube_size_m: 0.04                 # to visit
  green_cube_range: {lo: [0.62, 0.3, 0], hi: [0.72, 0.4, 0]}
  reach_tolerance_m: 0.02
