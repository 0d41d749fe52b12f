# The pour scene (read by experiments/robot/scene_config.cc into sim::SceneSpec; keys are the
# fields of SceneSpec / PourSpec in sim/tasks/scene_spec.h). Units: metres, radians, seconds,
# kg/m^3. Poses are x y z roll pitch yaw of a tool frame in the PR-2's base_link, from the real
# set-up (noted with the reference PR2 description); ranges are {lo, hi} per coordinate, added
# by a seed.
task: pour
torso_lift_m: 0.15
episode_duration_s: 5.0
episode_samples: 100          # 20 Hz, as the demonstrations
timestep_s: 0.002
pour:
  ball_count: 100
  ball_radius_m: 0.0075
  ball_density_kg_m3: 1000
  cup_inner_radius_m: 0.045
  cup_height_m: 0.11
  cup_wall_count: 16
  cup_wall_thickness_m: 0.005
  cup_bottom_thickness_m: 0.006
  cup_in_tool: [0.05, 0, -0.05]           # the fingers clamp the cup's wall
  container_inner_size: [0.22, 0.22, 0.1]
  container_wall_thickness_m: 0.006
  container_in_tool: [0.113, 0, -0.07]    # held by its wall, 3 cm below the rim
  left_start_base: [0.532, 0.4, 0.777, 0, 0, -1.5707963267948966]
  right_hold_base: [0.524, -0.4, 0.884, 0, 0, 1.5707963267948966]
  pour_roll_rad: 2.356194490192345        # 0.75 pi
  left_start_jitter: {lo: [-0.02, -0.02, -0.02], hi: [0.02, 0.02, 0.02]}
  container_jitter: {lo: [-0.03, -0.03, 0], hi: [0.03, 0.03, 0]}
  settle_s: 0.8
