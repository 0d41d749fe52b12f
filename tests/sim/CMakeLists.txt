# Tests of sim/, mirroring its folders.
add_executable(ltldmp_sim_test data_dir_test.cc mjcf_writer_test.cc mujoco_model_test.cc)
target_link_libraries(ltldmp_sim_test PRIVATE ltldmp::sim GTest::gmock GTest::gtest_main)
# The committed scenes, to check that the build tree's data folder is this checkout's.
target_compile_definitions(ltldmp_sim_test PRIVATE LTLDMP_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
ltldmp_target_defaults(ltldmp_sim_test)
gtest_discover_tests(ltldmp_sim_test TEST_PREFIX "sim." DISCOVERY_TIMEOUT 60)

add_subdirectory(robot)
add_subdirectory(tasks)
