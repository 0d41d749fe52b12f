# ltldmp::runner: the generic YAML experiment runner behind `ltldmp run` (README.md): experiment
# kinds, the experiment file, grid expansion, the results folder, table.md, progress and the
# subcommand. Knows no experiment: kinds are handed to AddRunCommand.
find_package(yaml-cpp QUIET)
if(NOT yaml-cpp_FOUND)
  message(FATAL_ERROR
    "ltldmp_runner needs yaml-cpp; on Debian 12 install it with: apt-get install libyaml-cpp-dev")
endif()
find_package(CLI11 QUIET)
if(NOT CLI11_FOUND)
  message(FATAL_ERROR
    "ltldmp_runner needs CLI11; on Debian 12 install it with: apt-get install libcli11-dev")
endif()
find_package(Threads REQUIRED)

add_library(ltldmp_runner STATIC
  config.cc
  child_process.cc
  config_error.cc
  default_jobs.cc
  demo_kind.cc
  experiment_kind.cc
  grid.cc
  parallel_for.cc
  progress.cc
  result_store.cc
  run_command.cc
  scalar_input.cc
  settings.cc
  slurm_command.cc
  slurm_script.cc
  sweep.cc
  table.cc
  yaml_input.cc
)
add_library(ltldmp::runner ALIAS ltldmp_runner)
# The repository root, so includes read "experiments/runner/...". Computed from this folder,
# not PROJECT_SOURCE_DIR, so the library also builds inside another top-level project.
get_filename_component(LTLDMP_RUNNER_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
target_include_directories(ltldmp_runner PUBLIC ${LTLDMP_RUNNER_ROOT})
# CLI11 PUBLIC: run_command.h takes a CLI::App. yaml-cpp PUBLIC: yaml_input.h, the one way
# experiments/ reads YAML (experiment, scene and figures files), hands out YAML::Node. base
# PUBLIC: ConfigError is a base::InputError.
target_link_libraries(ltldmp_runner PUBLIC ltldmp::base CLI11::CLI11 Threads::Threads yaml-cpp)
ltldmp_target_defaults(ltldmp_runner)
# Also linked into the Python extension module: position-independent, and without semantic
# interposition so the inlining (and every floating-point result) is that of the non-PIC build.
set_target_properties(ltldmp_runner PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(ltldmp_runner PRIVATE -fno-semantic-interposition)
