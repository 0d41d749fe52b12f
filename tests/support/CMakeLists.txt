# Tests of the shared test helpers themselves: each must fail when what it checks is wrong.
add_executable(ltldmp_test_support_test
  decimal_comma_locale_test.cc
  error_message_test.cc
  scratch_dir_test.cc
)
target_link_libraries(ltldmp_test_support_test PRIVATE GTest::gmock GTest::gtest_main)
target_include_directories(ltldmp_test_support_test PRIVATE ${PROJECT_SOURCE_DIR})
ltldmp_target_defaults(ltldmp_test_support_test)
gtest_discover_tests(ltldmp_test_support_test TEST_PREFIX "support." DISCOVERY_TIMEOUT 60)

# episode_equality.h and place_ball.h need sim/, which a learn-only build does not have.
if(NOT LTLDMP_ONLY_LEARN)
  add_executable(ltldmp_test_support_sim_test episode_equality_test.cc place_ball_test.cc)
  target_link_libraries(ltldmp_test_support_sim_test PRIVATE ltldmp::sim GTest::gmock
                                                             GTest::gtest_main)
  ltldmp_target_defaults(ltldmp_test_support_sim_test)
  gtest_discover_tests(ltldmp_test_support_sim_test TEST_PREFIX "support." DISCOVERY_TIMEOUT 60)
endif()
