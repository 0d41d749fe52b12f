# Tests of base/, one file per module.
add_executable(base_test
  atomic_file_test.cc
  check_test.cc
  csv_test.cc
  numeric_table_test.cc
  parse_number_test.cc
  quote_test.cc
)
target_link_libraries(base_test PRIVATE ltldmp::base GTest::gtest_main)
ltldmp_target_defaults(base_test)
gtest_discover_tests(base_test TEST_PREFIX "base." DISCOVERY_TIMEOUT 60)
