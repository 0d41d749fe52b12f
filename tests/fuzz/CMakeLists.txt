# libFuzzer targets (LTLDMP_BUILD_FUZZERS=ON, clang only). Not registered with ctest: run
# them with scripts/fuzz.sh. ltldmp_target_defaults adds -fsanitize=fuzzer-no-link,address,
# undefined to the compile of every target; here the fuzz binary also links libFuzzer's main.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR
    "LTLDMP_BUILD_FUZZERS needs clang (libFuzzer), got ${CMAKE_CXX_COMPILER_ID}; configure with "
    "CC=clang-14 CXX=clang++-14 (Debian 12: apt-get install clang-14 libclang-rt-14-dev)")
endif()

add_executable(ltl_parser_fuzz parser_fuzz.cc)
target_link_libraries(ltl_parser_fuzz PRIVATE ltldmp::learn)
ltldmp_target_defaults(ltl_parser_fuzz)
target_link_options(ltl_parser_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
