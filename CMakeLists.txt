cmake_minimum_required(VERSION 3.22)
project(ltldmp VERSION 0.1.0 LANGUAGES CXX)

# ---------------------------------------------------------------------------
# Options
# ---------------------------------------------------------------------------
option(LTLDMP_WERROR "Treat compiler warnings in our targets as errors (CI)." OFF)
set(LTLDMP_SANITIZE "" CACHE STRING
    "Semicolon list of sanitizers for our targets, e.g. 'address;undefined'.")
option(LTLDMP_BUILD_TESTS "Build the GoogleTest suite." ON)
option(LTLDMP_BUILD_BENCHMARKS "Build the Google Benchmark binaries." ON)
option(LTLDMP_BUILD_FUZZERS "Build libFuzzer targets (needs clang)." OFF)
option(LTLDMP_NATIVE "Compile our targets for this machine's CPU (-march=native): 2-3x faster training." ON)
option(LTLDMP_ONLY_LEARN "Build only learn/ and its tests (sanitizer and fuzz builds)." OFF)
option(LTLDMP_BUILD_PYTHON "Build the Python package (pybind11) into <build>/python/." ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# ---------------------------------------------------------------------------
# Dependencies: every one from Debian 12; the message names the package.
# ---------------------------------------------------------------------------
macro(ltldmp_require_package name debian_package)
  find_package(${name} ${ARGN} QUIET)
  if(NOT ${name}_FOUND)
    message(FATAL_ERROR
      "ltldmp needs ${name}; on Debian 12 install it with: apt-get install ${debian_package}")
  endif()
endmacro()

ltldmp_require_package(Eigen3 libeigen3-dev 3.4 NO_MODULE)
ltldmp_require_package(Ceres libceres-dev 2.1)
ltldmp_require_package(CLI11 libcli11-dev)
if(NOT LTLDMP_ONLY_LEARN)
  ltldmp_require_package(yaml-cpp libyaml-cpp-dev)
  ltldmp_require_package(mujoco libmujoco-dev 2.2)
  # Debian's mujoco CMake package names /usr/include/libqhull_r/ without depending on it.
  if(NOT EXISTS /usr/include/libqhull_r)
    message(FATAL_ERROR "ltldmp needs qhull's headers for MuJoCo; on Debian 12: apt-get install libqhull-dev")
  endif()
  ltldmp_require_package(urdfdom liburdfdom-dev)
  find_package(PkgConfig QUIET)
  if(NOT PkgConfig_FOUND)
    message(FATAL_ERROR "ltldmp needs pkg-config; install it with: apt-get install pkg-config")
  endif()
  pkg_check_modules(OSMesa QUIET IMPORTED_TARGET osmesa)
  if(NOT OSMesa_FOUND)
    message(FATAL_ERROR
      "ltldmp needs OSMesa; on Debian 12 install it with: apt-get install libosmesa6-dev")
  endif()
  pkg_check_modules(Cairo QUIET IMPORTED_TARGET cairo)
  if(NOT Cairo_FOUND)
    message(FATAL_ERROR
      "ltldmp needs cairo; on Debian 12 install it with: apt-get install libcairo2-dev")
  endif()
  ltldmp_require_package(PNG libpng-dev)
  # Videos are encoded by the ffmpeg program (libx264), fed raw frames through a pipe.
  find_program(LTLDMP_FFMPEG ffmpeg)
  if(NOT LTLDMP_FFMPEG)
    message(FATAL_ERROR "ltldmp needs the ffmpeg program; on Debian 12: apt-get install ffmpeg")
  endif()
endif()
if(LTLDMP_BUILD_TESTS)
  ltldmp_require_package(GTest libgtest-dev)
endif()
if(LTLDMP_BUILD_PYTHON AND NOT LTLDMP_ONLY_LEARN)
  # Debian's pybind11, numpy and torch packages are for the system interpreter; prefer it over
  # another python3 earlier on PATH (pyenv, a virtualenv) unless one is named explicitly.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 3.9 COMPONENTS Interpreter Development.Module QUIET)
  if(NOT Python3_FOUND)
    message(FATAL_ERROR "ltldmp's Python package needs Python's headers; on Debian 12: "
                        "apt-get install python3-dev (or configure with -DLTLDMP_BUILD_PYTHON=OFF)")
  endif()
  ltldmp_require_package(pybind11 pybind11-dev CONFIG)
  set(LTLDMP_PYTHON_INSTALL_DIR "${Python3_SITEARCH}" CACHE PATH
      "Where `cmake --install` puts the Python package ltldmp.")
endif()
if(LTLDMP_BUILD_BENCHMARKS)
  ltldmp_require_package(benchmark libbenchmark-dev)
endif()

# ---------------------------------------------------------------------------
# Warnings and sanitizers, applied to our own targets only.
# ---------------------------------------------------------------------------
function(ltldmp_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_17)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
  if(LTLDMP_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(LTLDMP_NATIVE)
    # PUBLIC: Eigen's vectorisation and alignment must agree in every translation unit that
    # shares Eigen objects, so users of a target compile with the same flag. AVX-512 is left
    # out: GCC 12's AVX-512 intrinsics trip -Wuninitialized inside Eigen (a compiler bug),
    # and AVX2 with FMA already carries most of the gain.
    target_compile_options(${target} PUBLIC -march=native -mno-avx512f)
  endif()
  if(LTLDMP_SANITIZE)
    string(REPLACE ";" "," sanitizers "${LTLDMP_SANITIZE}")
    target_compile_options(${target} PRIVATE -fsanitize=${sanitizers} -fno-omit-frame-pointer
                                             -fno-sanitize-recover=all)
    target_link_options(${target} PRIVATE -fsanitize=${sanitizers})
  endif()
  if(LTLDMP_BUILD_FUZZERS)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                                             -fno-sanitize-recover=all)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

add_subdirectory(base)
add_subdirectory(learn)
if(NOT LTLDMP_ONLY_LEARN)
  add_subdirectory(sim)
  add_subdirectory(render)
  add_subdirectory(experiments)
  if(LTLDMP_BUILD_PYTHON)
    add_subdirectory(python)
  endif()
endif()

if(LTLDMP_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
endif()
if(LTLDMP_BUILD_TESTS OR LTLDMP_BUILD_BENCHMARKS OR LTLDMP_BUILD_FUZZERS)
  add_subdirectory(tests)
endif()
