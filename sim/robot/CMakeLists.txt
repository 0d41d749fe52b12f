# sim/robot/: the PR-2 generated from models/pr2 and its IK; sources join ltldmp_sim.
target_sources(ltldmp_sim PRIVATE
  arm_ik.cc
  execute.cc
  pose.cc
  pr2_mjcf.cc)
