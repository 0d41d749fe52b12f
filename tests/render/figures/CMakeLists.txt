# Tests of render/figures/: cairo figures in the paper's style.
add_executable(ltldmp_figures_test
  axes_test.cc
  figure_output_test.cc
  figures_test.cc
  plot_test.cc
  ticks_test.cc
)
target_link_libraries(ltldmp_figures_test PRIVATE ltldmp::figures GTest::gmock GTest::gtest_main)
ltldmp_target_defaults(ltldmp_figures_test)
gtest_discover_tests(ltldmp_figures_test TEST_PREFIX "render.figures." DISCOVERY_TIMEOUT 60)
