# sim/robot/: the PR-2 generated from models/pr2 and its IK; sources join ltldmp_sim.
target_sources(ltldmp_sim PRIVATE
  arm_controller.cc
  arm_ik.cc
  arm_retiming.cc
  dynamics_scratch.cc
  execute.cc
  joint_spline.cc
  pose.cc
  pr2_mjcf.cc)

# Path retiming (TOPP-RA) needs no MuJoCo: its own small library on Eigen and ltldmp::base, so
# its tests and benchmark build without the simulator; ltldmp_sim links it for its users.
add_library(ltldmp_sim_retiming path_retiming.cc)
add_library(ltldmp::sim_retiming ALIAS ltldmp_sim_retiming)
target_include_directories(ltldmp_sim_retiming PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ltldmp_sim_retiming PUBLIC ltldmp::base Eigen3::Eigen)
ltldmp_target_defaults(ltldmp_sim_retiming)
# Linked into the Python extension through ltldmp_sim: as ltldmp_sim (sim/CMakeLists.txt).
set_target_properties(ltldmp_sim_retiming PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(ltldmp_sim_retiming PRIVATE -fno-semantic-interposition)
target_link_libraries(ltldmp_sim PUBLIC ltldmp_sim_retiming)
