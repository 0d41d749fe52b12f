# ltldmp::base: the foundation every other library builds on (files, numbers, CSV, messages,
# invariant checks). Depends on the C++ standard library only, so learn, sim and render can
# all use it without depending on each other.
add_library(ltldmp_base
  atomic_file.cc
  build_info.cc
  check.cc
  csv.cc
  demo_folder.cc
  format_number.cc
  numeric_table.cc
  parse_number.cc
  quote.cc
)
add_library(ltldmp::base ALIAS ltldmp_base)
target_include_directories(ltldmp_base PUBLIC ${PROJECT_SOURCE_DIR})
ltldmp_target_defaults(ltldmp_base)
# Also linked into the Python extension module, a shared object, so position-independent;
# -fno-semantic-interposition keeps the inlining (and so every floating-point result) of the
# non-PIC build, since no one interposes our functions.
set_target_properties(ltldmp_base PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(ltldmp_base PRIVATE -fno-semantic-interposition)

# build_info.cc: the commit, refreshed at every build (a custom target that always runs but
# rewrites its header only when the commit changes), and the flags, fixed at configure time.
set(LTLDMP_BASE_GENERATED "${PROJECT_BINARY_DIR}/generated")
add_custom_target(ltldmp_build_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUTPUT=${LTLDMP_BASE_GENERATED}/base/build_commit.h
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/write_build_commit.cmake
  BYPRODUCTS ${LTLDMP_BASE_GENERATED}/base/build_commit.h
  COMMENT "Recording the source commit"
  VERBATIM)
configure_file(cmake/build_flags.h.in ${LTLDMP_BASE_GENERATED}/base/build_flags.h @ONLY)
add_dependencies(ltldmp_base ltldmp_build_commit)
target_include_directories(ltldmp_base PRIVATE ${LTLDMP_BASE_GENERATED})
# build_info.cc checks the CPU before main, so it must not itself need the baseline.
if(LTLDMP_ARCH MATCHES "^x86-64(-v([23]))?$")
  set(ltldmp_cpu_level 1)
  if(CMAKE_MATCH_2)
    set(ltldmp_cpu_level ${CMAKE_MATCH_2})
  endif()
  set_source_files_properties(build_info.cc PROPERTIES
    COMPILE_OPTIONS "-march=x86-64"
    COMPILE_DEFINITIONS "LTLDMP_CPU_LEVEL=${ltldmp_cpu_level}")
endif()
