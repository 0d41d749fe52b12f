# The Python package's tests (pytest), run by ctest with the package from this build.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest"
                RESULT_VARIABLE ltldmp_no_pytest OUTPUT_QUIET ERROR_QUIET)
if(ltldmp_no_pytest)
  message(FATAL_ERROR "the Python tests need pytest; on Debian 12: apt-get install python3-pytest")
endif()
# test_hdf5.py checks ltldmp's HDF5 files against an independent reader and writer.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import h5py"
                RESULT_VARIABLE ltldmp_no_h5py OUTPUT_QUIET ERROR_QUIET)
if(ltldmp_no_h5py)
  message(FATAL_ERROR "the Python tests need h5py; on Debian 12: apt-get install python3-h5py")
endif()
foreach(suite formula dmp torch sim env env_failures gym vector run locale hdf5)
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

# `cmake --install --prefix` into a staging prefix, moved elsewhere, and the installed program
# and package run from there on their own (install_test.cmake says what is checked). Only
# for a package folder relative to the prefix: an absolute one stays behind when the prefix
# moves, and installing there would write outside the scratch folder.
add_test(NAME python.install
  COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR}
          -DPYTHONDIR=${LTLDMP_INSTALL_PYTHONDIR} -DPYTHON=${Python3_EXECUTABLE}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
if(IS_ABSOLUTE "${LTLDMP_INSTALL_PYTHONDIR}")
  message(STATUS "python.install is disabled: LTLDMP_INSTALL_PYTHONDIR is absolute "
                 "(${LTLDMP_INSTALL_PYTHONDIR})")
  set_tests_properties(python.install PROPERTIES DISABLED TRUE)
endif()
