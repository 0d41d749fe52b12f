# ltldmp::experiments: wires learn/ (and later sim/, render/) into runs and the `ltldmp`
# command line. The only place that reads YAML (once configs arrive).
add_subdirectory(runner)

add_library(ltldmp_experiments
  check_command.cc
  cli.cc
  figures/figures_command.cc
  figures/figures_config.cc
  figures/results_folder.cc
  episode_metrics.cc
  episode_recording.cc
  json_output.cc
  learning_settings.cc
  learning_wiring.cc
  let_constant.cc
  record_command.cc
  sim_command.cc
  sim_episode.cc
  trace_csv.cc
  two_d/two_d_kind.cc
  two_d/two_d_run.cc
)
add_library(ltldmp::experiments ALIAS ltldmp_experiments)
target_include_directories(ltldmp_experiments PUBLIC ${PROJECT_SOURCE_DIR})
# Both PUBLIC: the headers expose ltl::Signature, ltl::Trace and ltl::LossOptions, and the
# command registration API takes a CLI::App.
target_link_libraries(ltldmp_experiments PUBLIC ltldmp::base ltldmp::learn ltldmp::runner CLI11::CLI11
                                                 ltldmp::robomimic
                                          PRIVATE ltldmp::figures yaml-cpp)
ltldmp_target_defaults(ltldmp_experiments)
# Also linked into the Python extension module: position-independent, and without semantic
# interposition so the inlining (and every floating-point result) is that of the non-PIC build.
set_target_properties(ltldmp_experiments PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(ltldmp_experiments PRIVATE -fno-semantic-interposition)
add_subdirectory(robot)

add_executable(ltldmp main.cc)
target_link_libraries(ltldmp PRIVATE ltldmp::experiments)
ltldmp_target_defaults(ltldmp)
# <prefix>/bin/ltldmp finds its data in <prefix>/share/ltldmp (sim/data_dir.h).
install(TARGETS ltldmp RUNTIME DESTINATION bin)
