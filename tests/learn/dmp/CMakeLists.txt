add_executable(dmp_test dmp_test.cc)
target_link_libraries(dmp_test PRIVATE ltldmp::learn GTest::gtest_main)
ltldmp_target_defaults(dmp_test)
gtest_discover_tests(dmp_test DISCOVERY_TIMEOUT 60)
