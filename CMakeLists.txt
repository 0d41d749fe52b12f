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
set(LTLDMP_ARCH "" CACHE STRING
    "CPU baseline of our targets: x86-64-v3 (the default on x86-64: AVX2 and FMA, any Intel \
Haswell / AMD Zen or later), x86-64-v2, native (this machine's CPU only), or none (the \
compiler's default).")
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
  # Where `cmake --install` puts the package: relative to the install prefix by default, so
  # --prefix moves it together with the program and the data (P/lib/python3.11/dist-packages
  # beside P/bin and P/share/ltldmp; sim/data_dir.h). Debian's python3 reads
  # /usr/local/lib/python3.11/dist-packages and /usr/lib/python3.11/dist-packages, so with the
  # prefix /usr/local (the default) or /usr it imports the package as it is; another prefix
  # needs PYTHONPATH=P/lib/python3.11/dist-packages. An absolute path does not move with the
  # prefix.
  set(LTLDMP_INSTALL_PYTHONDIR
      "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages" CACHE STRING
      "Where `cmake --install` puts the Python package ltldmp: relative to the install prefix, \
or absolute.")
  if(DEFINED LTLDMP_PYTHON_INSTALL_DIR)
    if(NOT LTLDMP_PYTHON_INSTALL_DIR STREQUAL Python3_SITEARCH)
      message(WARNING "LTLDMP_PYTHON_INSTALL_DIR is gone: use -DLTLDMP_INSTALL_PYTHONDIR=... "
                      "(relative to the install prefix, or absolute)")
    endif()
    unset(LTLDMP_PYTHON_INSTALL_DIR CACHE)
  endif()
endif()
if(LTLDMP_BUILD_BENCHMARKS)
  ltldmp_require_package(benchmark libbenchmark-dev)
endif()

# ---------------------------------------------------------------------------
# CPU baseline. A binary must run, and give the same numbers, on every node of a cluster, so
# the default is a stated instruction set rather than this machine's (-march=native can use
# instructions an older node lacks, and results change with FMA and vector width). x86-64-v3
# (AVX2 + FMA) costs little against native here (README, "Build flags"); v2 has no FMA.
# ---------------------------------------------------------------------------
if(DEFINED LTLDMP_NATIVE)
  message(WARNING "LTLDMP_NATIVE is gone: use -DLTLDMP_ARCH=native (or x86-64-v3, the default)")
  if(LTLDMP_NATIVE AND LTLDMP_ARCH STREQUAL "")
    set(LTLDMP_ARCH native CACHE STRING "" FORCE)
  endif()
endif()
if(LTLDMP_ARCH STREQUAL "")
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
    set(LTLDMP_ARCH x86-64-v3 CACHE STRING "" FORCE)
  else()
    set(LTLDMP_ARCH none CACHE STRING "" FORCE)
  endif()
endif()
if(LTLDMP_ARCH STREQUAL "native")
  # AVX-512 is left out: GCC 12's AVX-512 intrinsics trip -Wuninitialized inside Eigen (a
  # compiler bug), and AVX2 with FMA already carries most of the gain.
  set(LTLDMP_ARCH_FLAGS -march=native -mno-avx512f)
elseif(LTLDMP_ARCH MATCHES "^x86-64(-v[23])?$")
  set(LTLDMP_ARCH_FLAGS -march=${LTLDMP_ARCH})
elseif(LTLDMP_ARCH STREQUAL "none")
  set(LTLDMP_ARCH_FLAGS "")
else()
  message(FATAL_ERROR "LTLDMP_ARCH='${LTLDMP_ARCH}': expected x86-64-v3, x86-64-v2, native or none")
endif()
# What every run record names as its build: compiler, build type and the flags that decide
# floating-point results (base/build_info.h).
string(TOUPPER "${CMAKE_BUILD_TYPE}" ltldmp_build_type)
string(JOIN " " LTLDMP_BUILD_FLAGS ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}
       ${CMAKE_BUILD_TYPE} ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${ltldmp_build_type}}
       ${LTLDMP_ARCH_FLAGS})
if(LTLDMP_SANITIZE)
  string(REPLACE ";" "," ltldmp_sanitizers "${LTLDMP_SANITIZE}")
  string(APPEND LTLDMP_BUILD_FLAGS " -fsanitize=${ltldmp_sanitizers}")
endif()
string(REGEX REPLACE "  +" " " LTLDMP_BUILD_FLAGS "${LTLDMP_BUILD_FLAGS}")
string(STRIP "${LTLDMP_BUILD_FLAGS}" LTLDMP_BUILD_FLAGS)

# ---------------------------------------------------------------------------
# Warnings and sanitizers, applied to our own targets only.
# ---------------------------------------------------------------------------
function(ltldmp_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_17)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
  if(LTLDMP_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(LTLDMP_ARCH_FLAGS)
    # PUBLIC: Eigen's vectorisation and alignment must agree in every translation unit that
    # shares Eigen objects, so users of a target compile with the same flags.
    target_compile_options(${target} PUBLIC ${LTLDMP_ARCH_FLAGS})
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
  add_subdirectory(robomimic)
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
