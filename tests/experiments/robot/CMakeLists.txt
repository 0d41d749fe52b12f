# Tests of experiments/robot/.
add_executable(ltldmp_scene_config_test scene_config_test.cc)
target_link_libraries(ltldmp_scene_config_test PRIVATE ltldmp::experiments GTest::gmock
                                                       GTest::gtest_main)
target_compile_definitions(ltldmp_scene_config_test PRIVATE
  LTLDMP_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
ltldmp_target_defaults(ltldmp_scene_config_test)
gtest_discover_tests(ltldmp_scene_config_test TEST_PREFIX "experiments.robot." DISCOVERY_TIMEOUT 60)
