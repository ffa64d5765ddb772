cmake_minimum_required(VERSION 3.25)
project(mesopart VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MESOPART_NATIVE "Compile for the host CPU (-march=native)" OFF)
option(MESOPART_OPENMP "Use OpenMP threads in the hot loops" ON)
option(MESOPART_TESTS "Build the test suite" ON)
option(MESOPART_BENCH "Build the benchmarks" ON)
option(MESOPART_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(MESOPART_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; with ASan + UBSan)" OFF)
option(MESOPART_PYTHON "Build the Python package (pybind11; python/)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(cmake/warnings.cmake)
include(cmake/sanitizers.cmake)
if(MESOPART_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "MESOPART_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()

find_package(tomlplusplus REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# HDF5 (C API): io/h5md_file, the [output.h5md] trajectories. FindHDF5 test-compiles a C file,
# so C must be an enabled language (nothing of mesopart is C).
enable_language(C)
find_package(HDF5 REQUIRED COMPONENTS C)
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)
if(MESOPART_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
endif()

if(MESOPART_SANITIZE OR MESOPART_FUZZ)
  # An instrumented extension cannot be loaded into a plain interpreter.
  set(MESOPART_PYTHON OFF)
endif()
if(MESOPART_PYTHON)
  # Debian's interpreter, whose python3-* packages (numpy, pytest) the tests use, not whatever
  # python3 comes first on PATH.
  if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  # The extension module links the static library into a shared object.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

add_subdirectory(src)
add_subdirectory(apps/mesopart)
if(MESOPART_PYTHON)
  add_subdirectory(python)
endif()
add_subdirectory(validation)

if(MESOPART_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MESOPART_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(MESOPART_BENCH)
  add_subdirectory(bench)
endif()
