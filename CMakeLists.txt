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

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(cmake/warnings.cmake)
include(cmake/sanitizers.cmake)

find_package(tomlplusplus REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)
if(MESOPART_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
endif()

add_subdirectory(src)
add_subdirectory(apps/mesopart)

if(MESOPART_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MESOPART_BENCH)
  add_subdirectory(bench)
endif()
