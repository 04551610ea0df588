cmake_minimum_required(VERSION 3.22)
project(magdot VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# SPEC §5: the executable lives at build/bin/magdot.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(MAGDOT_BUILD_TESTS "Build the unit and integration tests" ON)
option(MAGDOT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# The parsers' fuzz targets linked with libFuzzer (clang; scripts/fuzz.sh
# sets it up). Off, the same targets replay their corpus as tests.
option(MAGDOT_FUZZ "Build the fuzz targets for libFuzzer" OFF)

# Every dependency is a Debian 12 package (scripts/bootstrap.sh installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(yaml-cpp 0.7 REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(CLI11 REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

add_subdirectory(idl)
add_subdirectory(firmware)
add_subdirectory(tools/cli)
add_subdirectory(sdk)
add_subdirectory(services)
add_subdirectory(tools/export)
add_subdirectory(tools/plot)
add_subdirectory(tools/view)
add_subdirectory(tools/magdot)
include(cmake/install.cmake)
include(cmake/package.cmake)

if(MAGDOT_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(MAGDOT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
