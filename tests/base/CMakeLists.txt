# Tests of base/, one file per module.
add_executable(base_test
  atomic_file_test.cc
  build_info_test.cc
  check_test.cc
  csv_test.cc
  demo_folder_test.cc
  format_number_test.cc
  numeric_table_test.cc
  parse_number_test.cc
  quote_test.cc
)
target_link_libraries(base_test PRIVATE ltldmp::base GTest::gmock GTest::gtest_main)
ltldmp_target_defaults(base_test)
# What build_info_test expects the recorded flags to say.
string(JOIN " " ltldmp_test_arch_flags ${LTLDMP_ARCH_FLAGS})
target_compile_definitions(base_test PRIVATE
  LTLDMP_TEST_COMPILER="${CMAKE_CXX_COMPILER_ID}"
  LTLDMP_TEST_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  LTLDMP_TEST_ARCH_FLAGS="${ltldmp_test_arch_flags}")
gtest_discover_tests(base_test TEST_PREFIX "base." DISCOVERY_TIMEOUT 60)
