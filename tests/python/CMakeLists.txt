# The Python package's tests (pytest), run by ctest with the package from this build.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest"
                RESULT_VARIABLE ltldmp_no_pytest OUTPUT_QUIET ERROR_QUIET)
if(ltldmp_no_pytest)
  message(FATAL_ERROR "the Python tests need pytest; on Debian 12: apt-get install python3-pytest")
endif()
foreach(suite formula dmp torch sim env run locale)
  add_test(NAME python.${suite}
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
            ${CMAKE_CURRENT_SOURCE_DIR}/test_${suite}.py)
  set_tests_properties(python.${suite} PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;LTLDMP_BINARY=$<TARGET_FILE:ltldmp>;LTLDMP_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
endforeach()

# The examples run as they are shown in the README.
add_test(NAME python.examples.torch_avoid
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/torch_avoid.py)
set_tests_properties(python.examples.torch_avoid PROPERTIES
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1"
  PASS_REGULAR_EXPRESSION "constraint loss fell from [0-9.]+ to 0 \\(zero: every path satisfies")
add_test(NAME python.examples.pour_env
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/pour_env.py)
set_tests_properties(python.examples.pour_env PROPERTIES
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1"
  PASS_REGULAR_EXPRESSION "balls spilled: [0-9]+ of [0-9]+")

# `cmake --install` into a staging folder, then ltldmp imported from there.
add_test(NAME python.install
  COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR}
          -DROOT=${CMAKE_CURRENT_BINARY_DIR}/install_root -DSITE=${LTLDMP_PYTHON_INSTALL_DIR}
          -DPYTHON=${Python3_EXECUTABLE} -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(python.install PROPERTIES
  PASS_REGULAR_EXPRESSION "installed ltldmp imported from .*install_root")
