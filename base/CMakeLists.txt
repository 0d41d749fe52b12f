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
