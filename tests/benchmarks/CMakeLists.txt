# Google Benchmark binaries. Built by default when LTLDMP_BUILD_BENCHMARKS is ON; not
# registered with ctest (speed is measured here, never asserted in a test).
add_executable(ltl_benchmark ltl_benchmark.cc)
target_link_libraries(ltl_benchmark PRIVATE ltldmp::learn benchmark::benchmark)
ltldmp_target_defaults(ltl_benchmark)

add_executable(sim_benchmark sim_benchmark.cc)
target_link_libraries(sim_benchmark PRIVATE ltldmp::sim benchmark::benchmark)
ltldmp_target_defaults(sim_benchmark)

add_executable(merge_benchmark merge_benchmark.cc)
target_link_libraries(merge_benchmark PRIVATE ltldmp::runner benchmark::benchmark)
ltldmp_target_defaults(merge_benchmark)

add_executable(retiming_benchmark retiming_benchmark.cc)
target_link_libraries(retiming_benchmark PRIVATE ltldmp::sim_retiming benchmark::benchmark)
ltldmp_target_defaults(retiming_benchmark)
