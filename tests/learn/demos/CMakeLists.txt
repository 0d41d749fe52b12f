# Tests of learn/demos, one executable per source file. Test names carry the prefix "demos." so
# that `ctest -R demos` selects them.

# ltldmp_demos_test(foo_test): the executable demos_foo_test from foo_test.cc.
function(ltldmp_demos_test name)
  set(target demos_${name})
  add_executable(${target} ${name}.cc)
  target_link_libraries(${target} PRIVATE ltldmp::learn GTest::gtest_main)
  ltldmp_target_defaults(${target})
  # Generous discovery timeout: sanitizer builds start slowly.
  gtest_discover_tests(${target} TEST_PREFIX "demos." DISCOVERY_TIMEOUT 60)
endfunction()

ltldmp_demos_test(curves_test)
ltldmp_demos_test(scene_test)
ltldmp_demos_test(tasks_test)
ltldmp_demos_test(demo_folder_test)
