# Tests of ltldmp::learn, mirroring learn/. One executable per test file; every test is
# registered with CTest through gtest_discover_tests.

# Test support: random formulas and traces for the property tests of learn/ltl.
add_library(ltldmp_ltl_test_support STATIC
  ltl/random_formula.cc
)
target_link_libraries(ltldmp_ltl_test_support PUBLIC ltldmp::learn)
ltldmp_target_defaults(ltldmp_ltl_test_support)

# ltldmp_ltl_test(foo_test): the executable ltl_foo_test from ltl/foo_test.cc.
function(ltldmp_ltl_test name)
  set(target ltl_${name})
  add_executable(${target} ltl/${name}.cc)
  target_link_libraries(${target} PRIVATE ltldmp_ltl_test_support ltldmp::learn GTest::gtest_main)
  ltldmp_target_defaults(${target})
  # Generous discovery timeout: sanitizer builds start slowly. `ctest -L ltl` runs these only.
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ltl)
endfunction()

ltldmp_ltl_test(random_formula_test)
ltldmp_ltl_test(ast_test)
ltldmp_ltl_test(parser_test)
ltldmp_ltl_test(compile_test)
ltldmp_ltl_test(boolean_test)
ltldmp_ltl_test(evaluate_test)
ltldmp_ltl_test(loss_property_test)
ltldmp_ltl_test(forward_test)
ltldmp_ltl_test(adjoint_test)
ltldmp_ltl_test(robustness_test)
ltldmp_ltl_test(robustness_property_test)
