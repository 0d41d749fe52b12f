# Tests of sim/robot/.
add_executable(ltldmp_sim_robot_test
  arm_controller_test.cc
  arm_ik_test.cc
  execute_test.cc
  joint_spline_test.cc
  pose_test.cc
  pr2_mjcf_test.cc)
target_link_libraries(ltldmp_sim_robot_test PRIVATE ltldmp::sim urdfdom::urdfdom_model
                                                    GTest::gmock GTest::gtest_main)
# The reference PR2 description beside the repository (/work/shared/reference); the FK test
# fails, not skips, when it is missing.
target_compile_definitions(ltldmp_sim_robot_test PRIVATE
  LTLDMP_REFERENCE_DIR="${PROJECT_SOURCE_DIR}/../shared/reference")
ltldmp_target_defaults(ltldmp_sim_robot_test)
gtest_discover_tests(ltldmp_sim_robot_test TEST_PREFIX "sim.robot." DISCOVERY_TIMEOUT 60)
