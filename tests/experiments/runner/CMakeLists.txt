# Tests of experiments/runner/ (the `ltldmp run` experiment runner), one file per source file,
# with a fake experiment kind (fake_kind.h) standing in for real ones and events (sync.h)
# instead of sleeps for the tests of parallel and interrupted runs.
add_executable(ltldmp_runner_test
  child_process_test.cc
  config_test.cc
  default_jobs_test.cc
  demo_kind_test.cc
  experiment_kind_test.cc
  fake_kind.cc
  grid_test.cc
  parallel_for_test.cc
  progress_test.cc
  result_store_test.cc
  run_command_test.cc
  settings_test.cc
  slurm_command_test.cc
  slurm_script_test.cc
  sweep_test.cc
  sync_test.cc
  table_test.cc
  yaml_input_test.cc
)
target_link_libraries(ltldmp_runner_test PRIVATE ltldmp::runner GTest::gmock GTest::gtest_main)
# The committed example experiments reach the tests here.
get_filename_component(LTLDMP_RUNNER_TEST_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../../.." ABSOLUTE)
target_compile_definitions(ltldmp_runner_test PRIVATE
  LTLDMP_RUNNER_EXAMPLES_DIR="${LTLDMP_RUNNER_TEST_ROOT}/experiments/runner/examples")
ltldmp_target_defaults(ltldmp_runner_test)
# Generous discovery timeout: sanitizer builds start slowly.
gtest_discover_tests(ltldmp_runner_test TEST_PREFIX "experiments.runner." DISCOVERY_TIMEOUT 60)
