# sim/robot/: the PR-2 generated from models/pr2 and its IK; sources join ltldmp_sim.
target_sources(ltldmp_sim PRIVATE
  arm_controller.cc
  arm_ik.cc
  dynamics_scratch.cc
  execute.cc
  joint_spline.cc
  pose.cc
  pr2_mjcf.cc)
