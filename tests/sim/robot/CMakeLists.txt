# Tests of sim/robot/.
add_executable(ltldmp_sim_robot_test
  arm_controller_test.cc
  arm_ik_test.cc
  arm_retiming_test.cc
  execute_test.cc
  joint_spline_test.cc
  pose_test.cc
  pr2_mjcf_test.cc)
target_link_libraries(ltldmp_sim_robot_test PRIVATE ltldmp::sim GTest::gmock GTest::gtest_main)
# Reference poses the FK tests compare against, kept in the repository (fixtures/README.md).
target_compile_definitions(ltldmp_sim_robot_test PRIVATE
  LTLDMP_ROBOT_FIXTURES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
ltldmp_target_defaults(ltldmp_sim_robot_test)
gtest_discover_tests(ltldmp_sim_robot_test TEST_PREFIX "sim.robot." DISCOVERY_TIMEOUT 60)

# Path retiming needs no MuJoCo: a small binary of its own, linked to its library only.
add_executable(ltldmp_sim_retiming_test path_retiming_test.cc)
target_link_libraries(ltldmp_sim_retiming_test PRIVATE ltldmp::sim_retiming GTest::gtest_main)
ltldmp_target_defaults(ltldmp_sim_retiming_test)
gtest_discover_tests(ltldmp_sim_retiming_test TEST_PREFIX "sim.robot." DISCOVERY_TIMEOUT 60)
