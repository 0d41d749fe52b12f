# Tests of sim/tasks/.
add_executable(ltldmp_sim_tasks_test
  demonstrator_test.cc
  episode_test.cc
  metrics_test.cc
  scene_spec_test.cc
  scene_test.cc
  stepped_episode_test.cc
  trajectory_io_test.cc)
target_link_libraries(ltldmp_sim_tasks_test PRIVATE ltldmp::sim GTest::gmock GTest::gtest_main)
# The committed scenes: every file there must load.
target_compile_definitions(ltldmp_sim_tasks_test PRIVATE
  LTLDMP_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
ltldmp_target_defaults(ltldmp_sim_tasks_test)
gtest_discover_tests(ltldmp_sim_tasks_test TEST_PREFIX "sim.tasks." DISCOVERY_TIMEOUT 60)
