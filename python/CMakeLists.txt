# The Python package `ltldmp`: a pybind11 extension (_ltldmp) over learn/, sim/, render/ and
# experiments/ (the `ltldmp sim` episode and the `ltldmp run` runner), plus the pure-Python
# files of python/ltldmp/, assembled in <build>/python/ltldmp/ so that
#   PYTHONPATH=build/python python3 -c "import ltldmp"
# works after a build; `cmake --install` puts the package under the install prefix.
# NO_EXTRAS: no link-time optimisation or stripping, so the module's code is compiled like the
# rest of ltldmp.
pybind11_add_module(_ltldmp MODULE NO_EXTRAS
  arrays.cc
  dmp_bindings.cc
  errors.cc
  json_values.cc
  ltl_bindings.cc
  module.cc
  run_bindings.cc
  sim_bindings.cc
)
target_link_libraries(_ltldmp PRIVATE ltldmp::learn ltldmp::experiments ltldmp::sim ltldmp::render)
ltldmp_target_defaults(_ltldmp)
set(LTLDMP_PYTHON_PACKAGE_DIR "${PROJECT_BINARY_DIR}/python/ltldmp")
set_target_properties(_ltldmp PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY "${LTLDMP_PYTHON_PACKAGE_DIR}"
  # Static libraries linked into a shared module must be position-independent.
  POSITION_INDEPENDENT_CODE ON)

set(ltldmp_python_files __init__.py dmp.py env_checker.py experiments.py hdf5.py sim.py spaces.py
                         torch.py vector.py)
set(ltldmp_python_outputs)
foreach(file IN LISTS ltldmp_python_files)
  add_custom_command(
    OUTPUT "${LTLDMP_PYTHON_PACKAGE_DIR}/${file}"
    COMMAND ${CMAKE_COMMAND} -E copy "${CMAKE_CURRENT_SOURCE_DIR}/ltldmp/${file}"
            "${LTLDMP_PYTHON_PACKAGE_DIR}/${file}"
    DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/ltldmp/${file}"
    COMMENT "Copying python/ltldmp/${file}")
  list(APPEND ltldmp_python_outputs "${LTLDMP_PYTHON_PACKAGE_DIR}/${file}")
endforeach()
add_custom_target(ltldmp_python ALL DEPENDS ${ltldmp_python_outputs} _ltldmp)

# Into LTLDMP_INSTALL_PYTHONDIR/ltldmp, by default <prefix>/lib/python3.<minor>/dist-packages
# (CMakeLists.txt says why). The extension finds the installed data from its own file
# (sim/data_dir.h).
install(TARGETS _ltldmp LIBRARY DESTINATION "${LTLDMP_INSTALL_PYTHONDIR}/ltldmp")
install(DIRECTORY ltldmp/ DESTINATION "${LTLDMP_INSTALL_PYTHONDIR}/ltldmp"
        FILES_MATCHING PATTERN "*.py")
