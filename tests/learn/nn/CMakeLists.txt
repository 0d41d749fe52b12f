# Tests of learn/nn, one executable per source file. Test names carry the prefix "nn." so that
# `ctest -R nn` selects them.

# ltldmp_nn_test(foo_test): the executable foo_test from foo_test.cc.
function(ltldmp_nn_test name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ltldmp::learn GTest::gtest_main)
  ltldmp_target_defaults(${name})
  # Generous discovery timeout: sanitizer builds start slowly.
  gtest_discover_tests(${name} TEST_PREFIX "nn." DISCOVERY_TIMEOUT 60)
endfunction()

ltldmp_nn_test(mlp_test)
ltldmp_nn_test(adam_test)
ltldmp_nn_test(mlp_io_test)
