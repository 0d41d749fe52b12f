# ltldmp::robomimic: recorded episodes in robomimic's HDF5 layout (dataset.h), on the HDF5 C
# library. Depends on base only: experiments/ maps episodes of sim/ onto it and reads it back
# into demonstrations for learn/.
# Through pkg-config, as OSMesa and cairo: CMake's FindHDF5 compiles a C probe, and ltldmp
# enables no C compiler. Debian names the serial build's module hdf5-serial; plain hdf5 is what
# other distributions call it.
pkg_search_module(HDF5 QUIET IMPORTED_TARGET hdf5-serial hdf5)
if(NOT HDF5_FOUND)
  message(FATAL_ERROR "ltldmp needs the HDF5 C library; on Debian 12 install it with: "
                      "apt-get install libhdf5-dev")
endif()
add_library(ltldmp_robomimic
  dataset.cc
  hdf5_io.cc
)
add_library(ltldmp::robomimic ALIAS ltldmp_robomimic)
target_include_directories(ltldmp_robomimic PUBLIC ${PROJECT_SOURCE_DIR})
# PRIVATE: hdf5.h appears only in hdf5_io.h, which nothing outside this folder includes.
target_link_libraries(ltldmp_robomimic PUBLIC ltldmp::base PRIVATE PkgConfig::HDF5)
ltldmp_target_defaults(ltldmp_robomimic)
# Linked into the Python extension module too (see base/CMakeLists.txt).
set_target_properties(ltldmp_robomimic PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(ltldmp_robomimic PRIVATE -fno-semantic-interposition)
