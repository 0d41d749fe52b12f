# Tests of experiments/: the trace CSV reader, --let constants, the `check` subcommand and the
# command line, in-process; then a few runs of the real `ltldmp` binary.
add_executable(ltldmp_experiments_test
  check_command_test.cc
  cli_test.cc
  decimal_comma_locale_test.cc
  episode_metrics_test.cc
  examples_test.cc
  json_output_test.cc
  learning_settings_test.cc
  learning_wiring_test.cc
  let_constant_test.cc
  record_command_test.cc
  sim_command_test.cc
  trace_csv_test.cc
  two_d/two_d_run_test.cc
  figures/figures_command_test.cc
  figures/figures_config_test.cc
  figures/results_folder_test.cc
  robot/robot_learning_test.cc
  robot/camera_inputs_test.cc
  robot/robot_run_test.cc
)
target_link_libraries(ltldmp_experiments_test PRIVATE ltldmp::experiments GTest::gmock
                                                      GTest::gtest_main)
# The committed example traces (experiments/examples/README.md) reach the tests here.
# The committed experiment files too: every one must load and validate. And the committed scenes.
target_compile_definitions(ltldmp_experiments_test PRIVATE
  LTLDMP_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes"
  LTLDMP_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/experiments/examples"
  LTLDMP_EXPERIMENTS_DIR="${PROJECT_SOURCE_DIR}/experiments"
  LTLDMP_PAPER_DIR="${PROJECT_SOURCE_DIR}/experiments/paper"
  LTLDMP_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")
ltldmp_target_defaults(ltldmp_experiments_test)
# Generous discovery timeout: sanitizer builds start slowly.
gtest_discover_tests(ltldmp_experiments_test TEST_PREFIX "experiments." DISCOVERY_TIMEOUT 60)

# The real binary: help succeeds, bad command lines fail with "error: ..." and exit code 2,
# and the README's avoid example prints one JSON line.
add_test(NAME experiments.ltldmp_help COMMAND ltldmp --help)
set_tests_properties(experiments.ltldmp_help PROPERTIES PASS_REGULAR_EXPRESSION "check")
add_test(NAME experiments.ltldmp_check_help COMMAND ltldmp check --help)
set_tests_properties(experiments.ltldmp_check_help PROPERTIES
  PASS_REGULAR_EXPRESSION "--formula TEXT REQUIRED")
# PASS_REGULAR_EXPRESSION ignores the exit code, so a shell checks both.
add_test(NAME experiments.ltldmp_unknown_option
  COMMAND sh -c "out=$(\"$0\" check --bogus 2>&1); code=$?; echo \"$out\"; \
test $code -eq 2 && echo \"$out\" | grep -q '^error: .*--bogus'"
    $<TARGET_FILE:ltldmp>)
add_test(NAME experiments.ltldmp_avoid_example_json
  COMMAND ltldmp check --formula "G(norm(p - o2)^2 >= 0.1)" --let o2=0.5,0.5
    --trace ${PROJECT_SOURCE_DIR}/experiments/examples/avoid_demo.csv --json)
set_tests_properties(experiments.ltldmp_avoid_example_json PROPERTIES
  PASS_REGULAR_EXPRESSION "^{\"loss\":[-0-9.e+]+,\"exact_loss\":[-0-9.e+]+,\"satisfied\":false}\n$")
add_subdirectory(robot)

# The scripts `ltldmp slurm` writes, run by bash as array tasks (Slurm's variables set by hand)
# and as the merge: they must reproduce a local run (tests/cluster/ runs them under Slurm).
add_test(NAME experiments.slurm_scripts_as_array_tasks
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_scripts_test.sh $<TARGET_FILE:ltldmp>
    ${PROJECT_SOURCE_DIR}/experiments/runner/examples/demo.yaml
    ${CMAKE_CURRENT_BINARY_DIR}/slurm_scripts)

# Smoke runs of every experiment file (CI): one shard of each sweep through the real binary, so
# a file that no longer loads or whose first runs fail is caught; the full sweeps are for the
# README and benchmarks. pour_generalized (50 training scenes, 20 executed pours per run) is
# only expanded (--list), which loads the scene files and validates every run's settings.
function(ltldmp_smoke_run name file shard)
  set(out "${CMAKE_CURRENT_BINARY_DIR}/smoke/${name}")
  add_test(NAME experiments.smoke.${name}
    COMMAND sh -c "rm -rf \"$1\" && \"$0\" run \"$2\" --out \"$1\" --shard \"$3\" && grep -q ',ok,' \"$1/results.csv\""
      $<TARGET_FILE:ltldmp> "${out}" "${PROJECT_SOURCE_DIR}/${file}" "${shard}")
endfunction()
ltldmp_smoke_run(quick_one_shot experiments/paper/quick_one_shot.yaml 1/12)
ltldmp_smoke_run(table1_one_shot experiments/paper/table1_one_shot.yaml 1/80)
ltldmp_smoke_run(table1_one_shot_authors experiments/paper/table1_one_shot_authors.yaml 1/240)
ltldmp_smoke_run(table2_generalized experiments/paper/table2_generalized.yaml 1/60)
ltldmp_smoke_run(table3_robot experiments/robot/table3_robot.yaml 1/640)
ltldmp_smoke_run(quick_pour experiments/robot/quick_pour.yaml 1/3)
ltldmp_smoke_run(retiming_limits experiments/robot/retiming_limits.yaml 1/240)
# The semantics sweeps: shards chosen to run each signed semantics once. Table I's 21/140 is
# avoid constrained classical, avoid refined lse, patrol constrained agm, patrol refined dgmsr,
# steady constrained cumulative, slow constrained loss and slow refined classical; Table II's
# 49/288 is avoid adversarial lse; the robot's 201/240 is reach refined lse on the PR-2.
ltldmp_smoke_run(table1_semantics experiments/paper/table1_semantics.yaml 21/140)
ltldmp_smoke_run(table2_semantics experiments/paper/table2_semantics.yaml 49/288)
ltldmp_smoke_run(semantics_robot experiments/robot/semantics_robot.yaml 201/240)
add_test(NAME experiments.smoke.pour_generalized
  COMMAND ltldmp run ${PROJECT_SOURCE_DIR}/experiments/robot/pour_generalized.yaml --list
    --out ${CMAKE_CURRENT_BINARY_DIR}/smoke/pour_generalized)
set_tests_properties(experiments.smoke.pour_generalized PROPERTIES
  PASS_REGULAR_EXPRESSION "mode=adversarial,seed=2")
add_test(NAME experiments.smoke.table2_semantics_limits
  COMMAND ltldmp run ${PROJECT_SOURCE_DIR}/experiments/paper/table2_semantics_limits.yaml --list
    --out ${CMAKE_CURRENT_BINARY_DIR}/smoke/table2_semantics_limits)
set_tests_properties(experiments.smoke.table2_semantics_limits PROPERTIES
  PASS_REGULAR_EXPRESSION "semantics=lse,eta=100,seed=2")
add_test(NAME experiments.smoke.table2_semantics_means
  COMMAND ltldmp run ${PROJECT_SOURCE_DIR}/experiments/paper/table2_semantics_means.yaml --list
    --out ${CMAKE_CURRENT_BINARY_DIR}/smoke/table2_semantics_means)
set_tests_properties(experiments.smoke.table2_semantics_means PROPERTIES
  PASS_REGULAR_EXPRESSION "task=steady,semantics=dgmsr,eta=100,seed=2")

# The default (portable) build reproduces the numbers it recorded in reference/ for fixed seeds;
# other builds skip (their numbers may differ legitimately).
# The script needs only Python's standard library.
if(Python3_EXECUTABLE)
  set(LTLDMP_PYTHON3 ${Python3_EXECUTABLE})
else()
  find_program(LTLDMP_PYTHON3 NAMES python3 REQUIRED)
endif()
add_test(NAME experiments.reference_numbers
  COMMAND ${LTLDMP_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/reference/reference_numbers.py
    $<TARGET_FILE:ltldmp> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/reference
    ${LTLDMP_ARCH} "${LTLDMP_BUILD_FLAGS}")
set_tests_properties(experiments.reference_numbers PROPERTIES SKIP_RETURN_CODE 77)

# The default build's baseline guard: started on an older CPU (qemu's Westmere: SSE4.2, no AVX)
# it names what the CPU lacks and exits 1 instead of dying on an illegal instruction; on
# qemu's Haswell (AVX2 + FMA, the baseline itself) it runs.
if(LTLDMP_ARCH STREQUAL "x86-64-v3")
  find_program(LTLDMP_QEMU_X86_64 qemu-x86_64)
  if(LTLDMP_QEMU_X86_64)
    add_test(NAME experiments.cpu_baseline.older_cpu_is_refused
      COMMAND sh -c "out=$(\"$0\" -cpu Westmere \"$1\" --version 2>&1); rc=$?; echo \"$out\"; [ $rc -eq 1 ] && echo \"$out\" | grep -q 'error: this ltldmp was built for a CPU with avx, avx2, fma, bmi, bmi2 (build'"
        ${LTLDMP_QEMU_X86_64} $<TARGET_FILE:ltldmp>)
    add_test(NAME experiments.cpu_baseline.baseline_cpu_runs
      COMMAND sh -c "\"$0\" -cpu Haswell \"$1\" --version 2>/dev/null | grep -q '^commit '"
        ${LTLDMP_QEMU_X86_64} $<TARGET_FILE:ltldmp>)
  else()
    message(STATUS "qemu-x86_64 not found (Debian: qemu-user): the CPU baseline guard is not tested")
  endif()
endif()
