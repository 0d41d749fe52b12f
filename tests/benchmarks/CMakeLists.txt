# Google Benchmark binaries. Built by default when LTLDMP_BUILD_BENCHMARKS is ON; not
# registered with ctest (speed is measured here, never asserted in a test).
add_executable(ltl_benchmark ltl_benchmark.cc)
target_link_libraries(ltl_benchmark PRIVATE ltldmp::learn benchmark::benchmark)
ltldmp_target_defaults(ltl_benchmark)
