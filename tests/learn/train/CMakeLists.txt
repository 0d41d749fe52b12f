# Tests of learn/train, one executable per source file. Test names carry the prefix "train."
# so that `ctest -R '^train\.'` selects them.

# ltldmp_train_test(foo_test): the executable train_foo_test from foo_test.cc.
function(ltldmp_train_test name)
  set(target train_${name})
  add_executable(${target} ${name}.cc)
  target_link_libraries(${target} PRIVATE ltldmp::learn GTest::gtest_main)
  ltldmp_target_defaults(${target})
  # Generous discovery timeout: sanitizer builds start slowly.
  gtest_discover_tests(${target} TEST_PREFIX "train." DISCOVERY_TIMEOUT 60)
endfunction()

ltldmp_train_test(input_layout_test)
ltldmp_train_test(imitation_test)
ltldmp_train_test(motion_loss_test)
ltldmp_train_test(trainer_test)
ltldmp_train_test(refine_test)
