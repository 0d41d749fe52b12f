# ltldmp::base: the foundation every other library builds on (files, numbers, CSV, messages,
# invariant checks). Depends on the C++ standard library only, so learn, sim and render can
# all use it without depending on each other.
add_library(ltldmp_base
  atomic_file.cc
  check.cc
  csv.cc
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
