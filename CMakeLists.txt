cmake_minimum_required(VERSION 3.25)
project(rectatlas VERSION 0.2.0
        DESCRIPTION "Rectangular multi-chart geometry images"
        LANGUAGES CXX)

option(RECTATLAS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RECTATLAS_BUILD_BENCH "Build the benchmarks under bench/" ON)
option(RECTATLAS_BUILD_FUZZ "Build libFuzzer targets (clang only)" OFF)
option(RECTATLAS_SANITIZE "Build everything with ASan and UBSan" OFF)
option(RECTATLAS_WERROR "Treat warnings as errors" OFF)
option(RECTATLAS_BUILD_PYTHON
       "Build the Python module (pybind11) where Python and pybind11 are found" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(stb REQUIRED IMPORTED_TARGET stb)
# libwebp has no CMake config on Debian: the animation encoder (mux), its decoder (demux, for the
# tests) and the codec.
pkg_check_modules(webp REQUIRED IMPORTED_TARGET libwebpmux libwebpdemux libwebp)
# OpenSubdiv's CMake config is broken on Debian bookworm: its CPU library and headers directly.
find_library(OSD_CPU_LIBRARY osdCPU REQUIRED)
find_path(OSD_INCLUDE_DIR opensubdiv/far/topologyRefiner.h REQUIRED)

# The Python module links the static libraries into a shared object: they are then built
# position-independent, which must be decided before any target exists.
if(RECTATLAS_BUILD_PYTHON)
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    find_package(pybind11 2.6 CONFIG)
  endif()
  if(Python_FOUND AND pybind11_FOUND)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  else()
    message(STATUS "rectatlas: Python ${Python_VERSION} or pybind11 not found: no Python module")
    set(RECTATLAS_BUILD_PYTHON OFF)
  endif()
endif()

# Warnings and sanitizers go on an interface target that every project target links privately,
# so nothing leaks into the exported package or into dependants.
add_library(rectatlas_build_flags INTERFACE)
target_compile_options(rectatlas_build_flags INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${RECTATLAS_WERROR}>:-Werror>)
if(RECTATLAS_SANITIZE)
  target_compile_options(rectatlas_build_flags INTERFACE
                         -fsanitize=address,undefined -fno-sanitize-recover=all
                         -fno-omit-frame-pointer)
  target_link_options(rectatlas_build_flags INTERFACE -fsanitize=address,undefined)
endif()
if(RECTATLAS_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RECTATLAS_BUILD_FUZZ needs clang (libFuzzer)")
  endif()
  target_compile_options(rectatlas_build_flags INTERFACE -fsanitize=fuzzer-no-link)
endif()

add_subdirectory(src)
add_subdirectory(apps/rectatlas)
if(RECTATLAS_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(RECTATLAS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RECTATLAS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(RECTATLAS_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

include(cmake/install.cmake)
